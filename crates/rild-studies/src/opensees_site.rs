//! rild as the experimental site of an OpenSees model (`cargo xtask opensees-site`,
//! docs/opensees.md): the actuator experiment of a building scenario with its numerical
//! substructure replaced by OpenSees' adapter element. One specimen (the 200 kN MR damper,
//! its tracking law and controller, on the servo actuator with its compensator) is built
//! exactly as [`crate::actuator::build_loop`] builds it; each step the deformation OpenSees
//! reached is the actuator's target and the damper's measured force goes back. The run is
//! recorded like any study: `summary.json`, `timeseries.csv` and `scenario.ron`, atomically.

use std::path::{Path, PathBuf};
use std::time::Instant;

use rild_rths::RthsError;
use rild_rths::adapter::{AdapterClient, AdapterSettings, InterfaceRates, RemoteSubstructure};
use rild_rths::fixed_step::{FixedStepLoop, Outcome};
use rild_rths::latency::LatencyReport;
use serde::Serialize;

use rild_study_kit::staging::StagedDir;
use rild_study_kit::{RecordChoice, outputs, scenario_to_ron};

use crate::StudyError;
use crate::actuator::{ActuatorRthsConfig, SpecimenLoop, build_specimen_loop, settings_json};
use crate::case::Prepared;
use crate::config::ControllerSpec;
use crate::metrics::peak;

/// What the site serves besides the scenario.
#[derive(Clone, Debug)]
pub struct SiteOptions {
    /// The adapter element's address and settings.
    pub adapter: AdapterSettings,
    /// Controller name (one of the scenario's, or a built-in such as `cfb`).
    pub controller: String,
    /// Record name of one of the scenario's records (its scale is the scenario's).
    pub record: String,
    /// Output folder.
    pub out_dir: PathBuf,
}

/// How a served run went.
#[derive(Clone, Debug, Serialize)]
pub struct SiteReport {
    /// Steps of the record (what OpenSees must run).
    pub steps: usize,
    /// Steps exchanged.
    pub steps_done: usize,
    /// Whether every step ran.
    pub completed: bool,
    /// `completed`, the interlock that tripped, or the connection error.
    pub ended: String,
    /// Wall time of each step's exchange with OpenSees (send to reply), ns percentiles.
    pub round_trip: LatencyReport,
    /// Mean round trip (ns).
    pub round_trip_mean_ns: f64,
    /// Coupled steps per second of wall time (the whole loop: OpenSees' step, the exchange and
    /// rild's step).
    pub steps_per_second: f64,
    /// Wall time of the run (s).
    pub wall_s: f64,
    /// Largest |deformation| OpenSees reported (m).
    pub peak_deformation_m: f64,
    /// Largest |force| the damper produced, times the device count (N).
    pub peak_device_force_n: f64,
}

/// The record choice `name` of the scenario.
pub fn record_of<'a>(config: &'a ActuatorRthsConfig, name: &str) -> Result<&'a RecordChoice, StudyError> {
    let found = config.records.iter().find(|r| r.name == name).ok_or_else(|| StudyError::Scenario {
        path: "records".into(),
        message: format!(
            "no record named `{name}`; the scenario has {}",
            config.records.iter().map(|r| r.name.as_str()).collect::<Vec<_>>().join(", ")
        ),
    })?;
    let found_scale = if found.scale_to_reference_drift_m.is_some() {
        Some("scale_to_reference_drift_m")
    } else if found.scale_to_reference_force_n.is_some() {
        Some("scale_to_reference_force_n")
    } else {
        None
    };
    if let Some(field) = found_scale {
        return Err(StudyError::Scenario {
            path: format!("records({name}).{field}").into(),
            message: "the site runs without the noncausal reference; give the record a fixed scale"
                .to_owned(),
        });
    }
    Ok(found)
}

/// The ground motion of the served run at the loop step: what the OpenSees model must be
/// driven by, sample for sample (`cargo xtask opensees-site --write-ground`).
pub fn ground_motion(config: &ActuatorRthsConfig, record: &str) -> Result<Vec<f64>, StudyError> {
    let r = record_of(config, record)?;
    rild_study_kit::records::load_ground_motion(&r.name, r.scale, config.dt_s)
}

/// The site's loop: the building's specimen side around the remote substructure.
pub type SiteLoop = SpecimenLoop<RemoteSubstructure<std::net::TcpStream>>;

/// The site's loop of `spec` around `client`'s connection (a TCP stream when served; any
/// stream in the tests).
pub fn build_site<S: std::io::Read + std::io::Write>(
    config: &ActuatorRthsConfig,
    p: &Prepared,
    spec: &ControllerSpec,
    client: AdapterClient<S>,
    rates: InterfaceRates,
    steps: usize,
) -> Result<SpecimenLoop<RemoteSubstructure<S>>, StudyError> {
    let remote = RemoteSubstructure::new(client, config.dt_s, steps)
        .with_force_scale(config.device_count as f64)
        .with_rates(rates);
    build_specimen_loop(config, p, spec, remote, &["link".to_owned()], steps)
}

/// Connects to the adapter, serves the run and writes its outputs into `options.out_dir`,
/// staged: a complete run replaces an earlier one; a run that an interlock or the connection
/// stops early keeps every sample it has in `<out_dir>.incomplete` (`"complete": false`) and
/// reports why in [`SiteReport::ended`], leaving an earlier complete folder untouched.
pub fn serve(config: &ActuatorRthsConfig, options: &SiteOptions) -> Result<SiteReport, StudyError> {
    crate::actuator::validate(config)?;
    let p = crate::actuator::prepare(config)?;
    let spec = ControllerSpec::parse(&options.controller, &config.controllers)?;
    let record = record_of(config, &options.record)?.clone();
    let ground = ground_motion(config, &options.record)?;
    let steps = ground.len();
    let staged = StagedDir::create(&options.out_dir)?;
    let runtime = |e: rild_rths::adapter::AdapterError| StudyError::from(RthsError::from(e));
    let client = AdapterClient::connect(&options.adapter).map_err(runtime)?;
    let mut sim = build_site(config, &p, &spec, client, options.adapter.rates, steps)?;
    let started = Instant::now();
    let outcome = sim.run(&ground, |_| {});
    let wall_s = started.elapsed().as_secs_f64();
    let sub = &sim.components().substructure;
    let ended = match (sub.error(), outcome) {
        (Some(e), _) => format!("connection: {e}"),
        (None, Outcome::Stopped(trip)) => format!("interlock: {trip}"),
        (None, Outcome::Completed) => "completed".to_owned(),
    };
    let steps_done = sub.steps_done();
    let mut round_trips: Vec<u64> = sub.round_trip_ns().iter().copied().filter(|&ns| ns > 0).collect();
    let round_trip_mean_ns =
        round_trips.iter().map(|&ns| ns as f64).sum::<f64>() / round_trips.len().max(1) as f64;
    let round_trip_column: Vec<f64> = sub.round_trip_ns().iter().map(|&ns| ns as f64 * 1e-3).collect();
    let applied = sub.applied_force_n().to_vec();
    let completed = ended == "completed";
    // Dropping the loop closes the connection (and tells OpenSees to stop if the run ended early).
    let recorder = sim.into_recorder();
    let round_trip = LatencyReport::from_latencies(&mut round_trips, 0);
    let column = |c| recorder.column(c).unwrap_or_default();
    let report = SiteReport {
        steps,
        steps_done,
        completed,
        ended,
        round_trip,
        round_trip_mean_ns,
        steps_per_second: steps_done as f64 / wall_s.max(f64::MIN_POSITIVE),
        wall_s,
        peak_deformation_m: peak(&column(rild_rths::channel::Channel::TargetDisplacement)),
        peak_device_force_n: config.device_count as f64
            * peak(&column(rild_rths::channel::Channel::SpecimenForce)),
    };
    write_outputs(
        staged.path(),
        config,
        options,
        &p,
        &record,
        &report,
        &recorder,
        &applied,
        &round_trip_column,
    )?;
    if report.completed {
        staged.commit()?;
    } else {
        staged.keep_incomplete()?;
    }
    Ok(report)
}

#[allow(clippy::too_many_arguments, reason = "the pieces of one run's outputs")]
fn write_outputs(
    dir: &Path,
    config: &ActuatorRthsConfig,
    options: &SiteOptions,
    p: &Prepared,
    record: &RecordChoice,
    report: &SiteReport,
    recorder: &rild_rths::recorder::Recorder,
    applied_force_n: &[f64],
    round_trip_us: &[f64],
) -> Result<(), StudyError> {
    let every = config.csv_decimation.max(1);
    let decimate = |v: &[f64]| v.iter().step_by(every).copied().collect::<Vec<f64>>();
    let mut names: Vec<String> = recorder.names().to_vec();
    let mut columns: Vec<Vec<f64>> = recorder.columns().map(|c| decimate(&c)).collect();
    names.push("opensees_applied_force_n".to_owned());
    columns.push(decimate(applied_force_n));
    names.push("round_trip_us".to_owned());
    columns.push(decimate(round_trip_us));
    let refs: Vec<&[f64]> = columns.iter().map(Vec::as_slice).collect();
    outputs::write_csv(&dir.join("timeseries.csv"), &names, &refs)?;
    outputs::write_text(&dir.join("scenario.ron"), &scenario_to_ron(config)?)?;
    let summary = serde_json::json!({
        "energy": site_energy(config, recorder),
        "study": "opensees-site",
        "complete": report.completed,
        "record": record,
        "controller": options.controller,
        "dt_s": config.dt_s,
        "csv_decimation": every,
        "adapter": options.adapter,
        "report": report,
        "settings": settings_json(config, p),
    });
    outputs::write_json(&dir.join("summary.json"), &summary)
}

/// The energy block of a served run: the site knows the specimen's side of the balance only.
/// `devices_j` is what the dampers dissipated on the actuator's motion (`device_count ×
/// ∫F v dt`, as an actuator study's `devices_j`); the structure's terms (input, inherent
/// damping, stored energy) and so the coupling and the balance are the OpenSees model's, for
/// its own recorders, and stay `null` here.
fn site_energy(config: &ActuatorRthsConfig, recorder: &rild_rths::recorder::Recorder) -> serde_json::Value {
    use rild_rths::channel::Channel;
    let force: Vec<f64> = recorder
        .column(Channel::SpecimenForce)
        .unwrap_or_default()
        .iter()
        .map(|f| f * config.device_count as f64)
        .collect();
    let velocity = recorder.column(Channel::InterfaceVelocity).unwrap_or_default();
    let devices_j = crate::metrics::dissipated_energy_j(&force, &velocity, config.dt_s);
    serde_json::json!({
        "input_j": null,
        "inherent_damping_j": null,
        "devices_j": [devices_j],
        "stored_end_j": null,
        "coupling_j": null,
        "balance_error": null,
        "note": "the site serves the specimen only: the structure's energy terms are the OpenSees model's (its recorders)",
    })
}
