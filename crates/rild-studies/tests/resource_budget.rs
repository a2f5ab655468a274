//! Study inputs that used to panic, exhaust memory or print NaN as a result (issue #18), each
//! refused before anything runs, with the numbers in the message.

use rild_studies::benchmark::cases::{BuildingCase, el_centro};
use rild_studies::benchmark::problem::Problem;
use rild_studies::benchmark::report::{SweepOptions, sweep};
use rild_studies::benchmark::simulation::EL_CENTRO_SCALE;

#[test]
fn a_perturbed_count_of_u64_max_is_refused_by_the_budget_not_a_capacity_panic() {
    // Before: `rths benchmark --perturbed 18446744073709551615` panicked (capacity overflow).
    let cases = BuildingCase::standard().unwrap();
    let record = el_centro().unwrap();
    let options = SweepOptions { perturbed: usize::MAX, ..SweepOptions::default() };
    let mut calls = 0;
    let Err(err) = sweep(&options, &cases, &record, |_, _| calls += 1) else { panic!("refused") };
    let err = err.to_string();
    assert!(err.contains("18446744073709551615 perturbed plants") && err.contains("GiB"), "{err}");
    assert_eq!(calls, 0, "refused before the first run");
}

#[test]
fn a_sweep_reports_progress_per_run() {
    // Before: progress came once per case × controller, silent for hours with many plants.
    let cases = BuildingCase::standard().unwrap();
    let record = el_centro().unwrap();
    let options = SweepOptions {
        cases: vec![1],
        controllers: vec![rild_studies::benchmark::controller::ControllerKind::ALL[0]],
        perturbed: 2,
        seed: 1,
        duration_s: Some(1.0),
    };
    let mut seen = Vec::new();
    let out = sweep(&options, &cases, &record, |done, total| seen.push((done, total))).unwrap();
    assert_eq!(seen, [(1, 3), (2, 3), (3, 3)]);
    assert!(!out.interrupted);
    assert_eq!(out.summary.cases.len(), 1);
}

#[test]
fn a_duration_too_short_for_the_criteria_is_refused() {
    // Before: `--duration-s 1e-9` printed NaN criteria marked "stable".
    let case = BuildingCase::standard().unwrap().remove(0);
    let record = el_centro().unwrap();
    for d in [1e-9, 0.5, f64::NAN, -1.0] {
        let err = match Problem::new(case.clone(), &record, EL_CENTRO_SCALE, Some(d)) {
            Err(e) => e.to_string(),
            Ok(_) => panic!("refused"),
        };
        assert!(err.contains("duration_s") && err.contains("at least 1 s"), "{d}: {err}");
    }
    assert!(Problem::new(case, &record, EL_CENTRO_SCALE, Some(1.0)).is_ok());
}

#[test]
fn a_loop_step_that_would_fill_memory_is_refused_before_the_reference_and_nothing_is_written() {
    use rild_studies::actuator::ActuatorRthsConfig;
    use rild_studies::base_isolated::BaseIsolated;
    use rild_studies::config::read_scenario;
    use rild_studies::runner::{self, Quiet, RunOptions, Study as _};
    // Before: `rths base-isolated --dt 1e-7` grew to ~24 GB and was killed by the kernel.
    let dir = std::env::temp_dir().join(format!("rild-budget-study-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mut config: ActuatorRthsConfig = read_scenario(&BaseIsolated::default_scenario()).unwrap();
    let options = RunOptions { out_dir: dir.clone(), figures: false, paced: None };
    config.records = vec![rild_studies::config::RecordChoice {
        name: "kobe-jma-ns".into(),
        scale: 0.3,
        scale_to_reference_drift_m: None,
        note: None,
        window_s: None,
    }];
    config.dt_s = 1e-7;
    let err = runner::run::<BaseIsolated>(&config, &options, &Quiet).unwrap_err().to_string();
    assert!(err.contains("dt_s = 0.0000001") && err.contains("at least 1e-5 s"), "{err}");
    // 1e-5 s is a legal step, but 150 s of Kobe at 100 kHz with the recorders is not in 4 GiB.
    config.dt_s = 1e-5;
    let err = runner::run::<BaseIsolated>(&config, &options, &Quiet).unwrap_err().to_string();
    assert!(err.contains("loop samples") && err.contains("GiB") && err.contains("memory budget"), "{err}");
    let left: Vec<_> = std::fs::read_dir(&dir).map(Iterator::collect).unwrap_or_default();
    assert!(left.is_empty(), "nothing written: {left:?}");
    let _ = std::fs::remove_dir_all(&dir);
}
