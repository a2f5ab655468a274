//! The signals a study keeps from one run (or from its reference), addressed by typed
//! [`Signal`]s rather than column names, plus the per-floor peaks taken before the full
//! per-DOF histories are dropped (a 300 s record at 2 kHz with 15 DOF would otherwise hold
//! hundreds of MB per run).

use std::collections::BTreeMap;

use rild_structures::FloorPeaks;

/// One kept signal. DOF and link indices count from 0 in the structure's order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Signal {
    /// Drift across link `l` (m).
    Drift(usize),
    /// Velocity across link `l` (m/s).
    DriftVelocity(usize),
    /// Absolute acceleration of DOF `i` (m/s²).
    AbsoluteAcceleration(usize),
    /// Total force of the device(s) across the interface link (N, resisting convention).
    DeviceForce,
    /// Total force the controller asks for (N).
    DesiredForce,
    /// Interface displacement the numerical substructure asks for (m).
    TargetDisplacement,
    /// Interface displacement the transfer system achieved (m).
    AchievedDisplacement,
    /// The controller's tuning frequency or frequency estimate (rad/s).
    FrequencyEstimate,
    /// Acceleration the shake table was asked to reproduce (m/s²).
    TableTarget,
    /// Acceleration the shake table achieved (m/s²).
    TableAcceleration,
}

impl Signal {
    /// CSV column stem and unit suffix (`drift`, `m`), with DOF/link labels resolved by the
    /// caller.
    pub fn stem_and_unit(self) -> (&'static str, &'static str) {
        match self {
            Self::Drift(_) => ("drift", "m"),
            Self::DriftVelocity(_) => ("drift_velocity", "m_per_s"),
            Self::AbsoluteAcceleration(_) => ("a_abs", "m_per_s2"),
            Self::DeviceForce => ("force", "n"),
            Self::DesiredForce => ("desired_force", "n"),
            Self::TargetDisplacement => ("target", "m"),
            Self::AchievedDisplacement => ("achieved", "m"),
            Self::FrequencyEstimate => ("frequency", "rad_per_s"),
            Self::TableTarget => ("table_target_accel", "m_per_s2"),
            Self::TableAcceleration => ("table_accel", "m_per_s2"),
        }
    }
}

/// The kept signals of one run, all at the loop rate and of equal length (a run stopped by
/// an interlock is shorter than the record).
#[derive(Clone, Debug, Default)]
pub struct Signals {
    series: BTreeMap<Signal, Vec<f64>>,
    /// Peaks of every floor.
    pub floors: Vec<FloorPeaks>,
    /// Energy balance, envelopes, base shear and floor spectra, where the run computed them.
    pub engineering: Option<crate::engineering::Engineering>,
}

impl Signals {
    /// No series yet, with these floor peaks.
    pub fn with_floors(floors: Vec<FloorPeaks>) -> Self {
        Self { series: BTreeMap::new(), floors, engineering: None }
    }

    /// Keeps `values` as `signal`.
    pub fn insert(&mut self, signal: Signal, values: Vec<f64>) {
        self.series.insert(signal, values);
    }

    /// The series of `signal`, empty when it was not kept.
    pub fn get(&self, signal: Signal) -> &[f64] {
        self.series.get(&signal).map_or(&[], Vec::as_slice)
    }

    /// Whether `signal` was kept.
    pub fn has(&self, signal: Signal) -> bool {
        self.series.contains_key(&signal)
    }

    /// Number of samples (of the longest series).
    pub fn len(&self) -> usize {
        self.series.values().map(Vec::len).max().unwrap_or(0)
    }

    /// Whether nothing was kept.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Every `step`-th sample of every series (the floor peaks are kept as they are).
    #[must_use]
    pub fn decimated(&self, step: usize) -> Self {
        let step = step.max(1);
        let series =
            self.series.iter().map(|(k, v)| (*k, v.iter().step_by(step).copied().collect())).collect();
        Self { series, floors: self.floors.clone(), engineering: self.engineering.clone() }
    }

    /// What a linear response to the ground motion times `scale` (> 0) holds, from this one's:
    /// every series and peak times `scale`, the engineering outputs by
    /// [`crate::engineering::Engineering::scaled`].
    #[must_use]
    pub fn scaled(&self, scale: f64) -> Self {
        let series = self.series.iter().map(|(k, v)| (*k, v.iter().map(|x| x * scale).collect())).collect();
        let floors = self
            .floors
            .iter()
            .map(|f| FloorPeaks {
                floor: f.floor.clone(),
                peak_displacement_m: f.peak_displacement_m * scale,
                peak_drift_m: f.peak_drift_m * scale,
                peak_abs_accel_m_per_s2: f.peak_abs_accel_m_per_s2 * scale,
            })
            .collect();
        Self { series, floors, engineering: self.engineering.as_ref().map(|e| e.scaled(scale)) }
    }

    /// Bytes the series hold (what the reference cache counts against its bound).
    pub fn series_bytes(&self) -> usize {
        self.series.values().map(|v| v.len() * 8).sum::<usize>()
            + self.engineering.as_ref().map_or(0, |e| {
                let h = &e.history;
                8 * (h.input_j.len()
                    + h.inherent_damping_j.len()
                    + h.devices_j.len()
                    + h.stored_j.len()
                    + h.coupling_j.len())
            })
    }

    /// Whether the controller asked for any force (passive runs and the reference do not).
    pub fn has_desired_force(&self) -> bool {
        self.get(Signal::DesiredForce).iter().any(|f| *f != 0.0)
    }
}
