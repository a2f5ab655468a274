//! The adaptive compensators: recursive least squares on the measured displacement
//! ([`AdaptiveModelBased`]) and the bounded NLMS correction of the model-based inverse
//! ([`AdaptiveFeedForward`]).

use rild_dsp::Process;

use super::{Compensator, CompensatorInput, ModelBasedFeedForward, check_dt};
use crate::RthsError;

/// Adaptive model-based compensation (after Chae, Kazemibidokhti & Ricles 2013):
/// `u = a₀x_t + a₁ẋ_t + a₂ẍ_t` with the coefficients identified online.
///
/// The plant maps command to measured motion, so its inverse maps measured motion to the
/// command that produced it: `u[k] ≈ a₀x_m + a₁ẋ_m + a₂ẍ_m` evaluated on the measured signal
/// (derivatives by backward differences, since no model state exists for it). Recursive least
/// squares with forgetting factor `λ` fits `a` to that relation; each coefficient is clamped to
/// a configured band so a bad transient cannot command nonsense, and updates pause while the
/// measured motion carries too little excitation to identify anything.
#[derive(Clone, Copy, Debug)]
pub struct AdaptiveModelBased {
    coefficients: [f64; 3],
    lower: [f64; 3],
    upper: [f64; 3],
    covariance: [[f64; 3]; 3],
    forgetting: f64,
    min_excitation: f64,
    dt_s: f64,
    measured: [f64; 3],
    samples: usize,
}

/// Settings of [`AdaptiveModelBased`].
#[derive(Clone, Copy, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct AdaptiveModelBasedConfig {
    /// Initial coefficients `[a₀, a₁ (s), a₂ (s²)]`, e.g. `[1, τ, τ²/2]` for a pure delay `τ`.
    pub initial: [f64; 3],
    /// Lower bounds of the coefficients.
    pub lower: [f64; 3],
    /// Upper bounds of the coefficients.
    pub upper: [f64; 3],
    /// RLS forgetting factor `λ` in (0, 1].
    pub forgetting: f64,
    /// Measured velocity magnitude (m/s) below which the coefficients are frozen.
    pub min_velocity_m_per_s: f64,
}

impl AdaptiveModelBasedConfig {
    /// A configuration for a plant that behaves like a pure delay of about `delay_ms`.
    pub fn for_delay_ms(delay_ms: f64) -> Self {
        let tau = delay_ms * 1e-3;
        Self {
            initial: [1.0, tau, 0.5 * tau * tau],
            lower: [0.5, 0.0, -5.0 * tau * tau],
            upper: [2.0, 5.0 * tau, 5.0 * tau * tau],
            forgetting: 0.9995,
            min_velocity_m_per_s: 1e-4,
        }
    }

    /// Validates and builds at step `dt_s`.
    ///
    /// ```
    /// use rild_rths::compensator::AdaptiveModelBasedConfig;
    /// let c = AdaptiveModelBasedConfig::for_delay_ms(10.0).build(0.0005).unwrap();
    /// assert!((c.coefficients()[1] - 0.01).abs() < 1e-12);
    /// ```
    pub fn build(&self, dt_s: f64) -> Result<AdaptiveModelBased, RthsError> {
        let all = self.initial.iter().chain(&self.lower).chain(&self.upper);
        if let Some(bad) = all.copied().find(|v| !v.is_finite()) {
            return Err(RthsError::Parameter {
                parameter: "compensator.initial/lower/upper",
                value: bad,
                reason: "must be finite",
            });
        }
        for i in 0..3 {
            if !(self.lower[i] <= self.initial[i] && self.initial[i] <= self.upper[i]) {
                return Err(RthsError::Parameter {
                    parameter: "compensator.initial",
                    value: self.initial[i],
                    reason: "each initial coefficient must lie within [lower, upper]",
                });
            }
        }
        if !(self.forgetting > 0.0 && self.forgetting <= 1.0) {
            return Err(RthsError::Parameter {
                parameter: "compensator.forgetting",
                value: self.forgetting,
                reason: "must lie in (0, 1]",
            });
        }
        if !(self.min_velocity_m_per_s.is_finite() && self.min_velocity_m_per_s >= 0.0) {
            return Err(RthsError::Parameter {
                parameter: "compensator.min_velocity_m_per_s",
                value: self.min_velocity_m_per_s,
                reason: "must be finite and non-negative",
            });
        }
        check_dt(dt_s)?;
        Ok(AdaptiveModelBased {
            coefficients: self.initial,
            lower: self.lower,
            upper: self.upper,
            covariance: initial_covariance(&self.upper, &self.lower),
            forgetting: self.forgetting,
            min_excitation: self.min_velocity_m_per_s,
            dt_s,
            measured: [0.0; 3],
            samples: 0,
        })
    }
}

fn initial_covariance(upper: &[f64; 3], lower: &[f64; 3]) -> [[f64; 3]; 3] {
    // Prior uncertainty of each coefficient of the order of its admissible band, scaled by the
    // regressor magnitudes seen in structural testing (mm-scale motion), so that early updates
    // move the coefficients by about their band rather than by orders of magnitude more.
    let mut p = [[0.0; 3]; 3];
    for i in 0..3 {
        let band = (upper[i] - lower[i]).max(f64::EPSILON);
        p[i][i] = band * band * 1e4;
    }
    p
}

impl AdaptiveModelBased {
    /// Current coefficients `[a₀, a₁, a₂]`.
    pub fn coefficients(&self) -> [f64; 3] {
        self.coefficients
    }

    /// One RLS step pairing the command `u` issued now with the measured motion now: with
    /// `x_m(t) = u(t − τ)` the inverse model is `u(t) = x_m(t + τ) ≈ x_m + τẋ_m + τ²ẍ_m/2`.
    fn adapt(&mut self, measured_m: f64, u: f64) {
        // Backward differences of the measured displacement (no model state exists for it).
        let dt = self.dt_s;
        let x = measured_m;
        let v = (x - self.measured[0]) / dt;
        let a = (v - self.measured[1]) / dt;
        self.measured = [x, v, a];
        self.samples += 1;
        if self.samples < 3 || v.abs() < self.min_excitation {
            return;
        }
        let phi = [x, v, a];
        let p = &self.covariance;
        let mut p_phi = [0.0; 3];
        for i in 0..3 {
            p_phi[i] = (0..3).map(|j| p[i][j] * phi[j]).sum();
        }
        let denominator = self.forgetting + (0..3).map(|i| phi[i] * p_phi[i]).sum::<f64>();
        if !(denominator.is_finite() && denominator > 0.0) {
            return;
        }
        let predicted: f64 = (0..3).map(|i| self.coefficients[i] * phi[i]).sum();
        let error = u - predicted;
        let mut next = self.covariance;
        for i in 0..3 {
            let gain = p_phi[i] / denominator;
            self.coefficients[i] = (self.coefficients[i] + gain * error).clamp(self.lower[i], self.upper[i]);
            for j in 0..3 {
                next[i][j] = (self.covariance[i][j] - gain * p_phi[j]) / self.forgetting;
            }
        }
        if next.iter().flatten().all(|v| v.is_finite()) {
            self.covariance = next;
        }
    }
}

impl Process<CompensatorInput, f64> for AdaptiveModelBased {
    fn process(&mut self, x: CompensatorInput) -> f64 {
        let [a0, a1, a2] = self.coefficients;
        let u = a0 * x.target_m + a1 * x.target_velocity_m_per_s + a2 * x.target_acceleration_m_per_s2;
        self.adapt(x.measured_m, u);
        u
    }
}

impl Compensator for AdaptiveModelBased {
    fn describe(&self) -> String {
        let [a0, a1, a2] = self.coefficients;
        format!("adaptive-model-based(a=[{a0:.4}, {a1:.3e}, {a2:.3e}])")
    }
}

/// Error-driven adaptive feed-forward, the redesign of [`AdaptiveModelBased`]: the fixed
/// model-based inverse `u₀ = Σ cᵢ y⁽ⁱ⁾ + K_p(y − x_m)` ([`ModelBasedFeedForward`], from the
/// nominal plant) plus a bounded correction `δ·ψ` with `ψ = [c₀y, c₁ẏ, c₂ÿ]` (each nominal
/// term) whose relative weights `δ` follow the normalised least-mean-squares gradient of the
/// tracking error `e = y − x_m`:
/// `δ ← Π(δ + μ·D(e)·ψ / (P + ψ_min²))`, `P` a running mean of `|ψ|²`, `D` a dead zone,
/// `Π` the projection onto `|δᵢ| ≤ δᵢ,max`; `ψ_min` keeps small motion, where the error is
/// mostly noise, from taking full normalised steps.
///
/// Why it stays stable where the old one did not: it never differentiates the measured
/// signal (the regressor is built from the substructure's exact target states, the measured
/// displacement enters only through `e`, to which quantisation and noise add zero-mean
/// terms), the nominal inverse makes the path from the correction to `x_m` about unity over
/// the fitted band (so the plain gradient is the right descent direction, the filtered-x LMS
/// condition), and the projection bounds the command at every instant to the nominal one
/// plus `Σ δᵢ,max|ψᵢ|`, whatever the data.
#[derive(Clone, Copy, Debug)]
pub struct AdaptiveFeedForward {
    nominal: ModelBasedFeedForward,
    weights: [f64; 3],
    max_weights: [f64; 3],
    step_size: f64,
    power_smoothing: f64,
    power: f64,
    min_power: f64,
    dead_zone_m: f64,
}

/// Settings of [`AdaptiveFeedForward`].
#[derive(Clone, Copy, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct AdaptiveFeedForwardConfig {
    /// Nominal inverse-model coefficients `[c₀, c₁ (s), c₂ (s²), c₃ (s³)]`.
    pub coefficients: [f64; 4],
    /// Proportional gain on `y − x_m` (dimensionless).
    pub feedback_gain: f64,
    /// NLMS step `μ` per sample (dimensionless, in (0, 1]); the weights settle in about
    /// `3/μ` samples.
    pub step_size: f64,
    /// Time constant of the running mean of `|ψ|²` that normalises the step (s, > 0).
    pub power_time_constant_s: f64,
    /// Tracking errors within `±dead_zone_m` (m, ≥ 0) do not adapt: about the noise level.
    pub dead_zone_m: f64,
    /// Regressor size `ψ_min` (m, ≥ 0) below which the step shrinks as `|ψ|²/ψ_min²`.
    pub min_excitation_m: f64,
    /// Largest relative correction `|δᵢ|` of each of `c₀, c₁, c₂` (≥ 0).
    pub max_correction: [f64; 3],
}

impl AdaptiveFeedForwardConfig {
    /// Validates and builds at step `dt_s`.
    ///
    /// ```
    /// use rild_rths::compensator::AdaptiveFeedForwardConfig;
    /// let c = AdaptiveFeedForwardConfig {
    ///     coefficients: [1.0, 0.02, 1e-4, 0.0],
    ///     feedback_gain: 0.2,
    ///     step_size: 2e-4,
    ///     power_time_constant_s: 1.0,
    ///     dead_zone_m: 2e-5,
    ///     min_excitation_m: 1e-3,
    ///     max_correction: [0.05, 0.3, 0.5],
    /// };
    /// assert_eq!(c.build(1.0 / 4096.0).unwrap().weights(), [0.0; 3]);
    /// ```
    pub fn build(&self, dt_s: f64) -> Result<AdaptiveFeedForward, RthsError> {
        let nominal = ModelBasedFeedForward::from_coefficients(self.coefficients, self.feedback_gain, dt_s)?;
        let bad = |parameter, value, reason| Err(RthsError::Parameter { parameter, value, reason });
        if !(self.step_size > 0.0 && self.step_size <= 1.0) {
            return bad("compensator.step_size", self.step_size, "must lie in (0, 1]");
        }
        if !(self.power_time_constant_s.is_finite() && self.power_time_constant_s > 0.0) {
            return bad(
                "compensator.power_time_constant_s",
                self.power_time_constant_s,
                "must be finite and positive",
            );
        }
        if !(self.dead_zone_m.is_finite() && self.dead_zone_m >= 0.0) {
            return bad("compensator.dead_zone_m", self.dead_zone_m, "must be finite and non-negative");
        }
        if !(self.min_excitation_m.is_finite() && self.min_excitation_m >= 0.0) {
            return bad(
                "compensator.min_excitation_m",
                self.min_excitation_m,
                "must be finite and non-negative",
            );
        }
        if let Some(m) = self.max_correction.iter().copied().find(|m| !(m.is_finite() && *m >= 0.0)) {
            return bad("compensator.max_correction", m, "must be finite and non-negative");
        }
        Ok(AdaptiveFeedForward {
            nominal,
            weights: [0.0; 3],
            max_weights: self.max_correction,
            step_size: self.step_size,
            power_smoothing: 1.0 - (-dt_s / self.power_time_constant_s).exp(),
            power: 0.0,
            min_power: self.min_excitation_m * self.min_excitation_m,
            dead_zone_m: self.dead_zone_m,
        })
    }
}

impl AdaptiveFeedForward {
    /// Current relative corrections `δ` of `c₀, c₁, c₂`.
    pub fn weights(&self) -> [f64; 3] {
        self.weights
    }
}

impl Process<CompensatorInput, f64> for AdaptiveFeedForward {
    fn process(&mut self, x: CompensatorInput) -> f64 {
        let [c0, c1, c2, _] = self.nominal.coefficients();
        let psi = [c0 * x.target_m, c1 * x.target_velocity_m_per_s, c2 * x.target_acceleration_m_per_s2];
        let u = self.nominal.process(x) + (0..3).map(|i| self.weights[i] * psi[i]).sum::<f64>();
        let power: f64 = psi.iter().map(|p| p * p).sum();
        if power.is_finite() {
            self.power += self.power_smoothing * (power - self.power);
        }
        let e = x.target_m - x.measured_m;
        let excess = e.abs() - self.dead_zone_m;
        let normaliser = self.power + self.min_power;
        if excess > 0.0 && normaliser > 0.0 && e.is_finite() {
            let g = self.step_size * excess.copysign(e) / normaliser;
            for i in 0..3 {
                let w = self.weights[i] + g * psi[i];
                if w.is_finite() {
                    self.weights[i] = w.clamp(-self.max_weights[i], self.max_weights[i]);
                }
            }
        }
        u
    }
}

impl Compensator for AdaptiveFeedForward {
    fn describe(&self) -> String {
        let [c0, c1, c2, c3] = self.nominal.coefficients();
        let [d0, d1, d2] = self.weights;
        format!(
            "adaptive-ff(c=[{c0:.4}, {c1:.3e}, {c2:.3e}, {c3:.3e}], δ=[{d0:+.3}, {d1:+.3}, {d2:+.3}], μ={:.1e})",
            self.step_size
        )
    }
}
