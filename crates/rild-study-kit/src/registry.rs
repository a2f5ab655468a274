//! Studies by name: an [`Entry`] is a [`Study`] without its type, so that the command line, the
//! sweeps and Python list and run every study through one table (`rild_studies::REGISTRY`)
//! instead of a `match` each. What an entry does for every study: read its scenario file (or
//! the one given), apply the edits and overrides, validate, run, and print the effective
//! scenario.

use std::path::{Path, PathBuf};

use crate::StudyError;
use crate::overrides::apply;
use crate::scenario::{Scenario as _, read_scenario, scenario_to_ron};
use crate::study::{Context, Edits, Study, StudyOutcome};

/// What a caller asks of a study: its scenario file (default: the study's own) and the edits.
#[derive(Clone, Debug, Default)]
pub struct Invocation {
    /// Scenario file instead of the study's own.
    pub scenario: Option<PathBuf>,
    /// Edits applied to it.
    pub edits: Edits,
}

/// One study of a registry.
#[derive(Clone, Copy)]
pub struct Entry {
    /// [`Study::NAME`].
    pub name: &'static str,
    /// [`Study::DESCRIPTION`].
    pub description: &'static str,
    /// [`Study::PACED`].
    pub paced: bool,
    /// [`Study::SWEEPS`].
    pub sweeps: bool,
    default_scenario: fn() -> PathBuf,
    effective: fn(&Invocation) -> Result<String, StudyError>,
    run: fn(&Invocation, &Context<'_>) -> Result<StudyOutcome, StudyError>,
}

impl std::fmt::Debug for Entry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Entry").field("name", &self.name).finish_non_exhaustive()
    }
}

impl Entry {
    /// The entry of study `S`: the one line a registry needs.
    pub const fn of<S: Study>() -> Self {
        Self {
            name: S::NAME,
            description: S::DESCRIPTION,
            paced: S::PACED,
            sweeps: S::SWEEPS,
            default_scenario: S::default_scenario,
            effective: |invocation| scenario_to_ron(&edited::<S>(invocation)?),
            run: run::<S>,
        }
    }

    /// The scenario file shipped with the study.
    pub fn default_scenario(&self) -> PathBuf {
        (self.default_scenario)()
    }

    /// The effective scenario as RON (`--print-scenario`): the file with every edit applied, not
    /// yet validated (so that a scenario with a bad value can still be printed and mended).
    pub fn effective_scenario(&self, invocation: &Invocation) -> Result<String, StudyError> {
        (self.effective)(invocation)
    }

    /// Reads, edits, validates and runs the study.
    pub fn run(&self, invocation: &Invocation, ctx: &Context<'_>) -> Result<StudyOutcome, StudyError> {
        (self.run)(invocation, ctx)
    }
}

/// The scenario of study `S` that `invocation` describes, validated.
pub fn scenario<S: Study>(invocation: &Invocation) -> Result<S::Scenario, StudyError> {
    let scenario = edited::<S>(invocation)?;
    scenario.validate()?;
    Ok(scenario)
}

/// The scenario file with the edits and then the overrides applied.
fn edited<S: Study>(invocation: &Invocation) -> Result<S::Scenario, StudyError> {
    let default = S::default_scenario();
    let path: &Path = invocation.scenario.as_deref().unwrap_or(&default);
    let mut scenario: S::Scenario = read_scenario(path)?;
    S::edit(&mut scenario, &invocation.edits)?;
    apply(&scenario, &invocation.edits.overrides)
}

fn run<S: Study>(invocation: &Invocation, ctx: &Context<'_>) -> Result<StudyOutcome, StudyError> {
    StudyOutcome::of(&run_typed::<S>(&edited::<S>(invocation)?, ctx)?)
}

/// Runs study `S` on `scenario` after validating it, with its typed outcome: what the
/// validation report calls to read a study's findings.
pub fn run_typed<S: Study>(scenario: &S::Scenario, ctx: &Context<'_>) -> Result<S::Outcome, StudyError> {
    if ctx.options.paced.is_some() && !S::PACED {
        return Err(StudyError::Scenario {
            path: "--paced".into(),
            message: format!("study `{}` has no loop to pace against the wall clock", S::NAME),
        });
    }
    scenario.validate()?;
    let claimed = ctx.output.claim()?;
    let outcome = S::run(scenario, ctx);
    if outcome.is_err() {
        // A run refused inside `run` (a check that needs the loaded structure) leaves no empty
        // output folder behind.
        claimed.undo_if_unused(ctx.output.root());
    }
    outcome
}

/// The entry called `name`, or an error listing every name of `registry`.
pub fn find<'r>(registry: &'r [Entry], name: &str) -> Result<&'r Entry, StudyError> {
    registry.iter().find(|e| e.name == name).ok_or_else(|| StudyError::Scenario {
        path: "study".into(),
        message: format!(
            "unknown study `{name}`; choose from {}",
            registry.iter().map(|e| e.name).collect::<Vec<_>>().join(", ")
        ),
    })
}
