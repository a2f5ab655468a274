//! The inter-story study on a short record: the scale that makes the reference drift a target
//! is found exactly, and the twenty dampers' force is twenty times the specimen's.

mod common;

use rild_studies::actuator::ActuatorRthsConfig;
use rild_studies::config::ControllerSpec;
use rild_studies::inter_story::InterStory;
use rild_study_kit::{Quiet, Study as _};
use rild_study_kit::{RecordChoice, read_scenario};

#[test]
fn a_record_scaled_to_a_reference_drift_and_twenty_dampers() {
    let dir = std::env::temp_dir().join(format!("rild-inter-story-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = common::record_prefix(&dir, "hachinohe-ns", 8.0);

    let mut config: ActuatorRthsConfig = read_scenario(&InterStory::default_scenario()).unwrap();
    assert_eq!(config.device_count, 20);
    config.records = vec![RecordChoice {
        name: path.display().to_string(),
        scale: 1.0,
        scale_to_reference_drift_m: Some(0.01),
        scale_to_reference_force_n: None,
        note: None,
        window_s: None,
    }];
    config.controllers = vec![ControllerSpec::PassiveOff];
    let options = common::RunOptions { out_dir: dir.join("out"), figures: false, paced: None };
    let results = common::run::<InterStory>(&config, &options, &Quiet).unwrap();
    let summary = &results[0].summary;
    assert_eq!(summary.scenario, "inter-story");
    // The reference is linear in the input, so the found scale hits the target to rounding.
    let reference = &summary.runs[0];
    assert!((reference.peak_drift_m - 0.01).abs() < 1e-12, "{}", reference.peak_drift_m);
    assert!(summary.scale > 0.0 && summary.scale < 1.0, "{}", summary.scale);
    // One passive-off damper resists with its 14 kN yield force plus viscous drag (well under
    // 40 kN at these drifts): twenty of them between 20 × 10 kN and 20 × 40 kN.
    let off = &summary.runs[1];
    assert!(off.peak_force_n > 2e5 && off.peak_force_n < 8e5, "{}", off.peak_force_n);
    assert!(off.stopped.is_none());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_record_scaled_to_a_reference_force() {
    let dir = std::env::temp_dir().join(format!("rild-inter-story-force-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = common::record_prefix(&dir, "hachinohe-ns", 8.0);
    let mut config: ActuatorRthsConfig = read_scenario(&InterStory::default_scenario()).unwrap();
    config.records = vec![RecordChoice {
        name: path.display().to_string(),
        scale: 1.0,
        scale_to_reference_drift_m: None,
        scale_to_reference_force_n: Some(1.5e5),
        note: None,
        window_s: None,
    }];
    config.controllers = vec![ControllerSpec::PassiveOff];
    let options = common::RunOptions { out_dir: dir.join("out"), figures: false, paced: None };
    let results = common::run::<InterStory>(&config, &options, &Quiet).unwrap();
    // The reference is linear in the input: the found scale puts its peak force on the target.
    let reference = &results[0].summary.runs[0];
    assert!((reference.peak_force_n / 1.5e5 - 1.0).abs() < 1e-12, "{}", reference.peak_force_n);
    // Both targets at once are refused, naming the field.
    config.records[0].scale_to_reference_drift_m = Some(0.01);
    let err = common::run::<InterStory>(&config, &options, &Quiet).unwrap_err().to_string();
    assert!(err.contains("scale_to_reference_force_n"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Issue 32 (c): the shipped long-period case keeps the ideal force within 80 % of the twenty
/// 200 kN dampers' combined rating, so its rows measure control rather than saturation.
#[test]
fn the_long_period_case_keeps_the_ideal_force_within_80_percent_of_capacity() {
    let config: ActuatorRthsConfig = read_scenario(&InterStory::default_scenario()).unwrap();
    let long = config.records.iter().find(|r| r.name.starts_with("SUBSTITUTE")).unwrap();
    let capacity_n = config.device_count as f64 * 200e3;
    let target = long.scale_to_reference_force_n.expect("scaled to an ideal peak force");
    assert!(long.scale_to_reference_drift_m.is_none());
    assert!(target <= 0.8 * capacity_n + 1e-6, "{target} N of {capacity_n} N");
    // The semi-active bounds run on it too.
    assert!(config.controllers.iter().any(|c| matches!(c, ControllerSpec::SemiActiveBound { .. })));
}
