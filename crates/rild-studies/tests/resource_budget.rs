//! Study inputs that used to panic, exhaust memory or print NaN as a result (issue #18), each
//! refused before anything runs, with the numbers in the message.

mod common;

use std::cell::RefCell;

use rild_studies::benchmark::cases::{BuildingCase, el_centro};
use rild_studies::benchmark::problem::Problem;
use rild_studies::benchmark::report::{SweepOptions, sweep};
use rild_studies::benchmark::simulation::EL_CENTRO_SCALE;
use rild_study_kit::Observer;

/// Every unit started (its size) and every progress report.
#[derive(Default)]
struct Log(RefCell<Vec<(usize, usize)>>);

impl Observer for Log {
    fn case_started(&self, _label: &str, steps: usize) {
        self.0.borrow_mut().push((0, steps));
    }
    fn case_progress(&self, done: usize) {
        let total = self.0.borrow().last().map_or(0, |l| l.1);
        self.0.borrow_mut().push((done, total));
    }
}

#[test]
fn a_perturbed_count_of_u64_max_is_refused_by_the_budget_not_a_capacity_panic() {
    // Before: `rths benchmark --perturbed 18446744073709551615` panicked (capacity overflow).
    let cases = BuildingCase::standard().unwrap();
    let record = el_centro().unwrap();
    let options = SweepOptions { perturbed: usize::MAX, ..SweepOptions::default() };
    let log = Log::default();
    let Err(err) = sweep(&options, &cases, &record, &log) else { panic!("refused") };
    let err = err.to_string();
    assert!(err.contains("18446744073709551615 perturbed plants") && err.contains("GiB"), "{err}");
    assert!(log.0.borrow().is_empty(), "refused before the first run");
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
    let log = Log::default();
    let out = sweep(&options, &cases, &record, &log).unwrap();
    assert_eq!(*log.0.borrow(), [(0, 3), (1, 3), (2, 3), (3, 3)]);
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
    use rild_study_kit::read_scenario;
    use rild_study_kit::{Quiet, Study as _};
    // Before: `rths base-isolated --dt 1e-7` grew to ~24 GB and was killed by the kernel.
    let dir = std::env::temp_dir().join(format!("rild-budget-study-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mut config: ActuatorRthsConfig = read_scenario(&BaseIsolated::default_scenario()).unwrap();
    let options = common::RunOptions { out_dir: dir.clone(), figures: false, paced: None };
    config.records = vec![rild_study_kit::RecordChoice {
        name: "kobe-jma-ns".into(),
        scale: 0.3,
        scale_to_reference_drift_m: None,
        scale_to_reference_force_n: None,
        note: None,
        window_s: None,
    }];
    config.dt_s = 1e-7;
    let err = common::run::<BaseIsolated>(&config, &options, &Quiet).unwrap_err().to_string();
    assert!(err.contains("dt_s = 0.0000001") && err.contains("at least 1e-5 s"), "{err}");
    // 1e-5 s is a legal step, but 150 s of Kobe at 100 kHz with the recorders is not in 4 GiB.
    config.dt_s = 1e-5;
    let err = common::run::<BaseIsolated>(&config, &options, &Quiet).unwrap_err().to_string();
    assert!(err.contains("loop samples") && err.contains("GiB") && err.contains("memory budget"), "{err}");
    let left: Vec<_> = std::fs::read_dir(&dir).map(Iterator::collect).unwrap_or_default();
    assert!(left.is_empty(), "nothing written: {left:?}");
    let _ = std::fs::remove_dir_all(&dir);
}
