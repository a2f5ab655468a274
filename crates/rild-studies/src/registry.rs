//! Every study, by name: the table the command line (`cargo xtask run`), sweeps, Python and
//! the validation report iterate. Adding a study is a scenario file, a module and one line here.

use rild_study_kit::Entry;

use crate::background::causal_models::CausalModels;
use crate::background::damping_types::DampingTypes;
use crate::background::inerter::InerterRild;
use crate::background::nonlinear_isolation::NonlinearIsolation;
use crate::background::passive::Passive;
use crate::base_isolated::BaseIsolated;
use crate::benchmark::Benchmark;
use crate::cfb_decay::CfbDecay;
use crate::estimator_sensitivity::EstimatorSensitivity;
use crate::inter_story::InterStory;
use crate::outrigger::Outrigger;
use crate::prototype_calibration::PrototypeCalibration;
use crate::shake_table_inter_story::ShakeTableInterStory;
use crate::shake_table_specimen::ShakeTableSpecimen;
use crate::suspension::Suspension;

/// Every study, in the order `cargo xtask run --list` shows them: the source's hybrid
/// simulations, its numerical studies, the benchmark, the background studies, those beyond the
/// source, and the smallest study, the one to copy.
pub static REGISTRY: &[Entry] = &[
    Entry::of::<BaseIsolated>(),
    Entry::of::<InterStory>(),
    Entry::of::<ShakeTableSpecimen>(),
    Entry::of::<ShakeTableInterStory>(),
    Entry::of::<PrototypeCalibration>(),
    Entry::of::<EstimatorSensitivity>(),
    Entry::of::<Suspension>(),
    Entry::of::<Benchmark>(),
    Entry::of::<Passive>(),
    Entry::of::<DampingTypes>(),
    Entry::of::<CausalModels>(),
    Entry::of::<InerterRild>(),
    Entry::of::<NonlinearIsolation>(),
    Entry::of::<Outrigger>(),
    Entry::of::<CfbDecay>(),
];
