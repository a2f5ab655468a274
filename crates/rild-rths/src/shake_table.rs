//! The shake-table loop of the loop family ([`crate::fixed_step`]): a physical specimen (a
//! structure carrying devices, simulated by a [`ControlledStructure`]) rides on a table
//! ([`TableSystem`]) that is asked to reproduce a target acceleration. The target is
//! ([`TableTarget`]):
//! - the record's ground acceleration (a shake-table test), or
//! - the absolute acceleration of the interface DOF of a numerical substructure (the lower
//!   floors) integrated under the ground motion and the specimen's measured base shear (dynamic
//!   substructuring, e.g. an isolated superstructure on a table under a numerical building).
//!
//! One `process(ẍ_g(t_k))`:
//! 1. substructure (if any): the interface force is the base shear of the previous step
//!    (`−V_{k−1}` on the interface DOF: it is measured after the table moved), its elements act,
//!    and the interface DOF's absolute acceleration at `t_k` is the table's target;
//! 2. the table advances under the target and the reaction `V_{k−1}`;
//! 3. the specimen's elements act on its state at `t_k`, and its absolute accelerations and base
//!    shear `V_k = ιᵀM ẍ_abs` are formed with the table's acceleration;
//! 4. the sample is recorded: time, ground and table target accelerations, the table's
//!    acceleration, displacement, velocity and command, the base shear, then per DOF
//!    (substructure DOFs first, then the specimen's, relative to the table and labelled
//!    `specimen_…`) displacement, velocity and absolute acceleration, then per element
//!    (substructure's first) force, desired force and command;
//! 5. the interlocks are checked (non-finite values, table stroke, velocity and acceleration and
//!    the table model's flags, divergence of either structure, device stroke); on a trip the
//!    loop returns it without advancing the structures;
//! 6. both structures advance to `t_{k+1}` with their inputs held.
//!
//! **Coupling and its stability.** The specimen's base shear `V = ιᵀM ẍ_abs` is its first
//! story's force (spring, dashpot and devices across it); it depends on the specimen's state,
//! not instantaneously on the table's acceleration, so a specimen heavier than the interface
//! floor is no obstacle. But it reaches the substructure one step late, and a restoring force
//! `k_s·x(t − Δt)` is `k_s·x − k_sΔt·ẋ`: negative damping `k_sΔt` across the interface, as a delayed
//! actuator gives (`tests/instability.rs`). The loop is stable while the damping there exceeds
//! it; a stiff specimen needs a smaller step (`tests/shake_table.rs` provokes both cases).

use rild_devices::PlantOutput;
use rild_dsp::Process;

use crate::RthsError;
use crate::channel::Channel;
use crate::controlled::ControlledStructure;
use crate::element::LinkElement;
use crate::fixed_step::FixedStepLoop;
use crate::interlock::{CheckList as _, Limits, Trip};
use crate::recorder::Recorder;
use crate::table::{TableInput, TableSystem};
pub use crate::table_checks::TableLimits;
use crate::table_checks::TableSignals;

/// Where the table's target acceleration comes from.
#[allow(
    clippy::large_enum_variant,
    reason = "built once and consumed by `ShakeTableLoop::new`; boxing would only add noise at the call site"
)]
pub enum TableTarget<E> {
    /// A shake-table test: the record's ground acceleration.
    Ground,
    /// Dynamic substructuring: the absolute acceleration of the interface DOF of this numerical
    /// substructure (built by [`ControlledStructure::with_interface`]), which carries the
    /// specimen's base shear.
    Substructure(ControlledStructure<E>),
}

/// The numerical substructure and its interface DOF.
struct Substructure<E> {
    structure: ControlledStructure<E>,
    interface: usize,
}

/// The shake-table loop; see the module docs for the order within a step.
pub struct ShakeTableLoop<T, E> {
    table: T,
    specimen: ControlledStructure<E>,
    substructure: Option<Substructure<E>>,
    limits: Limits,
    table_limits: TableLimits,
    dt_s: f64,
    step: usize,
    /// The specimen's base shear of the previous step (N): the table's reaction, and minus the
    /// force on the substructure's interface DOF.
    reaction_n: f64,
    /// The elements' part of a recorder row.
    row: Vec<f64>,
    recorder: Recorder,
}

impl<T: TableSystem, E: LinkElement> ShakeTableLoop<T, E> {
    /// Builds the loop for up to `steps` samples at the specimen's integration step. Limits read:
    /// `divergence_m` (either structure), `specimen_stroke_m` (every element's drift) and
    /// `table_limits`; the table model's own flags trip as well. The substructure must have the
    /// specimen's step and an interface DOF.
    ///
    /// ```
    /// use rild_rths::controlled::ControlledStructure;
    /// use rild_rths::element::LinearElement;
    /// use rild_rths::fixed_step::{FixedStepLoop, Outcome};
    /// use rild_rths::interlock::Limits;
    /// use rild_rths::shake_table::{ShakeTableLoop, TableLimits, TableTarget};
    /// use rild_rths::table::PerfectTable;
    /// use rild_structures::{Scheme, Structure};
    /// let s = Structure::load("isolated-specimen-sdof").unwrap();
    /// let specimen = ControlledStructure::<LinearElement>::new(&s, Scheme::Zoh, 0.01, vec![]).unwrap();
    /// let table = PerfectTable::new(0.01).unwrap();
    /// let mut sim =
    ///     ShakeTableLoop::new(table, specimen, TableTarget::Ground, Limits::OFF, TableLimits::OFF, 100).unwrap();
    /// assert_eq!(sim.run(&[0.5; 100], |_| {}), Outcome::Completed);
    /// assert_eq!(sim.recorder().names()[8], "x_specimen_1_m");
    /// ```
    pub fn new(
        table: T,
        specimen: ControlledStructure<E>,
        target: TableTarget<E>,
        limits: Limits,
        table_limits: TableLimits,
        steps: usize,
    ) -> Result<Self, RthsError> {
        let dt_s = specimen.dt_s();
        let substructure = match target {
            TableTarget::Ground => None,
            TableTarget::Substructure(structure) => {
                let interface = structure.interface_dof().ok_or_else(|| RthsError::Component {
                    component: "shake-table loop",
                    message: "the numerical substructure has no interface DOF (build it with \
                              ControlledStructure::with_interface)"
                        .to_owned(),
                })?;
                if (structure.dt_s() - dt_s).abs() > 1e-12 * dt_s {
                    return Err(RthsError::Parameter {
                        parameter: "substructure dt_s",
                        value: structure.dt_s(),
                        reason: "must equal the specimen's integration step",
                    });
                }
                Some(Substructure { structure, interface })
            }
        };
        let mut channels = vec![
            Channel::Time,
            Channel::GroundAcceleration,
            Channel::TableTargetAcceleration,
            Channel::TableAcceleration,
            Channel::TableDisplacement,
            Channel::TableVelocity,
            Channel::TransferCommand,
            Channel::BaseShear,
        ];
        let mut labels = Vec::new();
        let mut elements = 0;
        let mut element_channels = Vec::new();
        for (s, prefix) in substructure.iter().map(|s| (&s.structure, "")).chain([(&specimen, "specimen_")]) {
            let dofs = labels.len()..labels.len() + s.dof_count();
            channels.extend(dofs.clone().map(Channel::Displacement));
            channels.extend(dofs.clone().map(Channel::Velocity));
            channels.extend(dofs.map(Channel::AbsoluteAcceleration));
            labels.extend(s.dof_labels().iter().map(|l| format!("{prefix}{l}")));
            element_channels.extend(s.element_channels(elements));
            elements += s.element_count();
        }
        let row = vec![0.0; element_channels.len()];
        channels.extend(element_channels);
        let recorder = Recorder::new(&channels, &labels, steps);
        Ok(Self {
            table,
            specimen,
            substructure,
            limits,
            table_limits,
            dt_s,
            step: 0,
            reaction_n: 0.0,
            row,
            recorder,
        })
    }

    /// The recorder's DOF index of the specimen's DOF `i` (after the substructure's DOFs).
    pub fn specimen_dof(&self, i: usize) -> usize {
        self.substructure.as_ref().map_or(0, |s| s.structure.dof_count()) + i
    }

    /// The recorder's element index of the specimen's element `i`.
    pub fn specimen_element(&self, i: usize) -> usize {
        self.substructure.as_ref().map_or(0, |s| s.structure.element_count()) + i
    }

    /// The specimen.
    pub fn specimen(&self) -> &ControlledStructure<E> {
        &self.specimen
    }

    /// The numerical substructure, if the target is one.
    pub fn substructure(&self) -> Option<&ControlledStructure<E>> {
        self.substructure.as_ref().map(|s| &s.structure)
    }

    /// The table.
    pub fn table(&self) -> &T {
        &self.table
    }

    /// Consumes the loop, returning its recorder.
    pub fn into_recorder(self) -> Recorder {
        self.recorder
    }

    #[inline]
    fn step(&mut self, ag: f64) -> Option<Trip> {
        let t = self.step as f64 * self.dt_s;
        let target = match &mut self.substructure {
            None => ag,
            Some(sub) => {
                sub.structure.set_interface_force(-self.reaction_n);
                sub.structure.drive(ag);
                sub.structure.absolute_acceleration_m_per_s2().get(sub.interface).copied().unwrap_or(f64::NAN)
            }
        };
        let table = self
            .table
            .process(TableInput { target_acceleration_m_per_s2: target, reaction_force_n: self.reaction_n });
        let a_table = table.acceleration_m_per_s2;
        self.specimen.drive(a_table);
        let base_shear = self.specimen.base_shear_n();
        let command = self.table.command_m();
        self.record(t, ag, target, &table, command, base_shear);
        self.step += 1;
        let trip = self.check(t, ag, target, &table, command, base_shear);
        if trip.is_none() {
            if let Some(sub) = &mut self.substructure {
                sub.structure.advance(ag);
            }
            self.specimen.advance(a_table);
            self.reaction_n = base_shear;
        }
        trip
    }

    fn record(&mut self, t: f64, ag: f64, target: f64, table: &PlantOutput, command: f64, base_shear: f64) {
        let head = [
            t,
            ag,
            target,
            table.acceleration_m_per_s2,
            table.displacement_m,
            table.velocity_m_per_s,
            command,
            base_shear,
        ];
        let empty: &[f64] = &[];
        let (mut written, sub) = match &self.substructure {
            Some(sub) => {
                let s = &sub.structure;
                let parts = [s.displacement_m(), s.velocity_m_per_s(), s.absolute_acceleration_m_per_s2()];
                (s.write_element_row(&mut self.row), parts)
            }
            None => (0, [empty; 3]),
        };
        let spec = &self.specimen;
        written += spec.write_element_row(self.row.get_mut(written..).unwrap_or_default());
        self.recorder.record_parts(&[
            &head,
            sub[0],
            sub[1],
            sub[2],
            spec.displacement_m(),
            spec.velocity_m_per_s(),
            spec.absolute_acceleration_m_per_s2(),
            &self.row[..written],
        ]);
    }

    /// The table's checks ([`TableSignals::checks`]), then the substructure's and the
    /// specimen's ([`ControlledStructure::checks`]), in that order.
    fn check(
        &self,
        t: f64,
        ag: f64,
        target: f64,
        table: &PlantOutput,
        command: f64,
        base_shear: f64,
    ) -> Option<Trip> {
        let signals = TableSignals {
            ground_m_per_s2: ag,
            target_m_per_s2: target,
            command,
            base_shear_n: base_shear,
            table: *table,
            status: self.table.status(),
        };
        let substructure = self
            .substructure
            .as_ref()
            .map(|s| s.structure.checks(&self.limits, "numerical substructure displacement", 0));
        let offset = self.substructure.as_ref().map_or(0, |s| s.structure.element_count());
        let specimen = self.specimen.checks(&self.limits, "specimen displacement", offset);
        (signals.checks(&self.table_limits), (substructure, specimen)).first_trip(t)
    }
}

impl<T: TableSystem, E: LinkElement> Process<f64, Option<Trip>> for ShakeTableLoop<T, E> {
    #[inline]
    fn process(&mut self, ground_acceleration_m_per_s2: f64) -> Option<Trip> {
        self.step(ground_acceleration_m_per_s2)
    }
}

impl<T: TableSystem, E: LinkElement> FixedStepLoop for ShakeTableLoop<T, E> {
    fn dt_s(&self) -> f64 {
        self.dt_s
    }

    fn recorder(&self) -> &Recorder {
        &self.recorder
    }
}
