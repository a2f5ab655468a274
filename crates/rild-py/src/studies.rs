//! The studies and sweeps for Python: `run_study` is `rild.run`, `study_list` is
//! `rild.studies()`, the `sweep_*` functions are what `rild.sweep` (and each Dask task) calls;
//! all go through `rild_studies::REGISTRY`, the table `cargo xtask run` and `cargo xtask sweep`
//! use.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use rild_studies::REGISTRY;
use rild_studies::sweep::{self, RunSpec, SweepSpec};
use rild_study_kit::overrides::Override;
use rild_study_kit::registry::find;
use rild_study_kit::{Context, Edits, Invocation, Output, Quiet, RunOptions};

use crate::{err, err_chain};

fn study_err(e: &rild_studies::StudyError) -> PyErr {
    err_chain(e)
}

/// A fresh folder under the system's temporary folder, removed when dropped.
struct Scratch(PathBuf);

impl Scratch {
    fn new() -> PyResult<Self> {
        static COUNTER: AtomicU64 = AtomicU64::new(0);
        let nanos =
            std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_nanos());
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let dir = std::env::temp_dir().join(format!("rild-py-{}-{nanos}-{n}", std::process::id()));
        rild_study_kit::staging::claim_folder(&dir).map_err(|e| study_err(&e))?;
        Ok(Self(dir))
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The columns of a `timeseries.csv` (empty cells are NaN).
fn read_columns(path: &Path) -> PyResult<Vec<(String, Vec<f64>)>> {
    let named = |e: csv::Error| err(format!("{}: {e}", path.display()));
    let mut reader = csv::Reader::from_path(path).map_err(named)?;
    let mut columns: Vec<(String, Vec<f64>)> =
        reader.headers().map_err(named)?.iter().map(|h| (h.to_owned(), Vec::new())).collect();
    for (line, record) in reader.records().enumerate() {
        let record = record.map_err(named)?;
        for ((name, column), field) in columns.iter_mut().zip(record.iter()) {
            let value = if field.is_empty() {
                f64::NAN
            } else {
                field.parse().map_err(|_| {
                    err(format!(
                        "{} line {}: column {name}: {field:?} is not a number",
                        path.display(),
                        line + 2
                    ))
                })?
            };
            column.push(value);
        }
    }
    Ok(columns)
}

/// One output folder's result: its `summary.json` text, the time-series columns of its
/// `timeseries.csv` (if asked for and written) and the folder (`None` when the outputs went to a
/// scratch folder, since removed).
type RecordOut = (String, Option<Vec<(String, Py<PyArray1<f64>>)>>, Option<String>);

/// Runs study `study` (any of `rild.studies()`) with the given edits. `overrides` are
/// `path=value` strings (JSON values).
#[pyfunction]
#[pyo3(signature = (study, scenario=None, records=None, controllers=None, loss_factor=None, overrides=Vec::new(), out_dir=None, figures=false, timeseries=true))]
fn run_study(
    py: Python<'_>,
    study: &str,
    scenario: Option<PathBuf>,
    records: Option<Vec<(String, f64)>>,
    controllers: Option<Vec<String>>,
    loss_factor: Option<f64>,
    overrides: Vec<String>,
    out_dir: Option<PathBuf>,
    figures: bool,
    timeseries: bool,
) -> PyResult<Vec<RecordOut>> {
    let overrides = overrides
        .iter()
        .map(|s| Override::parse(s))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| study_err(&e))?;
    let edits = Edits {
        records: records.map(|r| r.iter().map(|(name, scale)| Edits::record(name, *scale)).collect()),
        controllers,
        loss_factor,
        overrides,
        ..Edits::default()
    };
    let entry = find(REGISTRY, study).map_err(|e| study_err(&e))?;
    let scratch = if out_dir.is_none() { Some(Scratch::new()?) } else { None };
    let root = out_dir.clone().unwrap_or_else(|| scratch.as_ref().map(|s| s.0.clone()).unwrap_or_default());
    let output = Output::new(root);
    let options = RunOptions { figures, paced: None };
    let invocation = Invocation { scenario, edits };
    let outcome = py
        .detach(|| entry.run(&invocation, &Context { observer: &Quiet, output: &output, options: &options }))
        .map_err(|e| study_err(&e))?;
    let mut out = Vec::new();
    for folder in &outcome.folders {
        let path = folder.join("summary.json");
        let summary = std::fs::read_to_string(&path).map_err(|e| err(format!("{}: {e}", path.display())))?;
        let table = folder.join("timeseries.csv");
        let series = if timeseries && table.is_file() {
            let columns = py.detach(|| read_columns(&table))?;
            Some(columns.into_iter().map(|(n, c)| (n, c.into_pyarray(py).unbind())).collect())
        } else {
            None
        };
        let kept = out_dir.as_ref().map(|_| folder.display().to_string());
        out.push((summary, series, kept));
    }
    Ok(out)
}

fn parse_spec(text: &str) -> PyResult<SweepSpec> {
    SweepSpec::parse(text, Path::new("<sweep>")).map_err(|e| study_err(&e))
}

/// A sweep file read as `cargo xtask sweep` reads it (a relative `scenario` resolved against
/// the file's folder), as RON text for the other sweep functions.
#[pyfunction]
fn sweep_read(path: PathBuf) -> PyResult<String> {
    SweepSpec::read(&path).and_then(|s| s.to_text()).map_err(|e| study_err(&e))
}

/// The runs of a sweep (RON text): `(index, id, run as JSON)` each.
#[pyfunction]
fn sweep_expand(spec: &str) -> PyResult<Vec<(usize, String, String)>> {
    let spec = parse_spec(spec)?;
    spec.expand()
        .into_iter()
        .map(|p| Ok((p.index, p.id, serde_json::to_string(&p.run).map_err(err)?)))
        .collect()
}

/// Runs one run of a sweep into `out_dir` (no figures, no time series kept): its row as
/// `[(column, value)]` with JSON values, the same row `cargo xtask sweep` writes.
#[pyfunction]
fn sweep_run(py: Python<'_>, spec: &str, run: &str, out_dir: PathBuf) -> PyResult<String> {
    let spec = parse_spec(spec)?;
    let run: RunSpec = serde_json::from_str(run).map_err(|e| err(format!("run: {e}")))?;
    let (row, outputs) = py.detach(|| sweep::run_one(&spec, &run, &out_dir)).map_err(|e| study_err(&e))?;
    for o in outputs {
        let _ = std::fs::remove_file(o.join("timeseries.csv"));
    }
    serde_json::to_string(&row).map_err(err)
}

/// The next wave of an IDA sweep given the rows done so far (JSON: an array of rows, each an
/// object or `[name, value]` pairs; rows of other runs are ignored): `(index, id, run as JSON)`
/// each, at most one per unfinished curve; empty when every curve is done.
#[pyfunction]
fn sweep_next(spec: &str, rows_json: &str) -> PyResult<Vec<(usize, String, String)>> {
    let spec = parse_spec(spec)?;
    let rows = sweep::ida::rows_from_json(rows_json).map_err(|e| study_err(&e))?;
    sweep::ida::next_wave(&spec, &rows)
        .map_err(|e| study_err(&e))?
        .into_iter()
        .map(|p| Ok((p.index, p.id, serde_json::to_string(&p.run).map_err(err)?)))
        .collect()
}

/// An IDA's curves replayed from `rows_json` (as [`sweep_next`]): the done runs' `(index, id)`
/// in curve order.
#[pyfunction]
fn sweep_ida_runs(spec: &str, rows_json: &str) -> PyResult<Vec<(usize, String)>> {
    let spec = parse_spec(spec)?;
    let rows = sweep::ida::rows_from_json(rows_json).map_err(|e| study_err(&e))?;
    let by_id = sweep::ida::rows_by_id(&rows);
    let curves =
        sweep::ida::trace(&spec, &mut |id| by_id.get(id).map(|r| (*r).clone())).map_err(|e| study_err(&e))?;
    Ok(curves.iter().flat_map(|c| &c.done).map(|(p, _)| (p.index, p.id.clone())).collect())
}

/// An IDA's capacities and lognormal fits from `rows_json` (as [`sweep_next`]): the JSON of
/// `fragility.json` with the capacities of `ida.json` added, the same fit `cargo xtask sweep` writes.
#[pyfunction]
fn sweep_fragility(py: Python<'_>, spec: &str, rows_json: &str) -> PyResult<String> {
    let spec = parse_spec(spec)?;
    let rows = sweep::ida::rows_from_json(rows_json).map_err(|e| study_err(&e))?;
    let by_id = sweep::ida::rows_by_id(&rows);
    let curves =
        sweep::ida::trace(&spec, &mut |id| by_id.get(id).map(|r| (*r).clone())).map_err(|e| study_err(&e))?;
    let analysis = py.detach(|| sweep::ida_out::analysis(&spec, &curves)).map_err(|e| study_err(&e))?;
    let mut out = sweep::ida_out::fragility_json(&analysis);
    out["capacities"] = analysis.ida_json["capacities"].clone();
    serde_json::to_string(&out).map_err(err)
}

/// Whether a sweep (RON text) is an IDA (`"ida"`) or a grid and list of runs (`"runs"`).
#[pyfunction]
fn sweep_kind(spec: &str) -> PyResult<&'static str> {
    Ok(if parse_spec(spec)?.ida.is_some() { "ida" } else { "runs" })
}

/// Every study `run_study` knows, with its one-line description, in the registry's order.
#[pyfunction]
fn study_list() -> Vec<(&'static str, &'static str)> {
    REGISTRY.iter().map(|e| (e.name, e.description)).collect()
}

/// The studies a sweep can run.
#[pyfunction]
fn study_names() -> Vec<&'static str> {
    REGISTRY.iter().filter(|e| e.sweeps).map(|e| e.name).collect()
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(run_study, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_expand, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_run, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_next, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_ida_runs, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_fragility, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_kind, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_read, m)?)?;
    m.add_function(wrap_pyfunction!(study_names, m)?)?;
    m.add_function(wrap_pyfunction!(study_list, m)?)?;
    Ok(())
}
