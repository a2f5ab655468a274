//! A sweep row's cells from a building run's summary rows: every numeric field, the roof's and
//! the largest floor's peaks, and the engineering outputs a sweep compares runs by.

use serde_json::{Value, json};

use crate::summary::RunSummary;

/// The numeric fields of `case` (nested ones joined with `_`), its interlock message, and the
/// roof's and the largest floor's peaks.
pub(super) fn metric_cells(
    row: &mut Vec<(String, Value)>,
    prefix: &str,
    case: &RunSummary,
    roof: &str,
    isolation: usize,
) {
    let Ok(Value::Object(fields)) = serde_json::to_value(case) else { return };
    for (name, value) in &fields {
        match (name.as_str(), value) {
            // The engineering blocks are arrays and objects a sweep row does not flatten.
            (
                "controller" | "floors" | "latency" | "energy" | "envelopes" | "base_shear" | "floor_spectra",
                _,
            ) => {}
            ("stopped", v) => row.push((format!("{prefix}stopped"), v.clone())),
            (_, Value::Number(_) | Value::Null) => row.push((format!("{prefix}{name}"), value.clone())),
            (_, Value::Object(inner)) => {
                for (k, v) in inner {
                    if v.is_number() {
                        row.push((format!("{prefix}{name}_{k}"), v.clone()));
                    }
                }
            }
            _ => {}
        }
    }
    if let Some(f) = case.floors.iter().find(|f| f.floor == roof) {
        row.push((format!("{prefix}roof_peak_abs_accel_m_per_s2"), json!(f.peak_abs_accel_m_per_s2)));
        row.push((format!("{prefix}roof_peak_displacement_m"), json!(f.peak_displacement_m)));
    }
    let max_drift = case.floors.iter().map(|f| f.peak_drift_m).fold(f64::NAN, f64::max);
    row.push((format!("{prefix}max_story_drift_m"), json!(max_drift)));
    engineering_cells(row, prefix, case, roof, isolation);
}

/// The engineering outputs a sweep compares runs by (docs/studies.md): the largest story
/// drift ratio, the base-shear coefficient, the devices' share of the input energy and the
/// roof's spectral acceleration at the first-mode period. Nothing for runs without them.
fn engineering_cells(
    row: &mut Vec<(String, Value)>,
    prefix: &str,
    case: &RunSummary,
    roof: &str,
    isolation: usize,
) {
    let largest = |ratios: &[Option<f64>], skip: Option<usize>| {
        ratios
            .iter()
            .enumerate()
            .filter(|(l, _)| Some(*l) != skip)
            .filter_map(|(_, r)| *r)
            .fold(None, |m: Option<f64>, r| Some(m.map_or(r, |m| m.max(r))))
    };
    if let Some(e) = &case.envelopes {
        row.push((format!("{prefix}max_story_drift_ratio"), json!(largest(&e.story_drift_ratio, None))));
        // A building with yielding stories: what an IDA of it reads (the isolation story's
        // travel is the row's `peak_drift_m`).
        if let Some(residual) = &e.residual_story_drift_ratio {
            let peak = largest(&e.story_drift_ratio, Some(isolation));
            row.push((format!("{prefix}max_story_drift_ratio_excl_isolation"), json!(peak)));
            let residual = largest(residual, Some(isolation));
            row.push((format!("{prefix}max_residual_drift_ratio_excl_isolation"), json!(residual)));
            let accel = e.floor_accel_m_per_s2.iter().copied().fold(0.0, f64::max);
            row.push((format!("{prefix}max_floor_accel_m_per_s2"), json!(accel)));
        }
    }
    if let Some(b) = &case.base_shear {
        row.push((format!("{prefix}base_shear_coefficient"), json!(b.coefficient)));
    }
    if let Some(e) = &case.energy {
        let share = (e.input_j != 0.0).then(|| e.devices_j.iter().sum::<f64>() / e.input_j);
        row.push((format!("{prefix}device_energy_share"), json!(share)));
    }
    if let Some(fs) = &case.floor_spectra {
        let psa = fs
            .floors
            .iter()
            .position(|f| f == roof)
            .and_then(|k| crate::engineering::psa_at(fs, k, fs.first_mode_period_s));
        row.push((format!("{prefix}roof_psa_first_mode_m_per_s2"), json!(psa)));
    }
}
