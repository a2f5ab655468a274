//! The sweep file (RON): a study, edits shared by every run, and the runs as a grid (every
//! combination of records × scales × loss factors × controllers × override sets) and/or a
//! list, or an IDA ([`super::ida`]: curves planned wave by wave). Each run gets an id derived
//! from everything that defines it, so a resumed sweep recognises the runs it has done even
//! after the file gained or reordered runs.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::StudyError;
use rild_study_kit::Edits;
use rild_study_kit::overrides::Override;

use crate::REGISTRY;

/// Memory counted per run when a sweep is sized: its [`PlannedRun`] with its strings (about
/// 300 bytes), and its row of some 40 named JSON cells in memory and in the tables (about
/// 3.5 kB), rounded up.
pub const BYTES_PER_RUN: u128 = 4096;

/// A sweep file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// The study (`base-isolated`, `inter-story`, `shake-table-specimen`, `shake-table-inter-story`).
    pub study: String,
    /// Scenario file instead of the study's own (relative paths from the sweep file's folder).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scenario: Option<PathBuf>,
    /// `path=value` overrides applied to every run before its own.
    #[serde(default)]
    pub set: Vec<String>,
    /// Every combination of these.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grid: Option<Grid>,
    /// Runs listed one by one (after the grid's).
    #[serde(default)]
    pub runs: Vec<RunSpec>,
    /// An incremental dynamic analysis planned wave by wave ([`super::ida`]), instead of a grid
    /// and runs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ida: Option<super::ida::Ida>,
}

/// A grid of runs; an empty `loss_factors` keeps the scenario's `η`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Grid {
    /// Record names or paths.
    pub records: Vec<String>,
    /// Amplitude scales.
    pub scales: Vec<f64>,
    /// Loss factors `η` (empty: the scenario's).
    #[serde(default)]
    pub loss_factors: Vec<f64>,
    /// Controller names.
    pub controllers: Vec<String>,
    /// Sets of overrides, one grid axis (e.g. perturbed plants); empty: one empty set.
    #[serde(default)]
    pub sets: Vec<Vec<String>>,
}

/// One run: one record at one scale under one controller.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    /// Record name or path.
    pub record: String,
    /// Amplitude scale.
    pub scale: f64,
    /// Loss factor `η`; `None` keeps the scenario's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub loss_factor: Option<f64>,
    /// Controller name.
    pub controller: String,
    /// Overrides of this run, after the sweep's.
    #[serde(default)]
    pub set: Vec<String>,
}

/// A run with its id and position in the sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannedRun {
    /// Position in the expanded sweep (grid first, then the list).
    pub index: usize,
    /// `r` and 16 hex digits of a 64-bit FNV-1a hash of the study, scenario, the sweep's
    /// overrides and the run: its folder name under `runs/`.
    pub id: String,
    /// The run.
    pub run: RunSpec,
}

impl SweepSpec {
    /// The sweep as RON text (what `sweep.ron` holds): [`Self::parse`] reads it back, a
    /// `scenario` as it was resolved.
    pub fn to_text(&self) -> Result<String, StudyError> {
        ron::ser::to_string_pretty(self, ron::ser::PrettyConfig::new())
            .map_err(|e| StudyError::Scenario { path: "sweep".into(), message: e.to_string() })
    }

    /// Reads a sweep file; a relative `scenario` is resolved against the file's folder.
    pub fn read(path: &Path) -> Result<Self, StudyError> {
        let text = rild_structures::input::read_text(path)
            .map_err(|source| StudyError::Io { path: path.to_owned(), source })?;
        let mut spec = Self::parse(&text, path)?;
        if let Some(s) = &spec.scenario
            && s.is_relative()
        {
            spec.scenario = Some(path.parent().unwrap_or(Path::new(".")).join(s));
        }
        Ok(spec)
    }

    /// Parses sweep text (`Some(…)` optional around optional fields); `path` names it in errors. Refuses an unknown study, an empty sweep,
    /// a non-positive or non-finite scale or `η`, an empty name and a malformed override.
    pub fn parse(text: &str, path: &Path) -> Result<Self, StudyError> {
        let bad = |message: String| StudyError::Scenario { path: path.to_owned(), message };
        // `grid: (…)` without `Some(…)`.
        let options =
            ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME);
        let spec: Self = options.from_str(text).map_err(|e| bad(e.to_string()))?;
        if !REGISTRY.iter().any(|e| e.sweeps && e.name == spec.study) {
            let sweepable: Vec<&str> = REGISTRY.iter().filter(|e| e.sweeps).map(|e| e.name).collect();
            return Err(bad(format!("study `{}` is not one of {}", spec.study, sweepable.join(", "))));
        }
        spec.check_size().map_err(|e| bad(e.to_string()))?;
        for s in &spec.set {
            Override::parse(s).map_err(|e| bad(format!("set: {e}")))?;
        }
        if let Some(ida) = &spec.ida {
            if spec.grid.is_some() || !spec.runs.is_empty() {
                return Err(bad(
                    "an `ida` block plans its own runs: give it without `grid` and `runs`".into()
                ));
            }
            ida.check().map_err(bad)?;
            return Ok(spec);
        }
        let runs = spec.expand();
        if runs.is_empty() {
            return Err(bad("the sweep has no runs: give a grid with no empty axis, runs, or an ida".into()));
        }
        for p in &runs {
            let r = &p.run;
            let at = format!("run {} ({} × {} · {})", p.index, r.record, r.scale, r.controller);
            if !(r.scale.is_finite() && r.scale > 0.0) {
                return Err(bad(format!("{at}: scale = {} must be finite and > 0", r.scale)));
            }
            if let Some(eta) = r.loss_factor
                && !(eta.is_finite() && eta > 0.0)
            {
                return Err(bad(format!("{at}: loss_factor = {eta} must be finite and > 0")));
            }
            if r.record.trim().is_empty() || r.controller.trim().is_empty() {
                return Err(bad(format!("{at}: record and controller must be named")));
            }
            for s in &r.set {
                Override::parse(s).map_err(|e| bad(format!("{at}: set: {e}")))?;
            }
        }
        let mut first_of: std::collections::HashMap<&str, &PlannedRun> = std::collections::HashMap::new();
        for p in &runs {
            if let Some(first) = first_of.insert(p.id.as_str(), p) {
                return Err(bad(format!(
                    "runs {} ({}) and {} ({}) are the same run (id {}): list each run once",
                    first.index,
                    describe(&first.run),
                    p.index,
                    describe(&p.run),
                    p.id
                )));
            }
        }
        Ok(spec)
    }

    /// The number of runs the sweep expands to (saturating), counted without expanding; for an
    /// IDA, its budget (curves × `runs_per_curve`).
    pub fn run_count(&self) -> u128 {
        if let Some(ida) = &self.ida {
            return (ida.records.len() as u128)
                .saturating_mul(ida.controllers.len() as u128)
                .saturating_mul(ida.runs_per_curve as u128);
        }
        let grid = self.grid.as_ref().map_or(0, |g| {
            [
                g.records.len(),
                g.scales.len(),
                g.loss_factors.len().max(1),
                g.controllers.len(),
                g.sets.len().max(1),
            ]
            .iter()
            .fold(1u128, |n, &axis| n.saturating_mul(axis as u128))
        });
        grid.saturating_add(self.runs.len() as u128)
    }

    /// Refuses a sweep whose runs would not fit the memory budget, before expanding it: each
    /// run is counted at [`BYTES_PER_RUN`] (its planned run, its row and its table cells).
    pub fn check_size(&self) -> Result<(), StudyError> {
        let runs = self.run_count();
        rild_structures::budget::check(runs.saturating_mul(BYTES_PER_RUN), || {
            format!("a sweep of {runs} runs (at {BYTES_PER_RUN} bytes each)")
        })
        .map_err(|e| StudyError::Scenario { path: "sweep".into(), message: e.to_string() })
    }

    /// Every run, grid first (records outermost, then scales, loss factors, controllers and
    /// override sets), then the list, each with its id. An IDA has none here: its runs are
    /// planned wave by wave ([`super::ida::next_wave`]).
    pub fn expand(&self) -> Vec<PlannedRun> {
        let mut runs = Vec::new();
        if let Some(g) = &self.grid {
            let etas: Vec<Option<f64>> = if g.loss_factors.is_empty() {
                vec![None]
            } else {
                g.loss_factors.iter().copied().map(Some).collect()
            };
            let sets = if g.sets.is_empty() { vec![Vec::new()] } else { g.sets.clone() };
            for record in &g.records {
                for &scale in &g.scales {
                    for &loss_factor in &etas {
                        for controller in &g.controllers {
                            for set in &sets {
                                runs.push(RunSpec {
                                    record: record.clone(),
                                    scale,
                                    loss_factor,
                                    controller: controller.clone(),
                                    set: set.clone(),
                                });
                            }
                        }
                    }
                }
            }
        }
        runs.extend(self.runs.iter().cloned());
        runs.into_iter()
            .enumerate()
            .map(|(index, run)| PlannedRun { index, id: self.run_id(&run), run })
            .collect()
    }

    /// The id of `run` in this sweep (see [`PlannedRun::id`]).
    /// Overrides enter by their parsed value ([`Override::canonical`]), so two spellings of one
    /// run (`dt_s=0.5`, `dt_s = 0.50`) share its id and are refused as one run listed twice;
    /// an override already in canonical form keeps the id it had before (the text is the same).
    pub fn run_id(&self, run: &RunSpec) -> String {
        let run = RunSpec { set: canonical(&run.set), ..run.clone() };
        let key = serde_json::json!({
            "study": self.study,
            "scenario": self.scenario,
            "set": canonical(&self.set),
            "run": run,
        });
        format!("r{:016x}", fnv1a(key.to_string().as_bytes()))
    }

    /// The scenario edits of `run`: its record and controller, `η`, then the sweep's and the
    /// run's overrides.
    pub fn edits(&self, run: &RunSpec) -> Result<Edits, StudyError> {
        let overrides =
            self.set.iter().chain(&run.set).map(|s| Override::parse(s)).collect::<Result<Vec<_>, _>>()?;
        Ok(Edits {
            records: Some(vec![Edits::record(&run.record, run.scale)]),
            controllers: Some(vec![run.controller.clone()]),
            loss_factor: run.loss_factor,
            overrides,
            ..Edits::default()
        })
    }
}

/// Each override's canonical text; one that does not parse (refused by [`SweepSpec::parse`]
/// after the ids are made) keeps its own.
fn canonical(set: &[String]) -> Vec<String> {
    set.iter().map(|s| Override::parse(s).map_or_else(|_| s.clone(), |o| o.canonical())).collect()
}

/// `(record × scale · controller, η, set)` of a run, for the message that refuses a duplicate.
fn describe(r: &RunSpec) -> String {
    let eta = r.loss_factor.map_or(String::new(), |e| format!(", loss_factor {e}"));
    let set = if r.set.is_empty() { String::new() } else { format!(", set {:?}", r.set) };
    format!("{} × {} · {}{eta}{set}", r.record, r.scale, r.controller)
}

/// 64-bit FNV-1a: stable across platforms and releases, unlike std's hasher.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3))
}

#[cfg(test)]
mod tests {
    use super::*;

    const SPEC: &str = r#"(
        study: "base-isolated",
        set: ["csv_decimation=20"],
        grid: (records: ["kobe-jma-ns", "hachinohe-ns"], scales: [0.1, 0.2, 0.3], controllers: ["cfb", "passive-on"]),
        runs: [(record: "kobe-jma-ns", scale: 0.5, loss_factor: 0.4, controller: "cfb", set: ["dt_s=0.001"])],
    )"#;

    #[test]
    fn the_grid_expands_in_order_and_ids_follow_the_content() {
        let spec = SweepSpec::parse(SPEC, Path::new("t.ron")).unwrap();
        let runs = spec.expand();
        assert_eq!(runs.len(), 2 * 3 * 2 + 1);
        assert_eq!(
            (runs[0].run.record.as_str(), runs[0].run.scale, runs[0].run.controller.as_str()),
            ("kobe-jma-ns", 0.1, "cfb")
        );
        assert_eq!(runs[1].run.controller, "passive-on");
        assert_eq!(runs[12].run.loss_factor, Some(0.4));
        let mut ids: Vec<&str> = runs.iter().map(|r| r.id.as_str()).collect();
        ids.sort_unstable();
        ids.dedup();
        assert_eq!(ids.len(), runs.len(), "ids are unique");
        // The same run keeps its id when the sweep lists it elsewhere; a changed shared
        // override changes every id.
        let reordered = SweepSpec { runs: Vec::new(), ..spec.clone() };
        assert_eq!(reordered.expand()[3].id, runs[3].id);
        let other = SweepSpec { set: vec!["csv_decimation=10".into()], ..spec.clone() };
        assert_ne!(other.expand()[0].id, runs[0].id);
        assert_eq!(fnv1a(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
    }

    #[test]
    fn bad_sweeps_are_refused_by_name() {
        let err = |text: &str| SweepSpec::parse(text, Path::new("s.ron")).unwrap_err().to_string();
        let unknown =
            err(r#"(study: "nope", runs: [(record: "kobe-jma-ns", scale: 1.0, controller: "cfb")])"#);
        assert!(
            unknown.contains("s.ron") && unknown.contains("nope") && unknown.contains("base-isolated"),
            "{unknown}"
        );
        let empty =
            err(r#"(study: "base-isolated", grid: (records: [], scales: [1.0], controllers: ["cfb"]))"#);
        assert!(empty.contains("no runs"), "{empty}");
        let scale = err(
            r#"(study: "base-isolated", runs: [(record: "kobe-jma-ns", scale: -1.0, controller: "cfb")])"#,
        );
        assert!(scale.contains("scale = -1") && scale.contains("run 0"), "{scale}");
        let set = err(
            r#"(study: "base-isolated", set: ["oops"], runs: [(record: "k", scale: 1.0, controller: "cfb")])"#,
        );
        assert!(set.contains("oops") && set.contains("path=value"), "{set}");
        let field = err(r#"(study: "base-isolated", grids: None)"#);
        assert!(field.contains("grids"), "{field}");
        let twice = err(
            r#"(study: "base-isolated", grid: (records: ["kobe-jma-ns"], scales: [0.3], controllers: ["cfb"]), runs: [(record: "kobe-jma-ns", scale: 0.3, controller: "cfb")])"#,
        );
        assert!(
            twice.contains("runs 0 (") && twice.contains("and 1 (") && twice.contains("same run"),
            "{twice}"
        );
    }

    /// Issue 33 (doubtful in session 4): runs that differ only in how an override's value is
    /// spelled got different ids, so a sweep ran one run twice under two ids.
    #[test]
    fn spellings_of_one_value_are_one_run_and_refused_as_a_duplicate_naming_both() {
        let run =
            |set: &str| format!(r#"(record: "kobe-jma-ns", scale: 0.5, controller: "cfb", set: [{set}])"#);
        let spec = |a: &str, b: &str| format!(r#"(study: "base-isolated", runs: [{}, {}])"#, run(a), run(b));
        for (a, b) in [
            (r#""dt_s=0.5""#, r#""dt_s=0.50""#),
            (r#""dt_s=0.5""#, r#"" dt_s = 5e-1 ""#),
            (r#""csv_decimation=1000""#, r#""csv_decimation=1e3""#),
            (r#""csv_decimation=10""#, r#""csv_decimation=10.0""#),
            (r#""integrator=cr""#, r#""integrator=\"cr\"""#),
            (r#""x=[1,2]""#, r#""x=[1.0, 2]""#),
        ] {
            let err = SweepSpec::parse(&spec(a, b), Path::new("s.ron")).unwrap_err().to_string();
            assert!(err.contains("are the same run") && err.contains("list each run once"), "{a} {b}: {err}");
            let (a, b) = (ron::from_str::<String>(a).unwrap(), ron::from_str::<String>(b).unwrap());
            assert!(err.contains(&format!("{a:?}")) && err.contains(&format!("{b:?}")), "both named: {err}");
        }
        // Different values are different runs, with different ids.
        for (a, b) in [
            (r#""dt_s=0.5""#, r#""dt_s=0.5000000000000001""#),
            (r#""x=20""#, r#""x=\"20\"""#),
            (r#""x=9007199254740993""#, r#""x=9007199254740992""#),
        ] {
            let parsed = SweepSpec::parse(&spec(a, b), Path::new("s.ron")).unwrap();
            let ids: Vec<String> = parsed.expand().into_iter().map(|p| p.id).collect();
            assert_ne!(ids[0], ids[1], "{a} {b}");
        }
        // The sweep's shared overrides are read the same way, and a canonical text keeps its id.
        let shared = |set: &str| {
            let text = format!(r#"(study: "base-isolated", set: [{set}], runs: [{}])"#, run(""));
            SweepSpec::parse(&text, Path::new("s.ron")).unwrap().expand()[0].id.clone()
        };
        assert_eq!(shared(r#""csv_decimation=20""#), shared(r#""csv_decimation = 2e1""#));
        let key = serde_json::json!({
            "study": "base-isolated",
            "scenario": null,
            "set": ["csv_decimation=20"],
            "run": {"record": "kobe-jma-ns", "scale": 0.5, "controller": "cfb", "set": []},
        });
        assert_eq!(shared(r#""csv_decimation=20""#), format!("r{:016x}", fnv1a(key.to_string().as_bytes())));
    }

    #[test]
    fn a_grid_too_large_for_the_budget_is_refused_before_it_is_expanded() {
        // 10⁹ and 10⁷ runs from a short file: 10 records × 10 scales × … (the axes repeat
        // values, so the duplicate check would refuse them too, but only after expanding).
        let grid = |axis: usize, axes: usize| {
            let values = |v: &str| vec![v; axis].join(", ");
            let mut g = format!(
                r#"(study: "base-isolated", grid: (records: [{}], scales: [{}], controllers: [{}]"#,
                values(r#""kobe-jma-ns""#),
                values("0.3"),
                values(r#""cfb""#)
            );
            if axes > 3 {
                g.push_str(", loss_factors: [");
                g.push_str(&values("0.5"));
                g.push_str("], sets: [");
                g.push_str(&values("[]"));
                g.push(']');
            }
            g + "))"
        };
        for (text, runs) in [(grid(63, 5), 63u128.pow(5)), (grid(216, 3), 216u128.pow(3))] {
            let spec: SweepSpec = ron::Options::default()
                .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
                .from_str(&text)
                .unwrap();
            assert_eq!(spec.run_count(), runs);
            let err = SweepSpec::parse(&text, Path::new("big.ron")).unwrap_err().to_string();
            assert!(
                err.contains(&format!("a sweep of {runs} runs")) && err.contains("memory budget"),
                "{err}"
            );
        }
    }
}
