//! The numerical loop of the loop family ([`crate::fixed_step`]): a structure with devices and
//! controllers and no transfer system, a [`ControlledStructure`] stepped under the ground
//! acceleration.
//!
//! One `process(ẍ_g(t_k))`:
//! 1. every element reads the motion across its link at the current state `z_k` (the
//!    acceleration with the previous step's inputs held) and returns its force `f_k`;
//! 2. the absolute accelerations at `t_k` are formed with `ẍ_g(t_k)` and `f_k`, and sample `k`
//!    (time `t_k = kΔt`, ground acceleration, per-DOF displacement, velocity and absolute
//!    acceleration at `t_k`, per-element force and, where the element has them, desired force and
//!    command) goes into the preallocated recorder;
//! 3. the interlocks are checked on that sample (non-finite values, divergence of the structure,
//!    device stroke); on a trip the loop returns it without advancing;
//! 4. the structure advances to `t_{k+1}` with `ẍ_g(t_k)` and `f_k` held (explicit one-step
//!    coupling, as the RTHS loop couples its specimen: a device's force lags the motion by up to
//!    one step; linear dashpots and springs are folded into the integrator and do not lag).
//!
//! Row `k` is therefore the state at `t_k`, as the frequency-domain solver reports it, so the two
//! compare sample by sample. Everything is allocated in [`NumericalLoop::new`].

use rild_dsp::Process;

use crate::channel::Channel;
use crate::controlled::ControlledStructure;
use crate::element::LinkElement;
use crate::fixed_step::FixedStepLoop;
use crate::interlock::{CheckList as _, Checks, Limit, Limits, Trip};
use crate::recorder::Recorder;

/// The numerical loop; see the module docs for the order within a step.
pub struct NumericalLoop<E> {
    structure: ControlledStructure<E>,
    limits: Limits,
    dt_s: f64,
    step: usize,
    /// The elements' part of a recorder row.
    row: Vec<f64>,
    recorder: Recorder,
}

impl<E: LinkElement> NumericalLoop<E> {
    /// Builds the loop for up to `steps` samples at the structure's integration step. Limits
    /// read: `divergence_m` (any DOF displacement) and `specimen_stroke_m` (every element's
    /// drift); the actuator limits do not apply. An interface force, if the structure has one,
    /// stays zero.
    ///
    /// ```
    /// use rild_rths::controlled::ControlledStructure;
    /// use rild_rths::element::LinearElement;
    /// use rild_rths::fixed_step::{FixedStepLoop, Outcome};
    /// use rild_rths::interlock::Limits;
    /// use rild_rths::numerical::NumericalLoop;
    /// use rild_structures::{ElementKind, Scheme, Structure};
    /// let s = Structure::load("isolated-specimen-sdof").unwrap();
    /// let dashpot = LinearElement::new(ElementKind::Viscous { damping_n_s_per_m: 500.0 }).unwrap();
    /// let structure = ControlledStructure::new(&s, Scheme::Zoh, 0.01, vec![(0, dashpot)]).unwrap();
    /// let mut sim = NumericalLoop::new(structure, Limits::OFF, 100);
    /// assert_eq!(sim.run(&[1.0; 100], |_| {}), Outcome::Completed);
    /// assert_eq!(sim.recorder().len(), 100);
    /// ```
    pub fn new(structure: ControlledStructure<E>, limits: Limits, steps: usize) -> Self {
        let n = structure.dof_count();
        let mut channels = vec![Channel::Time, Channel::GroundAcceleration];
        channels.extend((0..n).map(Channel::Displacement));
        channels.extend((0..n).map(Channel::Velocity));
        channels.extend((0..n).map(Channel::AbsoluteAcceleration));
        let element_channels = structure.element_channels(0);
        let row = vec![0.0; element_channels.len()];
        channels.extend(element_channels);
        let recorder = Recorder::new(&channels, structure.dof_labels(), steps);
        Self { dt_s: structure.dt_s(), structure, limits, step: 0, row, recorder }
    }

    /// The structure and its elements (for inspecting final states).
    pub fn structure(&self) -> &ControlledStructure<E> {
        &self.structure
    }

    /// Sets the structure's external loads for the next step
    /// ([`ControlledStructure::set_loads`]; a structure built by
    /// [`ControlledStructure::with_loads`]). A non-finite load trips the next step's
    /// non-finite check.
    #[inline]
    pub fn set_loads(&mut self, loads_n: &[f64]) {
        self.structure.set_loads(loads_n);
    }

    /// Consumes the loop, returning its recorder.
    pub fn into_recorder(self) -> Recorder {
        self.recorder
    }

    #[inline]
    fn step(&mut self, ag: f64) -> Option<Trip> {
        let t = self.step as f64 * self.dt_s;
        let s = &mut self.structure;
        s.drive(ag);
        let written = s.write_element_row(&mut self.row);
        self.recorder.record_parts(&[
            &[t, ag],
            s.displacement_m(),
            s.velocity_m_per_s(),
            s.absolute_acceleration_m_per_s2(),
            &self.row[..written],
        ]);
        self.step += 1;
        let inputs = Checks {
            values: [
                (Limit::NonFinite, "ground acceleration", ag, f64::INFINITY),
                (Limit::NonFinite, "external load", s.largest_load_n(), f64::INFINITY),
            ],
            flags: [],
        };
        let trip = (inputs, s.checks(&self.limits, "structure displacement", 0)).first_trip(t);
        if trip.is_none() {
            s.advance(ag);
        }
        trip
    }
}

impl<E: LinkElement> Process<f64, Option<Trip>> for NumericalLoop<E> {
    #[inline]
    fn process(&mut self, ground_acceleration_m_per_s2: f64) -> Option<Trip> {
        self.step(ground_acceleration_m_per_s2)
    }
}

impl<E: LinkElement> FixedStepLoop for NumericalLoop<E> {
    fn dt_s(&self) -> f64 {
        self.dt_s
    }

    fn recorder(&self) -> &Recorder {
        &self.recorder
    }
}
