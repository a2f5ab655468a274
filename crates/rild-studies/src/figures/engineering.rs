//! The engineering figures of a building study (docs/studies.md, "Energy, envelopes and floor
//! spectra"): the cumulative energy terms over time, the envelopes over height and the roof's
//! floor spectrum, one panel per controller, the noncausal reference dashed where it applies,
//! in grids of three columns (a study has up to a dozen controllers).

use rild_study_kit::plot::{Chart, Series, render_grid};

use super::FigureSet;
use crate::StudyError;
use crate::engineering::Engineering;

/// Writes `energy.svg`, `envelopes.svg` and `roof-spectrum.svg` (nothing when the run kept no
/// engineering outputs; no envelopes for a single floor, which has no height to span).
pub fn write(f: &FigureSet<'_>) -> Result<(), StudyError> {
    let Some(reference) = &f.reference.engineering else { return Ok(()) };
    let cases: Vec<(&str, &Engineering)> = f
        .cases
        .iter()
        .filter_map(|c| c.signals.engineering.as_ref().map(|e| (c.controller.name(), e)))
        .collect();
    if cases.is_empty() {
        return Ok(());
    }
    let mut all = vec![("noncausal", reference)];
    all.extend(cases.iter().copied());
    f.write("energy.svg", &energy(f.dt_s, &all))?;
    if reference.envelopes.floor_accel_m_per_s2.len() > 1 {
        f.write("envelopes.svg", &envelopes(f, reference, &cases))?;
    }
    f.write("roof-spectrum.svg", &roof_spectrum(f.prepared.roof, reference, &cases))
}

const KJ: f64 = 1e-3;
/// Panels per row; the envelopes put one controller's three quantities on a row.
const GRID_COLUMNS: usize = 3;

fn kj(y: &[f64]) -> Vec<f64> {
    y.iter().map(|v| v * KJ).collect()
}

/// One panel per run: input, inherent damping, devices and stored energy (kJ) over time, and
/// the interface coupling's work where the run reports it over time.
fn energy(dt_s: f64, runs: &[(&str, &Engineering)]) -> String {
    let labels = ["input", "inherent damping", "device link", "stored", "interface coupling"];
    let data: Vec<(Vec<f64>, Vec<Vec<f64>>)> = runs
        .iter()
        .map(|(_, e)| {
            let h = &e.history;
            let t = (0..h.input_j.len()).map(|i| i as f64 * dt_s).collect();
            let mut terms =
                vec![kj(&h.input_j), kj(&h.inherent_damping_j), kj(&h.devices_j), kj(&h.stored_j)];
            if !h.coupling_j.is_empty() {
                terms.push(kj(&h.coupling_j));
            }
            (t, terms)
        })
        .collect();
    let charts: Vec<Chart<'_>> = runs
        .iter()
        .zip(&data)
        .map(|((name, _), (t, terms))| Chart {
            title: format!("cumulative energy: {name}"),
            x_label: "time (s)".into(),
            y_label: "energy (kJ)".into(),
            series: labels
                .iter()
                .zip(terms)
                .map(|(label, y)| Series { label: (*label).into(), x: t, y, dashed: *label == "input" })
                .collect(),
            x_range: None,
        })
        .collect();
    render_grid(&charts, GRID_COLUMNS)
}

/// Per controller, three panels against the reference: peak drift ratio (‰; the drift in mm
/// where the fixture states no story heights), peak absolute floor acceleration (m/s²) and peak
/// story shear (MN), each over the floor number from the base up (a value per story is drawn
/// at its upper floor).
fn envelopes(f: &FigureSet<'_>, reference: &Engineering, cases: &[(&str, &Engineering)]) -> String {
    let height: Vec<f64> = (0..f.prepared.structure.dof_count()).map(|i| i as f64).collect();
    let heights_known = reference.envelopes.story_drift_ratio.iter().all(Option::is_some);
    let quantities = |e: &Engineering| -> [Vec<f64>; 3] {
        let v = &e.envelopes;
        let drift = if heights_known {
            v.story_drift_ratio.iter().map(|r| r.map_or(f64::NAN, |r| r * 1e3)).collect()
        } else {
            v.story_drift_m.iter().map(|d| d * 1e3).collect()
        };
        [drift, v.floor_accel_m_per_s2.clone(), v.story_shear_n.iter().map(|s| s * 1e-6).collect()]
    };
    let reference = quantities(reference);
    let runs: Vec<[Vec<f64>; 3]> = cases.iter().map(|(_, e)| quantities(e)).collect();
    let drift = if heights_known {
        ("peak story drift ratio", "drift ratio (‰)")
    } else {
        ("peak story drift", "drift (mm; the fixture gives no story heights)")
    };
    let what = [
        drift,
        ("peak absolute floor acceleration", "acceleration (m/s²)"),
        ("peak story shear", "shear (MN)"),
    ];
    let mut charts = Vec::new();
    for ((name, _), run) in cases.iter().zip(&runs) {
        for (k, (title, unit)) in what.iter().enumerate() {
            charts.push(Chart {
                title: format!("{title}: {name}"),
                x_label: unit.to_string(),
                y_label: "floor (DOF from the base up)".into(),
                series: vec![
                    Series { label: "noncausal".into(), x: &reference[k], y: &height, dashed: true },
                    Series { label: (*name).into(), x: &run[k], y: &height, dashed: false },
                ],
                x_range: None,
            });
        }
    }
    render_grid(&charts, GRID_COLUMNS)
}

/// Per controller, the roof's pseudo-acceleration spectrum against the reference's, over
/// `log₁₀` of the period.
fn roof_spectrum(roof: usize, reference: &Engineering, cases: &[(&str, &Engineering)]) -> String {
    let log_t: Vec<f64> = reference.floor_spectra.periods_s.iter().map(|t| t.log10()).collect();
    let roof_of = |e: &Engineering| e.floor_spectra.psa_m_per_s2.get(roof).cloned().unwrap_or_default();
    let reference_psa = roof_of(reference);
    let runs: Vec<Vec<f64>> = cases.iter().map(|(_, e)| roof_of(e)).collect();
    let zeta = reference.floor_spectra.damping_ratio * 100.0;
    let charts: Vec<Chart<'_>> = cases
        .iter()
        .zip(&runs)
        .map(|((name, _), y)| Chart {
            title: format!("roof floor spectrum, {zeta} % damped: {name}"),
            x_label: "log₁₀ period (s)".into(),
            y_label: "pseudo-acceleration (m/s²)".into(),
            series: vec![
                Series { label: "noncausal".into(), x: &log_t, y: &reference_psa, dashed: true },
                Series { label: (*name).into(), x: &log_t, y, dashed: false },
            ],
            x_range: None,
        })
        .collect();
    render_grid(&charts, GRID_COLUMNS)
}
