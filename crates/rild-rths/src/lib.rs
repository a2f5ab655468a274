#![doc = include_str!("../README.md")]

mod actuator_checks;
pub mod adapter;
pub mod channel;
pub mod compensator;
pub mod components;
pub mod controlled;
pub mod element;
mod error;
pub mod fault;
pub mod fixed_step;
pub mod hybrid;
pub mod inf_or_number;
pub mod interlock;
pub mod interrupt;
pub mod latency;
pub mod numerical;
pub mod recorder;
pub mod sensor;
pub mod shake_table;
pub mod substructure;
pub mod table;
mod table_checks;
#[cfg(test)]
mod test_values;

pub use error::RthsError;
