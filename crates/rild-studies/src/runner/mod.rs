//! The shared runner of the building studies: per-record loading and scaling, the noncausal
//! reference, every case with progress, metrics, frequency tracking against the CWT ridge, and
//! the outputs (`summary.json`, `timeseries.csv`, `scenario.ron`, figures), each record's
//! folder staged and committed as the record finishes. A building study's [`Study::run`] is
//! [`run`] with its name and the lines it prints first; its [`Study::edit`] is [`edit`].
//!
//! [`Study::run`]: rild_study_kit::Study::run
//! [`Study::edit`]: rild_study_kit::Study::edit

use std::path::PathBuf;

use rild_rths::interlock::Limit;
use rild_study_kit::records::{record_folder, suspicious};
use rild_study_kit::study::pretty_json;
use rild_study_kit::{Context, Edits, Observer, Outcome, RecordChoice, SweepRow};
use serde_json::json;

use crate::StudyError;
use crate::case::{CaseOutcome, CaseSignals, Prepared};
use crate::config::{CompensatorChoice, ControllerSpec};
use crate::experiment::Experiment;
use crate::metrics::{MetricSpec, cwt_ridge, frequency_tracking, summarise};
use crate::reference::{ReferenceSpec, causal_filter, noncausal};
use crate::signals::{Signal, Signals};
use crate::summary::{FaultSteps, RunSummary, Summary};

mod outputs;
mod row;
use outputs::{header, write_record};
use row::metric_cells;

/// Lines a study prints once before its records (e.g. modal frequencies its settings refer to).
pub type Describe<E> = fn(&E, &Prepared) -> Result<Vec<String>, StudyError>;

/// A study that prints nothing before its records.
pub fn no_description<E>(_config: &E, _prepared: &Prepared) -> Result<Vec<String>, StudyError> {
    Ok(Vec::new())
}

/// Everything one record produced.
#[derive(Debug)]
pub struct RecordResult {
    /// `summary.json` content.
    pub summary: Summary,
    /// Folder the outputs were written to.
    pub out_dir: PathBuf,
}

/// `spawned` on the pool beside `here` on this thread (which may hold what is not `Sync`, a
/// case's observer), both done on return; one after the other where `sequential`: nothing may
/// run beside a paced case, whose latencies it would disturb.
fn beside<A: Send, B>(sequential: bool, spawned: impl Fn() -> A + Sync, here: impl FnOnce() -> B) -> (A, B) {
    if sequential {
        return (spawned(), here());
    }
    let mut a = None;
    let b = rayon::in_place_scope(|scope| {
        scope.spawn(|_| a = Some(spawned()));
        here()
    });
    // The scope has waited for the spawned task, so `a` is there (calling `spawned` again is
    // the fallback only the types require).
    (a.unwrap_or_else(spawned), b)
}

/// What a building study's run produced.
#[derive(Debug)]
pub struct BuildingOutcome {
    /// Each record's summary and output folder, variant by variant.
    pub results: Vec<RecordResult>,
    /// The effective loss factor.
    pub loss_factor: f64,
    /// Label of the roof DOF, whose floor peaks a sweep row reports.
    pub roof_floor: String,
    /// Index of the isolation story's link (the one a row's `…_excl_isolation` cells leave out).
    pub isolation_link: usize,
}

impl Outcome for BuildingOutcome {
    fn json(&self) -> Result<String, StudyError> {
        let all: Vec<&Summary> = self.results.iter().map(|r| &r.summary).collect();
        pretty_json(&all)
    }

    fn folders(&self) -> Vec<PathBuf> {
        self.results.iter().map(|r| r.out_dir.clone()).collect()
    }

    /// The first record's first controller: a sweep's run is one record under one controller.
    fn sweep_row(&self) -> Option<SweepRow> {
        let summary = &self.results.first()?.summary;
        let reference = summary.runs.first()?;
        let case = summary.runs.get(1)?;
        let mut metrics = Vec::new();
        metric_cells(&mut metrics, "", case, &self.roof_floor, self.isolation_link);
        let mut reference_cells = Vec::new();
        metric_cells(&mut reference_cells, "ref_", reference, &self.roof_floor, self.isolation_link);
        let keep = [
            "ref_peak_drift_m",
            "ref_peak_abs_accel_m_per_s2",
            "ref_roof_peak_abs_accel_m_per_s2",
            "ref_peak_force_n",
        ];
        metrics.extend(reference_cells.into_iter().filter(|(n, _)| keep.contains(&n.as_str())));
        Some(SweepRow {
            parameters: vec![
                ("scale".into(), json!(summary.scale)),
                ("loss_factor".into(), json!(self.loss_factor)),
                ("controller".into(), json!(case.controller)),
            ],
            metrics,
        })
    }
}

/// The shorthand edits of a building study, in order: records, controllers (by name, the
/// scenario's own or the built-in ones), `η`, step, compensator.
pub fn edit<E: Experiment>(config: &mut E, edits: &Edits) -> Result<(), StudyError> {
    let shared = config.shared_mut();
    if let Some(records) = &edits.records {
        shared.records.clone_from(records);
    }
    if let Some(names) = &edits.controllers {
        let configured = shared.controllers.clone();
        *shared.controllers =
            names.iter().map(|c| ControllerSpec::parse(c, &configured)).collect::<Result<_, _>>()?;
    }
    if let Some(dt) = edits.dt_s {
        *shared.dt_s = dt;
    }
    if let Some(eta) = edits.loss_factor {
        config.set_loss_factor(eta);
    }
    if let Some((name, delay_ms)) = &edits.compensator {
        config.set_compensator(CompensatorChoice::from_flag(name, *delay_ms)?)?;
    }
    Ok(())
}

/// Runs study `name` for every variant and record of `config` (validated). Returns each
/// record's summary; each record's folder is committed as it finishes, so a later failure loses
/// nothing already computed.
pub fn run<E: Experiment>(
    name: &str,
    config: &E,
    ctx: &Context<'_>,
    describe: Describe<E>,
) -> Result<BuildingOutcome, StudyError> {
    // Writable before anything is simulated: a folder that cannot be created fails here.
    ctx.output.check_writable()?;
    for (_, variant) in config.variants() {
        rild_study_kit::records::check_unique_folders(variant.shared().records, "records")?;
    }
    let p = config.prepare()?;
    let description = describe(config, &p)?;
    if !description.is_empty() {
        ctx.observer.report(&description.join("\n"));
    }
    let mut results = Vec::new();
    for (folder, variant) in config.variants() {
        let output = if folder.is_empty() { ctx.output.clone() } else { ctx.output.child(folder) };
        let ctx = Context { output: &output, ..*ctx };
        for record in variant.shared().records {
            results.push(run_record(name, &variant, &p, record, &ctx)?);
        }
    }
    let roof_floor = p.structure.dof_labels().get(p.roof).cloned().unwrap_or_default();
    Ok(BuildingOutcome {
        results,
        loss_factor: config.shared().loss_factor,
        roof_floor,
        isolation_link: p.link,
    })
}

/// A record loaded for a variant: the ground motion at the loop step, the scale it was found
/// or given at, the warnings it raised, and the noncausal reference with its CWT ridge.
struct LoadedRecord<'a> {
    record: &'a RecordChoice,
    ground: Vec<f64>,
    scale: f64,
    warnings: Vec<String>,
    reference: Signals,
    ridge: crate::metrics::Ridge,
}

/// What the cases of a record read: the record, its ground motion at the loop step and the
/// noncausal reference.
struct CaseInputs<'a> {
    record: &'a RecordChoice,
    ground: &'a [f64],
    reference: &'a Signals,
}

/// An adaptive case's frequency estimate (rad/s, loop rate) and the offline estimate on the
/// reference drift, kept until the CWT ridge they are graded against is ready.
type PendingTracking = (Vec<f64>, Vec<f64>);

/// What every case of a record produced: one summary row each (the reference's first, put there
/// by [`run_record`]), the kept signals, and per case its pending frequency tracking.
struct RecordRuns {
    rows: Vec<RunSummary>,
    cases: Vec<CaseSignals>,
    tracking: Vec<Option<PendingTracking>>,
}

impl RecordRuns {
    /// Grades each adaptive case's estimates against `ridge` into its row.
    fn track(&mut self, ridge: &crate::metrics::Ridge, nominal_frequency_hz: f64) {
        for (row, pending) in self.rows.iter_mut().skip(1).zip(self.tracking.drain(..)) {
            if let Some((estimate, offline)) = pending {
                row.frequency_tracking =
                    Some(frequency_tracking(&estimate, &offline, ridge, nominal_frequency_hz));
            }
        }
    }
}

/// One record of one variant: reference, every case, metrics, then the outputs.
fn run_record<E: Experiment>(
    name: &str,
    config: &E,
    p: &Prepared,
    record: &RecordChoice,
    ctx: &Context<'_>,
) -> Result<RecordResult, StudyError> {
    let shared = config.shared();
    let keep = [p.floor, p.roof];
    let reference_spec = ReferenceSpec {
        structure: &p.structure,
        link: p.link,
        loss_factor: shared.loss_factor,
        keep_floors: &keep,
    };
    let (ground, unit, scale, warnings) = load_scaled(config, record, &reference_spec)?;
    for w in &warnings {
        ctx.observer.warn(w);
    }
    check_budget(config, p, record, ground.len())?;
    let staged = ctx.output.stage(record_folder(&record.name, scale))?;
    let engineering = crate::reference::EngineeringSpec {
        damping_ratio: config.spectrum_damping_ratio(),
        history_every: shared.csv_decimation,
    };
    // The two references are independent solves (the first run of a record solves both): on
    // two threads.
    let (reference, cfb) = rayon::join(
        || noncausal(&reference_spec, &unit, scale, shared.dt_s, Some(engineering)),
        || causal_filter(&reference_spec, shared.cfb_frequency_hz, &unit, scale, shared.dt_s),
    );
    let (reference, cfb) = (reference?, cfb?);
    drop(unit);
    let fault_windows = config.fault_windows()?;
    // What reads the references alone (the CWT of the reference drift, which only the adaptive
    // cases' tracking reads, graded once both are done; the references' own rows) runs beside
    // the cases, but not beside paced cases, whose latencies it would disturb.
    let inputs = CaseInputs { record, ground: &ground, reference: &reference };
    let spec = metric_spec(config, p);
    let references_read = || {
        let ridge = cwt_ridge(reference.get(Signal::Drift(p.link)), shared.dt_s, Some(&ground));
        let noncausal_row = summarise("noncausal", &reference, None, &spec, None);
        let cfb_ideal = summarise("cfb-ideal-force", &cfb, Some(&reference), &spec, None);
        (ridge, noncausal_row, cfb_ideal)
    };
    let ((ridge, noncausal_row, cfb_ideal), runs) =
        beside(ctx.options.paced.is_some(), references_read, || {
            run_cases(config, p, &inputs, &fault_windows, ctx)
        });
    let (ridge, mut runs) = (ridge?, runs?);
    runs.rows.insert(0, noncausal_row);
    runs.track(&ridge, shared.nominal_frequency_hz);
    let loaded = LoadedRecord { record, ground, scale, warnings, reference, ridge };
    let summary = Summary {
        cfb_with_ideal_force: Some(cfb_ideal),
        ..summary_of(name, config, p, &loaded, &fault_windows, runs.rows)
    };
    write_record(config, p, &loaded, &summary, &runs.cases, staged.path(), ctx.options.figures)?;
    if let Some(stopped_at_s) = summary.stopped_at_s {
        let out_dir = staged.keep_incomplete()?;
        return Err(StudyError::Interrupted { record: record.name.clone(), stopped_at_s, out_dir });
    }
    ctx.observer.report(&header(config, p, record, scale, loaded.ground.len(), &summary)?);
    let out_dir = staged.commit()?;
    Ok(RecordResult { summary, out_dir })
}

/// What the metrics of every row read: the interface link, the floor above it, the step, ηk.
fn metric_spec<E: Experiment>(config: &E, p: &Prepared) -> MetricSpec {
    let shared = config.shared();
    MetricSpec {
        link: p.link,
        floor: p.floor,
        dt_s: shared.dt_s,
        eta_k_n_per_m: shared.loss_factor * p.stiffness_n_per_m,
    }
}

/// Runs every controller of the record: in parallel on the pool unless paced (paced cases own
/// the clock one after another). A stop request ends every running case at its next step
/// boundary (and any case not yet started at its first); each keeps what it computed.
fn run_cases<E: Experiment>(
    config: &E,
    p: &Prepared,
    loaded: &CaseInputs<'_>,
    fault_windows: &[(String, rild_rths::fault::StepWindow)],
    ctx: &Context<'_>,
) -> Result<RecordRuns, StudyError> {
    let shared = config.shared();
    let spec = metric_spec(config, p);
    let case = |controller: &ControllerSpec, observer: &dyn Observer| {
        run_case(config, p, loaded, &spec, fault_windows, controller, ctx.options.paced, observer)
    };
    let (controllers, samples, name) = (shared.controllers, loaded.ground.len(), &loaded.record.name);
    let outcomes: Vec<Result<_, StudyError>> = if ctx.options.paced.is_some() {
        controllers
            .iter()
            .map(|c| {
                ctx.observer.case_started(&format!("{name} · {}", c.name()), samples);
                let outcome = case(c, ctx.observer);
                ctx.observer.case_finished();
                outcome
            })
            .collect()
    } else {
        let label = format!("{name} · {} cases", controllers.len());
        rild_study_kit::map_with_progress(controllers, samples, &label, ctx.observer, case)
    };
    // The reference's row goes first, by the caller.
    let mut rows = Vec::with_capacity(controllers.len() + 1);
    let mut cases = Vec::with_capacity(controllers.len());
    let mut tracking = Vec::with_capacity(controllers.len());
    for outcome in outcomes {
        let (row, kept, pending) = outcome?;
        rows.push(row);
        cases.push(kept);
        tracking.push(pending);
    }
    Ok(RecordRuns { rows, cases, tracking })
}

/// One case: run (an adaptive law's offline estimate beside it), metrics at the full rate, then
/// decimation; an adaptive case's frequency tracking is left pending (the CWT ridge is computed
/// beside the cases).
#[allow(clippy::too_many_arguments, reason = "one case's inputs, each from a different owner")]
fn run_case<E: Experiment>(
    config: &E,
    p: &Prepared,
    loaded: &CaseInputs<'_>,
    spec: &MetricSpec,
    fault_windows: &[(String, rild_rths::fault::StepWindow)],
    controller: &ControllerSpec,
    paced: Option<rild_rths::fixed_step::Pacing>,
    observer: &dyn Observer,
) -> Result<(RunSummary, CaseSignals, Option<PendingTracking>), StudyError> {
    let shared = config.shared();
    let decimation = shared.csv_decimation;
    let reference = loaded.reference;
    // An adaptive law's offline estimate reads only the reference, so it runs beside the case.
    let offline_estimate = || {
        controller
            .is_adaptive()
            .then(|| {
                config.offline_estimate(
                    p,
                    controller,
                    reference.get(Signal::Drift(p.link)),
                    reference.get(Signal::DriftVelocity(p.link)),
                )
            })
            .transpose()
    };
    let run = || config.run_case(p, controller, loaded.ground, paced, observer);
    let (estimate, outcome) = beside(paced.is_some(), offline_estimate, run);
    let CaseOutcome { signals, stopped, latency, calibrated } = outcome?;
    let estimate = estimate?;
    let mut row =
        summarise(controller.name(), &signals, Some(reference), spec, stopped.map(|t| t.to_string()));
    row.calibrated = calibrated;
    row.stopped_at_s = stopped.filter(|t| t.limit == Limit::Interrupted).map(|t| t.time_s);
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
            1.0 / shared.dt_s,
            l.steps,
            l.deadline_misses,
            l.p50_ns,
            l.p99_ns,
            l.p999_ns,
            l.max_ns
        ));
    }
    row.latency = latency;
    let (mut offline, mut pending) = (None, None);
    if let Some(estimate) = estimate {
        offline = Some(estimate.iter().step_by(decimation).copied().collect());
        pending = Some((signals.get(Signal::FrequencyEstimate).to_vec(), estimate));
    }
    let kept = CaseSignals {
        controller: controller.clone(),
        signals: signals.decimated(decimation),
        offline_rad_s: offline,
    };
    Ok((row, kept, pending))
}

/// The record's `summary.json`.
fn summary_of<E: Experiment>(
    name: &str,
    config: &E,
    p: &Prepared,
    loaded: &LoadedRecord<'_>,
    fault_windows: &[(String, rild_rths::fault::StepWindow)],
    rows: Vec<RunSummary>,
) -> Summary {
    // The furthest any interrupted case got; each row has its own.
    let stopped_at_s = rows.iter().filter_map(|r| r.stopped_at_s).reduce(f64::max);
    Summary {
        scenario: name.to_owned(),
        record: loaded.record.name.clone(),
        scale: loaded.scale,
        dt_s: config.shared().dt_s,
        runs: rows,
        settings: config.settings_json(p),
        note: loaded.record.note.clone(),
        complete: stopped_at_s.is_none(),
        faults: fault_windows
            .iter()
            .map(|(label, w)| format!("{label}: steps {}..{}", w.first, w.end))
            .collect(),
        stopped_at_s,
        scalogram_bands_hz: crate::metrics::scalogram_bands_hz(&loaded.ridge.scalogram, 2),
        warnings: loaded.warnings.clone(),
        cfb_with_ideal_force: None,
    }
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
    let kept =
        32 * (config.shared().controllers.len() as u128 + 1) / config.shared().csv_decimation.max(1) as u128;
    let per_sample = 8 * (64 + 3 * dofs + 1 + 32 + kept);
    rild_structures::budget::check((samples as u128).saturating_mul(per_sample), || {
        format!(
            "record {} at dt_s = {} s: {samples} loop samples × {} recorded values ({dofs} DOFs, {} controllers)",
            record.name,
            config.shared().dt_s,
            per_sample / 8,
            config.shared().controllers.len()
        )
    })?;
    Ok(())
}

/// What [`load_scaled`] gives: the record at the loop step and scale, at unit scale, the
/// scale, and the warnings.
type ScaledRecord = (Vec<f64>, Vec<f64>, f64, Vec<String>);

/// The record resampled to the loop step and scaled: by its `scale`, or by the scale that
/// makes the reference's peak interface drift `scale_to_reference_drift_m` or its peak
/// interface force `scale_to_reference_force_n` (the reference is linear: target / peak at
/// scale 1, exact); with it the record at unit scale, which the references are solved for.
fn load_scaled<E: Experiment>(
    config: &E,
    record: &RecordChoice,
    reference: &ReferenceSpec<'_>,
) -> Result<ScaledRecord, StudyError> {
    let dt_s = config.shared().dt_s;
    let err = |source| StudyError::Record { record: record.name.clone(), source };
    // Read once, for the unit-scale record, the scaled one and the warnings.
    let raw = rild_structures::GroundMotion::load(&record.name).map_err(err)?;
    let at = |scale| rild_study_kit::records::ground_motion_of(raw.clone(), &record.name, scale, dt_s);
    let unit = config.ground_motion(at(1.0)?)?;
    let target = match (record.scale_to_reference_drift_m, record.scale_to_reference_force_n) {
        (Some(d), _) => Some(("records.scale_to_reference_drift_m", d, Signal::Drift(reference.link))),
        (None, Some(f)) => Some(("records.scale_to_reference_force_n", f, Signal::DeviceForce)),
        (None, None) => None,
    };
    let scale = match target {
        None => record.scale,
        Some((field, target, signal)) => {
            let response = noncausal(reference, &unit, 1.0, dt_s, None)?;
            let peak = rild_dsp::peak(response.get(signal)).unwrap_or(0.0);
            if !(peak > 0.0) {
                return Err(StudyError::parameter(field, target, "the record produces no response to scale"));
            }
            target / peak
        }
    };
    let warnings = suspicious(&raw, scale, dt_s);
    Ok((config.ground_motion(at(scale)?)?, unit, scale, warnings))
}
