//! The structural studies by name, with the edits a caller makes to a scenario before a run
//! (records, controllers, `η`, `path=value` overrides): what `cargo xtask sweep`, the Python
//! package's `rild.run` and the Dask sweep share, so one set of edits means the same run
//! everywhere.

use std::path::Path;

use crate::StudyError;
use crate::base_isolated::BaseIsolated;
use crate::config::{ControllerSpec, RecordChoice, read_scenario};
use crate::experiment::Experiment;
use crate::inter_story::InterStory;
use crate::overrides::{Override, apply};
use crate::runner::{self, Observer, RecordResult, RunOptions, Study};
use crate::shake_table_inter_story::ShakeTableInterStory;
use crate::shake_table_specimen::ShakeTableSpecimen;

/// The studies [`run_named`] knows.
pub const STUDIES: [&str; 4] =
    [BaseIsolated::NAME, InterStory::NAME, ShakeTableSpecimen::NAME, ShakeTableInterStory::NAME];

/// Changes to a study's scenario file, applied in this order: records, controllers, `η`, then
/// the overrides (so an override can still reach any field).
#[derive(Clone, Debug, Default)]
pub struct Edits {
    /// Replaces the records.
    pub records: Option<Vec<RecordChoice>>,
    /// Replaces the controllers, by name (the scenario's own or the built-in ones).
    pub controllers: Option<Vec<String>>,
    /// Sets the loss factor `η`.
    pub loss_factor: Option<f64>,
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
            note: None,
            window_s: None,
        }
    }
}

/// What a named run produced.
#[derive(Debug)]
pub struct NamedRun {
    /// Each record's summary and output folder.
    pub results: Vec<RecordResult>,
    /// The effective loss factor.
    pub loss_factor: f64,
    /// Label of the roof DOF, whose floor peaks a sweep row reports.
    pub roof_floor: String,
}

/// Runs the study called `study` on its scenario file (or `scenario`) with `edits`.
pub fn run_named(
    study: &str,
    scenario: Option<&Path>,
    edits: &Edits,
    options: &RunOptions,
    observer: &dyn Observer,
) -> Result<NamedRun, StudyError> {
    match study {
        BaseIsolated::NAME => run_edited::<BaseIsolated>(scenario, edits, options, observer),
        InterStory::NAME => run_edited::<InterStory>(scenario, edits, options, observer),
        ShakeTableSpecimen::NAME => run_edited::<ShakeTableSpecimen>(scenario, edits, options, observer),
        ShakeTableInterStory::NAME => run_edited::<ShakeTableInterStory>(scenario, edits, options, observer),
        other => Err(StudyError::Scenario {
            path: "study".into(),
            message: format!("unknown study `{other}`; choose from {}", STUDIES.join(", ")),
        }),
    }
}

/// The scenario of study `S` with `edits` applied.
pub fn edited_config<S: Study>(scenario: Option<&Path>, edits: &Edits) -> Result<S::Config, StudyError> {
    let default = S::default_scenario();
    let mut config: S::Config = read_scenario(scenario.unwrap_or(default.as_path()))?;
    if let Some(records) = &edits.records {
        config.set_records(records.clone());
    }
    if let Some(names) = &edits.controllers {
        let configured = config.controllers().to_vec();
        let controllers =
            names.iter().map(|c| ControllerSpec::parse(c, &configured)).collect::<Result<_, _>>()?;
        config.set_controllers(controllers);
    }
    if let Some(eta) = edits.loss_factor {
        config.set_loss_factor(eta);
    }
    apply(&config, &edits.overrides)
}

fn run_edited<S: Study>(
    scenario: Option<&Path>,
    edits: &Edits,
    options: &RunOptions,
    observer: &dyn Observer,
) -> Result<NamedRun, StudyError> {
    let config = edited_config::<S>(scenario, edits)?;
    config.validate()?;
    let prepared = config.prepare()?;
    let roof_floor = prepared.structure.dof_labels().get(prepared.roof).cloned().unwrap_or_default();
    let results = runner::run::<S>(&config, options, observer)?;
    Ok(NamedRun { results, loss_factor: config.loss_factor(), roof_floor })
}
