#![doc = include_str!("../README.md")]
#![no_std]
// No panic may be reachable from `process`: the crate's own code never unwraps, indexes out of
// bounds or panics explicitly (tests may).
#![cfg_attr(
    not(test),
    deny(
        clippy::unwrap_used,
        clippy::expect_used,
        clippy::panic,
        clippy::indexing_slicing,
        clippy::unreachable,
        clippy::todo,
        clippy::unimplemented
    )
)]

mod adaptive;
mod cfb;
mod error;
mod kalman;
mod lag_aware;
mod laws;
mod linalg;
mod mcfb;
mod measurement;
mod quarter_car;
mod resonator;
mod tracking;

pub use adaptive::{
    AdaptiveCfb, AdaptiveCfbConfig, EstimateStatus, FrequencyEstimator, UpdateSchedule, WarmUp,
    vd_error_bound,
};
pub use cfb::{Cfb, CfbConfig};
pub use error::ControlError;
pub use kalman::{KalmanDesign, QuarterCarKalman, QuarterCarKalmanConfig};
pub use lag_aware::{DesiredForceCommand, LagAwareTracking, LagAwareTrackingConfig, MrDamperModel};
pub use laws::{
    Groundhook, GroundhookConfig, Hybrid, HybridConfig, Mhf, MhfConfig, Skyhook, SkyhookConfig, Uncontrolled,
    Viscous, ViscousConfig,
};
pub use mcfb::{Mcfb, McfbConfig};
pub use measurement::{Controller, Measurement, Needs, clip_to_dissipative};
pub use quarter_car::{QuarterCarConfig, QuarterCarModes};
pub use resonator::RESONATOR_DAMPING_RATIO;
pub use tracking::{
    ClippedOptimal, ClippedOptimalConfig, CommandUnit, ConstantCommand, ConstantCommandConfig,
    MrVoltageInverse, MrVoltageInverseConfig, OverdrivenClipped, OverdrivenClippedConfig, TrackingInput,
    TrackingLaw,
};
