//! An interrupted study (the SIGINT/SIGTERM handler's stop request) stops every case that runs
//! in parallel at its next step boundary, keeps what each computed in `<folder>.incomplete`,
//! marked `"complete": false` with the stop times, and leaves the earlier complete folder
//! untouched; the next complete run replaces both. One test in its own binary because the stop
//! request is process-wide.

mod common;

use rild_rths::fixed_step::PROGRESS_INTERVAL;
use rild_studies::StudyError;
use rild_studies::actuator::ActuatorRthsConfig;
use rild_studies::base_isolated::BaseIsolated;
use rild_studies::config::ControllerSpec;
use rild_study_kit::{Observer, Quiet, Study as _};
use rild_study_kit::{RecordChoice, read_scenario};

/// Requests the stop as soon as the summed progress of the parallel cases is non-zero: some
/// case has passed its first progress report ([`PROGRESS_INTERVAL`] loop samples).
struct StopOnFirstProgress;

impl Observer for StopOnFirstProgress {
    fn case_progress(&self, done: usize) {
        if done > 0 {
            rild_rths::interrupt::request();
        }
    }
}

/// Non-empty cells of CSV column `name`.
fn filled(csv: &str, name: &str) -> usize {
    let mut lines = csv.lines();
    let column = lines.next().unwrap().split(',').position(|c| c == name).unwrap_or_else(|| panic!("{name}"));
    lines.filter(|l| !l.split(',').nth(column).unwrap().is_empty()).count()
}

#[test]
fn an_interrupted_parallel_run_keeps_every_case_beside_the_complete_one_and_marks_it_incomplete() {
    let dir = std::env::temp_dir().join(format!("rild-interrupt-test-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let mut config: ActuatorRthsConfig = read_scenario(&BaseIsolated::default_scenario()).unwrap();
    // The whole record: the cases are still running when the first progress report reaches
    // the observer.
    config.records = vec![RecordChoice {
        name: "kobe-jma-ns".into(),
        scale: 0.3,
        scale_to_reference_drift_m: None,
        scale_to_reference_force_n: None,
        note: None,
        window_s: None,
    }];
    config.controllers = vec![ControllerSpec::Cfb, ControllerSpec::PassiveOff];
    // A 4 kHz loop (600 000 samples per case), so that a case rarely finishes within the
    // observer's 100 ms between progress reports.
    config.dt_s = 0.00025;
    let options = common::RunOptions { out_dir: dir.join("out"), figures: false, paced: None };
    let samples = rild_study_kit::records::load_ground_motion("kobe-jma-ns", 0.3, config.dt_s).unwrap().len();
    let decimation = config.csv_decimation;

    // An earlier complete result.
    let first = common::run::<BaseIsolated>(&config, &options, &Quiet).unwrap();
    let folder = first[0].out_dir.clone();
    let earlier = std::fs::read_to_string(folder.join("summary.json")).unwrap();
    assert!(earlier.contains("\"complete\": true"), "{earlier}");
    assert!(!earlier.contains("stopped_at_s"), "{earlier}");
    std::fs::write(folder.join("marker"), "from the earlier run").unwrap();

    let err = common::run::<BaseIsolated>(&config, &options, &StopOnFirstProgress).unwrap_err();
    rild_rths::interrupt::clear();
    let StudyError::Interrupted { stopped_at_s, out_dir, .. } = &err else { panic!("{err}") };
    assert_eq!(
        out_dir.file_name().unwrap().to_string_lossy(),
        format!("{}.incomplete", folder.file_name().unwrap().to_string_lossy())
    );
    let partial: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(partial["complete"], false);
    let runs = partial["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 3, "noncausal and both cases: {runs:?}");
    assert!(runs[0]["stopped"].is_null(), "the reference is computed before the cases");
    let csv = std::fs::read_to_string(out_dir.join("timeseries.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + samples.div_ceil(decimation), "header and the record's rows");
    assert_eq!(filled(&csv, "drift_noncausal_m"), samples.div_ceil(decimation));
    let mut furthest = 0.0_f64;
    let (mut interrupted, mut completed) = (0, 0);
    for (run, column) in runs[1..].iter().zip(["drift_cfb_m", "drift_passive_off_m"]) {
        // The request is process-wide and each loop reads it before every step, so every case
        // still running stops at its next step (a case not yet started stops at 0 s). The
        // observer sees progress only every 100 ms, so a fast case may have finished first:
        // then it is complete, with all its samples.
        let Some(stopped) = run["stopped"].as_str() else {
            assert_eq!(filled(&csv, column), samples.div_ceil(decimation), "{column} ran to the end");
            completed += 1;
            continue;
        };
        assert!(stopped.contains("interrupted"), "{run}");
        interrupted += 1;
        let t = run["stopped_at_s"].as_f64().unwrap();
        let steps = (t / config.dt_s).round() as usize;
        assert!(steps < samples, "{run}");
        assert!((t - steps as f64 * config.dt_s).abs() < 1e-9, "at a step boundary: {t}");
        // Its samples up to the stop are in the CSV, every `csv_decimation`-th one.
        assert_eq!(filled(&csv, column), steps.div_ceil(decimation), "{column} stopped at {t} s");
        furthest = furthest.max(t);
    }
    assert!(interrupted > 0, "the run was reported interrupted, so some case stopped early: {runs:?}");
    // Unless a case finished first, the one that reported had run its first report's samples.
    assert!(
        completed > 0 || furthest >= PROGRESS_INTERVAL as f64 * config.dt_s,
        "the case that reported progress had run {PROGRESS_INTERVAL} samples: {furthest} s"
    );
    // serde_json's reader (without `float_roundtrip`) may be an ulp off what was written.
    assert!((*stopped_at_s - furthest).abs() <= 4.0 * f64::EPSILON * furthest, "{err} vs {furthest}");
    assert_eq!(partial["stopped_at_s"], furthest);
    // The earlier complete folder is as it was.
    assert_eq!(std::fs::read_to_string(folder.join("summary.json")).unwrap(), earlier);
    assert!(folder.join("marker").exists());

    // A complete rerun replaces the folder as a whole and removes the incomplete one.
    common::run::<BaseIsolated>(&config, &options, &Quiet).unwrap();
    assert!(!folder.join("marker").exists());
    assert!(!out_dir.exists());
    let mut names: Vec<String> = std::fs::read_dir(dir.join("out"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    // The root's marker (the root is a folder this program wrote) and the record's folder.
    let expected = [
        rild_study_kit::staging::MARKER.to_owned(),
        folder.file_name().unwrap().to_string_lossy().into_owned(),
    ];
    assert_eq!(names, expected, "no staging left");
    std::fs::remove_dir_all(&dir).unwrap();
}
