//! The figures every building study writes: interface drift, floor and roof absolute
//! acceleration and device force against the reference; force–drift loops; desired against
//! measured force (whole record and the strongest 10 s); the adaptive estimates against the
//! CWT ridge of the reference drift; the scalogram itself; and, where the record names a
//! window, the histories over that window alone.

use std::f64::consts::TAU;
use std::path::Path;

use crate::StudyError;
use crate::case::CaseSignals;
use crate::case::Prepared;
use crate::metrics::Ridge;
use crate::signals::{Signal, Signals};
use rild_study_kit::RecordChoice;
use rild_study_kit::outputs::write_text;
use rild_study_kit::plot::{Chart, Heatmap, Series, heatmap, render};

mod engineering;

/// Everything a record's figures draw from.
#[derive(Clone, Copy, Debug)]
pub struct FigureSet<'a> {
    /// Folder of the record's outputs.
    pub out_dir: &'a Path,
    /// The fixed CFB's tuning frequency (Hz), drawn with the adaptive estimates.
    pub cfb_frequency_hz: f64,
    /// Its structure and indices.
    pub prepared: &'a Prepared,
    /// The record.
    pub record: &'a RecordChoice,
    /// Step between kept samples (s).
    pub dt_s: f64,
    /// The reference's kept signals.
    pub reference: &'a Signals,
    /// Each controller's kept signals.
    pub cases: &'a [CaseSignals],
    /// CWT ridge and scalogram of the reference drift.
    pub ridge: &'a Ridge,
    /// Loop samples per kept sample.
    pub decimation: usize,
}

impl FigureSet<'_> {
    /// Writes `svg` as `name` in the record's folder.
    pub fn write(&self, name: &str, svg: &str) -> Result<(), StudyError> {
        write_text(&self.out_dir.join(name), svg)
    }

    fn time(&self) -> Vec<f64> {
        (0..self.reference.len()).map(|i| i as f64 * self.dt_s).collect()
    }

    /// One panel per controller: `signal` (scaled by `unit_scale`) against the reference's.
    pub fn history(
        &self,
        title: &str,
        unit: &str,
        signal: Signal,
        unit_scale: f64,
        window: Option<(f64, f64)>,
    ) -> String {
        let time = self.time();
        let scale = |s: &Signals| s.get(signal).iter().map(|v| v * unit_scale).collect::<Vec<f64>>();
        let reference = scale(self.reference);
        let runs: Vec<Vec<f64>> = self.cases.iter().map(|c| scale(&c.signals)).collect();
        let charts: Vec<Chart<'_>> = self
            .cases
            .iter()
            .zip(&runs)
            .map(|(c, y)| Chart {
                title: format!("{title}: {}", c.controller.name()),
                x_label: "time (s)".into(),
                y_label: unit.into(),
                series: vec![
                    Series { label: "noncausal".into(), x: &time, y: &reference, dashed: true },
                    Series { label: c.controller.name().into(), x: &time, y, dashed: false },
                ],
                x_range: window,
            })
            .collect();
        render(&charts)
    }
}

/// The shared figure set.
pub fn shared(f: &FigureSet<'_>) -> Result<(), StudyError> {
    let p = f.prepared;
    let labels = p.structure.dof_labels();
    let drift = Signal::Drift(p.link);
    let floor = Signal::AbsoluteAcceleration(p.floor);
    let roof = Signal::AbsoluteAcceleration(p.roof);
    let floor_title = format!("floor {} absolute acceleration", labels[p.floor]);
    let roof_title = format!("roof (floor {}) absolute acceleration", labels[p.roof]);
    let accel = "acceleration (m/s²)";
    f.write("drift.svg", &f.history("isolation drift", "drift (m)", drift, 1.0, None))?;
    f.write("acceleration.svg", &f.history(&floor_title, accel, floor, 1.0, None))?;
    f.write("roof-acceleration.svg", &f.history(&roof_title, accel, roof, 1.0, None))?;
    // Forces are drawn in kN, the unit a reader compares with the damper's 200 kN rating.
    f.write("force.svg", &f.history("damper force", "force (kN)", Signal::DeviceForce, 1e-3, None))?;
    if let Some(window) = f.record.window_s {
        f.write("drift-window.svg", &f.history("isolation drift", "drift (m)", drift, 1.0, Some(window)))?;
        f.write("acceleration-window.svg", &f.history(&floor_title, accel, floor, 1.0, Some(window)))?;
        f.write("roof-acceleration-window.svg", &f.history(&roof_title, accel, roof, 1.0, Some(window)))?;
    }
    loops(f)?;
    engineering::write(f)?;
    tracking(f)?;
    frequency(f)?;
    scalogram(f)
}

fn kn(y: &[f64]) -> Vec<f64> {
    y.iter().map(|v| v * 1e-3).collect()
}

fn loops(f: &FigureSet<'_>) -> Result<(), StudyError> {
    let drift = Signal::Drift(f.prepared.link);
    let reference = kn(f.reference.get(Signal::DeviceForce));
    let forces: Vec<Vec<f64>> = f.cases.iter().map(|c| kn(c.signals.get(Signal::DeviceForce))).collect();
    let charts: Vec<Chart<'_>> = f
        .cases
        .iter()
        .zip(&forces)
        .map(|(c, y)| Chart {
            title: format!("force–drift loop: {}", c.controller.name()),
            x_label: "isolation drift (m)".into(),
            y_label: "damper force (kN)".into(),
            series: vec![
                Series { label: "noncausal".into(), x: f.reference.get(drift), y: &reference, dashed: true },
                Series { label: c.controller.name().into(), x: c.signals.get(drift), y, dashed: false },
            ],
            x_range: None,
        })
        .collect();
    f.write("hysteresis.svg", &render(&charts))
}

/// Desired against measured force over the whole record, and over the 10 s around the largest
/// desired force, where the tracking law's switching can be seen.
fn tracking(f: &FigureSet<'_>) -> Result<(), StudyError> {
    let time = f.time();
    let tracked: Vec<(&str, Vec<f64>, Vec<f64>)> = f
        .cases
        .iter()
        .filter(|c| c.signals.has_desired_force())
        .map(|c| {
            (
                c.controller.name(),
                kn(c.signals.get(Signal::DeviceForce)),
                kn(c.signals.get(Signal::DesiredForce)),
            )
        })
        .collect();
    if tracked.is_empty() {
        return Ok(());
    }
    let charts = |zoom: bool| -> Vec<Chart<'_>> {
        tracked
            .iter()
            .map(|(name, measured, desired)| {
                let peak = desired
                    .iter()
                    .enumerate()
                    .fold((0, 0.0_f64), |(i, m), (j, v)| if v.abs() > m { (j, v.abs()) } else { (i, m) })
                    .0;
                let centre = time.get(peak).copied().unwrap_or(0.0);
                let title = if zoom {
                    "desired versus measured force, strongest 10 s"
                } else {
                    "desired versus measured force"
                };
                Chart {
                    title: format!("{title}: {name}"),
                    x_label: "time (s)".into(),
                    y_label: "force (kN)".into(),
                    series: vec![
                        Series { label: "desired".into(), x: &time, y: desired, dashed: true },
                        Series { label: "measured".into(), x: &time, y: measured, dashed: false },
                    ],
                    x_range: zoom.then(|| ((centre - 5.0).max(0.0), centre + 5.0)),
                }
            })
            .collect()
    };
    f.write("force-tracking.svg", &render(&charts(false)))?;
    f.write("force-tracking-zoom.svg", &render(&charts(true)))
}

/// The adaptive laws' estimates (closed loop, and offline on the reference) against the CWT
/// ridge of the reference drift and the fixed tuning frequencies.
fn frequency(f: &FigureSet<'_>) -> Result<(), StudyError> {
    let ridge = f.ridge;
    let t: Vec<f64> = (0..ridge.hz.len()).map(|i| i as f64 * ridge.dt_s).collect();
    // The kept signals are every `decimation`-th loop sample; the ridge every
    // `ridge.decimation`-th.
    let stride = (ridge.decimation / f.decimation.max(1)).max(1);
    let on_grid = |w: &[f64]| -> Vec<f64> { w.iter().step_by(stride).map(|w| w / TAU).collect() };
    let mut lines: Vec<(String, Vec<f64>, bool)> =
        vec![("fixed ω_f".into(), vec![f.cfb_frequency_hz; t.len()], true)];
    for c in f.cases {
        if let crate::config::ControllerSpec::CfbAt { name, frequency_hz } = &c.controller {
            lines.push((format!("{name} ω_f"), vec![*frequency_hz; t.len()], true));
        }
    }
    // The warm-up variants get a panel of their own: beside the default laws and their
    // offline runs they would double the legend and hide the comparison.
    let (variants, adaptive): (Vec<&CaseSignals>, Vec<&CaseSignals>) = f
        .cases
        .iter()
        .filter(|c| c.controller.is_adaptive())
        .partition(|c| c.controller.warm_up_override().is_some());
    for c in &adaptive {
        lines.push((
            c.controller.name().to_owned(),
            on_grid(c.signals.get(Signal::FrequencyEstimate)),
            false,
        ));
    }
    for c in &adaptive {
        if let Some(w) = &c.offline_rad_s {
            lines.push((format!("{} offline on noncausal", c.controller.name()), on_grid(w), true));
        }
    }
    let variant_lines: Vec<(String, Vec<f64>)> = variants
        .iter()
        .map(|c| (c.controller.name().to_owned(), on_grid(c.signals.get(Signal::FrequencyEstimate))))
        .collect();
    let references = || {
        vec![
            Series { label: "CWT ridge (noncausal drift)".into(), x: &t, y: &ridge.hz, dashed: false },
            Series {
                label: "energy-weighted CWT frequency".into(),
                x: &t,
                y: &ridge.weighted_hz,
                dashed: false,
            },
        ]
    };
    let mut series = references();
    series.extend(lines.iter().map(|(label, y, dashed)| Series {
        label: label.clone(),
        x: &t,
        y,
        dashed: *dashed,
    }));
    // The strong motion and 30 s after it: the quiet rest shows only the nominal fallback.
    let end = t.last().copied().unwrap_or(0.0);
    let shown = (ridge.strong_motion.1 as f64 * ridge.dt_s + 30.0).min(end);
    let x_range = (shown < end).then_some((0.0, shown));
    let mut charts = vec![Chart {
        title: "response frequency: estimates against the CWT ridge and weighted frequency".into(),
        x_label: "time (s)".into(),
        y_label: "frequency (Hz)".into(),
        series,
        x_range,
    }];
    if !variant_lines.is_empty() {
        let mut series = references();
        series.extend(variant_lines.iter().map(|(label, y)| Series {
            label: label.clone(),
            x: &t,
            y,
            dashed: false,
        }));
        charts.push(Chart {
            title: "the same laws under the hold and grow warm-up settings".into(),
            x_label: "time (s)".into(),
            y_label: "frequency (Hz)".into(),
            series,
            x_range,
        });
    }
    f.write("frequency.svg", &render(&charts))
}

fn scalogram(f: &FigureSet<'_>) -> Result<(), StudyError> {
    let s = &f.ridge.scalogram;
    let t: Vec<f64> = (0..s.samples).map(|i| i as f64 * f.ridge.dt_s).collect();
    f.write(
        "scalogram.svg",
        &heatmap(&Heatmap {
            title: "CWT scalogram |W| of the noncausal isolation drift (Morlet, ω₀ = 6)".into(),
            x_label: "time (s)".into(),
            y_label: "frequency (Hz)".into(),
            x: &t,
            y: &s.frequency_hz,
            values: &s.magnitude,
            overlay: Some(("ridge", &t, &f.ridge.hz)),
        }),
    )
}
