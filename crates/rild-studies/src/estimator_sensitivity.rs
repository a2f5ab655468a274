//! `estimator-sensitivity`: the source's numerical study of the adaptive estimators
//! (docs/studies.md). The uncontrolled building is integrated under one record at the loop
//! rate; each estimator only observes the isolation drift (with its exact relative velocity
//! and acceleration from the integrator) at each (sampling rate, sampling range) setting of
//! the grid, and its estimate is judged against the CWT ridge of the same drift and against its
//! energy-weighted scalogram frequency over the strong motion.

use std::fmt::Write as _;
use std::path::Path;

use rild_control::{AdaptiveCfbConfig, FrequencyEstimator, Measurement};
use rild_dsp::Process as _;
use rild_structures::{IntegratorConfig, Scheme, StepInput, Structure};
use serde::{Deserialize, Serialize};

use crate::StudyError;
use crate::metrics::{Ridge, cwt_ridge, frequency_tracking};
use crate::positive;
use rild_study_kit::outputs::{write_json, write_text};
use rild_study_kit::plot::{Chart, Series, render};
use rild_study_kit::{Context, FolderOutcome, RecordChoice, Scenario, Study, scenario_to_ron};

/// Name of the study (command line, default scenario file, `summary.json`).
pub const NAME: &str = "estimator-sensitivity";

/// One grid point: the estimators' down-sampled rate and their window.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridPoint {
    /// Sampling rate (Hz); must divide the loop rate.
    pub sampling_rate_hz: f64,
    /// Sampling range as a multiple of the fundamental period `T_n` (1 = `T_n`).
    pub range_periods: f64,
}

/// The scenario file. Units are in the field names.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EstimatorSensitivityConfig {
    /// Structure fixture name or path.
    pub structure: String,
    /// Label of the isolation story whose drift the estimators observe.
    pub isolation_story: String,
    /// The record and its scale.
    pub record: RecordChoice,
    /// Integration step (s).
    pub dt_s: f64,
    /// The grid.
    pub grid: Vec<GridPoint>,
    /// Lower saturation of every estimate (Hz).
    pub min_frequency_hz: f64,
    /// Upper saturation of every estimate (Hz).
    pub max_frequency_hz: f64,
    /// RMS drift over the window below which the nominal frequency is used (m).
    pub min_rms_displacement_m: f64,
    /// What the estimators compute before their window is full (default: a zero-filled
    /// window; docs/theory.md §7).
    #[serde(default = "crate::config::default_warm_up")]
    pub warm_up: rild_control::WarmUp,
}

/// Largest window the study accepts (samples): 1000 Hz × 8 s.
const CAPACITY: usize = 8001;
/// The estimators compared, with their names.
const ESTIMATORS: [(FrequencyEstimator, &str); 3] = [
    (FrequencyEstimator::VelocityDisplacement, "V-D"),
    (FrequencyEstimator::AccelerationDisplacement, "A-D"),
    (FrequencyEstimator::Resonator, "resonator"),
];

/// One estimator at one grid point, against the ridge.
#[derive(Clone, Debug, Serialize)]
pub struct Cell {
    /// Sampling rate (Hz).
    pub sampling_rate_hz: f64,
    /// Sampling range (s).
    pub sampling_range_s: f64,
    /// `V-D`, `A-D` or `resonator`.
    pub estimator: &'static str,
    /// Share of the ridge grid where the estimate was its own (not the nominal fallback).
    pub active_share: f64,
    /// Mean estimate − ridge over that share (Hz).
    pub mean_bias_hz: f64,
    /// Mean |estimate − ridge| over that share (Hz).
    pub mean_abs_deviation_hz: f64,
    /// Mean estimate − energy-weighted scalogram frequency over the strong motion (Hz).
    pub weighted_mean_bias_hz: f64,
    /// Mean |estimate − weighted frequency| over the strong motion (Hz): the grading metric.
    pub weighted_mean_abs_deviation_hz: f64,
    /// The estimate's lag behind the weighted frequency over the strong motion (s).
    pub lag_s: f64,
}

/// What a run produced.
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    /// Study name.
    pub scenario: &'static str,
    /// Record name and scale.
    pub record: String,
    /// Scale applied.
    pub scale: f64,
    /// Fundamental frequency of the structure (Hz): `1/T_n`, also the estimators' nominal.
    pub fundamental_frequency_hz: f64,
    /// Every cell of the grid, grid point by grid point.
    pub cells: Vec<Cell>,
}

fn validate(c: &EstimatorSensitivityConfig) -> Result<(), StudyError> {
    positive("dt_s", c.dt_s)?;
    positive("record.scale", c.record.scale)?;
    if c.grid.is_empty() {
        return Err(StudyError::parameter("grid", 0.0, "at least one grid point is needed"));
    }
    for (i, g) in c.grid.iter().enumerate() {
        positive(&format!("grid[{i}].sampling_rate_hz"), g.sampling_rate_hz)?;
        positive(&format!("grid[{i}].range_periods"), g.range_periods)?;
    }
    Ok(())
}

/// The drift, its velocity and acceleration of the uncontrolled structure, at `dt_s`.
fn response(
    structure: &Structure,
    link: usize,
    ground: &[f64],
    dt_s: f64,
) -> Result<[Vec<f64>; 3], StudyError> {
    let config = IntegratorConfig { scheme: Scheme::Zoh, dt_s, forces: vec![], elements: vec![] };
    let mut integrator = config.build(structure).map_err(|source| StudyError::Analysis {
        context: "integrator of the uncontrolled structure",
        source,
    })?;
    let l = &structure.links()[link];
    let across = |v: &[f64]| v[l.upper] - l.lower.map_or(0.0, |d| v[d]);
    let mut acceleration = vec![0.0; structure.dof_count()];
    let mut out = [Vec::with_capacity(ground.len()), Vec::with_capacity(ground.len()), Vec::new()];
    out[2].reserve(ground.len());
    for &ag in ground {
        // The state at t_k, then the step to t_{k+1} forms the accelerations at t_k.
        out[0].push(across(integrator.displacement_m()));
        out[1].push(across(integrator.velocity_m_per_s()));
        integrator.process_with_acceleration(
            StepInput { ground_acceleration_m_per_s2: ag, forces_n: &[] },
            &mut acceleration,
        );
        out[2].push(across(&acceleration));
    }
    Ok(out)
}

/// The study.
#[derive(Clone, Copy, Debug)]
pub struct EstimatorSensitivity;

impl Study for EstimatorSensitivity {
    const NAME: &'static str = NAME;
    const DESCRIPTION: &'static str = "the adaptive estimators (V-D, A-D, resonator) against the CWT ridge over sampling rates and ranges, uncontrolled building";

    type Scenario = EstimatorSensitivityConfig;
    type Outcome = FolderOutcome<Summary>;

    fn run(
        config: &EstimatorSensitivityConfig,
        ctx: &Context<'_>,
    ) -> Result<FolderOutcome<Summary>, StudyError> {
        ctx.in_one_folder(|out_dir| {
            let summary = run_into(config, out_dir, ctx.options.figures)?;
            let text = table(&summary);
            Ok((summary, text))
        })
    }
}

impl Scenario for EstimatorSensitivityConfig {
    fn validate(&self) -> Result<(), StudyError> {
        validate(self)
    }
}

/// Runs the grid (validated); writes `summary.json`, `scenario.ron` and (with `figures`)
/// `estimates.svg` into `out_dir`.
fn run_into(
    config: &EstimatorSensitivityConfig,
    out_dir: &Path,
    figures: bool,
) -> Result<Summary, StudyError> {
    let structure = Structure::load(&config.structure).map_err(|source| StudyError::Structure {
        context: format!("structure {}", config.structure),
        source,
    })?;
    let link = structure.link_index(&config.isolation_story).map_err(|source| StudyError::Structure {
        context: format!("isolation_story {:?}", config.isolation_story),
        source,
    })?;
    let modal = structure
        .modal()
        .map_err(|source| StudyError::Structure { context: "modal analysis".into(), source })?;
    let f_n = modal.frequencies_hz.first().copied().unwrap_or(f64::NAN);
    positive("fundamental frequency of the structure", f_n)?;
    let ground =
        rild_study_kit::records::load_ground_motion(&config.record.name, config.record.scale, config.dt_s)?;
    let [x, v, a] = response(&structure, link, &ground, config.dt_s)?;
    let ridge = cwt_ridge(&x, config.dt_s, Some(&ground))?;

    let mut cells = Vec::new();
    let mut traces = Vec::new();
    for (gi, g) in config.grid.iter().enumerate() {
        let range_s = g.range_periods / f_n;
        let mut row = Vec::new();
        for (estimator, label) in ESTIMATORS {
            let c = AdaptiveCfbConfig {
                loss_factor: 1.0,
                stiffness_n_per_m: 1.0,
                estimator,
                nominal_frequency_hz: f_n,
                sampling_rate_hz: g.sampling_rate_hz,
                sampling_range_s: range_s,
                min_frequency_hz: config.min_frequency_hz,
                max_frequency_hz: config.max_frequency_hz,
                min_rms_displacement_m: config.min_rms_displacement_m,
                clip_to_dissipative: false,
                warm_up: config.warm_up,
            };
            let mut controller =
                c.build::<f64, CAPACITY>(config.dt_s).map_err(|source| StudyError::Control {
                    component: format!("grid[{gi}] {label} ({} Hz, {range_s:.3} s)", g.sampling_rate_hz),
                    source,
                })?;
            let estimate: Vec<f64> = (0..x.len())
                .map(|i| {
                    controller.process(Measurement::device(x[i], v[i], a[i], 0.0));
                    controller.estimate_rad_s()
                })
                .collect();
            let t = frequency_tracking(&estimate, &estimate, &ridge, f_n);
            cells.push(Cell {
                sampling_rate_hz: g.sampling_rate_hz,
                sampling_range_s: range_s,
                estimator: label,
                active_share: t.active_share,
                mean_bias_hz: t.mean_bias_hz,
                mean_abs_deviation_hz: t.mean_abs_deviation_hz,
                weighted_mean_bias_hz: t.weighted_mean_bias_hz,
                weighted_mean_abs_deviation_hz: t.weighted_mean_abs_deviation_hz,
                lag_s: t.lag_s,
            });
            row.push(estimate.iter().step_by(ridge.decimation).map(|w| w / std::f64::consts::TAU).collect());
        }
        traces.push(row);
    }
    let summary = Summary {
        scenario: NAME,
        record: config.record.name.clone(),
        scale: config.record.scale,
        fundamental_frequency_hz: f_n,
        cells,
    };
    write_json(&out_dir.join("summary.json"), &summary)?;
    write_text(&out_dir.join("scenario.ron"), &scenario_to_ron(config)?)?;
    if figures {
        write_text(&out_dir.join("estimates.svg"), &figure(config, &summary, &ridge, &traces))?;
    }
    Ok(summary)
}

fn figure(
    config: &EstimatorSensitivityConfig,
    summary: &Summary,
    ridge: &Ridge,
    traces: &[Vec<Vec<f64>>],
) -> String {
    let time: Vec<f64> = (0..ridge.hz.len()).map(|i| i as f64 * ridge.dt_s).collect();
    let charts: Vec<Chart<'_>> = config
        .grid
        .iter()
        .zip(traces)
        .map(|(g, row)| {
            let mut series = vec![
                Series { label: "CWT ridge".into(), x: &time, y: &ridge.hz, dashed: true },
                Series {
                    label: "weighted CWT frequency".into(),
                    x: &time,
                    y: &ridge.weighted_hz,
                    dashed: true,
                },
            ];
            for ((_, label), y) in ESTIMATORS.iter().zip(row) {
                series.push(Series { label: (*label).into(), x: &time, y, dashed: false });
            }
            Chart {
                title: format!(
                    "{} × {}: {} Hz sampling, range {:.2} s ({} T_n)",
                    summary.record,
                    summary.scale,
                    g.sampling_rate_hz,
                    g.range_periods / summary.fundamental_frequency_hz,
                    g.range_periods
                ),
                x_label: "time (s)".into(),
                y_label: "frequency (Hz)".into(),
                series,
                x_range: None,
            }
        })
        .collect();
    render(&charts)
}

/// The printed table, one row per cell.
pub fn table(summary: &Summary) -> String {
    let mut out = format!(
        "{} × {}: uncontrolled, estimators observe the isolation drift; T_n = {:.3} s (f_n = {:.4} Hz, the nominal)\n",
        summary.record,
        summary.scale,
        1.0 / summary.fundamental_frequency_hz,
        summary.fundamental_frequency_hz
    );
    out.push_str(
        "(bias and |dev| against the CWT ridge over the record; w-bias, w-|dev| and lag against the energy-weighted scalogram frequency over the strong motion)\n",
    );
    out.push_str("rate_hz  range_s  estimator   active   bias_hz  |dev|_hz  w-bias_hz  w-|dev|_hz  lag_s\n");
    for c in &summary.cells {
        // Writing to a String cannot fail.
        let _ = writeln!(
            out,
            "{:>7}  {:>7.3}  {:<9}  {:>6.3}  {:>+8.4}  {:>8.4}  {:>+9.4}  {:>10.4}  {:>5.2}",
            c.sampling_rate_hz,
            c.sampling_range_s,
            c.estimator,
            c.active_share,
            c.mean_bias_hz,
            c.mean_abs_deviation_hz,
            c.weighted_mean_bias_hz,
            c.weighted_mean_abs_deviation_hz,
            c.lag_s
        );
    }
    out
}
