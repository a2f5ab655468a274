//! The modal method (docs/theory.md §4 method 2): `A₊` is eigendecomposed once and each DOF's
//! transfer is a residue sum over the modes. Also the slowest decay rate, which sets the
//! automatic padding.

use faer::Mat;
use faer::linalg::solvers::Solve;

use super::{C64, FrequencyDomainModel, add_pattern, numerical};
use crate::AnalysisError;

/// Eigenvalues of `A₊` and the residues of every DOF's transfer, kept only when the
/// eigendecomposition passed its check against the direct solve.
pub(super) struct ModalForm {
    lambda: Vec<C64>,
    /// `n × 2n` row-major residues.
    residues: Vec<C64>,
}

impl FrequencyDomainModel {
    /// `A₊` with frequency-dependent elements frozen at `omega` (real part into `K`,
    /// imaginary part into `E`), as a complex faer matrix.
    fn state_matrix_plus(&self, omega: f64) -> Mat<C64> {
        let n = self.n;
        let mut k_total = vec![C64::new(0.0, 0.0); n * n];
        for ((kt, &k), &e) in k_total.iter_mut().zip(&self.stiffness).zip(&self.rild) {
            *kt = C64::new(k, e);
        }
        for &(l, kind) in &self.dispersive {
            let z = kind.dynamic_stiffness(omega, self.links[l].2);
            let mut re = vec![0.0; n * n];
            let mut im = vec![0.0; n * n];
            add_pattern(&mut re, n, self.links[l], z.re);
            add_pattern(&mut im, n, self.links[l], z.im);
            for i in 0..n * n {
                k_total[i] += C64::new(re[i], im[i]);
            }
        }
        let m = Mat::from_fn(n, n, |i, j| C64::new(self.mass[i * n + j], 0.0));
        let lu = m.partial_piv_lu();
        let mk = lu.solve(Mat::from_fn(n, n, |i, j| k_total[i * n + j]));
        let mc = lu.solve(Mat::from_fn(n, n, |i, j| C64::new(self.damping[i * n + j], 0.0)));
        Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
            (true, true) => C64::new(0.0, 0.0),
            (true, false) => C64::new(f64::from(u8::from(j - n == i)), 0.0),
            (false, true) => -mk[(i - n, j)],
            (false, false) => -mc[(i - n, j - n)],
        })
    }

    fn decay_rate(lambda: &[C64]) -> f64 {
        lambda.iter().map(|l| l.re.abs()).fold(f64::INFINITY, f64::min)
    }

    pub(super) fn frozen_decay_rate(&self) -> Result<f64, AnalysisError> {
        let n = self.n;
        let m = Mat::from_fn(n, n, |i, j| self.mass[i * n + j]);
        let k = Mat::from_fn(n, n, |i, j| self.stiffness[i * n + j]);
        let (w2, _) = crate::generalized_eigen(&m, &k)?;
        let w1 = w2.iter().copied().find(|&w| w > 0.0).map_or(1.0, f64::sqrt);
        let a = self.state_matrix_plus(w1);
        let lambda = a.eigenvalues().map_err(|e| numerical("eigenvalues of A₊", e))?;
        Ok(Self::decay_rate(&lambda))
    }

    pub(super) fn build_modal(&mut self) -> Result<(), AnalysisError> {
        let n = self.n;
        let a = self.state_matrix_plus(0.0);
        let evd = a.eigen().map_err(|e| numerical("eigendecomposition of A₊", e))?;
        let v = evd.U().to_owned();
        let lambda: Vec<C64> = (0..2 * n).map(|j| evd.S()[j]).collect();
        let b = Mat::from_fn(2 * n, 1, |i, _| {
            if i < n { C64::new(0.0, 0.0) } else { C64::new(-self.influence[i - n], 0.0) }
        });
        let beta = v.partial_piv_lu().solve(&b);
        let residues = (0..n)
            .flat_map(|i| (0..2 * n).map(move |j| (i, j)))
            .map(|(i, j)| v[(i, j)] * beta[(j, 0)])
            .collect();
        self.slowest_decay_rate_per_s = Self::decay_rate(&lambda);
        let form = ModalForm { lambda, residues };
        // Self-check against the direct solve at every modal frequency and in between.
        let mut worst = 0.0_f64;
        let mut checks: Vec<f64> = form.lambda.iter().map(|l| l.norm()).filter(|w| *w > 0.0).collect();
        checks.extend(checks.clone().iter().map(|w| 1.37 * w));
        for &w in &checks {
            let direct = self.direct_transfer(w)?;
            let scale = direct.iter().fold(0.0_f64, |s, z| s.max(z.norm()));
            for (i, d) in direct.iter().enumerate() {
                let m = Self::modal_row(&form, i, n, w);
                worst = worst.max((m - d).norm() / scale);
            }
        }
        if worst < 1e-8 {
            self.modal = Some(form);
        }
        Ok(())
    }

    pub(super) fn modal_row(form: &ModalForm, dof: usize, n: usize, w: f64) -> C64 {
        let s = C64::new(0.0, w);
        (0..2 * n).map(|j| form.residues[dof * 2 * n + j] / (s - form.lambda[j])).sum()
    }

    /// Residue sums over all bins `k ≥ 1` as one complex matrix product per block of bins,
    /// `S[k, i] = Σⱼ D[k, j] R[i, j]` with `D[k, j] = A_g(ω_k)/(iω_k − λⱼ)`; faer's matmul
    /// picks the SIMD width at run time, which plain loops in this crate cannot (no `unsafe`).
    pub(super) fn modal_spectra(
        form: &ModalForm,
        dofs: &[usize],
        ag: &[C64],
        dw: f64,
        spectra: &mut Mat<C64>,
    ) {
        const BLOCK: usize = 2048;
        let modes = form.lambda.len();
        let bins = ag.len();
        let rt = Mat::from_fn(modes, dofs.len(), |j, s| form.residues[dofs[s] * modes + j]);
        let mut d = Mat::<C64>::zeros(BLOCK, modes);
        let mut w = [0.0; BLOCK];
        let mut k0 = 1;
        while k0 < bins {
            let len = BLOCK.min(bins - k0);
            for (b, wb) in w[..len].iter_mut().enumerate() {
                *wb = (k0 + b) as f64 * dw;
            }
            let a = &ag[k0..k0 + len];
            for (j, l) in form.lambda.iter().enumerate() {
                let col =
                    d.col_mut(j).try_as_col_major_mut().expect("owned columns are contiguous").as_slice_mut();
                // A_g/(iω − λ) = A_g (u − iv)/(u² + v²) with u = −Re λ, v = ω − Im λ.
                let u = -l.re;
                for ((slot, &wb), ab) in col[..len].iter_mut().zip(&w[..len]).zip(a) {
                    let v = wb - l.im;
                    let inv = 1.0 / (u * u + v * v);
                    *slot = C64::new((u * ab.re + v * ab.im) * inv, (u * ab.im - v * ab.re) * inv);
                }
            }
            faer::linalg::matmul::matmul(
                spectra.as_mut().subrows_mut(k0, len),
                faer::Accum::Replace,
                d.as_ref().subrows(0, len),
                rt.as_ref(),
                C64::new(1.0, 0.0),
                faer::Par::Seq,
            );
            k0 += len;
        }
    }
}
