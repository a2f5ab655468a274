//! `cargo xtask rths <scenario>`: real-time hybrid simulations.

use std::path::PathBuf;

use clap::{Args as ClapArgs, Subcommand};
use rild_rths::compensator::AdaptiveModelBasedConfig;
use rild_rths::hybrid::Pacing;
use rild_studies::base_isolated::{self, CompensatorChoice, ControllerName, RecordChoice, RunOptions};
use rild_studies::overrides::Override;

/// Arguments of `cargo xtask rths`.
#[derive(ClapArgs)]
pub struct Args {
    #[command(subcommand)]
    scenario: Scenario,
}

#[derive(Subcommand)]
enum Scenario {
    /// 5-story base-isolated building, 200 kN MR damper on a simulated actuator (scenarios.md §1).
    BaseIsolated(BaseIsolatedArgs),
    /// The RTHS benchmark control problem (Silva et al. 2020; scenarios.md §8).
    Benchmark(crate::rths_benchmark::Args),
}

/// Options of `rths base-isolated`; each overrides the scenario file.
#[derive(ClapArgs)]
#[allow(clippy::struct_excessive_bools, reason = "each is an independent command-line switch")]
struct BaseIsolatedArgs {
    /// Scenario file (RON).
    #[arg(long, default_value_os_t = base_isolated::default_config_path())]
    scenario: PathBuf,
    /// Record name (e.g. kobe-jma-ns) or path; replaces the scenario's records (repeatable,
    /// each paired with the --scale at the same position, or 1.0).
    #[arg(long)]
    record: Vec<String>,
    /// Amplitude scale of the record at the same position.
    #[arg(long, allow_hyphen_values = true)]
    scale: Vec<f64>,
    /// Controllers to run (repeatable): cfb, adaptive-vd, adaptive-ad, passive-on, passive-off.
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
    /// Output folder (one subfolder per record).
    #[arg(long, default_value = "target/rild/base-isolated")]
    out: PathBuf,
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
        Scenario::BaseIsolated(a) => base_isolated_cmd(a),
        Scenario::Benchmark(a) => crate::rths_benchmark::run(a),
    }
}

fn base_isolated_cmd(a: &BaseIsolatedArgs) -> crate::Result {
    let mut config = base_isolated::read_config(&a.scenario)?;
    if !a.record.is_empty() {
        config.records = a
            .record
            .iter()
            .enumerate()
            .map(|(i, name)| RecordChoice {
                name: name.clone(),
                scale: a.scale.get(i).copied().unwrap_or(1.0),
            })
            .collect();
    } else if !a.scale.is_empty() {
        return Err("--scale needs --record".into());
    }
    if !a.controller.is_empty() {
        config.controllers =
            a.controller.iter().map(|c| ControllerName::parse(c)).collect::<Result<_, _>>()?;
    }
    if let Some(eta) = a.eta {
        config.loss_factor = eta;
    }
    if let Some(dt) = a.dt {
        config.dt_s = dt;
    }
    if let Some(c) = &a.compensator {
        config.compensator = match c.as_str() {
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
    }
    let sets: Vec<Override> = a.set.iter().map(|s| Override::parse(s)).collect::<Result<_, _>>()?;
    let config = rild_studies::overrides::apply(&config, &sets)?;
    if a.print_scenario {
        println!("{}", base_isolated::config_to_ron(&config)?);
        return Ok(());
    }
    let options = RunOptions {
        out_dir: a.out.clone(),
        figures: !a.no_figures,
        quiet: a.json,
        paced: a.paced.then_some(if a.pacing == "sleep" { Pacing::Sleep } else { Pacing::Spin }),
    };
    let started = std::time::Instant::now();
    let results = base_isolated::run(&config, &options, |text| {
        if !a.json {
            println!("{text}");
        }
    })?;
    if a.json {
        let all: Vec<_> = results.iter().map(|r| &r.summary).collect();
        println!("{}", serde_json::to_string_pretty(&all)?);
    } else {
        for r in &results {
            println!("wrote {}", r.out_dir.display());
        }
        println!("done in {:.1} s", started.elapsed().as_secs_f64());
    }
    Ok(())
}
