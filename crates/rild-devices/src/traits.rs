//! The three small traits every model implements, their plain-value inputs and outputs, and
//! the range-status flags the RTHS interlock reads.

use rild_dsp::Process;

/// Motion across a device's terminals and its command, for one sample.
///
/// `displacement_m` is the relative displacement of the terminals (m, positive in extension),
/// `velocity_m_per_s` its rate (m/s). `command` is the control input in the unit the model states
/// through [`Device::command_unit`]; passive elements ignore it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DeviceInput {
    /// Relative displacement across the terminals (m).
    pub displacement_m: f64,
    /// Relative velocity across the terminals (m/s).
    pub velocity_m_per_s: f64,
    /// Command (V or A, per model; ignored by passive elements).
    pub command: f64,
}

impl DeviceInput {
    /// Motion without a command (for passive elements, or a controllable device at zero command).
    pub fn motion(displacement_m: f64, velocity_m_per_s: f64) -> Self {
        Self { displacement_m, velocity_m_per_s, command: 0.0 }
    }

    pub(crate) fn is_finite(&self) -> bool {
        self.displacement_m.is_finite() && self.velocity_m_per_s.is_finite() && self.command.is_finite()
    }
}

/// Unit of a device's command input.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CommandUnit {
    /// The command is ignored (passive element).
    None,
    /// Volts (coil or driver voltage).
    Volt,
    /// Amperes (coil current set-point).
    Ampere,
    /// Newtons (a force set-point for an ideal force-limited device).
    Newton,
}

/// Range flags, latched from the first offending sample until [`Status::default`] is restored
/// by `clear_status` or `reset`. Models never panic or stop outside their valid range: they keep
/// running (saturating where the hardware would) and raise a flag for the interlock to act on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[allow(clippy::struct_excessive_bools, reason = "independent flags, read one by one by the interlock")]
pub struct Status {
    /// The displacement left the model's stroke.
    pub stroke_exceeded: bool,
    /// A velocity limit was exceeded (actuators, tables).
    pub velocity_exceeded: bool,
    /// A force capacity was reached (actuators, tables).
    pub force_exceeded: bool,
    /// The command left its admissible range and was clipped (or drove a coil past its rated current).
    pub command_out_of_range: bool,
    /// A non-finite input arrived (or an internal solve failed to stay finite); the sample was
    /// skipped and the state kept.
    pub non_finite_input: bool,
}

impl Status {
    /// True when no flag is raised.
    pub fn is_ok(&self) -> bool {
        *self == Self::default()
    }

    /// Name of the first raised flag, for interlock messages; `None` when [`Status::is_ok`].
    pub fn first_violation(&self) -> Option<&'static str> {
        [
            (self.non_finite_input, "non-finite input"),
            (self.stroke_exceeded, "stroke exceeded"),
            (self.velocity_exceeded, "velocity limit exceeded"),
            (self.force_exceeded, "force capacity reached"),
            (self.command_out_of_range, "command out of range"),
        ]
        .into_iter()
        .find_map(|(raised, name)| raised.then_some(name))
    }
}

/// A damping or stiffness element driven by the motion of its terminals.
///
/// **Sign convention**: `process` returns the force the device exerts *resisting* the motion,
/// in N: `F = +c·v` for a dashpot and `F = +k·x` for a spring, so the power it absorbs is
/// `F·v` (≥ 0 for a dissipative element). The force it applies to the structure attached to
/// its moving terminal is `−F`.
pub trait Device: Process<DeviceInput, f64> {
    /// Unit of [`DeviceInput::command`].
    fn command_unit(&self) -> CommandUnit;
    /// Latched range flags.
    fn status(&self) -> Status;
    /// Clears the range flags, keeping the state.
    fn clear_status(&mut self);
    /// Returns the state to rest (zero displacement, zero force, zero command) and clears the flags.
    fn reset(&mut self);
}

/// Command and specimen reaction for one plant sample.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlantInput {
    /// Command: the displacement the plant is asked to impose (m).
    pub command_m: f64,
    /// Force the specimen exerts on the plant's moving end (N), in the specimen's resisting
    /// convention ([`Device`]): it opposes the plant's motion when positive with positive velocity.
    pub reaction_force_n: f64,
}

/// Motion a plant imposes on its specimen at the end of one sample.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlantOutput {
    /// Displacement (m).
    pub displacement_m: f64,
    /// Velocity (m/s).
    pub velocity_m_per_s: f64,
    /// Acceleration (m/s²).
    pub acceleration_m_per_s2: f64,
}

/// An actuator or shake table: command and specimen reaction in, imposed motion out.
pub trait Plant: Process<PlantInput, PlantOutput> {
    /// Latched range flags (stroke, velocity, force, non-finite input).
    fn status(&self) -> Status;
    /// Clears the range flags, keeping the state.
    fn clear_status(&mut self);
    /// Returns the plant to rest and clears the flags.
    fn reset(&mut self);
}

/// A transducer: true value in, measured value out (same unit).
pub trait Sensor: Process<f64> {
    /// Latency in whole samples.
    fn latency_samples(&self) -> usize;
    /// Clears the latency line and restarts the noise sequence from its seed.
    fn reset(&mut self);
}

/// Drives any device through a motion and command history, writing its force (N) into `force_n`.
///
/// All slices must have the same length (checked in debug builds; the shortest wins otherwise).
///
/// ```
/// use rild_devices::{drive, ViscousConfig};
/// let mut d = ViscousConfig { damping_n_s_per_m: 10.0 }.build(0.01).unwrap();
/// let mut f = [0.0; 2];
/// drive(&mut d, &[0.0, 0.1], &[1.0, 2.0], &[0.0, 0.0], &mut f);
/// assert_eq!(f, [10.0, 20.0]);
/// ```
pub fn drive<D: Device + ?Sized>(
    device: &mut D,
    displacement_m: &[f64],
    velocity_m_per_s: &[f64],
    command: &[f64],
    force_n: &mut [f64],
) {
    debug_assert_eq!(displacement_m.len(), velocity_m_per_s.len(), "drive: length mismatch");
    debug_assert_eq!(displacement_m.len(), command.len(), "drive: length mismatch");
    debug_assert_eq!(displacement_m.len(), force_n.len(), "drive: length mismatch");
    for (((x, v), u), f) in displacement_m.iter().zip(velocity_m_per_s).zip(command).zip(force_n.iter_mut()) {
        *f = device.process(DeviceInput { displacement_m: *x, velocity_m_per_s: *v, command: *u });
    }
}

/// Work done on a device over a sampled history (J): trapezoidal rule on `F·v`.
///
/// Positive means the device absorbed energy. Used by the energy tests and by scenario reports.
///
/// ```
/// let w = rild_devices::absorbed_work_j(&[1.0, 1.0, 1.0], &[2.0, 2.0, 2.0], 0.5);
/// assert!((w - 2.0).abs() < 1e-15);
/// ```
pub fn absorbed_work_j(force_n: &[f64], velocity_m_per_s: &[f64], dt_s: f64) -> f64 {
    let p = force_n.iter().zip(velocity_m_per_s).map(|(f, v)| f * v);
    let mut prev = None;
    let mut w = 0.0;
    for pi in p {
        if let Some(p0) = prev {
            w += 0.5 * (p0 + pi) * dt_s;
        }
        prev = Some(pi);
    }
    w
}
