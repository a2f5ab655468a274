#![doc = include_str!("../README.md")]

pub mod base_isolated;
pub mod benchmark;
pub mod overrides;
pub mod plot;
pub mod summary;
