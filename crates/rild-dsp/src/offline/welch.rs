//! Welch's averaged-periodogram power spectral density.

use rustfft::FftPlanner;

use crate::ConfigError;

/// One-sided power spectral density.
#[derive(Clone, Debug, PartialEq)]
pub struct Psd {
    /// Bin frequencies `k/(segment_len·Δt)` (Hz), `0 ≤ k ≤ segment_len/2`.
    pub frequency_hz: Vec<f64>,
    /// Density in (signal unit)²/Hz; `Σ density·Δf` is the signal's variance.
    pub density: Vec<f64>,
}

/// Welch PSD of `x` sampled every `dt_s`: periodic Hann windows of `segment_len` samples
/// overlapping by `overlap_len < segment_len`, each segment's mean removed, one-sided
/// density scaling — the defaults of `scipy.signal.welch(x, fs, nperseg, noverlap)`.
///
/// ```
/// let x: Vec<f64> = (0..4096).map(|n| (2.0 * std::f64::consts::PI * 0.125 * n as f64).sin()).collect();
/// let psd = rild_dsp::welch_psd(&x, 1.0, 256, 128).unwrap();
/// let peak = psd.density.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1)).unwrap().0;
/// assert_eq!(psd.frequency_hz[peak], 0.125);
/// ```
pub fn welch_psd(x: &[f64], dt_s: f64, segment_len: usize, overlap_len: usize) -> Result<Psd, ConfigError> {
    let dt = ConfigError::positive("dt_s", dt_s)?;
    let m = ConfigError::count("segment_len", segment_len, 2, x.len().max(2))?;
    ConfigError::count("signal length", x.len(), m, usize::MAX)?;
    let overlap = ConfigError::count("overlap_len", overlap_len, 0, m - 1)?;
    let step = m - overlap;
    let window: Vec<f64> =
        (0..m).map(|i| 0.5 - 0.5 * (2.0 * core::f64::consts::PI * i as f64 / m as f64).cos()).collect();
    let window_power: f64 = window.iter().map(|w| w * w).sum();
    let fft = FftPlanner::new().plan_fft_forward(m);
    let mut buffer = super::zeros(m);
    let mut scratch = super::zeros(fft.get_inplace_scratch_len());
    let bins = m / 2 + 1;
    let mut density = vec![0.0; bins];
    let mut segments = 0_usize;
    for segment in x.windows(m).step_by(step) {
        let mean = segment.iter().sum::<f64>() / m as f64;
        for ((b, s), w) in buffer.iter_mut().zip(segment).zip(&window) {
            *b = crate::Complex::new((s - mean) * w, 0.0);
        }
        fft.process_with_scratch(&mut buffer, &mut scratch);
        for (d, b) in density.iter_mut().zip(&buffer) {
            *d += b.norm_sqr();
        }
        segments += 1;
    }
    let scale = dt / (window_power * segments as f64);
    for (k, d) in density.iter_mut().enumerate() {
        // Fold the negative frequencies onto the positive ones (not DC, not an even Nyquist bin).
        let fold = if k == 0 || (m.is_multiple_of(2) && k == m / 2) { 1.0 } else { 2.0 };
        *d *= scale * fold;
    }
    let frequency_hz = (0..bins).map(|k| k as f64 / (m as f64 * dt)).collect();
    Ok(Psd { frequency_hz, density })
}

/// H1 estimate of the transfer function from `x` to `y`: `H₁ = S_xy / S_xx` (cross- over
/// auto-spectrum, Welch-averaged as [`welch_psd`]), with the magnitude-squared coherence
/// `γ² = |S_xy|² / (S_xx S_yy)`.
#[derive(Clone, Debug, PartialEq)]
pub struct TransferEstimate {
    /// Bin frequencies (Hz), as [`Psd::frequency_hz`].
    pub frequency_hz: Vec<f64>,
    /// `H₁(f)` (output unit per input unit); NaN where the input has no power.
    pub transfer: Vec<crate::Complex<f64>>,
    /// Coherence `γ²` in `[0, 1]`; NaN where either signal has no power.
    pub coherence: Vec<f64>,
}

/// H1 transfer estimate from input `x` to output `y` (same length, sampled every `dt_s`),
/// periodic Hann windows of `segment_len` samples overlapping by `overlap_len`, each
/// segment's mean removed. H1 is unbiased by noise on the output (not on the input).
///
/// ```
/// // y = 2·x delayed by one sample: |H| = 2 at every frequency.
/// let x: Vec<f64> = (0..4096).map(|n| ((n * 7919) % 1013) as f64 / 1013.0 - 0.5).collect();
/// let y: Vec<f64> = std::iter::once(0.0).chain(x.iter().map(|v| 2.0 * v)).take(x.len()).collect();
/// let h = rild_dsp::welch_h1(&x, &y, 0.01, 256, 128).unwrap();
/// assert!((h.transfer[20].norm() - 2.0).abs() < 0.05);
/// ```
pub fn welch_h1(
    x: &[f64],
    y: &[f64],
    dt_s: f64,
    segment_len: usize,
    overlap_len: usize,
) -> Result<TransferEstimate, ConfigError> {
    let dt = ConfigError::positive("dt_s", dt_s)?;
    let m = ConfigError::count("segment_len", segment_len, 2, x.len().max(2))?;
    ConfigError::count("signal length", x.len(), m, usize::MAX)?;
    ConfigError::count("output length", y.len(), x.len(), x.len())?;
    let overlap = ConfigError::count("overlap_len", overlap_len, 0, m - 1)?;
    let step = m - overlap;
    let window: Vec<f64> =
        (0..m).map(|i| 0.5 - 0.5 * (2.0 * core::f64::consts::PI * i as f64 / m as f64).cos()).collect();
    let fft = FftPlanner::new().plan_fft_forward(m);
    let mut bx = super::zeros(m);
    let mut by = super::zeros(m);
    let mut scratch = super::zeros(fft.get_inplace_scratch_len());
    let bins = m / 2 + 1;
    let mut sxx = vec![0.0; bins];
    let mut syy = vec![0.0; bins];
    let mut sxy = super::zeros(bins);
    let mut start = 0;
    while start + m <= x.len() {
        for (buffer, signal) in [(&mut bx, &x[start..start + m]), (&mut by, &y[start..start + m])] {
            let mean = signal.iter().sum::<f64>() / m as f64;
            for ((b, s), w) in buffer.iter_mut().zip(signal).zip(&window) {
                *b = crate::Complex::new((s - mean) * w, 0.0);
            }
            fft.process_with_scratch(buffer, &mut scratch);
        }
        for k in 0..bins {
            sxx[k] += bx[k].norm_sqr();
            syy[k] += by[k].norm_sqr();
            sxy[k] += bx[k].conj() * by[k];
        }
        start += step;
    }
    let transfer = sxy
        .iter()
        .zip(&sxx)
        .map(|(c, a)| if *a > 0.0 { c / a } else { crate::Complex::new(f64::NAN, f64::NAN) })
        .collect();
    let coherence = sxy
        .iter()
        .zip(sxx.iter().zip(&syy))
        .map(|(c, (a, b))| if *a > 0.0 && *b > 0.0 { (c.norm_sqr() / (a * b)).min(1.0) } else { f64::NAN })
        .collect();
    let frequency_hz = (0..bins).map(|k| k as f64 / (m as f64 * dt)).collect();
    Ok(TransferEstimate { frequency_hz, transfer, coherence })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// H1 of white noise through a known biquad recovers the biquad's response: with 90
    /// averaged segments the random error of |H1| is about 1/√(2·90·γ²) at full coherence, but
    /// a noiseless linear filter has γ² → 1 up to window leakage, so the estimate is within
    /// 2 % in magnitude wherever the response is not steep within a bin (below 0.2·fs here).
    #[test]
    fn h1_recovers_a_biquad() {
        use crate::{Biquad, BiquadCoefficients, Process};
        let dt = 0.01;
        let c = BiquadCoefficients::<f64>::butterworth_lowpass(10.0, dt).unwrap();
        let mut filter = Biquad::new(c);
        // xorshift64: a broadband, deterministic input without a dependency.
        let mut state = 0x9E37_79B9_7F4A_7C15_u64;
        let x: Vec<f64> = (0..23_040)
            .map(|_| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                (state >> 11) as f64 / (1_u64 << 53) as f64 - 0.5
            })
            .collect();
        let y: Vec<f64> = x.iter().map(|v| filter.process(*v)).collect();
        let h = welch_h1(&x, &y, dt, 512, 256).unwrap();
        for (k, f) in h.frequency_hz.iter().enumerate().skip(1).filter(|(_, f)| **f < 20.0) {
            let exact = c.discrete_response(2.0 * core::f64::consts::PI * f, dt);
            let rel = (h.transfer[k] - exact).norm() / exact.norm();
            assert!(rel < 0.02, "{f} Hz: {} vs {} ({rel})", h.transfer[k], exact);
            assert!(h.coherence[k] > 0.99, "{f} Hz: coherence {}", h.coherence[k]);
        }
    }

    #[test]
    fn h1_rejects_mismatched_lengths() {
        assert!(welch_h1(&[0.0; 100], &[0.0; 99], 0.01, 50, 25).is_err());
    }

    /// Parseval: the integrated density equals the variance of a zero-mean periodic signal
    /// whose tones sit on bin centres (to rounding, since the Hann window's power is exact).
    #[test]
    fn integrated_density_is_the_variance() {
        let n = 8192_u32;
        let dt = 0.01;
        let x: Vec<f64> = (0..n)
            .map(|i| {
                let t = f64::from(i) * dt;
                2.0 * (2.0 * core::f64::consts::PI * 6.25 * t).sin()
                    + 0.5 * (2.0 * core::f64::consts::PI * 12.5 * t).cos()
            })
            .collect();
        let psd = welch_psd(&x, dt, 512, 256).unwrap();
        let df = psd.frequency_hz[1];
        let power: f64 = psd.density.iter().sum::<f64>() * df;
        let variance = 2.0_f64.powi(2) / 2.0 + 0.5_f64.powi(2) / 2.0;
        assert!((power - variance).abs() < 1e-9 * variance, "{power} vs {variance}");
    }

    #[test]
    fn rejects_bad_segments() {
        let x = vec![0.0; 100];
        assert!(welch_psd(&x, 0.01, 200, 0).is_err());
        assert!(matches!(
            welch_psd(&x, 0.01, 50, 50),
            Err(ConfigError::BadCount { parameter: "overlap_len", value: 50, .. })
        ));
    }
}
