//! ISO 2631-1:1997 frequency weighting `W_k` (vertical whole-body vibration, comfort), from the
//! standard's transfer-function definition (Annex A):
//!
//! `W_k(s) = H_h(s) · H_l(s) · H_t(s) · H_s(s)`, with
//! - band-limiting high-pass `H_h = s² / (s² + ω₁ s/Q₁ + ω₁²)`, `f₁ = 0.4 Hz`, `Q₁ = 1/√2`;
//! - band-limiting low-pass `H_l = ω₂² / (s² + ω₂ s/Q₂ + ω₂²)`, `f₂ = 100 Hz`, `Q₂ = 1/√2`;
//! - acceleration–velocity transition `H_t = (1 + s/ω₃) / (1 + s/(Q₄ω₄) + s²/ω₄²)`,
//!   `f₃ = f₄ = 12.5 Hz`, `Q₄ = 0.63`;
//! - upward step `H_s = (1 + s/(Q₅ω₅) + s²/ω₅²) / (1 + s/(Q₆ω₆) + s²/ω₆²) · (ω₅/ω₆)²`,
//!   `f₅ = 2.37 Hz`, `Q₅ = 0.91`, `f₆ = 3.35 Hz`, `Q₆ = 0.91`.
//!
//! [`wk_response`] evaluates the analogue definition; [`WkFilter`] is its real-time
//! realisation, each section mapped by the bilinear transform pre-warped at the section's own
//! characteristic frequency (so each section's response is exact there; the cascade stays
//! within a few tenths of a percent of the analogue one well below Nyquist, see the tests).

use num_complex::Complex;

use crate::{BiquadCoefficients, Cascade, ConfigError, Process, Real};

/// The `W_k` parameters of ISO 2631-1 Table A.1: `(f₁, Q₁, f₂, Q₂, f₃, f₄, Q₄, f₅, Q₅, f₆, Q₆)`.
const F1: f64 = 0.4;
const F2: f64 = 100.0;
const Q12: f64 = core::f64::consts::FRAC_1_SQRT_2;
const F3: f64 = 12.5;
const F4: f64 = 12.5;
const Q4: f64 = 0.63;
const F5: f64 = 2.37;
const Q5: f64 = 0.91;
const F6: f64 = 3.35;
const Q6: f64 = 0.91;

const TAU: f64 = core::f64::consts::TAU;

/// One analogue section `(b₀ + b₁s + b₂s²)/(a₀ + a₁s + a₂s²)` and its pre-warping frequency (rad/s).
struct Analogue {
    b: [f64; 3],
    a: [f64; 3],
    warp_rad_s: f64,
}

fn sections() -> [Analogue; 4] {
    let (w1, w2, w3, w4, w5, w6) = (TAU * F1, TAU * F2, TAU * F3, TAU * F4, TAU * F5, TAU * F6);
    [
        Analogue { b: [0.0, 0.0, 1.0], a: [w1 * w1, w1 / Q12, 1.0], warp_rad_s: w1 },
        Analogue { b: [w2 * w2, 0.0, 0.0], a: [w2 * w2, w2 / Q12, 1.0], warp_rad_s: w2 },
        Analogue { b: [1.0, 1.0 / w3, 0.0], a: [1.0, 1.0 / (Q4 * w4), 1.0 / (w4 * w4)], warp_rad_s: w4 },
        Analogue {
            b: [1.0, 1.0 / (Q5 * w5), 1.0 / (w5 * w5)].map(|c| c * (w5 * w5) / (w6 * w6)),
            a: [1.0, 1.0 / (Q6 * w6), 1.0 / (w6 * w6)],
            warp_rad_s: w6,
        },
    ]
}

/// The analogue `W_k(i·2πf)` (dimensionless) at frequency `frequency_hz` (Hz, either sign).
///
/// ```
/// let w = rild_dsp::wk_response(5.0).norm();
/// assert!((w - 1.039).abs() < 0.005); // ISO 2631-1 Table 3: 1039/1000 at 5 Hz
/// ```
pub fn wk_response(frequency_hz: f64) -> Complex<f64> {
    let s = Complex::new(0.0, TAU * frequency_hz);
    sections().iter().fold(Complex::new(1.0, 0.0), |h, sec| {
        let num = Complex::new(sec.b[0], 0.0) + s * sec.b[1] + s * s * sec.b[2];
        let den = Complex::new(sec.a[0], 0.0) + s * sec.a[1] + s * s * sec.a[2];
        h * num / den
    })
}

/// Real-time `W_k` filter: acceleration (m/s²) in, weighted acceleration (m/s²) out.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WkFilter<T> {
    cascade: Cascade<T, 4>,
}

impl<T: Real> WkFilter<T> {
    /// Builds the filter for sample period `dt_s` (s). The low-pass band limit (100 Hz) must lie
    /// below Nyquist: `dt_s < 1/200 s`.
    ///
    /// ```
    /// use rild_dsp::{Process, WkFilter};
    /// let mut wk = WkFilter::<f64>::new(0.001).unwrap();
    /// assert_eq!(wk.process(0.0), 0.0);
    /// assert!(WkFilter::<f64>::new(0.01).is_err());
    /// ```
    pub fn new(dt_s: f64) -> Result<Self, ConfigError> {
        let dt = ConfigError::positive("dt_s", dt_s)?;
        let nyquist_dt = 0.5 / F2;
        if dt >= nyquist_dt {
            return Err(ConfigError::OutOfRange { parameter: "dt_s", value: dt, min: 0.0, max: nyquist_dt });
        }
        let mut coefficients = [BiquadCoefficients::identity(); 4];
        for (c, sec) in coefficients.iter_mut().zip(sections()) {
            // s → K(1 − z⁻¹)/(1 + z⁻¹), K = ω_w / tan(ω_w Δt/2), times (1 + z⁻¹)².
            let k = sec.warp_rad_s / num_traits::Float::tan(sec.warp_rad_s * dt / 2.0);
            let map = |p: [f64; 3]| {
                let (p0, p1, p2) = (p[0], p[1] * k, p[2] * k * k);
                [p0 + p1 + p2, 2.0 * (p0 - p2), p0 - p1 + p2].map(T::from_f64)
            };
            *c = BiquadCoefficients::new(map(sec.b), map(sec.a))?;
        }
        Ok(Self { cascade: Cascade::new(coefficients) })
    }

    /// The discrete response at `omega_rad_s` for sample period `dt_s`.
    pub fn discrete_response(&self, omega_rad_s: T, dt_s: T) -> Complex<T> {
        self.cascade.discrete_response(omega_rad_s, dt_s)
    }

    /// Returns to rest.
    pub fn reset(&mut self) {
        self.cascade.reset();
    }
}

impl<T: Real> Process<T> for WkFilter<T> {
    #[inline]
    fn process(&mut self, x: T) -> T {
        self.cascade.process(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Nominal one-third-octave centre frequencies 0.1 Hz … 400 Hz (band numbers −10 … 26).
    const BANDS_HZ: [f64; 37] = [
        0.1, 0.125, 0.16, 0.2, 0.25, 0.315, 0.4, 0.5, 0.63, 0.8, 1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0,
        6.3, 8.0, 10.0, 12.5, 16.0, 20.0, 25.0, 31.5, 40.0, 50.0, 63.0, 80.0, 100.0, 125.0, 160.0, 200.0,
        250.0, 315.0, 400.0,
    ];

    /// ISO 2631-1:1997 Table 3, `W_k` × 1000 at [`BANDS_HZ`] (the table is evaluated at the
    /// nominal frequencies: at 0.125 Hz it matches 0.125, not 10^(−0.9) = 0.1259).
    const TABLE_3: [f64; 37] = [
        31.2, 48.6, 79.0, 121.0, 182.0, 263.0, 352.0, 418.0, 459.0, 477.0, 482.0, 484.0, 494.0, 531.0, 631.0,
        804.0, 967.0, 1039.0, 1054.0, 1036.0, 988.0, 902.0, 768.0, 636.0, 513.0, 405.0, 314.0, 246.0, 186.0,
        132.0, 88.7, 54.0, 28.5, 15.2, 7.90, 3.98, 1.95,
    ];

    /// The analogue definition reproduces every tabulated value to the table's rounding: the
    /// table gives three significant figures, so half a unit in the third digit (≤ 0.5 %
    /// relative, 0.65 % at 79.0); 0.7 % allows for that and nothing more.
    #[test]
    fn analogue_matches_table_3() {
        for (&f, tabulated) in BANDS_HZ.iter().zip(&TABLE_3) {
            let w = wk_response(f).norm() * 1000.0;
            let rel = (w - tabulated).abs() / tabulated;
            assert!(rel < 7e-3, "{f:.4} Hz: {w:.3} vs {tabulated} ({rel:.2e})");
        }
    }

    /// The bilinear realisation at 2 kHz follows the analogue one within 0.5 % up to 50 Hz (the
    /// frequency warping error of the unwarped sections grows like (ωΔt)²/12) and is exact in
    /// phase to 0.01 rad up to 20 Hz.
    #[test]
    fn discrete_follows_analogue() {
        let dt = 0.0005;
        let wk = WkFilter::<f64>::new(dt).unwrap();
        for &f in BANDS_HZ.iter().filter(|f| **f <= 50.0) {
            let a = wk_response(f);
            let d = wk.discrete_response(TAU * f, dt);
            let rel = (d.norm() - a.norm()).abs() / a.norm();
            assert!(rel < 5e-3, "{f} Hz: {} vs {} ({rel:.2e})", d.norm(), a.norm());
            if f <= 20.0 {
                assert!((d / a).arg().abs() < 1e-2, "{f} Hz: phase {}", (d / a).arg());
            }
        }
    }

    /// A steady sinusoid through the filter comes out scaled by `|W_k|` (time-domain check of
    /// the sections' coefficients, independent of `discrete_response`).
    #[test]
    fn sinusoid_is_weighted() {
        let dt = 0.0005;
        let f = 6.3;
        let mut wk = WkFilter::<f64>::new(dt).unwrap();
        let n = (20.0 / dt) as usize;
        let y: Vec<f64> = (0..n).map(|k| wk.process((TAU * f * k as f64 * dt).sin())).collect();
        let tail = &y[n / 2..];
        let rms = (tail.iter().map(|v| v * v).sum::<f64>() / tail.len() as f64).sqrt();
        let expected = wk_response(f).norm() / 2f64.sqrt();
        assert!((rms - expected).abs() < 5e-3 * expected, "{rms} vs {expected}");
    }
}
