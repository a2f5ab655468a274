//! The one shape of a study: a type with a name, a one-line description, a scenario type and a
//! `run` that reads the scenario, reports through the [`Context`]'s observer and writes its
//! files only into folders the context stages. Everything else a study gets from the registry
//! ([`crate::registry`]): its scenario file, `--set`, `--print-scenario`, `scenario.ron` reruns,
//! the command line, Python and sweeps.

use std::path::{Path, PathBuf};

use rild_rths::fixed_step::Pacing;
use serde_json::Value;

use crate::progress::Observer;
use crate::records::RecordChoice;
use crate::scenario::Scenario;
use crate::staging::StagedDir;
use crate::{StudyError, overrides::Override};

/// A study. Adding one is a scenario file (`fixtures/scenarios/<NAME>.ron`), a module with a
/// type implementing this trait, and one line in the studies' registry.
pub trait Study: 'static {
    /// Name on the command line, of the default scenario file and of the output folder.
    const NAME: &'static str;
    /// One line saying what the study shows (`cargo xtask run --list`, `rild.studies()`).
    const DESCRIPTION: &'static str;
    /// Whether `--paced` (against the wall clock) means anything for this study.
    const PACED: bool = false;
    /// Whether a sweep can run it: each run one record at one scale under one controller
    /// (the shorthand edits), its outcome one [`Outcome::sweep_row`].
    const SWEEPS: bool = false;

    /// Its settings, as its scenario file holds them.
    type Scenario: Scenario;
    /// What a run returns to its caller: the command line and Python see it through
    /// [`Outcome`], the validation report reads its typed findings directly.
    type Outcome: Outcome;

    /// The scenario file shipped with the toolkit.
    fn default_scenario() -> PathBuf {
        rild_structures::fixtures_dir().join("scenarios").join(format!("{}.ron", Self::NAME))
    }

    /// Applies the command line's shorthand edits (records, controllers, `η`, step,
    /// compensator) before the `--set` overrides. By default a study takes none of them and
    /// refuses each by name; `--set` still reaches every field.
    fn edit(_scenario: &mut Self::Scenario, edits: &Edits) -> Result<(), StudyError> {
        edits.refuse_shorthands(Self::NAME)
    }

    /// Runs the study on a validated scenario.
    fn run(scenario: &Self::Scenario, ctx: &Context<'_>) -> Result<Self::Outcome, StudyError>;
}

/// What a study's run hands back, seen without its type.
pub trait Outcome {
    /// What `--json` prints, as pretty JSON text in the summary's own field order: the study's
    /// `summary.json` content (an array of them for studies with one folder per record).
    fn json(&self) -> Result<String, StudyError>;
    /// The folders written, in order.
    fn folders(&self) -> Vec<PathBuf>;
    /// The cells of a sweep's row, for studies a sweep can run (one record, one controller).
    fn sweep_row(&self) -> Option<SweepRow> {
        None
    }
}

/// A study's cells of a sweep row: the run's parameters as the study resolved them (scale, `η`,
/// controller), then its metrics. The sweep adds the run's id, study, record, overrides and
/// wall time around them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SweepRow {
    /// The resolved parameters, in column order.
    pub parameters: Vec<(String, Value)>,
    /// The metrics, in column order.
    pub metrics: Vec<(String, Value)>,
}

/// What a study that writes one folder produced: its summary (what `--json` prints) and the
/// folder.
#[derive(Clone, Debug)]
pub struct FolderOutcome<T> {
    /// The study's summary, as its `summary.json` holds it.
    pub summary: T,
    /// The folder written.
    pub folder: PathBuf,
}

impl<T: serde::Serialize> Outcome for FolderOutcome<T> {
    fn json(&self) -> Result<String, StudyError> {
        pretty_json(&self.summary)
    }

    fn folders(&self) -> Vec<PathBuf> {
        vec![self.folder.clone()]
    }
}

impl Context<'_> {
    /// Runs `body` into the staged output root and commits it: for a study that writes one
    /// folder. `body` returns the summary and the text to report once the folder is in place.
    pub fn in_one_folder<T>(
        &self,
        body: impl FnOnce(&Path) -> Result<(T, String), StudyError>,
    ) -> Result<FolderOutcome<T>, StudyError> {
        let staged = self.output.stage("")?;
        let (summary, text) = body(staged.path())?;
        let folder = staged.commit()?;
        self.observer.report(&text);
        Ok(FolderOutcome { summary, folder })
    }
}

/// `value` as pretty JSON text.
pub fn pretty_json<T: serde::Serialize + ?Sized>(value: &T) -> Result<String, StudyError> {
    serde_json::to_string_pretty(value)
        .map_err(|e| StudyError::Scenario { path: "summary".into(), message: e.to_string() })
}

/// A finished run without its type: what the command line prints and Python returns.
#[derive(Clone, Debug)]
pub struct StudyOutcome {
    /// [`Outcome::json`].
    pub json: String,
    /// [`Outcome::folders`].
    pub folders: Vec<PathBuf>,
    /// [`Outcome::sweep_row`].
    pub sweep_row: Option<SweepRow>,
}

impl StudyOutcome {
    /// From a study's own outcome.
    pub fn of(outcome: &dyn Outcome) -> Result<Self, StudyError> {
        Ok(Self { json: outcome.json()?, folders: outcome.folders(), sweep_row: outcome.sweep_row() })
    }
}

/// Options of one invocation, the same for every study.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// Whether to draw the SVG figures.
    pub figures: bool,
    /// Run against the wall clock at the loop rate, waiting as this says, and report step
    /// latencies (studies with [`Study::PACED`]); `None` runs as fast as possible.
    pub paced: Option<Pacing>,
}

/// Where a study writes: a root folder below which every folder is staged
/// ([`StagedDir`]: written under a hidden sibling and renamed into place when complete), the
/// only way a study's files reach the disk.
///
/// Each folder is staged at most once per run: two cases that would write the same folder (a
/// record listed twice, two scales that round to the same percent) are refused by name
/// instead of the second replacing the first.
#[derive(Clone, Debug)]
pub struct Output {
    root: PathBuf,
    staged: std::sync::Arc<std::sync::Mutex<std::collections::BTreeSet<PathBuf>>>,
}

impl Output {
    /// Outputs below `root`.
    pub fn new(root: impl Into<PathBuf>) -> Self {
        Self { root: root.into(), staged: std::sync::Arc::default() }
    }

    /// Creates the root with the marker file, or accepts it when an earlier run wrote it;
    /// refuses anything else there ([`crate::staging::check_destination`]). Called before
    /// anything runs.
    pub fn claim(&self) -> Result<crate::staging::Claimed, StudyError> {
        crate::staging::claim_folder(&self.root)
    }

    /// The root folder.
    pub fn root(&self) -> &Path {
        &self.root
    }

    /// Stages the folder `relative` below the root (the root itself when empty).
    pub fn stage(&self, relative: impl AsRef<Path>) -> Result<StagedDir, StudyError> {
        let relative = relative.as_ref();
        let destination =
            if relative.as_os_str().is_empty() { self.root.clone() } else { self.root.join(relative) };
        let fresh = self.staged.lock().map_or(true, |mut set| set.insert(destination.clone()));
        if !fresh {
            return Err(StudyError::Output {
                path: destination,
                message: "two cases of this run would write this folder (a record listed twice, or scales that round to the same percent); make each case's record or scale distinct".into(),
            });
        }
        StagedDir::create(&destination)
    }

    /// Outputs below `relative` (a variant's subfolder), sharing this root's record of the
    /// folders staged.
    #[must_use]
    pub fn child(&self, relative: impl AsRef<Path>) -> Self {
        Self { root: self.root.join(relative), staged: std::sync::Arc::clone(&self.staged) }
    }

    /// Fails, naming the folder, when nothing can be written below the root: checked before
    /// anything is simulated.
    pub fn check_writable(&self) -> Result<(), StudyError> {
        drop(StagedDir::create(&self.root.join("probe"))?);
        Ok(())
    }
}

/// What a study's run receives besides its scenario.
#[derive(Clone, Copy)]
pub struct Context<'a> {
    /// Progress and text.
    pub observer: &'a dyn Observer,
    /// Where the files go.
    pub output: &'a Output,
    /// Figures, pacing.
    pub options: &'a RunOptions,
}

impl std::fmt::Debug for Context<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Context").field("output", self.output).field("options", self.options).finish()
    }
}

/// The command line's and Python's shorthand edits of a scenario, applied in this order
/// (records, controllers, `η`, step, compensator) by [`Study::edit`], then the overrides by the
/// registry, so an override still reaches any field.
#[derive(Clone, Debug, Default)]
pub struct Edits {
    /// Replaces the records.
    pub records: Option<Vec<RecordChoice>>,
    /// Replaces the controllers, by name (the scenario's own or the built-in ones).
    pub controllers: Option<Vec<String>>,
    /// Sets the loss factor `η`.
    pub loss_factor: Option<f64>,
    /// Sets the loop step (s).
    pub dt_s: Option<f64>,
    /// Sets the transfer system's compensator: its name and delay (ms).
    pub compensator: Option<(String, f64)>,
    /// `path=value` overrides of any scenario field.
    pub overrides: Vec<Override>,
}

impl Edits {
    /// A record by name or path at `scale`, with none of the optional display settings.
    pub fn record(name: &str, scale: f64) -> RecordChoice {
        RecordChoice {
            name: name.to_owned(),
            scale,
            scale_to_reference_drift_m: None,
            scale_to_reference_force_n: None,
            note: None,
            window_s: None,
        }
    }

    /// Refuses, naming the study and the flag, any shorthand edit (for studies without records,
    /// controllers, `η`, step or compensator of that shape).
    pub fn refuse_shorthands(&self, study: &str) -> Result<(), StudyError> {
        let given = [
            ("--record", self.records.is_some()),
            ("--controller", self.controllers.is_some()),
            ("--eta", self.loss_factor.is_some()),
            ("--dt", self.dt_s.is_some()),
            ("--compensator", self.compensator.is_some()),
        ];
        match given.iter().find(|(_, set)| *set) {
            Some((flag, _)) => Err(StudyError::Scenario {
                path: flag.into(),
                message: format!(
                    "study `{study}` takes no {flag}; `--set path=value` reaches every field of its scenario (`--print-scenario` lists them)"
                ),
            }),
            None => Ok(()),
        }
    }
}
