//! The transfer system of the shake-table loop: a table asked to reproduce a target
//! acceleration while the specimen's base shear loads it.
//!
//! [`TableSystem`] is what the loop steps; [`ControlledTable`] composes a [`TableController`]
//! (target acceleration and measured table motion in, displacement command out) with any
//! `rild_devices::Plant` (the servo-hydraulic [`rild_devices::ShakeTable`]), and
//! [`PerfectTable`] reproduces its target exactly. Controllers here:
//! - [`TrackerController`]: any `rild_devices::AccelerationTracker`, e.g. the drift-free double
//!   integration of [`rild_devices::DoubleIntegratorTracker`], pure feed-forward of the target
//!   without compensation of the table (a pass-through) or with acceleration feedback;
//! - [`CompensatedTracker`]: the same double integration giving the target's displacement,
//!   velocity and acceleration, then any [`Compensator`], e.g. the inverse of an identified table
//!   model plus feedback on the displacement error ([`crate::compensator::ModelBasedFeedForward`]).

use rild_devices::{
    AccelerationTracker, DoubleIntegratorTracker, Plant, PlantInput, PlantOutput, Status, TrackingInput,
};
use rild_dsp::Process;

use crate::RthsError;
use crate::compensator::{Compensator, CompensatorInput};

/// What the table receives each step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TableInput {
    /// Acceleration the table should reproduce (m/s²).
    pub target_acceleration_m_per_s2: f64,
    /// Base shear the specimen exerts against the table's motion (N, resisting convention, as
    /// [`PlantInput::reaction_force_n`]), measured at the previous step.
    pub reaction_force_n: f64,
}

/// A table: target acceleration and reaction in, table motion out (its acceleration is what the
/// specimen rides on during the step).
pub trait TableSystem: Process<TableInput, PlantOutput> {
    /// The displacement command of the last step (m).
    fn command_m(&self) -> f64;
    /// The table model's latched range flags.
    fn status(&self) -> Status;
}

/// A table that reproduces its target exactly: its acceleration over each step is the target,
/// and its displacement and velocity integrate that held acceleration. The output is the motion
/// at the start of the step with the acceleration held over it; the command is the displacement
/// a perfect displacement-controlled table would be sent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PerfectTable {
    dt_s: f64,
    displacement_m: f64,
    velocity_m_per_s: f64,
}

impl PerfectTable {
    /// At rest, for step `dt_s`.
    ///
    /// ```
    /// use rild_dsp::Process;
    /// use rild_rths::table::{PerfectTable, TableInput};
    /// let mut t = PerfectTable::new(0.01).unwrap();
    /// let out = t.process(TableInput { target_acceleration_m_per_s2: 2.0, reaction_force_n: 1e3 });
    /// assert_eq!(out.acceleration_m_per_s2, 2.0);
    /// ```
    pub fn new(dt_s: f64) -> Result<Self, RthsError> {
        if dt_s.is_finite() && dt_s > 0.0 {
            Ok(Self { dt_s, displacement_m: 0.0, velocity_m_per_s: 0.0 })
        } else {
            Err(RthsError::Parameter {
                parameter: "dt_s",
                value: dt_s,
                reason: "must be finite and positive",
            })
        }
    }
}

impl Process<TableInput, PlantOutput> for PerfectTable {
    #[inline]
    fn process(&mut self, input: TableInput) -> PlantOutput {
        let a = input.target_acceleration_m_per_s2;
        let out = PlantOutput {
            displacement_m: self.displacement_m,
            velocity_m_per_s: self.velocity_m_per_s,
            acceleration_m_per_s2: a,
        };
        let h = self.dt_s;
        self.displacement_m += h * self.velocity_m_per_s + 0.5 * h * h * a;
        self.velocity_m_per_s += h * a;
        out
    }
}

impl TableSystem for PerfectTable {
    fn command_m(&self) -> f64 {
        self.displacement_m
    }

    fn status(&self) -> Status {
        Status::default()
    }
}

/// What a table controller sees each step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TableControlInput {
    /// Acceleration the table should reproduce (m/s²).
    pub target_acceleration_m_per_s2: f64,
    /// The table motion measured at the previous step.
    pub measured: PlantOutput,
}

/// A table controller: [`TableControlInput`] in, displacement command (m) out.
pub trait TableController: Process<TableControlInput, f64> {
    /// A short description for tables and summaries.
    fn describe(&self) -> String;
}

/// Any `rild_devices::AccelerationTracker` as a table controller (it reads the target and the
/// measured acceleration).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackerController<A>(pub A);

impl<A: AccelerationTracker> Process<TableControlInput, f64> for TrackerController<A> {
    #[inline]
    fn process(&mut self, x: TableControlInput) -> f64 {
        self.0.process(TrackingInput {
            target_acceleration_m_per_s2: x.target_acceleration_m_per_s2,
            measured_acceleration_m_per_s2: x.measured.acceleration_m_per_s2,
        })
    }
}

impl<A: AccelerationTracker> TableController for TrackerController<A> {
    fn describe(&self) -> String {
        "acceleration tracker".to_owned()
    }
}

/// Drift-free double integration of the target (a [`DoubleIntegratorTracker`]), whose exact
/// displacement, velocity and acceleration feed a [`Compensator`] with the measured table
/// displacement: with [`crate::compensator::ModelBasedFeedForward`] the command is the inverse of
/// the table model applied to the target plus feedback on the displacement error.
#[derive(Clone, Copy, Debug)]
pub struct CompensatedTracker<K> {
    tracker: DoubleIntegratorTracker,
    compensator: K,
}

impl<K: Compensator> CompensatedTracker<K> {
    /// Composes `tracker` (its own acceleration feedback should be off: the compensator closes
    /// the loop) with `compensator`.
    ///
    /// ```
    /// use rild_devices::DoubleIntegratorTrackerConfig;
    /// use rild_rths::compensator::PassThrough;
    /// use rild_rths::table::{CompensatedTracker, TableController};
    /// let tracker = DoubleIntegratorTrackerConfig::default().build(0.001).unwrap();
    /// let c = CompensatedTracker::new(tracker, PassThrough);
    /// assert_eq!(c.describe(), "double integrator + none");
    /// ```
    pub fn new(tracker: DoubleIntegratorTracker, compensator: K) -> Self {
        Self { tracker, compensator }
    }
}

impl<K: Compensator> Process<TableControlInput, f64> for CompensatedTracker<K> {
    #[inline]
    fn process(&mut self, x: TableControlInput) -> f64 {
        self.tracker.process(TrackingInput {
            target_acceleration_m_per_s2: x.target_acceleration_m_per_s2,
            measured_acceleration_m_per_s2: x.measured.acceleration_m_per_s2,
        });
        let [target_m, target_velocity_m_per_s, target_acceleration_m_per_s2] = self.tracker.command_motion();
        self.compensator.process(CompensatorInput {
            target_m,
            target_velocity_m_per_s,
            target_acceleration_m_per_s2,
            measured_m: x.measured.displacement_m,
        })
    }
}

impl<K: Compensator> TableController for CompensatedTracker<K> {
    fn describe(&self) -> String {
        format!("double integrator + {}", self.compensator.describe())
    }
}

/// A table controller driving a table plant. The controller reads the plant's motion of the
/// previous step (perfect table sensors); the plant is loaded by the specimen's base shear.
#[derive(Clone, Debug)]
pub struct ControlledTable<C, P> {
    controller: C,
    plant: P,
    measured: PlantOutput,
    command_m: f64,
}

impl<C: TableController, P: Plant> ControlledTable<C, P> {
    /// Composes `controller` and `plant`, both at rest.
    ///
    /// ```
    /// use rild_devices::{DoubleIntegratorTrackerConfig, ShakeTableConfig};
    /// use rild_dsp::Process;
    /// use rild_rths::table::{ControlledTable, TableInput, TrackerController};
    /// let dt = 0.001;
    /// let tracker = TrackerController(DoubleIntegratorTrackerConfig::default().build(dt).unwrap());
    /// let mut table = ControlledTable::new(tracker, ShakeTableConfig::default().build(dt).unwrap());
    /// let out = table.process(TableInput { target_acceleration_m_per_s2: 1.0, reaction_force_n: 0.0 });
    /// assert!(out.acceleration_m_per_s2.is_finite());
    /// ```
    pub fn new(controller: C, plant: P) -> Self {
        Self { controller, plant, measured: PlantOutput::default(), command_m: 0.0 }
    }

    /// The controller.
    pub fn controller(&self) -> &C {
        &self.controller
    }

    /// The plant.
    pub fn plant(&self) -> &P {
        &self.plant
    }
}

impl<C: TableController, P: Plant> Process<TableInput, PlantOutput> for ControlledTable<C, P> {
    #[inline]
    fn process(&mut self, input: TableInput) -> PlantOutput {
        self.command_m = self.controller.process(TableControlInput {
            target_acceleration_m_per_s2: input.target_acceleration_m_per_s2,
            measured: self.measured,
        });
        self.measured = self
            .plant
            .process(PlantInput { command_m: self.command_m, reaction_force_n: input.reaction_force_n });
        self.measured
    }
}

impl<C: TableController, P: Plant> TableSystem for ControlledTable<C, P> {
    fn command_m(&self) -> f64 {
        self.command_m
    }

    fn status(&self) -> Status {
        self.plant.status()
    }
}
