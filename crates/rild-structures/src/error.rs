//! Errors of this crate. Every variant names what was wrong and, where there is one, the value.

use std::path::PathBuf;

/// Why a structure fixture could not be loaded or a model could not be built.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum StructureError {
    /// The file could not be read.
    #[error("{file}: cannot read: {source}")]
    Io {
        /// File that was being read.
        file: PathBuf,
        /// Underlying I/O error.
        source: std::io::Error,
    },
    /// The file is not valid RON for the schema.
    #[error("{file}: {message}")]
    Parse {
        /// File that was being parsed.
        file: PathBuf,
        /// Parser message including line and column.
        message: String,
    },
    /// A field holds an inadmissible value.
    #[error("{file}: field `{field}` = {value}: {reason}")]
    Invalid {
        /// File the value came from (`<memory>` for configs built in code).
        file: PathBuf,
        /// Field path, e.g. `model.stories[3].stiffness`.
        field: String,
        /// The offending value as written.
        value: String,
        /// What is required.
        reason: String,
    },
    /// No fixture of that name exists.
    #[error("unknown structure `{name}`; available: {available}")]
    UnknownName {
        /// Name asked for.
        name: String,
        /// Comma-separated list of fixture names.
        available: String,
    },
    /// A DOF, story or link label that the structure does not have.
    #[error("structure `{structure}` has no {what} `{label}`; it has: {available}")]
    UnknownLabel {
        /// Structure name.
        structure: String,
        /// `"story"`, `"floor"` or `"element"`.
        what: &'static str,
        /// Label asked for.
        label: String,
        /// Comma-separated admissible labels.
        available: String,
    },
    /// A numerical step (factorisation or eigen-decomposition) failed.
    #[error("{operation} failed for structure `{structure}`: {reason}")]
    Numerical {
        /// Structure name.
        structure: String,
        /// What was attempted.
        operation: &'static str,
        /// Why it failed.
        reason: String,
    },
}

/// Why an analysis, solver or integrator configuration was rejected.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum AnalysisError {
    /// A parameter is out of its admissible range.
    #[error("{parameter} = {value}: {reason}")]
    Parameter {
        /// Parameter name with unit suffix.
        parameter: &'static str,
        /// The offending value.
        value: f64,
        /// What is required.
        reason: &'static str,
    },
    /// An element, output or force input refers to something the structure lacks.
    #[error(transparent)]
    Structure(#[from] StructureError),
    /// The requested method cannot represent the given elements.
    #[error("{0}")]
    Unsupported(String),
    /// A matrix that must be invertible is singular (or numerically so).
    #[error("{what} is singular (pivot {pivot:e} at row {row})")]
    Singular {
        /// Which matrix.
        what: String,
        /// Row where elimination broke down.
        row: usize,
        /// Magnitude of the failing pivot.
        pivot: f64,
    },
    /// The signal is too short or otherwise unusable.
    #[error("{0}")]
    Signal(String),
    /// The inputs imply more memory than the budget allows (boxed, as in every error enum
    /// here: it carries its description and sizes, and would double the enum).
    #[error(transparent)]
    Budget(Box<crate::budget::BudgetExceeded>),
    /// The inputs imply more computation than the work budget allows.
    #[error(transparent)]
    Work(Box<crate::budget::WorkExceeded>),
}

impl From<crate::budget::BudgetExceeded> for AnalysisError {
    fn from(e: crate::budget::BudgetExceeded) -> Self {
        Self::Budget(Box::new(e))
    }
}

impl From<crate::budget::WorkExceeded> for AnalysisError {
    fn from(e: crate::budget::WorkExceeded) -> Self {
        Self::Work(Box::new(e))
    }
}

/// Why a ground-motion or excitation file could not be read or processed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RecordError {
    /// The file could not be read.
    #[error("{file}: cannot read: {source}")]
    Io {
        /// File being read.
        file: PathBuf,
        /// Underlying I/O error.
        source: std::io::Error,
    },
    /// A malformed line, value or header field.
    #[error("{file}:{line}: {message}")]
    Format {
        /// File being read.
        file: PathBuf,
        /// 1-based line number (0 when the problem concerns the whole file).
        line: usize,
        /// What is wrong, quoting the offending text or value.
        message: String,
    },
    /// No record of that name exists.
    #[error("unknown record `{name}`; available: {available}")]
    UnknownName {
        /// Name asked for.
        name: String,
        /// Comma-separated list of names.
        available: String,
    },
    /// A processing parameter is out of range.
    #[error("{parameter} = {value}: {reason}")]
    Parameter {
        /// Parameter name with unit suffix.
        parameter: &'static str,
        /// The offending value.
        value: f64,
        /// What is required.
        reason: &'static str,
    },
    /// A scale that is not finite or carries the record past its bound.
    #[error(
        "{parameter} = {scale:e}: record `{record}` scaled has sample {sample} = {value:e} m/s², beyond the {bound} m/s² (about 100 g) a record may reach",
        bound = crate::RECORD_MAX_ABS_M_PER_S2
    )]
    Scaled {
        /// Record name.
        record: String,
        /// Where the scale came from (`--scale`, `records[2].scale`).
        parameter: String,
        /// The scale.
        scale: f64,
        /// First sample past the bound.
        sample: usize,
        /// Its scaled value (m/s²).
        value: f64,
    },
    /// A filter from rild-dsp rejected its configuration.
    #[error("filter design: {0}")]
    Filter(#[from] rild_dsp::ConfigError),
    /// The record implies more memory than the budget allows.
    #[error(transparent)]
    Budget(Box<crate::budget::BudgetExceeded>),
}

impl From<crate::budget::BudgetExceeded> for RecordError {
    fn from(e: crate::budget::BudgetExceeded) -> Self {
        Self::Budget(Box::new(e))
    }
}
