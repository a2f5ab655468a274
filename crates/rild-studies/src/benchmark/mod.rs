//! The RTHS benchmark control problem (Silva, Gomez, Maghareh, Dyke, Spencer; MSSP 2020) as a
//! scenario (docs/rths.md, "The external check"; `cargo xtask rths benchmark`).
//!
//! - [`cases`]: the reference structures of cases 1–4 (`C` rebuilt from modal damping), the
//!   partition into the physical first story and the numerical rest, the El Centro record
//!   (read by `rild_structures::GroundMotion`).
//! - [`substructure`]: the numerical substructure on rild-structures' RK4 at 4096 Hz, its
//!   ground term on the reference mass.
//! - [`signals`]: the A/D and D/A converters (quantiser 2⁻¹⁸, saturation ±3.8, on the signal
//!   itself as the benchmark's code does) and Simulink-style band-limited white noise.
//! - [`controller`]: the sample controller (PI `2 + 95/s` on the phase-lead pre-filtered
//!   target, Tustin) and the project's compensators, tuned once from the nominal plant.
//! - [`problem`]: a case with its record, the purely numerical reference response and the
//!   perfect-tracking runs.
//! - [`simulation`]: the loop around [`rild_devices::BenchmarkPlant`], a
//!   [`rild_rths::fixed_step::FixedStepLoop`] with the actuator limits as
//!   [`rild_rths::interlock::Limits`].
//! - [`recording`]: the run's typed channels ([`rild_rths::channel::Channel`]) and outcome.
//! - [`criteria`]: the criteria J1 to J9.
//! - [`report`]: the sweep over cases, controllers, nominal and perturbed plants; tables and
//!   JSON.
//! - [`outputs`]: the sweep's figures and `timeseries.csv`.
//!
//! Known differences from the published Simulink implementation: the noise comes from a
//! ChaCha8 stream, not MATLAB's generator, so individual runs differ sample by sample (the
//! statistics do not); the plant is a zero-order-hold discretisation stepped at the loop rate
//! (exact for the held command) where Simulink integrates it with its own solver; the load-cell
//! force comes from the plant's exact state, not from numerically differentiating `x_m`.

pub mod cases;
pub mod controller;
pub mod criteria;
pub mod outputs;
pub mod problem;
pub mod recording;
pub mod report;
pub mod signals;
pub mod simulation;
pub mod study;
pub mod substructure;

pub use cases::{BuildingCase, Partition, el_centro};
pub use controller::{BenchmarkController, ControllerKind, ControllerRole, FeedForwardPi, SampleController};
pub use criteria::Criteria;
pub use problem::DT_S;
pub use problem::Problem;
pub use recording::Recording;
pub use report::{BenchmarkSummary, CaseResult, Failure, Spread, Sweep, SweepOptions, TrackingFloor, sweep};
pub use simulation::{BENCHMARK_LIMITS, BenchmarkLoop, LoopSettings};
pub use study::{Benchmark, BenchmarkOutcome, BenchmarkScenario};
