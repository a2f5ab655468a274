#![doc = include_str!("../README.md")]

pub mod channel;
pub mod compensator;
pub mod components;
mod error;
pub mod fixed_step;
pub mod hybrid;
pub mod interlock;
pub mod latency;
pub mod recorder;
pub mod sensor;
pub mod substructure;

pub use error::RthsError;
