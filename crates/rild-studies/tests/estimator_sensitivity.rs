//! The estimator-sensitivity study end to end on its shipped scenario (0.1 s of work): every
//! cell and output file, the numerical property the grid rests on, and named input errors.

mod common;

use rild_studies::estimator_sensitivity::{
    EstimatorSensitivity, EstimatorSensitivityConfig, GridPoint, Summary,
};
use rild_study_kit::{Quiet, StudyError, read_scenario};

fn run(
    config: &EstimatorSensitivityConfig,
    dir: &std::path::Path,
    figures: bool,
) -> Result<Summary, StudyError> {
    let options = common::RunOptions { out_dir: dir.to_owned(), figures, paced: None };
    Ok(common::run_study::<EstimatorSensitivity>(config, &options, &Quiet)?.summary)
}

fn scenario() -> EstimatorSensitivityConfig {
    let path = rild_structures::fixtures_dir().join("scenarios").join("estimator-sensitivity.ron");
    read_scenario(&path).unwrap()
}

#[test]
fn the_shipped_grid_runs_and_writes_its_outputs() {
    let dir = std::env::temp_dir().join(format!("rild-estimator-sensitivity-{}", std::process::id()));
    let config = scenario();
    let summary = run(&config, &dir, true).unwrap();
    assert_eq!(summary.cells.len(), 3 * config.grid.len());
    for file in ["summary.json", "scenario.ron", "estimates.svg"] {
        assert!(dir.join(file).is_file(), "{file}");
    }
    // T_n of the isolated building is about 4 s (its fixture's isolation mode).
    assert!((summary.fundamental_frequency_hz - 0.25).abs() < 0.01, "{}", summary.fundamental_frequency_hz);
    // Down-sampling a 0.2–0.5 Hz response at 250 or 1000 Hz changes the window moments by
    // the sample-and-hold of a smooth signal only: the deviations agree to 1 mHz.
    let cell = |rate: f64, name: &str| {
        summary
            .cells
            .iter()
            .find(|c| c.sampling_rate_hz == rate && c.estimator == name && c.sampling_range_s > 2.0)
            .unwrap()
    };
    for name in ["V-D", "A-D", "resonator"] {
        let (a, b) = (cell(250.0, name), cell(1000.0, name));
        assert!((a.mean_abs_deviation_hz - b.mean_abs_deviation_hz).abs() < 1e-3, "{name}: {a:?} vs {b:?}");
        assert!(a.active_share > 0.5, "{name}: {a:?}");
    }
    // That agreement holds whatever unit the numbers are in; these do not. Each cell's window
    // is its grid point's multiple of T_n = 1/f_n, in seconds; a mean |deviation| bounds the
    // mean bias; and with a window of one period every estimator follows the ridge within half
    // of f_n on average. The bound is there to catch a unit slip, not to grade the estimators:
    // an estimate left in rad/s is off by (2π − 1)·f ≈ 5.3 f_n, one divided by 2π twice over
    // by 0.84 f_n.
    let f_n = summary.fundamental_frequency_hz;
    for (i, g) in config.grid.iter().enumerate() {
        for c in &summary.cells[3 * i..3 * i + 3] {
            assert_eq!((c.sampling_rate_hz, c.sampling_range_s), (g.sampling_rate_hz, g.range_periods / f_n));
            assert!(c.mean_bias_hz.abs() <= c.mean_abs_deviation_hz, "{c:?}");
            if g.range_periods == 1.0 {
                assert!(c.mean_abs_deviation_hz < 0.5 * f_n, "{c:?} against f_n = {f_n} Hz");
            }
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_grid_points_are_named() {
    let mut config = scenario();
    let dir = std::env::temp_dir().join("rild-estimator-sensitivity-never-written");
    config.grid.push(GridPoint { sampling_rate_hz: 300.0, range_periods: 1.0 });
    let e = run(&config, &dir, false).unwrap_err().to_string();
    assert!(e.contains("grid[5]") && e.contains("sampling_rate_hz"), "{e}");
    config.grid = vec![GridPoint { sampling_rate_hz: 250.0, range_periods: -1.0 }];
    let e = run(&config, &dir, false).unwrap_err().to_string();
    assert!(e.contains("grid[0].range_periods"), "{e}");
    config.grid.clear();
    assert!(run(&config, &dir, false).unwrap_err().to_string().contains("grid"));
    assert!(!dir.exists());
}
