//! Zero padding of the record before the FFT, and the FFT-friendly length it rounds up to.

use super::FrequencyDomainModel;
use crate::AnalysisError;

/// Zero padding of the record before the FFT.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Padding {
    /// Padded length as a multiple of the record length, before the decay time is added
    /// (≥ 1; the default 2 is the doubling docs/theory.md §3 describes).
    pub factor: f64,
    /// Extra trailing time (s); `None` chooses `ln(10⁶)/σ_min` from the model's eigenvalues.
    pub decay_time_s: Option<f64>,
}

impl Default for Padding {
    /// Factor 2 plus the automatic decay time.
    fn default() -> Self {
        Self { factor: 2.0, decay_time_s: None }
    }
}

impl FrequencyDomainModel {
    /// FFT length used for a record of `samples` samples at `dt_s` with `padding`.
    pub fn padded_length(
        &self,
        samples: usize,
        dt_s: f64,
        padding: &Padding,
    ) -> Result<usize, AnalysisError> {
        if !(padding.factor.is_finite() && padding.factor >= 1.0) {
            return Err(AnalysisError::Parameter {
                parameter: "padding.factor",
                value: padding.factor,
                reason: "must be at least 1",
            });
        }
        let decay = match padding.decay_time_s {
            Some(t) if t.is_finite() && t >= 0.0 => t,
            Some(t) => {
                return Err(AnalysisError::Parameter {
                    parameter: "padding.decay_time_s",
                    value: t,
                    reason: "must be finite and non-negative",
                });
            }
            None => {
                let s = self.slowest_decay_rate_per_s;
                if !(s.is_finite() && s > 1e-9) {
                    return Err(AnalysisError::Parameter {
                        parameter: "slowest_decay_rate_per_s",
                        value: s,
                        reason: "a mode is (nearly) undamped: give padding.decay_time_s explicitly",
                    });
                }
                1e6_f64.ln() / s
            }
        };
        let required = (padding.factor * samples as f64 + decay / dt_s).ceil();
        // Sized before anything is allocated: the time buffer, the record's spectrum and the
        // FFT scratch take at least 40 bytes per padded sample; an (almost) undamped mode or
        // a tiny step makes `decay / dt_s` astronomically large, even infinite.
        let bytes = if required.is_finite() && required < 1e30 { required as u128 * 40 } else { u128::MAX };
        crate::budget::check(bytes, || {
            format!(
                "padding {samples} samples at dt_s = {dt_s} s to {required:e} (factor {} plus a decay time of {decay:e} s{})",
                padding.factor,
                if padding.decay_time_s.is_none() {
                    format!(
                        ", ln(10⁶)/σ for the slowest decay rate σ = {:e} 1/s; give padding.decay_time_s to shorten it",
                        self.slowest_decay_rate_per_s
                    )
                } else {
                    String::new()
                }
            )
        })?;
        let required = usize::try_from(bytes / 40).unwrap_or(usize::MAX);
        Ok(fft_friendly_length(required.max(samples).max(2)))
    }
}

/// Smallest even `N ≥ n` whose prime factors are 2, 3, 5 and 7 (fast mixed-radix FFT sizes),
/// found by enumerating `3^a·5^b·7^c` and doubling each up to `n` (O(log³ n) steps, so it is
/// fast for any `n`); `usize::MAX` when no such `N` fits in a `usize`.
///
/// ```
/// assert_eq!(rild_structures::fft_friendly_length(1_000_001), 1_000_188); // 2²·3⁶·7³
/// ```
pub fn fft_friendly_length(n: usize) -> usize {
    let n = n.max(2) as u128;
    let mut best = n.next_power_of_two();
    let mut p7 = 1_u128;
    while p7 < 2 * n {
        let mut p5 = p7;
        while p5 < 2 * n {
            let mut p3 = p5;
            while p3 < 2 * n {
                let mut m = 2 * p3;
                while m < n {
                    m *= 2;
                }
                best = best.min(m);
                p3 *= 3;
            }
            p5 *= 5;
        }
        p7 *= 7;
    }
    usize::try_from(best).unwrap_or(usize::MAX)
}
