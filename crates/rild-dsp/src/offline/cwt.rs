//! Continuous wavelet transform with the analytic complex Morlet wavelet, and its ridge
//! (the dominant frequency over time; the reference check of docs/theory.md §7).
//!
//! Wavelet in the frequency domain `Ψ̂(ω) = 2·exp(−(ω − ω₀)²/2)` for `ω > 0`, 0 otherwise
//! (the admissibility correction `e^{−ω₀²/2}` is below 2e-8 for `ω₀ ≥ 6` and is dropped).
//! At the scale `s = ω₀/(2πf)` the coefficient row is `W_f = IFFT[X(ω)·Ψ̂(sω)]`, the
//! `1/s`-normalised transform, so a tone `A cos(Ωt)` gives `|W_f| = A·exp(−(sΩ − ω₀)²/2)`:
//! modulus `A` on the ridge, and the ridge exactly at `f = Ω/2π`. The time resolution at
//! frequency `f` is about `√2·s`; coefficients within that of the record ends are distorted
//! (cone of influence). Zero padding suppresses circular wrap-around.

use std::sync::Arc;

use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};

use crate::ConfigError;

/// Moduli of the CWT, one row per analysis frequency.
#[derive(Clone, Debug, PartialEq)]
pub struct Scalogram {
    /// Analysis frequencies (Hz), strictly increasing.
    pub frequency_hz: Vec<f64>,
    /// `|W|` row-major: `magnitude[k * samples + n]` at frequency `k`, sample `n`.
    pub magnitude: Vec<f64>,
    /// Samples per row.
    pub samples: usize,
}

impl Scalogram {
    /// `|W|` at frequency index `k`, sample `n` (`None` out of range).
    pub fn at(&self, k: usize, n: usize) -> Option<f64> {
        if n < self.samples { self.magnitude.get(k * self.samples + n).copied() } else { None }
    }

    /// Ridge: per sample, the frequency (Hz) of the largest `|W|` (the lowest such row on a
    /// tie, as [`MorletCwt::ridge_hz`] picks it, so the two agree bit for bit), refined by a
    /// parabola through the neighbouring rows (in log frequency).
    pub fn ridge_hz(&self) -> Vec<f64> {
        let rows = self.frequency_hz.len();
        (0..self.samples)
            .map(|n| {
                let column = |k: usize| self.at(k, n).unwrap_or(0.0);
                let mut best = (0, f64::NEG_INFINITY);
                for k in 0..rows {
                    let m = column(k);
                    if m > best.1 {
                        best = (k, m);
                    }
                }
                let best = best.0;
                let below = best.checked_sub(1).map(column);
                let above = if best + 1 < rows { Some(column(best + 1)) } else { None };
                refine(&self.frequency_hz, best, below, column(best), above)
            })
            .collect()
    }
}

/// Frequency at the vertex of the parabola through `(k−1, k, k+1)`, interpolated in log f;
/// the grid frequency itself at the grid's edges.
fn refine(frequency_hz: &[f64], k: usize, below: Option<f64>, at: f64, above: Option<f64>) -> f64 {
    let f = |i: usize| frequency_hz.get(i).copied().unwrap_or(f64::NAN);
    match (below, above) {
        (Some(ym), Some(yp)) => {
            let den = ym - 2.0 * at + yp;
            let delta = if den < 0.0 { (0.5 * (ym - yp) / den).clamp(-0.5, 0.5) } else { 0.0 };
            let neighbour = if delta >= 0.0 { f(k + 1) } else { f(k - 1) };
            (f(k).ln() + delta.abs() * (neighbour.ln() - f(k).ln())).exp()
        }
        _ => f(k),
    }
}

/// Plan for complex-Morlet CWTs of records of one length at a fixed set of frequencies.
pub struct MorletCwt {
    len: usize,
    dt_s: f64,
    omega0: f64,
    frequency_hz: Vec<f64>,
    forward: Arc<dyn Fft<f64>>,
    inverse: Arc<dyn Fft<f64>>,
    spectrum: Vec<Complex<f64>>,
    row: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
}

impl MorletCwt {
    /// Plans for `signal_len` samples at period `dt_s`, analysis frequencies `frequency_hz`
    /// (strictly increasing, in `(0, 1/(2Δt))`), wavelet centre `omega0` (≥ 5; 6 is usual:
    /// larger gives finer frequency and coarser time resolution), FFT length
    /// `padded_len ≥ signal_len`.
    ///
    /// ```
    /// use rild_dsp::MorletCwt;
    /// let f = MorletCwt::log_frequencies(0.1, 5.0, 60).unwrap();
    /// let cwt = MorletCwt::new(1000, 0.01, f, 6.0, 2048).unwrap();
    /// assert_eq!(cwt.frequency_hz().len(), 60);
    /// ```
    pub fn new(
        signal_len: usize,
        dt_s: f64,
        frequency_hz: Vec<f64>,
        omega0: f64,
        padded_len: usize,
    ) -> Result<Self, ConfigError> {
        ConfigError::count("signal_len", signal_len, 1, usize::MAX)?;
        ConfigError::count("padded_len", padded_len, signal_len, usize::MAX)?;
        let dt = ConfigError::positive("dt_s", dt_s)?;
        ConfigError::in_range("omega0", omega0, 5.0, 1e3)?;
        ConfigError::count("frequency count", frequency_hz.len(), 1, usize::MAX)?;
        let mut previous = 0.0;
        for &f in &frequency_hz {
            ConfigError::in_range("frequency_hz", f, previous, 0.5 / dt)?;
            if f <= previous {
                return Err(ConfigError::OutOfRange {
                    parameter: "frequency_hz",
                    value: f,
                    min: previous,
                    max: 0.5 / dt,
                });
            }
            previous = f;
        }
        let mut planner = FftPlanner::new();
        let forward = planner.plan_fft_forward(padded_len);
        let inverse = planner.plan_fft_inverse(padded_len);
        let scratch = super::zeros(forward.get_inplace_scratch_len().max(inverse.get_inplace_scratch_len()));
        Ok(Self {
            len: signal_len,
            dt_s,
            omega0,
            frequency_hz,
            forward,
            inverse,
            spectrum: super::zeros(padded_len),
            row: super::zeros(padded_len),
            scratch,
        })
    }

    /// `count ≥ 2` frequencies spaced geometrically from `min_hz` to `max_hz` inclusive.
    ///
    /// ```
    /// let f = rild_dsp::MorletCwt::log_frequencies(1.0, 100.0, 3).unwrap();
    /// assert!((f[1] - 10.0).abs() < 1e-12);
    /// ```
    pub fn log_frequencies(min_hz: f64, max_hz: f64, count: usize) -> Result<Vec<f64>, ConfigError> {
        let lo = ConfigError::positive("min_hz", min_hz)?;
        let hi = ConfigError::in_range("max_hz", max_hz, lo, f64::MAX)?;
        let count = ConfigError::count("count", count, 2, usize::MAX)?;
        let ratio = (hi / lo).ln() / (count - 1) as f64;
        Ok((0..count).map(|i| lo * (ratio * i as f64).exp()).collect())
    }

    /// Analysis frequencies (Hz).
    pub fn frequency_hz(&self) -> &[f64] {
        &self.frequency_hz
    }

    fn load(&mut self, x: &[f64]) -> Result<(), ConfigError> {
        ConfigError::count("signal length", x.len(), self.len, self.len)?;
        for (i, s) in self.spectrum.iter_mut().enumerate() {
            *s = Complex::new(x.get(i).copied().unwrap_or(0.0), 0.0);
        }
        self.forward.process_with_scratch(&mut self.spectrum, &mut self.scratch);
        Ok(())
    }

    /// Computes row `k` into `self.row` (unscaled IFFT) from the loaded spectrum.
    fn compute_row(&mut self, k: usize) {
        let n = self.spectrum.len();
        let f = self.frequency_hz.get(k).copied().unwrap_or(f64::NAN);
        let scale = self.omega0 / (2.0 * core::f64::consts::PI * f);
        let bin_rad_s = 2.0 * core::f64::consts::PI / (n as f64 * self.dt_s);
        for (j, (r, s)) in self.row.iter_mut().zip(&self.spectrum).enumerate() {
            let w = if j > 0 && 2 * j <= n {
                let u = scale * bin_rad_s * j as f64 - self.omega0;
                2.0 * (-0.5 * u * u).exp()
            } else {
                0.0
            };
            *r = s * (w / n as f64);
        }
        self.inverse.process_with_scratch(&mut self.row, &mut self.scratch);
    }

    /// The full scalogram `|W|` of `x`.
    pub fn scalogram(&mut self, x: &[f64]) -> Result<Scalogram, ConfigError> {
        self.load(x)?;
        let rows = self.frequency_hz.len();
        let mut magnitude = Vec::with_capacity(rows * self.len);
        for k in 0..rows {
            self.compute_row(k);
            magnitude.extend(self.row.iter().take(self.len).map(|c| c.norm()));
        }
        Ok(Scalogram { frequency_hz: self.frequency_hz.clone(), magnitude, samples: self.len })
    }

    /// The ridge of `x` (see [`Scalogram::ridge_hz`]) row by row, without storing the
    /// scalogram: memory O(record length) instead of O(record × frequencies).
    pub fn ridge_hz(&mut self, x: &[f64]) -> Result<Vec<f64>, ConfigError> {
        self.load(x)?;
        let n = self.len;
        let mut best = vec![(0_usize, f64::NEG_INFINITY, None::<f64>, None::<f64>); n];
        let mut previous = vec![0.0; n];
        for k in 0..self.frequency_hz.len() {
            self.compute_row(k);
            for ((b, p), c) in best.iter_mut().zip(previous.iter_mut()).zip(&self.row) {
                let m = c.norm();
                if m > b.1 {
                    *b = (k, m, k.checked_sub(1).map(|_| *p), None);
                } else if b.0 + 1 == k {
                    b.3 = Some(m);
                }
                *p = m;
            }
        }
        Ok(best
            .into_iter()
            .map(|(k, m, below, above)| refine(&self.frequency_hz, k, below, m, above))
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::PI;

    /// A steady tone: modulus A on the ridge and the ridge at the tone's frequency, away from
    /// the record ends (three wavelet widths), to 1e-3 relative (grid of 1.6 % steps refined
    /// by a parabola; the Gaussian ridge is exactly parabolic in log f only to second order).
    #[test]
    fn tone_ridge_and_modulus() {
        let dt = 0.01;
        let n = 4000;
        let x: Vec<f64> = (0..n).map(|i| 1.7 * (2.0 * PI * 1.3 * i as f64 * dt).cos()).collect();
        let f = MorletCwt::log_frequencies(0.5, 4.0, 130).unwrap();
        let mut cwt = MorletCwt::new(n, dt, f, 6.0, 8192).unwrap();
        let ridge = cwt.ridge_hz(&x).unwrap();
        let full = cwt.scalogram(&x).unwrap();
        assert_eq!(full.ridge_hz(), ridge);
        // A silent record ties every row at every sample: both take the lowest.
        let silent = vec![0.0; n];
        let lowest = cwt.ridge_hz(&silent).unwrap();
        assert_eq!(cwt.scalogram(&silent).unwrap().ridge_hz(), lowest);
        assert!(lowest.iter().all(|&r| r == 0.5), "{:?}", &lowest[..3]);
        let edge = (3.0 * 6.0 / (2.0 * PI * 1.3) / dt) as usize;
        for &r in &ridge[edge..n - edge] {
            assert!((r - 1.3).abs() < 1.3e-3, "ridge {r}");
        }
        let k = full.frequency_hz.iter().position(|&v| v > 1.3).unwrap();
        let peak = (edge..n - edge)
            .map(|i| full.at(k, i).unwrap().max(full.at(k - 1, i).unwrap()))
            .fold(0.0, f64::max);
        assert!(peak < 1.7 * (1.0 + 1e-3) && peak > 1.7 * 0.99);
    }

    /// Linear chirp 0.5 → 3 Hz over 40 s: the ridge follows the instantaneous frequency
    /// `f(t) = f₀ + k t`. Expanding the phase to second order about `t = b`, the transform of
    /// a chirp of rate `c = 2πk` is `|W(s)| ∝ (1 + β²)^{−1/4} exp(−(Ωs − ω₀)²/(2(1 + β²)))`,
    /// `β = c s²`, whose maximum sits at a frequency higher by `β²/ω₀²` relative (0.65 % at
    /// 0.86 Hz here, falling as f⁻⁴). The test checks the ridge against `f(t)·(1 + β²/ω₀²)`
    /// to 0.1 % (higher-order terms and the grid refinement), outside three wavelet widths
    /// of the record ends; without the correction it would fail at the low end.
    #[test]
    fn chirp_ridge_tracks_instantaneous_frequency() {
        let (dt, duration, f0, f1, omega0) = (0.01, 40.0, 0.5, 3.0, 6.0);
        let k = (f1 - f0) / duration;
        let n = (duration / dt) as usize;
        let x: Vec<f64> = (0..n)
            .map(|i| {
                let t = i as f64 * dt;
                (2.0 * PI * (f0 * t + 0.5 * k * t * t)).cos()
            })
            .collect();
        let f = MorletCwt::log_frequencies(0.3, 4.0, 120).unwrap();
        let mut cwt = MorletCwt::new(n, dt, f, omega0, 2 * n).unwrap();
        let ridge = cwt.ridge_hz(&x).unwrap();
        let edge = (3.0 * omega0 / (2.0 * PI * f0) / dt) as usize;
        let (mut worst, mut worst_uncorrected) = (0.0_f64, 0.0_f64);
        for (i, r) in ridge.iter().enumerate().take(n - edge).skip(edge) {
            let fi = f0 + k * i as f64 * dt;
            let beta = 2.0 * PI * k * (omega0 / (2.0 * PI * fi)).powi(2);
            let predicted = fi * (1.0 + beta * beta / (omega0 * omega0));
            worst = worst.max((r - predicted).abs() / fi);
            worst_uncorrected = worst_uncorrected.max((r - fi).abs() / fi);
        }
        assert!(worst < 1e-3, "worst relative ridge error {worst} (uncorrected {worst_uncorrected})");
        assert!(worst_uncorrected > 3e-3, "the chirp bias should be visible: {worst_uncorrected}");
    }

    #[test]
    fn rejects_unsorted_or_aliased_frequencies() {
        assert!(MorletCwt::new(100, 0.01, vec![1.0, 0.5], 6.0, 128).is_err());
        assert!(MorletCwt::new(100, 0.01, vec![60.0], 6.0, 128).is_err());
        assert!(MorletCwt::new(100, 0.01, vec![1.0], 6.0, 50).is_err());
    }
}
