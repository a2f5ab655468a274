//! An IDA's outputs beside `results.csv`: `ida.json` (each curve's runs sorted by scale with the
//! limit columns, and the capacities), `fragility.json` and `fragility.csv` (the lognormal fits),
//! and the figures `ida-curves.svg` and `fragility.svg`.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use serde_json::{Value, json};

use super::SweepSpec;
use super::fragility::{Capacity, Fit, INTENSITY_MEASURE, analyse, lognormal_cdf, sorted_points};
use super::ida::{Curve, Ida, cell, passes, stopped};
use crate::StudyError;
use rild_study_kit::outputs::{write_json, write_text, write_with};
use rild_study_kit::plot::{Chart, Marks, Series, render_grid_marked};

/// An IDA's analysis: `ida.json`'s content, the capacities and the fits.
pub struct Analysis {
    /// What `ida.json` holds.
    pub ida_json: Value,
    /// Per limit state, controller and record.
    pub capacities: Vec<Capacity>,
    /// Per limit state and controller.
    pub fits: Vec<Fit>,
    /// Each record's PGA at scale 1 (g).
    pub pga_g: HashMap<String, f64>,
}

/// The PGA (g) of `record` at scale 1, loaded once per record.
fn unit_pgas(ida: &Ida) -> Result<HashMap<String, f64>, StudyError> {
    ida.records
        .iter()
        .map(|r| {
            let record = rild_study_kit::records::load_record(
                &rild_study_kit::Edits::record(r, 1.0),
                "ida.records",
                None,
            )?;
            Ok((r.clone(), record.pga_m_per_s2() / rild_structures::G0_M_PER_S2))
        })
        .collect()
}

/// Capacities and fits of `curves` (from [`super::ida::trace`]).
pub fn analysis(spec: &SweepSpec, curves: &[Curve]) -> Result<Analysis, StudyError> {
    let ida = spec.ida.as_ref().ok_or_else(|| StudyError::Scenario {
        path: "sweep".into(),
        message: "the sweep has no `ida` block".into(),
    })?;
    let pga_g = unit_pgas(ida)?;
    let (capacities, fits) = analyse(ida, curves, &|r| Ok(pga_g.get(r).copied().unwrap_or(f64::NAN)))?;
    let mut columns: Vec<&str> = vec![ida.limit.column.as_str()];
    for s in &ida.limit_states {
        if !columns.contains(&s.column.as_str()) {
            columns.push(&s.column);
        }
    }
    let curves_json: Vec<Value> = curves
        .iter()
        .map(|c| {
            let unit = pga_g.get(&c.record).copied().unwrap_or(f64::NAN);
            let points: Vec<Value> = sorted_points(c)
                .into_iter()
                .map(|(scale, row)| {
                    let mut p = serde_json::Map::new();
                    p.insert("scale".into(), json!(scale));
                    p.insert("pga_g".into(), json!(scale * unit));
                    p.insert("stopped".into(), json!(stopped(row)));
                    p.insert(
                        "passed_limit".into(),
                        json!(passes(row, &ida.limit.column, ida.limit.value).ok()),
                    );
                    for col in &columns {
                        p.insert((*col).to_owned(), json!(cell(row, col)));
                    }
                    Value::Object(p)
                })
                .collect();
            json!({
                "record": c.record,
                "controller": c.controller,
                "pga_g_at_scale_1": unit,
                "runs": c.done.len(),
                "finished": c.next.is_none(),
                "points": points,
            })
        })
        .collect();
    let ida_json = json!({
        "intensity_measure": INTENSITY_MEASURE,
        "limit": ida.limit,
        "limit_states": ida.limit_states,
        "curves": curves_json,
        "capacities": capacities,
    });
    Ok(Analysis { ida_json, capacities, fits, pga_g })
}

/// `fragility.json`'s content.
pub fn fragility_json(a: &Analysis) -> Value {
    json!({
        "intensity_measure": INTENSITY_MEASURE,
        "fit": "lognormal by maximum likelihood, curves that never passed right-censored at their largest run",
        "fits": a.fits,
    })
}

/// Writes the IDA's files into `out_dir`; returns their paths.
pub fn write_outputs(spec: &SweepSpec, curves: &[Curve], out_dir: &Path) -> Result<Vec<PathBuf>, StudyError> {
    let a = analysis(spec, curves)?;
    let paths: Vec<PathBuf> =
        ["ida.json", "fragility.json", "fragility.csv", "ida-curves.svg", "fragility.svg"]
            .iter()
            .map(|f| out_dir.join(f))
            .collect();
    write_json(&paths[0], &a.ida_json)?;
    write_json(&paths[1], &fragility_json(&a))?;
    write_with(&paths[2], |out| {
        writeln!(out, "limit_state,column,value,controller,n,n_censored,median_pga_g,beta,note")?;
        for f in &a.fits {
            let num = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v}"));
            writeln!(
                out,
                "{},{},{},{},{},{},{},{},{}",
                csv_field(&f.limit_state),
                csv_field(&f.column),
                f.value,
                csv_field(&f.controller),
                f.n,
                f.n_censored,
                num(f.median_pga_g),
                num(f.beta),
                csv_field(&f.note)
            )?;
        }
        Ok(())
    })?;
    if let Some(ida) = &spec.ida {
        write_text(&paths[3], &curves_svg(ida, curves, &a))?;
        write_text(&paths[4], &fragility_svg(ida, &a))?;
    }
    Ok(paths)
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) { format!("\"{}\"", s.replace('"', "\"\"")) } else { s.to_owned() }
}

/// One panel per controller: each record's curve, the hunting limit's column against PGA.
fn curves_svg(ida: &Ida, curves: &[Curve], a: &Analysis) -> String {
    let data: Vec<(String, Vec<f64>, Vec<f64>, &str)> = curves
        .iter()
        .map(|c| {
            let unit = a.pga_g.get(&c.record).copied().unwrap_or(f64::NAN);
            let points = sorted_points(c);
            let x = points.iter().map(|(_, r)| cell(r, &ida.limit.column).unwrap_or(f64::NAN)).collect();
            let y = points.iter().map(|(s, _)| s * unit).collect();
            (c.record.clone(), x, y, c.controller.as_str())
        })
        .collect();
    let top = data.iter().flat_map(|d| d.2.iter().copied()).filter(|v| v.is_finite()).fold(0.0, f64::max);
    let limit_x = [ida.limit.value, ida.limit.value];
    let limit_y = [0.0, top.max(1e-3)];
    let stopped: Vec<(Vec<f64>, Vec<f64>, &str)> = curves
        .iter()
        .map(|c| {
            let unit = a.pga_g.get(&c.record).copied().unwrap_or(f64::NAN);
            let points: Vec<_> = sorted_points(c).into_iter().filter(|(_, r)| stopped(r)).collect();
            (
                points.iter().map(|(_, r)| cell(r, &ida.limit.column).unwrap_or(f64::NAN)).collect(),
                points.iter().map(|(s, _)| s * unit).collect(),
                c.controller.as_str(),
            )
        })
        .collect();
    let charts: Vec<Chart<'_>> = ida
        .controllers
        .iter()
        .map(|controller| {
            let mut series: Vec<Series<'_>> = data
                .iter()
                .filter(|d| d.3 == controller)
                .map(|d| Series { label: d.0.clone(), x: &d.1, y: &d.2, dashed: false })
                .collect();
            series.push(Series {
                label: format!("limit {} = {}", ida.limit.column, ida.limit.value),
                x: &limit_x,
                y: &limit_y,
                dashed: true,
            });
            Chart {
                title: format!("IDA curves · {controller}"),
                x_label: ida.limit.column.clone(),
                y_label: "PGA (g)".into(),
                series,
                x_range: None,
            }
        })
        .collect();
    let marks: Vec<Vec<Marks<'_>>> = ida
        .controllers
        .iter()
        .map(|controller| {
            stopped
                .iter()
                .filter(|s| s.2 == controller)
                .enumerate()
                .map(|(i, s)| Marks {
                    label: if i == 0 { "run stopped (ends the curve)".into() } else { String::new() },
                    x: &s.0,
                    y: &s.1,
                    color: 0,
                    hollow: true,
                })
                .collect()
        })
        .collect();
    render_grid_marked(&charts, &marks, 2)
}

/// One panel per limit state: each controller's lognormal CDF, with its empirical capacities
/// as markers (the Kaplan–Meier estimate under the censoring, at the middle of each step; the
/// censored capacities are no markers).
fn fragility_svg(ida: &Ida, a: &Analysis) -> String {
    let top =
        a.capacities.iter().map(|c| c.pga_g).filter(|v| v.is_finite()).fold(0.0, f64::max).max(1e-3) * 1.3;
    let grid: Vec<f64> = (0..=200).map(|i| top * f64::from(i) / 200.0).collect();
    // One line per controller (empty without a fit), so a controller keeps its colour.
    let mut lines: Vec<(String, Vec<f64>, &str)> = Vec::new();
    let mut empirical: Vec<(Vec<f64>, Vec<f64>, usize, &str)> = Vec::new();
    let empty: [f64; 0] = [];
    for state in &ida.limit_states {
        for (k, controller) in ida.controllers.iter().enumerate() {
            let Some(f) = a.fits.iter().find(|f| f.limit_state == state.name && &f.controller == controller)
            else {
                continue;
            };
            match (f.median_pga_g, f.beta) {
                (Some(m), Some(b)) => lines.push((
                    format!("{controller}: median {m:.3} g, β {b:.2} ({}/{} censored)", f.n_censored, f.n),
                    grid.iter().map(|&x| lognormal_cdf(x, m, b)).collect(),
                    &state.name,
                )),
                _ => lines.push((format!("{controller}: no fit ({})", f.note), Vec::new(), &state.name)),
            }
            let mut caps: Vec<(f64, bool)> = a
                .capacities
                .iter()
                .filter(|c| c.limit_state == state.name && &c.controller == controller)
                .map(|c| (c.pga_g, c.censored))
                .collect();
            caps.sort_by(|p, q| p.0.total_cmp(&q.0).then(p.1.cmp(&q.1)));
            let (mut x, mut y) = (Vec::new(), Vec::new());
            let (mut at_risk, mut survival) = (caps.len() as f64, 1.0);
            for (c, censored) in caps {
                if !censored {
                    // Drawn at the middle of the Kaplan–Meier step: (i − ½)/n without censoring.
                    let before = survival;
                    survival *= 1.0 - 1.0 / at_risk;
                    x.push(c);
                    y.push(1.0 - 0.5 * (before + survival));
                }
                at_risk -= 1.0;
            }
            empirical.push((x, y, k, &state.name));
        }
    }
    let charts: Vec<Chart<'_>> = ida
        .limit_states
        .iter()
        .map(|state| Chart {
            title: format!("{}: {} > {}", state.name, state.column, state.value),
            x_label: "PGA (g)".into(),
            y_label: "P(exceed | PGA)".into(),
            series: lines
                .iter()
                .filter(|l| l.2 == state.name)
                .map(|l| Series {
                    label: l.0.clone(),
                    x: if l.1.is_empty() { &empty } else { &grid },
                    y: &l.1,
                    dashed: false,
                })
                .collect(),
            x_range: Some((0.0, top)),
        })
        .collect();
    let marks: Vec<Vec<Marks<'_>>> = ida
        .limit_states
        .iter()
        .map(|state| {
            empirical
                .iter()
                .filter(|e| e.3 == state.name)
                .enumerate()
                .map(|(i, e)| Marks {
                    label: if i == 0 {
                        "capacities (Kaplan–Meier, step middles)".into()
                    } else {
                        String::new()
                    },
                    x: &e.0,
                    y: &e.1,
                    color: e.2,
                    hollow: false,
                })
                .collect()
        })
        .collect();
    render_grid_marked(&charts, &marks, 2)
}
