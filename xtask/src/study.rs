//! `cargo xtask study <name>`: the studies of the study layer that are not building RTHS runs.

use std::path::PathBuf;

use clap::{Args as ClapArgs, Subcommand};
use rild_studies::config::read_scenario;
use rild_studies::estimator_sensitivity::{self, EstimatorSensitivityConfig};

/// Arguments of `cargo xtask study`.
#[derive(ClapArgs)]
pub struct Args {
    #[command(subcommand)]
    study: Study,
}

#[derive(Subcommand)]
enum Study {
    /// V-D, A-D and the tracking resonator against the CWT ridge over sampling rates and
    /// ranges, uncontrolled building under full Hachinohe (docs/studies.md).
    EstimatorSensitivity(Common),
}

/// Options every study here shares.
#[derive(ClapArgs)]
struct Common {
    /// Scenario file (RON); default `fixtures/scenarios/<study>.ron`.
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Output folder; default `target/rild/<study>`.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print summary.json to stdout and nothing else there.
    #[arg(long)]
    json: bool,
    /// Skip the SVG figures.
    #[arg(long)]
    no_figures: bool,
}

/// Runs the chosen study.
pub fn run(args: &Args) -> crate::Result {
    match &args.study {
        Study::EstimatorSensitivity(c) => {
            let name = estimator_sensitivity::NAME;
            let path = c.scenario.clone().unwrap_or_else(|| {
                rild_structures::fixtures_dir().join("scenarios").join(format!("{name}.ron"))
            });
            let config: EstimatorSensitivityConfig = read_scenario(&path)?;
            let out = c.out.clone().unwrap_or_else(|| PathBuf::from("target/rild").join(name));
            let started = std::time::Instant::now();
            let summary = estimator_sensitivity::run(&config, &out, !c.no_figures)?;
            if c.json {
                crate::print_out(&format!("{}\n", serde_json::to_string_pretty(&summary)?))
            } else {
                crate::print_out(&format!(
                    "{}\nwrote {} in {:.1} s\n",
                    estimator_sensitivity::table(&summary),
                    out.display(),
                    started.elapsed().as_secs_f64()
                ))
            }
        }
    }
}
