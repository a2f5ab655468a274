//! `cargo xtask run <study>` and its aliases `cargo xtask rths base-isolated | inter-story |
//! benchmark`: parse the flags, apply them to the study's scenario file, draw progress bars and
//! print what the runner reports.

use std::path::PathBuf;

use clap::{Args as ClapArgs, Subcommand};
use rild_rths::compensator::AdaptiveModelBasedConfig;
use rild_rths::hybrid::Pacing;
use rild_studies::base_isolated::BaseIsolated;
use rild_studies::config::{CompensatorChoice, ControllerSpec, RecordChoice, read_scenario, scenario_to_ron};
use rild_studies::experiment::Experiment;
use rild_studies::inter_story::InterStory;
use rild_studies::overrides::Override;
use rild_studies::runner::{self, Observer, RunOptions, Study};
use rild_studies::shake_table_inter_story::ShakeTableInterStory;
use rild_studies::shake_table_specimen::ShakeTableSpecimen;

/// Arguments of `cargo xtask rths`.
#[derive(ClapArgs)]
pub struct Args {
    #[command(subcommand)]
    scenario: Scenario,
}

#[derive(Subcommand)]
enum Scenario {
    /// 5-story base-isolated building, 200 kN MR damper on a simulated actuator (docs/studies.md §1).
    BaseIsolated(StudyArgs),
    /// 14-story inter-story isolated building, 20 MR dampers across story 10 (docs/studies.md §2).
    InterStory(StudyArgs),
    /// 10-DOF prototype, floor 10 physical on a simulated shake table under floors 1–9
    /// numerical (docs/studies.md §4).
    ShakeTableInterStory(StudyArgs),
    /// The RTHS benchmark control problem (Silva et al. 2020; docs/studies.md §8).
    Benchmark(crate::rths_benchmark::Args),
}

/// Arguments of `cargo xtask shake-table`.
#[derive(ClapArgs)]
pub struct ShakeTableArgs {
    #[command(subcommand)]
    scenario: ShakeTableScenario,
}

#[derive(Subcommand)]
enum ShakeTableScenario {
    /// The base-isolated SDOF specimen with the small MR damper on a simulated shake table
    /// (docs/studies.md §3).
    Specimen(StudyArgs),
}

/// Arguments of `cargo xtask run`.
#[derive(ClapArgs)]
pub struct RunArgs {
    /// The study: base-isolated, inter-story, shake-table-specimen or shake-table-inter-story (the benchmark has its own flags: `cargo xtask
    /// rths benchmark --help`).
    study: String,
    #[command(flatten)]
    args: StudyArgs,
}

/// Options of a building study; each overrides the scenario file.
#[derive(ClapArgs)]
#[allow(clippy::struct_excessive_bools, reason = "each is an independent command-line switch")]
pub struct StudyArgs {
    /// Scenario file (RON); default `fixtures/scenarios/<study>.ron`.
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Record name (e.g. kobe-jma-ns) or path; replaces the scenario's records (repeatable,
    /// each paired with the --scale at the same position, or 1.0).
    #[arg(long)]
    record: Vec<String>,
    /// Amplitude scale of the record at the same position.
    #[arg(long, allow_hyphen_values = true)]
    scale: Vec<f64>,
    /// Controllers to run (repeatable): cfb, adaptive-vd, adaptive-ad, passive-on, passive-off,
    /// or a name the scenario defines (e.g. cfb-superstructure).
    #[arg(long)]
    controller: Vec<String>,
    /// Loss factor η of ideal RILD and of the CFB controllers.
    #[arg(long, allow_hyphen_values = true)]
    eta: Option<f64>,
    /// Compensator: none, poly1, poly2, poly3 (with --delay-ms), adaptive.
    #[arg(long)]
    compensator: Option<String>,
    /// Prediction horizon or initial delay estimate of the compensator (ms).
    #[arg(long, default_value_t = 12.0, allow_hyphen_values = true)]
    delay_ms: f64,
    /// Loop step (s).
    #[arg(long, allow_hyphen_values = true)]
    dt: Option<f64>,
    /// Output folder (one subfolder per record); default `target/rild/<study>`.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print summary.json (an array, one object per record) to stdout and nothing else there.
    #[arg(long)]
    json: bool,
    /// Skip the SVG figures.
    #[arg(long)]
    no_figures: bool,
    /// Override any scenario field by its dotted path, with a JSON value (repeatable), e.g.
    /// `--set tracking_deadband_n=5000 --set adaptive.sampling_range_s=3.4 --set
    /// sensors.force.noise_rms=200`; applied after the flags above.
    #[arg(long = "set", value_name = "PATH=VALUE")]
    set: Vec<String>,
    /// Print the effective scenario (the file with every flag and `--set` applied) as RON and
    /// exit: the list of fields `--set` can reach, and a record of what a run will use.
    #[arg(long)]
    print_scenario: bool,
    /// Run each controller against the wall clock at the loop rate (Linux, soft real time)
    /// and report deadline misses and step-latency percentiles; choose one --controller and a
    /// short record, since this takes the record's duration per controller.
    #[arg(long)]
    paced: bool,
    /// How `--paced` waits for each step: `spin` (busy-wait, one core) or `sleep` (sleep until
    /// 100 µs before, then spin).
    #[arg(long, default_value = "spin", value_parser = ["spin", "sleep"])]
    pacing: String,
}

/// Runs `cargo xtask rths …`.
pub fn run(args: &Args) -> crate::Result {
    match &args.scenario {
        Scenario::BaseIsolated(a) => study::<BaseIsolated>(a),
        Scenario::InterStory(a) => study::<InterStory>(a),
        Scenario::ShakeTableInterStory(a) => study::<ShakeTableInterStory>(a),
        Scenario::Benchmark(a) => crate::rths_benchmark::run(a),
    }
}

/// Runs `cargo xtask shake-table …`.
pub fn run_shake_table(args: &ShakeTableArgs) -> crate::Result {
    match &args.scenario {
        ShakeTableScenario::Specimen(a) => study::<ShakeTableSpecimen>(a),
    }
}

/// Runs `cargo xtask run <study> …`.
pub fn run_named(args: &RunArgs) -> crate::Result {
    match args.study.as_str() {
        BaseIsolated::NAME => study::<BaseIsolated>(&args.args),
        InterStory::NAME => study::<InterStory>(&args.args),
        ShakeTableSpecimen::NAME => study::<ShakeTableSpecimen>(&args.args),
        ShakeTableInterStory::NAME => study::<ShakeTableInterStory>(&args.args),
        "benchmark" => Err("the benchmark has its own flags: run `cargo xtask rths benchmark --help`".into()),
        other => {
            Err(format!("unknown study `{other}`; choose from base-isolated, inter-story, shake-table-specimen, shake-table-inter-story, benchmark").into())
        }
    }
}

/// The scenario file with the flags and `--set` overrides applied.
fn effective_config<E: Experiment>(a: &StudyArgs, default: &std::path::Path) -> crate::Result<E> {
    let mut config: E = read_scenario(a.scenario.as_deref().unwrap_or(default))?;
    if !a.record.is_empty() {
        let records = a
            .record
            .iter()
            .enumerate()
            .map(|(i, name)| RecordChoice {
                name: name.clone(),
                scale: a.scale.get(i).copied().unwrap_or(1.0),
                scale_to_reference_drift_m: None,
                note: None,
                window_s: None,
            })
            .collect();
        config.set_records(records);
    } else if !a.scale.is_empty() {
        return Err("--scale needs --record".into());
    }
    if !a.controller.is_empty() {
        let configured = config.controllers().to_vec();
        let controllers =
            a.controller.iter().map(|c| ControllerSpec::parse(c, &configured)).collect::<Result<_, _>>()?;
        config.set_controllers(controllers);
    }
    if let Some(eta) = a.eta {
        config.set_loss_factor(eta);
    }
    if let Some(dt) = a.dt {
        config.set_dt_s(dt);
    }
    if let Some(c) = &a.compensator {
        // A delay is a physical lag: finite, non-negative and below a second (an RTHS transfer
        // system lags by 1–50 ms).
        if !(a.delay_ms.is_finite() && (0.0..1000.0).contains(&a.delay_ms)) {
            return Err(format!("--delay-ms {}: must be a finite delay from 0 to 1000 ms", a.delay_ms).into());
        }
        let choice = match c.as_str() {
            "none" => CompensatorChoice::None,
            "poly1" => CompensatorChoice::Polynomial { order: 1, delay_ms: a.delay_ms },
            "poly2" => CompensatorChoice::Polynomial { order: 2, delay_ms: a.delay_ms },
            "poly3" => CompensatorChoice::Polynomial { order: 3, delay_ms: a.delay_ms },
            "adaptive" => CompensatorChoice::Adaptive(AdaptiveModelBasedConfig::for_delay_ms(a.delay_ms)),
            other => {
                return Err(format!(
                    "unknown compensator `{other}`; choose none, poly1, poly2, poly3 or adaptive"
                )
                .into());
            }
        };
        config.set_compensator(choice);
    }
    let sets: Vec<Override> = a.set.iter().map(|s| Override::parse(s)).collect::<Result<_, _>>()?;
    Ok(rild_studies::overrides::apply(&config, &sets)?)
}

/// Progress bars on stderr (hidden for `--json`) and the runner's text on stdout.
struct Console {
    bar: indicatif::ProgressBar,
    quiet: bool,
}

impl Observer for Console {
    fn case_started(&self, label: &str, steps: usize) {
        if self.quiet {
            return;
        }
        self.bar.reset();
        self.bar.set_length(steps as u64);
        self.bar.set_message(label.to_owned());
        self.bar.set_draw_target(indicatif::ProgressDrawTarget::stderr());
    }

    fn case_progress(&self, done: usize) {
        self.bar.set_position(done as u64);
    }

    fn case_finished(&self) {
        self.bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }

    fn report(&self, text: &str) {
        if !self.quiet {
            let _ = crate::print_out(&format!("{text}\n"));
        }
    }

    fn warn(&self, text: &str) {
        self.bar.suspend(|| eprintln!("warning: {text}"));
    }
}

fn study<S: Study>(a: &StudyArgs) -> crate::Result {
    let config: S::Config = effective_config(a, &S::default_scenario())?;
    if a.print_scenario {
        return crate::print_out(&(scenario_to_ron(&config)? + "\n"));
    }
    let options = RunOptions {
        out_dir: a.out.clone().unwrap_or_else(|| PathBuf::from("target/rild").join(S::NAME)),
        figures: !a.no_figures,
        paced: a.paced.then_some(if a.pacing == "sleep" { Pacing::Sleep } else { Pacing::Spin }),
    };
    let bar = indicatif::ProgressBar::hidden();
    bar.set_style(
        indicatif::ProgressStyle::with_template("{msg:>28} [{bar:40}] {percent:>3}%")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let console = Console { bar, quiet: a.json };
    let started = std::time::Instant::now();
    let results = runner::run::<S>(&config, &options, &console)?;
    if a.json {
        let all: Vec<_> = results.iter().map(|r| &r.summary).collect();
        crate::print_out(&(serde_json::to_string_pretty(&all)? + "\n"))?;
    } else {
        for r in &results {
            crate::print_out(&format!("wrote {}\n", r.out_dir.display()))?;
        }
        crate::print_out(&format!("done in {:.1} s\n", started.elapsed().as_secs_f64()))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use clap::Parser;
    use rild_studies::base_isolated::BaseIsolated;
    use rild_studies::runner::Study as _;

    use super::{StudyArgs, effective_config};

    #[derive(Parser)]
    struct Cli {
        #[command(flatten)]
        study: StudyArgs,
    }

    fn config_error(args: &[&str]) -> String {
        let cli = Cli::try_parse_from(std::iter::once("rths").chain(args.iter().copied())).unwrap();
        match effective_config::<<BaseIsolated as rild_studies::runner::Study>::Config>(
            &cli.study,
            &BaseIsolated::default_scenario(),
        ) {
            Ok(_) => String::new(),
            Err(e) => e.to_string(),
        }
    }

    #[test]
    fn a_delay_that_is_not_a_physical_lag_is_refused_by_name() {
        // The reproducer: `--delay-ms NaN` was silently ignored by the adaptive
        // compensator.
        for bad in ["NaN", "-1", "1000", "inf"] {
            let flag = format!("--delay-ms={bad}");
            let err = config_error(&["--compensator", "adaptive", &flag]);
            assert!(err.contains(&format!("--delay-ms {}", bad.parse::<f64>().unwrap())), "{bad}: {err}");
        }
        assert_eq!(config_error(&["--compensator", "adaptive", "--delay-ms=12"]), "");
    }
}
