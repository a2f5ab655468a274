//! The full RTHS step and the building alone, timed in this process on the library's loops:
//! the base-isolated scenario as committed, 30 % Kobe, each loop built outside the timing
//! (construction allocates, a step does not) and run over the whole record. Each run is timed
//! twice: wall time, and the time this thread was on a CPU (`/proc/thread-self/schedstat`, in
//! nanoseconds), which a loaded machine inflates far less than the wall time.

use std::time::{Duration, Instant};

use rild_dsp::Process as _;
use rild_rths::fixed_step::FixedStepLoop as _;
use rild_rths::hybrid::{Outcome, SubstructureInput};
use rild_studies::actuator::{self, ActuatorRthsConfig};
use rild_studies::base_isolated::BaseIsolated;
use rild_studies::config::ControllerSpec;
use rild_study_kit::records::load_ground_motion;
use rild_study_kit::{Study as _, read_scenario};

use super::render::{LoopTime, RunTime, Steps};

/// The record and scale of `cargo xtask bench`'s defaults.
pub const RECORD: &str = "kobe-jma-ns";
pub const SCALE: f64 = 0.3;
/// The controllers timed; `adaptive-vd` is `cargo xtask bench`'s default.
const CONTROLLERS: [&str; 3] = ["cfb", "adaptive-vd", "adaptive-ad"];

/// Times every controller's loop and the building alone, `repetitions` runs each.
pub fn measure(repetitions: usize) -> crate::Result<Steps> {
    let config: ActuatorRthsConfig = read_scenario(&BaseIsolated::default_scenario())?;
    let prepared = actuator::prepare(&config)?;
    let ag = load_ground_motion(RECORD, SCALE, config.dt_s)?;
    let mut loops = Vec::new();
    for name in CONTROLLERS {
        let spec = ControllerSpec::parse(name, &config.controllers)?;
        let runs = (0..repetitions)
            .map(|_| {
                let mut sim = actuator::build_loop(&config, &prepared, &spec, ag.len())?;
                let (outcome, elapsed) = timed(|| sim.run(&ag, |_| {}));
                std::hint::black_box(sim.recorder().len());
                match outcome {
                    Outcome::Stopped(trip) => Err(format!("the {name} loop was stopped: {trip}").into()),
                    Outcome::Completed => Ok(elapsed),
                }
            })
            .collect::<crate::Result<Vec<_>>>()?;
        loops.push(LoopTime::of(name, &runs, ag.len()));
    }
    let building = (0..repetitions)
        .map(|_| {
            let mut sub = actuator::build_substructure(&config, &prepared)?;
            let ((), elapsed) = timed(|| {
                for a in &ag {
                    std::hint::black_box(sub.process(SubstructureInput {
                        ground_acceleration_m_per_s2: *a,
                        specimen_force_n: std::hint::black_box(0.0),
                    }));
                }
            });
            Ok(elapsed)
        })
        .collect::<crate::Result<Vec<_>>>()?;
    Ok(Steps {
        record: RECORD.to_owned(),
        scale: SCALE,
        step_count: ag.len(),
        dt_s: config.dt_s,
        repetitions,
        loops,
        building: LoopTime::of("the building alone", &building, ag.len()),
    })
}

/// Runs `f` once, out of line so the timed region is the call alone: its value, wall time and
/// on-CPU time (when the kernel reports it).
#[inline(never)]
fn timed<T>(f: impl FnOnce() -> T) -> (T, RunTime) {
    let cpu_start = thread_cpu_ns();
    let start = Instant::now();
    let value = f();
    let wall = start.elapsed();
    let cpu =
        thread_cpu_ns().zip(cpu_start).map(|(end, start)| Duration::from_nanos(end.saturating_sub(start)));
    (value, RunTime { wall, cpu })
}

/// The time this thread has spent on a CPU: the first field of `/proc/thread-self/schedstat`.
fn thread_cpu_ns() -> Option<u64> {
    let stat = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    stat.split_whitespace().next()?.parse().ok()
}
