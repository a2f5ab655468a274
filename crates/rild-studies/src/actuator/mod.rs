//! The actuator-RTHS experiment that the building studies share (docs/studies.md §1–2): a
//! linear building as the numerical substructure, `device_count` identical 200 kN MR dampers
//! across one story of which one is the physical specimen on a simulated servo-hydraulic
//! actuator (its measured force times `device_count` is fed back), a controller and the
//! over-driven / back-driven tracking law, compared with ideal noncausal RILD across the same
//! story. A study of this kind is a scenario file plus the few lines that name it
//! ([`crate::base_isolated`], [`crate::inter_story`]).

use rild_control::{
    CommandUnit, ConstantCommandConfig, DesiredForceCommand, MrDamperModel, OverdrivenClippedConfig,
};
use rild_devices::{
    CoilDrive, LabSensor, LabSensorConfig, LargeMrDamper, LargeMrDamperConfig, ServoActuator,
    ServoActuatorConfig,
};
use rild_rths::components::{AnyCompensator, AnyController, AnyTrackingLaw};
use rild_rths::fault::{Fault, FaultyDevice, FaultyPlant, FaultySensor, SensorName};
use rild_rths::fixed_step::Pacing;
use rild_rths::hybrid::{Components, HybridSimulation, MotionSource, NumericalSubstructure, Sensors};
use rild_rths::interlock::Limits;
use rild_rths::sensor::ConditionedSensor;
use rild_rths::substructure::LinearSubstructure;
use rild_structures::Scheme;
use serde::{Deserialize, Serialize};

use rild_study_kit::{Observer, RecordChoice, Scenario};

use crate::StudyError;
use crate::case::{CaseOutcome, Prepared};
use crate::config::{
    AdaptiveSettings, CompensatorChoice, ControllerSettings, ControllerSpec, SensorSettings,
    TrackingLawChoice, TrackingSettings,
};
use crate::experiment::{Experiment, Shared, SharedMut, drive};
use crate::figures::FigureSet;
use crate::signals::{Signal, Signals};

mod engineering;
mod numerical;
mod signals;
mod validate;

pub use numerical::{StoryDevice, Transfer, build_loop as build_numerical_loop, story_device};
use signals::signals_with;
pub use validate::{validate, validate_records};

/// The scenario file of an actuator-RTHS building study. Units are in the field names.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorRthsConfig {
    /// Structure fixture name or path.
    pub structure: String,
    /// Label of the isolation story (the dampers' story).
    pub isolation_story: String,
    /// Label of the roof DOF (for the roof-acceleration figure).
    pub roof_floor: String,
    /// Identical dampers in parallel across the isolation story; one is the specimen and its
    /// measured force is multiplied by this.
    #[serde(default = "one")]
    pub device_count: usize,
    /// Loop step (s).
    pub dt_s: f64,
    /// Integration scheme of the numerical substructure: `"zoh"`, `"cr"`, `"rk4"` or
    /// `"newmark"`.
    pub integrator: Scheme,
    /// Loss factor `η` of the ideal RILD and of every CFB controller.
    pub loss_factor: f64,
    /// Records run in turn.
    pub records: Vec<RecordChoice>,
    /// Controllers compared with the noncausal reference.
    pub controllers: Vec<ControllerSpec>,
    /// Fixed CFB tuning frequency (Hz).
    pub cfb_frequency_hz: f64,
    /// Nominal frequency of the adaptive controllers (Hz), used until the window fills.
    pub nominal_frequency_hz: f64,
    /// Adaptive estimator settings.
    pub adaptive: AdaptiveSettings,
    /// Where the controllers' velocity and acceleration come from: `structure` (sensors on
    /// the building, here the numerical substructure) or `specimen` (the actuator).
    pub controller_motion: MotionSource,
    /// Coil current of passive-on (A).
    pub passive_on_current_a: f64,
    /// Deadband of the over-driven / back-driven clipped law (N).
    pub tracking_deadband_n: f64,
    /// The force-tracking law (default: the over-driven / back-driven clipped law).
    #[serde(default)]
    pub tracking: TrackingSettings,
    /// What links the building and the damper: the laboratory's actuator (default, an RTHS) or
    /// none ([`Transfer::Numerical`]).
    #[serde(default, skip_serializing_if = "Transfer::is_actuator")]
    pub transfer: Transfer,
    /// The 200 kN MR damper.
    pub damper: LargeMrDamperConfig,
    /// The actuator driving it.
    pub actuator: ServoActuatorConfig,
    /// Delay and dynamics compensation.
    pub compensator: CompensatorChoice,
    /// Sensors.
    pub sensors: SensorSettings,
    /// Safety interlocks.
    pub limits: Limits,
    /// Every how many loop samples a row goes into `timeseries.csv` and the figures
    /// (1 = full rate); the metrics always use every sample.
    pub csv_decimation: usize,
    /// Faults injected into every case (sensor dropout, stuck, spike or NaN; frame overrun;
    /// actuator saturation; coil open circuit); `summary.json` lists each with the steps it
    /// acted on.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub faults: Vec<Fault>,
    /// Damping ratio of the floor response spectra in `summary.json` (fraction of critical;
    /// default 0.05).
    #[serde(default = "crate::engineering::five_percent")]
    pub spectrum_damping_ratio: f64,
}

fn one() -> usize {
    1
}

/// Loads the structure and resolves the labels.
pub fn prepare(config: &ActuatorRthsConfig) -> Result<Prepared, StudyError> {
    Prepared::load(&config.structure, &config.isolation_story, &config.roof_floor)
}

/// The controller of `spec` for one device: `k` is the isolation stiffness over the device
/// count, so the devices together ask for `ηk_story·x̃`.
pub fn build_controller(
    config: &ActuatorRthsConfig,
    spec: &ControllerSpec,
    k: f64,
) -> Result<AnyController, StudyError> {
    controller_settings(config).build(spec, k)
}

pub(super) fn controller_settings(config: &ActuatorRthsConfig) -> ControllerSettings<'_> {
    ControllerSettings {
        dt_s: config.dt_s,
        loss_factor: config.loss_factor,
        cfb_frequency_hz: config.cfb_frequency_hz,
        nominal_frequency_hz: config.nominal_frequency_hz,
        adaptive: &config.adaptive,
    }
}

/// The force model the lag-aware law inverts: the scenario's own damper.
pub fn damper_model(d: &LargeMrDamperConfig) -> MrDamperModel {
    MrDamperModel {
        coil_resistance_ohm: d.coil_resistance_ohm,
        coil_inductance_h: d.coil_inductance_h,
        max_voltage_v: d.driver_max_voltage_v,
        max_current_a: d.max_current_a,
        field_time_constant_s: d.field_time_constant_s,
        saturation_current_a: d.saturation_current_a,
        yield_force_off_n: d.yield_force_off_n,
        yield_force_on_n: d.yield_force_on_n,
        viscous_damping_off_n_s_per_m: d.viscous_damping_off_n_s_per_m,
        viscous_damping_on_n_s_per_m: d.viscous_damping_on_n_s_per_m,
        yield_velocity_m_per_s: d.yield_velocity_m_per_s,
    }
}

/// The overdriven-and-clipped tracking law's settings from the scenario's damper and driver.
pub(super) fn overdriven_clipped(config: &ActuatorRthsConfig) -> OverdrivenClippedConfig {
    OverdrivenClippedConfig {
        coil_resistance_ohm: config.damper.coil_resistance_ohm,
        coil_inductance_h: config.damper.coil_inductance_h,
        max_voltage_v: config.damper.driver_max_voltage_v,
        max_current_a: config.damper.max_current_a,
        deadband_n: config.tracking_deadband_n,
    }
}

/// The tracking law of `spec` for `damper` (a constant command for the passive cases).
pub(super) fn build_law(
    config: &ActuatorRthsConfig,
    spec: &ControllerSpec,
    damper: &LargeMrDamper,
) -> Result<AnyTrackingLaw, StudyError> {
    let dt = config.dt_s;
    let err = |source| StudyError::Control { component: "tracking law".into(), source };
    // The damper is driven by a voltage-limited coil driver; passive-on holds its current
    // with the steady holding voltage R·i.
    let constant = |current_a: f64| -> Result<AnyTrackingLaw, StudyError> {
        let c =
            ConstantCommandConfig { command: damper.holding_voltage_v(current_a), unit: CommandUnit::Volts };
        Ok(AnyTrackingLaw::Constant(c.build(dt).map_err(err)?))
    };
    match spec {
        ControllerSpec::PassiveOn => constant(config.passive_on_current_a),
        ControllerSpec::PassiveOff => constant(0.0),
        ControllerSpec::SemiActiveBound { .. } => Ok(AnyTrackingLaw::DesiredForce(DesiredForceCommand)),
        _ if config.tracking.law == TrackingLawChoice::LagAware => Ok(AnyTrackingLaw::LagAware(
            config.tracking.lag_aware(damper_model(&config.damper)).build(dt).map_err(err)?,
        )),
        _ => Ok(AnyTrackingLaw::Overdriven(overdriven_clipped(config).build(dt).map_err(err)?)),
    }
}

/// The loop type of an actuator-RTHS building study.
pub type ActuatorLoop = SpecimenLoop<LinearSubstructure>;

/// The specimen side of the actuator RTHS (controller, tracking law, compensator, servo
/// actuator, 200 kN damper, lab sensors) around the numerical substructure `N`.
pub type SpecimenLoop<N> = HybridSimulation<
    N,
    AnyController,
    AnyTrackingLaw,
    AnyCompensator,
    FaultyPlant<ServoActuator>,
    FaultyDevice<LargeMrDamper>,
    FaultySensor<ConditionedSensor<LabSensor>>,
>;

/// Builds the hybrid simulation of one controller for `steps` samples.
pub fn build_loop(
    config: &ActuatorRthsConfig,
    p: &Prepared,
    spec: &ControllerSpec,
    steps: usize,
) -> Result<ActuatorLoop, StudyError> {
    build_specimen_loop(config, p, spec, build_substructure(config, p)?, p.structure.dof_labels(), steps)
}

/// The building as [`build_loop`] integrates it: the scenario's integrator and step, the
/// specimen across the isolation story, the force of all `device_count` dampers.
pub fn build_substructure(
    config: &ActuatorRthsConfig,
    p: &Prepared,
) -> Result<LinearSubstructure, StudyError> {
    Ok(LinearSubstructure::new(&p.structure, &config.isolation_story, config.integrator, config.dt_s)?
        .with_force_scale(config.device_count as f64))
}

/// The specimen side of one controller's loop around `substructure`, which already carries
/// the force of all `device_count` dampers; `dof_labels` name its DOFs in the recorder. The
/// building's own loop ([`build_loop`]) and the OpenSees site share it.
pub fn build_specimen_loop<N: NumericalSubstructure>(
    config: &ActuatorRthsConfig,
    p: &Prepared,
    spec: &ControllerSpec,
    substructure: N,
    dof_labels: &[String],
    steps: usize,
) -> Result<SpecimenLoop<N>, StudyError> {
    let dt = config.dt_s;
    let device = |component| move |source| StudyError::Device { component, source };
    let mut damper = config.damper;
    if matches!(spec, ControllerSpec::SemiActiveBound { .. }) {
        damper.drive = CoilDrive::LagFreeForce;
    }
    let specimen = damper.build(dt).map_err(device("damper"))?;
    let mut actuator = config.actuator;
    if actuator.interface_damping_n_s_per_m == 0.0 {
        // The damper's pre-yield branch is far stiffer than the explicit one-sample coupling
        // tolerates at 2 kHz: use the linearly implicit coupling at its tangent damping.
        actuator.interface_damping_n_s_per_m = specimen.max_tangent_damping_n_s_per_m();
    }
    let mut plant = FaultyPlant::healthy(actuator.build(dt).map_err(device("actuator"))?);
    let mut open_coil = None;
    let mut sensor_faults = Vec::new();
    for fault in &config.faults {
        let window = fault.window(dt)?;
        match *fault {
            Fault::Sensor { sensor, kind, .. } => sensor_faults.push((sensor, kind, window)),
            Fault::FrameOverrun { .. } => plant = plant.with_overrun(window),
            Fault::ActuatorSaturation { limit_m, .. } => plant = plant.with_saturation(limit_m, window),
            Fault::CoilOpenCircuit { .. } => open_coil = Some(window),
        }
    }
    let s = &config.sensors;
    let sensor = |c: &LabSensorConfig, component, lowpass_hz, name| -> Result<_, StudyError> {
        let conditioned = ConditionedSensor::new(c.build().map_err(device(component))?, lowpass_hz, dt)?;
        Ok(match sensor_faults.iter().find(|(n, ..)| *n == name) {
            Some(&(_, kind, window)) => FaultySensor::with_fault(conditioned, kind, window),
            None => FaultySensor::healthy(conditioned),
        })
    };
    let components = Components {
        substructure,
        controller: build_controller(config, spec, p.stiffness_n_per_m / config.device_count as f64)?,
        tracking_law: build_law(config, spec, &specimen)?,
        compensator: config.compensator.build(dt)?,
        plant,
        specimen: match open_coil {
            Some(window) => FaultyDevice::healthy(specimen).with_open_coil(window),
            None => FaultyDevice::healthy(specimen),
        },
        sensors: Sensors {
            displacement: sensor(&s.displacement, "sensors.displacement", 0.0, SensorName::Displacement)?,
            velocity: sensor(&s.velocity, "sensors.velocity", s.anti_alias_hz, SensorName::Velocity)?,
            acceleration: sensor(
                &s.acceleration,
                "sensors.acceleration",
                s.anti_alias_hz,
                SensorName::Acceleration,
            )?,
            force: sensor(&s.force, "sensors.force", 0.0, SensorName::Force)?,
        },
    };
    Ok(HybridSimulation::new(components, config.limits, dt, steps, dof_labels)
        .with_motion_source(config.controller_motion))
}

/// The adaptive law `spec` fed the reference response offline; see
/// [`ControllerSettings::offline_estimate`].
pub fn offline_estimate(
    config: &ActuatorRthsConfig,
    p: &Prepared,
    spec: &ControllerSpec,
    drift_m: &[f64],
    velocity_m_per_s: &[f64],
) -> Result<Vec<f64>, StudyError> {
    let k = p.stiffness_n_per_m / config.device_count as f64;
    controller_settings(config).offline_estimate(spec, k, drift_m, velocity_m_per_s)
}

/// The settings block of `summary.json`.
pub fn settings_json(config: &ActuatorRthsConfig, p: &Prepared) -> serde_json::Value {
    let mut settings = lab_settings_json(config, p);
    if config.transfer == Transfer::Numerical
        && let Some(map) = settings.as_object_mut()
    {
        for unused in ["actuator", "compensator", "sensors", "controller_motion"] {
            map.remove(unused);
        }
        map.insert("transfer".into(), serde_json::json!(config.transfer));
    }
    if p.structure.is_nonlinear()
        && let Some(map) = settings.as_object_mut()
    {
        map.insert(
            "reference".into(),
            serde_json::json!(
                "noncausal frequency-domain solution with ideal RILD across the isolation story, on the \
                 linear building (every story at its initial stiffness: the reference never yields)"
            ),
        );
    }
    settings
}

fn lab_settings_json(config: &ActuatorRthsConfig, p: &Prepared) -> serde_json::Value {
    serde_json::json!({
        "structure": p.structure.name(),
        "structure_description": p.structure.description(),
        "isolation_story": config.isolation_story,
        "isolation_stiffness_n_per_m": p.stiffness_n_per_m,
        "device_count": config.device_count,
        "integrator": config.integrator,
        "loss_factor": config.loss_factor,
        "cfb_frequency_hz": config.cfb_frequency_hz,
        "nominal_frequency_hz": config.nominal_frequency_hz,
        "adaptive": config.adaptive,
        "controller_motion": config.controller_motion,
        "passive_on_current_a": config.passive_on_current_a,
        "tracking": match config.tracking.law {
            TrackingLawChoice::Overdriven => serde_json::json!({
                "law": "over-driven/back-driven clipped-optimal",
                "deadband_n": config.tracking_deadband_n,
            }),
            TrackingLawChoice::LagAware => serde_json::json!({
                "law": "lag-aware model-based",
                "settings": config.tracking,
            }),
        },
        "damper": config.damper,
        "actuator": config.actuator,
        "compensator": config.compensator,
        "sensors": config.sensors,
        "limits": config.limits,
        "reference": "noncausal frequency-domain solution with ideal RILD across the isolation story",
    })
}

/// The signals a study keeps from one run's recorder: interface drift (the specimen's
/// displacement relative to the floor below, from the substructure), the specimen's velocity,
/// the accelerations of the floor above the interface and of the roof, the total device and
/// desired forces (one specimen times `devices`), target and achieved interface displacement,
/// the controller's frequency, and every floor's peaks. One pass over the record (its rows in
/// place, or column blocks where a link's DOFs are not all recorded): the peaks are maxima, so
/// they combine exactly in any order, and only the kept signals grow to the record's length, so
/// a long run never holds its whole recorder twice.
pub fn signals_of(r: &rild_rths::recorder::Recorder, p: &Prepared, devices: f64) -> Signals {
    signals_with(r, p, kept_channels(p), devices)
}

/// The recorder channels [`signals_of`] keeps, in [`signals_with`]' order.
fn kept_channels(p: &Prepared) -> [rild_rths::channel::Channel; 8] {
    use rild_rths::channel::Channel;
    [
        Channel::InterfaceVelocity,
        Channel::AbsoluteAcceleration(p.floor),
        Channel::AbsoluteAcceleration(p.roof),
        Channel::SpecimenForce,
        Channel::DesiredForce,
        Channel::TargetDisplacement,
        Channel::InterfaceDisplacement,
        Channel::ControllerFrequency,
    ]
}

impl Scenario for ActuatorRthsConfig {
    fn validate(&self) -> Result<(), StudyError> {
        validate(self)
    }
}

impl Experiment for ActuatorRthsConfig {
    fn shared(&self) -> Shared<'_> {
        Shared {
            dt_s: self.dt_s,
            loss_factor: self.loss_factor,
            records: &self.records,
            controllers: &self.controllers,
            cfb_frequency_hz: self.cfb_frequency_hz,
            nominal_frequency_hz: self.nominal_frequency_hz,
            csv_decimation: self.csv_decimation,
        }
    }

    fn shared_mut(&mut self) -> SharedMut<'_> {
        SharedMut { dt_s: &mut self.dt_s, records: &mut self.records, controllers: &mut self.controllers }
    }

    fn set_loss_factor(&mut self, loss_factor: f64) {
        self.loss_factor = loss_factor;
    }

    fn set_compensator(&mut self, compensator: CompensatorChoice) -> Result<(), StudyError> {
        self.compensator = compensator;
        Ok(())
    }

    fn fault_windows(&self) -> Result<Vec<(String, rild_rths::fault::StepWindow)>, StudyError> {
        self.faults.iter().map(|f| Ok((f.label(), f.window(self.dt_s)?))).collect()
    }

    fn prepare(&self) -> Result<Prepared, StudyError> {
        prepare(self)
    }

    fn run_case(
        &self,
        p: &Prepared,
        controller: &ControllerSpec,
        ground: &[f64],
        paced: Option<Pacing>,
        observer: &dyn Observer,
    ) -> Result<CaseOutcome, StudyError> {
        if self.transfer == Transfer::Numerical {
            return numerical::run_case(self, p, controller, ground, paced, observer);
        }
        let mut sim = build_loop(self, p, controller, ground.len())?;
        let (stopped, latency) = drive(&mut sim, ground, paced, observer);
        let recorder = sim.into_recorder();
        let devices = self.device_count as f64;
        // The signals and the engineering outputs read the recorder apart, so on two threads.
        let (mut signals, engineering) = rayon::join(
            || signals_of(&recorder, p, devices),
            || {
                engineering::of_actuator_run(
                    &recorder,
                    p,
                    devices,
                    self.dt_s,
                    self.spectrum_damping_ratio,
                    self.csv_decimation,
                )
            },
        );
        let specimen_j = crate::metrics::dissipated_energy_j(
            signals.get(Signal::DeviceForce),
            signals.get(Signal::DriftVelocity(p.link)),
            self.dt_s,
        );
        signals.engineering = Some(engineering?.finish(Some(vec![specimen_j])));
        Ok(CaseOutcome { signals, stopped, latency, calibrated: None })
    }

    fn offline_estimate(
        &self,
        p: &Prepared,
        controller: &ControllerSpec,
        drift_m: &[f64],
        velocity_m_per_s: &[f64],
    ) -> Result<Vec<f64>, StudyError> {
        offline_estimate(self, p, controller, drift_m, velocity_m_per_s)
    }

    fn figures(&self, figures: &FigureSet<'_>) -> Result<(), StudyError> {
        crate::tracking_quality::write(figures, self.dt_s, &self.damper, self.device_count)
    }

    fn settings_json(&self, p: &Prepared) -> serde_json::Value {
        settings_json(self, p)
    }

    fn spectrum_damping_ratio(&self) -> f64 {
        self.spectrum_damping_ratio
    }

    fn header_details(&self, _p: &Prepared) -> Result<String, StudyError> {
        let devices = if self.device_count > 1 {
            format!(
                ", {} dampers in parallel (one specimen, force ×{})",
                self.device_count, self.device_count
            )
        } else {
            String::new()
        };
        if self.transfer == Transfer::Numerical {
            return Ok(format!("{devices}, η = {}, no transfer system (numerical)", self.loss_factor));
        }
        Ok(format!(
            "{devices}, η = {}, compensator {}",
            self.loss_factor,
            rild_rths::compensator::Compensator::describe(&self.compensator.build(self.dt_s)?)
        ))
    }
}
