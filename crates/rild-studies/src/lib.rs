#![doc = include_str!("../README.md")]

pub mod actuator;
pub mod background;
pub mod base_isolated;
pub mod benchmark;
pub mod case;
pub mod cfb_decay;
pub mod config;
pub mod engineering;
pub mod estimator_sensitivity;
pub mod experiment;
pub mod figures;
pub mod inter_story;
pub mod metrics;
pub mod opensees_site;
pub mod outrigger;
pub mod prototype_calibration;
pub mod reference;
mod registry;
pub mod runner;
pub mod shake_table;
pub mod shake_table_inter_story;
pub mod shake_table_specimen;
pub mod signals;
pub mod summary;
pub mod suspension;
pub mod sweep;
pub mod timeseries;
pub mod tracking_quality;

pub use registry::REGISTRY;
pub use rild_study_kit::{MIN_LOOP_DT_S, StudyError, loop_step, positive};
