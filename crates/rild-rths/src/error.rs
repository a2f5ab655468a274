//! Errors of building and running a hybrid simulation.

use std::path::PathBuf;

/// Why a hybrid simulation could not be built or its outputs written. A run that an
/// interlock stops is not an error: it ends with a [`crate::interlock::Trip`] and keeps its data.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RthsError {
    /// A parameter is outside its admissible range.
    #[error("{parameter} = {value}: {reason}")]
    Parameter {
        /// Parameter name as in the scenario file.
        parameter: &'static str,
        /// The offending value.
        value: f64,
        /// What is required.
        reason: &'static str,
    },
    /// A scenario file could not be read or parsed.
    #[error("{path}: {message}")]
    Scenario {
        /// The file.
        path: PathBuf,
        /// What is wrong, with line and field where the parser knows them.
        message: String,
    },
    /// A component could not be built.
    #[error("{component}: {message}")]
    Component {
        /// Which component (e.g. `"controller"`, `"specimen"`).
        component: &'static str,
        /// The component's own error text.
        message: String,
    },
    /// A structure label was not found.
    #[error("{context}: {source}")]
    Structure {
        /// What was being looked up.
        context: &'static str,
        /// The structure's error.
        #[source]
        source: rild_structures::StructureError,
    },
    /// An integrator could not be built for the structure.
    #[error("{context}: {source}")]
    Analysis {
        /// Which component.
        context: &'static str,
        /// The integrator's error.
        #[source]
        source: rild_structures::AnalysisError,
    },
    /// A filter refused its parameters.
    #[error("{context}: {source}")]
    Filter {
        /// Which filter and parameter (`sensor conditioning lowpass_hz`).
        context: &'static str,
        /// The DSP crate's error, with the value.
        #[source]
        source: rild_dsp::ConfigError,
    },
    /// The exchange with OpenSees' adapter element failed.
    #[error("OpenSees adapter: {0}")]
    Adapter(#[from] crate::adapter::AdapterError),
    /// Writing outputs failed.
    #[error("writing {path}: {source}")]
    Io {
        /// The file being written.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The inputs imply more memory than the budget allows (boxed: it carries the sizes and
    /// their description, and every `Result` of the crate carries this enum).
    #[error(transparent)]
    Budget(Box<rild_structures::budget::BudgetExceeded>),
}

impl From<rild_structures::budget::BudgetExceeded> for RthsError {
    fn from(e: rild_structures::budget::BudgetExceeded) -> Self {
        Self::Budget(Box::new(e))
    }
}
