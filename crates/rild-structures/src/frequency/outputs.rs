//! The output signals a response can produce, and how each one is formed from the DOF
//! displacement spectra.

use super::{C64, FrequencyDomainModel, Padding};
use crate::AnalysisError;

/// One output signal of a response.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Output {
    /// Displacement of DOF `i` relative to the ground (m).
    Displacement(usize),
    /// Velocity of DOF `i` relative to the ground (m/s).
    Velocity(usize),
    /// Absolute acceleration of DOF `i`, relative acceleration plus `ιᵢ ẍ_g` (m/s²).
    AbsoluteAcceleration(usize),
    /// Drift across link `l`, `x_upper − x_lower` (m).
    Drift(usize),
    /// Force of element `e` (index into the model's elements), `K_e(ω)·drift` (N); for ideal
    /// RILD this is `ηk·(x̃ᵢ − x̃ᵢ₋₁)`.
    ElementForce(usize),
}

/// All per-floor and per-element signals of one response, each `L` samples long (the record
/// length), on the record's time base `t = i·dt`.
#[derive(Clone, Debug, PartialEq)]
pub struct AllOutputs {
    /// `displacement_m[dof][i]`, relative to the ground.
    pub displacement_m: Vec<Vec<f64>>,
    /// `velocity_m_per_s[dof][i]`, relative to the ground.
    pub velocity_m_per_s: Vec<Vec<f64>>,
    /// `absolute_acceleration_m_per_s2[dof][i]`.
    pub absolute_acceleration_m_per_s2: Vec<Vec<f64>>,
    /// `drift_m[link][i]`.
    pub drift_m: Vec<Vec<f64>>,
    /// `element_force_n[element][i]`.
    pub element_force_n: Vec<Vec<f64>>,
}

impl FrequencyDomainModel {
    pub(super) fn check_output(&self, output: Output) -> Result<(), AnalysisError> {
        let (index, count, what) = match output {
            Output::Displacement(i) | Output::Velocity(i) | Output::AbsoluteAcceleration(i) => {
                (i, self.n, "DOF")
            }
            Output::Drift(l) => (l, self.links.len(), "link"),
            Output::ElementForce(e) => (e, self.elements.len(), "element"),
        };
        if index < count {
            Ok(())
        } else {
            Err(AnalysisError::Unsupported(format!(
                "output {output:?}: {what} index {index} out of range (< {count})"
            )))
        }
    }

    /// `(DOF weights, factor g(ω), feed-through of A_g)` such that
    /// `Y = g(ω)·Σ wᵢ Xᵢ + a·A_g`.
    pub(super) fn output_form(&self, output: Output, w: f64) -> ([(usize, f64); 2], C64, f64) {
        let link = |l: usize| {
            let (lo, up, _) = self.links[l];
            [(up, 1.0), (lo.unwrap_or(up), if lo.is_some() { -1.0 } else { 0.0 })]
        };
        match output {
            Output::Displacement(i) => ([(i, 1.0), (i, 0.0)], C64::new(1.0, 0.0), 0.0),
            Output::Velocity(i) => ([(i, 1.0), (i, 0.0)], C64::new(0.0, w), 0.0),
            Output::AbsoluteAcceleration(i) => {
                ([(i, 1.0), (i, 0.0)], C64::new(-w * w, 0.0), self.influence[i])
            }
            Output::Drift(l) => (link(l), C64::new(1.0, 0.0), 0.0),
            Output::ElementForce(e) => {
                let el = self.elements[e];
                (link(el.link), el.kind.dynamic_stiffness(w, self.links[el.link].2), 0.0)
            }
        }
    }

    /// Every per-floor signal and every element force (see [`AllOutputs`]).
    pub fn response_all(
        &self,
        ground_m_per_s2: &[f64],
        dt_s: f64,
        padding: &Padding,
    ) -> Result<AllOutputs, AnalysisError> {
        let n = self.n;
        let mut outputs: Vec<Output> = Vec::new();
        outputs.extend((0..n).map(Output::Displacement));
        outputs.extend((0..n).map(Output::Velocity));
        outputs.extend((0..n).map(Output::AbsoluteAcceleration));
        outputs.extend((0..self.links.len()).map(Output::Drift));
        outputs.extend((0..self.elements.len()).map(Output::ElementForce));
        let mut r = self.response(ground_m_per_s2, dt_s, &outputs, padding)?.into_iter();
        let mut take = |count: usize| (&mut r).take(count).collect::<Vec<_>>();
        Ok(AllOutputs {
            displacement_m: take(n),
            velocity_m_per_s: take(n),
            absolute_acceleration_m_per_s2: take(n),
            drift_m: take(self.links.len()),
            element_force_n: take(self.elements.len()),
        })
    }
}
