//! An interrupted study (the SIGINT/SIGTERM handler's stop request) keeps what it computed in
//! `<folder>.incomplete`, marked `"complete": false` with the stop time, and leaves the earlier
//! complete folder untouched; the next complete run replaces both. One test in its own binary
//! because the stop request is process-wide.

mod common;

use std::cell::Cell;

use rild_studies::StudyError;
use rild_studies::actuator::ActuatorRthsConfig;
use rild_studies::base_isolated::BaseIsolated;
use rild_studies::config::{ControllerSpec, RecordChoice, read_scenario};
use rild_studies::runner::{self, Observer, Quiet, RunOptions, Study as _};

/// Requests the stop as the `case`-th case (1-based) reports its first progress.
struct StopDuring {
    case: usize,
    started: Cell<usize>,
}

impl Observer for StopDuring {
    fn case_started(&self, _label: &str, _steps: usize) {
        self.started.set(self.started.get() + 1);
    }

    fn case_progress(&self, _done: usize) {
        if self.started.get() == self.case {
            rild_rths::interrupt::request();
        }
    }
}

#[test]
fn an_interrupted_run_is_kept_beside_the_complete_one_and_marked_incomplete() {
    let dir = std::env::temp_dir().join(format!("rild-interrupt-test-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let path = common::record_prefix(&dir, "kobe-jma-ns", 4.0);
    let mut config: ActuatorRthsConfig = read_scenario(&BaseIsolated::default_scenario()).unwrap();
    config.records = vec![RecordChoice {
        name: path.display().to_string(),
        scale: 0.3,
        scale_to_reference_drift_m: None,
        note: None,
        window_s: None,
    }];
    config.controllers = vec![ControllerSpec::Cfb, ControllerSpec::PassiveOff];
    let options = RunOptions { out_dir: dir.join("out"), figures: false, paced: None };

    // An earlier complete result.
    let first = runner::run::<BaseIsolated>(&config, &options, &Quiet).unwrap();
    let folder = first[0].out_dir.clone();
    let earlier = std::fs::read_to_string(folder.join("summary.json")).unwrap();
    assert!(earlier.contains("\"complete\": true"), "{earlier}");
    std::fs::write(folder.join("marker"), "from the earlier run").unwrap();

    // Stopped during the second case: the request is seen before its second step.
    let err = runner::run::<BaseIsolated>(&config, &options, &StopDuring { case: 2, started: Cell::new(0) })
        .unwrap_err();
    rild_rths::interrupt::clear();
    let StudyError::Interrupted { stopped_at_s, out_dir, .. } = &err else { panic!("{err}") };
    assert_eq!(*stopped_at_s, config.dt_s, "{err}");
    assert_eq!(
        out_dir.file_name().unwrap().to_string_lossy(),
        format!("{}.incomplete", folder.file_name().unwrap().to_string_lossy())
    );
    let partial: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(partial["complete"], false);
    assert_eq!(partial["stopped_at_s"], config.dt_s);
    let runs = partial["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 3, "noncausal, the complete first case and the stopped second");
    assert!(runs[1]["stopped"].is_null(), "{}", runs[1]);
    assert!(runs[2]["stopped"].as_str().unwrap().contains("interrupted"), "{}", runs[2]);
    // The CSV holds the first case in full (every `csv_decimation`-th loop sample).
    let samples = rild_structures::GroundMotion::load(path.to_str().unwrap())
        .unwrap()
        .resampled(config.dt_s)
        .unwrap()
        .acceleration_m_per_s2
        .len();
    let csv = std::fs::read_to_string(out_dir.join("timeseries.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + samples.div_ceil(config.csv_decimation), "header and rows");
    // The earlier complete folder is as it was.
    assert_eq!(std::fs::read_to_string(folder.join("summary.json")).unwrap(), earlier);
    assert!(folder.join("marker").exists());

    // A complete rerun replaces the folder as a whole and removes the incomplete one.
    runner::run::<BaseIsolated>(&config, &options, &Quiet).unwrap();
    assert!(!folder.join("marker").exists());
    assert!(!out_dir.exists());
    let names: Vec<String> = std::fs::read_dir(dir.join("out"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, [folder.file_name().unwrap().to_string_lossy().into_owned()], "no staging left");
    std::fs::remove_dir_all(&dir).unwrap();
}
