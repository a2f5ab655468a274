//! The benchmark's numerical substructure (and its full reference structure): a 3-DOF linear
//! structure in state space, integrated by classical RK4 at the loop rate.
//!
//! This is a small allocation-free RK4 for 6 states and 2 inputs, kept here because
//! rild-structures exports no integrator for a state space with inputs `[ẍ_g, f_e]`.

use rild_dsp::Process;

use super::cases::{Matrix3, Partition};
use rild_rths::RthsError;

/// `ż = A z + B u` with `z = [x₁, x₂, x₃, ẋ₁, ẋ₂, ẋ₃]` (m, m/s; displacements relative to the
/// ground, floor 1 first) and `u = [ẍ_g (m/s²), f_e (N)]`, from
/// `M_n ẍ + C_n ẋ + K_n x = −M ι ẍ_g − e₁ f_e`.
///
/// `f_e` is the specimen's resisting force on floor 1 (load-cell convention). The ground term
/// carries the *reference* mass `M`, not `M_n`: the actuator imposes the relative motion on
/// the specimen, so the specimen's inertia to the ground acceleration, `m_e ẍ_g`, belongs to
/// the numerical side. With perfect tracking (`f_e = m_e ẍ₁ + c_e ẋ₁ + k_e x₁`) the
/// partitioned equation is then exactly the reference one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StateSpace {
    a: [[f64; 6]; 6],
    b: [[f64; 2]; 6],
}

impl StateSpace {
    /// `M ẍ + C ẋ + K x = −M_g ι ẍ_g − e₁ f_e` (`ι` = ones). `with_specimen_force = false`
    /// drops the force input (the full reference structure).
    ///
    /// ```
    /// use rild_studies::benchmark::substructure::StateSpace;
    /// let i = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    /// let ss = StateSpace::new(&i, &[[0.0; 3]; 3], &i, &i, true).unwrap();
    /// assert_eq!(ss.derivative(&[0.0; 6], [1.0, 0.0])[3], -1.0);
    /// ```
    pub fn new(
        mass_kg: &Matrix3,
        damping_n_s_per_m: &Matrix3,
        stiffness_n_per_m: &Matrix3,
        ground_mass_kg: &Matrix3,
        with_specimen_force: bool,
    ) -> Result<Self, RthsError> {
        let inv = inverse(mass_kg).ok_or(RthsError::Parameter {
            parameter: "substructure.mass_kg",
            value: mass_kg[0][0],
            reason: "mass matrix must be invertible",
        })?;
        let mut a = [[0.0; 6]; 6];
        let mut b = [[0.0; 2]; 6];
        for i in 0..3 {
            a[i][i + 3] = 1.0;
            for j in 0..3 {
                a[i + 3][j] = -(0..3).map(|k| inv[i][k] * stiffness_n_per_m[k][j]).sum::<f64>();
                a[i + 3][j + 3] = -(0..3).map(|k| inv[i][k] * damping_n_s_per_m[k][j]).sum::<f64>();
            }
            // −M⁻¹ M_g ι.
            b[i + 3][0] = -(0..3).map(|k| inv[i][k] * ground_mass_kg[k].iter().sum::<f64>()).sum::<f64>();
            if with_specimen_force {
                b[i + 3][1] = -inv[i][0];
            }
        }
        if a.iter().flatten().chain(b.iter().flatten()).any(|v| !v.is_finite()) {
            return Err(RthsError::Parameter {
                parameter: "substructure",
                value: f64::NAN,
                reason: "state-space matrices are not finite",
            });
        }
        Ok(Self { a, b })
    }

    /// The numerical substructure of a partitioned case (ground term on the reference mass
    /// `reference_mass_kg`).
    pub fn numerical(partition: &Partition, reference_mass_kg: &Matrix3) -> Result<Self, RthsError> {
        Self::new(
            &partition.mass_kg,
            &partition.damping_n_s_per_m,
            &partition.stiffness_n_per_m,
            reference_mass_kg,
            true,
        )
    }

    /// `ż = A z + B u`.
    #[inline]
    pub fn derivative(&self, z: &[f64; 6], u: [f64; 2]) -> [f64; 6] {
        let mut d = [0.0; 6];
        for (i, di) in d.iter_mut().enumerate() {
            let row = &self.a[i];
            *di = row[0] * z[0]
                + row[1] * z[1]
                + row[2] * z[2]
                + row[3] * z[3]
                + row[4] * z[4]
                + row[5] * z[5]
                + self.b[i][0] * u[0]
                + self.b[i][1] * u[1];
        }
        d
    }

    /// Matrices `(A, B)`.
    pub fn matrices(&self) -> ([[f64; 6]; 6], [[f64; 2]; 6]) {
        (self.a, self.b)
    }
}

/// A [`StateSpace`] advanced by classical RK4 with the input held over each step.
///
/// `process(u)` advances the state from `t_k` to `t_{k+1}` with `u = [ẍ_g, f_e]` held and
/// returns the new state. Holding the inputs is what a discrete block sampled at the loop rate
/// gives: both reach the integrator as sample-and-hold signals.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rk4 {
    model: StateSpace,
    dt_s: f64,
    z: [f64; 6],
}

impl Rk4 {
    /// At rest, step `dt_s` (1/4096 s in the benchmark).
    ///
    /// ```
    /// use rild_dsp::Process;
    /// use rild_studies::benchmark::substructure::{Rk4, StateSpace};
    /// let i = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    /// let ss = StateSpace::new(&i, &[[0.0; 3]; 3], &i, &i, false).unwrap();
    /// let mut rk = Rk4::new(ss, 1e-3).unwrap();
    /// let z = rk.process([1.0, 0.0]);
    /// assert!((z[0] + 0.5e-6).abs() < 1e-12); // x ≈ −t²/2 under a unit ground acceleration
    /// ```
    pub fn new(model: StateSpace, dt_s: f64) -> Result<Self, RthsError> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(RthsError::Parameter { parameter: "dt_s", value: dt_s, reason: "must be positive" });
        }
        Ok(Self { model, dt_s, z: [0.0; 6] })
    }

    /// Current state `[x₁, x₂, x₃, ẋ₁, ẋ₂, ẋ₃]`.
    pub fn state(&self) -> [f64; 6] {
        self.z
    }

    /// The model.
    pub fn model(&self) -> &StateSpace {
        &self.model
    }

    /// Returns to rest.
    pub fn reset(&mut self) {
        self.z = [0.0; 6];
    }
}

impl Process<[f64; 2], [f64; 6]> for Rk4 {
    #[inline]
    fn process(&mut self, u: [f64; 2]) -> [f64; 6] {
        let h = self.dt_s;
        let z = self.z;
        let add = |s: f64, k: &[f64; 6]| core::array::from_fn::<f64, 6, _>(|i| z[i] + s * k[i]);
        let k1 = self.model.derivative(&z, u);
        let k2 = self.model.derivative(&add(0.5 * h, &k1), u);
        let k3 = self.model.derivative(&add(0.5 * h, &k2), u);
        let k4 = self.model.derivative(&add(h, &k3), u);
        for i in 0..6 {
            self.z[i] = z[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        self.z
    }
}

fn inverse(m: &Matrix3) -> Option<Matrix3> {
    let c = |i: usize, j: usize| {
        let (r0, r1) = ((i + 1) % 3, (i + 2) % 3);
        let (c0, c1) = ((j + 1) % 3, (j + 2) % 3);
        m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0]
    };
    let det = m[0][0] * c(0, 0) + m[0][1] * c(0, 1) + m[0][2] * c(0, 2);
    if !(det.is_finite() && det != 0.0) {
        return None;
    }
    let mut inv = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            // The cyclic cofactor already carries its sign; the inverse is the transpose.
            inv[j][i] = c(i, j) / det;
        }
    }
    Some(inv)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_of_a_full_matrix() {
        let m = [[4.0, 1.0, -2.0], [1.0, 2.0, 0.5], [-2.0, 0.5, 3.0]];
        let inv = inverse(&m).unwrap();
        let p = super::super::cases::matmul(&m, &inv);
        for (i, row) in p.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                assert!((v - if i == j { 1.0 } else { 0.0 }).abs() < 1e-14);
            }
        }
    }
}
