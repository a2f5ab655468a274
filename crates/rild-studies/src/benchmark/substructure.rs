//! The benchmark's numerical substructure: the partition's `M_n`, `C_n`, `K_n` integrated by
//! rild-structures' classical RK4 ([`Scheme::Rk4`]) at the loop rate, with the inputs held over
//! each step (what a discrete block sampled at the loop rate gives: both reach the integrator
//! as sample-and-hold signals).
//!
//! Its equation is `M_n ẍ + C_n ẋ + K_n x = −M ι ẍ_g − e₁ f_e` with `x = [x₁, x₂, x₃]`
//! relative to the ground (floor 1 first) and `f_e` the specimen's resisting force on floor 1
//! (load-cell convention). The ground term carries the *reference* mass `M`, not `M_n`: the
//! actuator imposes the relative motion on the specimen, so the specimen's inertia to the
//! ground acceleration, `m_e ẍ_g`, belongs to the numerical side. With perfect tracking
//! (`f_e = m_e ẍ₁ + c_e ẋ₁ + k_e x₁`) the partitioned equation is then exactly the reference
//! one.
//!
//! rild-structures integrates `M_n ẍ + C_n ẋ + K_n x = −M_n ι ẍ_g + G u`. Since
//! `M ι = M_n ι + m_e e₁`, the difference is one force on floor 1,
//! `u = −(f_e + m_e ẍ_g)` ([`ForceInput::Dof`] 0), so the shared integrator needs nothing
//! benchmark-specific.

use rild_dsp::Process;
use rild_structures::{ForceInput, Integrator, IntegratorConfig, Scheme, StepInput};

use super::cases::Partition;
use rild_rths::RthsError;

/// Number of floors (degrees of freedom) of the benchmark's structures.
pub const FLOORS: usize = 3;

/// The benchmark's numerical substructure, at rest when built.
///
/// `process([ẍ_g, f_e])` advances the state from `t_k` to `t_{k+1}` with the ground
/// acceleration `ẍ_g` (m/s²) and the specimen force `f_e` (N) held; it never allocates.
pub struct Substructure {
    integrator: Integrator,
    specimen_mass_kg: f64,
    force_n: [f64; 1],
    dof_labels: Vec<String>,
}

impl core::fmt::Debug for Substructure {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        // The integrator's coefficients are not worth printing; the state is.
        f.debug_struct("Substructure")
            .field("displacement_m", &self.displacement_m())
            .field("velocity_m_per_s", &self.velocity_m_per_s())
            .field("specimen_mass_kg", &self.specimen_mass_kg)
            .finish_non_exhaustive()
    }
}

impl Substructure {
    /// The numerical substructure of `partition`, stepped every `dt_s` (1/4096 s in the
    /// benchmark).
    ///
    /// ```
    /// use rild_studies::benchmark::cases::BuildingCase;
    /// use rild_studies::benchmark::substructure::Substructure;
    /// let case = BuildingCase::standard().unwrap().remove(0);
    /// let sub = Substructure::new(&case.partition().unwrap(), 1.0 / 4096.0).unwrap();
    /// // Floor 1 lost m_e to the specimen but still carries its inertia to the ground:
    /// // ẍ₁ = −m₁/(m₁ − m_e) under a unit ground acceleration, at rest.
    /// let a = sub.relative_acceleration_m_per_s2(1.0, 0.0);
    /// assert!((a[0] + 1000.0 / (1000.0 - 29.13)).abs() < 1e-12 && (a[2] + 1.0).abs() < 1e-12);
    /// ```
    pub fn new(partition: &Partition, dt_s: f64) -> Result<Self, RthsError> {
        let structure = partition.structure()?;
        let integrator = IntegratorConfig {
            scheme: Scheme::Rk4,
            dt_s,
            forces: vec![ForceInput::Dof(0)],
            elements: vec![],
        }
        .build(&structure)
        .map_err(|e| RthsError::Component { component: "numerical substructure", message: e.to_string() })?;
        Ok(Self {
            integrator,
            specimen_mass_kg: partition.specimen_mass_kg,
            force_n: [0.0],
            dof_labels: structure.dof_labels().to_vec(),
        })
    }

    /// The floors' labels (`1`, `2`, `3`), as recorder columns name them.
    pub fn dof_labels(&self) -> &[String] {
        &self.dof_labels
    }

    /// Displacements of floors 1–3 relative to the ground (m).
    pub fn displacement_m(&self) -> &[f64] {
        self.integrator.displacement_m()
    }

    /// Velocities of floors 1–3 relative to the ground (m/s).
    pub fn velocity_m_per_s(&self) -> &[f64] {
        self.integrator.velocity_m_per_s()
    }

    /// Relative accelerations of floors 1–3 (m/s²) from the equation of motion at the current
    /// state under ground acceleration `ground_m_per_s2` and specimen force `specimen_force_n`,
    /// without stepping: the derivative the next step starts from.
    pub fn relative_acceleration_m_per_s2(
        &self,
        ground_m_per_s2: f64,
        specimen_force_n: f64,
    ) -> [f64; FLOORS] {
        let mut a = [0.0; FLOORS];
        self.integrator.absolute_acceleration_with_input_into(
            ground_m_per_s2,
            &[self.floor_force_n(ground_m_per_s2, specimen_force_n)],
            &mut a,
        );
        // Every floor's influence coefficient is 1, so relative = absolute − ẍ_g.
        a.map(|v| v - ground_m_per_s2)
    }

    /// Returns to rest.
    pub fn reset(&mut self) {
        self.integrator.reset();
    }

    /// The force on floor 1 that moves the ground term from `M_n` onto `M` and adds the
    /// specimen's resisting force (module docs).
    #[inline]
    fn floor_force_n(&self, ground_m_per_s2: f64, specimen_force_n: f64) -> f64 {
        -(specimen_force_n + self.specimen_mass_kg * ground_m_per_s2)
    }
}

impl Process<[f64; 2], ()> for Substructure {
    #[inline]
    fn process(&mut self, [ground_m_per_s2, specimen_force_n]: [f64; 2]) {
        self.force_n[0] = self.floor_force_n(ground_m_per_s2, specimen_force_n);
        self.integrator
            .process(StepInput { ground_acceleration_m_per_s2: ground_m_per_s2, forces_n: &self.force_n });
    }
}
