//! Fault injection for the hybrid loop, as a laboratory rehearses its failure modes: a sensor
//! that drops out (holds its last reading or reads zero), sticks at a value, spikes or reads
//! NaN; a frame overrun (the step's command computed too late, so the actuator keeps the
//! previous one); actuator saturation (the command clipped); a damper coil open circuit (no
//! current reaches the coil). Each acts over a time window; the wrappers pass everything through
//! unchanged outside it and allocate nothing. A fault either leaves the loop running degraded
//! (the run completes; the study says which faults acted and for how many steps) or drives a
//! signal non-finite or out of range, and an interlock stops the run with every sample kept.

use rild_devices::{CommandUnit, Device, DeviceInput, Plant, PlantInput, PlantOutput, Sensor, Status};
use rild_dsp::Process;
use serde::{Deserialize, Serialize};

use crate::RthsError;

/// Which of the loop's four sensors a sensor fault hits.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SensorName {
    /// The specimen displacement transducer.
    Displacement,
    /// The velocity the controller reads.
    Velocity,
    /// The acceleration the controller reads.
    Acceleration,
    /// The load cell.
    Force,
}

/// What a faulty sensor reads while the fault acts.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SensorFaultKind {
    /// Dropout: the acquisition keeps the last good reading.
    DropoutHold,
    /// Dropout: the acquisition reads zero.
    DropoutZero,
    /// The sensor sticks at `value` (its unit).
    Stuck {
        /// The reading (sensor unit).
        value: f64,
    },
    /// `magnitude` is added to the reading (an electrical spike; one sample for a window of
    /// one step).
    Spike {
        /// Added to the reading (sensor unit).
        magnitude: f64,
    },
    /// The reading is NaN (a broken conversion).
    NotANumber,
}

/// One fault and when it acts.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Fault {
    /// A sensor fault.
    Sensor {
        /// Which sensor.
        sensor: SensorName,
        /// What it reads meanwhile.
        kind: SensorFaultKind,
        /// Start (s).
        start_s: f64,
        /// Length (s); `inf` to the end.
        #[serde(deserialize_with = "crate::inf_or_number::deserialize")]
        duration_s: f64,
    },
    /// The command of each step in the window is computed too late: the actuator keeps the
    /// previous step's command.
    FrameOverrun {
        /// Start (s).
        start_s: f64,
        /// Length (s); `inf` to the end.
        #[serde(deserialize_with = "crate::inf_or_number::deserialize")]
        duration_s: f64,
    },
    /// The actuator command is clipped to `±limit_m`.
    ActuatorSaturation {
        /// Largest command magnitude (m).
        limit_m: f64,
        /// Start (s).
        start_s: f64,
        /// Length (s); `inf` to the end.
        #[serde(deserialize_with = "crate::inf_or_number::deserialize")]
        duration_s: f64,
    },
    /// The damper's coil is open: its command is zero whatever the law asks.
    CoilOpenCircuit {
        /// Start (s).
        start_s: f64,
        /// Length (s); `inf` to the end.
        #[serde(deserialize_with = "crate::inf_or_number::deserialize")]
        duration_s: f64,
    },
}

impl Fault {
    /// Short name for summaries (`sensor force dropout_hold`, `frame_overrun`, …).
    pub fn label(&self) -> String {
        match self {
            Self::Sensor { sensor, kind, .. } => {
                let kind = match kind {
                    SensorFaultKind::DropoutHold => "dropout_hold".to_owned(),
                    SensorFaultKind::DropoutZero => "dropout_zero".to_owned(),
                    SensorFaultKind::Stuck { value } => format!("stuck at {value}"),
                    SensorFaultKind::Spike { magnitude } => format!("spike {magnitude}"),
                    SensorFaultKind::NotANumber => "nan".to_owned(),
                };
                format!("sensor {} {kind}", format!("{sensor:?}").to_lowercase())
            }
            Self::FrameOverrun { .. } => "frame_overrun".to_owned(),
            Self::ActuatorSaturation { limit_m, .. } => format!("actuator_saturation ±{limit_m} m"),
            Self::CoilOpenCircuit { .. } => "coil_open_circuit".to_owned(),
        }
    }

    fn timing(&self) -> (f64, f64) {
        match *self {
            Self::Sensor { start_s, duration_s, .. }
            | Self::FrameOverrun { start_s, duration_s }
            | Self::ActuatorSaturation { start_s, duration_s, .. }
            | Self::CoilOpenCircuit { start_s, duration_s } => (start_s, duration_s),
        }
    }

    /// The steps it acts on at loop step `dt_s`, validated.
    pub fn window(&self, dt_s: f64) -> Result<StepWindow, RthsError> {
        let (start_s, duration_s) = self.timing();
        if !(start_s.is_finite() && start_s >= 0.0) {
            return Err(RthsError::Parameter {
                parameter: "faults.start_s",
                value: start_s,
                reason: "must be finite and non-negative",
            });
        }
        if !(duration_s > 0.0) {
            return Err(RthsError::Parameter {
                parameter: "faults.duration_s",
                value: duration_s,
                reason: "must be positive (inf: to the end)",
            });
        }
        if let Self::ActuatorSaturation { limit_m, .. } = *self
            && !(limit_m.is_finite() && limit_m >= 0.0)
        {
            return Err(RthsError::Parameter {
                parameter: "faults.limit_m",
                value: limit_m,
                reason: "must be finite and non-negative",
            });
        }
        if let Self::Sensor {
            kind: SensorFaultKind::Stuck { value: v } | SensorFaultKind::Spike { magnitude: v },
            ..
        } = *self
            && !v.is_finite()
        {
            return Err(RthsError::Parameter {
                parameter: "faults.kind",
                value: v,
                reason: "must be finite (use not_a_number for NaN)",
            });
        }
        let first = (start_s / dt_s).round();
        let count = (duration_s / dt_s).round().max(1.0);
        // Counts past 2⁶³ steps are "to the end" for any record.
        let to_step = |v: f64| if v < 9.2e18 { v as u64 } else { u64::MAX };
        let first = to_step(first);
        Ok(StepWindow { first, end: first.saturating_add(to_step(count)) })
    }
}

/// Steps `first..end` (loop step indices, the first step being 0).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StepWindow {
    /// First step the fault acts on.
    pub first: u64,
    /// One past the last.
    pub end: u64,
}

impl StepWindow {
    /// Never active.
    pub const NEVER: Self = Self { first: u64::MAX, end: u64::MAX };

    /// Whether step `k` is inside.
    #[inline]
    pub fn contains(&self, k: u64) -> bool {
        k >= self.first && k < self.end
    }

    /// Steps inside among the first `steps` of a run.
    pub fn overlap(&self, steps: u64) -> u64 {
        self.end.min(steps).saturating_sub(self.first.min(steps))
    }
}

/// A sensor with an optional fault.
#[derive(Clone, Debug)]
pub struct FaultySensor<S> {
    inner: S,
    kind: SensorFaultKind,
    window: StepWindow,
    step: u64,
    last: f64,
}

impl<S: Sensor> FaultySensor<S> {
    /// `inner` with no fault.
    pub fn healthy(inner: S) -> Self {
        Self { inner, kind: SensorFaultKind::DropoutHold, window: StepWindow::NEVER, step: 0, last: 0.0 }
    }

    /// `inner` reading as `kind` says over `window`.
    pub fn with_fault(inner: S, kind: SensorFaultKind, window: StepWindow) -> Self {
        Self { kind, window, ..Self::healthy(inner) }
    }
}

impl<S: Sensor> Process<f64> for FaultySensor<S> {
    #[inline]
    fn process(&mut self, x: f64) -> f64 {
        let y = self.inner.process(x);
        let active = self.window.contains(self.step);
        self.step += 1;
        if !active {
            self.last = y;
            return y;
        }
        match self.kind {
            SensorFaultKind::DropoutHold => self.last,
            SensorFaultKind::DropoutZero => 0.0,
            SensorFaultKind::Stuck { value } => value,
            SensorFaultKind::Spike { magnitude } => y + magnitude,
            SensorFaultKind::NotANumber => f64::NAN,
        }
    }
}

impl<S: Sensor> Sensor for FaultySensor<S> {
    fn latency_samples(&self) -> usize {
        self.inner.latency_samples()
    }

    fn reset(&mut self) {
        self.inner.reset();
        self.step = 0;
        self.last = 0.0;
    }
}

/// An actuator with optional frame overruns and command saturation.
#[derive(Clone, Debug)]
pub struct FaultyPlant<P> {
    inner: P,
    overrun: StepWindow,
    saturation: StepWindow,
    limit_m: f64,
    step: u64,
    last_command_m: f64,
}

impl<P: Plant> FaultyPlant<P> {
    /// `inner` with no fault.
    pub fn healthy(inner: P) -> Self {
        Self {
            inner,
            overrun: StepWindow::NEVER,
            saturation: StepWindow::NEVER,
            limit_m: f64::INFINITY,
            step: 0,
            last_command_m: 0.0,
        }
    }

    /// Frame overruns over `window`.
    #[must_use]
    pub fn with_overrun(mut self, window: StepWindow) -> Self {
        self.overrun = window;
        self
    }

    /// The command clipped to `±limit_m` over `window`.
    #[must_use]
    pub fn with_saturation(mut self, limit_m: f64, window: StepWindow) -> Self {
        self.limit_m = limit_m;
        self.saturation = window;
        self
    }

    /// The plant inside.
    pub fn inner(&self) -> &P {
        &self.inner
    }
}

impl<P: Plant> Process<PlantInput, PlantOutput> for FaultyPlant<P> {
    #[inline]
    fn process(&mut self, x: PlantInput) -> PlantOutput {
        let k = self.step;
        self.step += 1;
        let mut command_m = if self.overrun.contains(k) { self.last_command_m } else { x.command_m };
        if self.saturation.contains(k) {
            command_m = command_m.clamp(-self.limit_m, self.limit_m);
        }
        self.last_command_m = command_m;
        self.inner.process(PlantInput { command_m, ..x })
    }
}

impl<P: Plant> Plant for FaultyPlant<P> {
    fn status(&self) -> Status {
        self.inner.status()
    }

    fn clear_status(&mut self) {
        self.inner.clear_status();
    }

    fn reset(&mut self) {
        self.inner.reset();
        self.step = 0;
        self.last_command_m = 0.0;
    }
}

/// A controllable damper whose coil may open.
#[derive(Clone, Debug)]
pub struct FaultyDevice<D> {
    inner: D,
    open: StepWindow,
    step: u64,
}

impl<D: Device> FaultyDevice<D> {
    /// `inner` with no fault.
    pub fn healthy(inner: D) -> Self {
        Self { inner, open: StepWindow::NEVER, step: 0 }
    }

    /// The coil open over `window`.
    #[must_use]
    pub fn with_open_coil(mut self, window: StepWindow) -> Self {
        self.open = window;
        self
    }

    /// The device inside.
    pub fn inner(&self) -> &D {
        &self.inner
    }
}

impl<D: Device> Process<DeviceInput, f64> for FaultyDevice<D> {
    #[inline]
    fn process(&mut self, x: DeviceInput) -> f64 {
        let open = self.open.contains(self.step);
        self.step += 1;
        self.inner.process(if open { DeviceInput { command: 0.0, ..x } } else { x })
    }
}

impl<D: Device> Device for FaultyDevice<D> {
    fn command_unit(&self) -> CommandUnit {
        self.inner.command_unit()
    }

    fn status(&self) -> Status {
        self.inner.status()
    }

    fn clear_status(&mut self) {
        self.inner.clear_status();
    }

    fn reset(&mut self) {
        self.inner.reset();
        self.step = 0;
    }
}

impl<D: crate::hybrid::Specimen> crate::hybrid::Specimen for FaultyDevice<D> {
    fn coil_current_a(&self) -> f64 {
        self.inner.coil_current_a()
    }
}

#[cfg(test)]
mod tests;
