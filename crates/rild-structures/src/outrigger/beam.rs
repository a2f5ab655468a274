//! The clamped Euler–Bernoulli cantilever in cubic Hermite elements (docs/models.md H): the
//! element matrices, their assembly with the base clamped, and the shape functions that carry
//! nodal values to any height (floor outputs) and floor loads back to the nodes (consistent
//! loads). DOFs of node `i` (1-based, node 0 is the clamped base) are `2(i−1)` (lateral
//! displacement `w`, m) and `2(i−1)+1` (rotation `θ = w′`, rad).

use faer::Mat;

/// A uniform cantilever of `elements` equal Hermite elements.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cantilever {
    /// Height (m).
    pub height_m: f64,
    /// Bending stiffness `EI` (N·m²).
    pub bending_stiffness_n_m2: f64,
    /// Mass per unit height (kg/m).
    pub mass_kg_per_m: f64,
    /// Number of elements.
    pub elements: usize,
}

/// The closed-form `βₙL` of a clamped-free Euler–Bernoulli beam, roots of
/// `cos βL cosh βL = −1` (first three), to the five digits usually tabulated.
pub const CANTILEVER_BETA_L: [f64; 3] = [1.8751, 4.6941, 7.8548];

impl Cantilever {
    /// Element length (m).
    pub fn element_length_m(&self) -> f64 {
        self.height_m / self.elements as f64
    }

    /// Number of free DOFs, `2·elements`.
    pub fn dof_count(&self) -> usize {
        2 * self.elements
    }

    /// Element stiffness matrix, DOF order `[w₁, θ₁, w₂, θ₂]`.
    fn element_stiffness(&self) -> [[f64; 4]; 4] {
        let l = self.element_length_m();
        let s = self.bending_stiffness_n_m2 / l.powi(3);
        let l2 = l * l;
        [
            [12.0 * s, 6.0 * l * s, -12.0 * s, 6.0 * l * s],
            [6.0 * l * s, 4.0 * l2 * s, -6.0 * l * s, 2.0 * l2 * s],
            [-12.0 * s, -6.0 * l * s, 12.0 * s, -6.0 * l * s],
            [6.0 * l * s, 2.0 * l2 * s, -6.0 * l * s, 4.0 * l2 * s],
        ]
    }

    /// Consistent element mass matrix `μl/420 [...]`, DOF order `[w₁, θ₁, w₂, θ₂]`.
    fn element_mass(&self) -> [[f64; 4]; 4] {
        let l = self.element_length_m();
        let s = self.mass_kg_per_m * l / 420.0;
        let l2 = l * l;
        [
            [156.0 * s, 22.0 * l * s, 54.0 * s, -13.0 * l * s],
            [22.0 * l * s, 4.0 * l2 * s, 13.0 * l * s, -3.0 * l2 * s],
            [54.0 * s, 13.0 * l * s, 156.0 * s, -22.0 * l * s],
            [-13.0 * l * s, -3.0 * l2 * s, -22.0 * l * s, 4.0 * l2 * s],
        ]
    }

    /// Global DOF of local DOF `local` (0..4) of element `e` (0-based); `None` at the clamped
    /// base.
    fn global(e: usize, local: usize) -> Option<usize> {
        (2 * e + local).checked_sub(2)
    }

    fn assemble(&self, element: [[f64; 4]; 4]) -> Mat<f64> {
        let n = self.dof_count();
        let mut m = Mat::zeros(n, n);
        for e in 0..self.elements {
            for (a, row) in element.iter().enumerate() {
                for (b, &value) in row.iter().enumerate() {
                    if let (Some(i), Some(j)) = (Self::global(e, a), Self::global(e, b)) {
                        m[(i, j)] += value;
                    }
                }
            }
        }
        m
    }

    /// Stiffness matrix of the free DOFs (N/m, N, N·m per unit DOF).
    pub fn stiffness(&self) -> Mat<f64> {
        self.assemble(self.element_stiffness())
    }

    /// Consistent mass matrix of the free DOFs.
    pub fn mass(&self) -> Mat<f64> {
        self.assemble(self.element_mass())
    }

    /// The node at height `z_m`, if there is one (within 1e-9 of an element length).
    pub fn node_at(&self, z_m: f64) -> Option<usize> {
        let x = z_m / self.element_length_m();
        let i = x.round();
        ((x - i).abs() < 1e-9 && i >= 1.0 && i <= self.elements as f64).then_some(i as usize)
    }

    /// DOF of the rotation of node `node` (1-based).
    pub fn rotation_dof(node: usize) -> usize {
        2 * node - 1
    }

    /// DOF of the displacement of node `node` (1-based).
    pub fn displacement_dof(node: usize) -> usize {
        2 * node - 2
    }

    /// Row vector `r` with `w(z) = r·x`: the Hermite interpolation of the displacement at
    /// height `z_m` (clamped to `0..=height`).
    pub fn displacement_row(&self, z_m: f64) -> Vec<f64> {
        let l = self.element_length_m();
        let z = z_m.clamp(0.0, self.height_m);
        let e = ((z / l).floor() as usize).min(self.elements - 1);
        let xi = z / l - e as f64;
        let shape = [
            1.0 - 3.0 * xi * xi + 2.0 * xi.powi(3),
            l * (xi - 2.0 * xi * xi + xi.powi(3)),
            3.0 * xi * xi - 2.0 * xi.powi(3),
            l * (-xi * xi + xi.powi(3)),
        ];
        let mut row = vec![0.0; self.dof_count()];
        for (local, value) in shape.into_iter().enumerate() {
            if let Some(g) = Self::global(e, local) {
                row[g] += value;
            }
        }
        row
    }

    /// The core's bending moment at the clamped base from the first element's end force
    /// (stiffness part): `M₀ = r·x` with `r` the element stiffness row of the base rotation.
    /// The inertial and load parts of the base reaction are added by the caller from
    /// [`Cantilever::base_mass_row`] where they matter.
    pub fn base_moment_row(&self) -> Vec<f64> {
        let k = self.element_stiffness();
        let mut row = vec![0.0; self.dof_count()];
        row[0] = k[1][2];
        row[1] = k[1][3];
        row
    }

    /// The consistent-mass row of the base rotation (first element): the inertial part of
    /// the base moment reaction, `M₀ += r·ẍ_abs` (the base itself at rest relative motion).
    pub fn base_mass_row(&self) -> Vec<f64> {
        let m = self.element_mass();
        let mut row = vec![0.0; self.dof_count()];
        row[0] = m[1][2];
        row[1] = m[1][3];
        row
    }
}

#[cfg(test)]
mod tests {
    use faer::linalg::solvers::Solve;

    use super::*;

    fn core(elements: usize) -> Cantilever {
        Cantilever { height_m: 200.0, bending_stiffness_n_m2: 1.226e13, mass_kg_per_m: 6.0e4, elements }
    }

    /// `ωₙ = (βₙL)² √(EI/(μL⁴))`.
    fn closed_form_hz(c: &Cantilever, mode: usize) -> f64 {
        CANTILEVER_BETA_L[mode].powi(2)
            * (c.bending_stiffness_n_m2 / (c.mass_kg_per_m * c.height_m.powi(4))).sqrt()
            / std::f64::consts::TAU
    }

    fn frequencies_hz(c: &Cantilever) -> Vec<f64> {
        let (w2, _) = crate::generalized_eigen(&c.mass(), &c.stiffness()).unwrap();
        w2.iter().map(|w| w.sqrt() / std::f64::consts::TAU).collect()
    }

    #[test]
    fn twenty_elements_give_the_closed_form_first_three_frequencies_to_0_1_percent() {
        // βₙL is tabulated to five digits (relative 5e-5 at most in (βL)²), far inside the
        // 0.1 % the issue asks of the discretisation; Hermite elements converge from above.
        let c = core(20);
        let f = frequencies_hz(&c);
        for mode in 0..3 {
            let exact = closed_form_hz(&c, mode);
            let error = f[mode] / exact - 1.0;
            assert!(error > -1e-4 && error < 1e-3, "mode {}: {} vs {exact}", mode + 1, f[mode]);
        }
    }

    #[test]
    fn the_first_three_frequencies_have_converged_to_0_1_percent_at_twenty_elements() {
        let coarse = frequencies_hz(&core(20));
        let fine = frequencies_hz(&core(80));
        for mode in 0..3 {
            assert!((coarse[mode] / fine[mode] - 1.0).abs() < 1e-3, "mode {}", mode + 1);
        }
    }

    #[test]
    fn a_tip_load_deflects_the_tip_by_pl3_over_3ei_and_interpolation_is_exact_for_it() {
        // Hermite cubics hold the exact static solution under end loads.
        let c = core(7);
        let k = c.stiffness();
        let n = c.dof_count();
        let p = 1.0e6;
        let f = Mat::from_fn(n, 1, |i, _| if i == n - 2 { p } else { 0.0 });
        let x = k.partial_piv_lu().solve(&f);
        let ei = c.bending_stiffness_n_m2;
        let exact = |z: f64| p * z * z * (3.0 * c.height_m - z) / (6.0 * ei);
        for z in [200.0, 133.3, 41.0] {
            let w: f64 = c.displacement_row(z).iter().enumerate().map(|(i, r)| r * x[(i, 0)]).sum();
            assert!((w / exact(z) - 1.0).abs() < 1e-9, "z = {z}: {w} vs {}", exact(z));
        }
        let m0: f64 = c.base_moment_row().iter().enumerate().map(|(i, r)| r * x[(i, 0)]).sum();
        assert!((m0.abs() / (p * c.height_m) - 1.0).abs() < 1e-9, "{m0}");
    }
}
