//! The numerical substructure of the actuator-RTHS scenarios: a linear structure integrated by
//! one of rild-structures' time integrators, with the specimen's force acting across one link
//! (the interface story).

use rild_dsp::Process;
use rild_structures::{ForceInput, Integrator, IntegratorConfig, Scheme, StepInput, Structure};

use crate::RthsError;
use crate::hybrid::{InterfaceTarget, NumericalSubstructure, SubstructureInput};

/// A linear structure with the specimen across link `interface`. The specimen force uses the
/// resisting-force convention (it pulls the link's upper DOF back when positive), exactly as
/// rild-structures' [`ForceInput::Link`] expects.
pub struct LinearSubstructure {
    integrator: Integrator,
    upper: usize,
    lower: Option<usize>,
    force: [f64; 1],
    force_scale: f64,
    influence: Vec<f64>,
    relative_acceleration: Vec<f64>,
    absolute_acceleration: Vec<f64>,
}

impl LinearSubstructure {
    /// Builds the integrator (`scheme` at step `dt_s`) for `structure` with the specimen across
    /// the link labelled `interface_story`.
    ///
    /// ```
    /// use rild_rths::substructure::LinearSubstructure;
    /// use rild_structures::{Scheme, Structure};
    /// let s = Structure::load("base-isolated-5story").unwrap();
    /// let sub = LinearSubstructure::new(&s, "0", Scheme::Zoh, 0.0005).unwrap();
    /// assert_eq!(rild_rths::hybrid::NumericalSubstructure::dof_count(&sub), 6);
    /// ```
    pub fn new(
        structure: &Structure,
        interface_story: &str,
        scheme: Scheme,
        dt_s: f64,
    ) -> Result<Self, RthsError> {
        let link = structure
            .link_index(interface_story)
            .map_err(|source| RthsError::Structure { context: "numerical substructure interface", source })?;
        let integrator =
            IntegratorConfig { scheme, dt_s, forces: vec![ForceInput::Link(link)], elements: vec![] }
                .build(structure)
                .map_err(|source| RthsError::Analysis { context: "numerical substructure", source })?;
        let l = &structure.links()[link];
        let n = structure.dof_count();
        Ok(Self {
            integrator,
            upper: l.upper,
            lower: l.lower,
            force: [0.0],
            force_scale: 1.0,
            influence: structure.influence().to_vec(),
            relative_acceleration: vec![0.0; n],
            absolute_acceleration: vec![0.0; n],
        })
    }

    /// Feeds back `scale` times the measured specimen force: `n` identical devices in parallel
    /// across the interface, one of them the physical specimen (they all see the same drift).
    ///
    /// ```
    /// use rild_rths::substructure::LinearSubstructure;
    /// let s = rild_structures::Structure::load("inter-story-isolated-14story").unwrap();
    /// let sub = LinearSubstructure::new(&s, "10", rild_structures::Scheme::Zoh, 0.0005).unwrap().with_force_scale(20.0);
    /// # let _ = sub;
    /// ```
    #[must_use]
    pub fn with_force_scale(mut self, scale: f64) -> Self {
        self.force_scale = scale;
        self
    }

    fn across(&self, v: &[f64]) -> f64 {
        v[self.upper] - self.lower.map_or(0.0, |i| v[i])
    }
}

impl Process<SubstructureInput, InterfaceTarget> for LinearSubstructure {
    #[inline]
    fn process(&mut self, input: SubstructureInput) -> InterfaceTarget {
        self.force[0] = self.force_scale * input.specimen_force_n;
        // Steps, and forms the accelerations at the new state with this step's inputs held
        // (what the next step starts from); the absolute ones add ιᵢ ẍ_g.
        self.integrator.process_with_acceleration(
            StepInput {
                ground_acceleration_m_per_s2: input.ground_acceleration_m_per_s2,
                forces_n: &self.force,
            },
            &mut self.relative_acceleration,
        );
        let ag = input.ground_acceleration_m_per_s2;
        for ((abs, rel), iota) in
            self.absolute_acceleration.iter_mut().zip(&self.relative_acceleration).zip(&self.influence)
        {
            *abs = rel + iota * ag;
        }
        InterfaceTarget {
            displacement_m: self.across(self.integrator.displacement_m()),
            velocity_m_per_s: self.across(self.integrator.velocity_m_per_s()),
            acceleration_m_per_s2: self.across(&self.relative_acceleration),
        }
    }
}

impl NumericalSubstructure for LinearSubstructure {
    fn dof_count(&self) -> usize {
        self.absolute_acceleration.len()
    }

    fn displacements_m(&self) -> &[f64] {
        self.integrator.displacement_m()
    }

    fn absolute_accelerations_m_per_s2(&self) -> &[f64] {
        &self.absolute_acceleration
    }

    fn velocities_m_per_s(&self) -> &[f64] {
        self.integrator.velocity_m_per_s()
    }
}
