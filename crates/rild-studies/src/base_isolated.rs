//! `rths base-isolated` (scenarios.md §1): the 5-story base-isolated building of models.md D
//! (damping variant matching the stated modal ratios) as the numerical substructure, one
//! representative 200 kN MR damper as the physical specimen on a simulated servo-hydraulic
//! actuator, loop at 2000 Hz, compared with ideal noncausal RILD across the isolation story.

use std::path::{Path, PathBuf};

use rild_control::{
    AdaptiveCfbConfig, CfbConfig, CommandUnit, ConstantCommandConfig, FrequencyEstimator, Measurement,
    OverdrivenClippedConfig,
};
use rild_devices::{
    LabSensor, LabSensorConfig, LargeMrDamper, LargeMrDamperConfig, ServoActuator, ServoActuatorConfig,
};
use rild_dsp::Process as _;
use rild_structures::{Element, ElementKind, FrequencyDomainModel, Padding, Scheme, Structure};
use serde::{Deserialize, Serialize};

use crate::plot::{Chart, Series, render};
use crate::summary::{FloorPeaks, FrequencyTracking, RunSummary, Summary, table, write_csv, write_json};
use rild_rths::RthsError;
use rild_rths::channel::Channel;
use rild_rths::compensator::{
    AdaptiveModelBasedConfig, Compensator, ModelBasedFeedForward, PassThrough, PolynomialExtrapolation,
};
use rild_rths::components::{AnyCompensator, AnyController, AnyTrackingLaw};
use rild_rths::fixed_step::FixedStepLoop as _;
use rild_rths::hybrid::{
    Components, ControllerProbe, HybridSimulation, MotionSource, Outcome, Pacing, Sensors,
};
use rild_rths::interlock::Limits;
use rild_rths::sensor::ConditionedSensor;
use rild_rths::substructure::LinearSubstructure;

/// The controllers of the study, in the order they are reported.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ControllerName {
    /// Fixed-frequency CFB at `cfb_frequency_hz`.
    Cfb,
    /// Adaptive CFB, velocity–displacement estimator.
    AdaptiveVd,
    /// Adaptive CFB, acceleration–displacement estimator.
    AdaptiveAd,
    /// Constant coil current `passive_on_current_a`.
    PassiveOn,
    /// Zero coil current.
    PassiveOff,
}

impl ControllerName {
    /// Every controller of the study.
    pub const ALL: [Self; 5] =
        [Self::Cfb, Self::AdaptiveVd, Self::AdaptiveAd, Self::PassiveOn, Self::PassiveOff];

    /// Whether the controller estimates the response frequency (adaptive V-D or A-D).
    pub fn is_adaptive(self) -> bool {
        matches!(self, Self::AdaptiveVd | Self::AdaptiveAd)
    }

    /// Name as in `summary.json` and on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Cfb => "cfb",
            Self::AdaptiveVd => "adaptive-vd",
            Self::AdaptiveAd => "adaptive-ad",
            Self::PassiveOn => "passive-on",
            Self::PassiveOff => "passive-off",
        }
    }

    /// Parses a command-line name.
    pub fn parse(name: &str) -> Result<Self, RthsError> {
        Self::ALL.into_iter().find(|c| c.as_str() == name).ok_or_else(|| RthsError::Component {
            component: "controller",
            message: format!(
                "unknown controller `{name}`; choose from {}",
                Self::ALL.map(Self::as_str).join(", ")
            ),
        })
    }
}

/// A record and its amplitude scale.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordChoice {
    /// Record name (`hachinohe-ns`, …) or path to a record file.
    pub name: String,
    /// Amplitude scale (e.g. 0.5 for "50% Hachinohe").
    pub scale: f64,
}

/// Settings shared by both adaptive controllers (theory.md §7).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdaptiveSettings {
    /// Down-sampled rate of the estimators (Hz); must divide the loop rate.
    pub sampling_rate_hz: f64,
    /// Window length, the "sampling range" (s).
    pub sampling_range_s: f64,
    /// Lower saturation of the estimate (Hz).
    pub min_frequency_hz: f64,
    /// Upper saturation of the estimate (Hz).
    pub max_frequency_hz: f64,
    /// RMS displacement over the window below which the nominal frequency is used (m).
    pub min_rms_displacement_m: f64,
}

/// The actuator command compensator.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CompensatorChoice {
    /// No compensation.
    None,
    /// Polynomial extrapolation of `order` (1–3) predicting `delay_ms` ahead.
    Polynomial {
        /// Order.
        order: usize,
        /// Prediction horizon (ms).
        delay_ms: f64,
    },
    /// Model-based feed-forward `u = Σ cᵢ x⁽ⁱ⁾` plus proportional feedback.
    ModelBased {
        /// `[c₀, c₁ (s), c₂ (s²), c₃ (s³)]`.
        coefficients: [f64; 4],
        /// Gain on `x_target − x_measured` (dimensionless).
        feedback_gain: f64,
    },
    /// Adaptive model-based compensation.
    Adaptive(AdaptiveModelBasedConfig),
}

/// The four sensors.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensorSettings {
    /// Anti-aliasing 2-pole Butterworth low-pass (Hz) on the velocity and acceleration signals
    /// the controller reads (0 = none). The adaptive estimators down-sample these signals, and
    /// the actuator's acceleration carries the damper's force steps at the oil-column
    /// frequency, which would otherwise alias into the estimate.
    pub anti_alias_hz: f64,
    /// LVDT on the specimen (m).
    pub displacement: LabSensorConfig,
    /// Specimen velocity (m/s).
    pub velocity: LabSensorConfig,
    /// Specimen acceleration (m/s²).
    pub acceleration: LabSensorConfig,
    /// Load cell (N).
    pub force: LabSensorConfig,
}

/// The scenario file (`fixtures/scenarios/base-isolated.ron`). Every field can be overridden
/// from the command line where a flag exists.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaseIsolatedConfig {
    /// Structure fixture name or path.
    pub structure: String,
    /// Label of the isolation story (the damper's story).
    pub isolation_story: String,
    /// Label of the roof DOF (for the roof-acceleration figure).
    pub roof_floor: String,
    /// Loop step (s).
    pub dt_s: f64,
    /// Integration scheme of the numerical substructure: `zoh`, `cr`, `rk4` or `newmark`.
    pub integrator: String,
    /// Loss factor `η` of the ideal RILD and of every CFB controller.
    pub loss_factor: f64,
    /// Records run in turn.
    pub records: Vec<RecordChoice>,
    /// Controllers compared with the noncausal reference.
    pub controllers: Vec<ControllerName>,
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
    /// Every how many loop samples a row goes into `timeseries.csv` (1 = full rate).
    pub csv_decimation: usize,
}

/// Reads a scenario file, naming the file and the parser's line and field on error.
pub fn read_config(path: &Path) -> Result<BaseIsolatedConfig, RthsError> {
    let text =
        std::fs::read_to_string(path).map_err(|source| RthsError::Io { path: path.to_owned(), source })?;
    ron::from_str(&text).map_err(|e| RthsError::Scenario { path: path.to_owned(), message: e.to_string() })
}

/// The scenario as RON, in the file's own syntax (for `--print-scenario`: the effective
/// settings after every override, which read back to the same configuration).
pub fn config_to_ron(config: &BaseIsolatedConfig) -> Result<String, RthsError> {
    let pretty = ron::ser::PrettyConfig::new().struct_names(false).indentor("    ".to_owned());
    ron::ser::to_string_pretty(config, pretty)
        .map_err(|e| RthsError::Component { component: "scenario", message: e.to_string() })
}

/// The default scenario file shipped with the toolkit.
pub fn default_config_path() -> PathBuf {
    rild_structures::fixtures_dir().join("scenarios").join("base-isolated.ron")
}

fn component(component: &'static str) -> impl Fn(&dyn std::fmt::Display) -> RthsError {
    move |e| RthsError::Component { component, message: e.to_string() }
}

fn scheme(name: &str) -> Result<Scheme, RthsError> {
    match name {
        "zoh" => Ok(Scheme::Zoh),
        "cr" => Ok(Scheme::Cr),
        "rk4" => Ok(Scheme::Rk4),
        "newmark" => Ok(Scheme::Newmark),
        other => Err(RthsError::Component {
            component: "integrator",
            message: format!("unknown integrator `{other}`; choose from zoh, cr, rk4, newmark"),
        }),
    }
}

/// Builds the compensator of a scenario.
pub fn build_compensator(choice: &CompensatorChoice, dt_s: f64) -> Result<AnyCompensator, RthsError> {
    Ok(match choice {
        CompensatorChoice::None => AnyCompensator::PassThrough(PassThrough),
        CompensatorChoice::Polynomial { order, delay_ms } => {
            AnyCompensator::Polynomial(PolynomialExtrapolation::new(*order, *delay_ms, dt_s)?)
        }
        CompensatorChoice::ModelBased { coefficients, feedback_gain } => AnyCompensator::ModelBased(
            ModelBasedFeedForward::from_coefficients(*coefficients, *feedback_gain, dt_s)?,
        ),
        CompensatorChoice::Adaptive(config) => AnyCompensator::Adaptive(config.build(dt_s)?),
    })
}

/// Signals kept from one run, at full rate, for metrics and figures.
struct RunSignals {
    drift_m: Vec<f64>,
    velocity_m_per_s: Vec<f64>,
    base_accel_m_per_s2: Vec<f64>,
    roof_accel_m_per_s2: Vec<f64>,
    force_n: Vec<f64>,
    desired_force_n: Vec<f64>,
    target_m: Vec<f64>,
    measured_m: Vec<f64>,
    frequency_rad_s: Vec<f64>,
    floors: Vec<FloorPeaks>,
}

impl RunSignals {
    /// Whether the run had a controller asking for force (passive runs and the noncausal
    /// reference do not).
    fn has_desired_force(&self) -> bool {
        self.desired_force_n.iter().any(|f| *f != 0.0)
    }
}

/// Everything one record produced.
#[derive(Debug)]
pub struct RecordResult {
    /// `summary.json` content.
    pub summary: Summary,
    /// Folder the outputs were written to.
    pub out_dir: PathBuf,
}

struct Prepared {
    structure: Structure,
    isolation_link: usize,
    roof: usize,
    stiffness_n_per_m: f64,
}

fn prepare(config: &BaseIsolatedConfig) -> Result<Prepared, RthsError> {
    let structure = Structure::load(&config.structure).map_err(|e| component("structure")(&e))?;
    let isolation_link =
        structure.link_index(&config.isolation_story).map_err(|e| component("structure")(&e))?;
    let roof = structure.dof_index(&config.roof_floor).map_err(|e| component("structure")(&e))?;
    let stiffness_n_per_m = structure.links()[isolation_link].stiffness_n_per_m;
    Ok(Prepared { structure, isolation_link, roof, stiffness_n_per_m })
}

/// Stiffness (N/m) of the isolation story, the `k` of the controllers' `ηk`.
fn isolation_stiffness(config: &BaseIsolatedConfig, structure: &Structure) -> Result<f64, RthsError> {
    let link = structure.link_index(&config.isolation_story).map_err(|e| component("structure")(&e))?;
    Ok(structure.links()[link].stiffness_n_per_m)
}

fn build_controller(
    config: &BaseIsolatedConfig,
    name: ControllerName,
    k: f64,
) -> Result<AnyController, RthsError> {
    let dt = config.dt_s;
    let err = component("controller");
    let adaptive = |estimator| -> Result<AnyController, RthsError> {
        let a = &config.adaptive;
        let c = AdaptiveCfbConfig {
            loss_factor: config.loss_factor,
            stiffness_n_per_m: k,
            estimator,
            nominal_frequency_hz: config.nominal_frequency_hz,
            sampling_rate_hz: a.sampling_rate_hz,
            sampling_range_s: a.sampling_range_s,
            min_frequency_hz: a.min_frequency_hz,
            max_frequency_hz: a.max_frequency_hz,
            min_rms_displacement_m: a.min_rms_displacement_m,
            clip_to_dissipative: false,
        };
        Ok(AnyController::Adaptive(Box::new(c.build(dt).map_err(|e| err(&e))?)))
    };
    match name {
        ControllerName::Cfb => Ok(AnyController::Cfb(
            CfbConfig {
                loss_factor: config.loss_factor,
                stiffness_n_per_m: k,
                frequency_hz: config.cfb_frequency_hz,
                clip_to_dissipative: false,
            }
            .build(dt)
            .map_err(|e| err(&e))?,
        )),
        ControllerName::AdaptiveVd => adaptive(FrequencyEstimator::VelocityDisplacement),
        ControllerName::AdaptiveAd => adaptive(FrequencyEstimator::AccelerationDisplacement),
        ControllerName::PassiveOn | ControllerName::PassiveOff => Ok(AnyController::Passive),
    }
}

fn build_law(
    config: &BaseIsolatedConfig,
    name: ControllerName,
    damper: &LargeMrDamper,
) -> Result<AnyTrackingLaw, RthsError> {
    let dt = config.dt_s;
    let err = component("tracking law");
    // The damper is driven by a voltage-limited coil driver; passive-on holds its current
    // with the steady holding voltage R·i.
    let constant = |current_a: f64| -> Result<AnyTrackingLaw, RthsError> {
        Ok(AnyTrackingLaw::Constant(
            ConstantCommandConfig { command: damper.holding_voltage_v(current_a), unit: CommandUnit::Volts }
                .build(dt)
                .map_err(|e| err(&e))?,
        ))
    };
    match name {
        ControllerName::PassiveOn => constant(config.passive_on_current_a),
        ControllerName::PassiveOff => constant(0.0),
        _ => Ok(AnyTrackingLaw::Overdriven(
            OverdrivenClippedConfig {
                coil_resistance_ohm: config.damper.coil_resistance_ohm,
                coil_inductance_h: config.damper.coil_inductance_h,
                max_voltage_v: config.damper.driver_max_voltage_v,
                max_current_a: config.damper.max_current_a,
                deadband_n: config.tracking_deadband_n,
            }
            .build(dt)
            .map_err(|e| err(&e))?,
        )),
    }
}

/// The loop type of this scenario.
pub type BaseIsolatedLoop = HybridSimulation<
    LinearSubstructure,
    AnyController,
    AnyTrackingLaw,
    AnyCompensator,
    ServoActuator,
    LargeMrDamper,
    ConditionedSensor<LabSensor>,
>;

/// Builds the hybrid simulation of one controller for `steps` samples.
pub fn build_loop(
    config: &BaseIsolatedConfig,
    structure: &Structure,
    name: ControllerName,
    steps: usize,
) -> Result<BaseIsolatedLoop, RthsError> {
    let dt = config.dt_s;
    let k = isolation_stiffness(config, structure)?;
    let specimen = config.damper.build(dt).map_err(|e| component("specimen")(&e))?;
    let mut actuator = config.actuator;
    if actuator.interface_damping_n_s_per_m == 0.0 {
        // The damper's pre-yield branch is far stiffer than the explicit one-sample coupling
        // tolerates at 2 kHz: use the linearly implicit coupling at its tangent damping.
        actuator.interface_damping_n_s_per_m = specimen.max_tangent_damping_n_s_per_m();
    }
    let plant = actuator.build(dt).map_err(|e| component("actuator")(&e))?;
    let s = &config.sensors;
    let sensor = |c: &LabSensorConfig, lowpass_hz: f64| {
        ConditionedSensor::new(c.build().map_err(|e| component("sensor")(&e))?, lowpass_hz, dt)
    };
    let components = Components {
        substructure: LinearSubstructure::new(
            structure,
            &config.isolation_story,
            scheme(&config.integrator)?,
            dt,
        )?,
        controller: build_controller(config, name, k)?,
        tracking_law: build_law(config, name, &specimen)?,
        compensator: build_compensator(&config.compensator, dt)?,
        plant,
        specimen,
        sensors: Sensors {
            displacement: sensor(&s.displacement, 0.0)?,
            velocity: sensor(&s.velocity, s.anti_alias_hz)?,
            acceleration: sensor(&s.acceleration, s.anti_alias_hz)?,
            force: sensor(&s.force, 0.0)?,
        },
    };
    Ok(HybridSimulation::new(components, config.limits, dt, steps, structure.dof_labels())
        .with_motion_source(config.controller_motion))
}

/// Peak and RMS (theory.md §11); zero for an empty series (a run stopped at its first step).
fn stats(y: &[f64]) -> (f64, f64) {
    (rild_dsp::peak(y).unwrap_or(0.0), rild_dsp::rms(y).unwrap_or(0.0))
}

/// NRMSE over the common length (a stopped run is compared over what it ran).
fn nrmse(y: &[f64], reference: &[f64]) -> f64 {
    let n = y.len().min(reference.len());
    if n == 0 {
        return f64::NAN;
    }
    rild_dsp::nrmse(&y[..n], &reference[..n]).unwrap_or(f64::NAN)
}

fn energy(force: &[f64], velocity: &[f64], dt: f64) -> f64 {
    let n = force.len().min(velocity.len());
    if n < 2 {
        return 0.0;
    }
    rild_dsp::dissipated_energy(&force[..n], &velocity[..n], dt).unwrap_or(f64::NAN)
}

/// Least-squares slope of `y` against `x` (0 when `x` is constant).
fn slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len().min(y.len());
    if n < 2 {
        return 0.0;
    }
    let (mx, my) = (x[..n].iter().sum::<f64>() / n as f64, y[..n].iter().sum::<f64>() / n as f64);
    let sxy: f64 = x[..n].iter().zip(&y[..n]).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x[..n].iter().map(|a| (a - mx) * (a - mx)).sum();
    if sxx > 0.0 { sxy / sxx } else { 0.0 }
}

fn summarise(
    name: &str,
    s: &RunSignals,
    reference: Option<&RunSignals>,
    dt: f64,
    stopped: Option<String>,
    eta_k: f64,
) -> RunSummary {
    let (peak_drift_m, rms_drift_m) = stats(&s.drift_m);
    let (peak_abs_accel_m_per_s2, rms_abs_accel_m_per_s2) = stats(&s.base_accel_m_per_s2);
    let (peak_force_n, _) = stats(&s.force_n);
    let (nrmse_drift, nrmse_abs_accel, nrmse_force) = reference.map_or((0.0, 0.0, 0.0), |r| {
        (
            nrmse(&s.drift_m, &r.drift_m),
            nrmse(&s.base_accel_m_per_s2, &r.base_accel_m_per_s2),
            nrmse(&s.force_n, &r.force_n),
        )
    });
    let has_desired = s.has_desired_force();
    let tracking = has_desired.then(|| nrmse(&s.force_n, &s.desired_force_n));
    let (tracking_dissipative, non_dissipative_share) =
        if has_desired { dissipative_tracking(s) } else { (None, None) };
    let delay = (s.target_m.len() > 200).then(|| {
        let max_lag = 200.min(s.target_m.len() - 3);
        rild_dsp::cross_correlation_delay(&s.target_m, &s.measured_m, dt, max_lag)
            .map_or(f64::NAN, |d| d.delay_s * 1e3)
    });
    RunSummary {
        controller: name.to_owned(),
        peak_drift_m,
        rms_drift_m,
        peak_abs_accel_m_per_s2,
        rms_abs_accel_m_per_s2,
        peak_force_n,
        nrmse_drift,
        nrmse_abs_accel,
        nrmse_force,
        force_tracking_nrmse: tracking,
        actuator_delay_ms: delay,
        stopped,
        floors: s.floors.clone(),
        damper_energy_j: energy(&s.force_n, &s.velocity_m_per_s, dt),
        loop_skew: slope(&s.drift_m, &s.force_n) / eta_k,
        latency: None,
        force_tracking_nrmse_dissipative: tracking_dissipative,
        desired_force_non_dissipative_share: non_dissipative_share,
        frequency_tracking: None,
    }
}

/// Tracking NRMSE over the samples where `f_d·ẋ ≥ 0`, and the share of `Σ f_d²` elsewhere.
fn dissipative_tracking(s: &RunSignals) -> (Option<f64>, Option<f64>) {
    let (mut error, mut wanted, mut total, mut outside) = (0.0, 0.0, 0.0, 0.0);
    for ((fd, f), v) in s.desired_force_n.iter().zip(&s.force_n).zip(&s.velocity_m_per_s) {
        total += fd * fd;
        if fd * v >= 0.0 {
            error += (f - fd) * (f - fd);
            wanted += fd * fd;
        } else {
            outside += fd * fd;
        }
    }
    let ratio = |a: f64, b: f64| (b > 0.0).then(|| a / b);
    (ratio(error, wanted).map(f64::sqrt), ratio(outside, total))
}

/// The CWT ridge of the noncausal drift on a coarse grid (the drift is decimated to 20 Hz
/// first; its content is below 5 Hz): the reference the adaptive estimates are judged by.
struct Ridge {
    decimation: usize,
    dt_s: f64,
    hz: Vec<f64>,
}

fn cwt_ridge(config: &BaseIsolatedConfig, drift_m: &[f64]) -> Result<Ridge, RthsError> {
    let decimation = ((0.05 / config.dt_s).round() as usize).max(1);
    let coarse: Vec<f64> = drift_m.iter().step_by(decimation).copied().collect();
    let dt_s = config.dt_s * decimation as f64;
    let frequencies = rild_dsp::MorletCwt::log_frequencies(0.1, 2.0, 80).map_err(|e| component("cwt")(&e))?;
    let mut cwt = rild_dsp::MorletCwt::new(
        coarse.len(),
        dt_s,
        frequencies,
        6.0,
        rild_structures::fft_friendly_length(2 * coarse.len()),
    )
    .map_err(|e| component("cwt")(&e))?;
    let hz = cwt.ridge_hz(&coarse).map_err(|e| component("cwt")(&e))?;
    Ok(Ridge { decimation, dt_s, hz })
}

/// The adaptive law `name` fed the noncausal response offline (drift, its velocity and a
/// central-difference acceleration): its frequency estimate (rad/s) at every sample.
fn offline_estimate(
    config: &BaseIsolatedConfig,
    p: &Prepared,
    name: ControllerName,
    reference: &RunSignals,
) -> Result<Vec<f64>, RthsError> {
    let mut controller = build_controller(config, name, p.stiffness_n_per_m)?;
    let (x, v) = (&reference.drift_m, &reference.velocity_m_per_s);
    let n = x.len().min(v.len());
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let a = if i == 0 || i + 1 >= n { 0.0 } else { (v[i + 1] - v[i - 1]) / (2.0 * config.dt_s) };
        controller.process(Measurement::device(x[i], v[i], a, 0.0));
        out.push(controller.probe());
    }
    Ok(out)
}

/// Mean bias and mean |deviation| (Hz) of an estimate (rad/s, loop rate) from the ridge over
/// the grid points where the estimate is adaptive, and the share of such points.
fn deviation_from_ridge(estimate_rad_s: &[f64], ridge: &Ridge, nominal_hz: f64) -> (f64, f64, f64) {
    let (mut bias, mut abs, mut active) = (0.0, 0.0, 0usize);
    let points = ridge.hz.len();
    for (w, r) in estimate_rad_s.iter().step_by(ridge.decimation).zip(&ridge.hz) {
        let f = w / std::f64::consts::TAU;
        if f.is_finite() && (f - nominal_hz).abs() > 1e-9 * nominal_hz {
            bias += f - r;
            abs += (f - r).abs();
            active += 1;
        }
    }
    if active == 0 {
        return (0.0, f64::NAN, f64::NAN);
    }
    (active as f64 / points.max(1) as f64, bias / active as f64, abs / active as f64)
}

fn frequency_tracking(
    closed_loop_rad_s: &[f64],
    offline_rad_s: &[f64],
    ridge: &Ridge,
    nominal_hz: f64,
) -> FrequencyTracking {
    let (active_share, mean_bias_hz, mean_abs_deviation_hz) =
        deviation_from_ridge(closed_loop_rad_s, ridge, nominal_hz);
    let (_, offline_mean_bias_hz, offline_mean_abs_deviation_hz) =
        deviation_from_ridge(offline_rad_s, ridge, nominal_hz);
    FrequencyTracking {
        active_share,
        mean_bias_hz,
        mean_abs_deviation_hz,
        offline_mean_bias_hz,
        offline_mean_abs_deviation_hz,
    }
}

fn floor_peaks(structure: &Structure, displacement: &[&[f64]], accel: &[&[f64]]) -> Vec<FloorPeaks> {
    structure
        .links()
        .iter()
        .map(|link| {
            let upper = link.upper;
            let n = displacement[upper].len();
            let drift =
                (0..n).map(|i| displacement[upper][i] - link.lower.map_or(0.0, |l| displacement[l][i]));
            FloorPeaks {
                floor: structure.dof_labels()[upper].clone(),
                peak_displacement_m: stats(displacement[upper]).0,
                peak_drift_m: drift.fold(0.0_f64, |m, v| m.max(v.abs())),
                peak_abs_accel_m_per_s2: stats(accel[upper]).0,
            }
        })
        .collect()
}

/// Loads a record by name or path, scales it and resamples it to the loop step.
pub fn load_ground_motion(name: &str, scale: f64, dt_s: f64) -> Result<Vec<f64>, RthsError> {
    if !scale.is_finite() {
        return Err(RthsError::Parameter { parameter: "scale", value: scale, reason: "must be finite" });
    }
    let record = rild_structures::GroundMotion::load(name).map_err(|e| component("record")(&e))?;
    let resampled = record.scaled(scale).resampled(dt_s).map_err(|e| component("record")(&e))?;
    Ok(resampled.acceleration_m_per_s2)
}

fn noncausal(config: &BaseIsolatedConfig, p: &Prepared, ag: &[f64]) -> Result<RunSignals, RthsError> {
    let element = Element::new(
        &p.structure,
        &config.isolation_story,
        ElementKind::Rild { loss_factor: config.loss_factor },
    )
    .map_err(|e| component("noncausal solver")(&e))?;
    let model =
        FrequencyDomainModel::new(&p.structure, &[element]).map_err(|e| component("noncausal solver")(&e))?;
    let out = model
        .response_all(ag, config.dt_s, &Padding::default())
        .map_err(|e| component("noncausal solver")(&e))?;
    let link = &p.structure.links()[p.isolation_link];
    let d: Vec<&[f64]> = out.displacement_m.iter().map(Vec::as_slice).collect();
    let a: Vec<&[f64]> = out.absolute_acceleration_m_per_s2.iter().map(Vec::as_slice).collect();
    let floors = floor_peaks(&p.structure, &d, &a);
    let velocity = out.velocity_m_per_s[link.upper]
        .iter()
        .zip(0..)
        .map(|(v, i)| v - link.lower.map_or(0.0, |l| out.velocity_m_per_s[l][i]))
        .collect();
    Ok(RunSignals {
        drift_m: out.drift_m[p.isolation_link].clone(),
        velocity_m_per_s: velocity,
        base_accel_m_per_s2: out.absolute_acceleration_m_per_s2[link.upper].clone(),
        roof_accel_m_per_s2: out.absolute_acceleration_m_per_s2[p.roof].clone(),
        force_n: out.element_force_n[0].clone(),
        desired_force_n: Vec::new(),
        target_m: Vec::new(),
        measured_m: Vec::new(),
        frequency_rad_s: Vec::new(),
        floors,
    })
}

fn column(recorder: &rild_rths::recorder::Recorder, channel: Channel) -> Vec<f64> {
    recorder.column(channel).unwrap_or_default()
}

/// Runs one controller; returns its signals, the interlock message if one tripped, and the
/// latency statistics of a paced run.
fn run_controller(
    config: &BaseIsolatedConfig,
    p: &Prepared,
    name: ControllerName,
    ag: &[f64],
    paced: Option<Pacing>,
    progress: &dyn Fn(usize),
) -> Result<(RunSignals, Option<String>, Option<rild_rths::latency::LatencyReport>), RthsError> {
    let mut sim = build_loop(config, &p.structure, name, ag.len())?;
    let (outcome, latency) = if let Some(pacing) = paced {
        let mut latencies = vec![0_u64; ag.len()];
        let (outcome, report) = sim.run_paced(ag, &mut latencies, pacing);
        (outcome, Some(report))
    } else {
        (sim.run(ag, progress), None)
    };
    let stopped = match outcome {
        Outcome::Completed => None,
        Outcome::Stopped(trip) => Some(trip.to_string()),
    };
    let r = sim.into_recorder();
    let labels = p.structure.dof_labels();
    let link = &p.structure.links()[p.isolation_link];
    let displacement: Vec<Vec<f64>> =
        (0..labels.len()).map(|i| column(&r, Channel::Displacement(i))).collect();
    let accel: Vec<Vec<f64>> =
        (0..labels.len()).map(|i| column(&r, Channel::AbsoluteAcceleration(i))).collect();
    let d: Vec<&[f64]> = displacement.iter().map(Vec::as_slice).collect();
    let a: Vec<&[f64]> = accel.iter().map(Vec::as_slice).collect();
    let floors = floor_peaks(&p.structure, &d, &a);
    let drift =
        (0..d[link.upper].len()).map(|i| d[link.upper][i] - link.lower.map_or(0.0, |l| d[l][i])).collect();
    Ok((
        RunSignals {
            drift_m: drift,
            velocity_m_per_s: column(&r, Channel::InterfaceVelocity),
            base_accel_m_per_s2: accel[link.upper].clone(),
            roof_accel_m_per_s2: accel[p.roof].clone(),
            force_n: column(&r, Channel::SpecimenForce),
            desired_force_n: column(&r, Channel::DesiredForce),
            target_m: column(&r, Channel::TargetDisplacement),
            measured_m: column(&r, Channel::InterfaceDisplacement),
            frequency_rad_s: column(&r, Channel::ControllerFrequency),
            floors,
        },
        stopped,
        latency,
    ))
}

/// Options of one invocation (the scenario file plus command-line overrides).
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Output root; each record gets its own folder below it.
    pub out_dir: PathBuf,
    /// Whether to write figures.
    pub figures: bool,
    /// No progress bars (for `--json`).
    pub quiet: bool,
    /// Run against the wall clock at the loop rate, waiting as this says, and report step
    /// latencies; `None` runs as fast as possible.
    pub paced: Option<Pacing>,
}

/// Runs the scenario for every record of `config`. Returns each record's summary; outputs
/// are written as each record finishes, so a later failure loses nothing already computed.
pub fn run(
    config: &BaseIsolatedConfig,
    options: &RunOptions,
    mut report: impl FnMut(&str),
) -> Result<Vec<RecordResult>, RthsError> {
    validate(config)?;
    let p = prepare(config)?;
    let mut results = Vec::new();
    for record in &config.records {
        let ag = load_ground_motion(&record.name, record.scale, config.dt_s)?;
        let t = |i: usize| i as f64 * config.dt_s;
        let reference = noncausal(config, &p, &ag)?;
        let eta_k = config.loss_factor * p.stiffness_n_per_m;
        let mut runs = vec![summarise("noncausal", &reference, None, config.dt_s, None, eta_k)];
        let ridge = cwt_ridge(config, &reference.drift_m)?;
        let mut offline: Vec<(ControllerName, Vec<f64>)> = Vec::new();
        let mut signals: Vec<(ControllerName, RunSignals)> = Vec::new();
        for &name in &config.controllers {
            let bar = indicatif::ProgressBar::new(ag.len() as u64);
            if options.quiet {
                bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
            } else {
                bar.set_style(
                    indicatif::ProgressStyle::with_template("{msg:>28} [{bar:40}] {percent:>3}%")
                        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
                );
                bar.set_message(format!("{} · {}", record.name, name.as_str()));
            }
            let (s, stopped, latency) =
                run_controller(config, &p, name, &ag, options.paced, &|k| bar.set_position(k as u64))?;
            bar.finish_and_clear();
            let mut row = summarise(name.as_str(), &s, Some(&reference), config.dt_s, stopped, eta_k);
            if let Some(l) = latency {
                report(&format!(
                    "{} paced at {} Hz: {} steps, {} deadline misses, latency p50 {} ns, p99 {} ns, p99.9 {} ns, max {} ns",
                    name.as_str(),
                    1.0 / config.dt_s,
                    l.steps,
                    l.deadline_misses,
                    l.p50_ns,
                    l.p99_ns,
                    l.p999_ns,
                    l.max_ns
                ));
            }
            row.latency = latency;
            if name.is_adaptive() {
                let estimate = offline_estimate(config, &p, name, &reference)?;
                row.frequency_tracking = Some(frequency_tracking(
                    &s.frequency_rad_s,
                    &estimate,
                    &ridge,
                    config.nominal_frequency_hz,
                ));
                offline.push((name, estimate));
            }
            runs.push(row);
            signals.push((name, s));
        }
        let out_dir =
            options.out_dir.join(format!("{}-{}", record_slug(&record.name), scale_slug(record.scale)));
        std::fs::create_dir_all(&out_dir)
            .map_err(|source| RthsError::Io { path: out_dir.clone(), source })?;
        let summary = Summary {
            scenario: "base-isolated".to_owned(),
            record: record.name.clone(),
            scale: record.scale,
            dt_s: config.dt_s,
            runs,
            settings: settings_json(config, &p),
        };
        write_json(&out_dir.join("summary.json"), &summary)?;
        // The effective scenario (file plus overrides), so `--scenario <dir>/scenario.ron`
        // reruns exactly this.
        let scenario_path = out_dir.join("scenario.ron");
        std::fs::write(&scenario_path, config_to_ron(config)? + "\n")
            .map_err(|source| RthsError::Io { path: scenario_path.clone(), source })?;
        write_timeseries(&out_dir.join("timeseries.csv"), config, &ag, &reference, &signals)?;
        if options.figures {
            write_figures(
                &out_dir,
                config,
                &reference,
                &signals,
                &Estimates { ridge: &ridge, offline: &offline },
                &t,
            )?;
        }
        report(&format!(
            "record {} × {} ({} s at Δt = {} s), structure {}, η = {}, compensator {}\n{}",
            record.name,
            record.scale,
            ag.len() as f64 * config.dt_s,
            config.dt_s,
            p.structure.name(),
            config.loss_factor,
            build_compensator(&config.compensator, config.dt_s)?.describe(),
            table(&summary)
        ));
        results.push(RecordResult { summary, out_dir });
    }
    Ok(results)
}

/// Longest loop step the scenario accepts (s).
const MAX_DT_S: f64 = 0.01;

fn validate(config: &BaseIsolatedConfig) -> Result<(), RthsError> {
    let positive = |parameter: &'static str, value: f64| {
        if value.is_finite() && value > 0.0 {
            Ok(())
        } else {
            Err(RthsError::Parameter { parameter, value, reason: "must be finite and positive" })
        }
    };
    positive("dt_s", config.dt_s)?;
    if config.dt_s > MAX_DT_S {
        return Err(RthsError::Parameter {
            parameter: "dt_s",
            value: config.dt_s,
            reason: "must be at most 0.01 s: the loop must run at 100 Hz or faster to resolve the damper and the building",
        });
    }
    positive("loss_factor", config.loss_factor)?;
    positive("passive_on_current_a", config.passive_on_current_a)?;
    if config.records.is_empty() {
        return Err(RthsError::Parameter {
            parameter: "records",
            value: 0.0,
            reason: "at least one record is needed",
        });
    }
    for r in &config.records {
        if !(r.scale.is_finite() && r.scale > 0.0) {
            return Err(RthsError::Parameter {
                parameter: "records.scale",
                value: r.scale,
                reason: "must be finite and positive",
            });
        }
    }
    if config.csv_decimation == 0 {
        return Err(RthsError::Parameter {
            parameter: "csv_decimation",
            value: 0.0,
            reason: "must be at least 1",
        });
    }
    Ok(())
}

fn record_slug(name: &str) -> String {
    Path::new(name).file_stem().and_then(|s| s.to_str()).unwrap_or(name).to_owned()
}

fn scale_slug(scale: f64) -> String {
    format!("{}pct", (scale * 100.0).round())
}

fn settings_json(config: &BaseIsolatedConfig, p: &Prepared) -> serde_json::Value {
    serde_json::json!({
        "structure": p.structure.name(),
        "structure_description": p.structure.description(),
        "isolation_story": config.isolation_story,
        "isolation_stiffness_n_per_m": p.stiffness_n_per_m,
        "integrator": config.integrator,
        "loss_factor": config.loss_factor,
        "cfb_frequency_hz": config.cfb_frequency_hz,
        "nominal_frequency_hz": config.nominal_frequency_hz,
        "adaptive": config.adaptive,
        "controller_motion": config.controller_motion,
        "passive_on_current_a": config.passive_on_current_a,
        "tracking": { "law": "over-driven/back-driven clipped-optimal", "deadband_n": config.tracking_deadband_n },
        "damper": config.damper,
        "actuator": config.actuator,
        "compensator": config.compensator,
        "sensors": config.sensors,
        "limits": config.limits,
        "reference": "noncausal frequency-domain solution with ideal RILD across the isolation story (theory.md §3-4)",
    })
}

fn write_timeseries(
    path: &Path,
    config: &BaseIsolatedConfig,
    ag: &[f64],
    reference: &RunSignals,
    signals: &[(ControllerName, RunSignals)],
) -> Result<(), RthsError> {
    let step = config.csv_decimation;
    let pick = |y: &[f64]| -> Vec<f64> { y.iter().step_by(step).copied().collect() };
    let time: Vec<f64> = (0..ag.len()).step_by(step).map(|i| i as f64 * config.dt_s).collect();
    let mut names = vec!["time_s".to_owned(), "ground_accel_m_per_s2".to_owned()];
    let mut columns = vec![time, pick(ag)];
    let mut add = |prefix: &str, s: &RunSignals| {
        names.push(format!("drift_{prefix}_m"));
        columns.push(pick(&s.drift_m));
        names.push(format!("a_abs_base_{prefix}_m_per_s2"));
        columns.push(pick(&s.base_accel_m_per_s2));
        names.push(format!("a_abs_roof_{prefix}_m_per_s2"));
        columns.push(pick(&s.roof_accel_m_per_s2));
        names.push(format!("force_{prefix}_n"));
        columns.push(pick(&s.force_n));
        if !s.desired_force_n.is_empty() {
            names.push(format!("desired_force_{prefix}_n"));
            columns.push(pick(&s.desired_force_n));
        }
    };
    add("noncausal", reference);
    for (name, s) in signals {
        add(&name.as_str().replace('-', "_"), s);
    }
    let refs: Vec<&[f64]> = columns.iter().map(Vec::as_slice).collect();
    write_csv(path, &names, &refs)
}

/// The frequency references of the figures.
struct Estimates<'a> {
    ridge: &'a Ridge,
    offline: &'a [(ControllerName, Vec<f64>)],
}

fn write_figures(
    out: &Path,
    config: &BaseIsolatedConfig,
    reference: &RunSignals,
    signals: &[(ControllerName, RunSignals)],
    estimates: &Estimates<'_>,
    t: &dyn Fn(usize) -> f64,
) -> Result<(), RthsError> {
    let time: Vec<f64> = (0..reference.drift_m.len()).map(t).collect();
    let write = |name: &str, svg: String| {
        let path = out.join(name);
        std::fs::write(&path, svg).map_err(|source| RthsError::Io { path, source })
    };
    let history = |title: &str, unit: &str, pick: &dyn Fn(&RunSignals) -> &[f64]| -> String {
        let charts: Vec<Chart<'_>> = signals
            .iter()
            .map(|(name, s)| Chart {
                title: format!("{title}: {}", name.as_str()),
                x_label: "time (s)".into(),
                y_label: unit.into(),
                series: vec![
                    Series { label: "noncausal".into(), x: &time, y: pick(reference), dashed: true },
                    Series { label: name.as_str().into(), x: &time, y: pick(s), dashed: false },
                ],
                x_range: None,
            })
            .collect();
        render(&charts)
    };
    write("drift.svg", history("isolation drift", "drift (m)", &|s| &s.drift_m))?;
    write(
        "roof-acceleration.svg",
        history("roof absolute acceleration", "acceleration (m/s²)", &|s| &s.roof_accel_m_per_s2),
    )?;
    // Forces are drawn in kN, the unit a reader compares with the damper's 200 kN rating.
    let kn = |f: &[f64]| f.iter().map(|v| v * 1e-3).collect::<Vec<f64>>();
    let reference_kn = kn(&reference.force_n);
    let force_kn: Vec<(Vec<f64>, Vec<f64>)> =
        signals.iter().map(|(_, s)| (kn(&s.force_n), kn(&s.desired_force_n))).collect();
    let force_charts: Vec<Chart<'_>> = signals
        .iter()
        .zip(&force_kn)
        .map(|((name, _), (f, _))| Chart {
            title: format!("damper force: {}", name.as_str()),
            x_label: "time (s)".into(),
            y_label: "force (kN)".into(),
            series: vec![
                Series { label: "noncausal".into(), x: &time, y: &reference_kn, dashed: true },
                Series { label: name.as_str().into(), x: &time, y: f, dashed: false },
            ],
            x_range: None,
        })
        .collect();
    write("force.svg", render(&force_charts))?;
    let loops: Vec<Chart<'_>> = signals
        .iter()
        .zip(&force_kn)
        .map(|((name, s), (f, _))| Chart {
            title: format!("force–drift loop: {}", name.as_str()),
            x_label: "isolation drift (m)".into(),
            y_label: "damper force (kN)".into(),
            series: vec![
                Series { label: "noncausal".into(), x: &reference.drift_m, y: &reference_kn, dashed: true },
                Series { label: name.as_str().into(), x: &s.drift_m, y: f, dashed: false },
            ],
            x_range: None,
        })
        .collect();
    write("hysteresis.svg", render(&loops))?;
    // Desired against measured force over the whole record, and over the 10 s around the
    // largest desired force, where the tracking law's switching can be seen.
    let tracked: Vec<(&ControllerName, &Vec<f64>, &Vec<f64>)> = signals
        .iter()
        .zip(&force_kn)
        .filter(|((_, s), _)| s.has_desired_force())
        .map(|((name, _), (f, fd))| (name, f, fd))
        .collect();
    let tracking_charts = |zoom: bool| -> Vec<Chart<'_>> {
        tracked
            .iter()
            .map(|(name, f, fd)| {
                let peak = fd
                    .iter()
                    .enumerate()
                    .fold((0, 0.0_f64), |(i, m), (j, v)| if v.abs() > m { (j, v.abs()) } else { (i, m) })
                    .0;
                let centre = time.get(peak).copied().unwrap_or(0.0);
                Chart {
                    title: if zoom {
                        format!("desired versus measured force, strongest 10 s: {}", name.as_str())
                    } else {
                        format!("desired versus measured force: {}", name.as_str())
                    },
                    x_label: "time (s)".into(),
                    y_label: "force (kN)".into(),
                    series: vec![
                        Series { label: "desired".into(), x: &time, y: fd, dashed: true },
                        Series { label: "measured".into(), x: &time, y: f, dashed: false },
                    ],
                    x_range: zoom.then(|| ((centre - 5.0).max(0.0), centre + 5.0)),
                }
            })
            .collect()
    };
    if !tracked.is_empty() {
        write("force-tracking.svg", render(&tracking_charts(false)))?;
        write("force-tracking-zoom.svg", render(&tracking_charts(true)))?;
    }
    // Estimated response frequency of the adaptive laws against the CWT ridge of the
    // noncausal drift, and the same estimators run offline on the noncausal response.
    let ridge = estimates.ridge;
    let decimation = ridge.decimation;
    let t_coarse: Vec<f64> = (0..ridge.hz.len()).map(|i| i as f64 * ridge.dt_s).collect();
    let fixed = vec![config.cfb_frequency_hz; t_coarse.len()];
    let closed_loop: Vec<(String, Vec<f64>)> = signals
        .iter()
        .filter(|(n, _)| n.is_adaptive())
        .map(|(n, s)| {
            (
                n.as_str().to_owned(),
                s.frequency_rad_s.iter().step_by(decimation).map(|w| w / std::f64::consts::TAU).collect(),
            )
        })
        .collect();
    let offline: Vec<(String, Vec<f64>)> = estimates
        .offline
        .iter()
        .map(|(n, w)| {
            (
                format!("{} offline on noncausal", n.as_str()),
                w.iter().step_by(decimation).map(|w| w / std::f64::consts::TAU).collect(),
            )
        })
        .collect();
    let mut series = vec![
        Series { label: "CWT ridge (noncausal drift)".into(), x: &t_coarse, y: &ridge.hz, dashed: false },
        Series { label: "fixed ω_f".into(), x: &t_coarse, y: &fixed, dashed: true },
    ];
    for (label, y) in &closed_loop {
        series.push(Series { label: label.clone(), x: &t_coarse, y, dashed: false });
    }
    for (label, y) in &offline {
        series.push(Series { label: label.clone(), x: &t_coarse, y, dashed: true });
    }
    write(
        "frequency.svg",
        render(&[Chart {
            title: "response frequency: estimates against the CWT ridge".into(),
            x_label: "time (s)".into(),
            y_label: "frequency (Hz)".into(),
            series,
            x_range: None,
        }]),
    )
}
