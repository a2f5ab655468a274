//! The shared runner of the building studies: validation, per-record loading and scaling,
//! the noncausal reference, every case with progress, metrics, frequency tracking against the
//! CWT ridge, and the outputs (`summary.json`, `timeseries.csv`, `scenario.ron`, figures),
//! written atomically as each record finishes. A study supplies only what is its own through
//! [`Study`]: its name, its scenario file, extra lines of description and extra figures.

use std::path::PathBuf;

use rild_rths::fixed_step::Pacing;
use rild_rths::interlock::Limit;

use crate::config::{ControllerSpec, RecordChoice, record_folder, scenario_to_ron};
use crate::experiment::{CaseOutcome, Experiment, Prepared};
use crate::figures::{self, FigureSet};
use crate::metrics::{MetricSpec, cwt_ridge, frequency_tracking, summarise};
use crate::outputs::{write_json, write_text};
use crate::reference::{ReferenceSpec, noncausal};
use crate::signals::{Signal, Signals};
use crate::staging::StagedDir;
use crate::summary::{FaultSteps, Summary, table};
use crate::{StudyError, timeseries};

/// What a study adds to the shared runner.
pub trait Study {
    /// Name in `summary.json`, on the command line and of the default scenario file.
    const NAME: &'static str;

    /// The experiment its scenario file describes.
    type Config: Experiment;

    /// The scenario file shipped with the toolkit.
    fn default_scenario() -> PathBuf {
        rild_structures::fixtures_dir().join("scenarios").join(format!("{}.ron", Self::NAME))
    }

    /// Lines printed once before the records (e.g. modal frequencies the settings refer to).
    fn describe(_config: &Self::Config, _prepared: &Prepared) -> Result<Vec<String>, StudyError> {
        Ok(Vec::new())
    }

    /// Figures beyond the shared set.
    fn extra_figures(_figures: &FigureSet<'_>) -> Result<(), StudyError> {
        Ok(())
    }
}

/// Receives the runner's progress and text; the command line draws bars and prints.
pub trait Observer {
    /// A case of `steps` samples starts.
    fn case_started(&self, _label: &str, _steps: usize) {}
    /// `done` samples of the current case have run.
    fn case_progress(&self, _done: usize) {}
    /// The current case ended.
    fn case_finished(&self) {}
    /// A block of text for the reader (record header and table, paced latencies).
    fn report(&self, _text: &str) {}
    /// A legal but suspicious input (also kept in `summary.json`).
    fn warn(&self, _text: &str) {}
}

/// An observer that ignores everything.
#[derive(Clone, Copy, Debug, Default)]
pub struct Quiet;

impl Observer for Quiet {}

/// Options of one invocation.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Output root; each record gets its own folder below it.
    pub out_dir: PathBuf,
    /// Whether to write figures.
    pub figures: bool,
    /// Run against the wall clock at the loop rate, waiting as this says, and report step
    /// latencies; `None` runs as fast as possible.
    pub paced: Option<Pacing>,
}

/// Everything one record produced.
#[derive(Debug)]
pub struct RecordResult {
    /// `summary.json` content.
    pub summary: Summary,
    /// Folder the outputs were written to.
    pub out_dir: PathBuf,
}

/// One case's kept signals (decimated for figures and CSV) under its name.
#[derive(Clone, Debug)]
pub struct CaseSignals {
    /// The controller.
    pub controller: ControllerSpec,
    /// Its signals every `csv_decimation` samples.
    pub signals: Signals,
    /// The offline estimate on the reference, every `csv_decimation` samples (adaptive laws).
    pub offline_rad_s: Option<Vec<f64>>,
}

/// Runs study `S` for every variant and record of `config`. Returns each record's summary;
/// outputs are written as each record finishes, so a later failure loses nothing already
/// computed.
pub fn run<S: Study>(
    config: &S::Config,
    options: &RunOptions,
    observer: &dyn Observer,
) -> Result<Vec<RecordResult>, StudyError> {
    config.validate()?;
    // Writable before anything is simulated: a folder that cannot be created fails here.
    drop(StagedDir::create(&options.out_dir.join("probe"))?);
    let p = config.prepare()?;
    let description = S::describe(config, &p)?;
    if !description.is_empty() {
        observer.report(&description.join("\n"));
    }
    let mut results = Vec::new();
    for (folder, variant) in config.variants() {
        let out_dir = if folder.is_empty() { options.out_dir.clone() } else { options.out_dir.join(folder) };
        let options = RunOptions { out_dir, ..options.clone() };
        for record in variant.records() {
            results.push(run_record::<S>(&variant, &p, record, &options, observer)?);
        }
    }
    Ok(results)
}

/// One record of one variant: reference, every case, metrics, outputs.
fn run_record<S: Study>(
    config: &S::Config,
    p: &Prepared,
    record: &RecordChoice,
    options: &RunOptions,
    observer: &dyn Observer,
) -> Result<RecordResult, StudyError> {
    let dt_s = config.dt_s();
    let spec = MetricSpec {
        link: p.link,
        floor: p.floor,
        dt_s,
        eta_k_n_per_m: config.loss_factor() * p.stiffness_n_per_m,
    };
    let keep = [p.floor, p.roof];
    let reference_spec = ReferenceSpec {
        structure: &p.structure,
        link: p.link,
        loss_factor: config.loss_factor(),
        keep_floors: &keep,
    };
    let (ag, scale, warnings) = load_scaled(config, record, &reference_spec)?;
    for w in &warnings {
        observer.warn(w);
    }
    check_budget(config, p, record, ag.len())?;
    let staged = StagedDir::create(&options.out_dir.join(record_folder(&record.name, scale)))?;
    let reference = noncausal(&reference_spec, &ag, dt_s)?;
    let mut rows = vec![summarise("noncausal", &reference, None, &spec, None)];
    let ridge = cwt_ridge(reference.get(Signal::Drift(p.link)), dt_s)?;
    let decimation = config.csv_decimation();
    let fault_windows = config.fault_windows()?;
    // One case: run, metrics at the full rate, offline estimate, then decimation. A stop
    // request ends every running case at its next step boundary (and any case not yet started
    // at its first); each keeps what it computed.
    let case = |controller: &ControllerSpec, observer: &dyn Observer| {
        let CaseOutcome { signals, stopped, latency, calibrated } =
            config.run_case(p, controller, &ag, options.paced, observer)?;
        let interrupted_at_s = stopped.filter(|t| t.limit == Limit::Interrupted).map(|t| t.time_s);
        let mut row =
            summarise(controller.name(), &signals, Some(&reference), &spec, stopped.map(|t| t.to_string()));
        row.calibrated = calibrated;
        row.stopped_at_s = interrupted_at_s;
        // Per case: the steps of each fault's window this case ran through.
        row.faults = fault_windows
            .iter()
            .map(|(label, window)| FaultSteps {
                fault: label.clone(),
                steps: window.overlap(signals.len() as u64),
            })
            .collect();
        if let Some(l) = latency {
            observer.report(&format!(
                "{} paced at {} Hz: {} steps, {} deadline misses, latency p50 {} ns, p99 {} ns, p99.9 {} ns, max {} ns",
                controller.name(),
                1.0 / dt_s,
                l.steps,
                l.deadline_misses,
                l.p50_ns,
                l.p99_ns,
                l.p999_ns,
                l.max_ns
            ));
        }
        row.latency = latency;
        let mut offline = None;
        if controller.is_adaptive() {
            let estimate = config.offline_estimate(
                p,
                controller,
                reference.get(Signal::Drift(p.link)),
                reference.get(Signal::DriftVelocity(p.link)),
            )?;
            row.frequency_tracking = Some(frequency_tracking(
                signals.get(Signal::FrequencyEstimate),
                &estimate,
                &ridge,
                config.nominal_frequency_hz(),
            ));
            offline = Some(estimate.into_iter().step_by(decimation).collect());
        }
        let kept = CaseSignals {
            controller: controller.clone(),
            signals: signals.decimated(decimation),
            offline_rad_s: offline,
        };
        Ok::<_, StudyError>((row, kept))
    };
    let controllers = config.controllers();
    let outcomes = if options.paced.is_some() {
        // Paced cases own the clock one after another.
        controllers
            .iter()
            .map(|c| {
                observer.case_started(&format!("{} · {}", record.name, c.name()), ag.len());
                let outcome = case(c, observer);
                observer.case_finished();
                outcome
            })
            .collect()
    } else {
        let label = format!("{} · {} cases", record.name, controllers.len());
        crate::parallel::map_with_progress(controllers, ag.len(), &label, observer, case)
    };
    let mut cases = Vec::with_capacity(controllers.len());
    for outcome in outcomes {
        let (row, kept) = outcome?;
        rows.push(row);
        cases.push(kept);
    }
    // The furthest any interrupted case got; each row has its own.
    let stopped_at_s = rows.iter().filter_map(|r| r.stopped_at_s).reduce(f64::max);
    let out_dir = staged.path();
    let summary = Summary {
        scenario: S::NAME.to_owned(),
        record: record.name.clone(),
        scale,
        dt_s,
        runs: rows,
        settings: config.settings_json(p),
        note: record.note.clone(),
        complete: stopped_at_s.is_none(),
        faults: fault_windows
            .iter()
            .map(|(label, w)| format!("{label}: steps {}..{}", w.first, w.end))
            .collect(),
        stopped_at_s,
        warnings,
    };
    write_json(&out_dir.join("summary.json"), &summary)?;
    // The effective scenario (file plus overrides), so `--scenario <dir>/scenario.ron`
    // reruns exactly this.
    write_text(&out_dir.join("scenario.ron"), &(scenario_to_ron(config)? + "\n"))?;
    let reference = reference.decimated(decimation);
    let ground: Vec<f64> = ag.iter().step_by(decimation).copied().collect();
    let timeseries = || {
        timeseries::write(
            &out_dir.join("timeseries.csv"),
            p,
            dt_s * decimation as f64,
            &ground,
            &reference,
            &cases,
        )
    };
    let set = FigureSet {
        out_dir,
        cfb_frequency_hz: config.cfb_frequency_hz(),
        prepared: p,
        record,
        dt_s: dt_s * decimation as f64,
        reference: &reference,
        cases: &cases,
        ridge: &ridge,
        decimation,
    };
    // The figures when asked for, and not when the operator asked to stop: what was
    // computed is kept, figures skipped. The table and the figures are independent files,
    // written side by side on the pool.
    let figures = options.figures && stopped_at_s.is_none();
    let (written, drawn) = rayon::join(timeseries, || {
        if !figures {
            return Ok(());
        }
        let (shared, own) = rayon::join(|| figures::shared(&set), || config.figures(&set));
        shared?;
        own?;
        S::extra_figures(&set)
    });
    written?;
    drawn?;
    if let Some(stopped_at_s) = stopped_at_s {
        let out_dir = staged.keep_incomplete()?;
        return Err(StudyError::Interrupted { record: record.name.clone(), stopped_at_s, out_dir });
    }
    observer.report(&header(config, p, record, scale, ag.len(), &summary)?);
    let out_dir = staged.commit()?;
    Ok(RecordResult { summary, out_dir })
}

/// Refuses a record whose runs would exceed the memory budget, before the reference and the
/// recorders are allocated. An upper estimate per loop sample: the recorder's columns (at most
/// 64 fixed channels plus displacement, velocity and acceleration of every DOF), the ground
/// motion and the reference's and every case's kept signals (at most 32 each, decimated).
fn check_budget<E: Experiment>(
    config: &E,
    p: &Prepared,
    record: &RecordChoice,
    samples: usize,
) -> Result<(), StudyError> {
    let dofs = p.structure.dof_count() as u128;
    let kept = 32 * (config.controllers().len() as u128 + 1) / config.csv_decimation().max(1) as u128;
    let per_sample = 8 * (64 + 3 * dofs + 1 + 32 + kept);
    rild_structures::budget::check((samples as u128).saturating_mul(per_sample), || {
        format!(
            "record {} at dt_s = {} s: {samples} loop samples × {} recorded values ({dofs} DOFs, {} controllers)",
            record.name,
            config.dt_s(),
            per_sample / 8,
            config.controllers().len()
        )
    })?;
    Ok(())
}

/// The record resampled to the loop step and scaled: by its `scale`, or by the scale that
/// makes the reference's peak interface drift `scale_to_reference_drift_m`.
fn load_scaled<E: Experiment>(
    config: &E,
    record: &RecordChoice,
    reference: &ReferenceSpec<'_>,
) -> Result<(Vec<f64>, f64, Vec<String>), StudyError> {
    let dt_s = config.dt_s();
    let scale = match record.scale_to_reference_drift_m {
        None => record.scale,
        Some(target) => {
            let unit = config.ground_motion(load_ground_motion(&record.name, 1.0, dt_s)?)?;
            let drift = noncausal(reference, &unit, dt_s)?;
            let peak = rild_dsp::peak(drift.get(Signal::Drift(reference.link))).unwrap_or(0.0);
            if !(peak > 0.0) {
                return Err(StudyError::parameter(
                    "records.scale_to_reference_drift_m",
                    target,
                    "the record produces no drift to scale",
                ));
            }
            target / peak
        }
    };
    let err = |source| StudyError::Record { record: record.name.clone(), source };
    let raw = rild_structures::GroundMotion::load(&record.name).map_err(err)?;
    let warnings = suspicious(&raw, scale, dt_s);
    Ok((config.ground_motion(load_ground_motion(&record.name, scale, dt_s)?)?, scale, warnings))
}

/// Peak ground acceleration above which a scaled record is flagged (m/s², about 5 g; the
/// largest recorded are near 30 m/s²).
pub const SUSPICIOUS_PGA_M_PER_S2: f64 = 50.0;

/// Legal but suspicious inputs: a very short record, a loop step coarser than the record's
/// (content between the two Nyquist frequencies is lost), an implausible peak acceleration.
pub fn suspicious(record: &rild_structures::GroundMotion, scale: f64, dt_s: f64) -> Vec<String> {
    let mut out = Vec::new();
    let n = record.acceleration_m_per_s2.len();
    if n < 16 {
        out.push(format!("record {} has only {n} samples", record.name));
    }
    if dt_s > record.dt_s * (1.0 + 1e-9) {
        out.push(format!(
            "loop step {dt_s} s is coarser than the record's {} s: content above {:.3} Hz is lost in the resampling",
            record.dt_s,
            0.5 / dt_s
        ));
    }
    let pga = scale.abs() * record.pga_m_per_s2();
    if pga > SUSPICIOUS_PGA_M_PER_S2 {
        out.push(format!(
            "record {} scaled by {scale} peaks at {pga:.1} m/s², above {SUSPICIOUS_PGA_M_PER_S2} m/s² (≈ 5 g)",
            record.name
        ));
    }
    out
}

/// Loads a record by name or path, scales it and resamples it to the loop step.
pub fn load_ground_motion(name: &str, scale: f64, dt_s: f64) -> Result<Vec<f64>, StudyError> {
    crate::error::positive("scale", scale)?;
    let err = |source| StudyError::Record { record: name.to_owned(), source };
    let record = rild_structures::GroundMotion::load(name).map_err(err)?;
    Ok(record.scaled(scale).resampled(dt_s).map_err(err)?.acceleration_m_per_s2)
}

fn header<E: Experiment>(
    config: &E,
    p: &Prepared,
    record: &RecordChoice,
    scale: f64,
    samples: usize,
    summary: &Summary,
) -> Result<String, StudyError> {
    let scaled_by = match record.scale_to_reference_drift_m {
        Some(d) => format!(" (scale found: noncausal peak isolation drift {d} m)"),
        None => String::new(),
    };
    let note = record.note.as_ref().map_or(String::new(), |n| format!("\nnote: {n}"));
    Ok(format!(
        "record {} × {}{scaled_by} ({} s at Δt = {} s), structure {}{}{note}\n{}",
        record.name,
        format_scale(scale),
        samples as f64 * config.dt_s(),
        config.dt_s(),
        p.structure.name(),
        config.header_details(p)?,
        table(summary)
    ))
}

/// A scale as given (0.5), or to four significant digits when it was found.
fn format_scale(scale: f64) -> String {
    let short = format!("{scale}");
    if short.len() <= 6 { short } else { format!("{scale:.4}") }
}
