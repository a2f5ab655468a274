//! `cargo xtask bench`: ns per step of the full base-isolated hybrid-simulation loop, and of
//! its numerical substructure alone on the same record; with `--per-run`, the whole study run
//! of one record and one controller beside its loop alone (issue 38).

use clap::Args as ClapArgs;
use rild_rths::fixed_step::FixedStepLoop as _;
use rild_rths::recorder::Recorder;
use rild_rths::substructure::LinearSubstructure;
use rild_studies::actuator::{self, ActuatorRthsConfig};
use rild_studies::base_isolated::BaseIsolated;
use rild_studies::case::Prepared;
use rild_studies::config::ControllerSpec;
use rild_study_kit::records::load_ground_motion;
use rild_study_kit::{Study as _, read_scenario};

mod main_job;

/// Options of `cargo xtask bench`.
#[derive(ClapArgs)]
pub struct Args {
    /// Controller whose loop is timed (the adaptive laws are the most expensive).
    #[arg(long, default_value = "adaptive-vd")]
    controller: String,
    /// Record driving the loop.
    #[arg(long, default_value = "kobe-jma-ns")]
    record: String,
    /// Amplitude scale of the record.
    #[arg(long, default_value_t = 0.3)]
    scale: f64,
    /// Timed repetitions of the whole record (the median is reported).
    #[arg(long, default_value_t = 7)]
    pub(crate) repetitions: usize,
    /// Print one JSON object and nothing else.
    #[arg(long)]
    json: bool,
    /// Time instead the whole study run for the record and the controller (`cargo xtask rths
    /// base-isolated --record … --scale … --controller … --no-figures`, in this process, into
    /// `--out`) against its loop alone, and print the medians and their ratio.
    #[arg(long)]
    per_run: bool,
    /// Time instead the main job (`rths base-isolated`, every record and controller, with
    /// figures) in a fresh process per repetition, against the sum of its loops' own times.
    #[arg(long, conflicts_with = "per_run")]
    main_job: bool,
    /// Output folder of the `--per-run` study runs (replaced by each repetition).
    #[arg(long, default_value = "target/rild/bench-per-run")]
    out: std::path::PathBuf,
}

/// Most repetitions `--repetitions` takes: each runs the whole record (about 0.1 s to 1 s), so
/// this is hours; more is a typo, not a benchmark.
pub const MAX_REPETITIONS: usize = 10_000;

/// The repetitions to run (at least one), refusing a count above [`MAX_REPETITIONS`] before
/// anything is allocated for it.
pub(crate) fn repetitions(asked: usize) -> crate::Result<usize> {
    if asked > MAX_REPETITIONS {
        return Err(
            format!("--repetitions {asked}: at most {MAX_REPETITIONS} (each runs the whole record)").into()
        );
    }
    Ok(asked.max(1))
}

/// Runs the benchmark.
pub fn run(args: &Args) -> crate::Result {
    let repetitions = repetitions(args.repetitions)?;
    if args.per_run {
        return per_run(args, repetitions);
    }
    if args.main_job {
        let report = main_job::report(repetitions)?;
        if args.json {
            println!("{report}");
        } else {
            let f = |k: &str| report[k].as_f64().unwrap_or(f64::NAN);
            println!(
                "rths base-isolated ({} cases): the job {:.2} s wall (median of {repetitions}, fresh processes), its loops alone {:.2} s summed, {:.2}× ({} threads, load average {})",
                report["cases"],
                f("job_s"),
                f("loops_s"),
                f("job_over_loops"),
                report["threads"],
                report["load_average_1min"].as_f64().map_or("unknown".to_owned(), |l| format!("{l:.2}"))
            );
        }
        return Ok(());
    }
    let Setting { config, spec: name, prepared, ag } = setting(args)?;
    let mut per_step_ns = Vec::with_capacity(repetitions);
    for _ in 0..repetitions {
        per_step_ns.push(timed_full_run(&config, &prepared, &name, &ag)? * 1e9 / ag.len() as f64);
    }
    per_step_ns.sort_by(f64::total_cmp);
    let median = per_step_ns[per_step_ns.len() / 2];
    let structure_only = structure_only_ns(&config, &prepared, &ag, repetitions)?;
    let real_time_factor = config.dt_s * 1e9 / median;
    let report = serde_json::json!({
        "scenario": "base-isolated",
        "controller": name.name(),
        "record": args.record,
        "steps": ag.len(),
        "ns_per_step_median": median,
        "ns_per_step_min": per_step_ns[0],
        "structure_only_ns_per_step_median": structure_only,
        "ns_per_step_max": per_step_ns[per_step_ns.len() - 1],
        "real_time_factor": real_time_factor,
        "dt_s": config.dt_s,
        "repetitions": per_step_ns.len(),
    });
    if args.json {
        println!("{report}");
    } else {
        println!(
            "base-isolated loop ({}, {} steps of {} s, recorders on): median {:.1} ns/step (min {:.1}, max {:.1}) = {:.0}× real time",
            name.name(),
            ag.len(),
            config.dt_s,
            median,
            per_step_ns[0],
            per_step_ns[per_step_ns.len() - 1],
            real_time_factor
        );
        println!(
            "the building alone (its substructure, no device force): median {structure_only:.1} ns/step"
        );
    }
    Ok(())
}

/// What every measurement here runs: the base-isolated scenario, the controller, the prepared
/// structure and the record at the loop step.
struct Setting {
    config: ActuatorRthsConfig,
    spec: ControllerSpec,
    prepared: Prepared,
    ag: Vec<f64>,
}

fn setting(args: &Args) -> crate::Result<Setting> {
    let config: ActuatorRthsConfig = read_scenario(&BaseIsolated::default_scenario())?;
    let spec = ControllerSpec::parse(&args.controller, &config.controllers)?;
    let prepared = actuator::prepare(&config)?;
    let ag = load_ground_motion(&args.record, args.scale, config.dt_s)?;
    Ok(Setting { config, spec, prepared, ag })
}

/// Seconds of one run of the loop over the whole record, built outside the timed region
/// (construction allocates, the loop does not), and the interlock's trip if one stopped it.
fn time_loop(
    config: &ActuatorRthsConfig,
    prepared: &Prepared,
    spec: &ControllerSpec,
    ag: &[f64],
) -> crate::Result<(f64, Option<String>)> {
    let mut sim = actuator::build_loop(config, prepared, spec, ag.len())?;
    let start = std::time::Instant::now();
    let outcome = full_run(&mut sim, ag);
    let elapsed = start.elapsed();
    std::hint::black_box(Recorder::len(sim.recorder()));
    let trip = match outcome {
        rild_rths::hybrid::Outcome::Stopped(trip) => Some(trip.to_string()),
        rild_rths::hybrid::Outcome::Completed => None,
    };
    Ok((elapsed.as_secs_f64(), trip))
}

/// [`time_loop`] where a stopped run is an error (it would time part of the record).
fn timed_full_run(
    config: &ActuatorRthsConfig,
    prepared: &Prepared,
    spec: &ControllerSpec,
    ag: &[f64],
) -> crate::Result<f64> {
    match time_loop(config, prepared, spec, ag)? {
        (seconds, None) => Ok(seconds),
        (_, Some(trip)) => Err(format!("the benchmark run was stopped: {trip}").into()),
    }
}

/// The median of `samples` (s), which is not empty.
fn median(mut samples: Vec<f64>) -> f64 {
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

/// `--per-run`: per repetition, the loop alone (built outside the timing, as above) and the
/// whole study run of the same record and controller through the registry, as the command line
/// runs it without figures (the reference, the metrics, the engineering outputs, the CWT, the
/// writers); the medians, their ratio and the host's load average.
fn per_run(args: &Args, repetitions: usize) -> crate::Result {
    let report = per_run_report(args, repetitions)?;
    if args.json {
        println!("{report}");
    } else {
        let f = |k: &str| report[k].as_f64().unwrap_or(f64::NAN);
        println!(
            "base-isolated, {} under {} × {} ({} steps): loop alone {:.1} ms, whole run {:.1} ms (median of {repetitions}), {:.2}× the loop; the first run (solving the references) {:.1} ms, {:.2}×; load average {}",
            report["controller"].as_str().unwrap_or_default(),
            args.record,
            args.scale,
            report["steps"],
            f("loop_s") * 1e3,
            f("run_s") * 1e3,
            f("run_over_loop"),
            f("run_first_s") * 1e3,
            f("run_first_over_loop"),
            report["load_average_1min"].as_f64().map_or("unknown".to_owned(), |l| format!("{l:.2}"))
        );
    }
    Ok(())
}

/// The `--per-run` measurement as its JSON object.
fn per_run_report(args: &Args, repetitions: usize) -> crate::Result<serde_json::Value> {
    let Setting { config, spec, prepared, ag } = setting(args)?;
    let entry = rild_study_kit::registry::find(rild_studies::REGISTRY, BaseIsolated::NAME)?;
    let invocation = rild_study_kit::Invocation {
        scenario: None,
        edits: rild_study_kit::Edits {
            records: Some(vec![rild_study_kit::Edits::record(&args.record, args.scale)]),
            controllers: Some(vec![args.controller.clone()]),
            ..rild_study_kit::Edits::default()
        },
    };
    let options = rild_study_kit::RunOptions { figures: false, paced: None };
    let (mut loop_s, mut run_s) = (Vec::with_capacity(repetitions), Vec::with_capacity(repetitions));
    for _ in 0..repetitions {
        loop_s.push(timed_full_run(&config, &prepared, &spec, &ag)?);
        // A fresh `Output` each time: one refuses a folder it has already written.
        let output = rild_study_kit::Output::new(args.out.clone());
        let ctx =
            rild_study_kit::Context { observer: &rild_study_kit::Quiet, output: &output, options: &options };
        let start = std::time::Instant::now();
        std::hint::black_box(entry.run(&invocation, &ctx)?);
        run_s.push(start.elapsed().as_secs_f64());
    }
    // The first run also solves the record's references (the later ones find them in the
    // process's cache, as the runs of a sweep sharing the record do) and plans its FFTs.
    let run_first_s = run_s.first().copied().unwrap_or(f64::NAN);
    let (loop_s, run_s) = (median(loop_s), median(run_s));
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    let load_1min: Option<f64> = load.split_whitespace().next().and_then(|l| l.parse().ok());
    Ok(serde_json::json!({
        "scenario": "base-isolated",
        "controller": spec.name(),
        "record": args.record,
        "scale": args.scale,
        "steps": ag.len(),
        "repetitions": repetitions,
        "loop_s": loop_s,
        "run_s": run_s,
        "run_over_loop": run_s / loop_s,
        "run_first_s": run_first_s,
        "run_first_over_loop": run_first_s / loop_s,
        "load_average_1min": load_1min,
    }))
}

/// ns per step of the building alone on the same record: the loop's substructure (ZOH with
/// the interface accelerations) under the ground motion and no device force.
fn structure_only_ns(
    config: &ActuatorRthsConfig,
    prepared: &Prepared,
    ag: &[f64],
    repetitions: usize,
) -> crate::Result<f64> {
    let mut per_step_ns = Vec::with_capacity(repetitions);
    for _ in 0..repetitions {
        let mut sub = LinearSubstructure::new(
            &prepared.structure,
            &config.isolation_story,
            config.integrator,
            config.dt_s,
        )?;
        let start = std::time::Instant::now();
        structure_only_run(&mut sub, ag);
        per_step_ns.push(start.elapsed().as_secs_f64() * 1e9 / ag.len() as f64);
    }
    per_step_ns.sort_by(f64::total_cmp);
    Ok(per_step_ns[per_step_ns.len() / 2])
}

// The timed loops, kept out of line so that an instruction counter can attribute their cost
// (`valgrind --tool=callgrind`, then the inclusive cost of these two symbols divided by the
// steps); the call is once per record, so it does not change the timings.
#[inline(never)]
fn full_run(sim: &mut actuator::ActuatorLoop, ag: &[f64]) -> rild_rths::hybrid::Outcome {
    sim.run(ag, |_| {})
}

#[inline(never)]
fn structure_only_run(sub: &mut LinearSubstructure, ag: &[f64]) {
    use rild_dsp::Process as _;
    use rild_rths::hybrid::SubstructureInput;
    for a in ag {
        std::hint::black_box(sub.process(SubstructureInput {
            ground_acceleration_m_per_s2: *a,
            specimen_force_n: std::hint::black_box(0.0),
        }));
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn per_run_times_the_loop_and_the_whole_run_of_one_record() {
        let dir = std::env::temp_dir().join(format!("rild-bench-per-run-{}", std::process::id()));
        let args = super::Args {
            controller: "cfb".into(),
            record: "kobe-jma-ns".into(),
            scale: 0.3,
            repetitions: 1,
            json: true,
            per_run: true,
            main_job: false,
            out: dir.clone(),
        };
        let r = super::per_run_report(&args, 1).unwrap();
        let (loop_s, run_s) = (r["loop_s"].as_f64().unwrap(), r["run_s"].as_f64().unwrap());
        // Which is longer is the measurement's to say, not the test's.
        assert!(loop_s > 0.0 && run_s > 0.0, "{r}");
        assert_eq!(r["run_over_loop"].as_f64().unwrap(), run_s / loop_s);
        assert!(dir.join("kobe-jma-ns-30pct/summary.json").is_file());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_repetition_count_past_the_bound_is_refused_not_allocated() {
        let err = super::repetitions(usize::MAX).unwrap_err().to_string();
        assert!(err.contains("18446744073709551615") && err.contains("at most 10000"), "{err}");
        assert_eq!(super::repetitions(0).unwrap(), 1);
        assert_eq!(super::repetitions(super::MAX_REPETITIONS).unwrap(), super::MAX_REPETITIONS);
    }
}
