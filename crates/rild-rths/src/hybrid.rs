//! The actuator loop of the loop family ([`crate::fixed_step`]), generic over its seven
//! components. Order within one `process` call:
//! 1. read the sensors (specimen displacement, velocity, acceleration, force);
//! 2. controller → desired force, tracking law → device command;
//! 3. numerical substructure advances with the ground acceleration and the measured force;
//! 4. compensator turns the target interface motion into the actuator command;
//! 5. plant advances (dynamics, delay, interaction with the specimen's force);
//! 6. specimen advances under the imposed motion and its command;
//! 7. the step's signals go into the preallocated recorder, and the interlocks are checked.
//!
//! Everything is allocated in [`HybridSimulation::new`]; `process` only reads and writes
//! fields and preallocated buffers.

use rild_control::{Controller, Measurement, TrackingInput, TrackingLaw};
use rild_devices::{Device, DeviceInput, Plant, PlantInput, PlantOutput, Sensor};
use rild_dsp::Process;

use crate::actuator_checks::StepSignals;
use crate::channel::Channel;
use crate::compensator::{Compensator, CompensatorInput};
use crate::interlock::{Limits, Trip, largest_magnitude};
use crate::recorder::Recorder;

pub use crate::fixed_step::{FixedStepLoop, Outcome, Pacing};

/// What the numerical substructure receives each step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SubstructureInput {
    /// Ground acceleration (m/s²).
    pub ground_acceleration_m_per_s2: f64,
    /// Measured specimen force (N), resisting-force convention: it acts on the structure as
    /// `−F` at the interface degree of freedom.
    pub specimen_force_n: f64,
}

/// The interface motion the numerical substructure asks the plant to impose.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct InterfaceTarget {
    /// Displacement (m).
    pub displacement_m: f64,
    /// Velocity (m/s).
    pub velocity_m_per_s: f64,
    /// Acceleration (m/s²).
    pub acceleration_m_per_s2: f64,
}

/// The integrated part of the structure.
pub trait NumericalSubstructure: Process<SubstructureInput, InterfaceTarget> {
    /// Number of degrees of freedom.
    fn dof_count(&self) -> usize;
    /// Displacements relative to the ground after the last step (m), one per DOF.
    fn displacements_m(&self) -> &[f64];
    /// Velocities relative to the ground after the last step (m/s), one per DOF (NaN where a
    /// substructure does not know them).
    fn velocities_m_per_s(&self) -> &[f64];
    /// Absolute accelerations after the last step (m/s²), one per DOF.
    fn absolute_accelerations_m_per_s2(&self) -> &[f64];
}

/// A specimen: a [`Device`] that may also report the coil current its tracking law reads.
pub trait Specimen: Device {
    /// Coil current (A) for current-driven dampers; zero otherwise.
    fn coil_current_a(&self) -> f64 {
        0.0
    }
}

impl Specimen for rild_devices::LargeMrDamper {
    fn coil_current_a(&self) -> f64 {
        self.current_a()
    }
}

impl Specimen for rild_devices::SmallMrDamper {}
impl Specimen for rild_devices::Viscous {}
impl Specimen for rild_devices::Maxwell {}

/// The four sensors of the loop.
#[derive(Clone, Debug)]
pub struct Sensors<S> {
    /// Specimen displacement (LVDT).
    pub displacement: S,
    /// Specimen velocity.
    pub velocity: S,
    /// Specimen acceleration.
    pub acceleration: S,
    /// Specimen force (load cell).
    pub force: S,
}

/// The components of one hybrid simulation.
#[derive(Clone, Debug)]
pub struct Components<N, C, L, K, P, S, Sn> {
    /// Numerical substructure.
    pub substructure: N,
    /// Controller (desired force from measured motion).
    pub controller: C,
    /// Force-tracking law (device command from desired and measured force).
    pub tracking_law: L,
    /// Actuator delay compensator.
    pub compensator: K,
    /// Actuator (or table).
    pub plant: P,
    /// Physical specimen (device model).
    pub specimen: S,
    /// Sensors.
    pub sensors: Sensors<Sn>,
}

/// Fixed channel layout of the recorder: these come first, then the displacement, the
/// absolute acceleration and the velocity of every DOF.
pub const CHANNELS: [Channel; 12] = [
    Channel::Time,
    Channel::GroundAcceleration,
    Channel::TargetDisplacement,
    Channel::TransferCommand,
    Channel::InterfaceDisplacement,
    Channel::InterfaceVelocity,
    Channel::DesiredForce,
    Channel::MeasuredForce,
    Channel::SpecimenForce,
    Channel::DeviceCommand,
    Channel::CoilCurrent,
    Channel::ControllerFrequency,
];

/// Optional per-step probe of the controller for logging (e.g. the adaptive frequency).
pub trait ControllerProbe {
    /// A value to record each step (rad/s for frequency estimates; NaN when not applicable).
    fn probe(&self) -> f64 {
        f64::NAN
    }
}

/// Where the controller's velocity and acceleration come from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MotionSource {
    /// The specimen's own motion (the actuator's velocity and acceleration).
    #[default]
    Specimen,
    /// The structure's motion across the interface (the numerical substructure's last
    /// interface velocity and acceleration), as sensors on a real building would read it. The
    /// actuator's acceleration carries the oil-column response to every damper force step;
    /// the structure's mass filters that out.
    Structure,
}

/// The loop itself.
#[derive(Debug)]
pub struct HybridSimulation<N, C, L, K, P, S, Sn> {
    c: Components<N, C, L, K, P, S, Sn>,
    motion_source: MotionSource,
    last_target: InterfaceTarget,
    limits: Limits,
    dt_s: f64,
    step: usize,
    plant_output: PlantOutput,
    specimen_force_n: f64,
    command: f64,
    recorder: Recorder,
}

impl<N, C, L, K, P, S, Sn> HybridSimulation<N, C, L, K, P, S, Sn>
where
    N: NumericalSubstructure,
    C: Controller<f64> + ControllerProbe,
    L: TrackingLaw<f64>,
    K: Compensator,
    P: Plant,
    S: Specimen,
    Sn: Sensor,
{
    /// Builds the loop for up to `steps` samples of period `dt_s`; `dof_labels` name the
    /// substructure's DOFs in the recorder columns.
    pub fn new(
        components: Components<N, C, L, K, P, S, Sn>,
        limits: Limits,
        dt_s: f64,
        steps: usize,
        dof_labels: &[String],
    ) -> Self {
        let n = dof_labels.len();
        let mut channels = CHANNELS.to_vec();
        channels.extend((0..n).map(Channel::Displacement));
        channels.extend((0..n).map(Channel::AbsoluteAcceleration));
        channels.extend((0..n).map(Channel::Velocity));
        Self {
            c: components,
            motion_source: MotionSource::Specimen,
            last_target: InterfaceTarget::default(),
            limits,
            dt_s,
            step: 0,
            plant_output: PlantOutput::default(),
            specimen_force_n: 0.0,
            command: 0.0,
            recorder: Recorder::new(&channels, dof_labels, steps),
        }
    }

    /// Chooses where the controller's velocity and acceleration come from (default: the
    /// specimen).
    #[must_use]
    pub fn with_motion_source(mut self, source: MotionSource) -> Self {
        self.motion_source = source;
        self
    }

    /// Consumes the loop, returning its recorder.
    pub fn into_recorder(self) -> Recorder {
        self.recorder
    }

    /// The components (for inspecting final states).
    pub fn components(&self) -> &Components<N, C, L, K, P, S, Sn> {
        &self.c
    }

    /// Runs one step under ground acceleration `ag` (m/s²); returns a trip if an interlock
    /// fired (the step is recorded either way).
    #[inline]
    fn step(&mut self, ag: f64) -> Option<Trip> {
        let t = self.step as f64 * self.dt_s;
        let c = &mut self.c;
        // 1. Sensors.
        let x_m = c.sensors.displacement.process(self.plant_output.displacement_m);
        let (v_true, a_true) = match self.motion_source {
            MotionSource::Specimen => {
                (self.plant_output.velocity_m_per_s, self.plant_output.acceleration_m_per_s2)
            }
            MotionSource::Structure => {
                (self.last_target.velocity_m_per_s, self.last_target.acceleration_m_per_s2)
            }
        };
        let v_m = c.sensors.velocity.process(v_true);
        let a_m = c.sensors.acceleration.process(a_true);
        let f_m = c.sensors.force.process(self.specimen_force_n);
        // 2. Controller and tracking law.
        let f_d = c.controller.process(Measurement::device(x_m, v_m, a_m, f_m));
        let current = c.specimen.coil_current_a();
        self.command = c.tracking_law.process(TrackingInput {
            desired_force_n: f_d,
            measured_force_n: f_m,
            velocity_m_per_s: v_m,
            coil_current_a: current,
        });
        // 3. Numerical substructure.
        let target = c
            .substructure
            .process(SubstructureInput { ground_acceleration_m_per_s2: ag, specimen_force_n: f_m });
        self.last_target = target;
        // 4. Compensator.
        let u = c.compensator.process(CompensatorInput {
            target_m: target.displacement_m,
            target_velocity_m_per_s: target.velocity_m_per_s,
            target_acceleration_m_per_s2: target.acceleration_m_per_s2,
            measured_m: x_m,
        });
        // 5. Plant, loaded by the specimen force of the previous step.
        self.plant_output =
            c.plant.process(PlantInput { command_m: u, reaction_force_n: self.specimen_force_n });
        // 6. Specimen.
        self.specimen_force_n = c.specimen.process(DeviceInput {
            displacement_m: self.plant_output.displacement_m,
            velocity_m_per_s: self.plant_output.velocity_m_per_s,
            command: self.command,
        });
        // 7. Record.
        let head = [
            t,
            ag,
            target.displacement_m,
            u,
            self.plant_output.displacement_m,
            self.plant_output.velocity_m_per_s,
            f_d,
            f_m,
            self.specimen_force_n,
            self.command,
            current,
            c.controller.probe(),
        ];
        self.recorder.record_parts(&[
            &head,
            c.substructure.displacements_m(),
            c.substructure.absolute_accelerations_m_per_s2(),
            c.substructure.velocities_m_per_s(),
        ]);
        self.step += 1;
        self.check(t, &target, u, [x_m, v_m, a_m, f_m])
    }

    /// The interlocks after a step; `readings` are the step's displacement, velocity,
    /// acceleration and force sensor readings.
    fn check(&self, t: f64, target: &InterfaceTarget, u: f64, readings: [f64; 4]) -> Option<Trip> {
        let c = &self.c;
        StepSignals {
            readings,
            actuator_command_m: u,
            device_command: self.command,
            specimen_force_n: self.specimen_force_n,
            substructure_displacement_m: largest_magnitude(c.substructure.displacements_m()),
            target_displacement_m: target.displacement_m,
            actuator_displacement_m: self.plant_output.displacement_m,
            actuator_velocity_m_per_s: self.plant_output.velocity_m_per_s,
            plant: c.plant.status(),
            specimen: c.specimen.status(),
        }
        .first_trip(&self.limits, t)
    }
}

impl<N, C, L, K, P, S, Sn> Process<f64, Option<Trip>> for HybridSimulation<N, C, L, K, P, S, Sn>
where
    N: NumericalSubstructure,
    C: Controller<f64> + ControllerProbe,
    L: TrackingLaw<f64>,
    K: Compensator,
    P: Plant,
    S: Specimen,
    Sn: Sensor,
{
    #[inline]
    fn process(&mut self, ground_acceleration_m_per_s2: f64) -> Option<Trip> {
        self.step(ground_acceleration_m_per_s2)
    }
}

impl<N, C, L, K, P, S, Sn> FixedStepLoop for HybridSimulation<N, C, L, K, P, S, Sn>
where
    N: NumericalSubstructure,
    C: Controller<f64> + ControllerProbe,
    L: TrackingLaw<f64>,
    K: Compensator,
    P: Plant,
    S: Specimen,
    Sn: Sensor,
{
    fn dt_s(&self) -> f64 {
        self.dt_s
    }

    fn recorder(&self) -> &Recorder {
        &self.recorder
    }
}
