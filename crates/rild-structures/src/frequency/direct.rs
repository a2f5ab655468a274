//! The direct method: a dense complex solve of `Z(ω) X = −M ι` per bin. It handles any
//! element, checks the modal method, and always solves the DC bin (where `sgn 0 = 0`).

use super::{C64, FrequencyDomainModel};
use crate::AnalysisError;
use crate::linalg::solve_complex_in_place;

impl FrequencyDomainModel {
    /// Direct solve of `Z(ω) X = −M ι` for `ω ≥ 0`: displacement per unit ground
    /// acceleration (m per m/s²) of every DOF.
    pub(super) fn direct_transfer(&self, w: f64) -> Result<Vec<C64>, AnalysisError> {
        let n = self.n;
        let mut a = vec![C64::new(0.0, 0.0); n * n];
        let mut x = vec![C64::new(0.0, 0.0); n];
        self.direct_into(w, &mut a, &mut x)?;
        Ok(x)
    }

    /// [`Self::direct_transfer`] into caller-supplied storage (`a` receives `Z(ω)`, `x` the
    /// solution), so the per-bin loop of a response allocates once.
    pub(super) fn direct_into(&self, w: f64, a: &mut [C64], x: &mut [C64]) -> Result<(), AnalysisError> {
        let n = self.n;
        let sgn = if w > 0.0 { 1.0 } else { 0.0 };
        for (i, ai) in a.iter_mut().enumerate() {
            *ai =
                C64::new(self.stiffness[i] - w * w * self.mass[i], w * self.damping[i] + sgn * self.rild[i]);
        }
        for &(l, kind) in &self.dispersive {
            let z = kind.dynamic_stiffness(w, self.links[l].2);
            let (lo, up, _) = self.links[l];
            a[up * n + up] += z;
            if let Some(lo) = lo {
                a[lo * n + lo] += z;
                a[lo * n + up] -= z;
                a[up * n + lo] -= z;
            }
        }
        for (xi, &mi) in x.iter_mut().zip(&self.m_iota) {
            *xi = C64::new(-mi, 0.0);
        }
        solve_complex_in_place(a, x).map_err(|(row, pivot)| AnalysisError::Singular {
            what: format!("dynamic stiffness Z(ω) at ω = {w} rad/s"),
            row,
            pivot,
        })
    }
}
