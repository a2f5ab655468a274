//! First-order all-pass filter: the causal filter-based (CFB) approximation of the
//! preceded displacement (docs/theory.md §6).
//!
//! `H(s) = (s − ω_f)/(s + ω_f)` discretised by the bilinear transform pre-warped at `ω_f`:
//! `t = tan(ω_f Δt/2)`, `α = (1 − t)/(1 + t)`, `y[n] = α x[n] − x[n−1] + α y[n−1]`.
//! The digital phase at `ω_f` is exactly `+π/2` whatever `Δt`, and `|H| = 1` everywhere.

use num_complex::Complex;

use crate::{ConfigError, Process, Real};

/// Coefficient of the pre-warped first-order all-pass. Plain `Copy` value, apart from state,
/// so an adaptive controller can swap it every sample (bumpless re-tuning).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AllPassCoefficients<T> {
    alpha: T,
}

impl<T: Real> AllPassCoefficients<T> {
    /// Designs the all-pass with phase `+π/2` at `omega_f_rad_s` for sample period `dt_s`.
    ///
    /// Requires `0 < ω_f < π/Δt` (below Nyquist) and `Δt > 0`, all finite.
    ///
    /// ```
    /// use rild_dsp::AllPassCoefficients;
    /// let c = AllPassCoefficients::<f64>::new(2.0 * core::f64::consts::PI * 0.25, 0.0005).unwrap();
    /// assert!((c.alpha() - 0.999215).abs() < 1e-6);
    /// ```
    pub fn new(omega_f_rad_s: T, dt_s: T) -> Result<Self, ConfigError> {
        let dt = ConfigError::positive("dt_s", dt_s.to_f64())?;
        let nyquist = core::f64::consts::PI / dt;
        let omega = ConfigError::positive("omega_f_rad_s", omega_f_rad_s.to_f64())?;
        if omega >= nyquist {
            return Err(ConfigError::OutOfRange {
                parameter: "omega_f_rad_s",
                value: omega,
                min: 0.0,
                max: nyquist,
            });
        }
        Ok(Self::from_frequency(omega_f_rad_s, dt_s))
    }

    /// Designs without validation; the caller guarantees `0 < ω_f Δt < π`. Used on the
    /// real-time path after the estimate has been saturated ([`Real::prewarp_tan`]: in `f32`
    /// no `f64` arithmetic).
    pub fn from_frequency(omega_f_rad_s: T, dt_s: T) -> Self {
        let two = T::one() + T::one();
        Self::from_tangent((omega_f_rad_s * dt_s / two).prewarp_tan())
    }

    /// The coefficient for the pre-warped `t = tan(ω_f Δt/2)`: `α = (1 − t)/(1 + t)`.
    pub fn from_tangent(t: T) -> Self {
        Self { alpha: (T::one() - t) / (T::one() + t) }
    }

    /// The coefficient `α` of `H(z) = (α − z⁻¹)/(1 − α z⁻¹)`.
    pub fn alpha(&self) -> T {
        self.alpha
    }

    /// The frequency (rad/s) at which this filter's phase is `+π/2`, for sample period `dt_s`.
    pub fn tuned_frequency_rad_s(&self, dt_s: T) -> T {
        let two = T::one() + T::one();
        two / dt_s * ((T::one() - self.alpha) / (T::one() + self.alpha)).atan()
    }

    /// Discrete-time frequency response `H(e^{iωΔt})` at `omega_rad_s`.
    ///
    /// Evaluated as `(i·u − t)/(i·u + t)` with `u = tan(ωΔt/2)` and `t = (1 − α)/(1 + α)`,
    /// which is `(α − z⁻¹)/(1 − α z⁻¹)` rearranged: the direct form cancels badly when
    /// `α → 1` (tuning far below the sample rate), this one keeps `|H| = 1` to rounding and
    /// reads the phase of the coefficient actually stored (`1 − α` is exact for `α ≥ ½`).
    pub fn discrete_response(&self, omega_rad_s: T, dt_s: T) -> Complex<T> {
        let one = T::one();
        let t = (one - self.alpha) / (one + self.alpha);
        let u = (omega_rad_s * dt_s / (one + one)).tan();
        Complex::new(-t, u) / Complex::new(t, u)
    }
}

/// Continuous-time response `H_AP(iω) = (iω − ω_f)/(iω + ω_f)` of the analogue prototype.
///
/// ```
/// let h = rild_dsp::allpass_continuous_response(1.0_f64, 1.0);
/// assert!((h.im - 1.0).abs() < 1e-15 && h.re.abs() < 1e-15);
/// ```
pub fn allpass_continuous_response<T: Real>(omega_f_rad_s: T, omega_rad_s: T) -> Complex<T> {
    let s = Complex::new(T::zero(), omega_rad_s);
    (s - omega_f_rad_s) / (s + omega_f_rad_s)
}

/// First-order all-pass with state; re-tunable every sample without touching its state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AllPass<T> {
    coefficients: AllPassCoefficients<T>,
    dt_s: T,
    omega_min_rad_s: T,
    omega_max_rad_s: T,
    x1: T,
    y1: T,
}

impl<T: Real> AllPass<T> {
    /// Builds the filter at rest, tuned at `omega_f_rad_s`, for sample period `dt_s`.
    ///
    /// ```
    /// use rild_dsp::{AllPass, Process};
    /// let mut ap = AllPass::<f32>::new(1.5708, 0.0005).unwrap();
    /// let y = ap.process(1.0);
    /// assert!(y > 0.99 && y <= 1.0);
    /// ```
    pub fn new(omega_f_rad_s: T, dt_s: T) -> Result<Self, ConfigError> {
        let coefficients = AllPassCoefficients::new(omega_f_rad_s, dt_s)?;
        let pi = T::PI();
        Ok(Self {
            coefficients,
            dt_s,
            // Clamp range for `retune`: keeps |α| < 1 (strictly stable) and t = tan(ωΔt/2) finite.
            omega_min_rad_s: T::from_f64(1e-6) * pi / dt_s,
            omega_max_rad_s: T::from_f64(0.99) * pi / dt_s,
            x1: T::zero(),
            y1: T::zero(),
        })
    }

    /// Re-tunes to `omega_f_rad_s`, keeping the state (bumpless). Never fails: the frequency
    /// is clamped to `[1e-6, 0.99]·π/Δt`, and a non-finite value leaves the tuning unchanged.
    pub fn retune(&mut self, omega_f_rad_s: T) {
        if let Some(t) = self.prewarp(omega_f_rad_s) {
            self.retune_prewarped(t);
        }
    }

    /// The first half of [`AllPass::retune`], for a caller that spreads a re-tune over two
    /// samples: the pre-warped `t = tan(ω_f Δt/2)` of the clamped frequency, `None` for a
    /// non-finite one.
    pub fn prewarp(&self, omega_f_rad_s: T) -> Option<T> {
        let two = T::one() + T::one();
        omega_f_rad_s.is_finite().then(|| {
            let omega = omega_f_rad_s.max(self.omega_min_rad_s).min(self.omega_max_rad_s);
            (omega * self.dt_s / two).prewarp_tan()
        })
    }

    /// The second half of [`AllPass::retune`]: `α = (1 − t)/(1 + t)` from `t` of
    /// [`AllPass::prewarp`], keeping the state.
    pub fn retune_prewarped(&mut self, t: T) {
        self.coefficients = AllPassCoefficients::from_tangent(t);
    }

    /// Replaces the coefficients, keeping the state.
    pub fn set_coefficients(&mut self, coefficients: AllPassCoefficients<T>) {
        self.coefficients = coefficients;
    }

    /// Current coefficients.
    pub fn coefficients(&self) -> AllPassCoefficients<T> {
        self.coefficients
    }

    /// Frequency (rad/s) the filter is currently tuned at.
    pub fn tuned_frequency_rad_s(&self) -> T {
        self.coefficients.tuned_frequency_rad_s(self.dt_s)
    }

    /// Sample period (s).
    pub fn dt_s(&self) -> T {
        self.dt_s
    }

    /// Returns the filter to rest.
    pub fn reset(&mut self) {
        self.x1 = T::zero();
        self.y1 = T::zero();
    }
}

impl<T: Real> Process<T> for AllPass<T> {
    #[inline]
    fn process(&mut self, x: T) -> T {
        let alpha = self.coefficients.alpha;
        // docs/theory.md §6 term by term; the feedback product is added last so that the
        // sample-to-sample dependency is one multiply and one add.
        let y = alpha * x - self.x1 + alpha * self.y1;
        self.x1 = x;
        self.y1 = y;
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::PI;

    #[test]
    fn phase_is_quarter_turn_at_tuning_frequency() {
        for &(f_hz, dt) in &[(0.25, 0.0005), (3.0, 1.0 / 4096.0), (100.0, 0.001)] {
            let w = 2.0 * PI * f_hz;
            let h = AllPassCoefficients::<f64>::new(w, dt).unwrap().discrete_response(w, dt);
            assert!((h.norm() - 1.0).abs() < 1e-12, "|H| = {}", h.norm());
            assert!((h.arg() - PI / 2.0).abs() < 1e-9, "phase = {}", h.arg());
        }
    }

    #[test]
    fn preceded_cosine_is_minus_sine_in_steady_state() {
        let (w, dt) = (2.0 * PI * 0.25, 0.0005);
        let mut ap = AllPass::new(w, dt).unwrap();
        let n = 200_000;
        let mut worst = 0.0_f64;
        for i in 0..n {
            let t = f64::from(i) * dt;
            let y = ap.process((w * t).cos());
            if i > n / 2 {
                worst = worst.max((y + (w * t).sin()).abs());
            }
        }
        assert!(worst < 1e-9, "steady-state error {worst}");
    }

    #[test]
    fn rejects_bad_configuration_with_names() {
        assert!(matches!(
            AllPass::<f64>::new(f64::NAN, 0.001),
            Err(ConfigError::NonFinite { parameter: "omega_f_rad_s", .. })
        ));
        assert!(matches!(
            AllPass::<f64>::new(1.0, 0.0),
            Err(ConfigError::NotPositive { parameter: "dt_s", .. })
        ));
        assert!(matches!(
            AllPass::<f64>::new(4000.0, 0.001),
            Err(ConfigError::OutOfRange { parameter: "omega_f_rad_s", .. })
        ));
    }

    #[test]
    fn retune_inverts_to_the_same_frequency() {
        let dt = 0.0005;
        let mut ap = AllPass::<f64>::new(1.0, dt).unwrap();
        ap.retune(7.5);
        assert!((ap.tuned_frequency_rad_s() - 7.5).abs() < 1e-9);
        ap.retune(f64::NAN);
        assert!((ap.tuned_frequency_rad_s() - 7.5).abs() < 1e-9);
        ap.retune(1e9);
        assert!(ap.coefficients().alpha().abs() < 1.0);
    }
}
