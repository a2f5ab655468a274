//! A device in series with a spring, acting on a linear structure through a pattern vector:
//! per arm, the device's far end is the structure's motion `bᵀx`, its near end a massless
//! junction held by the spring `k_c` to the ground. The complex modes of the whole
//! (docs/models.md H):
//!
//! - viscous device `c`: the first-order state `[x, ẋ, u]` with the junction displacement `u`
//!   (`c (bᵀẋ − u̇) = k_c u`, the structure loaded by `n_arms·k_c u` along `b`),
//!   `ζ = −Re λ / |λ|`;
//! - ideal RILD `i·g`: the series complex stiffness `k_s = k_c·ig/(k_c + ig)` added as
//!   `n_arms·k_s b bᵀ` to `K`, `(K + n_arms k_s b bᵀ) φ = ω² M φ`, `ζ = Im ω² / (2 Re ω²)`.

use faer::Mat;
use faer::linalg::solvers::Solve;
use num_complex::Complex;

use crate::StructureError;

/// One mode of the damped structure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ComplexMode {
    /// `|λ|/2π` (viscous) or `√(Re ω²)/2π` (RILD) (Hz).
    pub frequency_hz: f64,
    /// Damping ratio (fraction of critical).
    pub damping_ratio: f64,
}

/// The structure, the pattern and the spring, with the factorisations every parameter value
/// reuses.
#[derive(Clone, Debug)]
pub struct SeriesDeviceModel {
    mass: Mat<f64>,
    stiffness: Mat<f64>,
    pattern: Vec<f64>,
    arms: f64,
    spring_n_per_m: f64,
    /// `M⁻¹K`.
    mk: Mat<f64>,
    /// `M⁻¹b`.
    mb: Vec<f64>,
    /// `L⁻¹ K L⁻ᵀ` with `M = L Lᵀ`.
    reduced_k: Mat<f64>,
    /// `L⁻¹ b`.
    reduced_b: Vec<f64>,
}

fn numerical(operation: &'static str, reason: impl std::fmt::Debug) -> StructureError {
    StructureError::Numerical { structure: "outrigger".into(), operation, reason: format!("{reason:?}") }
}

impl SeriesDeviceModel {
    /// `mass` symmetric positive definite, `stiffness` symmetric, `pattern` the device's far-end
    /// motion per unit of each DOF, `arms` identical devices, `spring_n_per_m` per arm.
    pub fn new(
        mass: Mat<f64>,
        stiffness: Mat<f64>,
        pattern: Vec<f64>,
        arms: f64,
        spring_n_per_m: f64,
    ) -> Result<Self, StructureError> {
        let n = mass.nrows();
        let llt = mass.llt(faer::Side::Lower).map_err(|e| numerical("Cholesky of M", e))?;
        let mk = llt.solve(&stiffness);
        let b = Mat::from_fn(n, 1, |i, _| pattern[i]);
        let mb_mat = llt.solve(&b);
        let l = llt.L().to_owned();
        let l_inv = l.partial_piv_lu().solve(Mat::<f64>::identity(n, n));
        let reduced_k = &l_inv * &stiffness * l_inv.transpose();
        let reduced_b_mat = &l_inv * &b;
        Ok(Self {
            mk,
            mb: (0..n).map(|i| mb_mat[(i, 0)]).collect(),
            reduced_k,
            reduced_b: (0..n).map(|i| reduced_b_mat[(i, 0)]).collect(),
            mass,
            stiffness,
            pattern,
            arms,
            spring_n_per_m,
        })
    }

    /// Number of DOFs of the structure.
    pub fn dof_count(&self) -> usize {
        self.mass.nrows()
    }

    /// Undamped frequencies (Hz) with the device removed (`bare`) or rigid (`locked`: the
    /// spring alone across each arm), ascending.
    pub fn undamped_frequencies_hz(&self, locked: bool) -> Result<Vec<f64>, StructureError> {
        let n = self.dof_count();
        let extra = if locked { self.arms * self.spring_n_per_m } else { 0.0 };
        let k = Mat::from_fn(n, n, |i, j| self.stiffness[(i, j)] + extra * self.pattern[i] * self.pattern[j]);
        let (w2, _) = crate::generalized_eigen(&self.mass, &k)?;
        Ok(w2.iter().map(|w| w.max(0.0).sqrt() / std::f64::consts::TAU).collect())
    }

    /// The first `count` oscillating modes with a viscous device `c` (N·s/m, per arm), ascending
    /// in `|λ|`; the junction's real eigenvalue is not a mode.
    pub fn viscous_modes(&self, c: f64, count: usize) -> Result<Vec<ComplexMode>, StructureError> {
        Ok(self
            .viscous_eigenvalues(c, count)?
            .iter()
            .map(|l| ComplexMode {
                frequency_hz: l.norm() / std::f64::consts::TAU,
                damping_ratio: -l.re / l.norm(),
            })
            .collect())
    }

    /// The eigenvalues `λ` (Im > 0) of the first `count` oscillating modes with a viscous device
    /// `c`, ascending in `|λ|`.
    pub fn viscous_eigenvalues(&self, c: f64, count: usize) -> Result<Vec<Complex<f64>>, StructureError> {
        if !(c.is_finite() && c > 0.0) {
            return Err(numerical("viscous modes", format!("c = {c} must be positive and finite")));
        }
        let n = self.dof_count();
        let kc = self.spring_n_per_m;
        let a = Mat::from_fn(2 * n + 1, 2 * n + 1, |i, j| {
            if i < n {
                f64::from(u8::from(j == n + i))
            } else if i < 2 * n {
                let r = i - n;
                if j < n {
                    -self.mk[(r, j)]
                } else if j < 2 * n {
                    0.0
                } else {
                    -self.arms * kc * self.mb[r]
                }
            } else if (n..2 * n).contains(&j) {
                self.pattern[j - n]
            } else if j == 2 * n {
                -kc / c
            } else {
                0.0
            }
        });
        let eig = a.eigenvalues().map_err(|e| numerical("viscous state-matrix eigenvalues", e))?;
        let scale = eig.iter().fold(0.0_f64, |s, l| s.max(l.norm()));
        let mut modes: Vec<Complex<f64>> = eig.into_iter().filter(|l| l.im > 1e-9 * scale).collect();
        modes.sort_by(|x, y| x.norm().total_cmp(&y.norm()));
        modes.truncate(count);
        Ok(modes)
    }

    /// Series stiffness of one arm with an ideal RILD device `i·g` (N/m).
    pub fn rild_series_stiffness(&self, g: f64) -> Complex<f64> {
        let kc = Complex::new(self.spring_n_per_m, 0.0);
        let d = Complex::new(0.0, g);
        kc * d / (kc + d)
    }

    /// The first `count` modes with ideal RILD `i·g` (N/m, per arm), ascending in `Re ω²`.
    pub fn rild_modes(&self, g: f64, count: usize) -> Result<Vec<ComplexMode>, StructureError> {
        if !(g.is_finite() && g > 0.0) {
            return Err(numerical("RILD modes", format!("g = {g} must be positive and finite")));
        }
        let n = self.dof_count();
        let ks = self.rild_series_stiffness(g) * self.arms;
        let b = &self.reduced_b;
        let a = Mat::from_fn(n, n, |i, j| Complex::new(self.reduced_k[(i, j)], 0.0) + ks * (b[i] * b[j]));
        let eig = a.eigenvalues().map_err(|e| numerical("RILD complex eigenvalues", e))?;
        let mut modes: Vec<ComplexMode> = eig
            .iter()
            .map(|w2| ComplexMode {
                frequency_hz: w2.re.max(0.0).sqrt() / std::f64::consts::TAU,
                damping_ratio: w2.im / (2.0 * w2.re),
            })
            .collect();
        modes.sort_by(|x, y| x.frequency_hz.total_cmp(&y.frequency_hz));
        modes.truncate(count);
        Ok(modes)
    }

    /// Receptance `rowᵀ (K + s²M + n_arms k_v(s) b bᵀ)⁻¹ force` at the Laplace variable `s` with a
    /// viscous device `c`, `k_v = k_c·cs/(k_c + cs)`: the direct frequency response (`s = iω`),
    /// solved densely, with the junction eliminated.
    pub fn viscous_receptance(&self, c: f64, s: Complex<f64>, force: &[f64], row: &[f64]) -> Complex<f64> {
        let n = self.dof_count();
        let kc = Complex::new(self.spring_n_per_m, 0.0);
        let d = s * c;
        let kv = kc * d / (kc + d) * self.arms;
        let s2 = s * s;
        let p = &self.pattern;
        let k = Mat::from_fn(n, n, |i, j| {
            Complex::new(self.stiffness[(i, j)], 0.0) + s2 * self.mass[(i, j)] + kv * (p[i] * p[j])
        });
        let f = Mat::from_fn(n, 1, |i, _| Complex::new(force[i], 0.0));
        let x = k.partial_piv_lu().solve(&f);
        (0..n).map(|i| x[(i, 0)] * row[i]).sum()
    }
}

/// The maximum of `f` over `lo..=hi` on a log scale: the best of `grid` log-spaced points, then
/// golden-section search between its neighbours to a relative width of `1e-6` in the
/// argument. Returns `(argument, value)`; `f` erring ends the search with its error.
pub fn maximise_over_log<E>(
    lo: f64,
    hi: f64,
    grid: usize,
    mut f: impl FnMut(f64) -> Result<f64, E>,
) -> Result<(f64, f64), E> {
    let (a, b) = (lo.ln(), hi.ln());
    let grid = grid.max(3);
    let at = |i: usize| a + (b - a) * i as f64 / (grid - 1) as f64;
    let mut best = (0, f64::NEG_INFINITY);
    for i in 0..grid {
        let v = f(at(i).exp())?;
        if v > best.1 {
            best = (i, v);
        }
    }
    let (mut x0, mut x1) = (at(best.0.saturating_sub(1)), at((best.0 + 1).min(grid - 1)));
    let ratio = (5.0_f64.sqrt() - 1.0) / 2.0;
    let mut c = x1 - ratio * (x1 - x0);
    let mut d = x0 + ratio * (x1 - x0);
    let (mut fc, mut fd) = (f(c.exp())?, f(d.exp())?);
    while x1 - x0 > 1e-6 {
        if fc > fd {
            x1 = d;
            d = c;
            fd = fc;
            c = x1 - ratio * (x1 - x0);
            fc = f(c.exp())?;
        } else {
            x0 = c;
            c = d;
            fc = fd;
            d = x0 + ratio * (x1 - x0);
            fd = f(d.exp())?;
        }
    }
    let x = 0.5 * (x0 + x1);
    let v = f(x.exp())?;
    Ok(if v >= best.1 { (x.exp(), v) } else { (at(best.0).exp(), best.1) })
}
