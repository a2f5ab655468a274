//! `cargo xtask opensees-site [--port P] [--scenario FILE] [--set key=value]...`: rild's MR
//! damper, tracking law, controller and servo actuator as the experimental site behind
//! OpenSees' `adapter` element (docs/opensees.md). It connects to the element, serves one
//! run of the scenario's record and writes summary.json, timeseries.csv and scenario.ron.

use std::fmt::Write as _;
use std::path::PathBuf;

use rild_rths::adapter::{AdapterSettings, ByteOrder, InterfaceRates, LinkNodes};
use rild_studies::actuator::ActuatorRthsConfig;
use rild_studies::opensees_site::{self, SiteOptions};
use rild_study_kit::overrides::Override;

/// How the link's velocity and acceleration come from the reported deformations.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
enum Rates {
    /// Backward differences: right for any OpenSees integrator, half a step late.
    BackwardDifference,
    /// Exact for `integrator('Newmark', 0.5, 0.25)` with a model that converges exactly per step.
    NewmarkAverageAcceleration,
}

/// Arguments of `cargo xtask opensees-site`.
#[derive(clap::Args)]
pub struct Args {
    /// The adapter element's ipPort.
    #[arg(long, default_value_t = 8090)]
    port: u16,
    /// Host OpenSees runs on.
    #[arg(long, default_value = "127.0.0.1")]
    host: String,
    /// Scenario file (RON); default `fixtures/scenarios/base-isolated.ron`.
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Override a scenario field, e.g. `--set sensors.force.noise_rms=200` (repeatable).
    #[arg(long)]
    set: Vec<String>,
    /// Controller (a name from the scenario: cfb, adaptive-vd, passive-on, …).
    #[arg(long, default_value = "cfb")]
    controller: String,
    /// Record of the scenario to serve (its scale is the scenario's).
    #[arg(long, default_value = "kobe-jma-ns")]
    record: String,
    /// The adapter element's -stif value k (N/m); the model must use the same.
    #[arg(long, default_value_t = 1000.0)]
    adapter_stiffness: f64,
    /// The element has two nodes (`-node i j -dof 1 -dof 1 -stif k -k -k k`) instead of one.
    #[arg(long)]
    two_nodes: bool,
    /// The OpenSees host is big-endian.
    #[arg(long)]
    big_endian: bool,
    /// How the controller's and compensator's link velocity and acceleration are derived.
    #[arg(long, value_enum, default_value_t = Rates::BackwardDifference)]
    rates: Rates,
    /// Seconds to keep trying to connect.
    #[arg(long, default_value_t = 120.0)]
    connect_timeout: f64,
    /// Longest wait for one step's reply (s).
    #[arg(long, default_value_t = 30.0)]
    step_timeout: f64,
    /// Output folder.
    #[arg(long, default_value = "target/rild/opensees-site")]
    out: PathBuf,
    /// Write the ground acceleration the run uses (m/s², one sample per loop step, one per
    /// line) to this file and exit: the OpenSees model must be driven by exactly these samples.
    #[arg(long)]
    write_ground: Option<PathBuf>,
    /// Print the effective scenario (after `--set`) and exit.
    #[arg(long)]
    print_scenario: bool,
}

/// The adapter settings the flags give, checked (every timeout converts to a `Duration`).
pub(crate) fn adapter_settings(args: &Args) -> crate::Result<AdapterSettings> {
    let settings = AdapterSettings {
        host: args.host.clone(),
        port: args.port,
        nodes: if args.two_nodes { LinkNodes::Two } else { LinkNodes::One },
        stiffness_n_per_m: args.adapter_stiffness,
        byte_order: if args.big_endian { ByteOrder::Big } else { ByteOrder::Little },
        connect_timeout_s: args.connect_timeout,
        step_timeout_s: args.step_timeout,
        rates: match args.rates {
            Rates::BackwardDifference => InterfaceRates::BackwardDifference,
            Rates::NewmarkAverageAcceleration => InterfaceRates::NewmarkAverageAcceleration,
        },
    };
    settings.validate()?;
    Ok(settings)
}

/// Serves one run and prints its report.
pub fn run(args: &Args) -> crate::Result {
    let path = args
        .scenario
        .clone()
        .unwrap_or_else(|| rild_structures::fixtures_dir().join("scenarios/base-isolated.ron"));
    let base: ActuatorRthsConfig = rild_study_kit::read_scenario(&path)?;
    let sets: Vec<Override> = args.set.iter().map(|s| Override::parse(s)).collect::<Result<_, _>>()?;
    let config = rild_study_kit::overrides::apply(&base, &sets)?;
    if args.print_scenario {
        return crate::print_out(&(rild_study_kit::scenario_to_ron(&config)? + "\n"));
    }
    if let Some(file) = &args.write_ground {
        let ground = opensees_site::ground_motion(&config, &args.record)?;
        let text = ground.iter().fold(String::new(), |mut text, a| {
            let _ = writeln!(text, "{a:.17e}");
            text
        });
        rild_study_kit::outputs::write_text(file, &text)?;
        return crate::print_out(&format!(
            "wrote {} samples at dt = {} s to {}\n",
            ground.len(),
            config.dt_s,
            file.display()
        ));
    }
    let options = SiteOptions {
        adapter: adapter_settings(args)?,
        controller: args.controller.clone(),
        record: args.record.clone(),
        out_dir: args.out.clone(),
    };
    eprintln!(
        "opensees-site: {} under {} at {} Hz; connecting to the adapter at {}:{} …",
        args.controller,
        args.record,
        1.0 / config.dt_s,
        args.host,
        args.port
    );
    let r = opensees_site::serve(&config, &options)?;
    crate::print_out(&format!(
        "steps {}/{}  ended: {}\n\
         round trip per step: mean {:.1} µs, p50 {:.1} µs, p99 {:.1} µs, p99.9 {:.1} µs, max {:.1} µs\n\
         coupled steps per second {:.0} (wall {:.2} s)\n\
         peak deformation {:.4} m, peak device force {:.1} kN\n\
         wrote summary.json, timeseries.csv, scenario.ron to {}\n",
        r.steps_done,
        r.steps,
        r.ended,
        r.round_trip_mean_ns * 1e-3,
        r.round_trip.p50_ns as f64 * 1e-3,
        r.round_trip.p99_ns as f64 * 1e-3,
        r.round_trip.p999_ns as f64 * 1e-3,
        r.round_trip.max_ns as f64 * 1e-3,
        r.steps_per_second,
        r.wall_s,
        r.peak_deformation_m,
        r.peak_device_force_n * 1e-3,
        args.out.display()
    ))?;
    if r.completed { Ok(()) } else { Err(format!("the run stopped early: {}", r.ended).into()) }
}
