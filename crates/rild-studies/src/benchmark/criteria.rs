//! The benchmark's evaluation criteria J1–J9, as its own code defines them (docs/rths.md).

use serde::Serialize;

use crate::metrics::peak;

/// Largest lag (samples) J1 searches, inclusive: lags 0–49.
pub const MAX_LAG_SAMPLES: usize = 49;

/// J1–J9 of one run. J1 in ms, the others in %.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Criteria {
    /// Tracking delay (ms): the lag in 0–49 samples maximising the Pearson correlation of the
    /// measured displacement against the commanded (target) one.
    #[serde(rename = "J1")]
    pub j1: f64,
    /// `std(x_m − y)/std(y)·100`: normalised RMS tracking error.
    #[serde(rename = "J2")]
    pub j2: f64,
    /// `max|x_m − y|/max|y|·100`: normalised peak tracking error.
    #[serde(rename = "J3")]
    pub j3: f64,
    /// Floor 1 (measured specimen displacement) RMS error against the reference structure.
    #[serde(rename = "J4")]
    pub j4: f64,
    /// Floor 1 peak error against the reference.
    #[serde(rename = "J5")]
    pub j5: f64,
    /// Floor 2 (numerical substructure) RMS error against the reference.
    #[serde(rename = "J6")]
    pub j6: f64,
    /// Floor 3 RMS error against the reference.
    #[serde(rename = "J7")]
    pub j7: f64,
    /// Floor 2 peak error against the reference.
    #[serde(rename = "J8")]
    pub j8: f64,
    /// Floor 3 peak error against the reference.
    #[serde(rename = "J9")]
    pub j9: f64,
}

impl Criteria {
    /// The nine values in order J1 … J9.
    pub fn values(&self) -> [f64; 9] {
        [self.j1, self.j2, self.j3, self.j4, self.j5, self.j6, self.j7, self.j8, self.j9]
    }

    /// From the nine values in order J1 … J9.
    pub fn from_values(v: [f64; 9]) -> Self {
        let [j1, j2, j3, j4, j5, j6, j7, j8, j9] = v;
        Self { j1, j2, j3, j4, j5, j6, j7, j8, j9 }
    }
}

/// The signals the criteria need, sampled together (same length, same instants).
#[derive(Clone, Copy, Debug)]
pub struct EvaluationSignals<'a> {
    /// Target interface displacement `y` from the numerical substructure (m).
    pub target_m: &'a [f64],
    /// Measured specimen displacement `x_m` (m), as the controller receives it (sensor noise
    /// and A/D included): what a laboratory records, so J2–J5 carry a noise floor of about
    /// 0.018 mm / std(y).
    pub measured_m: &'a [f64],
    /// Floor 2 and floor 3 displacements of the numerical substructure (m).
    pub substructure_floors_m: [&'a [f64]; 2],
    /// Floors 1–3 of the purely numerical reference structure (m).
    pub reference_floors_m: [&'a [f64]; 3],
    /// Sample interval (s).
    pub dt_s: f64,
}

/// Sample standard deviation (`N − 1` normalisation, as MATLAB's `std`; the criteria are
/// ratios, so the choice cancels).
pub fn std_dev(x: &[f64]) -> f64 {
    let n = x.len();
    if n < 2 {
        return 0.0;
    }
    let mean = x.iter().sum::<f64>() / n as f64;
    (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
}

/// The lag `L ∈ 0..=max_lag` (samples) maximising the Pearson correlation
/// `corr(measured[L..n], commanded[..n−L])` (correlating only the overlap), i.e. how many
/// samples the measured signal trails the commanded one; the first maximum wins. It is the best
/// integer lag of [`rild_dsp::cross_correlation_delay_between`] over `0..=max_lag` (J1 counts
/// whole samples, so its sub-sample refinement is not used). rild-dsp needs three overlapping
/// samples, so the search stops at lag `n − 3`, and signals shorter than three samples give 0.
pub fn tracking_lag_samples(measured: &[f64], commanded: &[f64], max_lag: usize) -> usize {
    let n = measured.len().min(commanded.len());
    let Some(longest) = n.checked_sub(3) else {
        return 0;
    };
    // The sample interval only scales the estimate's delay in seconds, which J1 does not read;
    // with the lengths and lags checked above the search cannot fail.
    rild_dsp::cross_correlation_delay_between(
        &commanded[..n],
        &measured[..n],
        1.0,
        0,
        max_lag.min(longest).cast_signed(),
    )
    .map_or(0, |d| d.best_lag.unsigned_abs())
}

/// `std(a − b)/std(b)·100`.
pub fn rms_error_percent(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let e: Vec<f64> = a[..n].iter().zip(&b[..n]).map(|(x, y)| x - y).collect();
    100.0 * std_dev(&e) / std_dev(&b[..n])
}

/// `max|a − b|/max|b|·100`.
pub fn peak_error_percent(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let e = a[..n].iter().zip(&b[..n]).fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
    100.0 * e / peak(&b[..n])
}

/// J1–J9 from the recorded signals (over their common length, so a run an interlock stopped is
/// evaluated up to the stop).
///
/// ```
/// use rild_studies::benchmark::criteria::{evaluate, EvaluationSignals};
/// let y: Vec<f64> = (0..2000).map(|k| (k as f64 * 0.01).sin()).collect();
/// let s = EvaluationSignals { target_m: &y, measured_m: &y, substructure_floors_m: [&y, &y],
///     reference_floors_m: [&y, &y, &y], dt_s: 1.0 / 4096.0 };
/// assert_eq!(evaluate(&s).values(), [0.0; 9]);
/// ```
pub fn evaluate(s: &EvaluationSignals<'_>) -> Criteria {
    let [x2, x3] = s.substructure_floors_m;
    let [r1, r2, r3] = s.reference_floors_m;
    Criteria {
        j1: tracking_lag_samples(s.measured_m, s.target_m, MAX_LAG_SAMPLES) as f64 * s.dt_s * 1e3,
        j2: rms_error_percent(s.measured_m, s.target_m),
        j3: peak_error_percent(s.measured_m, s.target_m),
        j4: rms_error_percent(s.measured_m, r1),
        j5: peak_error_percent(s.measured_m, r1),
        j6: rms_error_percent(x2, r2),
        j7: rms_error_percent(x3, r3),
        j8: peak_error_percent(x2, r2),
        j9: peak_error_percent(x3, r3),
    }
}
