//! The mean period of a record (Rathje, Abrahamson & Bray 1998): the Fourier-amplitude-squared
//! weighted mean of `1/f` over a band, a one-number measure of a ground motion's frequency
//! content (long-period records have a large mean period).

use rustfft::FftPlanner;
use rustfft::num_complex::Complex;

use crate::ConfigError;

/// `T_m = Σ C²(f)/f / Σ C²(f)` (s) over the FFT bins with `f_lo ≤ f ≤ f_hi`, `C` the Fourier
/// amplitude of `x` sampled at `dt_s` (Rathje et al. use 0.25–20 Hz).
///
/// ```
/// // A 2 Hz sine: its mean period is its period.
/// let dt = 0.01;
/// let x: Vec<f64> = (0..1000).map(|k| (std::f64::consts::TAU * 2.0 * k as f64 * dt).sin()).collect();
/// let tm = rild_dsp::mean_period_s(&x, dt, (0.25, 20.0)).unwrap();
/// assert!((tm - 0.5).abs() < 1e-3, "{tm}");
/// ```
pub fn mean_period_s(x: &[f64], dt_s: f64, band_hz: (f64, f64)) -> Result<f64, ConfigError> {
    let dt = ConfigError::positive("dt_s", dt_s)?;
    let (lo, hi) = band_hz;
    let lo = ConfigError::positive("band low (Hz)", lo)?;
    if !(hi > lo && hi.is_finite()) {
        return Err(ConfigError::OutOfRange {
            parameter: "band high (Hz)",
            value: hi,
            min: lo,
            max: f64::MAX,
        });
    }
    let n = x.len();
    if n < 2 {
        return Err(ConfigError::OutOfRange {
            parameter: "record length",
            value: n as f64,
            min: 2.0,
            max: f64::MAX,
        });
    }
    let mut buffer: Vec<Complex<f64>> = x.iter().map(|&v| Complex::new(v, 0.0)).collect();
    FftPlanner::new().plan_fft_forward(n).process(&mut buffer);
    let df = 1.0 / (n as f64 * dt);
    let (mut weighted, mut total) = (0.0, 0.0);
    for (k, c) in buffer.iter().enumerate().take(n / 2 + 1).skip(1) {
        let f = k as f64 * df;
        if f < lo || f > hi {
            continue;
        }
        let power = c.norm_sqr();
        weighted += power / f;
        total += power;
    }
    if total > 0.0 {
        Ok(weighted / total)
    } else {
        Err(ConfigError::OutOfRange {
            parameter: "energy in band",
            value: 0.0,
            min: f64::MIN_POSITIVE,
            max: f64::MAX,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_tones_weight_their_periods_by_amplitude_squared() {
        // Amplitudes 1 at 1 Hz and 2 at 4 Hz, each on an FFT bin: T_m = (1·1 + 4·0.25)/(1 + 4).
        let dt = 0.01;
        let x: Vec<f64> = (0..2000_u32)
            .map(|k| {
                let t = f64::from(k) * dt;
                (std::f64::consts::TAU * t).sin() + 2.0 * (std::f64::consts::TAU * 4.0 * t).cos()
            })
            .collect();
        let tm = mean_period_s(&x, dt, (0.25, 20.0)).unwrap();
        assert!((tm - 2.0 / 5.0).abs() < 1e-9, "{tm}");
        // Outside the band, a tone does not count.
        let tm = mean_period_s(&x, dt, (2.0, 20.0)).unwrap();
        assert!((tm - 0.25).abs() < 1e-9, "{tm}");
    }

    #[test]
    fn bad_inputs_are_refused() {
        assert!(mean_period_s(&[1.0, 2.0], 0.0, (0.25, 20.0)).is_err());
        assert!(mean_period_s(&[1.0, 2.0], 0.01, (2.0, 1.0)).is_err());
        assert!(mean_period_s(&[1.0], 0.01, (0.25, 20.0)).is_err());
        assert!(mean_period_s(&[0.0; 100], 0.01, (0.25, 20.0)).is_err());
    }
}
