//! Errors of reading, building and running a study. Each variant keeps the typed error of the
//! crate it came from as its source and adds what the study was doing (the file, the field,
//! the component), so a message names both.

use std::path::PathBuf;

/// Why a study could not run or write its outputs. A run that an interlock stops is not an
/// error: its row reports the trip and keeps its data.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum StudyError {
    /// A scenario value is outside its admissible range.
    #[error("{parameter} = {}: {reason}", readable(*value))]
    Parameter {
        /// Field path as in the scenario file (`records[1].scale`).
        parameter: String,
        /// The offending value.
        value: f64,
        /// What is required.
        reason: String,
    },
    /// A scenario file could not be read or parsed.
    #[error("{path}: {message}")]
    Scenario {
        /// The file.
        path: PathBuf,
        /// What is wrong, with line and field where the parser knows them.
        message: String,
    },
    /// The runtime refused a component (loop, substructure, compensator).
    #[error(transparent)]
    Runtime(Box<rild_rths::RthsError>),
    /// A structure fixture could not be loaded or a label was not found.
    #[error("{context}: {source}")]
    Structure {
        /// What was being looked up.
        context: String,
        /// The structure's own error.
        #[source]
        source: rild_structures::StructureError,
    },
    /// A record could not be loaded or resampled.
    #[error("record {record}: {source}")]
    Record {
        /// Record name or path.
        record: String,
        /// The reader's error.
        #[source]
        source: rild_structures::RecordError,
    },
    /// A frequency-domain or modal analysis failed.
    #[error("{context}: {source}")]
    Analysis {
        /// Which analysis.
        context: &'static str,
        /// The solver's error.
        #[source]
        source: rild_structures::AnalysisError,
    },
    /// A controller or tracking law refused its configuration.
    #[error("{component}: {source}")]
    Control {
        /// Which component (`controller cfb`, `tracking law`).
        component: String,
        /// The controller crate's error.
        #[source]
        source: rild_control::ControlError,
    },
    /// A device, plant or sensor refused its configuration.
    #[error("{component}: {source}")]
    Device {
        /// Which component (`damper`, `actuator`, `sensors.force`).
        component: &'static str,
        /// The device crate's error.
        #[source]
        source: rild_devices::Error,
    },
    /// An offline signal tool (CWT, delay estimate) refused its input.
    #[error("{context}: {source}")]
    Signal {
        /// Which tool.
        context: &'static str,
        /// The DSP crate's error.
        #[source]
        source: rild_dsp::ConfigError,
    },
    /// The inputs imply more memory than the budget allows (boxed, as in the other crates).
    #[error(transparent)]
    Budget(Box<rild_structures::budget::BudgetExceeded>),
    /// The run was interrupted (SIGINT/SIGTERM); what was computed is in `out_dir`, marked
    /// incomplete.
    #[error(
        "interrupted at t = {stopped_at_s} s of {record}; the partial outputs are in {out_dir} (summary.json has \"complete\": false)"
    )]
    Interrupted {
        /// The record being run.
        record: String,
        /// The furthest simulated time an interrupted case reached (s).
        stopped_at_s: f64,
        /// The folder holding what was computed.
        out_dir: PathBuf,
    },
    /// Reading or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// An output path this program may not write: it exists and is not a folder an earlier run
    /// wrote (no marker file), or two cases of one run would write the same folder.
    #[error("output {path}: {message}")]
    Output {
        /// The path.
        path: PathBuf,
        /// What it is and why it is refused.
        message: String,
    },
}

impl From<rild_rths::RthsError> for StudyError {
    fn from(error: rild_rths::RthsError) -> Self {
        Self::Runtime(Box::new(error))
    }
}

/// `value` as Rust prints it, or in exponent form where that runs past 24 characters
/// (`1e300`, not a 301-digit decimal; `4000000000` and `0.0000001` stay as they are).
pub fn readable(value: f64) -> String {
    let plain = format!("{value}");
    if plain.len() > 24 { format!("{value:e}") } else { plain }
}

impl StudyError {
    /// A [`StudyError::Parameter`].
    pub fn parameter(parameter: impl Into<String>, value: f64, reason: impl Into<String>) -> Self {
        Self::Parameter { parameter: parameter.into(), value, reason: reason.into() }
    }
}

/// Shortest loop step a study accepts (s): 100 kHz, ten times the fastest RTHS controllers
/// (10 kHz); nothing in the devices' dynamics (lags of 1–50 ms) is resolved better below it.
pub const MIN_LOOP_DT_S: f64 = 1e-5;

/// Checks a loop step against [`MIN_LOOP_DT_S`] and `max_s`, naming the field.
pub fn loop_step(value: f64, max_s: f64, why_max: &str) -> Result<(), StudyError> {
    positive("dt_s", value)?;
    if value < MIN_LOOP_DT_S {
        return Err(StudyError::parameter(
            "dt_s",
            value,
            "must be at least 1e-5 s (100 kHz): ten times the fastest RTHS loops, and far below any lag of the devices",
        ));
    }
    if value > max_s {
        return Err(StudyError::parameter("dt_s", value, format!("must be at most {max_s} s: {why_max}")));
    }
    Ok(())
}

/// Checks that `value` is finite and positive, naming the field.
pub fn positive(parameter: &str, value: f64) -> Result<(), StudyError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(StudyError::parameter(parameter, value, "must be finite and positive"))
    }
}

impl From<rild_structures::budget::BudgetExceeded> for StudyError {
    fn from(e: rild_structures::budget::BudgetExceeded) -> Self {
        Self::Budget(Box::new(e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn huge_and_tiny_values_print_in_exponent_form_and_ordinary_ones_as_written() {
        let e = |v: f64| StudyError::parameter("model.stories[0].mass", v, "too large").to_string();
        assert_eq!(e(1e300), "model.stories[0].mass = 1e300: too large");
        assert_eq!(e(-2.5e-300), "model.stories[0].mass = -2.5e-300: too large");
        assert_eq!(e(4_000_000_000.0), "model.stories[0].mass = 4000000000: too large");
        assert_eq!(e(1e-7), "model.stories[0].mass = 0.0000001: too large");
        assert_eq!(e(f64::NAN), "model.stories[0].mass = NaN: too large");
        assert_eq!(e(f64::INFINITY), "model.stories[0].mass = inf: too large");
    }
}
