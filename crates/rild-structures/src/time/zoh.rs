//! Exact zero-order-hold discretisation: `z_{k+1} = Φ z_k + Γ w_k` with
//! `[[Φ, Γ], [0, I]] = exp([[A, B], [0, 0]] Δt)`.

use faer::Mat;

use crate::linalg::PanelMatrix;
use crate::{AnalysisError, Structure, StructureError};

/// `transition` is `[Φ, Γ]` (2n rows). `with_acceleration` stacks under it
/// `[−M⁻¹K, −M⁻¹C, [−ι, M⁻¹G]]·[[Φ, Γ], [0, I]]` (n rows), which maps the same `[z_k; w_k]`
/// to the accelerations at `t_{k+1}` with `w_k` held, so a step that needs them makes one
/// pass instead of a second one over the new state. (The transition rows are kept apart
/// too: a plain step then computes no accelerations.) `next` receives `z_{k+1}` and is
/// then swapped with the state, so no copy is made.
pub(super) struct Zoh {
    transition: PanelMatrix,
    with_acceleration: PanelMatrix,
    next: Vec<f64>,
}

fn structure_err(structure: &Structure, operation: &'static str, reason: String) -> AnalysisError {
    AnalysisError::Structure(StructureError::Numerical {
        structure: structure.name().to_string(),
        operation,
        reason,
    })
}

impl Zoh {
    /// Discretises `ẍ = −M⁻¹K x − M⁻¹C ẋ + [−ι, M⁻¹G] w` (given as `mk_m`, `mc_m`, `bw_m`)
    /// over the step `h`; `structure` names the model in errors.
    pub(super) fn new(
        structure: &Structure,
        mk_m: &Mat<f64>,
        mc_m: &Mat<f64>,
        bw_m: &Mat<f64>,
        h: f64,
    ) -> Result<Self, AnalysisError> {
        let n = mk_m.nrows();
        let ni = bw_m.ncols();
        let ns = 2 * n;
        let dim = ns + ni;
        // Row `r` of the equation of motion over `[x; ẋ; w]`: `[−M⁻¹K, −M⁻¹C, [−ι, M⁻¹G]]`.
        let eom = |r: usize, j: usize| {
            if j < n {
                -mk_m[(r, j)]
            } else if j < ns {
                -mc_m[(r, j - n)]
            } else {
                bw_m[(r, j - ns)]
            }
        };
        let aug = Mat::from_fn(dim, dim, |i, j| {
            let v = if i < n {
                f64::from(u8::from(j == i + n))
            } else if i < ns {
                eom(i - n, j)
            } else {
                0.0
            };
            v * h
        });
        let e = crate::expm(&aug)
            .ok_or_else(|| structure_err(structure, "matrix exponential", "non-finite".into()))?;
        // Acceleration rows: the equation of motion applied to the propagated state,
        // `a_{k+1} = [−M⁻¹K, −M⁻¹C] z_{k+1} + [−ι, M⁻¹G] w_k`.
        let mut transition = Vec::with_capacity(ns * dim);
        for i in 0..ns {
            for j in 0..dim {
                transition.push(e[(i, j)]);
            }
        }
        let mut acceleration = Vec::with_capacity(n * dim);
        for r in 0..n {
            for j in 0..dim {
                let through_state: f64 = (0..ns).map(|q| eom(r, q) * e[(q, j)]).sum();
                let held = if j >= ns { bw_m[(r, j - ns)] } else { 0.0 };
                acceleration.push(through_state + held);
            }
        }
        Ok(Self {
            with_acceleration: PanelMatrix::from_row_major(
                &[&transition[..], &acceleration[..]].concat(),
                ns + n,
                dim,
            ),
            transition: PanelMatrix::from_row_major(&transition, ns, dim),
            next: vec![0.0; ns],
        })
    }

    /// Advances the state `z` over one step with the input `w` held.
    pub(super) fn step(&mut self, z: &mut Vec<f64>, w: &[f64]) {
        self.transition.mul_split_into([z, w], [&mut self.next, &mut []]);
        std::mem::swap(z, &mut self.next);
    }

    /// [`Self::step`] that also writes the relative accelerations at the new state, in the
    /// same pass.
    pub(super) fn step_with_acceleration(
        &mut self,
        z: &mut Vec<f64>,
        w: &[f64],
        relative_acceleration: &mut [f64],
    ) {
        self.with_acceleration.mul_split_into([z, w], [&mut self.next, relative_acceleration]);
        std::mem::swap(z, &mut self.next);
    }
}
