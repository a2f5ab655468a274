//! `cargo xtask study <name>`: the studies of the study layer that are not hybrid simulations
//! (numerical and background studies), each with its own scenario file.

use std::path::PathBuf;

use clap::{Args as ClapArgs, Subcommand};
use rild_studies::config::read_scenario;
use rild_studies::estimator_sensitivity::{self, EstimatorSensitivityConfig};
use rild_studies::overrides::Override;
use rild_studies::prototype_calibration::{self, PrototypeCalibrationConfig};
use serde::Serialize;
use serde::de::DeserializeOwned;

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
    /// The 10-DOF prototype under every record scaled to 0.3 m ideal-RILD drift, against a
    /// calibrated viscous damper and CFB (docs/studies.md §4).
    PrototypeCalibration(Common),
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
    /// Override any scenario field by its dotted path, with a JSON value (repeatable).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    set: Vec<String>,
}

impl Common {
    /// The scenario file (or the study's default) with the `--set` overrides applied.
    fn scenario<T: Serialize + DeserializeOwned + Clone>(&self, name: &str) -> crate::Result<T> {
        let path = self
            .scenario
            .clone()
            .unwrap_or_else(|| rild_structures::fixtures_dir().join("scenarios").join(format!("{name}.ron")));
        let config: T = read_scenario(&path)?;
        let sets: Vec<Override> = self.set.iter().map(|s| Override::parse(s)).collect::<Result<_, _>>()?;
        Ok(rild_studies::overrides::apply(&config, &sets)?)
    }

    fn out(&self, name: &str) -> PathBuf {
        self.out.clone().unwrap_or_else(|| PathBuf::from("target/rild").join(name))
    }

    /// Prints `summary` as JSON (`--json`) or the study's text and where it wrote.
    fn finish<S: Serialize>(
        &self,
        summary: &S,
        text: &str,
        out: &std::path::Path,
        started: std::time::Instant,
    ) -> crate::Result {
        if self.json {
            crate::print_out(&format!("{}\n", serde_json::to_string_pretty(summary)?))
        } else {
            crate::print_out(&format!(
                "{text}\nwrote {} in {:.1} s\n",
                out.display(),
                started.elapsed().as_secs_f64()
            ))
        }
    }
}

/// Runs the chosen study.
pub fn run(args: &Args) -> crate::Result {
    let started = std::time::Instant::now();
    match &args.study {
        Study::EstimatorSensitivity(c) => {
            let name = estimator_sensitivity::NAME;
            let config: EstimatorSensitivityConfig = c.scenario(name)?;
            let out = c.out(name);
            let summary = estimator_sensitivity::run(&config, &out, !c.no_figures)?;
            c.finish(&summary, &estimator_sensitivity::table(&summary), &out, started)
        }
        Study::PrototypeCalibration(c) => {
            let name = "prototype-calibration";
            let config: PrototypeCalibrationConfig = c.scenario(name)?;
            let out = c.out(name);
            let summary = prototype_calibration::run(&config, &out, !c.no_figures)?;
            c.finish(&summary, &prototype_calibration::report(&summary), &out, started)
        }
    }
}
