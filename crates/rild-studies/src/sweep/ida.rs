//! Incremental dynamic analysis by hunt and fill (Vamvatsikos & Cornell 2004, "Applied
//! incremental dynamic analysis", Earthquake Spectra 20(2)): each curve (one record under one
//! controller) is hunted up from `first_scale` with steps that grow by `step_increase` until a
//! run passes the hunting limit, the crossing is bracketed by bisection to `resolution`, then the
//! largest gaps below it are filled until the curve's budget is spent.
//!
//! The planner is pure: [`trace`] replays every curve's planning from the rows done so far (a run
//! is found by its id, so rows read back from disk plan the same runs) and gives each curve's
//! done runs and its next run; [`next_wave`] is the next run of every unfinished curve.

use std::collections::HashMap;

use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::{PlannedRun, Row, RunSpec, SweepSpec};
use crate::StudyError;

/// The `ida: (…)` block of a sweep file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ida {
    /// Record names or paths.
    pub records: Vec<String>,
    /// Controller names; a curve is one record under one controller.
    pub controllers: Vec<String>,
    /// Scale of each curve's first run.
    #[serde(default = "default_first_scale")]
    pub first_scale: f64,
    /// First hunting step (scale units, at least 1e-4).
    #[serde(default = "default_step")]
    pub step: f64,
    /// What each hunting step adds to the one before (scale units).
    #[serde(default = "default_step_increase")]
    pub step_increase: f64,
    /// The hunt stops here: a curve that never passes the limit is right-censored.
    pub max_scale: f64,
    /// Bisection stops when the bracket is narrower than this (scale units, at least 1e-4: scales
    /// are rounded to 4 decimals).
    pub resolution: f64,
    /// Runs per curve, hunt, bracket and fill together.
    pub runs_per_curve: usize,
    /// The hunting limit.
    pub limit: Limit,
    /// The limit states of the fragilities.
    #[serde(default)]
    pub limit_states: Vec<LimitState>,
}

fn default_first_scale() -> f64 {
    0.1
}
fn default_step() -> f64 {
    0.1
}
fn default_step_increase() -> f64 {
    0.05
}

/// A run passes the limit when its row's `column` exceeds `value`, or when the run stopped (a
/// non-empty `stopped`: the interlock or a failed convergence counts as passing).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Limit {
    /// A numeric column of the study's rows.
    pub column: String,
    /// The threshold, in the column's unit.
    pub value: f64,
}

/// A named limit state: the same test as [`Limit`], on its own column and value.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimitState {
    /// Name in the outputs.
    pub name: String,
    /// A numeric column of the study's rows.
    pub column: String,
    /// The threshold, in the column's unit.
    pub value: f64,
}

/// Scales are rounded to 4 decimals when generated, so a row read back gives the same number.
pub fn round4(scale: f64) -> f64 {
    (scale * 1e4).round() / 1e4
}

/// Smallest `resolution` accepted: one step of the 4-decimal rounding.
pub const MIN_RESOLUTION: f64 = 1e-4;

impl Ida {
    /// Refuses a block with a field out of range, naming it (the study and the overrides are
    /// checked by [`SweepSpec::parse`]).
    pub fn check(&self) -> Result<(), String> {
        let names = |field: &str, list: &[String]| -> Result<(), String> {
            if list.is_empty() {
                return Err(format!("ida.{field} is empty: name at least one"));
            }
            for (i, n) in list.iter().enumerate() {
                if n.trim().is_empty() {
                    return Err(format!("ida.{field}[{i}] is empty"));
                }
                if let Some(j) = list[..i].iter().position(|m| m == n) {
                    return Err(format!("ida.{field}[{i}] = {n:?} repeats ida.{field}[{j}]"));
                }
            }
            Ok(())
        };
        names("records", &self.records)?;
        names("controllers", &self.controllers)?;
        let positive = |field: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(format!("ida.{field} = {v} must be finite and > 0"))
            }
        };
        positive("first_scale", self.first_scale)?;
        positive("step", self.step)?;
        positive("max_scale", self.max_scale)?;
        if !(self.step_increase.is_finite() && self.step_increase >= 0.0) {
            return Err(format!("ida.step_increase = {} must be finite and ≥ 0", self.step_increase));
        }
        if self.step < MIN_RESOLUTION {
            return Err(format!(
                "ida.step = {} must be ≥ {MIN_RESOLUTION}: hunting scales are rounded to 4 decimals",
                self.step
            ));
        }
        if round4(self.first_scale) <= 0.0 {
            return Err(format!("ida.first_scale = {} rounds to 0 at 4 decimals", self.first_scale));
        }
        if self.max_scale < self.first_scale {
            return Err(format!(
                "ida.max_scale = {} is below ida.first_scale = {}",
                self.max_scale, self.first_scale
            ));
        }
        if !(self.resolution.is_finite() && self.resolution >= MIN_RESOLUTION) {
            return Err(format!(
                "ida.resolution = {} must be finite and ≥ {MIN_RESOLUTION} (scales have 4 decimals)",
                self.resolution
            ));
        }
        if self.runs_per_curve == 0 {
            return Err("ida.runs_per_curve = 0: a curve needs at least one run".into());
        }
        let named = |field: &str, column: &str, value: f64| {
            if column.trim().is_empty() {
                return Err(format!("{field}.column is empty"));
            }
            if value.is_finite() { Ok(()) } else { Err(format!("{field}.value = {value} must be finite")) }
        };
        named("ida.limit", &self.limit.column, self.limit.value)?;
        for (i, s) in self.limit_states.iter().enumerate() {
            let field = format!("ida.limit_states[{i}]");
            if s.name.trim().is_empty() {
                return Err(format!("{field}.name is empty"));
            }
            if let Some(j) = self.limit_states[..i].iter().position(|t| t.name == s.name) {
                return Err(format!("{field}.name = {:?} repeats ida.limit_states[{j}]", s.name));
            }
            named(&field, &s.column, s.value)?;
        }
        Ok(())
    }

    /// The curves, records outermost: `(record, controller)`.
    pub fn curves(&self) -> impl Iterator<Item = (&str, &str)> {
        self.records.iter().flat_map(|r| self.controllers.iter().map(move |c| (r.as_str(), c.as_str())))
    }

    /// The hunting scales: `first_scale`, then steps `step`, `step + step_increase`, … up to
    /// `max_scale` (the last one, when the steps overshoot it), each rounded to 4 decimals.
    pub fn hunt_scales(&self) -> Vec<f64> {
        let mut out = Vec::new();
        let max = round4(self.max_scale);
        for k in 0..self.runs_per_curve {
            let k = k as f64;
            let s = round4(self.first_scale + k * self.step + self.step_increase * k * (k - 1.0) / 2.0);
            if s >= max {
                if out.last().is_none_or(|&l| l < max) {
                    out.push(max);
                }
                break;
            }
            out.push(s);
        }
        out
    }

    /// The next scale of a curve whose done runs are `points` (`(scale, passed)`), or `None`
    /// when it is done: the budget is spent, or the bracket is narrower than `resolution` and
    /// no gap below it is wider.
    pub fn next_scale(&self, points: &[(f64, bool)]) -> Option<f64> {
        if points.len() >= self.runs_per_curve {
            return None;
        }
        let done = |s: f64| points.iter().any(|p| p.0 == s);
        let lowest_pass = points.iter().filter(|p| p.1).map(|p| p.0).reduce(f64::min);
        let top = match lowest_pass {
            None => {
                if let Some(s) = self.hunt_scales().into_iter().find(|&s| !done(s)) {
                    return Some(s);
                }
                // Never passed up to `max_scale`: censored; fill below the largest run.
                points.iter().map(|p| p.0).reduce(f64::max)?
            }
            Some(hi) => {
                // Below the first run passed, zero scale is the (unrun) lower end.
                let lo = points.iter().filter(|p| !p.1 && p.0 < hi).map(|p| p.0).fold(0.0, f64::max);
                let mid = round4(0.5 * (lo + hi));
                if hi - lo > self.resolution && mid > lo && mid < hi && !done(mid) {
                    return Some(mid);
                }
                hi
            }
        };
        let mut below: Vec<f64> = points.iter().map(|p| p.0).filter(|&s| s <= top).collect();
        below.sort_by(f64::total_cmp);
        // The widest gap between runs (the lowest of equal ones).
        let (a, b) = below
            .windows(2)
            .map(|w| (w[0], w[1]))
            .fold((0.0, 0.0), |best, g| if g.1 - g.0 > best.1 - best.0 { g } else { best });
        let mid = round4(0.5 * (a + b));
        (b - a > self.resolution && mid > a && mid < b && !done(mid)).then_some(mid)
    }
}

/// Whether `row` passes `column > value` (or stopped); an error names a missing column.
pub fn passes(row: &Row, column: &str, value: f64) -> Result<bool, String> {
    if stopped(row) {
        return Ok(true);
    }
    let v = cell(row, column).ok_or_else(|| missing(row, column))?;
    Ok(v > value)
}

/// A row's numeric cell.
pub fn cell(row: &Row, column: &str) -> Option<f64> {
    row.iter().find(|(n, _)| n == column).and_then(|(_, v)| v.as_f64())
}

/// Whether the run stopped early (a non-empty `stopped` cell).
pub fn stopped(row: &Row) -> bool {
    row.iter().any(|(n, v)| n == "stopped" && v.as_str().is_some_and(|s| !s.is_empty()))
}

fn missing(row: &Row, column: &str) -> String {
    let id = row.iter().find(|(n, _)| n == "id").and_then(|(_, v)| v.as_str()).unwrap_or("?");
    let numeric: Vec<&str> = row.iter().filter(|(_, v)| v.is_number()).map(|(n, _)| n.as_str()).collect();
    format!("run {id} has no number in column `{column}` (its numeric columns: {})", numeric.join(", "))
}

/// One curve's state: its done runs in planning order, and its next run (`None`: done).
#[derive(Clone, Debug)]
pub struct Curve {
    /// Record name or path.
    pub record: String,
    /// Controller name.
    pub controller: String,
    /// Done runs with their rows, in planning order.
    pub done: Vec<(PlannedRun, Row)>,
    /// The next run, if the curve is not done.
    pub next: Option<PlannedRun>,
}

/// Every curve of `spec`'s IDA replayed from the rows `lookup` finds by run id.
pub fn trace(
    spec: &SweepSpec,
    lookup: &mut dyn FnMut(&str) -> Option<Row>,
) -> Result<Vec<Curve>, StudyError> {
    let ida = spec.ida.as_ref().ok_or_else(|| bad("the sweep has no `ida` block".into()))?;
    let mut curves = Vec::new();
    for (c, (record, controller)) in ida.curves().enumerate() {
        let mut curve = Curve {
            record: record.to_owned(),
            controller: controller.to_owned(),
            done: Vec::new(),
            next: None,
        };
        let mut points = Vec::new();
        while let Some(scale) = ida.next_scale(&points) {
            let run = RunSpec {
                record: record.to_owned(),
                scale,
                loss_factor: None,
                controller: controller.to_owned(),
                set: Vec::new(),
            };
            let planned =
                PlannedRun { index: c * ida.runs_per_curve + points.len(), id: spec.run_id(&run), run };
            let Some(row) = lookup(&planned.id) else {
                curve.next = Some(planned);
                break;
            };
            let passed = passes(&row, &ida.limit.column, ida.limit.value)
                .map_err(|e| bad(format!("ida.limit: {e}")))?;
            points.push((scale, passed));
            curve.done.push((planned, row));
        }
        curves.push(curve);
    }
    Ok(curves)
}

/// The next wave: the next run of every unfinished curve (empty when every curve is done).
pub fn next_wave(spec: &SweepSpec, rows: &[Row]) -> Result<Vec<PlannedRun>, StudyError> {
    let by_id = rows_by_id(rows);
    let curves = trace(spec, &mut |id| by_id.get(id).map(|r| (*r).clone()))?;
    Ok(curves.into_iter().filter_map(|c| c.next).collect())
}

/// `rows` by their `id` cell (rows without one are ignored).
pub fn rows_by_id(rows: &[Row]) -> HashMap<&str, &Row> {
    rows.iter()
        .filter_map(|r| r.iter().find(|(n, _)| n == "id").and_then(|(_, v)| v.as_str()).map(|id| (id, r)))
        .collect()
}

/// Rows from JSON: an array of rows, each an object or an array of `[name, value]` pairs.
pub fn rows_from_json(text: &str) -> Result<Vec<Row>, StudyError> {
    let value: Value = serde_json::from_str(text).map_err(|e| bad(format!("rows: {e}")))?;
    let Value::Array(rows) = value else { return Err(bad("rows: expected a JSON array of rows".into())) };
    rows.into_iter()
        .enumerate()
        .map(|(i, r)| match r {
            Value::Object(m) => Ok(m.into_iter().collect()),
            Value::Array(cells) => cells
                .into_iter()
                .map(|c| match c {
                    Value::Array(mut p) if p.len() == 2 && p[0].is_string() => {
                        let v = p.pop().unwrap_or(Value::Null);
                        Ok((p[0].as_str().unwrap_or_default().to_owned(), v))
                    }
                    other => Err(bad(format!("rows[{i}]: cell {other} is not a [name, value] pair"))),
                })
                .collect(),
            other => Err(bad(format!("rows[{i}]: {other} is not a row"))),
        })
        .collect()
}

fn bad(message: String) -> StudyError {
    StudyError::Scenario { path: "sweep".into(), message }
}
