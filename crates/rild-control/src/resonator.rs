//! The tracking resonator's low-pass (the estimator [`FrequencyEstimator::Resonator`] of the
//! adaptive CFB).

use rild_dsp::Real;

#[cfg(doc)]
use crate::FrequencyEstimator;

/// Damping ratio of the [`FrequencyEstimator::Resonator`] low-pass. Chosen among 0.3, 0.5
/// and 0.8 by the mean deviation from the CWT ridge on the base-isolated study's two records
/// (docs/studies.md): 0.3 (a +4.9 dB resonance at the tuning, group delay `1.7/ω` there) was
/// closest on both.
pub const RESONATOR_DAMPING_RATIO: f64 = 0.3;

/// The state-variable low-pass of [`FrequencyEstimator::Resonator`] (Zavalishin's
/// topology-preserving form: trapezoidal integrators, stable under retuning), run at the
/// estimator's sampling period `T_s`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Resonator<T> {
    /// Integrator gain `g = tan(ω_c T_s/2)`.
    g: T,
    /// `1/(1 + 2ζg + g²)`, formed at retuning so a sample needs no division.
    h: T,
    two_r: T,
    pub(crate) period_s: T,
    /// Highest tuning (rad/s), 0.9 of the down-sampled Nyquist, so `g` stays finite.
    max_omega: T,
    s1: T,
    s2: T,
}

impl<T: Real> Resonator<T> {
    pub(crate) fn new(omega: T, period_s: T) -> Self {
        let max_omega = T::from_f64(0.9) * T::PI() / period_s;
        let mut r = Self {
            g: T::zero(),
            h: T::one(),
            two_r: T::from_f64(2.0 * RESONATOR_DAMPING_RATIO),
            period_s,
            max_omega,
            s1: T::zero(),
            s2: T::zero(),
        };
        r.retune(omega);
        r
    }

    pub(crate) fn retune(&mut self, omega: T) {
        self.retune_prewarped(self.prewarp(omega));
    }

    /// The integrator gain `g` for a tuning at `omega` (the first half of a re-tune).
    pub(crate) fn prewarp(&self, omega: T) -> T {
        let w = omega.min(self.max_omega);
        (w * self.period_s * T::from_f64(0.5)).prewarp_tan()
    }

    /// Sets the integrator gain `g` of [`Resonator::prewarp`] (the second half), keeping the state.
    pub(crate) fn retune_prewarped(&mut self, g: T) {
        self.g = g;
        self.h = (T::one() + self.two_r * g + g * g).recip();
    }

    /// One sample: the low-passed displacement `ℓ` and `g²·hp`, its discrete second
    /// derivative times `(T_s/2)²` (so `−tan²(ωT_s/2)·ℓ` for a sinusoid, whatever the tuning).
    #[inline]
    pub(crate) fn process(&mut self, x: T) -> (T, T) {
        let g = self.g;
        let hp = (x - (self.two_r + g) * self.s1 - self.s2) * self.h;
        let v1 = g * hp;
        let bp = v1 + self.s1;
        self.s1 = bp + v1;
        let v2 = g * bp;
        let lp = v2 + self.s2;
        self.s2 = lp + v2;
        (lp, g * g * hp)
    }

    pub(crate) fn reset(&mut self) {
        self.s1 = T::zero();
        self.s2 = T::zero();
    }
}
