#![doc = include_str!("../README.md")]

pub mod actuator;
pub mod base_isolated;
pub mod benchmark;
pub mod config;
mod error;
pub mod figures;
pub mod inter_story;
pub mod metrics;
pub mod outputs;
pub mod overrides;
pub mod plot;
pub mod reference;
pub mod runner;
pub mod signals;
pub mod summary;
pub mod suspension;
pub mod timeseries;

pub use error::{StudyError, positive};
