//! Fault injection in the base-isolated hybrid loop, one test per fault: each either leaves
//! the run complete and visibly degraded (compared with the healthy run over the fault's
//! window) or drives a signal non-finite so that the interlock stops the run with every sample
//! up to the trip kept. The faults act from 2 s on the first 4 s of 30 % Kobe (saturation: 6–7 s
//! of the first 8 s).

mod common;

use std::fmt::Write as _;

use rild_rths::channel::Channel;
use rild_rths::fault::{Fault, SensorFaultKind, SensorName};
use rild_rths::fixed_step::FixedStepLoop as _;
use rild_rths::hybrid::Outcome;
use rild_rths::interlock::Limit;
use rild_rths::recorder::Recorder;
use rild_studies::actuator::{self, ActuatorRthsConfig};
use rild_studies::base_isolated::BaseIsolated;
use rild_studies::config::ControllerSpec;
use rild_study_kit::Study as _;
use rild_study_kit::read_scenario;

const START_S: f64 = 2.0;
const LENGTH_S: f64 = 0.5;

fn config(faults: Vec<Fault>) -> ActuatorRthsConfig {
    let mut c: ActuatorRthsConfig = read_scenario(&BaseIsolated::default_scenario()).unwrap();
    c.faults = faults;
    c
}

fn run(faults: Vec<Fault>) -> (Outcome, Recorder, ActuatorRthsConfig) {
    run_for(faults, 4.0)
}

/// The first `seconds` of 30 % Kobe.
fn run_for(faults: Vec<Fault>, seconds: f64) -> (Outcome, Recorder, ActuatorRthsConfig) {
    let c = config(faults);
    let mut ag = rild_study_kit::records::load_ground_motion("kobe-jma-ns", 0.3, c.dt_s).unwrap();
    ag.truncate((seconds / c.dt_s) as usize);
    let prepared = actuator::prepare(&c).unwrap();
    let mut sim = actuator::build_loop(&c, &prepared, &ControllerSpec::Cfb, ag.len()).unwrap();
    let outcome = sim.run(&ag, |_| {});
    (outcome, sim.into_recorder(), c)
}

fn sensor(sensor: SensorName, kind: SensorFaultKind) -> Fault {
    Fault::Sensor { sensor, kind, start_s: START_S, duration_s: LENGTH_S }
}

/// The fault's window in samples of the run.
fn window(c: &ActuatorRthsConfig) -> std::ops::Range<usize> {
    let first = (START_S / c.dt_s).round() as usize;
    first..first + (LENGTH_S / c.dt_s).round() as usize
}

/// Largest difference between the faulty and the healthy run of `channel` over the window.
fn degradation(faulty: &Recorder, channel: Channel, c: &ActuatorRthsConfig) -> (f64, f64) {
    let (_, healthy, _) = run(Vec::new());
    let a = faulty.column(channel).unwrap();
    let b = healthy.column(channel).unwrap();
    assert_eq!(a.len(), b.len(), "both runs complete");
    let w = window(c);
    let diff = a[w.clone()].iter().zip(&b[w.clone()]).fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
    let scale = b[w].iter().fold(0.0_f64, |m, y| m.max(y.abs()));
    (diff, scale)
}

#[test]
fn a_force_sensor_dropout_holds_its_reading_and_the_run_continues_degraded() {
    let (outcome, r, c) = run(vec![sensor(SensorName::Force, SensorFaultKind::DropoutHold)]);
    assert_eq!(outcome, Outcome::Completed);
    let f = r.column(Channel::MeasuredForce).unwrap();
    let w = window(&c);
    assert!(f[w.clone()].iter().all(|v| *v == f[w.start - 1]), "held at the last reading");
    assert!(f[w.end] != f[w.start - 1], "reads again after the window");
    let (diff, scale) = degradation(&r, Channel::MeasuredForce, &c);
    assert!(diff > 0.05 * scale, "the hold changes what the law sees: {diff} vs {scale}");
}

#[test]
fn a_force_sensor_dropout_to_zero_reads_zero() {
    let (outcome, r, c) = run(vec![sensor(SensorName::Force, SensorFaultKind::DropoutZero)]);
    assert_eq!(outcome, Outcome::Completed);
    let f = r.column(Channel::MeasuredForce).unwrap();
    assert!(f[window(&c)].iter().all(|v| *v == 0.0));
    assert!(f[window(&c).end + 10].abs() > 0.0);
}

/// What the scenario's healthy load cell reads of the specimen force of `r`, step by step:
/// the loop reads at each step the force the specimen produced at the step before.
fn healthy_force_readings(r: &Recorder, c: &ActuatorRthsConfig) -> Vec<f64> {
    use rild_dsp::Process as _;
    let cell = c.sensors.force.build().unwrap();
    let mut sensor = rild_rths::sensor::ConditionedSensor::new(cell, 0.0, c.dt_s).unwrap();
    let specimen = r.column(Channel::SpecimenForce).unwrap();
    std::iter::once(0.0)
        .chain(specimen.iter().copied())
        .take(specimen.len())
        .map(|f| sensor.process(f))
        .collect()
}

#[test]
fn a_stuck_load_cell_reads_exactly_its_value_over_the_window_and_the_truth_outside() {
    let (outcome, r, c) = run(vec![sensor(SensorName::Force, SensorFaultKind::Stuck { value: 12e3 })]);
    assert_eq!(outcome, Outcome::Completed);
    let measured = r.column(Channel::MeasuredForce).unwrap();
    let healthy = healthy_force_readings(&r, &c);
    let w = window(&c);
    for (i, (m, h)) in measured.iter().zip(&healthy).enumerate() {
        let expected = if w.contains(&i) { 12e3 } else { *h };
        assert_eq!(m.to_bits(), expected.to_bits(), "step {i}: read {m}, expected {expected}");
    }
    assert!(
        healthy[w].iter().any(|h| (h - 12e3).abs() > 1e3),
        "the stuck value is not what the cell would read"
    );
}

#[test]
fn a_stuck_displacement_sensor_degrades_the_run() {
    let (outcome, r, c) = run(vec![sensor(SensorName::Displacement, SensorFaultKind::Stuck { value: 0.0 })]);
    assert_eq!(outcome, Outcome::Completed);
    let (diff, scale) = degradation(&r, Channel::DesiredForce, &c);
    assert!(diff > 0.05 * scale && scale > 0.0, "the CFB reads a stuck drift: {diff} vs {scale}");
}

#[test]
fn a_spike_on_the_load_cell_degrades_the_run() {
    let (outcome, r, _) = run(vec![Fault::Sensor {
        sensor: SensorName::Force,
        kind: SensorFaultKind::Spike { magnitude: 50e3 },
        start_s: START_S,
        duration_s: 0.01,
    }]);
    assert_eq!(outcome, Outcome::Completed);
    let (_, healthy, _) = run(Vec::new());
    let a = r.column(Channel::DeviceCommand).unwrap();
    let b = healthy.column(Channel::DeviceCommand).unwrap();
    assert_eq!(a.len(), b.len());
    let w = (START_S / 0.0005) as usize..((START_S + 0.05) / 0.0005) as usize;
    let changed = a[w.clone()].iter().zip(&b[w]).filter(|(x, y)| x != y).count();
    assert!(changed > 0, "a 50 kN spike on the measured force reaches the coil command");
    assert_eq!(a[..(START_S / 0.0005) as usize], b[..(START_S / 0.0005) as usize], "identical before it");
    // The load cell reads exactly the healthy reading plus 50 kN over the 20 spiked steps,
    // and exactly the healthy reading elsewhere.
    let c = config(Vec::new());
    let measured = r.column(Channel::MeasuredForce).unwrap();
    let healthy = healthy_force_readings(&r, &c);
    let first = (START_S / c.dt_s).round() as usize;
    let spiked = first..first + (0.01 / c.dt_s).round() as usize;
    for (i, (m, h)) in measured.iter().zip(&healthy).enumerate() {
        let expected = if spiked.contains(&i) { h + 50e3 } else { *h };
        assert_eq!(m.to_bits(), expected.to_bits(), "step {i}: read {m}, expected {expected}");
    }
}

#[test]
fn a_nan_load_cell_reading_trips_the_interlock_and_keeps_every_sample() {
    // The measured force drives the numerical substructure, so NaN reaches the target at once.
    let (outcome, r, c) = run(vec![sensor(SensorName::Force, SensorFaultKind::NotANumber)]);
    let Outcome::Stopped(trip) = outcome else { panic!("a NaN reading must stop the run") };
    assert_eq!(trip.limit, Limit::NonFinite, "{trip}");
    // Within a few steps of the fault's start.
    assert!((trip.time_s - START_S).abs() < 10.0 * c.dt_s, "{trip}");
    let kept = r.column(Channel::Time).unwrap();
    assert_eq!(kept.len(), (trip.time_s / c.dt_s).round() as usize + 1, "every sample up to the trip");
    assert!(kept.iter().all(|t| t.is_finite()));
}

#[test]
fn a_nan_reading_on_any_sensor_trips_at_its_first_step_naming_the_sensor() {
    // Before: a NaN velocity or acceleration reading was absorbed by the controller's and the
    // tracking law's clipping, and the run completed with no trip.
    for (name, signal) in [
        (SensorName::Displacement, "displacement sensor reading"),
        (SensorName::Velocity, "velocity sensor reading"),
        (SensorName::Acceleration, "acceleration sensor reading"),
        (SensorName::Force, "force sensor reading"),
    ] {
        let (outcome, r, c) = run(vec![sensor(name, SensorFaultKind::NotANumber)]);
        let Outcome::Stopped(trip) = outcome else { panic!("{name:?}: a NaN reading must stop the run") };
        assert_eq!((trip.limit, trip.signal), (Limit::NonFinite, signal), "{trip}");
        assert!((trip.time_s - START_S).abs() <= c.dt_s, "{name:?}: {trip}");
        assert_eq!(r.len(), (trip.time_s / c.dt_s).round() as usize + 1, "every sample up to the trip");
    }
}

#[test]
fn a_frame_overrun_keeps_the_previous_command_and_degrades_tracking() {
    let (outcome, r, c) = run(vec![Fault::FrameOverrun { start_s: START_S, duration_s: LENGTH_S }]);
    assert_eq!(outcome, Outcome::Completed);
    let (diff, scale) = degradation(&r, Channel::InterfaceDisplacement, &c);
    assert!(diff > 0.0 && scale > 0.0, "{diff} vs {scale}");
    // Held for the whole window, the actuator stands still at its last command: its
    // displacement settles and moves far less than the healthy one's.
    let x = r.column(Channel::InterfaceDisplacement).unwrap();
    let w = window(&c);
    let tail = &x[w.start + w.len() / 2..w.end];
    let spread = tail.iter().fold(f64::NEG_INFINITY, |m, v| m.max(*v))
        - tail.iter().fold(f64::INFINITY, |m, v| m.min(*v));
    assert!(spread < 0.2 * scale, "the actuator holds still: spread {spread} vs healthy peak {scale}");
}

#[test]
fn actuator_saturation_clips_the_imposed_displacement() {
    // Over 6–7 s of 30 % Kobe, where the isolation drift is centimetres (before 4 s it is tens
    // of micrometres, the size of the oil column's compliance under the damper force).
    let (start_s, duration_s) = (6.0, 1.0);
    let (_, healthy, c) = run_for(Vec::new(), 8.0);
    let w = (start_s / c.dt_s) as usize..((start_s + duration_s) / c.dt_s) as usize;
    let peak = healthy.column(Channel::InterfaceDisplacement).unwrap()[w.clone()]
        .iter()
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    assert!(peak > 1e-3, "a motion worth clipping: {peak} m");
    let limit_m = 0.3 * peak;
    let (outcome, r, _) = run_for(vec![Fault::ActuatorSaturation { limit_m, start_s, duration_s }], 8.0);
    assert_eq!(outcome, Outcome::Completed);
    let x = r.column(Channel::InterfaceDisplacement).unwrap();
    // After the actuator's lag (50 ms) the imposed motion stays within the clipped command
    // (5 % for the actuator's overshoot and compliance), and reaches it.
    let clipped = x[w.start + 100..w.end].iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    assert!(
        clipped <= 1.05 * limit_m && clipped > 0.9 * limit_m,
        "{clipped} vs limit {limit_m} (healthy peak {peak})"
    );
}

#[test]
fn an_open_coil_lets_the_current_fall_to_zero_and_the_run_continues_passive_off() {
    let (outcome, r, c) = run(vec![Fault::CoilOpenCircuit { start_s: START_S, duration_s: LENGTH_S }]);
    assert_eq!(outcome, Outcome::Completed);
    let (_, healthy, _) = run(Vec::new());
    let w = window(&c);
    let i = r.column(Channel::CoilCurrent).unwrap();
    let i_healthy = healthy.column(Channel::CoilCurrent).unwrap();
    let late = w.start + w.len() / 2..w.end;
    let healthy_peak = i_healthy[late.clone()].iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let faulty_peak = i[late].iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    assert!(healthy_peak > 0.1, "the healthy law drives the coil: {healthy_peak} A");
    assert!(faulty_peak < 0.02 * healthy_peak, "{faulty_peak} A vs {healthy_peak} A");
}

#[test]
fn the_summary_lists_each_fault_and_every_case_the_steps_it_acted_on() {
    let dir = std::env::temp_dir().join(format!("rild-faults-summary-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let mut c = config(vec![
        sensor(SensorName::Force, SensorFaultKind::DropoutHold),
        // From 3 s to the end of the 8 s record, and one that starts after it.
        Fault::CoilOpenCircuit { start_s: 3.0, duration_s: f64::INFINITY },
        Fault::FrameOverrun { start_s: 100.0, duration_s: 1.0 },
    ]);
    let path = {
        let record = rild_structures::GroundMotion::load("kobe-jma-ns").unwrap();
        let mut text = format!("# dt_s: {}\n# npts: 400\n", record.dt_s);
        for (i, a) in record.acceleration_m_per_s2.iter().take(400).enumerate() {
            writeln!(text, "{:.4} {a:e}", i as f64 * record.dt_s).unwrap();
        }
        let p = dir.join("kobe-8s.txt");
        std::fs::write(&p, text).unwrap();
        p
    };
    let name = path.display().to_string();
    c.records = vec![rild_study_kit::RecordChoice {
        name: name.clone(),
        scale: 0.3,
        scale_to_reference_drift_m: None,
        scale_to_reference_force_n: None,
        note: None,
        window_s: None,
    }];
    c.controllers = vec![ControllerSpec::Cfb, ControllerSpec::PassiveOff];
    let steps = rild_study_kit::records::load_ground_motion(&name, 0.3, c.dt_s).unwrap().len() as u64;
    assert_eq!(steps, 15961, "399 record steps of 20 ms at 0.5 ms, and the first sample");
    let options = common::RunOptions { out_dir: dir.join("out"), figures: false, paced: None };
    let results = common::run::<BaseIsolated>(&c, &options, &rild_study_kit::Quiet).unwrap();
    let summary = &results[0].summary;
    assert_eq!(
        summary.faults,
        [
            "sensor force dropout_hold: steps 4000..5000".to_owned(),
            format!("coil_open_circuit: steps 6000..{}", u64::MAX),
            "frame_overrun: steps 200000..202000".to_owned(),
        ]
    );
    assert!(summary.runs[0].faults.is_empty(), "the noncausal reference has no faults");
    for run in &summary.runs[1..] {
        assert!(run.stopped.is_none(), "{}: {:?}", run.controller, run.stopped);
        let counts: Vec<(&str, u64)> = run.faults.iter().map(|f| (f.fault.as_str(), f.steps)).collect();
        assert_eq!(
            counts,
            [("sensor force dropout_hold", 1000), ("coil_open_circuit", steps - 6000), ("frame_overrun", 0)],
            "{}",
            run.controller
        );
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(results[0].out_dir.join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(json["runs"][2]["controller"], "passive-off");
    assert_eq!(json["runs"][2]["faults"][1]["steps"], steps - 6000, "{json}");
    std::fs::remove_dir_all(&dir).unwrap();
}
