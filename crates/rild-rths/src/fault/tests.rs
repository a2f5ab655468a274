use rild_devices::PerfectSensor;

use super::*;

const DT: f64 = 0.01;

fn window(start_s: f64, duration_s: f64) -> StepWindow {
    Fault::FrameOverrun { start_s, duration_s }.window(DT).unwrap()
}

fn readings(kind: SensorFaultKind) -> Vec<f64> {
    let mut s = FaultySensor::with_fault(PerfectSensor, kind, window(0.02, 0.03));
    (1..=7).map(|k| s.process(f64::from(k))).collect()
}

#[test]
fn a_window_covers_the_steps_it_says_and_overlaps_a_short_run_only_in_part() {
    let w = window(0.02, 0.03);
    assert_eq!(w, StepWindow { first: 2, end: 5 });
    assert_eq!(w.overlap(4), 2);
    assert_eq!(w.overlap(100), 3);
    assert_eq!(window(1.0, f64::INFINITY).end, u64::MAX);
    assert!(Fault::FrameOverrun { start_s: -1.0, duration_s: 1.0 }.window(DT).is_err());
    assert!(Fault::FrameOverrun { start_s: 0.0, duration_s: f64::NAN }.window(DT).is_err());
    let stuck_nan = Fault::Sensor {
        sensor: SensorName::Force,
        kind: SensorFaultKind::Stuck { value: f64::NAN },
        start_s: 0.0,
        duration_s: 1.0,
    };
    assert!(stuck_nan.window(DT).is_err());
}

#[test]
fn a_dropout_holds_the_last_good_reading() {
    assert_eq!(readings(SensorFaultKind::DropoutHold), [1.0, 2.0, 2.0, 2.0, 2.0, 6.0, 7.0]);
}

#[test]
fn a_dropout_to_zero_reads_zero() {
    assert_eq!(readings(SensorFaultKind::DropoutZero), [1.0, 2.0, 0.0, 0.0, 0.0, 6.0, 7.0]);
}

#[test]
fn a_stuck_sensor_reads_its_value() {
    assert_eq!(readings(SensorFaultKind::Stuck { value: -9.0 }), [1.0, 2.0, -9.0, -9.0, -9.0, 6.0, 7.0]);
}

#[test]
fn a_spike_adds_its_magnitude() {
    assert_eq!(
        readings(SensorFaultKind::Spike { magnitude: 100.0 }),
        [1.0, 2.0, 103.0, 104.0, 105.0, 6.0, 7.0]
    );
}

#[test]
fn a_broken_conversion_reads_nan() {
    let r = readings(SensorFaultKind::NotANumber);
    assert_eq!(r[..2], [1.0, 2.0]);
    assert!(r[2..5].iter().all(|v| v.is_nan()));
    assert_eq!(r[5..], [6.0, 7.0]);
}

/// A plant that imposes its command exactly.
#[derive(Clone, Debug, Default)]
struct Follower;

impl Process<PlantInput, PlantOutput> for Follower {
    fn process(&mut self, x: PlantInput) -> PlantOutput {
        PlantOutput { displacement_m: x.command_m, ..PlantOutput::default() }
    }
}

impl Plant for Follower {
    fn status(&self) -> Status {
        Status::default()
    }
    fn clear_status(&mut self) {}
    fn reset(&mut self) {}
}

fn imposed(mut plant: FaultyPlant<Follower>) -> Vec<f64> {
    (1..=7)
        .map(|k| plant.process(PlantInput { command_m: f64::from(k), reaction_force_n: 0.0 }).displacement_m)
        .collect()
}

#[test]
fn a_frame_overrun_keeps_the_previous_command() {
    assert_eq!(
        imposed(FaultyPlant::healthy(Follower).with_overrun(window(0.02, 0.02))),
        [1.0, 2.0, 2.0, 2.0, 5.0, 6.0, 7.0]
    );
}

#[test]
fn actuator_saturation_clips_the_command() {
    assert_eq!(
        imposed(FaultyPlant::healthy(Follower).with_saturation(3.5, window(0.0, f64::INFINITY))),
        [1.0, 2.0, 3.0, 3.5, 3.5, 3.5, 3.5]
    );
}

/// A device whose force is its command.
#[derive(Clone, Debug, Default)]
struct CommandForce;

impl Process<DeviceInput, f64> for CommandForce {
    fn process(&mut self, x: DeviceInput) -> f64 {
        x.command
    }
}

impl Device for CommandForce {
    fn command_unit(&self) -> CommandUnit {
        CommandUnit::Ampere
    }
    fn status(&self) -> Status {
        Status::default()
    }
    fn clear_status(&mut self) {}
    fn reset(&mut self) {}
}

#[test]
fn an_open_coil_receives_no_command() {
    let mut d = FaultyDevice::healthy(CommandForce).with_open_coil(window(0.01, 0.02));
    let f: Vec<f64> = (0..5)
        .map(|_| d.process(DeviceInput { displacement_m: 0.0, velocity_m_per_s: 0.0, command: 2.0 }))
        .collect();
    assert_eq!(f, [2.0, 0.0, 0.0, 2.0, 2.0]);
}

#[test]
fn healthy_wrappers_pass_everything_through() {
    let mut s = FaultySensor::healthy(PerfectSensor);
    assert_eq!((1..=5).map(|k| s.process(f64::from(k))).collect::<Vec<_>>(), [1.0, 2.0, 3.0, 4.0, 5.0]);
    assert_eq!(imposed(FaultyPlant::healthy(Follower)), [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]);
}
