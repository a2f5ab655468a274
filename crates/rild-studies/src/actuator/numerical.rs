//! The building studies with no transfer system (`transfer: numerical`): the dampers across the
//! isolation story of the numerical model itself, stepped by rild-rths' numerical loop (each
//! device force held over the step), the controllers reading the story's motion exactly. The
//! same controllers, tracking laws and damper as the actuator RTHS, so the two compare; what
//! is left out is the laboratory (actuator, compensator, sensors and their interlocks).

use rild_devices::{CoilDrive, LargeMrDamper};
use rild_dsp::Process;
use rild_rths::channel::Channel;
use rild_rths::components::{AnyController, AnyTrackingLaw};
use rild_rths::controlled::ControlledStructure;
use rild_rths::element::{ControlledDevice, ElementOutput, LinearElement, LinkElement, LinkMotion, Reports};
use rild_rths::fault::{Fault, FaultyDevice};
use rild_rths::fixed_step::Pacing;
use rild_rths::hybrid::ControllerProbe as _;
use rild_rths::interlock::Limits;
use rild_rths::numerical::NumericalLoop;
use rild_structures::{ElementKind, WorkRule};
use rild_study_kit::Observer;
use serde::{Deserialize, Serialize};

use super::{ActuatorRthsConfig, build_controller, build_law, engineering, signals_with};
use crate::StudyError;
use crate::case::{CaseOutcome, Prepared};
use crate::config::ControllerSpec;
use crate::engineering::Accumulator;
use crate::experiment::drive;
use crate::signals::Signal;

/// What links the numerical building and the damper.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Transfer {
    /// The laboratory's servo-hydraulic actuator with its compensator and sensors, the damper
    /// the physical specimen: a real-time hybrid simulation.
    #[default]
    Actuator,
    /// No transfer system: the dampers act across the isolation story of the numerical model
    /// itself (each force held over the step, as the numerical loop couples its elements), the
    /// controllers read the story's motion exactly. `actuator`, `compensator`, `sensors` and
    /// `controller_motion` are then unused, and of the limits only `divergence_m` and
    /// `specimen_stroke_m` apply: a numerical study of the building, with no laboratory
    /// interlock.
    Numerical,
}

impl Transfer {
    /// Whether this is the default, the actuator (left out of a written scenario).
    pub fn is_actuator(&self) -> bool {
        *self == Self::Actuator
    }
}

/// One modelled MR damper with its controller and tracking law.
type Damper = ControlledDevice<FaultyDevice<LargeMrDamper>, AnyController, AnyTrackingLaw>;

/// What acts across the isolation story of the numerical building.
pub enum StoryDevice {
    /// `count` identical MR dampers in parallel, one modelled: its force and desired force
    /// times `count`.
    Dampers {
        /// The modelled damper.
        one: Box<Damper>,
        /// Dampers in parallel.
        count: f64,
    },
    /// A linear viscous damper, folded into the integrator (no one-step lag).
    Viscous(LinearElement),
}

impl Process<LinkMotion, ElementOutput> for StoryDevice {
    #[inline]
    fn process(&mut self, m: LinkMotion) -> ElementOutput {
        match self {
            Self::Dampers { one, count } => {
                let out = one.process(m);
                ElementOutput {
                    force_n: out.force_n * *count,
                    desired_force_n: out.desired_force_n * *count,
                    ..out
                }
            }
            Self::Viscous(e) => e.process(m),
        }
    }
}

impl LinkElement for StoryDevice {
    fn reports(&self) -> Reports {
        match self {
            Self::Dampers { one, .. } => Reports { frequency: true, ..one.reports() },
            Self::Viscous(e) => e.reports(),
        }
    }

    fn frequency_rad_s(&self) -> f64 {
        match self {
            Self::Dampers { one, .. } => one.controller().probe(),
            Self::Viscous(_) => f64::NAN,
        }
    }

    fn status(&self) -> rild_devices::Status {
        match self {
            Self::Dampers { one, .. } => one.status(),
            Self::Viscous(e) => e.status(),
        }
    }

    fn linear(&self) -> Option<ElementKind> {
        match self {
            Self::Dampers { .. } => None,
            Self::Viscous(e) => e.linear(),
        }
    }

    fn reset(&mut self) {
        match self {
            Self::Dampers { one, .. } => one.reset(),
            Self::Viscous(e) => e.reset(),
        }
    }
}

/// The device of `spec` across the isolation story: the viscous equivalent of ideal RILD at its
/// frequency, or the scenario's dampers under the controller and its tracking law.
pub fn story_device(
    config: &ActuatorRthsConfig,
    p: &Prepared,
    spec: &ControllerSpec,
) -> Result<StoryDevice, StudyError> {
    if let ControllerSpec::ViscousEquivalent { frequency_hz, .. } = spec {
        let c = config.loss_factor * p.stiffness_n_per_m / (2.0 * std::f64::consts::PI * frequency_hz);
        return Ok(StoryDevice::Viscous(LinearElement::new(ElementKind::Viscous { damping_n_s_per_m: c })?));
    }
    let dt = config.dt_s;
    let mut damper = config.damper;
    if matches!(spec, ControllerSpec::SemiActiveBound { .. }) {
        damper.drive = CoilDrive::LagFreeForce;
    }
    let specimen = damper.build(dt).map_err(|source| StudyError::Device { component: "damper", source })?;
    let law = build_law(config, spec, &specimen)?;
    let mut device = FaultyDevice::healthy(specimen);
    for fault in &config.faults {
        if let Fault::CoilOpenCircuit { .. } = fault {
            device = device.with_open_coil(fault.window(dt)?);
        }
    }
    let controller = build_controller(config, spec, p.stiffness_n_per_m / config.device_count as f64)?;
    Ok(StoryDevice::Dampers {
        one: Box::new(ControlledDevice::new(device, controller, law)?),
        count: config.device_count as f64,
    })
}

/// The numerical loop of one controller for `steps` samples: the building by the scenario's
/// integrator with the controller's device across the isolation story; of the limits only
/// `divergence_m` and `specimen_stroke_m` apply.
pub fn build_loop(
    config: &ActuatorRthsConfig,
    p: &Prepared,
    controller: &ControllerSpec,
    steps: usize,
) -> Result<NumericalLoop<StoryDevice>, StudyError> {
    let element = story_device(config, p, controller)?;
    let structure =
        ControlledStructure::new(&p.structure, config.integrator, config.dt_s, vec![(p.link, element)])?;
    let limits = Limits {
        divergence_m: config.limits.divergence_m,
        specimen_stroke_m: config.limits.specimen_stroke_m,
        ..Limits::OFF
    };
    Ok(NumericalLoop::new(structure, limits, steps))
}

/// Runs one controller over `ground` on the numerical loop.
pub(super) fn run_case(
    config: &ActuatorRthsConfig,
    p: &Prepared,
    controller: &ControllerSpec,
    ground: &[f64],
    paced: Option<Pacing>,
    observer: &dyn Observer,
) -> Result<CaseOutcome, StudyError> {
    let mut sim = build_loop(config, p, controller, ground.len())?;
    let viscous = matches!(sim.structure().elements().first(), Some(StoryDevice::Viscous(_)));
    let (stopped, latency) = drive(&mut sim, ground, paced, observer);
    let recorder = sim.into_recorder();
    let link = &p.structure.links()[p.link];
    let kept = [
        Channel::Velocity(link.upper),
        Channel::AbsoluteAcceleration(p.floor),
        Channel::AbsoluteAcceleration(p.roof),
        Channel::ElementForce(0),
        Channel::ElementDesiredForce(0),
        // No transfer system: no target or achieved interface displacement.
        Channel::TargetDisplacement,
        Channel::InterfaceDisplacement,
        Channel::ElementFrequency(0),
    ];
    let mut signals = signals_with(&recorder, p, kept, 1.0);
    if let Some(lower) = link.lower {
        let upper = recorder.column(Channel::Velocity(link.upper)).unwrap_or_default();
        let lower = recorder.column(Channel::Velocity(lower)).unwrap_or_default();
        signals.insert(Signal::DriftVelocity(p.link), upper.iter().zip(&lower).map(|(u, l)| u - l).collect());
    }
    let mut acc = Accumulator::new(
        &p.structure,
        &[p.link],
        WorkRule::Held,
        config.dt_s,
        config.spectrum_damping_ratio,
        config.csv_decimation,
    )?;
    let inputs = if viscous {
        acc = acc.with_continuous_device(0);
        engineering::Inputs::LeadContinuousForce
    } else {
        engineering::Inputs::Lead
    };
    signals.engineering =
        Some(engineering::accumulate(&recorder, p, acc, Channel::ElementForce(0), 1.0, inputs).finish(None));
    Ok(CaseOutcome { signals, stopped, latency, calibrated: None })
}
