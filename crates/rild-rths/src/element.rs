//! Elements across a structure's links, as the numerical and shake-table loops step them: each
//! reads the motion across its link at the start of a step and returns the resisting force it
//! exerts over that step (plus, where it has them, the desired force and the device command).
//!
//! The trait is [`LinkElement`]; the implementations here are generic over the rild-devices and
//! rild-control traits, so any device, controller and tracking law fits:
//!
//! | element | force |
//! |---|---|
//! | [`LinearElement`] | `c·v` or `k·x`, folded into the integrator's matrices (exact, no lag) |
//! | [`PassiveDevice`] | a `rild_devices::Device` at a fixed command |
//! | [`ControlledDevice`] | a device driven by a `rild_control::Controller` and `TrackingLaw` |
//! | [`IdealActuator`] | exactly the controller's desired force |
//!
//! [`crate::components::AnyElement`] chooses one at run time. Sign convention as everywhere: the
//! force is the resisting force across the link (`F = c·v` for a dashpot), acting as `−F` on the
//! link's upper DOF and `+F` on its lower one.

use rild_control::{Controller, Measurement, TrackingInput, TrackingLaw};
use rild_devices::{Device, DeviceInput, Status};
use rild_dsp::Process;
use rild_structures::ElementKind;

use crate::RthsError;
use crate::hybrid::Specimen;

// The remaining device models as controlled-device candidates (the others are in `hybrid`);
// none has a coil current to report.
impl Specimen for rild_devices::BoucWenMrDamper {}
impl Specimen for rild_devices::Coulomb {}

/// Motion across an element's link at the start of a step (`t_k`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LinkMotion {
    /// Drift `x_upper − x_lower` (m).
    pub drift_m: f64,
    /// Drift velocity (m/s).
    pub drift_velocity_m_per_s: f64,
    /// Drift acceleration (m/s²) from the equation of motion at `t_k` with the previous step's
    /// inputs still held: the acceleration at `t_k` with this step's forces depends on those
    /// forces, so a causal element cannot read it.
    pub drift_acceleration_m_per_s2: f64,
}

/// What an element produced for one step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ElementOutput {
    /// Resisting force across the link (N), held over the step.
    pub force_n: f64,
    /// The controller's desired force (N); NaN for elements without a controller.
    pub desired_force_n: f64,
    /// The device command (V or A, as the device's unit); NaN where there is none.
    pub command: f64,
}

impl ElementOutput {
    /// A force with neither desired force nor command.
    ///
    /// ```
    /// let o = rild_rths::element::ElementOutput::force(2.5);
    /// assert_eq!(o.force_n, 2.5);
    /// assert!(o.desired_force_n.is_nan() && o.command.is_nan());
    /// ```
    pub fn force(force_n: f64) -> Self {
        Self { force_n, desired_force_n: f64::NAN, command: f64::NAN }
    }
}

/// Which optional outputs an element reports (fixed when it is built, so the recorder's
/// channels are known before the run).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Reports {
    /// [`ElementOutput::desired_force_n`] is meaningful.
    pub desired_force: bool,
    /// [`ElementOutput::command`] is meaningful.
    pub command: bool,
    /// [`LinkElement::frequency_rad_s`] is meaningful (an adaptive controller's estimate).
    pub frequency: bool,
}

/// An element across a link: [`LinkMotion`] in, [`ElementOutput`] out, once per step. Like every
/// `process` in the workspace it never allocates, fails or panics.
pub trait LinkElement: Process<LinkMotion, ElementOutput> {
    /// Which optional outputs it reports.
    fn reports(&self) -> Reports {
        Reports::default()
    }

    /// The controller's tuning frequency or current frequency estimate (rad/s); NaN for
    /// elements without a controller.
    fn frequency_rad_s(&self) -> f64 {
        f64::NAN
    }

    /// The device's latched range flags (none for elements without a device model).
    fn status(&self) -> Status {
        Status::default()
    }

    /// `Some(kind)` for a linear viscous or spring element that the loop may fold into the
    /// integrator's damping or stiffness matrix: its force then acts within the step exactly
    /// (no one-step lag), and `process` only reports it.
    fn linear(&self) -> Option<ElementKind> {
        None
    }

    /// Returns to rest.
    fn reset(&mut self);
}

/// A linear dashpot (`F = c·v`) or spring (`F = k·x`) across a link. The loops fold it into the
/// integrator ([`LinkElement::linear`]), so it is integrated exactly with the structure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearElement {
    kind: ElementKind,
}

impl LinearElement {
    /// Accepts [`ElementKind::Viscous`] and [`ElementKind::Spring`] with finite coefficients;
    /// anything else has internal dynamics and is refused.
    ///
    /// ```
    /// use rild_rths::element::{LinearElement, LinkMotion};
    /// use rild_dsp::Process;
    /// use rild_structures::ElementKind;
    /// let mut e = LinearElement::new(ElementKind::Viscous { damping_n_s_per_m: 100.0 }).unwrap();
    /// let m = LinkMotion { drift_m: 0.1, drift_velocity_m_per_s: 0.5, drift_acceleration_m_per_s2: 0.0 };
    /// assert_eq!(e.process(m).force_n, 50.0);
    /// assert!(LinearElement::new(ElementKind::Rild { loss_factor: 0.5 }).is_err());
    /// ```
    pub fn new(kind: ElementKind) -> Result<Self, RthsError> {
        let (parameter, value) = match kind {
            ElementKind::Viscous { damping_n_s_per_m } => ("damping_n_s_per_m", damping_n_s_per_m),
            ElementKind::Spring { stiffness_n_per_m } => ("stiffness_n_per_m", stiffness_n_per_m),
            other => {
                return Err(RthsError::Component {
                    component: "linear element",
                    message: format!("`{}` is not a linear viscous or spring element", other.name()),
                });
            }
        };
        if value.is_finite() {
            Ok(Self { kind })
        } else {
            Err(RthsError::Parameter { parameter, value, reason: "must be finite" })
        }
    }
}

impl Process<LinkMotion, ElementOutput> for LinearElement {
    #[inline]
    fn process(&mut self, m: LinkMotion) -> ElementOutput {
        ElementOutput::force(match self.kind {
            ElementKind::Viscous { damping_n_s_per_m } => damping_n_s_per_m * m.drift_velocity_m_per_s,
            ElementKind::Spring { stiffness_n_per_m } => stiffness_n_per_m * m.drift_m,
            // `new` admits only the two kinds above.
            _ => 0.0,
        })
    }
}

impl LinkElement for LinearElement {
    fn linear(&self) -> Option<ElementKind> {
        Some(self.kind)
    }

    fn reset(&mut self) {}
}

/// A device at a fixed command (a viscous or Maxwell element, or an MR damper passive-off/on).
/// Its force enters the structure explicitly, one step behind the motion that produced it.
#[derive(Clone, Debug)]
pub struct PassiveDevice<D> {
    device: D,
    command: f64,
}

impl<D: Device> PassiveDevice<D> {
    /// Wraps `device`, held at `command` (its unit; ignored by passive elements).
    ///
    /// ```
    /// use rild_rths::element::{LinkMotion, PassiveDevice};
    /// use rild_devices::ViscousConfig;
    /// use rild_dsp::Process;
    /// let d = ViscousConfig { damping_n_s_per_m: 10.0 }.build(0.001).unwrap();
    /// let mut e = PassiveDevice::new(d, 0.0).unwrap();
    /// assert_eq!(e.process(LinkMotion { drift_velocity_m_per_s: 2.0, ..Default::default() }).force_n, 20.0);
    /// ```
    pub fn new(device: D, command: f64) -> Result<Self, RthsError> {
        if command.is_finite() {
            Ok(Self { device, command })
        } else {
            Err(RthsError::Parameter { parameter: "command", value: command, reason: "must be finite" })
        }
    }

    /// The device.
    pub fn device(&self) -> &D {
        &self.device
    }
}

impl<D: Device> Process<LinkMotion, ElementOutput> for PassiveDevice<D> {
    #[inline]
    fn process(&mut self, m: LinkMotion) -> ElementOutput {
        let force_n = self.device.process(DeviceInput {
            displacement_m: m.drift_m,
            velocity_m_per_s: m.drift_velocity_m_per_s,
            command: self.command,
        });
        ElementOutput { force_n, desired_force_n: f64::NAN, command: self.command }
    }
}

impl<D: Device> LinkElement for PassiveDevice<D> {
    fn status(&self) -> Status {
        self.device.status()
    }

    fn reset(&mut self) {
        self.device.reset();
    }
}

/// A semi-active device driven by a controller and a tracking law, as in the hybrid loop but
/// with the link's motion in place of sensors: the controller reads the drift, its velocity and
/// acceleration and the device's force of the previous step (the load cell reads the force
/// after the device moved), and the law turns the desired force into the device command.
#[derive(Clone, Debug)]
pub struct ControlledDevice<D, C, L> {
    device: D,
    controller: C,
    law: L,
    measured_force_n: f64,
}

impl<D: Specimen, C: Controller<f64>, L: TrackingLaw<f64>> ControlledDevice<D, C, L> {
    /// Composes the three; the law's command unit must be the device's (volts or amperes), or the
    /// device passive.
    ///
    /// ```
    /// use rild_control::{CfbConfig, CommandUnit, ConstantCommandConfig};
    /// use rild_devices::SmallMrDamperConfig;
    /// use rild_rths::element::ControlledDevice;
    /// let dt = 0.0005;
    /// let cfb = CfbConfig { loss_factor: 0.4, stiffness_n_per_m: 12_300.0, frequency_hz: 0.25, clip_to_dissipative: true };
    /// let law = ConstantCommandConfig { command: 5.0, unit: CommandUnit::Volts }.build(dt).unwrap();
    /// let damper = SmallMrDamperConfig::default().build(dt).unwrap();
    /// assert!(ControlledDevice::new(damper, cfb.build(dt).unwrap(), law).is_ok());
    /// let amps = ConstantCommandConfig { command: 1.0, unit: CommandUnit::Amperes }.build(dt).unwrap();
    /// let damper = SmallMrDamperConfig::default().build(dt).unwrap();
    /// assert!(ControlledDevice::new(damper, cfb.build(dt).unwrap(), amps).is_err());
    /// ```
    pub fn new(device: D, controller: C, law: L) -> Result<Self, RthsError> {
        use rild_control::CommandUnit as Law;
        use rild_devices::CommandUnit as Dev;
        let (law_unit, device_unit) = (law.command_unit(), device.command_unit());
        let agree = matches!(
            (law_unit, device_unit),
            (_, Dev::None)
                | (Law::Volts, Dev::Volt)
                | (Law::Amperes, Dev::Ampere)
                | (Law::Newtons, Dev::Newton)
        );
        if agree {
            Ok(Self { device, controller, law, measured_force_n: 0.0 })
        } else {
            Err(RthsError::Component {
                component: "controlled device",
                message: format!(
                    "tracking law commands in {law_unit:?} but the device takes {device_unit:?}"
                ),
            })
        }
    }

    /// The device.
    pub fn device(&self) -> &D {
        &self.device
    }

    /// The controller.
    pub fn controller(&self) -> &C {
        &self.controller
    }
}

impl<D: Specimen, C: Controller<f64>, L: TrackingLaw<f64>> Process<LinkMotion, ElementOutput>
    for ControlledDevice<D, C, L>
{
    #[inline]
    fn process(&mut self, m: LinkMotion) -> ElementOutput {
        let f_m = self.measured_force_n;
        let (x, v) = (m.drift_m, m.drift_velocity_m_per_s);
        let desired_force_n =
            self.controller.process(Measurement::device(x, v, m.drift_acceleration_m_per_s2, f_m));
        let command = self.law.process(TrackingInput {
            desired_force_n,
            measured_force_n: f_m,
            velocity_m_per_s: v,
            coil_current_a: self.device.coil_current_a(),
        });
        let force_n = self.device.process(DeviceInput { displacement_m: x, velocity_m_per_s: v, command });
        self.measured_force_n = force_n;
        ElementOutput { force_n, desired_force_n, command }
    }
}

impl<D: Specimen, C: Controller<f64>, L: TrackingLaw<f64>> LinkElement for ControlledDevice<D, C, L> {
    fn reports(&self) -> Reports {
        Reports { desired_force: true, command: true, frequency: false }
    }

    fn status(&self) -> Status {
        self.device.status()
    }

    fn reset(&mut self) {
        self.device.reset();
        self.controller.reset();
        self.measured_force_n = 0.0;
    }
}

/// An ideal actuator: the force is exactly the controller's desired force (a CFB element, or
/// any active control law). The controller's measured force is the actuator's previous force.
#[derive(Clone, Debug)]
pub struct IdealActuator<C> {
    controller: C,
    force_n: f64,
}

impl<C: Controller<f64>> IdealActuator<C> {
    /// Wraps `controller`.
    ///
    /// ```
    /// use rild_control::CfbConfig;
    /// use rild_dsp::Process;
    /// use rild_rths::element::{IdealActuator, LinkMotion};
    /// let cfb = CfbConfig { loss_factor: 0.6, stiffness_n_per_m: 1e4, frequency_hz: 0.25, clip_to_dissipative: false };
    /// let mut a = IdealActuator::new(cfb.build(0.001).unwrap());
    /// let f = a.process(LinkMotion { drift_m: 0.01, ..Default::default() }).force_n;
    /// assert!(f > 0.0 && f <= 0.6 * 1e4 * 0.01);
    /// ```
    pub fn new(controller: C) -> Self {
        Self { controller, force_n: 0.0 }
    }

    /// The controller.
    pub fn controller(&self) -> &C {
        &self.controller
    }
}

impl<C: Controller<f64>> Process<LinkMotion, ElementOutput> for IdealActuator<C> {
    #[inline]
    fn process(&mut self, m: LinkMotion) -> ElementOutput {
        self.force_n = self.controller.process(Measurement::device(
            m.drift_m,
            m.drift_velocity_m_per_s,
            m.drift_acceleration_m_per_s2,
            self.force_n,
        ));
        ElementOutput::force(self.force_n)
    }
}

impl<C: Controller<f64>> LinkElement for IdealActuator<C> {
    fn reset(&mut self) {
        self.controller.reset();
        self.force_n = 0.0;
    }
}
