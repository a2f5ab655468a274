//! The passive study's per-record files and figures: its CSV, the loops, histories and transfer
//! functions of each record, and the template NSD's figure.

use std::path::Path;

use rild_devices::TemplateNsdConfig;
use rild_study_kit::RecordChoice;
use rild_study_kit::outputs::write_csv;
use rild_study_kit::plot::{Chart, Series};

use super::super::{SdofRun, times, write_figure};
use super::{CASES, LABELS, PassiveConfig};
use crate::StudyError;

impl PassiveConfig {
    pub(super) fn record_outputs(
        &self,
        folder: &Path,
        choice: &RecordChoice,
        runs: &[SdofRun],
    ) -> Result<(), StudyError> {
        let (record, scale) = (&choice.name, choice.scale);
        let n = runs[0].drift_m.len();
        let t = times(n, self.dt_s);
        let totals: Vec<Vec<f64>> = runs.iter().map(SdofRun::total_force_n).collect();
        let mut names = vec!["time_s".to_owned()];
        let mut columns: Vec<&[f64]> = vec![&t];
        for (name, (run, total)) in CASES.iter().zip(runs.iter().zip(&totals)) {
            names.push(format!("drift_{name}_m"));
            columns.push(&run.drift_m);
            names.push(format!("abs_accel_{name}_m_per_s2"));
            columns.push(&run.abs_accel_m_per_s2);
            names.push(format!("force_{name}_n"));
            columns.push(total);
        }
        for (name, run) in [("maxwell_ideal_nsd", &runs[2]), ("maxwell_template_nsd", &runs[3])] {
            names.push(format!("maxwell_force_{name}_n"));
            columns.push(&run.forces_n[0]);
            names.push(format!("nsd_force_{name}_n"));
            columns.push(&run.forces_n[1]);
        }
        write_csv(&folder.join("timeseries.csv"), &names, &columns)?;
        let title = |what: &str| format!("{what}: {record} ×{scale}");
        write_figure(
            folder,
            "responses",
            &[
                Chart {
                    title: title("Drift"),
                    x_label: "time (s)".into(),
                    y_label: "drift x (m)".into(),
                    series: four(
                        &t,
                        [&runs[0].drift_m, &runs[1].drift_m, &runs[2].drift_m, &runs[3].drift_m],
                    ),
                    x_range: choice.window_s,
                },
                Chart {
                    title: title("Absolute acceleration"),
                    x_label: "time (s)".into(),
                    y_label: "absolute acceleration (m/s²)".into(),
                    series: four(
                        &t,
                        [
                            &runs[0].abs_accel_m_per_s2,
                            &runs[1].abs_accel_m_per_s2,
                            &runs[2].abs_accel_m_per_s2,
                            &runs[3].abs_accel_m_per_s2,
                        ],
                    ),
                    x_range: choice.window_s,
                },
                Chart {
                    title: title("Total damping-network force"),
                    x_label: "time (s)".into(),
                    y_label: "force (N)".into(),
                    series: four(&t, [&totals[0], &totals[1], &totals[2], &totals[3]]),
                    x_range: choice.window_s,
                },
            ],
        )?;
        let loops: Vec<Series<'_>> = (0..4)
            .map(|i| Series { label: LABELS[i].into(), x: &runs[i].drift_m, y: &totals[i], dashed: i == 0 })
            .collect();
        write_figure(
            folder,
            "hysteresis",
            &[Chart {
                title: title("Total force–drift loops"),
                x_label: "drift x (m)".into(),
                y_label: "total damping force (N)".into(),
                series: loops,
                x_range: None,
            }],
        )?;
        let element_loops = |which: usize| -> Vec<Series<'_>> {
            [(2, "with ideal NSD"), (3, "with template NSD")]
                .into_iter()
                .map(|(i, label)| Series {
                    label: label.into(),
                    x: &runs[i].drift_m,
                    y: &runs[i].forces_n[which],
                    dashed: false,
                })
                .collect()
        };
        write_figure(
            folder,
            "element_hysteresis",
            &[
                Chart {
                    title: title("Maxwell element force–drift"),
                    x_label: "drift x (m)".into(),
                    y_label: "Maxwell force (N)".into(),
                    series: element_loops(0),
                    x_range: None,
                },
                Chart {
                    title: title("Negative-stiffness force–drift"),
                    x_label: "drift x (m)".into(),
                    y_label: "NSD force (N)".into(),
                    series: element_loops(1),
                    x_range: None,
                },
            ],
        )
    }
}

/// The four shown cases as series over `x`, the noncausal reference dashed.
pub(super) fn four<'a>(x: &'a [f64], ys: [&'a [f64]; 4]) -> Vec<Series<'a>> {
    ys.into_iter()
        .enumerate()
        .map(|(i, y)| Series { label: LABELS[i].into(), x, y, dashed: i == 0 })
        .collect()
}

/// The template's force and tangent stiffness against the ideal NSD, with the departure drift.
pub(super) fn template_figure(
    out_dir: &Path,
    template: &TemplateNsdConfig,
    ideal_n_per_m: f64,
    departure: Option<f64>,
) -> Result<(), StudyError> {
    let nsd = template.build(1.0).map_err(|source| StudyError::Device { component: "template", source })?;
    let x: Vec<f64> = (0..=400).map(|i| template.stroke_m * (f64::from(i) / 200.0 - 1.0)).collect();
    let force: Vec<f64> = x.iter().map(|&x| nsd.elastic_force_n(x)).collect();
    let ideal_force: Vec<f64> = x.iter().map(|&x| ideal_n_per_m * x).collect();
    let tangent: Vec<f64> = x.iter().map(|&x| nsd.tangent_stiffness_n_per_m(x)).collect();
    let ideal_tangent = vec![ideal_n_per_m; x.len()];
    let (mark_x, mark_y): (Vec<f64>, Vec<f64>) = match departure {
        Some(d) => {
            let lo = tangent.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = tangent.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            (vec![d, d, f64::NAN, -d, -d], vec![lo, hi, f64::NAN, hi, lo])
        }
        None => (Vec::new(), Vec::new()),
    };
    let mark_label = departure.map_or_else(String::new, |d| format!("±{d:.3} m: 10% departure"));
    let mut tangent_series = vec![
        Series { label: "template NSD".into(), x: &x, y: &tangent, dashed: false },
        Series { label: "ideal NSD −ηk".into(), x: &x, y: &ideal_tangent, dashed: true },
    ];
    if departure.is_some() {
        tangent_series.push(Series { label: mark_label, x: &mark_x, y: &mark_y, dashed: true });
    }
    write_figure(
        out_dir,
        "template_nsd",
        &[
            Chart {
                title: "Curved-template NSD: force (μ = 0)".into(),
                x_label: "displacement x (m)".into(),
                y_label: "force (N)".into(),
                series: vec![
                    Series { label: "template NSD".into(), x: &x, y: &force, dashed: false },
                    Series { label: "ideal NSD −ηk·x".into(), x: &x, y: &ideal_force, dashed: true },
                ],
                x_range: None,
            },
            Chart {
                title: "Curved-template NSD: tangent stiffness".into(),
                x_label: "displacement x (m)".into(),
                y_label: "tangent stiffness (N/m)".into(),
                series: tangent_series,
                x_range: None,
            },
        ],
    )
}
