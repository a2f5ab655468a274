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
    let target = s.get(Signal::TargetDisplacement);
    let delay = (target.len() > 200).then(|| {
        let max_lag = 200.min(target.len() - 3);
        rild_dsp::cross_correlation_delay(target, s.get(Signal::AchievedDisplacement), spec.dt_s, max_lag)
            .map_or(f64::NAN, |d| d.delay_s * 1e3)
    });
    let (table_tracking_nrmse, table_delay_ms) = if s.has(Signal::TableAcceleration) {
        let (achieved, target) = common(s.get(Signal::TableAcceleration), s.get(Signal::TableTarget));
        let delay = (target.len() > 200).then(|| {
            rild_dsp::cross_correlation_delay(target, achieved, spec.dt_s, 200.min(target.len() - 3))
                .map_or(f64::NAN, |d| d.delay_s * 1e3)
        });
        (Some(nrmse(achieved, target)), delay)
    } else {
        (None, None)
    };
    let (f, v) = common(force, velocity);
    let damper_energy_j =
        if f.len() < 2 { 0.0 } else { rild_dsp::dissipated_energy(f, v, spec.dt_s).unwrap_or(f64::NAN) };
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
        actuator_delay_ms: delay,
        stopped,
        floors: s.floors.clone(),
        damper_energy_j,
        loop_skew,
        latency: None,
        force_tracking_nrmse_dissipative: tracking.and_then(|t| t.nrmse),
        desired_force_non_dissipative_share: tracking.and_then(|t| t.non_dissipative_share),
        frequency_tracking: None,
        table_tracking_nrmse,
        table_delay_ms,
        calibrated: None,
        stopped_at_s: None,
        faults: Vec::new(),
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
}

/// Frequency grid of the ridge search (Hz): below the slowest isolation mode to above the
/// substructures' first modes.
const RIDGE_BAND_HZ: (f64, f64, usize) = (0.1, 2.0, 80);

/// The ridge and scalogram of `drift_m` sampled at `dt_s`.
pub fn cwt_ridge(drift_m: &[f64], dt_s: f64) -> Result<Ridge, StudyError> {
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
        6.0,
        rild_structures::fft_friendly_length(2 * coarse.len()),
    )
    .map_err(err)?;
    let hz = cwt.ridge_hz(&coarse).map_err(err)?;
    let scalogram = cwt.scalogram(&coarse).map_err(err)?;
    Ok(Ridge { decimation, dt_s: coarse_dt, hz, scalogram })
}

/// Mean bias and mean |deviation| (Hz) of an estimate (rad/s, loop rate) from the ridge over
/// the grid points where the estimate is adaptive, and the share of such points.
fn deviation_from_ridge(estimate_rad_s: &[f64], ridge: &Ridge, nominal_hz: f64) -> (f64, f64, f64) {
    let (mut bias, mut abs, mut active) = (0.0, 0.0, 0usize);
    let points = ridge.hz.len();
    for (w, r) in estimate_rad_s.iter().step_by(ridge.decimation).zip(&ridge.hz) {
        let f = w / TAU;
        if f.is_finite() && (f - nominal_hz).abs() > 1e-9 * nominal_hz {
            bias += f - r;
            abs += (f - r).abs();
            active += 1;
        }
    }
    if active == 0 {
        return (0.0, f64::NAN, f64::NAN);
    }
    (active as f64 / points.max(1) as f64, bias / active as f64, abs / active as f64)
}

/// How a closed-loop estimate and the same estimator run offline on the reference follow the
/// ridge.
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
    FrequencyTracking {
        active_share,
        mean_bias_hz,
        mean_abs_deviation_hz,
        offline_mean_bias_hz,
        offline_mean_abs_deviation_hz,
    }
}
