//! The base-isolated study end to end on a short record: every output file is written, and
//! `summary.json` carries the shared schema's names.

mod common;

use rild_studies::actuator::ActuatorRthsConfig;
use rild_studies::base_isolated::BaseIsolated;
use rild_studies::config::ControllerSpec;
use rild_study_kit::{Quiet, Study as _};
use rild_study_kit::{RecordChoice, read_scenario};

#[test]
fn a_short_run_writes_summary_csv_and_figures_in_the_shared_schema() {
    let dir = std::env::temp_dir().join(format!("rild-scenario-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = common::record_prefix(&dir, "kobe-jma-ns", 10.0);

    let mut config: ActuatorRthsConfig = read_scenario(&BaseIsolated::default_scenario()).unwrap();
    config.records = vec![RecordChoice {
        name: path.display().to_string(),
        scale: 0.3,
        scale_to_reference_drift_m: None,
        scale_to_reference_force_n: None,
        note: Some("the first 10 s of Kobe".into()),
        window_s: Some((2.0, 6.0)),
    }];
    config.controllers = vec![ControllerSpec::Cfb, ControllerSpec::AdaptiveVd, ControllerSpec::PassiveOff];
    let options = common::RunOptions { out_dir: dir.join("out"), figures: true, paced: None };
    let results = common::run::<BaseIsolated>(&config, &options, &Quiet).unwrap();
    assert_eq!(results.len(), 1);
    let out = &results[0].out_dir;
    for file in [
        "summary.json",
        "scenario.ron",
        "timeseries.csv",
        "drift.svg",
        "roof-acceleration.svg",
        "acceleration.svg",
        "drift-window.svg",
        "acceleration-window.svg",
        "roof-acceleration-window.svg",
        "scalogram.svg",
        "force.svg",
        "hysteresis.svg",
        "force-tracking.svg",
        "force-tracking-zoom.svg",
        "frequency.svg",
    ] {
        assert!(out.join(file).is_file(), "{file} missing");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["scenario"], "base-isolated");
    assert_eq!(summary["scale"], 0.3);
    assert_eq!(summary["dt_s"], 0.0005);
    let runs = summary["runs"].as_array().unwrap();
    let names: Vec<&str> = runs.iter().map(|r| r["controller"].as_str().unwrap()).collect();
    assert_eq!(names, ["noncausal", "cfb", "adaptive-vd", "passive-off"]);
    for key in [
        "peak_drift_m",
        "rms_drift_m",
        "peak_abs_accel_m_per_s2",
        "rms_abs_accel_m_per_s2",
        "peak_force_n",
        "nrmse_drift",
        "nrmse_abs_accel",
        "nrmse_force",
        "force_tracking_nrmse",
        "actuator_delay_ms",
        "stopped",
    ] {
        assert!(runs.iter().all(|r| r.get(key).is_some()), "{key} missing");
    }
    assert_eq!(runs[0]["nrmse_drift"], 0.0);
    assert!(runs[1]["peak_drift_m"].as_f64().unwrap() > 1e-3);
    assert!(runs[1]["stopped"].is_null());
    // The dissipative-sample NRMSE and the non-dissipative share are well-formed.
    for r in &runs[1..3] {
        let all = r["force_tracking_nrmse"].as_f64().unwrap();
        let dissipative = r["force_tracking_nrmse_dissipative"].as_f64().unwrap();
        let share = r["desired_force_non_dissipative_share"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&share), "{share}");
        assert!(dissipative.is_finite() && dissipative >= 0.0, "{dissipative} vs {all}");
    }
    // Only the adaptive law reports frequency tracking; 10 s of record fill its 4 s window.
    assert!(runs[1].get("frequency_tracking").is_none());
    let tracking = &runs[2]["frequency_tracking"];
    let active = tracking["active_share"].as_f64().unwrap();
    assert!(active > 0.0 && active <= 1.0, "{tracking}");
    assert!(
        tracking["mean_abs_deviation_hz"].as_f64().unwrap()
            >= tracking["mean_bias_hz"].as_f64().unwrap().abs()
    );
    // The written scenario reruns this exact configuration.
    assert_eq!(read_scenario::<ActuatorRthsConfig>(&out.join("scenario.ron")).unwrap(), config);
    assert_eq!(summary["note"], "the first 10 s of Kobe");
    let header = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let header = header.lines().next().unwrap();
    assert!(header.starts_with("time_s,ground_accel_m_per_s2,drift_noncausal_m"), "{header}");
    std::fs::remove_dir_all(&dir).unwrap();
}
