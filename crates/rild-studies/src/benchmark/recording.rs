//! What one benchmark run keeps: the loop's typed channels in a preallocated [`Recorder`] and
//! how the run ended. Criteria, tables, figures and CSV read the channels from here.

use rild_rths::channel::Channel;
use rild_rths::fixed_step::Outcome;
use rild_rths::interlock::Trip;
use rild_rths::recorder::Recorder;

/// The channels of a benchmark run, in recording order: the target `y` (floor 1 of the
/// substructure), the measured `x_m` after noise and A/D, the actuator command after the D/A,
/// the true `x_m`, the measured load-cell force entering the substructure, then the
/// substructure's floors 1–3 (`Displacement(0)` is floor 1, the target itself).
pub const CHANNELS: [Channel; 8] = [
    Channel::TargetDisplacement,
    Channel::MeasuredDisplacement,
    Channel::TransferCommand,
    Channel::InterfaceDisplacement,
    Channel::MeasuredForce,
    Channel::Displacement(0),
    Channel::Displacement(1),
    Channel::Displacement(2),
];

/// The channels up to the substructure's displacements; those follow as one part of the row.
pub const HEAD_CHANNELS: usize = 5;

/// A recorder of [`CHANNELS`] for `capacity` samples; `dof_labels` name the substructure's
/// floors in the column names (`x_2_m`).
pub fn recorder(dof_labels: &[String], capacity: usize) -> Recorder {
    Recorder::new(&CHANNELS, dof_labels, capacity)
}

/// The signals of one run at `t_k`, up to the end or the interlock trip (inclusive), and how
/// it ended.
#[derive(Clone, Debug)]
pub struct Recording {
    recorder: Recorder,
    outcome: Outcome,
}

impl Recording {
    /// A finished run's recorder and outcome.
    pub fn new(recorder: Recorder, outcome: Outcome) -> Self {
        Self { recorder, outcome }
    }

    /// The recorder, with every channel of [`CHANNELS`].
    pub fn recorder(&self) -> &Recorder {
        &self.recorder
    }

    /// How the run ended.
    pub fn outcome(&self) -> Outcome {
        self.outcome
    }

    /// The interlock that stopped the run, if any.
    pub fn trip(&self) -> Option<Trip> {
        match self.outcome {
            Outcome::Completed => None,
            Outcome::Stopped(trip) => Some(trip),
        }
    }

    /// True when no interlock tripped.
    pub fn stable(&self) -> bool {
        self.trip().is_none()
    }

    /// Number of recorded samples.
    pub fn len(&self) -> usize {
        self.recorder.len()
    }

    /// True when nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.recorder.is_empty()
    }

    /// The samples of `channel`; empty when the channel is not recorded (every channel of
    /// [`CHANNELS`] is), so a reader of an unknown channel sees a zero-length signal rather
    /// than a panic.
    pub fn column(&self, channel: Channel) -> Vec<f64> {
        self.recorder.column(channel).unwrap_or_default()
    }
}

impl PartialEq for Recording {
    /// Same outcome, same channels and equal samples (compared as numbers, as a derived
    /// `PartialEq` on the columns would).
    fn eq(&self, other: &Self) -> bool {
        self.outcome == other.outcome
            && self.recorder.channels() == other.recorder.channels()
            && self.recorder.columns().eq(other.recorder.columns())
    }
}
