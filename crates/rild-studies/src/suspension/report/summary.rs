//! What one run of the quarter car is summarised to: peaks and RMS of its response quantities,
//! and the peaks of its transmissibilities in the two modes' bands.

use rild_dsp::{Process, WkFilter};
use serde::Serialize;

use crate::StudyError;
use crate::metrics::peak;
use crate::suspension::frequency::Transmissibility;
use crate::suspension::simulate::Response;

/// Peak or RMS of the response quantities of a run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Quantities {
    /// Suspension deflection `z_s − z_u` (m).
    pub suspension_deflection_m: f64,
    /// Sprung-mass displacement `z_s` (m).
    pub z_s_m: f64,
    /// Unsprung-mass displacement `z_u` (m).
    pub z_u_m: f64,
    /// Sprung-mass acceleration `A_s` (m/s²).
    pub a_s_m_per_s2: f64,
    /// Unsprung-mass acceleration `A_u` (m/s²).
    pub a_u_m_per_s2: f64,
}

/// One row of the response tables.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunSummary {
    /// Controller name.
    pub controller: String,
    /// `white-noise`, `road`, `road-robustness` or `stop-and-go`.
    pub input: String,
    /// Vehicle speed (km/h), for road inputs.
    pub speed_kmh: Option<f64>,
    /// Peaks (absolute values).
    pub peak: Quantities,
    /// RMS values.
    pub rms: Quantities,
    /// ISO 2631-1 `W_k`-weighted RMS of `A_s` (m/s²): comfort.
    pub iso2631_weighted_rms_m_per_s2: f64,
    /// RMS dynamic tire load over the static load (dimensionless): road holding.
    pub dynamic_tire_load_ratio_rms: f64,
    /// Peak device force (N).
    pub peak_force_n: f64,
    /// RMS device force (N).
    pub rms_force_n: f64,
    /// RMS of (force − ideal RILD force) over RMS ideal force, same input (NaN for the
    /// passive car).
    pub nrmse_force_vs_ideal: f64,
    /// Correlation of force and deflection: 0 for ideal RILD (force in quadrature), > 0 for a
    /// positively skewed (stiffening) loop, < 0 for a negatively skewed one.
    pub force_deflection_correlation: f64,
    /// `m_s` factor of the robustness sweep (1 elsewhere).
    pub sprung_mass_factor: f64,
}

pub(super) fn rms(x: &[f64]) -> f64 {
    if x.is_empty() { 0.0 } else { (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt() }
}

fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let ab: f64 = a.iter().zip(b).map(|(x, y)| x * y).sum();
    let aa: f64 = a.iter().map(|x| x * x).sum();
    let bb: f64 = b.iter().map(|x| x * x).sum();
    if aa > 0.0 && bb > 0.0 { ab / (aa * bb).sqrt() } else { f64::NAN }
}

/// The metrics of one run; `ideal` is the ideal-RILD run on the same input.
pub fn summarise(
    controller: &str,
    input: &str,
    speed_kmh: Option<f64>,
    r: &Response,
    ideal: Option<&Response>,
) -> Result<RunSummary, StudyError> {
    let quantities = |f: fn(&[f64]) -> f64| Quantities {
        suspension_deflection_m: f(&r.deflection_m),
        z_s_m: f(&r.sprung_m),
        z_u_m: f(&r.unsprung_m),
        a_s_m_per_s2: f(&r.sprung_accel_m_per_s2),
        a_u_m_per_s2: f(&r.unsprung_accel_m_per_s2),
    };
    let mut wk = WkFilter::<f64>::new(r.dt_s)
        .map_err(|source| StudyError::Signal { context: "ISO 2631-1 W_k filter", source })?;
    let weighted: Vec<f64> = r.sprung_accel_m_per_s2.iter().map(|a| wk.process(*a)).collect();
    let nrmse = match ideal {
        Some(i) if controller != "passive" => {
            let err: Vec<f64> = r.force_n.iter().zip(&i.force_n).map(|(a, b)| a - b).collect();
            rms(&err) / rms(&i.force_n)
        }
        _ => f64::NAN,
    };
    Ok(RunSummary {
        controller: controller.to_owned(),
        input: input.to_owned(),
        speed_kmh,
        peak: quantities(peak),
        rms: quantities(rms),
        iso2631_weighted_rms_m_per_s2: rms(&weighted),
        dynamic_tire_load_ratio_rms: rms(&r.tire_force_n) / r.static_load_n,
        peak_force_n: peak(&r.force_n),
        rms_force_n: rms(&r.force_n),
        nrmse_force_vs_ideal: nrmse,
        force_deflection_correlation: correlation(&r.force_n, &r.deflection_m),
        sprung_mass_factor: 1.0,
    })
}

/// The largest value of a transmissibility within a band, and where.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Peak {
    /// Value (dimensionless for displacements, 1/s² for accelerations).
    pub value: f64,
    /// Frequency (Hz).
    pub frequency_hz: f64,
    /// The maximum lies on the band's edge: no resonance peak of this quantity near that mode.
    pub at_band_edge: bool,
}

fn peak_in(f: &[f64], y: &[f64], lo: f64, hi: f64) -> Peak {
    let inside: Vec<(f64, f64)> = f
        .iter()
        .zip(y)
        .filter(|(f, v)| **f >= lo && **f <= hi && v.is_finite())
        .map(|(f, v)| (*f, *v))
        .collect();
    let best = inside.iter().enumerate().fold(None::<(usize, f64, f64)>, |b, (i, (f, v))| match b {
        Some((_, _, bv)) if bv >= *v => b,
        _ => Some((i, *f, *v)),
    });
    match best {
        Some((i, f, v)) => Peak { value: v, frequency_hz: f, at_band_edge: i == 0 || i + 1 == inside.len() },
        None => Peak { value: f64::NAN, frequency_hz: f64::NAN, at_band_edge: false },
    }
}

/// The transmissibility peaks of one controller: each quantity's maximum within an octave of
/// each modal frequency, `[f₁/2, 2f₁]` and `[f₂/2, 2f₂]` (cut at the reported band).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TransmissibilityPeaks {
    /// Controller.
    pub controller: String,
    /// `h1` (from the white-noise run) or `exact`.
    pub method: String,
    /// `[near body bounce, near wheel hop]` of `|z_s/z_r|`.
    pub z_s: [Peak; 2],
    /// Same for `|z_u/z_r|`.
    pub z_u: [Peak; 2],
    /// Same for `|A_s/z_r|`.
    pub a_s: [Peak; 2],
    /// Same for `|A_u/z_r|`.
    pub a_u: [Peak; 2],
}

pub(super) fn peaks(
    controller: &str,
    method: &str,
    f: &[f64],
    t: &Transmissibility,
    modes_hz: [f64; 2],
) -> TransmissibilityPeaks {
    let [f1, f2] = modes_hz;
    let two = |y: &[f64]| [peak_in(f, y, 0.5 * f1, 2.0 * f1), peak_in(f, y, 0.5 * f2, 2.0 * f2)];
    TransmissibilityPeaks {
        controller: controller.to_owned(),
        method: method.to_owned(),
        z_s: two(&t.z_s),
        z_u: two(&t.z_u),
        a_s: two(&t.a_s),
        a_u: two(&t.a_u),
    }
}
