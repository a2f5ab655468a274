//! The suspension scenario file (`fixtures/scenarios/suspension.ron`) and its validation.

use std::path::Path;

use rild_control::{AdaptiveCfbConfig, FrequencyEstimator, HybridConfig, MrVoltageInverseConfig};
use rild_devices::{LabSensorConfig, SmallMrDamperConfig};
use rild_structures::{RoadClass, RoadProfileConfig};
use rild_study_kit::Scenario;
use serde::{Deserialize, Serialize};

use crate::{StudyError, positive};

/// Every setting of the study.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SuspensionScenario {
    /// Structure fixture (a `QuarterCar` model).
    pub structure: String,
    /// Loop step (s).
    pub dt_s: f64,
    /// Loss factor `η` of ideal RILD, CFB and MCFB, on `k_s`.
    pub loss_factor: f64,
    /// Skyhook damping as designed in the source (N·s/m).
    pub skyhook_damping_n_s_per_m: f64,
    /// Groundhook damping as designed in the source (N·s/m).
    pub groundhook_damping_n_s_per_m: f64,
    /// The hybrid law.
    pub hybrid: HybridConfig,
    /// Band-limited white road displacement.
    pub white_noise: WhiteNoiseSettings,
    /// The ISO 8608 road.
    pub road: RoadProfileConfig,
    /// Vehicle speeds over the road (km/h).
    pub speeds_kmh: Vec<f64>,
    /// The semi-active variant.
    pub semi_active: SemiActiveSettings,
    /// H1 estimation.
    pub transmissibility: TransmissibilitySettings,
    /// The gain criterion of the source.
    pub criterion: CriterionSettings,
    /// The sprung-mass sweep.
    pub robustness: RobustnessSettings,
    /// MCFB on Kalman estimates.
    pub kalman: KalmanSettings,
    /// Adaptive CFB/MCFB over a stop-and-go drive.
    pub adaptive: AdaptiveDriveSettings,
    /// Length of the force–deflection window drawn per speed (s).
    pub hysteresis_window_s: f64,
    /// Keep every n-th sample in the CSV files.
    pub csv_decimation: usize,
}

/// Band-limited white noise of the road displacement.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WhiteNoiseSettings {
    /// Lower band edge (Hz).
    pub band_low_hz: f64,
    /// Upper band edge (Hz).
    pub band_high_hz: f64,
    /// Length (s).
    pub duration_s: f64,
    /// RMS road displacement (m).
    pub rms_m: f64,
    /// Seed of the phases.
    pub seed: u64,
}

/// The MR damper that realises the semi-active variants.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SemiActiveSettings {
    /// The damper model (docs/devices.md §1).
    pub damper: SmallMrDamperConfig,
    /// Its voltage law (inverse of `f_MR`, with sign check).
    pub tracking: MrVoltageInverseConfig,
}

/// Welch H1 settings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TransmissibilitySettings {
    /// Segment length (samples, a power of two is fastest).
    pub segment_samples: usize,
    /// Lowest and highest frequency reported (Hz).
    pub band_hz: (f64, f64),
}

/// Search for the skyhook and groundhook gains by the source's criterion.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CriterionSettings {
    /// Upper end of the bracket (N·s/m).
    pub max_damping_n_s_per_m: f64,
    /// Bisection steps (the bracket shrinks by 2 per step).
    pub iterations: usize,
}

/// The sprung-mass sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobustnessSettings {
    /// Speed over the road (km/h).
    pub speed_kmh: f64,
    /// `m_s` as multiples of the nominal one.
    pub sprung_mass_factors: Vec<f64>,
}

/// The accelerometer and the estimator's noise model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KalmanSettings {
    /// The sprung-mass accelerometer (m/s²).
    pub accelerometer: LabSensorConfig,
}

/// The stop-and-go drive and the adaptive laws.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdaptiveDriveSettings {
    /// Stop-and-go cycles.
    pub cycles: usize,
    /// Top speed of each cycle (km/h).
    pub top_speed_kmh: f64,
    /// Ramp 0 → top (s).
    pub accelerate_s: f64,
    /// At top speed (s).
    pub cruise_s: f64,
    /// Ramp top → 0 (s).
    pub brake_s: f64,
    /// Standing (s).
    pub stop_s: f64,
    /// Road classes in order of distance, each over an equal share of the drive.
    pub classes: Vec<RoadClass>,
    /// Length over which the roughness blends from one class to the next (m).
    pub transition_m: f64,
    /// Seed of the drive's road.
    pub seed: u64,
    /// Estimator of both adaptive laws.
    pub estimator: FrequencyEstimator,
    /// Estimator rate (Hz), dividing the loop rate.
    pub sampling_rate_hz: f64,
    /// Estimator window (s).
    pub sampling_range_s: f64,
    /// Saturation band (Hz).
    pub band_hz: (f64, f64),
    /// Below this RMS deflection (m) over the window the nominal frequency is used.
    pub min_rms_deflection_m: f64,
    /// What the estimator computes before its window is full (default: a zero-filled window,
    /// as in the building studies; docs/theory.md §7).
    #[serde(default = "crate::config::default_warm_up")]
    pub warm_up: rild_control::WarmUp,
}

impl AdaptiveDriveSettings {
    /// The adaptive CFB configuration around `nominal_hz`, with the deflection threshold scaled
    /// by `deflection_per_coordinate` (1 for CFB on the deflection; `|φ_s − φ_u|` for a modal
    /// coordinate, whose unit is kg^½·m).
    pub fn controller(
        &self,
        eta: f64,
        k: f64,
        nominal_hz: f64,
        deflection_per_coordinate: f64,
    ) -> AdaptiveCfbConfig {
        AdaptiveCfbConfig {
            loss_factor: eta,
            stiffness_n_per_m: k,
            estimator: self.estimator,
            nominal_frequency_hz: nominal_hz.clamp(self.band_hz.0, self.band_hz.1),
            sampling_rate_hz: self.sampling_rate_hz,
            sampling_range_s: self.sampling_range_s,
            min_frequency_hz: self.band_hz.0,
            max_frequency_hz: self.band_hz.1,
            min_rms_displacement_m: self.min_rms_deflection_m / deflection_per_coordinate.abs(),
            clip_to_dissipative: false,
            warm_up: self.warm_up,
        }
    }
}

/// Most bisection steps `criterion.iterations` takes: halving a bracket of at most f64::MAX
/// reaches adjacent floats within some 2100 steps (2¹⁰²⁴ down to 2⁻¹⁰⁷⁴); more would only
/// repeat the same simulation.
pub const MAX_BISECTION_STEPS: usize = 2100;

fn count_at_least(name: &str, value: usize, min: usize) -> Result<(), StudyError> {
    if value >= min {
        Ok(())
    } else {
        Err(StudyError::parameter(name, value as f64, format!("must be at least {min}")))
    }
}

impl SuspensionScenario {
    /// Reads and validates a scenario file.
    pub fn load(path: &Path) -> Result<Self, StudyError> {
        let s: Self = rild_study_kit::read_scenario(path)?;
        s.validate()?;
        Ok(s)
    }
}

impl Scenario for SuspensionScenario {
    /// Checks the settings that the parts below do not check themselves (they validate their own
    /// configurations when built, naming the field).
    fn validate(&self) -> Result<(), StudyError> {
        positive("dt_s", self.dt_s)?;
        positive("loss_factor", self.loss_factor)?;
        for (name, c) in [
            ("skyhook_damping_n_s_per_m", self.skyhook_damping_n_s_per_m),
            ("groundhook_damping_n_s_per_m", self.groundhook_damping_n_s_per_m),
        ] {
            if !(c.is_finite() && c >= 0.0) {
                return Err(StudyError::parameter(name, c, "must be finite and ≥ 0"));
            }
        }
        positive("white_noise.duration_s", self.white_noise.duration_s)?;
        positive("white_noise.rms_m", self.white_noise.rms_m)?;
        if self.speeds_kmh.is_empty() {
            return Err(StudyError::parameter("speeds_kmh", 0.0, "must list at least one speed"));
        }
        for (i, v) in self.speeds_kmh.iter().enumerate() {
            positive(&format!("speeds_kmh[{i}]"), *v)?;
        }
        let samples = (self.white_noise.duration_s / self.dt_s).round() as usize;
        let seg = self.transmissibility.segment_samples;
        if seg < 16 || seg > samples {
            return Err(StudyError::parameter(
                "transmissibility.segment_samples",
                seg as f64,
                format!("must lie in [16, {samples}] (the white-noise record's samples)"),
            ));
        }
        let (lo, hi) = self.transmissibility.band_hz;
        if !(lo > 0.0 && hi > lo && hi < 0.5 / self.dt_s) {
            return Err(StudyError::parameter(
                "transmissibility.band_hz.1",
                hi,
                "need 0 < band_hz.0 < band_hz.1 < 1/(2 dt_s)",
            ));
        }
        positive("criterion.max_damping_n_s_per_m", self.criterion.max_damping_n_s_per_m)?;
        count_at_least("criterion.iterations", self.criterion.iterations, 1)?;
        if self.criterion.iterations > MAX_BISECTION_STEPS {
            return Err(StudyError::parameter(
                "criterion.iterations",
                self.criterion.iterations as f64,
                format!("must be at most {MAX_BISECTION_STEPS} (no f64 bracket shrinks further)"),
            ));
        }
        positive("robustness.speed_kmh", self.robustness.speed_kmh)?;
        if self.robustness.sprung_mass_factors.is_empty() {
            return Err(StudyError::parameter("robustness.sprung_mass_factors", 0.0, "must not be empty"));
        }
        for (i, f) in self.robustness.sprung_mass_factors.iter().enumerate() {
            positive(&format!("robustness.sprung_mass_factors[{i}]"), *f)?;
        }
        let a = &self.adaptive;
        count_at_least("adaptive.cycles", a.cycles, 1)?;
        positive("adaptive.top_speed_kmh", a.top_speed_kmh)?;
        positive("adaptive.accelerate_s", a.accelerate_s)?;
        positive("adaptive.brake_s", a.brake_s)?;
        for (name, v) in [("adaptive.cruise_s", a.cruise_s), ("adaptive.stop_s", a.stop_s)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(StudyError::parameter(name, v, "must be finite and ≥ 0"));
            }
        }
        if a.classes.is_empty() {
            return Err(StudyError::parameter("adaptive.classes", 0.0, "must list at least one class"));
        }
        positive("adaptive.transition_m", a.transition_m)?;
        positive("hysteresis_window_s", self.hysteresis_window_s)?;
        count_at_least("csv_decimation", self.csv_decimation, 1)?;
        self.validate_every_part()
    }
}

impl SuspensionScenario {
    /// Builds once the parts that only some runs build (the hybrid law, the semi-active
    /// damper and its tracking law, the Kalman accelerometer, the adaptive laws of the
    /// stop-and-go drive), so that a bad value there is refused by name before any work.
    fn validate_every_part(&self) -> Result<(), StudyError> {
        let dt = self.dt_s;
        let control = |component: &'static str| {
            move |source| StudyError::Control { component: component.into(), source }
        };
        let device = |component: &'static str| move |source| StudyError::Device { component, source };
        self.hybrid.build::<f64>(dt).map_err(control("hybrid"))?;
        self.semi_active.damper.build(dt).map_err(device("semi_active.damper"))?;
        self.semi_active.tracking.build::<f64>(dt).map_err(control("semi_active.tracking"))?;
        self.kalman.accelerometer.build().map_err(device("kalman.accelerometer"))?;
        let a = &self.adaptive;
        let (lo, hi) = a.band_hz;
        // Checked before `controller`, whose clamp to the band needs lo ≤ hi.
        if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo) {
            return Err(StudyError::parameter(
                "adaptive.band_hz.1",
                hi,
                format!("need 0 < band_hz.0 = {lo} < band_hz.1, both finite"),
            ));
        }
        // The stiffness and nominal frequency come from the vehicle; any valid ones check the rest.
        a.controller(self.loss_factor, 1.0, lo, 1.0)
            .build::<f64, { super::laws::WINDOW_CAPACITY }>(dt)
            .map_err(control("adaptive"))?;
        Ok(())
    }
}
