#![doc = include_str!("../README.md")]

pub mod actuator;
pub mod background;
pub mod base_isolated;
pub mod benchmark;
pub mod columns_io;
pub mod config;
mod error;
pub mod estimator_sensitivity;
pub mod experiment;
pub mod figures;
pub mod inter_story;
pub mod metrics;
pub mod named;
pub mod opensees_site;
pub mod outputs;
pub mod overrides;
pub mod parallel;
pub mod plot;
pub mod prototype_calibration;
pub mod reference;
pub mod report;
pub mod runner;
pub mod shake_table;
pub mod shake_table_inter_story;
pub mod shake_table_specimen;
pub mod signals;
pub mod staging;
pub mod summary;
pub mod suspension;
pub mod sweep;
pub mod timeseries;
pub mod tracking_quality;

pub use error::{MIN_LOOP_DT_S, StudyError, loop_step, positive};
