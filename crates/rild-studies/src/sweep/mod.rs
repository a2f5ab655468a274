//! Parameter sweeps over the structural studies (`cargo xtask sweep SPEC.ron`, and from
//! Python/Dask through `rild.sweep`): a sweep file ([`spec`]) expands to runs, each one record
//! at one scale under one controller; [`run_sweep`] executes them in parallel on rayon's pool,
//! skips every run whose `runs/<id>/row.json` exists (so a stopped sweep resumes), and writes
//! one row per run to `results.csv` and `results.npy` ([`table`]).
//!
//! An `ida` sweep ([`ida`]) is planned wave by wave instead: each wave is the next run of every
//! unfinished curve, run in parallel, until every curve is done; rows on disk count as done, so
//! it resumes the same way. Beside the tables it writes `ida.json`, `fragility.json`,
//! `fragility.csv`, `ida-curves.svg` and `fragility.svg` ([`ida_out`]).
//!
//! A row holds the run's parameters, its wall time, the controller's `summary.json` metrics,
//! the roof's peak absolute acceleration and the noncausal reference's peaks (`ref_*`).

pub mod fragility;
pub mod ida;
pub mod ida_out;
pub mod spec;
pub mod table;

use std::path::{Path, PathBuf};
use std::time::Instant;

use serde_json::{Value, json};

pub use spec::{Grid, PlannedRun, RunSpec, SweepSpec};
pub use table::Row;

use rild_study_kit::outputs::{create_dir, write_json, write_text};
use rild_study_kit::registry::find;
use rild_study_kit::{
    Context, Invocation, Observer, Output, Quiet, RunOptions, StudyOutcome, map_with_progress,
};

use crate::{REGISTRY, StudyError};

/// Options of [`run_sweep`].
#[derive(Clone, Debug)]
pub struct SweepOptions {
    /// Output folder: `runs/<id>/`, `results.csv`, `results.npy`, `results.json`, `sweep.ron`.
    pub out_dir: PathBuf,
    /// Keep each run's `timeseries.csv` (a 10 000-run sweep of long records fills gigabytes).
    pub keep_timeseries: bool,
}

/// What a sweep did.
#[derive(Debug)]
pub struct SweepReport {
    /// Rows of every run that has one, in sweep order.
    pub rows: Vec<Row>,
    /// Runs skipped because their row existed.
    pub skipped: usize,
    /// Runs that failed, with their error text.
    pub failed: Vec<(PlannedRun, String)>,
    /// The table files written: `results.csv`, `results.npy`, `results.json`.
    pub tables: [PathBuf; 3],
    /// An IDA's own files ([`ida_out::write_outputs`]); empty for other sweeps.
    pub ida_files: Vec<PathBuf>,
}

/// Runs `spec`, resuming from what `options.out_dir` holds, the pending runs in parallel on
/// rayon's global pool (its size is the caller's choice) through
/// [`rild_study_kit::map_with_progress`]: `observer` sees one case `"runs"` whose steps are
/// the pending runs, and a `report` line for a resumed sweep and for each failed run.
pub fn run_sweep(
    spec: &SweepSpec,
    options: &SweepOptions,
    observer: &dyn Observer,
) -> Result<SweepReport, StudyError> {
    spec.check_size()?;
    Output::new(&options.out_dir).claim()?;
    let planned = spec.expand();
    let runs_dir = options.out_dir.join("runs");
    create_dir(&runs_dir)?;
    let spec_text = ron::ser::to_string_pretty(spec, ron::ser::PrettyConfig::new())
        .map_err(|e| StudyError::Scenario { path: "sweep".into(), message: e.to_string() })?;
    write_text(&options.out_dir.join("sweep.ron"), &(spec_text + "\n"))?;
    if spec.ida.is_some() {
        return run_ida(spec, options, &runs_dir, observer);
    }
    let pending: Vec<&PlannedRun> =
        planned.iter().filter(|p| read_row(&row_path(&runs_dir, p)).is_none()).collect();
    let skipped = planned.len() - pending.len();
    if skipped > 0 {
        observer.report(&format!("resuming: {skipped} of {} runs already have their row", planned.len()));
    }
    let outcomes = map_with_progress(&pending, 1, "runs", observer, |p, _| {
        run_planned(spec, p, &runs_dir, options.keep_timeseries)
    });
    let mut failed = Vec::new();
    for (p, outcome) in pending.iter().zip(outcomes) {
        if let Err(e) = outcome {
            let r = &p.run;
            observer.report(&format!(
                "run {} ({} × {} · {}) failed: {e}",
                p.index, r.record, r.scale, r.controller
            ));
            failed.push(((*p).clone(), e.to_string()));
        }
    }
    let mut rows = Vec::new();
    for p in &planned {
        if let Some(mut row) = read_row(&row_path(&runs_dir, p)) {
            row.insert(0, ("index".into(), json!(p.index)));
            rows.push(row);
        }
    }
    let tables = write_tables(&options.out_dir, &rows)?;
    Ok(SweepReport { rows, skipped, failed, tables, ida_files: Vec::new() })
}

fn write_tables(out_dir: &Path, rows: &[Row]) -> Result<[PathBuf; 3], StudyError> {
    let tables = [out_dir.join("results.csv"), out_dir.join("results.npy"), out_dir.join("results.json")];
    table::write_csv(&tables[0], rows)?;
    table::write_npy(&tables[1], &tables[2], rows)?;
    Ok(tables)
}

/// [`run_sweep`] of an IDA: waves until every curve is done or its next run failed (a failed
/// run is not retried in this call: its curve stops there).
fn run_ida(
    spec: &SweepSpec,
    options: &SweepOptions,
    runs_dir: &Path,
    observer: &dyn Observer,
) -> Result<SweepReport, StudyError> {
    let mut known: std::collections::HashMap<String, Row> = std::collections::HashMap::new();
    let lookup = |known: &mut std::collections::HashMap<String, Row>, id: &str| {
        if let Some(row) = known.get(id) {
            return Some(row.clone());
        }
        let row = read_row(&runs_dir.join(id).join("row.json"))?;
        known.insert(id.to_owned(), row.clone());
        Some(row)
    };
    let mut failed: Vec<(PlannedRun, String)> = Vec::new();
    let mut first = true;
    let mut skipped = 0;
    let curves = loop {
        let curves = ida::trace(spec, &mut |id| lookup(&mut known, id))?;
        if first {
            skipped = curves.iter().map(|c| c.done.len()).sum();
            if skipped > 0 {
                observer.report(&format!("resuming: {skipped} runs of the IDA already have their row"));
            }
            first = false;
        }
        let wave: Vec<PlannedRun> = curves
            .iter()
            .filter_map(|c| c.next.clone())
            .filter(|p| !failed.iter().any(|(f, _)| f.id == p.id))
            .collect();
        if wave.is_empty() {
            break curves;
        }
        let outcomes = map_with_progress(&wave, 1, "runs", observer, |p, _| {
            run_planned(spec, p, runs_dir, options.keep_timeseries)
        });
        for (p, outcome) in wave.into_iter().zip(outcomes) {
            // A row is read back from its row.json in the next trace (not taken from memory), so
            // a resumed sweep sees the same numbers: JSON floats read back may differ in the last ulp.
            match outcome {
                Ok(_) => {}
                Err(e) => {
                    let r = &p.run;
                    observer.report(&format!(
                        "run {} ({} × {} · {}) failed: {e}; its curve stops there",
                        p.index, r.record, r.scale, r.controller
                    ));
                    failed.push((p, e.to_string()));
                }
            }
        }
    };
    let mut rows = Vec::new();
    for (p, row) in curves.iter().flat_map(|c| &c.done) {
        let mut row = row.clone();
        row.insert(0, ("index".into(), json!(p.index)));
        rows.push(row);
    }
    let tables = write_tables(&options.out_dir, &rows)?;
    let ida_files = ida_out::write_outputs(spec, &curves, &options.out_dir)?;
    Ok(SweepReport { rows, skipped, failed, tables, ida_files })
}

fn row_path(runs_dir: &Path, p: &PlannedRun) -> PathBuf {
    runs_dir.join(&p.id).join("row.json")
}

/// A finished run's row, or `None` when it has none (or an unreadable one: run it again).
fn read_row(path: &Path) -> Option<Row> {
    let text = rild_structures::input::read_text(path).ok()?;
    let Value::Array(cells) = serde_json::from_str(&text).ok()? else { return None };
    cells
        .into_iter()
        .map(|c| match c {
            Value::Array(mut pair) if pair.len() == 2 => {
                let value = pair.pop()?;
                Some((pair.pop()?.as_str()?.to_owned(), value))
            }
            _ => None,
        })
        .collect()
}

/// Runs one planned run into `runs_dir/<id>/` and writes its `row.json` last.
fn run_planned(
    spec: &SweepSpec,
    p: &PlannedRun,
    runs_dir: &Path,
    keep_timeseries: bool,
) -> Result<Row, StudyError> {
    let dir = runs_dir.join(&p.id);
    let (row, outputs) = run_one(spec, &p.run, &dir)?;
    if !keep_timeseries {
        for out in outputs {
            let _ = std::fs::remove_file(out.join("timeseries.csv"));
        }
    }
    let cells: Vec<Value> = row.iter().map(|(n, v)| json!([n, v])).collect();
    write_json(&dir.join("row.json"), &cells)?;
    Ok(row)
}

/// Runs `run` of `spec` with its outputs under `dir` (no figures) and returns its row and
/// the record folders written. This is what each Dask task does through `rild.run`.
pub fn run_one(spec: &SweepSpec, run: &RunSpec, dir: &Path) -> Result<(Row, Vec<PathBuf>), StudyError> {
    let entry = find(REGISTRY, &spec.study)?;
    let invocation = Invocation { scenario: spec.scenario.clone(), edits: spec.edits(run)? };
    let output = Output::new(dir);
    let options = RunOptions { figures: false, paced: None };
    let start = Instant::now();
    let outcome =
        entry.run(&invocation, &Context { observer: &Quiet, output: &output, options: &options })?;
    let seconds = start.elapsed().as_secs_f64();
    let row = row_of(spec, run, &outcome, seconds)?;
    Ok((row, outcome.folders))
}

/// The row of a finished run (see the module docs for its columns).
pub fn row_of(
    spec: &SweepSpec,
    run: &RunSpec,
    outcome: &StudyOutcome,
    seconds: f64,
) -> Result<Row, StudyError> {
    let cells = outcome.sweep_row.as_ref().ok_or_else(|| StudyError::Scenario {
        path: "sweep".into(),
        message: format!(
            "run {} × {} · {}: study {} returned no row",
            run.record, run.scale, run.controller, spec.study
        ),
    })?;
    let mut row: Row = vec![
        ("id".into(), json!(spec.run_id(run))),
        ("study".into(), json!(spec.study)),
        ("record".into(), json!(run.record)),
    ];
    row.extend(cells.parameters.iter().cloned());
    row.push(("set".into(), json!(spec.set.iter().chain(&run.set).cloned().collect::<Vec<_>>().join("; "))));
    row.push(("seconds".into(), json!(seconds)));
    row.extend(cells.metrics.iter().cloned());
    Ok(row)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_with_a_row_is_skipped_and_a_failed_run_leaves_none() {
        let dir = std::env::temp_dir().join(format!("rild-sweep-resume-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let spec = SweepSpec::parse(
            r#"(study: "base-isolated", runs: [
                (record: "kobe-jma-ns", scale: 0.3, controller: "cfb"),
                (record: "no-such-record", scale: 1.0, controller: "cfb"),
                (record: "no-such-record", scale: 2.0, controller: "cfb"),
            ])"#,
            Path::new("resume.ron"),
        )
        .unwrap();
        let planned = spec.expand();
        // Run 0 "done" with a row no study would write: resuming must keep it, not rerun it.
        // Run 2 has an unreadable row (a crash mid-write by another tool): it runs again.
        // As a killed earlier sweep leaves them: every folder claimed (the marker) by rild.
        let claim = |d: &Path| rild_study_kit::staging::claim_folder(d).unwrap();
        claim(&dir);
        let done = dir.join("runs").join(&planned[0].id);
        claim(&done);
        std::fs::write(done.join("row.json"), r#"[["id", "kept"], ["peak_drift_m", 123.0]]"#).unwrap();
        let torn = dir.join("runs").join(&planned[2].id);
        claim(&torn);
        std::fs::write(torn.join("row.json"), "[[\"id\", ").unwrap();
        let options = SweepOptions { out_dir: dir.clone(), keep_timeseries: false };
        let report = run_sweep(&spec, &options, &Quiet).unwrap();
        assert_eq!(report.skipped, 1);
        assert_eq!(report.rows.len(), 1);
        assert_eq!(report.rows[0][1], ("id".to_owned(), json!("kept")));
        let failed: Vec<usize> = report.failed.iter().map(|(p, _)| p.index).collect();
        assert_eq!(failed, [1, 2]);
        assert!(report.failed[0].1.contains("no-such-record"), "{}", report.failed[0].1);
        let csv = std::fs::read_to_string(dir.join("results.csv")).unwrap();
        assert_eq!(csv, "index,id,peak_drift_m\n0,kept,123\n");
        // A sweep's folder that rild did not write is refused before any run.
        let foreign = dir.join("foreign");
        std::fs::create_dir_all(foreign.join("runs")).unwrap();
        let options = SweepOptions { out_dir: foreign.clone(), keep_timeseries: false };
        let err = run_sweep(&spec, &options, &Quiet).unwrap_err().to_string();
        assert!(err.contains("did not write"), "{err}");
        assert_eq!(std::fs::read_dir(&foreign).unwrap().count(), 1);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
