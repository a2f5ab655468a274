//! `cargo xtask bench --main-job`: the README's first command (`rths base-isolated`, every
//! record and controller of the scenario, with figures) timed as a user waits for it, in a fresh
//! process each time, beside the sum of its loops' own times measured in this process (issue
//! 38, item 3).

use rild_studies::actuator;
use rild_studies::base_isolated::BaseIsolated;
use rild_study_kit::records::load_ground_motion;
use rild_study_kit::{Study as _, read_scenario};

use super::{median, time_loop};

/// The measurement as its JSON object: `loops_s` the sum over the job's cases of each loop's
/// median time alone (one thread), `job_s` the median wall time of the whole command.
pub(super) fn report(repetitions: usize) -> crate::Result<serde_json::Value> {
    let config: actuator::ActuatorRthsConfig = read_scenario(&BaseIsolated::default_scenario())?;
    let prepared = actuator::prepare(&config)?;
    let (mut loops_s, mut cases, mut stopped) = (0.0, 0_usize, 0_usize);
    for record in &config.records {
        let ag = load_ground_motion(&record.name, record.scale, config.dt_s)?;
        for spec in &config.controllers {
            let mut times = Vec::with_capacity(repetitions);
            for _ in 0..repetitions {
                let (seconds, trip) = time_loop(&config, &prepared, spec, &ag)?;
                times.push(seconds);
                stopped += usize::from(trip.is_some());
            }
            loops_s += median(times);
            cases += 1;
        }
    }
    let exe = std::env::current_exe()?;
    let mut job_s = Vec::with_capacity(repetitions);
    for i in 0..repetitions {
        // A folder of our own per repetition, removed after it: the command refuses to replace
        // one it has not written.
        let out = std::env::temp_dir().join(format!("rild-bench-main-job-{}-{i}", std::process::id()));
        let start = std::time::Instant::now();
        let status = std::process::Command::new(&exe)
            .args(["rths", "base-isolated", "--out"])
            .arg(&out)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .status()?;
        job_s.push(start.elapsed().as_secs_f64());
        if out.exists() {
            std::fs::remove_dir_all(&out)?;
        }
        if !status.success() {
            return Err(format!("`{} rths base-isolated` failed ({status})", exe.display()).into());
        }
    }
    let job_s = median(job_s);
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    let load_1min: Option<f64> = load.split_whitespace().next().and_then(|l| l.parse().ok());
    let threads = std::thread::available_parallelism().map_or(1, usize::from);
    Ok(serde_json::json!({
        "scenario": "base-isolated",
        "cases": cases,
        "cases_stopped_in_loop_timing": stopped / repetitions,
        "repetitions": repetitions,
        "loops_s": loops_s,
        "job_s": job_s,
        "job_over_loops": job_s / loops_s,
        "threads": threads,
        "load_average_1min": load_1min,
    }))
}
