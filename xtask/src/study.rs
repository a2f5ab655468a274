//! `cargo xtask study <name>`: the studies that are not hybrid simulations (numerical and
//! background studies), each with its own scenario file and flags.

use std::path::PathBuf;

use clap::{Args as ClapArgs, Subcommand};
use rild_studies::config::read_scenario;
use rild_studies::prototype_calibration::{self, PrototypeCalibrationConfig};

/// Arguments of `cargo xtask study`.
#[derive(ClapArgs)]
pub struct Args {
    #[command(subcommand)]
    study: StudyCommand,
}

#[derive(Subcommand)]
enum StudyCommand {
    /// The 10-DOF prototype under every record scaled to 0.3 m ideal-RILD drift, against a
    /// calibrated viscous damper and CFB (docs/studies.md §4).
    PrototypeCalibration(CommonArgs),
}

/// Flags every such study takes.
#[derive(ClapArgs)]
pub struct CommonArgs {
    /// Scenario file (RON); default `fixtures/scenarios/<study>.ron`.
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Output folder; default `target/rild/<study>`.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print summary.json to stdout and nothing else there.
    #[arg(long)]
    json: bool,
    /// Override any scenario field by its dotted path, with a JSON value (repeatable).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    set: Vec<String>,
}

/// Runs `cargo xtask study …`.
pub fn run(args: &Args) -> crate::Result {
    match &args.study {
        StudyCommand::PrototypeCalibration(a) => {
            let config: PrototypeCalibrationConfig =
                read_scenario(a.scenario.as_deref().unwrap_or(&prototype_calibration::default_scenario()))?;
            let sets: Vec<rild_studies::overrides::Override> = a
                .set
                .iter()
                .map(|s| rild_studies::overrides::Override::parse(s))
                .collect::<Result<_, _>>()?;
            let config = rild_studies::overrides::apply(&config, &sets)?;
            let out = a.out.clone().unwrap_or_else(|| PathBuf::from("target/rild/prototype-calibration"));
            let summary = prototype_calibration::run(&config, &out)?;
            if a.json {
                crate::print_out(&(serde_json::to_string_pretty(&summary)? + "\n"))
            } else {
                crate::print_out(&format!(
                    "{}wrote {}\n",
                    prototype_calibration::report(&summary),
                    out.display()
                ))
            }
        }
    }
}
