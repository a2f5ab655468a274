//! Test-only numerical substructure shared by the loop tests.

use rild_dsp::Process;
use rild_rths::hybrid::{InterfaceTarget, NumericalSubstructure, SubstructureInput};

/// SDOF isolated mass, Newmark average acceleration (unconditionally stable, second order).
pub struct Sdof {
    m: f64,
    c: f64,
    k: f64,
    dt: f64,
    x: [f64; 1],
    v: f64,
    a: f64,
    a_abs: [f64; 1],
}

impl Process<SubstructureInput, InterfaceTarget> for Sdof {
    fn process(&mut self, input: SubstructureInput) -> InterfaceTarget {
        let (m, c, k, h) = (self.m, self.c, self.k, self.dt);
        let p = -m * input.ground_acceleration_m_per_s2 - input.specimen_force_n;
        let k_eff = k + 2.0 * c / h + 4.0 * m / (h * h);
        let x0 = self.x[0];
        let rhs = p + m * (4.0 * x0 / (h * h) + 4.0 * self.v / h + self.a) + c * (2.0 * x0 / h + self.v);
        let x1 = rhs / k_eff;
        let v1 = 2.0 * (x1 - x0) / h - self.v;
        let a1 = 4.0 * (x1 - x0) / (h * h) - 4.0 * self.v / h - self.a;
        self.x[0] = x1;
        self.v = v1;
        self.a = a1;
        self.a_abs[0] = a1 + input.ground_acceleration_m_per_s2;
        InterfaceTarget { displacement_m: x1, velocity_m_per_s: v1, acceleration_m_per_s2: a1 }
    }
}

impl NumericalSubstructure for Sdof {
    fn dof_count(&self) -> usize {
        1
    }
    fn displacements_m(&self) -> &[f64] {
        &self.x
    }
    fn absolute_accelerations_m_per_s2(&self) -> &[f64] {
        &self.a_abs
    }
    fn velocities_m_per_s(&self) -> &[f64] {
        std::slice::from_ref(&self.v)
    }
}

impl Sdof {
    /// At rest: mass `m` (kg), damping `c` (N·s/m), stiffness `k` (N/m), step `dt` (s).
    pub fn new(m: f64, c: f64, k: f64, dt: f64) -> Self {
        Self { m, c, k, dt, x: [0.0], v: 0.0, a: 0.0, a_abs: [0.0] }
    }
}
