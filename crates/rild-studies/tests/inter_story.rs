//! The inter-story study on a short record: the scale that makes the reference drift a target
//! is found exactly, and the twenty dampers' force is twenty times the specimen's, both in
//! what the building feels and in what the study reports.

mod common;

use rild_dsp::Process as _;
use rild_rths::channel::Channel;
use rild_rths::fixed_step::{FixedStepLoop as _, Outcome};
use rild_rths::hybrid::SubstructureInput;
use rild_rths::substructure::LinearSubstructure;
use rild_studies::actuator::{self, ActuatorRthsConfig};
use rild_studies::config::ControllerSpec;
use rild_studies::inter_story::InterStory;
use rild_studies::signals::Signal;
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

/// Replays the building of `config` alone, fed the ground and `scale` times the force the
/// specimen's load cell read at each step, and returns its interface drift target.
fn replay(config: &ActuatorRthsConfig, ground: &[f64], measured: &[f64], scale: f64) -> Vec<f64> {
    let p = actuator::prepare(config).unwrap();
    let mut building =
        LinearSubstructure::new(&p.structure, &config.isolation_story, config.integrator, config.dt_s)
            .unwrap();
    ground
        .iter()
        .zip(measured)
        .map(|(&ag, &f)| {
            let input = SubstructureInput { ground_acceleration_m_per_s2: ag, specimen_force_n: scale * f };
            building.process(input).displacement_m
        })
        .collect()
}

#[test]
fn the_building_feels_and_the_summary_reports_twenty_dampers() {
    let mut config: ActuatorRthsConfig = read_scenario(&InterStory::default_scenario()).unwrap();
    assert_eq!(config.device_count, 20);
    config.controllers = vec![ControllerSpec::PassiveOff];
    let p = actuator::prepare(&config).unwrap();
    let mut ground = rild_study_kit::records::load_ground_motion("hachinohe-ns", 0.2, config.dt_s).unwrap();
    ground.truncate((6.0 / config.dt_s) as usize);
    let mut sim = actuator::build_loop(&config, &p, &ControllerSpec::PassiveOff, ground.len()).unwrap();
    assert_eq!(sim.run(&ground, |_| {}), Outcome::Completed);
    let recorder = sim.into_recorder();
    let measured = recorder.column(Channel::MeasuredForce).unwrap();
    let target = recorder.column(Channel::TargetDisplacement).unwrap();
    assert!(measured.iter().any(|f| f.abs() > 5e3), "the damper works");
    // The loop's building is the plain one driven by 20 × the measured force, to the bit (the
    // scaling is one multiplication either way); one damper's force gives another response.
    let twenty = replay(&config, &ground, &measured, 20.0);
    assert!(twenty.iter().zip(&target).all(|(a, b)| a.to_bits() == b.to_bits()), "20 × force fed back");
    let one = replay(&config, &ground, &measured, 1.0);
    let gap = one.iter().zip(&target).fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(gap > 1e-3 * rild_dsp::peak(&target).unwrap(), "{gap}");
    // The device force the study reports (its peak goes into summary.json) is twenty times the
    // specimen's, sample by sample.
    let specimen = recorder.column(Channel::SpecimenForce).unwrap();
    let signals = actuator::signals_of(&recorder, &p, config.device_count as f64);
    let reported = signals.get(Signal::DeviceForce);
    assert_eq!(reported.len(), specimen.len());
    assert!(reported.iter().zip(&specimen).all(|(r, f)| *r == 20.0 * f));
}
