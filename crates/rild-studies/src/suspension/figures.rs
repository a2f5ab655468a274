//! The study's SVG figures, drawn by [`rild_study_kit::plot`].

use super::frequency::Transmissibility;
use super::report::Report;
use super::scenario::SuspensionScenario;
use rild_study_kit::plot::{Chart, Series, render};

/// A panel's quantity: title, axis label, and the curve it reads.
type Quantity = (&'static str, &'static str, fn(&Transmissibility) -> &Vec<f64>);
/// A robustness metric: title, axis label, and the value it reads.
type Metric = (&'static str, &'static str, fn(&super::RunSummary) -> f64);
/// A labelled line.
type Line = (String, Vec<f64>, Vec<f64>);

fn series<'a>(label: impl Into<String>, x: &'a [f64], y: &'a [f64], dashed: bool) -> Series<'a> {
    Series { label: label.into(), x, y, dashed }
}

/// Every figure as `(file name, SVG)`.
pub fn all(r: &Report, s: &SuspensionScenario) -> Vec<(String, String)> {
    vec![
        ("transmissibility.svg".into(), transmissibility(r, false)),
        ("transmissibility-exact.svg".into(), transmissibility(r, true)),
        ("hysteresis.svg".into(), hysteresis(r, s.hysteresis_window_s)),
        ("robustness.svg".into(), robustness(r, s)),
        ("kalman.svg".into(), kalman(r, s)),
        ("stop-and-go.svg".into(), stop_and_go(r)),
    ]
}

/// Stride through the exact grid when drawing.
const EXACT_PLOT_STRIDE: usize = 4;

/// The laws the study computes exactly (linear with an ideal actuator); the rest have H1 only.
const LINEAR: [&str; 4] = ["noncausal", "passive", "cfb", "mcfb"];

/// Four panels (`z_s`, `z_u`, `A_s`, `A_u` per road displacement) with the modal frequencies
/// marked. `validation`: H1 (solid) against the exact response (dashed) of the linear laws;
/// otherwise every ideal-actuator law at the source's gains, exact (solid) where linear and H1
/// (dashed) for the clipped skyhook, groundhook and hybrid.
fn transmissibility(r: &Report, validation: bool) -> String {
    // Every 4th point of the exact grid (250 per decade) draws the curves as smoothly at a
    // quarter of the file size; the peaks are taken on the full grid.
    let thin = |x: &[f64]| x.iter().step_by(EXACT_PLOT_STRIDE).copied().collect::<Vec<_>>();
    let thinned: Vec<(String, bool, Transmissibility)> = r
        .curves
        .iter()
        .map(|(n, e, t)| {
            let t = if *e {
                Transmissibility {
                    z_s: thin(&t.z_s),
                    z_u: thin(&t.z_u),
                    a_s: thin(&t.a_s),
                    a_u: thin(&t.a_u),
                }
            } else {
                t.clone()
            };
            (n.clone(), *e, t)
        })
        .collect();
    let fx_thin = thin(&r.exact_frequency_hz);
    let (f, fx) = (&r.frequency_hz, &fx_thin);
    let [f1, f2] = r.modal_frequencies_hz;
    let pick =
        |name: &str, exact: bool| thinned.iter().find(|(n, e, _)| n == name && *e == exact).map(|c| &c.2);
    let names: &[&str] = if validation {
        &["passive", "cfb", "mcfb"]
    } else {
        &["noncausal", "passive", "cfb", "mcfb", "skyhook", "groundhook", "hybrid"]
    };
    let quantities: [Quantity; 4] = [
        ("sprung-mass displacement", "|z_s / z_r| (-)", |t| &t.z_s),
        ("unsprung-mass displacement", "|z_u / z_r| (-)", |t| &t.z_u),
        ("sprung-mass acceleration", "|A_s / z_r| (1/s²)", |t| &t.a_s),
        ("unsprung-mass acceleration", "|A_u / z_r| (1/s²)", |t| &t.a_u),
    ];
    let mut tops = Vec::new();
    for (_, _, get) in &quantities {
        let top = r
            .curves
            .iter()
            .filter(|(n, _, _)| names.contains(&n.as_str()))
            .flat_map(|(_, _, t)| get(t).iter().copied())
            .filter(|v| v.is_finite())
            .fold(0.0_f64, f64::max);
        // One bracket over both modes (a series per marker would exceed the palette).
        tops.push([0.0, top * 1.05, top * 1.05, 0.0]);
    }
    let markers = [f1, f1, f2, f2];
    let charts: Vec<Chart<'_>> = quantities
        .iter()
        .zip(&tops)
        .map(|((title, y_label, get), top)| {
            let mut list = Vec::new();
            for name in names {
                let linear = LINEAR.contains(name);
                if validation {
                    if let Some(t) = pick(name, false) {
                        list.push(series(format!("{name} H1"), f, get(t), false));
                    }
                    if let Some(t) = pick(name, true) {
                        list.push(series(format!("{name} exact"), fx, get(t), true));
                    }
                } else if let Some(t) = pick(name, linear) {
                    let (label, x) =
                        if linear { (format!("{name} exact"), fx) } else { (format!("{name} H1"), f) };
                    list.push(series(label, x, get(t), !linear));
                }
            }
            list.push(series(format!("modes {f1:.2} / {f2:.2} Hz"), &markers, top, true));
            Chart {
                title: format!(
                    "{title} per road displacement{}",
                    if validation {
                        format!(": H1 ({:.4} Hz bins) vs exact", r.h1_resolution_hz)
                    } else {
                        ": exact, H1 dashed".to_owned()
                    }
                ),
                x_label: "frequency (Hz)".into(),
                y_label: (*y_label).into(),
                series: list,
                x_range: Some((0.0, *f.last().unwrap_or(&20.0))),
            }
        })
        .collect();
    render(&charts)
}

/// Force against deflection over a window at the middle of each road run.
fn hysteresis(r: &Report, window_s: f64) -> String {
    let charts: Vec<Chart<'_>> = r
        .figures
        .hysteresis
        .iter()
        .map(|(speed, loops)| Chart {
            title: format!(
                "device force vs suspension deflection, road at {speed} km/h ({window_s} s mid-run)"
            ),
            x_label: "suspension deflection z_s − z_u (m)".into(),
            y_label: "force F (N)".into(),
            series: loops
                .iter()
                .filter(|(n, _, _)| ["noncausal", "cfb", "mcfb"].contains(&n.as_str()))
                .map(|(n, x, f)| {
                    series(
                        if n == "noncausal" { "ideal RILD".into() } else { n.clone() },
                        x,
                        f,
                        n == "noncausal",
                    )
                })
                .collect(),
            x_range: None,
        })
        .collect();
    render(&charts)
}

/// The sprung-mass sweep: comfort, deflection, road holding against the mass factor.
fn robustness(r: &Report, s: &SuspensionScenario) -> String {
    let mut names: Vec<&str> = Vec::new();
    for row in &r.robustness {
        if !names.contains(&row.controller.as_str()) {
            names.push(&row.controller);
        }
    }
    let column = |name: &str, get: fn(&super::RunSummary) -> f64| -> (Vec<f64>, Vec<f64>) {
        r.robustness.iter().filter(|x| x.controller == name).map(|x| (x.sprung_mass_factor, get(x))).unzip()
    };
    let metrics: [Metric; 3] = [
        ("comfort: ISO 2631-1 W_k-weighted RMS of A_s", "weighted RMS A_s (m/s²)", |x| {
            x.iso2631_weighted_rms_m_per_s2
        }),
        ("RMS suspension deflection", "RMS z_s − z_u (mm)", |x| 1e3 * x.rms.suspension_deflection_m),
        ("road holding: RMS dynamic tire load / static load", "ratio (-)", |x| x.dynamic_tire_load_ratio_rms),
    ];
    let data: Vec<Vec<Line>> = metrics
        .iter()
        .map(|(_, _, get)| {
            names
                .iter()
                .map(|n| {
                    let (x, y) = column(n, *get);
                    ((*n).to_owned(), x, y)
                })
                .collect()
        })
        .collect();
    let charts: Vec<Chart<'_>> = metrics
        .iter()
        .zip(&data)
        .map(|((title, y_label, _), lines)| Chart {
            title: format!("{title}, road at {} km/h, designs fixed", s.robustness.speed_kmh),
            x_label: "sprung mass / nominal (-)".into(),
            y_label: (*y_label).into(),
            series: lines.iter().map(|(n, x, y)| series(n.clone(), x, y, n == "noncausal")).collect(),
            x_range: None,
        })
        .collect();
    render(&charts)
}

/// MCFB on Kalman estimates against MCFB on true states at the robustness speed, a 3 s window.
fn kalman(r: &Report, s: &SuspensionScenario) -> String {
    let get =
        |name: &str| r.figures.kalman.iter().find(|(n, _)| n == name).map_or(&[][..], |c| c.1.as_slice());
    let t = get("time_s");
    let start = t.len() / 3;
    let end = (start + (3.0 / s.dt_s) as usize).min(t.len());
    let w = |x: &'static str| {
        let c = get(x);
        if c.len() >= end { &c[start..end] } else { c }
    };
    let tw = if t.len() >= end { &t[start..end] } else { t };
    let noise = s.kalman.accelerometer.noise_rms;
    render(&[
        Chart {
            title: format!("sprung-mass acceleration, MCFB, road at {} km/h", s.robustness.speed_kmh),
            x_label: "time (s)".into(),
            y_label: "A_s (m/s²)".into(),
            series: vec![
                series("true states", tw, w("a_s true states"), false),
                series(format!("Kalman, {noise} m/s² noise"), tw, w("a_s kalman"), true),
            ],
            x_range: None,
        },
        Chart {
            title: "MCFB force, true states vs Kalman estimates".into(),
            x_label: "time (s)".into(),
            y_label: "F (N)".into(),
            series: vec![
                series("true states", tw, w("force true states"), false),
                series(format!("Kalman, {noise} m/s² noise"), tw, w("force kalman"), true),
            ],
            x_range: None,
        },
    ])
}

/// The stop-and-go drive: speed and class, the adaptive estimates, and the deflection.
fn stop_and_go(r: &Report) -> String {
    let get =
        |name: &str| r.figures.drive.iter().find(|(n, _)| n == name).map_or(&[][..], |c| c.1.as_slice());
    let t = get("time_s");
    let [f1, f2] = r.modal_frequencies_hz;
    let f1_line = vec![f1; t.len()];
    let f2_line = vec![f2; t.len()];
    let class: Vec<f64> = get("class").iter().map(|c| 25.0 * c).collect();
    render(&[
        Chart {
            title:
                "stop-and-go drive: speed, and road class (A = 0, B = 25, C = 50, D = 75 on the same axis)"
                    .into(),
            x_label: "time (s)".into(),
            y_label: "speed (km/h)".into(),
            series: vec![
                series("speed", t, get("speed_kmh"), false),
                series("road class x 25", t, &class, true),
            ],
            x_range: None,
        },
        Chart {
            title: "adaptive laws' running frequency estimates".into(),
            x_label: "time (s)".into(),
            y_label: "frequency (Hz)".into(),
            series: vec![
                series("adaptive CFB", t, get("adaptive-cfb.estimate1_hz"), false),
                series("adaptive MCFB mode 1", t, get("adaptive-mcfb.estimate1_hz"), false),
                series("adaptive MCFB mode 2", t, get("adaptive-mcfb.estimate2_hz"), false),
                series(format!("f1 = {f1:.2} Hz (fixed CFB, MCFB)"), t, &f1_line, true),
                series(format!("f2 = {f2:.2} Hz (fixed MCFB)"), t, &f2_line, true),
            ],
            x_range: None,
        },
        Chart {
            title: "suspension deflection".into(),
            x_label: "time (s)".into(),
            y_label: "z_s − z_u (m)".into(),
            series: vec![
                series("ideal RILD", t, get("noncausal.deflection_m"), true),
                series("passive", t, get("passive.deflection_m"), false),
                series("cfb", t, get("cfb.deflection_m"), false),
                series("adaptive-cfb", t, get("adaptive-cfb.deflection_m"), false),
                series("mcfb", t, get("mcfb.deflection_m"), false),
                series("adaptive-mcfb", t, get("adaptive-mcfb.deflection_m"), false),
            ],
            x_range: None,
        },
    ])
}
