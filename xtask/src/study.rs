//! `cargo xtask study <name>`: the background and beyond-the-source studies of
//! `rild_studies::background`, one sub-subcommand each with the same flags.

use std::path::PathBuf;

use clap::{Args as ClapArgs, Subcommand};
use rild_studies::background::{self, BackgroundStudy};
use rild_studies::config::{read_scenario, scenario_to_ron};
use rild_studies::overrides::{Override, apply};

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
    /// Print the effective scenario as RON and exit.
    #[arg(long)]
    print_scenario: bool,
}

/// Runs `cargo xtask study …`.
pub fn run(args: &Args) -> crate::Result {
    match &args.study {
        Study::Passive(a) => study::<background::passive::PassiveConfig>(a),
        Study::CausalModels(a) => study::<background::causal_models::CausalModelsConfig>(a),
        Study::DampingTypes(a) => study::<background::damping_types::DampingTypesConfig>(a),
        Study::InerterRild(a) => study::<background::inerter::InerterConfig>(a),
        Study::NonlinearIsolation(a) => study::<background::nonlinear_isolation::NonlinearIsolationConfig>(a),
    }
}

fn study<S: BackgroundStudy>(a: &StudyArgs) -> crate::Result {
    let config: S = read_scenario(a.scenario.as_deref().unwrap_or(&S::default_scenario()))?;
    let sets: Vec<Override> = a.set.iter().map(|s| Override::parse(s)).collect::<Result<_, _>>()?;
    let config = apply(&config, &sets)?;
    if a.print_scenario {
        return crate::print_out(&(scenario_to_ron(&config)? + "\n"));
    }
    let out = a.out.clone().unwrap_or_else(|| PathBuf::from("target/rild").join(S::NAME));
    let started = std::time::Instant::now();
    let report = background::run(&config, &out)?;
    if a.json {
        crate::print_out(&(serde_json::to_string_pretty(&report.summary)? + "\n"))
    } else {
        crate::print_out(&format!(
            "{}\nwrote {} in {:.1} s\n",
            report.text,
            out.display(),
            started.elapsed().as_secs_f64()
        ))
    }
}
