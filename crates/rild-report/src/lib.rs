#![doc = include_str!("../README.md")]

//! The validation report (`cargo xtask report`): every study run through the library, the
//! numbers the source work states beside ours, a verdict per row computed from the numbers
//! and the row's tolerance, and the committed numbers (`docs/validation.json`) that `--check`
//! recomputes.
//!
//! Two settings: `full` (the scenario files as shipped) and `quick` (the shortenings of
//! [`quick_shortenings`], for studies whose full run is too long for CI). `report` computes
//! both and writes the full numbers into the tables and both sets into the JSON; `--check`
//! recomputes the quick set (or, with `--full`, the full one) and compares number by number.

pub mod bands;
mod claim;
pub mod claims;
mod figures;
mod markdown;
mod measure;
mod measure_car;
mod measure_other;
mod measure_sdof;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

pub use claim::{Claim, Grade, Part};
pub use claims::claims;
pub use markdown::render;
use rild_study_kit::StudyError;

/// Which settings a measurement uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    /// The scenario files as shipped.
    #[default]
    Full,
    /// The documented shortenings for CI.
    Quick,
}

/// Relative tolerance of `--check` (and an absolute floor for numbers near zero): the runs are
/// deterministic (seeded), so a difference beyond rounding means the code's results changed.
/// Rounding can differ between CPUs where linear algebra picks SIMD kernels at run time, and an
/// MR damper's switching can amplify that, hence 1e-6 rather than bit equality.
pub const CHECK_RELATIVE: f64 = 1e-6;
/// Absolute floor of the check tolerance, in the number's own unit.
pub const CHECK_ABSOLUTE: f64 = 1e-9;

/// One number the report computed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Number {
    /// Study it belongs to.
    pub study: String,
    /// What it is, in words.
    pub quantity: String,
    /// Its unit (`"Hz"`, `"m"`, `"-"` for ratios).
    pub unit: String,
    /// The value.
    pub value: f64,
}

/// A figure a study wrote that the report keeps.
#[derive(Clone, Debug)]
pub struct Figure {
    /// Where the study wrote it.
    pub source: PathBuf,
    /// Its name under `docs/figures/`.
    pub name: String,
    /// Caption in the report.
    pub caption: String,
    /// Study section it belongs to.
    pub study: String,
}

/// Everything measured in one mode.
#[derive(Clone, Debug, Default)]
pub struct Measured {
    /// Numbers by id (`study/what`).
    pub numbers: BTreeMap<String, Number>,
    /// Figures to keep (full mode only).
    pub figures: Vec<Figure>,
    /// Wall time of each study (s), for the report's timing line; not checked.
    pub seconds: Vec<(String, f64)>,
}

impl Measured {
    /// Runs one study's measurement `f`, announcing it through `progress` and keeping its
    /// wall time for the report's timing line.
    pub(crate) fn timed(
        &mut self,
        name: &str,
        mode: Mode,
        progress: &mut Progress<'_>,
        f: impl FnOnce(&mut Self) -> Result<(), StudyError>,
    ) -> Result<(), StudyError> {
        progress(name, mode);
        let started = std::time::Instant::now();
        f(self)?;
        self.seconds.push((name.to_owned(), started.elapsed().as_secs_f64()));
        Ok(())
    }

    /// Stores `value` under `id`.
    pub(crate) fn put(&mut self, id: &str, quantity: &str, unit: &str, value: f64) {
        let study = id.split('/').next().unwrap_or(id).to_owned();
        self.numbers.insert(
            id.to_owned(),
            Number { study, quantity: quantity.to_owned(), unit: unit.to_owned(), value },
        );
    }

    /// The value under `id`, NaN when missing.
    pub fn value(&self, id: &str) -> f64 {
        self.numbers.get(id).map_or(f64::NAN, |n| n.value)
    }

    pub(crate) fn figure(&mut self, study: &str, source: PathBuf, name: &str, caption: &str) {
        self.figures.push(Figure {
            source,
            name: name.to_owned(),
            caption: caption.to_owned(),
            study: study.to_owned(),
        });
    }
}

/// How a study's quick settings differ from its full ones.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shortening {
    /// The study.
    pub study: String,
    /// What `--quick` changes.
    pub change: String,
}

/// The documented shortenings of the quick settings (the report prints them).
pub fn quick_shortenings() -> Vec<Shortening> {
    measure::SHORTENINGS
        .iter()
        .chain(measure_other::SHORTENINGS)
        .map(|(study, change)| Shortening { study: (*study).to_owned(), change: (*change).to_owned() })
        .collect()
}

/// Progress of the report: `(study, mode)` as each study starts.
pub type Progress<'a> = &'a mut dyn FnMut(&str, Mode);

/// Runs every study in `mode`, writing the studies' own outputs under `work_dir/<mode>/`.
///
/// # Errors
///
/// The first study that fails.
pub fn measure(mode: Mode, work_dir: &Path, progress: Progress<'_>) -> Result<Measured, StudyError> {
    let dir = work_dir.join(match mode {
        Mode::Full => "full",
        Mode::Quick => "quick",
    });
    let mut m = Measured::default();
    measure::all(mode, &dir, &mut m, progress)?;
    measure_other::all(mode, &dir, &mut m, progress)?;
    let missing = unmeasured(&m);
    if !missing.is_empty() {
        // A row whose id no study computes would show NaN and grade "not" without a word.
        return Err(StudyError::parameter(
            "claims",
            missing.len() as f64,
            format!("rows whose number no study computes: {}", missing.join(", ")),
        ));
    }
    Ok(m)
}

/// The ids of the rows that `tables` has no number for (a misspelt id, or a study that stopped
/// computing it), and the ids a row's note cites (`{study/…}`) that have none, as
/// `row-id: note cites cited-id`.
pub fn unmeasured(tables: &Measured) -> Vec<String> {
    let has = |id: &str| tables.numbers.get(id).is_some_and(|n| !n.value.is_nan());
    let mut missing = Vec::new();
    for c in claims() {
        if !tables.numbers.contains_key(&c.id) {
            missing.push(c.id.clone());
        }
        for cited in claim::references(&c.note) {
            if !has(cited) {
                missing.push(format!("{}: note cites {cited}", c.id));
            }
        }
    }
    missing
}

/// A row's verdict, computed from our number and the row's expectation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Within the row's tolerance.
    Reproduced,
    /// Outside it, inside the wider "partly" band.
    Partly,
    /// Outside both.
    Not,
    /// The source's statement needs what this program does not have (a record, a figure).
    Unsupported,
    /// No verdict: our own finding, or a number the source states nothing about.
    Reported,
}

impl Verdict {
    /// The word in the tables.
    pub fn word(self) -> &'static str {
        match self {
            Self::Reproduced => "reproduced",
            Self::Partly => "partly",
            Self::Not => "not",
            Self::Unsupported => "not supported",
            Self::Reported => "shown",
        }
    }
}

/// The committed numbers (`docs/validation.json`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Committed {
    /// Which settings the report's tables show (`quick` when written by `report --quick`).
    pub tables: Mode,
    /// Relative tolerance of the check.
    pub check_relative: f64,
    /// Absolute floor of the check tolerance.
    pub check_absolute: f64,
    /// What the quick settings change.
    pub quick_shortenings: Vec<Shortening>,
    /// Every number under the full settings (empty when written by `report --quick`).
    pub full: BTreeMap<String, Number>,
    /// Every number under the quick settings.
    pub quick: BTreeMap<String, Number>,
    /// The verdict of every graded row of the tables, by id: `--check` fails when the committed
    /// numbers, read by the current bands, give another.
    #[serde(default)]
    pub verdicts: BTreeMap<String, Verdict>,
    /// The figures the report keeps, as the report names and captions them.
    #[serde(default)]
    pub figures: Vec<FigureRef>,
}

/// A kept figure as the committed report refers to it.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct FigureRef {
    /// Its name under `docs/figures/`.
    pub name: String,
    /// Caption in the report.
    pub caption: String,
    /// Study section it belongs to.
    pub study: String,
}

impl Committed {
    /// From the two measurements (`full: None` for a quick-only report).
    pub fn new(full: Option<&Measured>, quick: &Measured) -> Self {
        Self {
            tables: if full.is_some() { Mode::Full } else { Mode::Quick },
            check_relative: CHECK_RELATIVE,
            check_absolute: CHECK_ABSOLUTE,
            quick_shortenings: quick_shortenings(),
            full: full.map(|f| f.numbers.clone()).unwrap_or_default(),
            quick: quick.numbers.clone(),
            verdicts: verdicts(full.unwrap_or(quick)),
            figures: full
                .unwrap_or(quick)
                .figures
                .iter()
                .map(|f| FigureRef {
                    name: f.name.clone(),
                    caption: f.caption.clone(),
                    study: f.study.clone(),
                })
                .collect(),
        }
    }

    /// The two measurements these numbers stand for, the figures pointing into `figures_dir`.
    pub fn measured(&self, figures_dir: &Path) -> (Option<Measured>, Measured) {
        let figures: Vec<Figure> = self
            .figures
            .iter()
            .map(|f| Figure {
                source: figures_dir.join(&f.name),
                name: f.name.clone(),
                caption: f.caption.clone(),
                study: f.study.clone(),
            })
            .collect();
        let of = |numbers: &BTreeMap<String, Number>| Measured {
            numbers: numbers.clone(),
            figures: figures.clone(),
            seconds: Vec::new(),
        };
        let full = (self.tables == Mode::Full).then(|| of(&self.full));
        (full, of(&self.quick))
    }

    /// Reads `path`.
    ///
    /// # Errors
    ///
    /// The file is missing or not the report's JSON.
    pub fn read(path: &Path) -> Result<Self, StudyError> {
        let text = rild_structures::input::read_text(path)
            .map_err(|source| StudyError::Io { path: path.to_owned(), source })?;
        serde_json::from_str(&text).map_err(|e| StudyError::Io {
            path: path.to_owned(),
            source: std::io::Error::new(std::io::ErrorKind::InvalidData, e.to_string()),
        })
    }
}

/// The verdict of every graded row on `tables`' numbers.
pub fn verdicts(tables: &Measured) -> BTreeMap<String, Verdict> {
    claims()
        .into_iter()
        .filter(|c| c.band().is_some())
        .map(|c| {
            let v = c.verdict(tables.value(&c.id));
            (c.id, v)
        })
        .collect()
}

/// What `--check` finds wrong with the committed report besides its numbers: each verdict the
/// current bands give the committed numbers that differs from the committed verdict, and a
/// `validation.md` that differs from what the committed numbers render.
///
/// # Errors
///
/// `validation.md` cannot be read.
pub fn check_rendered(docs_dir: &Path, committed: &Committed) -> Result<Vec<String>, StudyError> {
    let (full, quick) = committed.measured(&docs_dir.join("figures"));
    let tables = full.as_ref().unwrap_or(&quick);
    let now = verdicts(tables);
    let mut problems = Vec::new();
    let ids: std::collections::BTreeSet<&String> = now.keys().chain(committed.verdicts.keys()).collect();
    for id in ids {
        let (was, is) = (committed.verdicts.get(id), now.get(id));
        if was != is {
            let word = |v: Option<&Verdict>| v.map_or("(no row)", |v| v.word());
            problems.push(format!("verdict of {id}: committed {}, now {}", word(was), word(is)));
        }
    }
    let path = docs_dir.join("validation.md");
    let text =
        std::fs::read_to_string(&path).map_err(|source| StudyError::Io { path: path.clone(), source })?;
    let rendered = render(full.as_ref(), &quick);
    if text != rendered {
        let line = text
            .lines()
            .zip(rendered.lines())
            .position(|(a, b)| a != b)
            .map_or_else(|| text.lines().count().min(rendered.lines().count()) + 1, |i| i + 1);
        problems.push(format!(
            "{} differs from what the committed numbers render (first at line {line}); rerun `cargo xtask report`",
            path.display()
        ));
    }
    Ok(problems)
}

/// A number that differs between the committed report and a recomputation.
#[derive(Clone, Debug, PartialEq)]
pub struct Difference {
    /// Its id.
    pub id: String,
    /// Study.
    pub study: String,
    /// Quantity.
    pub quantity: String,
    /// Committed value (NaN when the recomputation has a number the report lacks).
    pub committed: f64,
    /// Recomputed value (NaN when missing).
    pub recomputed: f64,
    /// The tolerance applied.
    pub tolerance: f64,
}

/// The check's tolerance for a committed value.
pub fn tolerance(committed: f64) -> f64 {
    (CHECK_RELATIVE * committed.abs()).max(CHECK_ABSOLUTE)
}

/// Compares `recomputed` with `committed`: every id in either, NaN equal to NaN.
pub fn compare(committed: &BTreeMap<String, Number>, recomputed: &Measured) -> Vec<Difference> {
    let mut out = Vec::new();
    let ids: std::collections::BTreeSet<&String> =
        committed.keys().chain(recomputed.numbers.keys()).collect();
    for id in ids {
        let a = committed.get(id);
        let b = recomputed.numbers.get(id);
        let (ca, cb) = (a.map_or(f64::NAN, |n| n.value), b.map_or(f64::NAN, |n| n.value));
        let tol = tolerance(ca);
        let same = match (a, b) {
            (Some(_), Some(_)) => (ca.is_nan() && cb.is_nan()) || (ca - cb).abs() <= tol || ca == cb,
            _ => false,
        };
        if !same {
            let n = a.or(b);
            out.push(Difference {
                id: id.clone(),
                study: n.map_or_else(String::new, |n| n.study.clone()),
                quantity: n.map_or_else(String::new, |n| n.quantity.clone()),
                committed: ca,
                recomputed: cb,
                tolerance: tol,
            });
        }
    }
    out
}

/// Writes `docs/validation.md`, `docs/validation.json` and the kept figures under `docs_dir`;
/// the tables show `full` when given, else `quick`.
///
/// # Errors
///
/// A failed write or a figure that cannot be read.
pub fn write(docs_dir: &Path, full: Option<&Measured>, quick: &Measured) -> Result<Vec<PathBuf>, StudyError> {
    let figures_dir = docs_dir.join("figures");
    rild_study_kit::outputs::create_dir(&figures_dir)?;
    let tables = full.unwrap_or(quick);
    // A study that did not write a figure the report names loses only that figure.
    let kept: Vec<Figure> = tables.figures.iter().filter(|f| f.source.is_file()).cloned().collect();
    let mut written = figures::copy(&kept, &figures_dir)?;
    let with_kept = |m: &Measured| Measured { figures: kept.clone(), ..m.clone() };
    let (full, quick) = (full.map(with_kept), with_kept(quick));
    let (full, quick) = (full.as_ref(), &quick);
    let committed = Committed::new(full, quick);
    let json = docs_dir.join("validation.json");
    rild_study_kit::outputs::write_json(&json, &committed)?;
    let md = docs_dir.join("validation.md");
    rild_study_kit::outputs::write_text(&md, &render(full, quick))?;
    written.push(json);
    written.push(md);
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn measured(pairs: &[(&str, f64)]) -> Measured {
        let mut m = Measured::default();
        for (id, v) in pairs {
            m.put(id, "q", "m", *v);
        }
        m
    }

    #[test]
    fn the_check_lists_changed_missing_and_new_numbers() {
        let committed = measured(&[("a/x", 1.0), ("a/y", 2.0), ("b/z", f64::NAN), ("b/gone", 3.0)]).numbers;
        let recomputed = measured(&[("a/x", 1.0 + 1e-9), ("a/y", 2.1), ("b/z", f64::NAN), ("b/new", 4.0)]);
        let d = compare(&committed, &recomputed);
        let ids: Vec<&str> = d.iter().map(|d| d.id.as_str()).collect();
        assert_eq!(ids, ["a/y", "b/gone", "b/new"]);
        assert_eq!(d[0].study, "a");
        assert!((d[0].tolerance - 2e-6).abs() < 1e-12);
        assert!(
            compare(&committed, &measured(&[("a/x", 1.0), ("a/y", 2.0), ("b/z", f64::NAN), ("b/gone", 3.0)]))
                .is_empty()
        );
    }

    #[test]
    fn a_changed_band_or_text_fails_the_check() {
        let dir = std::env::temp_dir().join(format!("rild-report-check-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let quick =
            measured(&[("modal/base-isolated-5story/f1", 0.2503), ("passive/template_slope", -4900.0)]);
        let mut committed = Committed::new(None, &quick);
        std::fs::write(dir.join("validation.md"), render(None, &quick)).unwrap();
        assert!(check_rendered(&dir, &committed).unwrap().is_empty());
        // A verdict committed under another band.
        committed.verdicts.insert("modal/base-isolated-5story/f1".to_owned(), Verdict::Partly);
        let problems = check_rendered(&dir, &committed).unwrap();
        assert_eq!(problems.len(), 1, "{problems:?}");
        assert!(problems[0].contains("modal/base-isolated-5story/f1"));
        // A hand edit of the report.
        committed.verdicts = verdicts(&quick);
        std::fs::write(dir.join("validation.md"), render(None, &quick).replace("reproduced", "partly"))
            .unwrap();
        assert_eq!(check_rendered(&dir, &committed).unwrap().len(), 1);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// Every row's number is in the committed report: an id that no study computes (a typo, a
    /// renamed quantity) would otherwise render as NaN and grade "not" silently.
    #[test]
    fn every_row_has_a_number_in_the_committed_report() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/validation.json");
        let committed = Committed::read(&path).unwrap();
        let (_, quick) = committed.measured(Path::new("figures"));
        assert_eq!(unmeasured(&quick), Vec::<String>::new());
        // One row's number removed is found, by its id.
        let mut less = quick.clone();
        let id = claims().into_iter().next().unwrap().id;
        less.numbers.remove(&id);
        assert_eq!(unmeasured(&less), vec![id]);
        // A number a note cites, removed, is found by the row and the cited id.
        let (row, cited) = claims()
            .into_iter()
            .find_map(|c| claim::references(&c.note).first().map(|r| (c.id.clone(), (*r).to_owned())))
            .expect("some note cites a number");
        let mut less = quick.clone();
        less.numbers.remove(&cited);
        assert!(unmeasured(&less).contains(&format!("{row}: note cites {cited}")), "{:?}", unmeasured(&less));
        // And the rendered note says so instead of inventing a number.
        assert!(render(None, &less).contains(&format!("{{{cited}: no number}}")));
    }

    #[test]
    fn every_claim_names_a_study_of_the_report() {
        for c in claims() {
            assert!(markdown::STUDIES.iter().any(|(s, _, _)| *s == c.study()), "{}", c.id);
        }
    }
}
