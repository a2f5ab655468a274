#![doc = include_str!("../README.md")]

pub mod base_isolated;
pub mod benchmark;
pub mod compensator;
pub mod components;
mod error;
pub mod hybrid;
pub mod interlock;
pub mod latency;
pub mod overrides;
pub mod plot;
pub mod recorder;
pub mod sensor;
pub mod substructure;
pub mod summary;

pub use error::RthsError;
