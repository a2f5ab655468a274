//! Tracking-delay estimates between a commanded and a measured signal (docs/theory.md §11,
//! docs/rths.md): cross-correlation with parabolic sub-sample refinement, and the frequency
//! evaluation index.

use rustfft::FftPlanner;
use rustfft::num_complex::Complex;

use crate::ConfigError;

/// Result of [`cross_correlation_delay`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DelayEstimate {
    /// Lag (samples, fractional) that maximises the cross-correlation; positive when the
    /// measured signal lags the reference.
    pub lag_samples: f64,
    /// The same lag in seconds.
    pub delay_s: f64,
    /// The integer lag (samples) with the largest correlation, before refinement (the
    /// RTHS benchmark's J1 is this lag times Δt, searched over `0..=49`).
    pub best_lag: isize,
    /// Pearson correlation of the overlapping parts at the best integer lag, in `[−1, 1]`.
    pub correlation: f64,
}

fn check_pair(reference: &[f64], measured: &[f64], dt_s: f64) -> Result<usize, ConfigError> {
    ConfigError::positive("dt_s", dt_s)?;
    let n = ConfigError::count("reference length", reference.len(), 3, usize::MAX / 4)?;
    ConfigError::count("measured length", measured.len(), n, n)?;
    Ok(n)
}

/// Delay of `measured` behind `reference` (same length, sampled every `dt_s`): the lag
/// `k ∈ [−max_lag, max_lag]` maximising the Pearson correlation `ρ(k)` of the overlapping
/// parts `reference[n]` and `measured[n + k]` (the RTHS benchmark's J1 uses the same
/// statistic over `k ∈ [0, 49]`), refined by the vertex of the parabola through
/// `ρ(k−1), ρ(k), ρ(k+1)`. The lagged products come from one zero-padded FFT
/// cross-correlation (no circular wrap), or from direct sums when the range of lags is short
/// enough for them to be cheaper, and the overlap means and variances from prefix sums, so the
/// cost is O(n log n) or O(n · lags), whichever is less. Correlating only the overlap (rather than tapering the
/// sum by the shrinking overlap) keeps the peak of a broad correlation from being pulled
/// towards zero lag.
///
/// ```
/// let signal = |t: f64| (0.05 * t).sin() + (0.031 * t).cos();
/// let x: Vec<f64> = (0..500).map(|n| signal(n as f64)).collect();
/// let late: Vec<f64> = (0..500).map(|n| signal(n as f64 - 7.3)).collect();
/// let d = rild_dsp::cross_correlation_delay(&x, &late, 0.001, 50).unwrap();
/// assert!((d.delay_s - 0.0073).abs() < 0.05 * 0.001);
/// ```
pub fn cross_correlation_delay(
    reference: &[f64],
    measured: &[f64],
    dt_s: f64,
    max_lag: usize,
) -> Result<DelayEstimate, ConfigError> {
    let n = check_pair(reference, measured, dt_s)?;
    let max_lag = ConfigError::count("max_lag", max_lag, 1, n - 3)?.cast_signed();
    cross_correlation_delay_between(reference, measured, dt_s, -max_lag, max_lag)
}

/// [`cross_correlation_delay`] searching only the lags `min_lag..=max_lag`
/// (`|lag| ≤ n − 3`), e.g. `0..=49` for the RTHS benchmark's J1. The parabolic refinement
/// is applied only when the best lag lies strictly inside the range. On a tie the smallest
/// lag wins.
///
/// ```
/// let signal = |t: f64| (0.05 * t).sin() + (0.031 * t).cos();
/// let x: Vec<f64> = (0..500).map(|n| signal(n as f64)).collect();
/// let late: Vec<f64> = (0..500).map(|n| signal(n as f64 - 7.0)).collect();
/// let d = rild_dsp::cross_correlation_delay_between(&x, &late, 1.0 / 4096.0, 0, 49).unwrap();
/// assert_eq!(d.best_lag, 7);
/// assert!(rild_dsp::cross_correlation_delay_between(&x, &late, 1.0, 5, 4).is_err());
/// ```
pub fn cross_correlation_delay_between(
    reference: &[f64],
    measured: &[f64],
    dt_s: f64,
    min_lag: isize,
    max_lag: isize,
) -> Result<DelayEstimate, ConfigError> {
    let n = check_pair(reference, measured, dt_s)?;
    let limit = (n - 3) as f64;
    let lo = ConfigError::in_range("min_lag", min_lag as f64, -limit, limit)?;
    ConfigError::in_range("max_lag", max_lag as f64, lo, limit)?;
    // Removing the global means first keeps the prefix-sum differences well conditioned.
    let mean_r = reference.iter().sum::<f64>() / n as f64;
    let mean_m = measured.iter().sum::<f64>() / n as f64;
    let r: Vec<f64> = reference.iter().map(|v| v - mean_r).collect();
    let m: Vec<f64> = measured.iter().map(|v| v - mean_m).collect();
    // The refinement reads one lag beyond each end of the range.
    let (first, last) = (min_lag - 1, max_lag + 1);
    let products = if prefers_direct_sums(n, (last - first).unsigned_abs() + 1) {
        lagged_products_direct(&r, &m, first, last)
    } else {
        lagged_products_fft(&r, &m, first, last)
    };
    // Every overlap is the whole record less `|k|` samples at one end, so its sums are the
    // totals less a sum over the first or last `|k|` samples: O(lags) memory, not O(n).
    let reach = first.unsigned_abs().max(last.unsigned_abs()).min(n);
    let (r_edges, r2_edges) = (EdgeSums::of(&r, reach, |v| v), EdgeSums::of(&r, reach, |v| v * v));
    let (m_edges, m2_edges) = (EdgeSums::of(&m, reach, |v| v), EdgeSums::of(&m, reach, |v| v * v));
    let rho = |k: isize| -> f64 {
        let shift = k.unsigned_abs();
        let len = (n - shift) as f64;
        let sxy = products.get((k - first).unsigned_abs()).copied().unwrap_or(0.0);
        // k ≥ 0 pairs r[..n − shift] with m[shift..]; k < 0 pairs r[shift..] with m[..n − shift].
        let late = k >= 0;
        let (sx, sxx) = (r_edges.without(shift, late), r2_edges.without(shift, late));
        let (sy, syy) = (m_edges.without(shift, !late), m2_edges.without(shift, !late));
        let (sxx, syy) = (sxx - sx * sx / len, syy - sy * sy / len);
        let den = (sxx * syy).sqrt();
        if den > 0.0 { (sxy - sx * sy / len) / den } else { 0.0 }
    };
    // The first (smallest) lag wins a tie, so signals that do not correlate at all (a constant
    // one has ρ = 0 at every lag) report `min_lag` rather than the far end of the range.
    let best = (min_lag..=max_lag).fold(min_lag, |best, k| if rho(k) > rho(best) { k } else { best });
    let (ym, y0, yp) = (rho(best - 1), rho(best), rho(best + 1));
    let den = ym - 2.0 * y0 + yp;
    let inside = best > min_lag && best < max_lag;
    let delta = if inside && den < 0.0 { (0.5 * (ym - yp) / den).clamp(-0.5, 0.5) } else { 0.0 };
    let lag = best as f64 + delta;
    Ok(DelayEstimate { lag_samples: lag, delay_s: lag * dt_s, best_lag: best, correlation: y0 })
}

/// The sum of `f(x[i])` over the whole record, and over its first and last `s` samples for
/// every `s ≤ reach`.
struct EdgeSums {
    total: f64,
    head: Vec<f64>,
    tail: Vec<f64>,
}

impl EdgeSums {
    fn of(x: &[f64], reach: usize, f: impl Fn(f64) -> f64) -> Self {
        let running = |values: &mut dyn Iterator<Item = &f64>| {
            let mut sum = 0.0;
            core::iter::once(0.0)
                .chain(values.take(reach).map(|v| {
                    sum += f(*v);
                    sum
                }))
                .collect()
        };
        let total = x.iter().map(|v| f(*v)).sum();
        Self { total, head: running(&mut x.iter()), tail: running(&mut x.iter().rev()) }
    }

    /// The sum without the last `s` samples (`late`, the overlap starts at the record's
    /// start) or without the first `s`.
    fn without(&self, s: usize, late: bool) -> f64 {
        let edge = if late { &self.tail } else { &self.head };
        self.total - edge.get(s).copied().unwrap_or(0.0)
    }
}

/// Whether summing the lagged products directly, `lags · n` multiply-adds, costs less than
/// the blocked FFT cross-correlation: one transform of [`block_size`] per block of the
/// record plus one inverse, about `4 · size · log2(size)` operations each. A short range of
/// lags over a long record (the RTHS benchmark's 50 lags over 168 674 samples) is summed
/// directly.
fn prefers_direct_sums(n: usize, lags: usize) -> bool {
    let size = block_size(lags);
    let blocks = n.div_ceil(size - lags + 1) + 1;
    let size = size as f64;
    (lags as f64) * (n as f64) <= 4.0 * blocks as f64 * size * size.log2()
}

/// Transform length of the blocked cross-correlation for `lags` lags: a power of two at least
/// four times the range, so that each block contributes `size − lags + 1` samples and the
/// per-block overhead of the range stays under a quarter.
fn block_size(lags: usize) -> usize {
    (4 * lags).next_power_of_two().max(64)
}

/// `Σ r[i]·m[i + k]` over the overlap of two equally long signals, for every lag
/// `k ∈ first..=last` (`|k| < n`), by direct sums (four accumulators, so the sums pipeline).
fn lagged_products_direct(r: &[f64], m: &[f64], first: isize, last: isize) -> Vec<f64> {
    let n = r.len();
    (first..=last)
        .map(|k| {
            let shift = k.unsigned_abs().min(n);
            let (x, y) = if k >= 0 { (&r[..n - shift], &m[shift..]) } else { (&r[shift..], &m[..n - shift]) };
            let mut acc = [0.0; 4];
            let (xs, ys) = (x.chunks_exact(4), y.chunks_exact(4));
            let tail: f64 = xs.remainder().iter().zip(ys.remainder()).map(|(a, b)| a * b).sum();
            for (a, b) in xs.zip(ys) {
                for j in 0..4 {
                    acc[j] += a[j] * b[j];
                }
            }
            (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
        })
        .collect()
}

/// [`lagged_products_direct`] by a blocked FFT cross-correlation, O(n log lags) whatever the
/// length of the record. The sum over `i` splits into blocks of `b = size − lags + 1` samples
/// of `r`; block `s` pairs `u[j] = r[s + j]` (`j < b`) with `v[j] = m[s + first + j]`
/// (`j < size`, zero outside the record, which is what restricts each sum to the overlap), and
/// for `d = k − first < lags` the circular correlation `Σ_j u[j]·v[(j + d) mod size]` never
/// wraps, since `j + d ≤ size − 1`. Its spectrum `conj(U)·V` is linear in the blocks, so the
/// blocks' spectra are summed and transformed back once. Each block's two real signals share
/// one complex transform, `z = u + i·v`, split by the conjugate symmetry of real spectra.
fn lagged_products_fft(r: &[f64], m: &[f64], first: isize, last: isize) -> Vec<f64> {
    let n = r.len();
    let lags = (last - first).unsigned_abs() + 1;
    let size = block_size(lags);
    let block = size - lags + 1;
    let mut planner = FftPlanner::new();
    let forward = planner.plan_fft_forward(size);
    let inverse = planner.plan_fft_inverse(size);
    let mut scratch = vec![
        Complex::new(0.0, 0.0);
        forward.get_inplace_scratch_len().max(inverse.get_inplace_scratch_len())
    ];
    let mut z = vec![Complex::new(0.0, 0.0); size];
    let mut spectrum = vec![Complex::new(0.0, 0.0); size];
    let sample = |x: &[f64], i: isize| usize::try_from(i).ok().and_then(|i| x.get(i)).copied().unwrap_or(0.0);
    for start in (0..n).step_by(block) {
        for (j, slot) in z.iter_mut().enumerate() {
            let u = if j < block { r.get(start + j).copied().unwrap_or(0.0) } else { 0.0 };
            let v = sample(m, (start + j).cast_signed() + first);
            *slot = Complex::new(u, v);
        }
        forward.process_with_scratch(&mut z, &mut scratch);
        for (f, acc) in spectrum.iter_mut().enumerate() {
            let (zf, zc) = (z[f], z[(size - f) % size].conj());
            let u = (zf + zc) * 0.5;
            let v = (zf - zc) * Complex::new(0.0, -0.5);
            *acc += u.conj() * v;
        }
    }
    inverse.process_with_scratch(&mut spectrum, &mut scratch);
    spectrum.iter().take(lags).map(|c| c.re / size as f64).collect()
}

/// Result of [`frequency_evaluation_index`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrequencyEvaluation {
    /// The index `FEI = A₀·e^{iφ}` itself.
    pub index: Complex<f64>,
    /// Amplitude ratio `A₀ = |FEI|` (measured over commanded; 1 is perfect).
    pub amplitude_ratio: f64,
    /// Phase `φ = arg FEI` (rad, in `(−π, π]`; negative when the measurement lags).
    pub phase_rad: f64,
    /// Spectrally weighted frequency `f_eq` (Hz) at which the phase is read.
    pub equivalent_frequency_hz: f64,
    /// Delay `δ = −φ/(2π f_eq)` (s); positive when the measurement lags.
    pub delay_s: f64,
}

/// Frequency evaluation index of actuator tracking (Guo, Chen, Xu & Sanchez, Smart Mater.
/// Struct. 23, 2014; as coded in the HSCAM assessment measures). With `X_c`, `X_m` the DFTs
/// of commanded and measured signals over the positive-frequency bins `f_j` (DC excluded)
/// and the weight `w_j = |X_c(f_j)|^l`:
///
/// `FEI = Σ_j (X_m/X_c)(f_j)·w_j / Σ_j w_j`, `f_eq = Σ_j f_j w_j / Σ_j w_j`,
/// `A₀ = |FEI|`, `φ = arg FEI`, `δ = −φ/(2π f_eq)`.
///
/// It is the transfer function from command to measurement averaged with the command's
/// spectrum as weight, so it reads amplitude error and delay at the dominant frequency;
/// `weight_exponent = 2` (power weighting, the usual choice) makes
/// `FEI = Σ X_m X_c* / Σ |X_c|²`. Bins where `X_c = 0` carry no weight.
///
/// ```
/// use std::f64::consts::PI;
/// let dt = 0.001;
/// let cmd: Vec<f64> = (0..2000).map(|n| (2.0 * PI * 5.0 * n as f64 * dt).sin()).collect();
/// let meas: Vec<f64> = (0..2000).map(|n| 0.9 * (2.0 * PI * 5.0 * (n as f64 * dt - 0.004)).sin()).collect();
/// let fei = rild_dsp::frequency_evaluation_index(&cmd, &meas, dt, 2.0).unwrap();
/// assert!((fei.delay_s - 0.004).abs() < 1e-9 && (fei.amplitude_ratio - 0.9).abs() < 1e-9);
/// ```
pub fn frequency_evaluation_index(
    commanded: &[f64],
    measured: &[f64],
    dt_s: f64,
    weight_exponent: f64,
) -> Result<FrequencyEvaluation, ConfigError> {
    let n = check_pair(commanded, measured, dt_s)?;
    let l = ConfigError::in_range("weight_exponent", weight_exponent, 0.0, 16.0)?;
    let fft = FftPlanner::new().plan_fft_forward(n);
    let mut c: Vec<Complex<f64>> = commanded.iter().map(|&v| Complex::new(v, 0.0)).collect();
    let mut m: Vec<Complex<f64>> = measured.iter().map(|&v| Complex::new(v, 0.0)).collect();
    fft.process(&mut c);
    fft.process(&mut m);
    let (mut num, mut weights, mut f_weighted) = (Complex::new(0.0, 0.0), 0.0, 0.0);
    for (j, (xc, xm)) in c.iter().zip(&m).enumerate().take(n / 2 + 1).skip(1) {
        let mag = xc.norm();
        if mag > 0.0 {
            let w = mag.powf(l);
            num += xm / xc * w;
            weights += w;
            f_weighted += w * j as f64 / (n as f64 * dt_s);
        }
    }
    if weights <= 0.0 || !weights.is_finite() {
        return Err(ConfigError::NotPositive { parameter: "commanded spectral weight", value: weights });
    }
    let index = num / weights;
    let f_eq = f_weighted / weights;
    let phase = index.arg();
    Ok(FrequencyEvaluation {
        index,
        amplitude_ratio: index.norm(),
        phase_rad: phase,
        equivalent_frequency_hz: f_eq,
        delay_s: -phase / (2.0 * core::f64::consts::PI * f_eq),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Band-limited signal (components ≤ 0.02 of the sample rate) delayed by a fractional lag
    /// exactly (analytic shift of each component). Parabolic refinement of a correlation
    /// peak this broad is accurate to well under 0.05 samples; the sign convention is
    /// checked both ways.
    #[test]
    fn fractional_delay_both_signs() {
        let signal = |t: f64| (0.05 * t).sin() + 0.7 * (0.11 * t + 1.0).cos() + 0.3 * (0.023 * t).sin();
        for lag in [2.4, -5.7, 0.0] {
            let x: Vec<f64> = (0..4000).map(|n| signal(f64::from(n))).collect();
            let y: Vec<f64> = (0..4000).map(|n| 0.8 * signal(f64::from(n) - lag)).collect();
            let d = cross_correlation_delay(&x, &y, 0.01, 40).unwrap();
            assert!((d.lag_samples - lag).abs() < 0.05, "lag {lag}: {}", d.lag_samples);
            assert!((d.delay_s - 0.01 * d.lag_samples).abs() < 1e-15);
            assert!(d.correlation > 0.99);
        }
    }

    /// A lag outside the searched range ends on the range's edge, unrefined.
    #[test]
    fn range_limited_search_stops_at_its_edge() {
        let signal = |t: f64| (0.05 * t).sin() + 0.7 * (0.11 * t + 1.0).cos();
        let x: Vec<f64> = (0..2000).map(|n| signal(f64::from(n))).collect();
        let y: Vec<f64> = (0..2000).map(|n| signal(f64::from(n) - 60.0)).collect();
        let d = cross_correlation_delay_between(&x, &y, 1.0, 0, 49).unwrap();
        assert_eq!((d.best_lag, d.lag_samples), (49, 49.0));
        let d = cross_correlation_delay_between(&x, &y, 1.0, 0, 80).unwrap();
        assert_eq!(d.best_lag, 60);
        assert!((d.lag_samples - 60.0).abs() < 0.05);
    }

    /// Pearson correlation of the overlap, summed directly: the definition the FFT and prefix
    /// sums compute.
    fn naive_rho(reference: &[f64], measured: &[f64], k: isize) -> f64 {
        let n = reference.len();
        let shift = k.unsigned_abs();
        let (r, m) = if k >= 0 {
            (&reference[..n - shift], &measured[shift..])
        } else {
            (&reference[shift..], &measured[..n - shift])
        };
        let len = r.len() as f64;
        let (mr, mm) = (r.iter().sum::<f64>() / len, m.iter().sum::<f64>() / len);
        let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
        for (x, y) in r.iter().zip(m) {
            sxy += (x - mr) * (y - mm);
            sxx += (x - mr) * (x - mr);
            syy += (y - mm) * (y - mm);
        }
        sxy / (sxx * syy).sqrt()
    }

    /// The best integer lag and its correlation agree with a direct evaluation of every lag's
    /// Pearson correlation, on a noisy, offset, lagged signal (a pseudo-random sequence from an
    /// LCG, so the test needs no generator crate), through both ways of forming the lagged
    /// products. The correlations agree to 1e-12, far below the gaps between neighbouring
    /// lags, so the arg max is the same.
    #[test]
    fn best_lag_matches_a_naive_pearson_search() {
        let mut state = 12_345_u64;
        let mut noise = || {
            state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1_u64 << 53) as f64 - 0.5
        };
        let signal = |t: f64| (0.013 * t).sin() + 0.4 * (0.071 * t + 0.3).cos();
        let n = 3000;
        let reference: Vec<f64> = (0..n).map(|i| signal(f64::from(i))).collect();
        let measured: Vec<f64> =
            (0..n).map(|i| 5.0 + 0.9 * signal(f64::from(i) - 17.0) + 0.2 * noise()).collect();
        // The shortest range takes the direct sums, the others the FFT.
        assert!(prefers_direct_sums(3000, 8) && !prefers_direct_sums(3000, 52));
        for (lo, hi) in [(0, 49), (-30, 30), (20, 25), (-500, 500)] {
            let d = cross_correlation_delay_between(&reference, &measured, 1.0, lo, hi).unwrap();
            let (best, rho) = (lo..=hi)
                .map(|k| (k, naive_rho(&reference, &measured, k)))
                .fold((lo, f64::NEG_INFINITY), |b, (k, r)| if r > b.1 { (k, r) } else { b });
            assert_eq!(d.best_lag, best, "range {lo}..={hi}");
            assert!((d.correlation - rho).abs() < 1e-12, "range {lo}..={hi}: {} vs {rho}", d.correlation);
        }
        // A constant signal correlates with nothing: every lag ties at 0 and the first wins.
        let d = cross_correlation_delay_between(&reference, &vec![1.0; n as usize], 1.0, 0, 49).unwrap();
        assert_eq!((d.best_lag, d.correlation), (0, 0.0));
    }

    /// The direct and the FFT lagged products are the same sums: they agree to rounding,
    /// relative to the Cauchy–Schwarz bound `sqrt(Σr² Σm²)` of every product.
    #[test]
    fn direct_and_fft_lagged_products_agree() {
        let r: Vec<f64> = (0..1001).map(|i| (0.37 * f64::from(i)).sin() + 0.1 * f64::from(i % 7)).collect();
        let m: Vec<f64> = (0..1001).map(|i| (0.37 * f64::from(i) - 1.1).cos() * 2.0).collect();
        let bound = (r.iter().map(|v| v * v).sum::<f64>() * m.iter().map(|v| v * v).sum::<f64>()).sqrt();
        let (direct, fft) =
            (lagged_products_direct(&r, &m, -999, 999), lagged_products_fft(&r, &m, -999, 999));
        assert_eq!(direct.len(), 1999);
        for (k, (d, f)) in direct.iter().zip(&fft).enumerate() {
            assert!((d - f).abs() < 1e-12 * bound, "lag {}: {d} vs {f}", k.cast_signed() - 999);
        }
    }

    /// The same on a record many blocks long, for ranges of lags on both sides of zero, on one
    /// side only and away from zero: the blocks' seams and the zero padding beyond the record's
    /// ends leave every product equal to its direct sum.
    #[test]
    fn blocked_fft_lagged_products_agree_across_many_blocks() {
        let r: Vec<f64> =
            (0..20_011).map(|i| (0.0137 * f64::from(i)).sin() + 0.1 * f64::from(i % 11)).collect();
        let m: Vec<f64> =
            (0..20_011).map(|i| (0.0137 * f64::from(i) - 0.4).cos() - 0.05 * f64::from(i % 5)).collect();
        let bound = (r.iter().map(|v| v * v).sum::<f64>() * m.iter().map(|v| v * v).sum::<f64>()).sqrt();
        for (first, last) in [(-40, 40), (0, 51), (-300, -200), (150, 1150)] {
            let (direct, fft) =
                (lagged_products_direct(&r, &m, first, last), lagged_products_fft(&r, &m, first, last));
            assert_eq!(fft.len(), direct.len());
            for (d, f) in direct.iter().zip(&fft) {
                assert!((d - f).abs() < 1e-12 * bound, "lags {first}..={last}: {d} vs {f}");
            }
        }
    }

    #[test]
    fn fei_of_a_filtered_broadband_command() {
        // A pure delay of 3 samples of a periodic multi-tone command is exactly e^{−iωτ}
        // per bin, so with one dominant tone the FEI delay equals 3Δt to within the phase
        // averaging over the weaker tones (weights 1 : 0.01 : 0.0025 → < 3 % of τ).
        let dt = 0.002;
        let n = 1000_u32;
        let tones = [(5.0, 1.0), (15.0, 0.1), (25.0, 0.05)];
        let sig =
            |t: f64| tones.iter().map(|(f, a)| a * (2.0 * core::f64::consts::PI * f * t).sin()).sum::<f64>();
        let cmd: Vec<f64> = (0..n).map(|i| sig(f64::from(i) * dt)).collect();
        let meas: Vec<f64> = (0..n).map(|i| sig((f64::from(i) - 3.0) * dt)).collect();
        let fei = frequency_evaluation_index(&cmd, &meas, dt, 2.0).unwrap();
        assert!((fei.amplitude_ratio - 1.0).abs() < 0.02, "{fei:?}");
        assert!((fei.delay_s - 3.0 * dt).abs() < 0.03 * 3.0 * dt, "{fei:?}");
        assert!(frequency_evaluation_index(&[0.0; 8], &[1.0; 8], dt, 2.0).is_err());
    }
}
