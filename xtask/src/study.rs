//! `cargo xtask study <name>`: the studies of the study layer that are not hybrid simulations
//! (numerical, background and beyond-the-source studies), one sub-subcommand each with the same
//! flags.

use std::path::PathBuf;

use clap::{Args as ClapArgs, Subcommand};
use rild_studies::background::{self, BackgroundStudy};
use rild_studies::config::{read_scenario, scenario_to_ron};
use rild_studies::estimator_sensitivity::{self, EstimatorSensitivityConfig};
use rild_studies::overrides::{Override, apply};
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
    /// Maxwell element plus ideal and curved-template negative stiffness against CFB and ideal
    /// RILD (docs/studies.md §6).
    Passive(StudyArgs),
    /// Noncausal RILD, Biot, Makris and CFB: moduli, transfer functions, loops, preceded
    /// displacement (docs/studies.md §7).
    CausalModels(StudyArgs),
    /// Viscous, Coulomb, MHF and RILD damping: loops, energy, SDOF comparison, transfer
    /// functions, pseudo-velocity spectrum (docs/studies.md §7).
    DampingTypes(StudyArgs),
    /// Beyond the source: bilinear and friction-pendulum isolators with CFB and the adaptive
    /// law against viscous damping of equal peak drift (docs/studies.md §10).
    NonlinearIsolation(StudyArgs),
    /// Beyond the source: a fitted spring–dashpot–inerter network approximating ideal RILD,
    /// against CFB and Maxwell + NSD (docs/studies.md §10).
    InerterRild(StudyArgs),
    /// V-D, A-D and the tracking resonator against the CWT ridge over sampling rates and
    /// ranges, uncontrolled building under full Hachinohe (docs/studies.md).
    EstimatorSensitivity(StudyArgs),
    /// The 10-DOF prototype under every record scaled to 0.3 m ideal-RILD drift, against a
    /// calibrated viscous damper and CFB (docs/studies.md §4).
    PrototypeCalibration(StudyArgs),
}

/// Flags every study shares.
#[derive(ClapArgs)]
pub struct StudyArgs {
    /// Scenario file (RON); default `fixtures/scenarios/<study>.ron`.
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Override any scenario field by its dotted path with a JSON value (repeatable), e.g.
    /// `--set loss_factor=0.6`.
    #[arg(long = "set", value_name = "PATH=VALUE")]
    set: Vec<String>,
    /// Output folder; default `target/rild/<study>`.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print summary.json to stdout and nothing else there.
    #[arg(long)]
    json: bool,
    /// Skip the SVG figures (where the study can).
    #[arg(long)]
    no_figures: bool,
    /// Print the effective scenario as RON and exit.
    #[arg(long)]
    print_scenario: bool,
}

impl StudyArgs {
    /// The scenario file (or the study's default) with the `--set` overrides applied.
    fn scenario<T: Serialize + DeserializeOwned + Clone>(
        &self,
        default: &std::path::Path,
    ) -> crate::Result<T> {
        let config: T = read_scenario(self.scenario.as_deref().unwrap_or(default))?;
        let sets: Vec<Override> = self.set.iter().map(|s| Override::parse(s)).collect::<Result<_, _>>()?;
        Ok(apply(&config, &sets)?)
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

fn default_scenario(name: &str) -> PathBuf {
    rild_structures::fixtures_dir().join("scenarios").join(format!("{name}.ron"))
}

/// Runs `cargo xtask study …`.
pub fn run(args: &Args) -> crate::Result {
    let started = std::time::Instant::now();
    match &args.study {
        Study::Passive(a) => background_study::<background::passive::PassiveConfig>(a),
        Study::CausalModels(a) => background_study::<background::causal_models::CausalModelsConfig>(a),
        Study::DampingTypes(a) => background_study::<background::damping_types::DampingTypesConfig>(a),
        Study::InerterRild(a) => background_study::<background::inerter::InerterConfig>(a),
        Study::NonlinearIsolation(a) => {
            background_study::<background::nonlinear_isolation::NonlinearIsolationConfig>(a)
        }
        Study::EstimatorSensitivity(a) => {
            let name = estimator_sensitivity::NAME;
            let config: EstimatorSensitivityConfig = a.scenario(&default_scenario(name))?;
            if a.print_scenario {
                return crate::print_out(&(scenario_to_ron(&config)? + "\n"));
            }
            let out = a.out(name);
            let summary = estimator_sensitivity::run(&config, &out, !a.no_figures)?;
            a.finish(&summary, &estimator_sensitivity::table(&summary), &out, started)
        }
        Study::PrototypeCalibration(a) => {
            let name = "prototype-calibration";
            let config: PrototypeCalibrationConfig = a.scenario(&default_scenario(name))?;
            if a.print_scenario {
                return crate::print_out(&(scenario_to_ron(&config)? + "\n"));
            }
            let out = a.out(name);
            let summary = prototype_calibration::run(&config, &out, !a.no_figures)?;
            a.finish(&summary, &prototype_calibration::report(&summary), &out, started)
        }
    }
}

fn background_study<S: BackgroundStudy>(a: &StudyArgs) -> crate::Result {
    let started = std::time::Instant::now();
    let config: S = a.scenario(&S::default_scenario())?;
    if a.print_scenario {
        return crate::print_out(&(scenario_to_ron(&config)? + "\n"));
    }
    let out = a.out(S::NAME);
    let report = background::run(&config, &out)?;
    a.finish(&report.summary, &report.text, &out, started)
}
