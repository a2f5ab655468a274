//! Run-time choices of controller, tracking law, compensator, device and link element for
//! scenario files, as enums:
//! one `match` per step costs about a nanosecond and keeps the scenario code free of a
//! combinatorial set of generic instantiations.

use rild_control::{
    AdaptiveCfb, Cfb, CfbConfig, ConstantCommand, Controller, DesiredForceCommand, LagAwareTracking,
    Measurement, MrVoltageInverse, Needs, OverdrivenClipped, TrackingInput, TrackingLaw,
};
use rild_devices::{
    BoucWenMrDamper, CommandUnit as DeviceUnit, Coulomb, Device, DeviceInput, LargeMrDamper, Maxwell,
    MaxwellConfig, MaxwellDiscretisation, SmallMrDamper, Status, Viscous,
};
use rild_dsp::Process;
use rild_structures::{Element, ElementKind, Structure};

use crate::RthsError;
use crate::element::{
    ControlledDevice, ElementOutput, IdealActuator, LinearElement, LinkElement, LinkMotion, PassiveDevice,
    Reports,
};
use crate::hybrid::Specimen;

use crate::compensator::{
    AdaptiveFeedForward, AdaptiveModelBased, Compensator, CompensatorInput, ModelBasedFeedForward,
    PassThrough, PolynomialExtrapolation,
};
use crate::hybrid::ControllerProbe;

/// Window capacity of the adaptive controllers (samples): enough for 4 s at 500 Hz.
pub const ADAPTIVE_WINDOW_CAPACITY: usize = 2048;

/// A controller chosen at run time.
#[derive(Clone, Debug)]
pub enum AnyController {
    /// Fixed-frequency CFB.
    Cfb(Cfb<f64>),
    /// Adaptive CFB (either estimator).
    Adaptive(Box<AdaptiveCfb<f64, ADAPTIVE_WINDOW_CAPACITY>>),
    /// No controller: the tracking law holds a constant command (passive-on/off).
    Passive,
}

impl Process<Measurement<f64>, f64> for AnyController {
    #[inline]
    fn process(&mut self, m: Measurement<f64>) -> f64 {
        match self {
            Self::Cfb(c) => c.process(m),
            Self::Adaptive(c) => c.process(m),
            Self::Passive => 0.0,
        }
    }
}

impl Controller<f64> for AnyController {
    fn needs(&self) -> Needs {
        match self {
            Self::Cfb(c) => c.needs(),
            Self::Adaptive(c) => c.needs(),
            Self::Passive => Needs::NONE,
        }
    }

    fn reset(&mut self) {
        match self {
            Self::Cfb(c) => c.reset(),
            Self::Adaptive(c) => c.reset(),
            Self::Passive => {}
        }
    }
}

impl ControllerProbe for AnyController {
    fn probe(&self) -> f64 {
        match self {
            Self::Cfb(c) => c.frequency_rad_s(),
            Self::Adaptive(c) => c.estimate_rad_s(),
            Self::Passive => f64::NAN,
        }
    }
}

/// A tracking law chosen at run time.
#[derive(Clone, Copy, Debug)]
#[allow(
    clippy::large_enum_variant,
    reason = "a loop owns one law for its lifetime and never moves it per step; boxing the lag-aware law would cost a pointer chase per step and the Copy"
)]
pub enum AnyTrackingLaw {
    /// Over-driven / back-driven clipped-optimal (coil-driver voltage).
    Overdriven(OverdrivenClipped<f64>),
    /// Constant command.
    Constant(ConstantCommand<f64>),
    /// Feed-forward inverse of the small MR damper's force law (volts).
    MrVoltageInverse(MrVoltageInverse<f64>),
    /// Lag-aware model-based tracking of the current-driven damper (coil-driver voltage).
    LagAware(LagAwareTracking<f64>),
    /// The desired force as the command (newtons), for the semi-active bound.
    DesiredForce(DesiredForceCommand),
}

impl Process<TrackingInput<f64>, f64> for AnyTrackingLaw {
    #[inline]
    fn process(&mut self, x: TrackingInput<f64>) -> f64 {
        match self {
            Self::Overdriven(l) => l.process(x),
            Self::Constant(l) => l.process(x),
            Self::MrVoltageInverse(l) => l.process(x),
            Self::LagAware(l) => l.process(x),
            Self::DesiredForce(l) => l.process(x),
        }
    }
}

impl TrackingLaw<f64> for AnyTrackingLaw {
    fn command_unit(&self) -> rild_control::CommandUnit {
        match self {
            Self::Overdriven(l) => l.command_unit(),
            Self::Constant(l) => l.command_unit(),
            Self::MrVoltageInverse(l) => l.command_unit(),
            Self::LagAware(l) => l.command_unit(),
            Self::DesiredForce(l) => TrackingLaw::<f64>::command_unit(l),
        }
    }
}

/// A compensator chosen at run time.
#[derive(Clone, Copy, Debug)]
pub enum AnyCompensator {
    /// None.
    PassThrough(PassThrough),
    /// Polynomial extrapolation.
    Polynomial(PolynomialExtrapolation),
    /// Model-based feed-forward (with optional feedback).
    ModelBased(ModelBasedFeedForward),
    /// Adaptive model-based.
    Adaptive(AdaptiveModelBased),
    /// Error-driven adaptive feed-forward.
    AdaptiveFeedForward(AdaptiveFeedForward),
}

impl Process<CompensatorInput, f64> for AnyCompensator {
    #[inline]
    fn process(&mut self, x: CompensatorInput) -> f64 {
        match self {
            Self::PassThrough(c) => c.process(x),
            Self::Polynomial(c) => c.process(x),
            Self::ModelBased(c) => c.process(x),
            Self::Adaptive(c) => c.process(x),
            Self::AdaptiveFeedForward(c) => c.process(x),
        }
    }
}

impl Compensator for AnyCompensator {
    fn describe(&self) -> String {
        match self {
            Self::PassThrough(c) => c.describe(),
            Self::Polynomial(c) => c.describe(),
            Self::ModelBased(c) => c.describe(),
            Self::Adaptive(c) => c.describe(),
            Self::AdaptiveFeedForward(c) => c.describe(),
        }
    }
}

/// A device model chosen at run time. Its coil current (for the over-driven tracking law) is
/// the 200 kN damper's; every other model reports zero.
#[derive(Clone, Debug)]
pub enum AnyDevice {
    /// Linear dashpot.
    Viscous(Viscous),
    /// Maxwell element.
    Maxwell(Maxwell),
    /// Smoothed Coulomb friction.
    Coulomb(Coulomb),
    /// Small long-stroke MR damper (voltage command).
    SmallMr(SmallMrDamper),
    /// 200 kN MR damper (driver voltage or current set-point).
    LargeMr(Box<LargeMrDamper>),
    /// Bouc-Wen MR damper (voltage command).
    BoucWen(Box<BoucWenMrDamper>),
}

/// Calls `$body` with `$d` bound to the model inside any [`AnyDevice`] variant.
macro_rules! each_device {
    ($self:expr, $d:ident => $body:expr) => {
        match $self {
            AnyDevice::Viscous($d) => $body,
            AnyDevice::Maxwell($d) => $body,
            AnyDevice::Coulomb($d) => $body,
            AnyDevice::SmallMr($d) => $body,
            AnyDevice::LargeMr($d) => $body,
            AnyDevice::BoucWen($d) => $body,
        }
    };
}

impl Process<DeviceInput, f64> for AnyDevice {
    #[inline]
    fn process(&mut self, x: DeviceInput) -> f64 {
        each_device!(self, d => d.process(x))
    }
}

impl Device for AnyDevice {
    fn command_unit(&self) -> DeviceUnit {
        each_device!(self, d => d.command_unit())
    }

    fn status(&self) -> Status {
        each_device!(self, d => d.status())
    }

    fn clear_status(&mut self) {
        each_device!(self, d => d.clear_status());
    }

    fn reset(&mut self) {
        each_device!(self, d => d.reset());
    }
}

impl Specimen for AnyDevice {
    fn coil_current_a(&self) -> f64 {
        match self {
            Self::LargeMr(d) => d.current_a(),
            _ => 0.0,
        }
    }
}

/// An element across a link chosen at run time (see [`crate::element`]).
#[derive(Clone, Debug)]
pub enum AnyElement {
    /// Linear dashpot or spring folded into the structure.
    Linear(LinearElement),
    /// A device at a fixed command.
    Passive(PassiveDevice<AnyDevice>),
    /// A device driven by a controller and a tracking law.
    Controlled(Box<ControlledDevice<AnyDevice, AnyController, AnyTrackingLaw>>),
    /// An ideal actuator producing the controller's desired force.
    Actuator(IdealActuator<AnyController>),
}

impl AnyElement {
    /// The time-domain element of a rild-structures [`Element`] on `structure` at step `dt_s`:
    /// viscous and spring elements are folded into the integrator, CFB is an ideal actuator
    /// driven by [`rild_control::Cfb`] (gain `ηk` with the link's stiffness, no dissipative clip),
    /// Maxwell a passive device (exact for piecewise-linear drift). Ideal RILD, Biot and Makris
    /// have no causal time-domain model here and are refused.
    ///
    /// ```
    /// use rild_rths::components::AnyElement;
    /// use rild_structures::{Element, Structure};
    /// let s = Structure::load("base-isolated-5story").unwrap();
    /// let cfb = Element::parse(&s, "cfb:story=0:eta=0.6:freq_hz=0.25").unwrap();
    /// assert!(matches!(AnyElement::from_element(&s, &cfb, 0.01).unwrap(), AnyElement::Actuator(_)));
    /// let rild = Element::parse(&s, "rild:story=0:eta=0.6").unwrap();
    /// assert!(AnyElement::from_element(&s, &rild, 0.01).is_err());
    /// ```
    pub fn from_element(structure: &Structure, element: &Element, dt_s: f64) -> Result<Self, RthsError> {
        let component = |component: &'static str, e: &dyn std::fmt::Display| RthsError::Component {
            component,
            message: e.to_string(),
        };
        match element.kind {
            ElementKind::Viscous { .. } | ElementKind::Spring { .. } => {
                LinearElement::new(element.kind).map(Self::Linear)
            }
            ElementKind::Cfb { loss_factor, filter_frequency_rad_s } => {
                let link = structure.links().get(element.link).ok_or(RthsError::Parameter {
                    parameter: "element.link",
                    value: element.link as f64,
                    reason: "no such link in the structure",
                })?;
                let cfb = CfbConfig {
                    loss_factor,
                    stiffness_n_per_m: link.stiffness_n_per_m,
                    frequency_hz: filter_frequency_rad_s / (2.0 * std::f64::consts::PI),
                    clip_to_dissipative: false,
                }
                .build(dt_s)
                .map_err(|e| component("cfb element", &e))?;
                Ok(Self::Actuator(IdealActuator::new(AnyController::Cfb(cfb))))
            }
            ElementKind::Maxwell { stiffness_n_per_m, damping_n_s_per_m } => {
                let device = MaxwellConfig {
                    stiffness_n_per_m,
                    damping_n_s_per_m,
                    discretisation: MaxwellDiscretisation::ExactPiecewiseLinear,
                }
                .build(dt_s)
                .map_err(|e| component("maxwell element", &e))?;
                PassiveDevice::new(AnyDevice::Maxwell(device), 0.0).map(Self::Passive)
            }
            kind => Err(RthsError::Component {
                component: "element",
                message: format!(
                    "`{}` is noncausal or has no time-domain model: use the frequency-domain solver",
                    kind.name()
                ),
            }),
        }
    }
}

/// Calls `$body` with `$e` bound to the element inside any [`AnyElement`] variant.
macro_rules! each_element {
    ($self:expr, $e:ident => $body:expr) => {
        match $self {
            AnyElement::Linear($e) => $body,
            AnyElement::Passive($e) => $body,
            AnyElement::Controlled($e) => $body,
            AnyElement::Actuator($e) => $body,
        }
    };
}

impl Process<LinkMotion, ElementOutput> for AnyElement {
    #[inline]
    fn process(&mut self, m: LinkMotion) -> ElementOutput {
        each_element!(self, e => e.process(m))
    }
}

impl LinkElement for AnyElement {
    fn reports(&self) -> Reports {
        let adaptive = match self {
            Self::Controlled(d) => matches!(d.controller(), AnyController::Adaptive(_)),
            Self::Actuator(a) => matches!(a.controller(), AnyController::Adaptive(_)),
            Self::Linear(_) | Self::Passive(_) => false,
        };
        Reports { frequency: adaptive, ..each_element!(self, e => e.reports()) }
    }

    fn frequency_rad_s(&self) -> f64 {
        match self {
            Self::Controlled(d) => d.controller().probe(),
            Self::Actuator(a) => a.controller().probe(),
            Self::Linear(_) | Self::Passive(_) => f64::NAN,
        }
    }

    fn status(&self) -> Status {
        each_element!(self, e => e.status())
    }

    fn linear(&self) -> Option<ElementKind> {
        each_element!(self, e => e.linear())
    }

    fn reset(&mut self) {
        each_element!(self, e => e.reset());
    }
}
