//! Configuration pieces the building experiments share: controllers, tracking law,
//! adaptive-estimator settings, compensator and sensors.

use rild_control::{AdaptiveCfbConfig, CfbConfig, FrequencyEstimator, Measurement, WarmUp};
use rild_devices::LabSensorConfig;
use rild_dsp::Process as _;
use rild_rths::compensator::{
    AdaptiveModelBasedConfig, ModelBasedFeedForward, PassThrough, PolynomialExtrapolation,
};
use rild_rths::components::AnyCompensator;
use rild_rths::components::AnyController;
use rild_rths::hybrid::ControllerProbe as _;
use serde::{Deserialize, Serialize};

use crate::StudyError;

/// The controllers a study can compare with its reference.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ControllerSpec {
    /// Fixed-frequency CFB at the study's `cfb_frequency_hz`.
    Cfb,
    /// Fixed-frequency CFB at another frequency, under its own name.
    CfbAt {
        /// Name in the tables and on the command line (`cfb-superstructure`).
        name: String,
        /// Tuning frequency (Hz).
        frequency_hz: f64,
    },
    /// Adaptive CFB, velocity–displacement estimator.
    AdaptiveVd,
    /// Adaptive CFB, acceleration–displacement estimator.
    AdaptiveAd,
    /// Adaptive CFB, tracking-resonator estimator (`rild_control::FrequencyEstimator::Resonator`,
    /// this project's, not the source's).
    AdaptiveResonator,
    /// Constant coil current `passive_on_current_a`.
    PassiveOn,
    /// Zero coil current.
    PassiveOff,
    /// A linear viscous damper in place of the device, its coefficient found so that its peak
    /// interface drift equals that of another controller of the same scenario (shake-table
    /// experiments).
    ViscousMatched {
        /// Name in the tables (`viscous`).
        name: String,
        /// The controller whose peak drift it matches (`cfb`).
        peak_drift_of: String,
    },
    /// A linear viscous damper in place of the MR damper (the numerical transfer only), its
    /// coefficient `c = ηk/(2πf)` the one that dissipates per cycle what ideal RILD of loss
    /// factor `η` across the same story does at `frequency_hz`.
    ViscousEquivalent {
        /// Name in the tables and on the command line (`viscous`).
        name: String,
        /// Frequency at which its energy per cycle equals ideal RILD's (Hz).
        frequency_hz: f64,
    },
    /// The semi-active bound of controller `of`: its desired force applied without any lag,
    /// clipped to what the damper can produce at its velocity (between its zero- and
    /// rated-current forces, dissipative sign). The best any tracking law can do.
    SemiActiveBound {
        /// Name in the tables and on the command line (`semi-active-bound-cfb`).
        name: String,
        /// The controller whose desired force is applied.
        of: Box<ControllerSpec>,
    },
    /// An adaptive controller `of` under another warm-up setting than the scenario's
    /// `adaptive.warm_up` (to compare the settings side by side).
    WithWarmUp {
        /// Name in the tables and on the command line (`adaptive-vd-hold`).
        name: String,
        /// The adaptive controller (`adaptive_vd`, `adaptive_ad`, `adaptive_resonator`).
        of: Box<ControllerSpec>,
        /// Its warm-up setting.
        warm_up: WarmUp,
    },
}

impl ControllerSpec {
    /// The built-in controllers, in the order they are reported.
    pub const BUILT_IN: [Self; 6] = [
        Self::Cfb,
        Self::AdaptiveVd,
        Self::AdaptiveAd,
        Self::AdaptiveResonator,
        Self::PassiveOn,
        Self::PassiveOff,
    ];

    /// Name as in `summary.json` and on the command line.
    pub fn name(&self) -> &str {
        match self {
            Self::Cfb => "cfb",
            Self::CfbAt { name, .. }
            | Self::ViscousMatched { name, .. }
            | Self::ViscousEquivalent { name, .. }
            | Self::SemiActiveBound { name, .. }
            | Self::WithWarmUp { name, .. } => name,
            Self::AdaptiveVd => "adaptive-vd",
            Self::AdaptiveAd => "adaptive-ad",
            Self::AdaptiveResonator => "adaptive-res",
            Self::PassiveOn => "passive-on",
            Self::PassiveOff => "passive-off",
        }
    }

    /// Whether the controller estimates the response frequency (an adaptive CFB).
    pub fn is_adaptive(&self) -> bool {
        match self {
            Self::SemiActiveBound { of, .. } | Self::WithWarmUp { of, .. } => of.is_adaptive(),
            other => matches!(other, Self::AdaptiveVd | Self::AdaptiveAd | Self::AdaptiveResonator),
        }
    }

    /// Whether the controller asks for a force (every one but the passive settings).
    pub fn has_desired_force(&self) -> bool {
        match self {
            Self::SemiActiveBound { of, .. } | Self::WithWarmUp { of, .. } => of.has_desired_force(),
            other => !matches!(
                other,
                Self::PassiveOn
                    | Self::PassiveOff
                    | Self::ViscousMatched { .. }
                    | Self::ViscousEquivalent { .. }
            ),
        }
    }

    /// The controller that computes the desired force (itself, or the one a bound applies or a
    /// warm-up variant sets).
    pub fn controller(&self) -> &Self {
        match self {
            Self::SemiActiveBound { of, .. } | Self::WithWarmUp { of, .. } => of.controller(),
            other => other,
        }
    }

    /// The warm-up setting this controller overrides the scenario's with, if any (through a
    /// bound of a warm-up variant, too).
    pub fn warm_up_override(&self) -> Option<WarmUp> {
        match self {
            Self::WithWarmUp { warm_up, .. } => Some(*warm_up),
            Self::SemiActiveBound { of, .. } => of.warm_up_override(),
            _ => None,
        }
    }

    /// Checks that every controller has a name, and a name of its own: each names the output's
    /// CSV columns and summary rows, so a repeat would write two columns of one name.
    pub fn validate_names(controllers: &[Self]) -> Result<(), StudyError> {
        for (i, c) in controllers.iter().enumerate() {
            let refuse =
                |message: String| StudyError::Scenario { path: format!("controllers[{i}]").into(), message };
            if c.name().trim().is_empty() {
                return Err(refuse("a controller needs a name (it names the output's columns)".to_owned()));
            }
            if let Some(j) = controllers[..i].iter().position(|o| o.name() == c.name()) {
                return Err(refuse(format!(
                    "`{}` is listed twice (also controllers[{j}]); each name is one set of output columns",
                    c.name()
                )));
            }
        }
        Ok(())
    }

    /// Checks that every warm-up variant in `controllers` sets an adaptive controller of its own
    /// (not a bound, a fixed CFB or another variant); errors name the entry.
    pub fn validate_warm_up_variants(controllers: &[Self]) -> Result<(), StudyError> {
        for c in controllers {
            if let Self::WithWarmUp { name, of, .. } = c
                && !matches!(**of, Self::AdaptiveVd | Self::AdaptiveAd | Self::AdaptiveResonator)
            {
                return Err(StudyError::Scenario {
                    path: format!("controllers.with_warm_up({name}).of").into(),
                    message: format!(
                        "`{}` is not an adaptive controller (adaptive_vd, adaptive_ad or adaptive_resonator)",
                        of.name()
                    ),
                });
            }
        }
        Ok(())
    }

    /// Finds a command-line name among `configured` (the scenario's own list, which may hold
    /// `cfb_at` entries) and the built-in controllers.
    pub fn parse(name: &str, configured: &[Self]) -> Result<Self, StudyError> {
        configured.iter().chain(Self::BUILT_IN.iter()).find(|c| c.name() == name).cloned().ok_or_else(|| {
            let mut names: Vec<&str> = Vec::new();
            for n in configured.iter().chain(Self::BUILT_IN.iter()).map(Self::name) {
                if !names.contains(&n) {
                    names.push(n);
                }
            }
            StudyError::Scenario {
                path: "--controller".into(),
                message: format!("unknown controller `{name}`; choose from {}", names.join(", ")),
            }
        })
    }
}

/// The force-tracking law of the runs that ask for a force.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TrackingLawChoice {
    /// The source study's over-driven / back-driven clipped-optimal law
    /// (`rild_control::OverdrivenClipped`, deadband `tracking_deadband_n`).
    #[default]
    Overdriven,
    /// The lag-aware model-based law (`rild_control::LagAwareTracking`), inverting the
    /// scenario's own damper model.
    LagAware,
}

/// Which tracking law the controlled runs use, and the lag-aware law's design times
/// (`rild_control::LagAwareTrackingConfig`; the damper model is the scenario's `damper`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrackingSettings {
    /// The law.
    pub law: TrackingLawChoice,
    /// Extrapolation of the desired force (s).
    pub force_horizon_s: f64,
    /// Extrapolation of the measured velocity (s): the force horizon plus the velocity
    /// conditioning's lag.
    pub velocity_horizon_s: f64,
    /// Low-pass of the extrapolation slopes (s).
    pub slope_filter_s: f64,
    /// Closed-loop time constant of the field current (s, ≤ the damper's field lag).
    pub field_response_time_s: f64,
    /// Coil-current loop response time (s, 0 = dead-beat).
    pub current_response_time_s: f64,
    /// Integral correction on the force error (1/s, 0 = off).
    pub force_correction_per_s: f64,
}

impl Default for TrackingSettings {
    fn default() -> Self {
        // 30.5 ms more on the velocity for the lag of the building studies' 5 Hz anti-aliasing filter.
        let d =
            rild_control::LagAwareTrackingConfig::for_model(rild_control::MrDamperModel::default(), 0.0305);
        Self {
            law: TrackingLawChoice::default(),
            force_horizon_s: d.force_horizon_s,
            velocity_horizon_s: d.velocity_horizon_s,
            slope_filter_s: d.slope_filter_s,
            field_response_time_s: d.field_response_time_s,
            current_response_time_s: d.current_response_time_s,
            force_correction_per_s: d.force_correction_per_s,
        }
    }
}

impl TrackingSettings {
    /// The lag-aware law's configuration for `model`.
    pub fn lag_aware(&self, model: rild_control::MrDamperModel) -> rild_control::LagAwareTrackingConfig {
        rild_control::LagAwareTrackingConfig {
            model,
            force_horizon_s: self.force_horizon_s,
            velocity_horizon_s: self.velocity_horizon_s,
            slope_filter_s: self.slope_filter_s,
            field_response_time_s: self.field_response_time_s,
            current_response_time_s: self.current_response_time_s,
            force_correction_per_s: self.force_correction_per_s,
        }
    }
}

/// Settings shared by both adaptive controllers (`rild_control::AdaptiveCfbConfig`).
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
    /// What the estimators compute before their window is full (default
    /// [`default_warm_up`]: a zero-filled window; docs/theory.md §7 says why).
    #[serde(default = "default_warm_up")]
    pub warm_up: WarmUp,
}

/// The studies' warm-up when a scenario names none: a moving window whose delay line starts at
/// zero ([`WarmUp::ZeroFilled`]), as a block-diagram implementation of the source's
/// estimators (§9.2–§9.3) computes; `rild_control`'s own default stays
/// [`WarmUp::HoldNominal`].
pub const fn default_warm_up() -> WarmUp {
    WarmUp::ZeroFilled
}

/// What every controller is built from: the scenario's step, `η`, tunings and adaptive
/// settings.
#[derive(Clone, Copy, Debug)]
pub struct ControllerSettings<'a> {
    /// Loop step (s).
    pub dt_s: f64,
    /// Loss factor `η`.
    pub loss_factor: f64,
    /// Fixed CFB tuning frequency (Hz).
    pub cfb_frequency_hz: f64,
    /// Nominal frequency of the adaptive controllers (Hz).
    pub nominal_frequency_hz: f64,
    /// Adaptive estimator settings.
    pub adaptive: &'a AdaptiveSettings,
}

impl ControllerSettings<'_> {
    /// The controller of `spec` asking for `ηk·x̃` with stiffness `k` (N/m); passive settings
    /// and linear devices get the passive controller (no desired force).
    pub fn build(&self, spec: &ControllerSpec, k: f64) -> Result<AnyController, StudyError> {
        let dt = self.dt_s;
        let err = |source| StudyError::Control { component: format!("controller {}", spec.name()), source };
        let cfb = |frequency_hz: f64| -> Result<AnyController, StudyError> {
            let c = CfbConfig {
                loss_factor: self.loss_factor,
                stiffness_n_per_m: k,
                frequency_hz,
                clip_to_dissipative: false,
            };
            Ok(AnyController::Cfb(c.build(dt).map_err(err)?))
        };
        let adaptive = |estimator| -> Result<AnyController, StudyError> {
            let a = self.adaptive;
            let c = AdaptiveCfbConfig {
                loss_factor: self.loss_factor,
                stiffness_n_per_m: k,
                estimator,
                nominal_frequency_hz: self.nominal_frequency_hz,
                sampling_rate_hz: a.sampling_rate_hz,
                sampling_range_s: a.sampling_range_s,
                min_frequency_hz: a.min_frequency_hz,
                max_frequency_hz: a.max_frequency_hz,
                min_rms_displacement_m: a.min_rms_displacement_m,
                clip_to_dissipative: false,
                warm_up: spec.warm_up_override().unwrap_or(a.warm_up),
            };
            Ok(AnyController::Adaptive(Box::new(c.build(dt).map_err(err)?)))
        };
        match spec.controller() {
            ControllerSpec::Cfb => cfb(self.cfb_frequency_hz),
            ControllerSpec::CfbAt { frequency_hz, .. } => cfb(*frequency_hz),
            ControllerSpec::AdaptiveVd => adaptive(FrequencyEstimator::VelocityDisplacement),
            ControllerSpec::AdaptiveAd => adaptive(FrequencyEstimator::AccelerationDisplacement),
            ControllerSpec::AdaptiveResonator => adaptive(FrequencyEstimator::Resonator),
            ControllerSpec::PassiveOn
            | ControllerSpec::PassiveOff
            | ControllerSpec::ViscousMatched { .. }
            | ControllerSpec::ViscousEquivalent { .. }
            | ControllerSpec::SemiActiveBound { .. }
            | ControllerSpec::WithWarmUp { .. } => Ok(AnyController::Passive),
        }
    }

    /// The controller of `spec` fed a response offline (drift, its velocity and a
    /// central-difference acceleration): its frequency estimate (rad/s) at every sample.
    pub fn offline_estimate(
        &self,
        spec: &ControllerSpec,
        k: f64,
        drift_m: &[f64],
        velocity_m_per_s: &[f64],
    ) -> Result<Vec<f64>, StudyError> {
        let mut controller = self.build(spec, k)?;
        let (x, v) = (drift_m, velocity_m_per_s);
        let n = x.len().min(v.len());
        let mut out = Vec::with_capacity(n);
        for i in 0..n {
            let a = if i == 0 || i + 1 >= n { 0.0 } else { (v[i + 1] - v[i - 1]) / (2.0 * self.dt_s) };
            controller.process(Measurement::device(x[i], v[i], a, 0.0));
            out.push(controller.probe());
        }
        Ok(out)
    }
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

impl CompensatorChoice {
    /// The compensator a command-line name stands for (`none`, `poly1`, `poly2`, `poly3`,
    /// `adaptive`), with `delay_ms` its prediction horizon or initial delay estimate.
    pub fn from_flag(name: &str, delay_ms: f64) -> Result<Self, StudyError> {
        // A delay is a physical lag: finite, non-negative and below a second (an RTHS transfer
        // system lags by 1–50 ms).
        if !(delay_ms.is_finite() && (0.0..1000.0).contains(&delay_ms)) {
            return Err(StudyError::Scenario {
                path: "--delay-ms".into(),
                message: format!("--delay-ms {delay_ms}: must be a finite delay from 0 to 1000 ms"),
            });
        }
        Ok(match name {
            "none" => Self::None,
            "poly1" => Self::Polynomial { order: 1, delay_ms },
            "poly2" => Self::Polynomial { order: 2, delay_ms },
            "poly3" => Self::Polynomial { order: 3, delay_ms },
            "adaptive" => Self::Adaptive(AdaptiveModelBasedConfig::for_delay_ms(delay_ms)),
            other => {
                return Err(StudyError::Scenario {
                    path: "--compensator".into(),
                    message: format!(
                        "unknown compensator `{other}`; choose none, poly1, poly2, poly3 or adaptive"
                    ),
                });
            }
        })
    }

    /// Builds the compensator for loop step `dt_s`.
    pub fn build(&self, dt_s: f64) -> Result<AnyCompensator, StudyError> {
        Ok(match self {
            Self::None => AnyCompensator::PassThrough(PassThrough),
            Self::Polynomial { order, delay_ms } => {
                AnyCompensator::Polynomial(PolynomialExtrapolation::new(*order, *delay_ms, dt_s)?)
            }
            Self::ModelBased { coefficients, feedback_gain } => AnyCompensator::ModelBased(
                ModelBasedFeedForward::from_coefficients(*coefficients, *feedback_gain, dt_s)?,
            ),
            Self::Adaptive(config) => AnyCompensator::Adaptive(config.build(dt_s)?),
        })
    }
}

/// The four sensors of an actuator test.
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
