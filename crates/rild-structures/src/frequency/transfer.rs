//! Transfer functions per unit ground acceleration at chosen frequencies, for plots and
//! checks: the modal residue sums where available, the direct solve otherwise.

use super::{C64, FrequencyDomainModel, Output};
use crate::AnalysisError;

impl FrequencyDomainModel {
    /// Displacement per unit ground acceleration (s²) of every DOF at `omega_rad_s`
    /// (either sign; negative frequencies are conjugates).
    pub fn displacement_transfer(&self, omega_rad_s: f64) -> Result<Vec<C64>, AnalysisError> {
        let w = omega_rad_s.abs();
        let mut x = match &self.modal {
            Some(form) if w > 0.0 => (0..self.n).map(|i| Self::modal_row(form, i, self.n, w)).collect(),
            _ => self.direct_transfer(w)?,
        };
        if omega_rad_s < 0.0 {
            for z in &mut x {
                *z = z.conj();
            }
        }
        Ok(x)
    }

    /// Transfer function of `output` per unit ground acceleration at each of `omegas_rad_s`
    /// (for plots: take `norm()` and `arg()`). Units: output unit per m/s².
    ///
    /// ```
    /// use rild_structures::{FrequencyDomainModel, Output, Structure};
    /// let s = Structure::load("damping-comparison-sdof").unwrap();
    /// let model = FrequencyDomainModel::new_direct(&s, &[]).unwrap();
    /// let h = model.transfer(Output::Displacement(0), &[0.0]).unwrap();
    /// assert!((h[0].re + 5000.0 / s.stiffness()[(0, 0)]).abs() < 1e-12); // static: −m/k
    /// ```
    pub fn transfer(&self, output: Output, omegas_rad_s: &[f64]) -> Result<Vec<C64>, AnalysisError> {
        self.check_output(output)?;
        omegas_rad_s
            .iter()
            .map(|&omega| {
                let w = omega.abs();
                let x = self.displacement_transfer(w)?;
                let (weights, g, a) = self.output_form(output, w);
                let y = g * weights.iter().map(|&(i, c)| x[i] * c).sum::<C64>() + a;
                Ok(if omega < 0.0 { y.conj() } else { y })
            })
            .collect()
    }
}
