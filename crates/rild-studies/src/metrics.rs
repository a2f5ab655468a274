//! The metrics of every structural study, in one place: peaks and RMS, NRMSE against the
//! reference, dissipated energy, force tracking (overall and over dissipative samples), loop
//! skew, residual actuator delay, and how an adaptive law's frequency estimate follows the CWT
//! ridge of the reference drift. The generic numerics live in `rild_dsp`; this module decides
//! which signals they are applied to.

use std::f64::consts::TAU;

use crate::StudyError;
use crate::signals::{Signal, Signals};
use crate::summary::{FrequencyTracking, RunSummary};

/// Which signals a row of the table is about.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MetricSpec {
    /// The interface (isolation) link: drift, device force.
    pub link: usize,
    /// The floor whose absolute acceleration is reported (just above the interface).
    pub floor: usize,
    /// Loop step (s).
    pub dt_s: f64,
    /// `ηk` of the whole interface (N/m), the scale of the loop skew.
    pub eta_k_n_per_m: f64,
}

/// `max |y|`; zero for an empty series (a run stopped at its first step).
pub fn peak(y: &[f64]) -> f64 {
    rild_dsp::peak(y).unwrap_or(0.0)
}

/// Peak and RMS; zero for an empty series.
fn stats(y: &[f64]) -> (f64, f64) {
    (peak(y), rild_dsp::rms(y).unwrap_or(0.0))
}

/// The common length of two series (a stopped run is compared over what it ran).
fn common<'a>(a: &'a [f64], b: &'a [f64]) -> (&'a [f64], &'a [f64]) {
    let n = a.len().min(b.len());
    (&a[..n], &b[..n])
}

/// Energy a device dissipated, `∫ F v dt` over the common length of `force` and `velocity`
/// (J; zero with fewer than two samples, NaN for a step that is not positive).
pub fn dissipated_energy_j(force: &[f64], velocity: &[f64], dt_s: f64) -> f64 {
    let (f, v) = common(force, velocity);
    if f.len() < 2 { 0.0 } else { rild_dsp::dissipated_energy(f, v, dt_s).unwrap_or(f64::NAN) }
}

/// NRMSE over the common length; NaN when there is nothing to compare.
fn nrmse(y: &[f64], reference: &[f64]) -> f64 {
    let (y, r) = common(y, reference);
    rild_dsp::nrmse(y, r).unwrap_or(f64::NAN)
}

/// One row of `summary.json` and of the table.
pub fn summarise(
    name: &str,
    s: &Signals,
    reference: Option<&Signals>,
    spec: &MetricSpec,
    stopped: Option<String>,
) -> RunSummary {
    // The cross-correlation delays are about a third of the work and read nothing else: beside
    // the rest.
    let ((delay, table), rest) =
        rayon::join(|| delays(s, spec), || summarise_rest(name, s, reference, spec, stopped));
    RunSummary { actuator_delay_ms: delay, table_delay_ms: table, ..rest }
}

/// The residual actuator delay (target against achieved displacement) and the table's
/// (target against achieved acceleration), ms, where the run has them.
fn delays(s: &Signals, spec: &MetricSpec) -> (Option<f64>, Option<f64>) {
    let delay_ms = |target: &[f64], achieved: &[f64]| {
        (target.len() > 200).then(|| {
            rild_dsp::cross_correlation_delay(target, achieved, spec.dt_s, 200.min(target.len() - 3))
                .map_or(f64::NAN, |d| d.delay_s * 1e3)
        })
    };
    let actuator = delay_ms(s.get(Signal::TargetDisplacement), s.get(Signal::AchievedDisplacement));
    let table = s.has(Signal::TableAcceleration).then(|| {
        let (achieved, target) = common(s.get(Signal::TableAcceleration), s.get(Signal::TableTarget));
        delay_ms(target, achieved)
    });
    (actuator, table.flatten())
}

/// [`summarise`] but the delays.
fn summarise_rest(
    name: &str,
    s: &Signals,
    reference: Option<&Signals>,
    spec: &MetricSpec,
    stopped: Option<String>,
) -> RunSummary {
    let drift = Signal::Drift(spec.link);
    let accel = Signal::AbsoluteAcceleration(spec.floor);
    let (peak_drift_m, rms_drift_m) = stats(s.get(drift));
    let (peak_abs_accel_m_per_s2, rms_abs_accel_m_per_s2) = stats(s.get(accel));
    let (peak_force_n, _) = stats(s.get(Signal::DeviceForce));
    let (nrmse_drift, nrmse_abs_accel, nrmse_force) = reference.map_or((0.0, 0.0, 0.0), |r| {
        (
            nrmse(s.get(drift), r.get(drift)),
            nrmse(s.get(accel), r.get(accel)),
            nrmse(s.get(Signal::DeviceForce), r.get(Signal::DeviceForce)),
        )
    });
    let force = s.get(Signal::DeviceForce);
    let velocity = s.get(Signal::DriftVelocity(spec.link));
    let has_desired = s.has_desired_force();
    let desired = s.get(Signal::DesiredForce);
    let tracking = rild_dsp::dissipative_tracking(desired, force, velocity).ok().filter(|_| has_desired);
    let table_tracking_nrmse = s.has(Signal::TableAcceleration).then(|| {
        let (achieved, target) = common(s.get(Signal::TableAcceleration), s.get(Signal::TableTarget));
        nrmse(achieved, target)
    });
    let damper_energy_j = dissipated_energy_j(force, velocity, spec.dt_s);
    let (x, f) = common(s.get(drift), force);
    let loop_skew = rild_dsp::least_squares_slope(x, f).unwrap_or(0.0) / spec.eta_k_n_per_m;
    RunSummary {
        controller: name.to_owned(),
        peak_drift_m,
        rms_drift_m,
        peak_abs_accel_m_per_s2,
        rms_abs_accel_m_per_s2,
        peak_force_n,
        nrmse_drift,
        nrmse_abs_accel,
        nrmse_force,
        force_tracking_nrmse: has_desired.then(|| nrmse(force, desired)),
        actuator_delay_ms: None,
        stopped,
        floors: s.floors.clone(),
        damper_energy_j,
        loop_skew,
        latency: None,
        force_tracking_nrmse_dissipative: tracking.and_then(|t| t.nrmse),
        desired_force_non_dissipative_share: tracking.and_then(|t| t.non_dissipative_share),
        frequency_tracking: None,
        table_tracking_nrmse,
        table_delay_ms: None,
        calibrated: None,
        stopped_at_s: None,
        faults: Vec::new(),
        energy: s.engineering.as_ref().map(|e| e.energy.clone()),
        envelopes: s.engineering.as_ref().map(|e| e.envelopes.clone()),
        base_shear: s.engineering.as_ref().map(|e| e.base_shear),
        floor_spectra: s.engineering.as_ref().map(|e| e.floor_spectra.clone()),
    }
}

/// The CWT ridge of the reference drift on a coarse grid (the drift is decimated to 20 Hz
/// first; its content is below 5 Hz): the reference the adaptive estimates are judged by.
#[derive(Clone, Debug)]
pub struct Ridge {
    /// Loop samples per grid point.
    pub decimation: usize,
    /// Grid step (s).
    pub dt_s: f64,
    /// Ridge frequency at each grid point (Hz).
    pub hz: Vec<f64>,
    /// The scalogram `|W|` on the same grid (for the figure).
    pub scalogram: rild_dsp::offline::Scalogram,
    /// The energy-weighted scalogram frequency at each grid point (Hz,
    /// [`weighted_frequency_hz`]): what the estimates are graded against.
    pub weighted_hz: Vec<f64>,
    /// Grid points of the strong motion, the 5–95 % Arias-intensity span of the ground motion
    /// (the whole grid when no ground motion is given).
    pub strong_motion: (usize, usize),
}

/// Morlet centre frequency `ω₀` of the CWT the ridge and the weighted frequency come from.
const MORLET_OMEGA0: f64 = 6.0;

/// Per sample of `scalogram`, the energy-weighted scalogram frequency (Hz): the mean frequency
/// under the transform's energy density. For the `1/s`-normalised transform, Parseval's energy
/// density over scale is `|W|²/s` (per `ds`), and the frequency of scale `s` is `ω₀/(2πs)`, so
/// the mean is `κ/(2π) · Σ(|W_k|²/s_k²)Δs_k / Σ(|W_k|²/s_k)Δs_k`, where `κ` ([`morlet_kappa`])
/// removes the wavelet's own spread: a tone `A cos(Ωt)` gives `Ω/2π` exactly (once the grid spans
/// its bump), and a mixture of tones the power-weighted mean `Σ A_i²f_i / Σ A_i²` of their
/// frequencies, since each tone's share of the density is `A_i²` whatever its frequency. NaN
/// where the column has no energy.
///
/// (A first version averaged the scale under `|W|²ds`, which is exact for a tone too but weights
/// a tone by `A²/Ω` and then averages `1/Ω`: for equal tones at 0.25 and 0.75 Hz it gives 0.30 Hz
/// where their power-weighted mean is 0.50 Hz. Under 30 % Kobe it put the base-isolated
/// building's strong-motion frequency at 0.30 Hz while the scalogram's energy spans 0.25–1 Hz.)
pub fn weighted_frequency_hz(scalogram: &rild_dsp::offline::Scalogram, omega0: f64) -> Vec<f64> {
    let f = &scalogram.frequency_hz;
    let scale: Vec<f64> = f.iter().map(|fk| omega0 / (TAU * fk)).collect();
    // Δs_k by central differences on the (decreasing) scale grid.
    let width: Vec<f64> = (0..scale.len())
        .map(|k| {
            let lo = scale[k.saturating_sub(1)];
            let hi = scale[(k + 1).min(scale.len() - 1)];
            0.5 * (lo - hi).abs()
        })
        .collect();
    let kappa = morlet_kappa(omega0);
    (0..scalogram.samples)
        .map(|n| {
            let (mut num, mut den) = (0.0, 0.0);
            for (k, (s, ds)) in scale.iter().zip(&width).enumerate() {
                let w = scalogram.at(k, n).unwrap_or(0.0);
                let e = w * w * ds / s;
                num += e / s;
                den += e;
            }
            if den > 0.0 { kappa / TAU * num / den } else { f64::NAN }
        })
        .collect()
}

/// `κ = ∫e^{−(u−ω₀)²}u⁻¹du / ∫e^{−(u−ω₀)²}u⁻²du` (`u = sΩ`, over the Gaussian's bump: at
/// `u → 0`, frequencies far above any grid, the second integral diverges), the factor that makes
/// [`weighted_frequency_hz`] exact for a tone; 5.8256 for `ω₀ = 6`. Simpson's rule over
/// `[max(ω₀ − 6, 0.5), ω₀ + 6]`; outside it the Gaussian is below e⁻³⁰ for `ω₀ ≥ 6`.
pub fn morlet_kappa(omega0: f64) -> f64 {
    let (lo, hi, steps) = ((omega0 - 6.0).max(0.5), omega0 + 6.0, 4000usize);
    let h = (hi - lo) / steps as f64;
    let (mut first, mut second) = (0.0, 0.0);
    for i in 0..=steps {
        let u = lo + i as f64 * h;
        let weight = if i == 0 || i == steps {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let g = (-(u - omega0).powi(2)).exp();
        first += weight * g / u;
        second += weight * g / (u * u);
    }
    first / second
}

/// First and last sample of the span between `lo` and `hi` (fractions, 0.05 and 0.95) of the
/// Arias intensity `∫a² dt` of `ground` (the constant factor π/2g cancels in the fractions).
pub fn arias_span(ground: &[f64], lo: f64, hi: f64) -> (usize, usize) {
    let total: f64 = ground.iter().map(|a| a * a).sum();
    if !(total > 0.0) {
        return (0, ground.len().saturating_sub(1));
    }
    let (mut cumulative, mut first, mut last) = (0.0, None, ground.len().saturating_sub(1));
    for (i, a) in ground.iter().enumerate() {
        cumulative += a * a;
        if first.is_none() && cumulative >= lo * total {
            first = Some(i);
        }
        if cumulative >= hi * total {
            last = i;
            break;
        }
    }
    (first.unwrap_or(0), last)
}

/// Frequency grid of the ridge search (Hz): below the slowest isolation mode to above the
/// substructures' first modes.
const RIDGE_BAND_HZ: (f64, f64, usize) = (0.1, 2.0, 80);

/// The ridge, scalogram and weighted frequency of `drift_m` sampled at `dt_s`, with the strong
/// motion of `ground_m_per_s2` (same step; `None`: the whole record).
pub fn cwt_ridge(drift_m: &[f64], dt_s: f64, ground_m_per_s2: Option<&[f64]>) -> Result<Ridge, StudyError> {
    let err = |source| StudyError::Signal { context: "CWT of the reference drift", source };
    let decimation = ((0.05 / dt_s).round() as usize).max(1);
    let coarse: Vec<f64> = drift_m.iter().step_by(decimation).copied().collect();
    let coarse_dt = dt_s * decimation as f64;
    let (lo, hi, count) = RIDGE_BAND_HZ;
    let frequencies = rild_dsp::MorletCwt::log_frequencies(lo, hi, count).map_err(err)?;
    let mut cwt = rild_dsp::MorletCwt::new(
        coarse.len(),
        coarse_dt,
        frequencies,
        MORLET_OMEGA0,
        rild_structures::fft_friendly_length(2 * coarse.len()),
    )
    .map_err(err)?;
    // One transform for both: the scalogram's ridge is the streamed one, bit for bit.
    let scalogram = cwt.scalogram(&coarse).map_err(err)?;
    let hz = scalogram.ridge_hz();
    let weighted_hz = weighted_frequency_hz(&scalogram, MORLET_OMEGA0);
    let last = hz.len().saturating_sub(1);
    let strong_motion = ground_m_per_s2.map_or((0, last), |g| {
        let (a, b) = arias_span(g, 0.05, 0.95);
        ((a / decimation).min(last), (b / decimation).min(last))
    });
    Ok(Ridge { decimation, dt_s: coarse_dt, hz, scalogram, weighted_hz, strong_motion })
}

/// Mean bias and mean |deviation| (Hz) of an estimate (rad/s, loop rate) from the ridge over
/// the grid points where the estimate is adaptive, and the share of such points.
fn deviation_from_ridge(estimate_rad_s: &[f64], ridge: &Ridge, nominal_hz: f64) -> (f64, f64, f64) {
    let points = ridge.hz.len();
    let pairs =
        estimate_rad_s.iter().step_by(ridge.decimation).map(|w| w / TAU).zip(ridge.hz.iter().copied());
    let (active, bias, abs) = offset_where_adaptive(pairs, nominal_hz);
    if active == 0 {
        return (0.0, f64::NAN, f64::NAN);
    }
    (active as f64 / points.max(1) as f64, bias, abs)
}

/// Over the (estimate, reference) pairs (Hz) where the estimate is its own (finite, not the
/// nominal fallback): how many, the mean estimate − reference and the mean |estimate −
/// reference| (NaN when none).
fn offset_where_adaptive(pairs: impl Iterator<Item = (f64, f64)>, nominal_hz: f64) -> (usize, f64, f64) {
    let (mut bias, mut abs, mut active) = (0.0, 0.0, 0usize);
    for (f, r) in pairs {
        if f.is_finite() && (f - nominal_hz).abs() > 1e-9 * nominal_hz {
            bias += f - r;
            abs += (f - r).abs();
            active += 1;
        }
    }
    if active == 0 { (0, f64::NAN, f64::NAN) } else { (active, bias / active as f64, abs / active as f64) }
}

/// The frequencies (Hz, ascending) of the `count` largest local maxima over frequency of the
/// scalogram energy integrated over time, `e_k = Σₙ|W_kn|²`, each refined by a parabola through
/// its neighbours in log frequency: the main bands a reader sees in the scalogram. Maxima at
/// the grid's ends are not counted (they are where a band lies outside the grid).
pub fn scalogram_bands_hz(scalogram: &rild_dsp::offline::Scalogram, count: usize) -> Vec<f64> {
    let f = &scalogram.frequency_hz;
    let energy: Vec<f64> = (0..f.len())
        .map(|k| (0..scalogram.samples).map(|n| scalogram.at(k, n).unwrap_or(0.0).powi(2)).sum())
        .collect();
    let mut peaks: Vec<(f64, f64)> = (1..f.len().saturating_sub(1))
        .filter(|&k| energy[k] > energy[k - 1] && energy[k] >= energy[k + 1])
        .map(|k| {
            let (a, b, c) = (energy[k - 1], energy[k], energy[k + 1]);
            let curvature = a - 2.0 * b + c;
            let shift = if curvature < 0.0 { 0.5 * (a - c) / curvature } else { 0.0 };
            let (lo, hi) = (f[k - 1].ln(), f[k + 1].ln());
            let at = f[k].ln() + shift * 0.5 * (hi - lo);
            (b, at.exp())
        })
        .collect();
    peaks.sort_by(|x, y| y.0.total_cmp(&x.0));
    let mut bands: Vec<f64> = peaks.into_iter().take(count).map(|(_, hz)| hz).collect();
    bands.sort_by(f64::total_cmp);
    bands
}

/// Mean bias and mean |deviation| (Hz) of an estimate (rad/s, loop rate) from the weighted
/// scalogram frequency over the strong motion, where the estimate is adaptive, and the
/// estimate's lag behind it (s; the cross-correlation delay of the estimate against the
/// weighted frequency over the strong motion, mean removed, searched within ±8 s).
fn deviation_from_weighted(estimate_rad_s: &[f64], ridge: &Ridge, nominal_hz: f64) -> (f64, f64, f64) {
    let (a, b) = ridge.strong_motion;
    let grid: Vec<f64> = estimate_rad_s.iter().step_by(ridge.decimation).map(|w| w / TAU).collect();
    let end = (b + 1).min(grid.len()).min(ridge.weighted_hz.len());
    if a >= end {
        return (f64::NAN, f64::NAN, f64::NAN);
    }
    let pairs = grid[a..end].iter().copied().zip(ridge.weighted_hz[a..end].iter().copied());
    let (_, bias, abs) = offset_where_adaptive(pairs.filter(|(_, r)| r.is_finite()), nominal_hz);
    let centred = |y: &[f64]| {
        let m = y.iter().sum::<f64>() / y.len() as f64;
        y.iter().map(|v| if v.is_finite() { v - m } else { 0.0 }).collect::<Vec<_>>()
    };
    let (reference, estimate) = (centred(&ridge.weighted_hz[a..end]), centred(&grid[a..end]));
    let max_lag = ((8.0 / ridge.dt_s) as usize).min(end - a).saturating_sub(3);
    let lag = if max_lag >= 1 {
        rild_dsp::cross_correlation_delay(&reference, &estimate, ridge.dt_s, max_lag)
            .map_or(f64::NAN, |d| d.delay_s)
    } else {
        f64::NAN
    };
    (bias, abs, lag)
}

/// How a closed-loop estimate and the same estimator run offline on the reference follow the
/// ridge and the weighted scalogram frequency.
pub fn frequency_tracking(
    closed_loop_rad_s: &[f64],
    offline_rad_s: &[f64],
    ridge: &Ridge,
    nominal_hz: f64,
) -> FrequencyTracking {
    let (active_share, mean_bias_hz, mean_abs_deviation_hz) =
        deviation_from_ridge(closed_loop_rad_s, ridge, nominal_hz);
    let (_, offline_mean_bias_hz, offline_mean_abs_deviation_hz) =
        deviation_from_ridge(offline_rad_s, ridge, nominal_hz);
    let (weighted_mean_bias_hz, weighted_mean_abs_deviation_hz, lag_s) =
        deviation_from_weighted(closed_loop_rad_s, ridge, nominal_hz);
    let (offline_weighted_mean_bias_hz, offline_weighted_mean_abs_deviation_hz, offline_lag_s) =
        deviation_from_weighted(offline_rad_s, ridge, nominal_hz);
    let (a, b) = ridge.strong_motion;
    let window = ridge.weighted_hz.get(a..=b.min(ridge.weighted_hz.len().saturating_sub(1))).unwrap_or(&[]);
    let finite: Vec<f64> = window.iter().copied().filter(|f| f.is_finite()).collect();
    let weighted_mean_hz =
        if finite.is_empty() { f64::NAN } else { finite.iter().sum::<f64>() / finite.len() as f64 };
    FrequencyTracking {
        strong_motion_s: (a as f64 * ridge.dt_s, b as f64 * ridge.dt_s),
        weighted_mean_hz,
        weighted_mean_bias_hz,
        weighted_mean_abs_deviation_hz,
        lag_s,
        offline_weighted_mean_bias_hz,
        offline_weighted_mean_abs_deviation_hz,
        offline_lag_s,
        active_share,
        mean_bias_hz,
        mean_abs_deviation_hz,
        offline_mean_bias_hz,
        offline_mean_abs_deviation_hz,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 32 (b): on a frequency-modulated tone (0.5 ± 0.1 Hz, period 100 s) the
    /// energy-weighted scalogram frequency follows the known instantaneous frequency within 1 %
    /// away from the record ends (cone of influence): the CWT's time resolution, about 2.7 s at
    /// 0.5 Hz, smooths a 100 s modulation by about 1.4 %, 0.3 % of the frequency. An estimate
    /// that reports the instantaneous frequency 2 s late shows a 2 s lag.
    #[test]
    fn the_weighted_frequency_follows_a_modulated_tone_and_a_late_estimate_shows_its_lag() {
        let dt = 0.0005;
        let (centre, swing, period, duration) = (0.5, 0.1, 100.0, 200.0);
        let n = (duration / dt) as usize;
        let instantaneous = |t: f64| centre + swing * (TAU * t / period).sin();
        let phase = |t: f64| TAU * (centre * t - swing * period / TAU * (TAU * t / period).cos());
        let drift: Vec<f64> = (0..n).map(|i| phase(i as f64 * dt).sin()).collect();
        let ground: Vec<f64> = vec![1.0; n];
        let ridge = cwt_ridge(&drift, dt, Some(&ground)).unwrap();
        // A constant ground motion has its 5–95 % Arias span at 5 % and 95 % of the record.
        let (a, b) = ridge.strong_motion;
        assert!((a as f64 * ridge.dt_s - 10.0).abs() < 0.1 && (b as f64 * ridge.dt_s - 190.0).abs() < 0.1);
        let mut worst: f64 = 0.0;
        for (i, f) in ridge.weighted_hz.iter().enumerate() {
            let t = i as f64 * ridge.dt_s;
            if (15.0..duration - 15.0).contains(&t) {
                worst = worst.max((f / instantaneous(t) - 1.0).abs());
            }
        }
        assert!(worst < 0.01, "worst relative error {worst}");
        let late: Vec<f64> = (0..n).map(|i| TAU * instantaneous(i as f64 * dt - 2.0)).collect();
        let t = frequency_tracking(&late, &late, &ridge, 0.25);
        assert!((t.lag_s - 2.0).abs() < 0.1, "lag {} s", t.lag_s);
        assert!(t.weighted_mean_abs_deviation_hz > 0.004, "{}", t.weighted_mean_abs_deviation_hz);
        // On time, the estimate agrees with the weighted frequency and shows no lag.
        let on_time: Vec<f64> = (0..n).map(|i| TAU * instantaneous(i as f64 * dt)).collect();
        let t = frequency_tracking(&on_time, &on_time, &ridge, 0.25);
        assert!(t.lag_s.abs() < 0.1, "lag {} s", t.lag_s);
        assert!(t.weighted_mean_abs_deviation_hz < 0.005, "{}", t.weighted_mean_abs_deviation_hz);
    }

    /// The ridge of tones of amplitudes 1 and 0.6 at 0.3 and 1.0 Hz over 300 s at 100 Hz.
    fn two_tone_ridge() -> Ridge {
        let dt = 0.01;
        let drift: Vec<f64> = (0..30_000)
            .map(|i| {
                let t = f64::from(i) * dt;
                (TAU * 0.3 * t).sin() + 0.6 * (TAU * 1.0 * t).sin()
            })
            .collect();
        cwt_ridge(&drift, dt, None).unwrap()
    }

    /// Two tones of amplitudes 1 and 0.6 at 0.3 and 1.0 Hz: the weighted frequency is their
    /// power-weighted mean, (0.3 + 0.36·1.0)/1.36 = 0.485 Hz, within 2 % away from the ends
    /// (the cross terms of the two bumps beat in time; their overlap at 0.3 and 1.0 Hz is small).
    #[test]
    fn the_weighted_frequency_of_two_tones_is_their_power_weighted_mean() {
        let ridge = two_tone_ridge();
        let inner: Vec<f64> = ridge
            .weighted_hz
            .iter()
            .enumerate()
            .filter(|(i, _)| (30.0..270.0).contains(&(*i as f64 * ridge.dt_s)))
            .map(|(_, f)| *f)
            .collect();
        let mean = inner.iter().sum::<f64>() / inner.len() as f64;
        let expected = (0.3 + 0.36 * 1.0) / 1.36;
        assert!((mean / expected - 1.0).abs() < 0.02, "{mean} against {expected}");
        // κ(6) by an independent quadrature (mpmath.quad, tanh-sinh, over [0.5, 12]): 5.8256015.
        assert!((morlet_kappa(6.0) - 5.825_602).abs() < 1e-5, "{}", morlet_kappa(6.0));
    }

    /// The same two tones (the inter-story building's two bands, §9.5.1.2): the two bands are found within the grid's resolution (80 log-spaced
    /// rows over 0.1–2 Hz, 3.9 % apart; the parabola brings it under 1 %), in ascending order.
    #[test]
    fn the_scalogram_bands_of_two_tones_are_their_frequencies() {
        let ridge = two_tone_ridge();
        let bands = scalogram_bands_hz(&ridge.scalogram, 2);
        assert_eq!(bands.len(), 2, "{bands:?}");
        assert!((bands[0] / 0.3 - 1.0).abs() < 0.01, "{bands:?}");
        assert!((bands[1] / 1.0 - 1.0).abs() < 0.01, "{bands:?}");
        // One tone: its band is the largest.
        let dt = 0.01;
        let one: Vec<f64> = (0..30_000).map(|i| (TAU * 0.5 * f64::from(i) * dt).sin()).collect();
        let bands = scalogram_bands_hz(&cwt_ridge(&one, dt, None).unwrap().scalogram, 1);
        assert!(bands.len() == 1 && (bands[0] / 0.5 - 1.0).abs() < 0.01, "{bands:?}");
    }

    #[test]
    fn the_arias_span_brackets_the_energy() {
        let mut g = vec![0.0; 100];
        g[10] = 1.0;
        g[50] = 3.0;
        g[90] = 1.0;
        // Energies 1, 9, 1 of 11: 5 % is reached at 10, 95 % at 90.
        assert_eq!(arias_span(&g, 0.05, 0.95), (10, 90));
        assert_eq!(arias_span(&[0.0; 4], 0.05, 0.95), (0, 3));
    }
}
