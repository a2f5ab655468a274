//! `summary.json` (the shared schema of every structural study, docs/studies.md) and the printed
//! table.

use serde::Serialize;

pub use rild_structures::FloorPeaks;

/// One controller's row of `summary.json`.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct RunSummary {
    /// Controller name (`"noncausal"`, `"cfb"`, `"adaptive-vd"`, …).
    pub controller: String,
    /// Peak isolation-story drift (m).
    pub peak_drift_m: f64,
    /// RMS isolation-story drift (m).
    pub rms_drift_m: f64,
    /// Peak absolute acceleration of the floor just above the isolation story (m/s²).
    pub peak_abs_accel_m_per_s2: f64,
    /// RMS absolute acceleration of that floor (m/s²).
    pub rms_abs_accel_m_per_s2: f64,
    /// Peak damper force (N).
    pub peak_force_n: f64,
    /// NRMSE of the drift against the noncausal run (fraction, not %).
    pub nrmse_drift: f64,
    /// NRMSE of the acceleration against the noncausal run (fraction).
    pub nrmse_abs_accel: f64,
    /// NRMSE of the damper force against the noncausal RILD force (fraction).
    pub nrmse_force: f64,
    /// NRMSE of the measured force against the controller's desired force (fraction).
    pub force_tracking_nrmse: Option<f64>,
    /// Residual delay of the measured interface displacement behind the target, after
    /// compensation (ms), by cross-correlation with parabolic refinement.
    pub actuator_delay_ms: Option<f64>,
    /// The interlock message when a safety limit ended the run early, else `null`.
    pub stopped: Option<String>,
    /// Per-floor peaks (every floor of the model).
    pub floors: Vec<FloorPeaks>,
    /// Energy dissipated by the damper, `∫ F ẋ dt` (J).
    pub damper_energy_j: f64,
    /// Skew of the force–drift loop: the least-squares slope of damper force against drift,
    /// divided by `ηk` (dimensionless). Ideal RILD is in quadrature with the drift (≈ 0);
    /// positive means a positively skewed, stiffening loop, negative a softening one
    /// (docs/theory.md §5).
    pub loop_skew: f64,
    /// Step-latency statistics of a paced run (`--paced`), else `null`.
    pub latency: Option<rild_rths::latency::LatencyReport>,
    /// Force-tracking NRMSE over the samples where the desired force is dissipative
    /// (`f_d·ẋ ≥ 0`, what a semi-active damper can produce), fraction; `null` without a
    /// desired force.
    pub force_tracking_nrmse_dissipative: Option<f64>,
    /// Share of the desired force's energy `Σ f_d²` in samples where it is not dissipative
    /// (`f_d·ẋ < 0`): no semi-active device can follow it there. `null` without a desired force.
    pub desired_force_non_dissipative_share: Option<f64>,
    /// For the adaptive laws: how their frequency estimate follows the CWT ridge of the
    /// noncausal drift.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frequency_tracking: Option<FrequencyTracking>,
    /// Shake-table experiments: NRMSE of the achieved table acceleration against its target
    /// (fraction).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub table_tracking_nrmse: Option<f64>,
    /// Shake-table experiments: delay of the table acceleration behind its target (ms), by
    /// cross-correlation with parabolic refinement.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub table_delay_ms: Option<f64>,
    /// A device parameter the experiment found for this run (e.g. the viscous coefficient
    /// matching another controller's peak drift).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub calibrated: Option<Calibration>,
    /// Where a stop request (SIGINT/SIGTERM) ended this case (s of the record); `stopped` says
    /// the same in words.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stopped_at_s: Option<f64>,
    /// Each injected fault with the number of steps it acted on in this case: a case that
    /// completes with a fault that acted ran degraded.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub faults: Vec<FaultSteps>,
    /// Energy balance (J): input, inherent damping, each device, stored at the end, the RTHS
    /// coupling, the relative balance error.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub energy: Option<crate::engineering::Energy>,
    /// Peak story drift, drift ratio, floor acceleration and story shear, from the base up.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub envelopes: Option<crate::engineering::Envelopes>,
    /// Peak base shear (N) and its coefficient `V/W`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub base_shear: Option<crate::engineering::BaseShear>,
    /// Pseudo-acceleration spectra of every floor's absolute acceleration.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub floor_spectra: Option<crate::engineering::FloorSpectra>,
}

/// How long one injected fault acted in one case.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize)]
pub struct FaultSteps {
    /// The fault (`sensor force dropout_hold`, `frame_overrun`, …).
    pub fault: String,
    /// Loop steps of the case inside the fault's window.
    pub steps: u64,
}

/// A parameter found by calibration, and what it was matched to.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Calibration {
    /// Parameter name with its unit (`viscous_coefficient_n_s_per_m`).
    pub parameter: String,
    /// Its value.
    pub value: f64,
    /// What it matches (`peak drift of cfb, 0.123 m`).
    pub matched: String,
}

/// An adaptive law's frequency estimate against the CWT ridge of the noncausal drift, over the
/// samples where the estimate is adaptive (window full and energetic, not the nominal value),
/// on a 20 Hz grid.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct FrequencyTracking {
    /// Share of the record in which the closed-loop estimate was adaptive.
    pub active_share: f64,
    /// Mean of estimate − ridge (Hz): positive means the estimate sits above the ridge.
    pub mean_bias_hz: f64,
    /// Mean |estimate − ridge| (Hz).
    pub mean_abs_deviation_hz: f64,
    /// The same estimator fed the noncausal response offline: its mean bias from the ridge
    /// (Hz). Close to `mean_bias_hz` means the gap comes from the estimator's definition (a
    /// weighted mean frequency), not from the hybrid loop.
    pub offline_mean_bias_hz: f64,
    /// Mean |offline estimate − ridge| (Hz).
    pub offline_mean_abs_deviation_hz: f64,
    /// The strong motion (s): the 5–95 % Arias-intensity span of the ground motion, over which
    /// the weighted-frequency numbers below are taken.
    pub strong_motion_s: (f64, f64),
    /// Mean of estimate − energy-weighted scalogram frequency over the strong motion (Hz),
    /// where the estimate is adaptive (`crate::metrics::weighted_frequency_hz`).
    pub weighted_mean_bias_hz: f64,
    /// Mean |estimate − weighted frequency| over the strong motion (Hz): the grading metric.
    pub weighted_mean_abs_deviation_hz: f64,
    /// Mean weighted scalogram frequency over the strong motion (Hz): what the deviation is
    /// relative to.
    pub weighted_mean_hz: f64,
    /// The estimate's lag behind the weighted frequency (s): cross-correlation delay over the
    /// strong motion, means removed (positive: the estimate is late).
    pub lag_s: f64,
    /// The same three for the estimator fed the noncausal response offline.
    pub offline_weighted_mean_bias_hz: f64,
    /// Offline mean |estimate − weighted frequency| (Hz).
    pub offline_weighted_mean_abs_deviation_hz: f64,
    /// Offline lag (s).
    pub offline_lag_s: f64,
}

/// The whole `summary.json` for one record.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Record name (or path).
    pub record: String,
    /// Amplitude scale applied to the record.
    pub scale: f64,
    /// Loop step (s).
    pub dt_s: f64,
    /// One row per controller, the noncausal reference first.
    pub runs: Vec<RunSummary>,
    /// Model, controller and compensator settings, so a reader can reproduce the run.
    pub settings: serde_json::Value,
    /// The record's note from the scenario (e.g. that it stands in for another record).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
    /// Whether every case ran to its end; `false` when the run was interrupted: every case
    /// then stopped at its next step boundary and its row and columns hold what it computed.
    pub complete: bool,
    /// Where an interrupted run stopped: the furthest simulated time (s) a case reached; each
    /// row's `stopped_at_s` is its own.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stopped_at_s: Option<f64>,
    /// Each injected fault and its window of loop steps (`"sensor force dropout_hold: steps
    /// 4000..5000"`); each row's `faults` says how many of them its case ran through.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub faults: Vec<String>,
    /// The main frequency bands of the noncausal reference's drift (Hz, ascending): the two
    /// largest peaks over frequency of its scalogram energy `Σₙ|W|²` integrated over the
    /// record (`crate::metrics::scalogram_bands_hz`); empty where no scalogram is taken.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub scalogram_bands_hz: Vec<f64>,
    /// Inputs that are legal but suspicious (also printed on stderr).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
    /// The fixed CFB's force produced exactly (linear, frequency domain; no damper, no
    /// actuator), against the noncausal reference: the filter's causality alone
    /// (`crate::reference::causal_filter`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cfb_with_ideal_force: Option<RunSummary>,
}

/// Formats the runs as a fixed-width text table (peaks, RMS, NRMSE in %). `track_dis` is the
/// force-tracking NRMSE where the desired force is dissipative; `f_bias` the adaptive
/// estimate's mean offset from the CWT ridge.
pub fn table(summary: &Summary) -> String {
    use std::fmt::Write as _;
    // Names longer than the usual 14 characters widen the first column for every row.
    // The CFB-with-ideal-force row (the filter's causality alone) is shown last.
    let rows = || summary.runs.iter().chain(&summary.cfb_with_ideal_force);
    let w = rows().map(|r| r.controller.chars().count()).max().unwrap_or(0).max(14);
    let mut s = format!(
        "{:<w$} {:>10} {:>10} {:>11} {:>11} {:>10} {:>8} {:>8} {:>8} {:>9} {:>9} {:>9} {:>7} {:>7}  {}\n",
        "controller",
        "drift_pk",
        "drift_rms",
        "accel_pk",
        "accel_rms",
        "force_pk",
        "nrmse_x",
        "nrmse_a",
        "nrmse_f",
        "track_f",
        "track_dis",
        "delay",
        "skew",
        "f_bias",
        "stopped"
    );
    let _ = writeln!(
        s,
        "{:<w$} {:>10} {:>10} {:>11} {:>11} {:>10} {:>8} {:>8} {:>8} {:>9} {:>9} {:>9} {:>7} {:>7}",
        "",
        "(m)",
        "(m)",
        "(m/s²)",
        "(m/s²)",
        "(kN)",
        "(%)",
        "(%)",
        "(%)",
        "(%)",
        "(%)",
        "(ms)",
        "(ηk)",
        "(Hz)"
    );
    let opt = |v: Option<f64>, scale: f64| v.map_or("-".to_owned(), |v| format!("{:.2}", v * scale));
    for r in rows() {
        let _ = writeln!(
            s,
            "{:<w$} {:>10.4} {:>10.4} {:>11.3} {:>11.3} {:>10.1} {:>8.1} {:>8.1} {:>8.1} {:>9} {:>9} {:>9} {:>7.3} {:>7}  {}",
            r.controller,
            r.peak_drift_m,
            r.rms_drift_m,
            r.peak_abs_accel_m_per_s2,
            r.rms_abs_accel_m_per_s2,
            r.peak_force_n / 1e3,
            r.nrmse_drift * 100.0,
            r.nrmse_abs_accel * 100.0,
            r.nrmse_force * 100.0,
            opt(r.force_tracking_nrmse, 100.0),
            opt(r.force_tracking_nrmse_dissipative, 100.0),
            opt(r.actuator_delay_ms.or(r.table_delay_ms), 1.0),
            r.loop_skew,
            opt(r.frequency_tracking.map(|f| f.mean_bias_hz), 1.0),
            r.stopped.as_deref().unwrap_or("")
        );
    }
    let tables: Vec<String> = summary
        .runs
        .iter()
        .filter_map(|r| r.table_tracking_nrmse.map(|n| format!("{} {:.1} %", r.controller, n * 100.0)))
        .collect();
    if !tables.is_empty() {
        let _ =
            writeln!(s, "table acceleration tracking NRMSE (delay is the table's): {}", tables.join(", "));
    }
    engineering_table(&mut s, summary, w);
    for r in &summary.runs {
        if let Some(c) = &r.calibrated {
            let _ = writeln!(
                s,
                "{}: {} = {:.1} (matched to the {})",
                r.controller, c.parameter, c.value, c.matched
            );
        }
    }
    s
}

/// The energy balance, base-shear coefficient and roof spectral accelerations of every run
/// that has them (`crate::engineering`), under the main table.
fn engineering_table(s: &mut String, summary: &Summary, w: usize) {
    use std::fmt::Write as _;
    if summary.runs.iter().all(|r| r.energy.is_none()) {
        return;
    }
    let _ = writeln!(
        s,
        "{:<w$} {:>9} {:>9} {:>9} {:>9} {:>9} {:>10} {:>7}  roof PSA at 0.5, 1, 2, 4 s (m/s²)",
        "energy (kJ)", "input", "inherent", "devices", "stored", "coupling", "bal_err", "V/W"
    );
    for r in &summary.runs {
        let (Some(e), Some(b), Some(fs)) = (&r.energy, &r.base_shear, &r.floor_spectra) else { continue };
        let roof = fs.psa_m_per_s2.len().saturating_sub(1);
        let psa: Vec<String> = crate::engineering::QUOTED_PERIODS_S
            .iter()
            .map(|&t| crate::engineering::psa_at(fs, roof, t).map_or("-".into(), |v| format!("{v:.3}")))
            .collect();
        let _ = writeln!(
            s,
            "{:<w$} {:>9.2} {:>9.2} {:>9.2} {:>9.4} {:>9} {:>10.2e} {:>7.4}  {}",
            r.controller,
            e.input_j / 1e3,
            e.inherent_damping_j / 1e3,
            e.devices_j.iter().sum::<f64>() / 1e3,
            e.stored_end_j / 1e3,
            e.coupling_j.map_or("-".into(), |c| format!("{:.3}", c / 1e3)),
            e.balance_error,
            b.coefficient,
            psa.join(" ")
        );
    }
}
