//! The crates' criterion benches, run by cargo and read back from the JSON criterion writes
//! (`<CRITERION_HOME>/…/new/benchmark.json` and `estimates.json`), with the project's target
//! for each where it has one.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use super::Setting;
use super::child;
use super::render::{CriterionRow, CriterionRun, Measured};

/// The bench targets: package, bench name, what one criterion iteration is, and how many of
/// it (steps or samples) one iteration holds when criterion is not told (no throughput).
pub const BENCHES: [(&str, &str, &str, u64); 5] = [
    ("rild-dsp", "per_sample", "one sample (criterion's iteration is a 1024-sample block)", 1),
    ("rild-control", "control", "one controller or tracking-law step", 1),
    ("rild-devices", "devices", "one model step", 1),
    ("rild-structures", "structures", "one integrator step; the noncausal solve whole", 1),
    ("rild-studies", "step", "one RTHS step (criterion's iteration is 4 096 steps)", 4096),
];

/// Targets (ns per unit), by criterion id: the goals the crates were built to.
pub const TARGETS: &[(&str, f64)] = &[
    ("allpass/f64", 3.0),
    ("cascade_2_sections/f64", 6.0),
    ("moving_rms_251/f64", 10.0),
    ("moving_slope_251/f64", 10.0),
    ("cfb/f64", 3.0),
    ("adaptive_vd/f64", 20.0),
    ("adaptive_ad/f64", 20.0),
    ("adaptive_res/f64", 30.0),
    ("mcfb_kalman/f64", 50.0),
    ("mr_inverse/f64", 10.0),
    ("clipped_optimal/f64", 10.0),
    ("overdriven_clipped/f64", 10.0),
    ("lag_aware_no_correction/f64", 20.0),
    ("constant_command/f64", 10.0),
    ("viscous", 50.0),
    ("coulomb", 50.0),
    ("maxwell", 50.0),
    ("negative_stiffness", 50.0),
    ("template_nsd", 50.0),
    ("inerter", 50.0),
    ("small_mr_damper", 50.0),
    ("large_mr_damper", 50.0),
    ("bouc_wen_mr_damper", 500.0),
    ("benchmark_plant", 50.0),
    ("servo_actuator", 80.0),
    ("shake_table", 80.0),
    ("double_integrator_tracker", 50.0),
    ("lab_sensor_clean", 50.0),
    ("lab_sensor_noisy_quantised_latency", 50.0),
    ("noncausal/15dof_300s_2khz_disp_and_abs_accel", 1.5e9),
    ("step/Zoh_6dof", 60.0),
    ("step/Zoh_15dof", 300.0),
    ("base-isolated step, adaptive-vd", 100.0),
];

/// What criterion is told on its command line.
const CRITERION_ARGS: [&str; 6] = ["--warm-up-time", "1", "--measurement-time", "2", "--sample-size", "20"];

fn cargo(setting: &Setting) -> Command {
    let mut c = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned()));
    c.current_dir(&setting.root).args(["bench", "--profile", "release"]);
    // One package list for every call, so cargo resolves one feature set and builds once; with
    // rild-feature-union in it, the third-party crates get the features xtask's build gave them,
    // and their release artifacts are reused.
    for (package, ..) in BENCHES {
        c.args(["-p", package]);
    }
    c.args(["-p", "rild-feature-union"]);
    c
}

/// Builds every bench, then runs each with its own criterion folder and reads it back.
pub fn run(setting: &Setting) -> crate::Result<Measured<Vec<CriterionRun>>> {
    let mut build = cargo(setting);
    build.arg("--no-run");
    for (_, bench, ..) in BENCHES {
        build.args(["--bench", bench]);
    }
    child::run(build, Duration::from_hours(1))?;
    let mut runs = Vec::new();
    for (package, bench, unit, per_iteration) in BENCHES {
        let home = setting.work.join("criterion").join(bench);
        std::fs::create_dir_all(&home).map_err(|e| format!("{}: {e}", home.display()))?;
        let mut c = cargo(setting);
        c.args(["--bench", bench, "--"]).args(CRITERION_ARGS).env("CRITERION_HOME", &home);
        let command = format!("CRITERION_HOME=DIR {}", child::describe(&c));
        child::run(c, Duration::from_hours(1))?;
        let rows = read_results(&home, per_iteration)?;
        if rows.is_empty() {
            return Err(format!("{}: criterion wrote no results", home.display()).into());
        }
        runs.push(CriterionRun { command, package: package.to_owned(), unit: unit.to_owned(), rows });
    }
    Ok(Measured::Done(runs))
}

/// Every benchmark under `home`, by id, in ns per unit (the median; divided by criterion's
/// element throughput where the bench sets one, else by `per_iteration`).
fn read_results(home: &Path, per_iteration: u64) -> crate::Result<Vec<CriterionRow>> {
    let mut rows = Vec::new();
    for dir in benchmark_dirs(home)? {
        let read = |name: &str| -> crate::Result<serde_json::Value> {
            let path = dir.join(name);
            let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
            Ok(serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?)
        };
        let (benchmark, estimates) = (read("benchmark.json")?, read("estimates.json")?);
        rows.push(
            row(&benchmark, &estimates, per_iteration)
                .ok_or_else(|| format!("{}: no full_id or median point estimate", dir.display()))?,
        );
    }
    rows.sort_by(|a, b| a.id.cmp(&b.id));
    Ok(rows)
}

/// One benchmark's row from criterion's two files.
pub fn row(
    benchmark: &serde_json::Value,
    estimates: &serde_json::Value,
    per_iteration: u64,
) -> Option<CriterionRow> {
    let id = benchmark["full_id"].as_str()?.to_owned();
    let median = estimates["median"]["point_estimate"].as_f64()?;
    let elements = benchmark["throughput"]["Elements"].as_u64().unwrap_or(per_iteration).max(1);
    let target = TARGETS.iter().find(|(t, _)| *t == id).map(|&(_, ns)| ns);
    Some(CriterionRow { id, ns_per_unit: median / elements as f64, target_ns: target })
}

/// The `new` folders (criterion's latest result) below `home`.
fn benchmark_dirs(home: &Path) -> crate::Result<Vec<PathBuf>> {
    let mut found = Vec::new();
    let mut pending = vec![home.to_path_buf()];
    while let Some(dir) = pending.pop() {
        for entry in std::fs::read_dir(&dir).map_err(|e| format!("{}: {e}", dir.display()))? {
            let path = entry?.path();
            if path.is_dir() {
                if path.file_name().is_some_and(|n| n == "new") && path.join("benchmark.json").is_file() {
                    found.push(path);
                } else {
                    pending.push(path);
                }
            }
        }
    }
    Ok(found)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_row_is_read_per_unit_with_its_target() {
        let benchmark = serde_json::json!({"full_id": "allpass/f64", "throughput": {"Elements": 1024}});
        let estimates = serde_json::json!({"median": {"point_estimate": 2048.0}});
        let r = row(&benchmark, &estimates, 1).unwrap();
        assert_eq!((r.id.as_str(), r.ns_per_unit, r.target_ns), ("allpass/f64", 2.0, Some(3.0)));
        let step = serde_json::json!({"full_id": "base-isolated step, cfb", "throughput": null});
        let r = row(&step, &serde_json::json!({"median": {"point_estimate": 819_200.0}}), 4096).unwrap();
        assert_eq!((r.ns_per_unit, r.target_ns), (200.0, None));
        assert!(row(&serde_json::json!({}), &estimates, 1).is_none());
    }

    #[test]
    fn every_target_is_a_bench_of_the_crates_once() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
        let sources: String = BENCHES
            .iter()
            .map(|(package, bench, ..)| {
                std::fs::read_to_string(root.join(format!("crates/{package}/benches/{bench}.rs"))).unwrap()
            })
            .collect();
        for (i, (id, ns)) in TARGETS.iter().enumerate() {
            assert!(*ns > 0.0, "{id}");
            assert!(TARGETS[i + 1..].iter().all(|(other, _)| other != id), "{id} twice");
            // The id's first part is a string literal of a bench (`"cfb/{ty}"`, `"step"`).
            let head = id.split(['/', ',']).next().unwrap();
            assert!(sources.contains(&format!("\"{head}")), "no bench names `{head}`");
        }
    }
}
