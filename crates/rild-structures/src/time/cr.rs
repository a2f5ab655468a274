//! Chen & Ricles (2008): explicit in displacement and velocity, unconditionally stable for
//! linear structures.

use faer::Mat;
use faer::linalg::solvers::Solve;

use super::accel;
use crate::linalg::mat_vec;

/// `α·Δt` and `α·Δt²` with `α = 4(4M + 2ΔtC + Δt²K)⁻¹M` (row-major), and the scratch of a
/// step.
pub(super) struct Cr {
    alpha_h: Vec<f64>,
    alpha_h2: Vec<f64>,
    a: Vec<f64>,
    aa: Vec<f64>,
}

impl Cr {
    /// The coefficients for mass `m`, damping and stiffness over the step `h`.
    pub(super) fn new(m: &Mat<f64>, damping: &Mat<f64>, stiffness: &Mat<f64>, h: f64) -> Self {
        let n = m.nrows();
        let lhs = Mat::from_fn(n, n, |i, j| {
            4.0 * m[(i, j)] + 2.0 * h * damping[(i, j)] + h * h * stiffness[(i, j)]
        });
        let rhs = Mat::from_fn(n, n, |i, j| 4.0 * m[(i, j)]);
        let alpha = lhs.partial_piv_lu().solve(&rhs);
        let alpha_h = (0..n * n).map(|p| h * alpha[(p / n, p % n)]).collect();
        let alpha_h2 = (0..n * n).map(|p| h * h * alpha[(p / n, p % n)]).collect();
        Self { alpha_h, alpha_h2, a: vec![0.0; n], aa: vec![0.0; n] }
    }

    /// `x_{k+1} = x_k + Δt v_k + Δt² α a_k`, `v_{k+1} = v_k + Δt α a_k`, with `a_k` from the
    /// equation of motion (`mk`, `mc` and the held-input term `c`) at the state `z`.
    pub(super) fn step(&mut self, mk: &[f64], mc: &[f64], c: &[f64], z: &mut [f64], h: f64) {
        let Self { alpha_h, alpha_h2, a, aa } = self;
        let n = c.len();
        accel(mk, mc, c, z, a);
        let (x, v) = z.split_at_mut(n);
        mat_vec(alpha_h2, a, aa);
        for i in 0..n {
            x[i] += h * v[i] + aa[i];
        }
        mat_vec(alpha_h, a, aa);
        for i in 0..n {
            v[i] += aa[i];
        }
    }
}
