//! Scenario files: what a study's settings must offer ([`Scenario`]), reading them (RON, strict:
//! the scenario types refuse unknown fields) and writing them back in the files' own syntax, so
//! that `--print-scenario` and the `scenario.ron` each output folder keeps read back to the same
//! value.

use std::path::Path;

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::StudyError;

/// A study's scenario: a serde struct in physical units (unit-suffixed field names) that a RON
/// file holds and `--set path=value` edits, with one check of every value before anything runs.
pub trait Scenario: Serialize + DeserializeOwned + Clone + Send + Sync {
    /// Checks every value a run depends on, naming the field; nothing is built or written before.
    fn validate(&self) -> Result<(), StudyError>;
}

/// Reads a scenario file, naming the file and the parser's line and field on error.
pub fn read_scenario<T: DeserializeOwned>(path: &Path) -> Result<T, StudyError> {
    let text = rild_structures::input::read_text(path)
        .map_err(|source| StudyError::Io { path: path.to_owned(), source })?;
    ron::from_str(&text).map_err(|e| StudyError::Scenario { path: path.to_owned(), message: e.to_string() })
}

/// A scenario as RON, in the files' own syntax (for `--print-scenario` and the `scenario.ron`
/// each output folder keeps: the effective settings, which read back to the same value).
pub fn scenario_to_ron<T: Serialize>(config: &T) -> Result<String, StudyError> {
    let pretty = ron::ser::PrettyConfig::new().struct_names(false).indentor("    ".to_owned());
    ron::ser::to_string_pretty(config, pretty)
        .map_err(|e| StudyError::Scenario { path: "scenario".into(), message: e.to_string() })
}
