//! The shake-table experiment of the shake-table studies (docs/studies.md §3–4): a physical
//! specimen (the stories from the isolation story up, with the small voltage-driven MR damper
//! across the isolation story) rides on a simulated servo-hydraulic table. When the isolation
//! story is the first story the table reproduces the (pre-filtered) record; otherwise the
//! stories below are a numerical substructure integrated under the record and the specimen's
//! measured base shear, and the table is asked for the absolute acceleration of its top floor
//! (dynamic substructuring). The table controller double-integrates its target and compensates
//! the table's own dynamics (inverse model plus displacement feedback), and the reference is
//! ideal noncausal RILD across the isolation story of the whole structure, under the same
//! filtered record.

use rild_control::{CommandUnit, MrVoltageInverseConfig};
use rild_devices::{DoubleIntegratorTrackerConfig, ShakeTableConfig, SmallMrDamperConfig};
use rild_dsp::{Butterworth, Process as _};
use rild_rths::channel::Channel;
use rild_rths::components::{AnyDevice, AnyElement, AnyTrackingLaw};
use rild_rths::controlled::ControlledStructure;
use rild_rths::element::{ControlledDevice, LinearElement, LinkElement as _, PassiveDevice};
use rild_rths::fixed_step::{FixedStepLoop, Pacing};
use rild_rths::interlock::{Limits, Trip};
use rild_rths::recorder::Recorder;
use rild_rths::shake_table::{ShakeTableLoop, TableLimits, TableTarget};
use rild_structures::{ElementKind, ModelConfig, Scheme, Structure, StructureFile};
use serde::{Deserialize, Serialize};

use crate::StudyError;
use crate::case::{CaseOutcome, Prepared};
use crate::config::{AdaptiveSettings, CompensatorChoice, ControllerSettings, ControllerSpec};
use crate::experiment::{Experiment, Shared, SharedMut, drive};
use crate::figures::FigureSet;
use crate::positive;
use crate::signals::{Signal, Signals};
use crate::summary::Calibration;
use rild_study_kit::Observer;
use rild_study_kit::{RecordChoice, Scenario};

mod build;
mod engineering;
mod table;

use build::settings;
pub use build::{TableLoop, build_loop, signals_of};
use table::table;
pub use table::{AnyTable, table_tracking_figure};

/// The causal high-pass the records pass through before they drive the table (its stroke).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Prefilter {
    /// Butterworth order (1–8).
    pub order: usize,
    /// Cut-off frequency (Hz).
    pub cutoff_hz: f64,
}

/// The table the specimen rides on.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[allow(
    clippy::large_enum_variant,
    reason = "a scenario setting read once per run; boxing would only complicate the RON"
)]
pub enum TableChoice {
    /// A table that reproduces its target exactly (to separate the table's effect).
    Perfect,
    /// The servo-hydraulic table of rild-devices under its controller: double integration of
    /// the target, then the compensator on the displacement (inverse table model plus feedback).
    Servo {
        /// The table plant.
        plant: ShakeTableConfig,
        /// The drift-free double integrator turning the target acceleration into displacement.
        tracker: DoubleIntegratorTrackerConfig,
        /// The compensation of the table's dynamics and delay.
        compensator: CompensatorChoice,
    },
}

/// The interlocks of a shake-table test on the structures (magnitudes).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StructureLimits {
    /// Drift across any specimen element, its stroke (m).
    pub specimen_stroke_m: f64,
    /// Displacement of any DOF of either structure, beyond which the loop has diverged (m).
    pub divergence_m: f64,
}

impl StructureLimits {
    fn interlocks(self) -> Limits {
        Limits { specimen_stroke_m: self.specimen_stroke_m, divergence_m: self.divergence_m, ..Limits::OFF }
    }
}

/// The scenario file of a shake-table study. Units are in the field names.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShakeTableRthsConfig {
    /// Structure fixture name or path: the whole structure (numerical part and specimen).
    pub structure: String,
    /// Label of the isolation story: the damper's story, the specimen's first story.
    pub isolation_story: String,
    /// Label of the roof DOF.
    pub roof_floor: String,
    /// Loop step (s).
    pub dt_s: f64,
    /// Integration scheme of specimen and substructure: `"zoh"`, `"cr"`, `"rk4"` or
    /// `"newmark"`.
    pub integrator: Scheme,
    /// Loss factors `η` run in turn (each in its own output folder `eta-<η>`).
    pub loss_factors: Vec<f64>,
    /// Records run in turn.
    pub records: Vec<RecordChoice>,
    /// Controllers compared with the noncausal reference.
    pub controllers: Vec<ControllerSpec>,
    /// Fixed CFB tuning frequency (Hz).
    pub cfb_frequency_hz: f64,
    /// Nominal frequency of the adaptive controllers (Hz).
    pub nominal_frequency_hz: f64,
    /// Adaptive estimator settings.
    pub adaptive: AdaptiveSettings,
    /// Pre-filter of the records (`None`: the record as it is).
    pub prefilter: Option<Prefilter>,
    /// Voltage of passive-on (V).
    pub passive_on_voltage_v: f64,
    /// The small voltage-driven MR damper.
    pub damper: SmallMrDamperConfig,
    /// Its feed-forward force-tracking law (inverse of the force–voltage curve).
    pub tracking: MrVoltageInverseConfig,
    /// The table and its controller.
    pub table: TableChoice,
    /// Table stroke, velocity and acceleration limits.
    pub table_limits: TableLimits,
    /// Interlocks on the structures.
    pub limits: StructureLimits,
    /// Every how many loop samples a row goes into `timeseries.csv` and the figures.
    pub csv_decimation: usize,
    /// Damping ratio of the floor response spectra in `summary.json` (fraction of critical;
    /// default 0.05).
    #[serde(default = "crate::engineering::five_percent")]
    pub spectrum_damping_ratio: f64,
}

/// Longest loop step accepted (s).
const MAX_DT_S: f64 = 0.005;
/// Most bisection steps of the viscous calibration (each halves the bracket of `log c`).
const CALIBRATION_STEPS: usize = 40;
/// The calibration stops when the peak drift is within this fraction of its target (0.01 %,
/// far below the differences between the controllers it is compared with).
const CALIBRATION_TOLERANCE: f64 = 1e-4;

impl ShakeTableRthsConfig {
    fn run_once(
        &self,
        p: &Prepared,
        spec: &ControllerSpec,
        viscous_n_s_per_m: Option<f64>,
        ground: &[f64],
        paced: Option<Pacing>,
        observer: &dyn Observer,
    ) -> Result<(Signals, Option<Trip>, Option<rild_rths::latency::LatencyReport>), StudyError> {
        let (sim, stopped, latency) = self.run_loop(p, spec, viscous_n_s_per_m, ground, paced, observer)?;
        Ok((signals_of(sim.recorder(), p), stopped, latency))
    }

    /// Builds and drives the loop of one controller over `ground`; the loop keeps its record.
    fn run_loop(
        &self,
        p: &Prepared,
        spec: &ControllerSpec,
        viscous_n_s_per_m: Option<f64>,
        ground: &[f64],
        paced: Option<Pacing>,
        observer: &dyn Observer,
    ) -> Result<(TableLoop, Option<Trip>, Option<rild_rths::latency::LatencyReport>), StudyError> {
        let mut sim = build_loop(self, p, spec, viscous_n_s_per_m, ground.len())?;
        let (stopped, latency) = drive(&mut sim, ground, paced, observer);
        Ok((sim, stopped, latency))
    }

    /// The viscous coefficient whose peak drift is `target_m`, by bisection on `log c` over
    /// runs of the same loop (the peak drift falls monotonically with `c` in the range the
    /// bracket spans); errors when the bracket does not contain the target.
    fn calibrate_viscous(
        &self,
        p: &Prepared,
        spec: &ControllerSpec,
        ground: &[f64],
        target_m: f64,
    ) -> Result<f64, StudyError> {
        let quiet = rild_study_kit::Quiet;
        let peak = |c: f64| -> Result<f64, StudyError> {
            let (s, stopped, _) = self.run_once(p, spec, Some(c), ground, None, &quiet)?;
            if let Some(trip) = stopped {
                return Err(StudyError::Scenario {
                    path: format!("controllers.{}", spec.name()).into(),
                    message: format!("calibration run with c = {c:.1} N·s/m stopped: {trip}"),
                });
            }
            Ok(rild_dsp::peak(s.get(Signal::Drift(p.link))).unwrap_or(0.0))
        };
        // From a hundredth to ten times the critical coefficient of the isolation mode (far
        // beyond, the damper locks the isolation and the table carries the specimen's inertia).
        let critical = 2.0 * (p.stiffness_n_per_m * p.structure.mass()[(p.floor, p.floor)]).sqrt();
        let (mut lo, mut hi) = ((critical * 1e-2).ln(), (critical * 1e1).ln());
        let (p_lo, p_hi) = (peak(lo.exp())?, peak(hi.exp())?);
        if !(p_hi <= target_m && target_m <= p_lo) {
            return Err(StudyError::parameter(
                format!("controllers.{}: peak drift to match", spec.name()),
                target_m,
                "no viscous coefficient between 0.01 and 10 times critical gives it",
            ));
        }
        for _ in 0..CALIBRATION_STEPS {
            let mid = 0.5 * (lo + hi);
            let drift = peak(mid.exp())?;
            if (drift - target_m).abs() <= CALIBRATION_TOLERANCE * target_m {
                return Ok(mid.exp());
            }
            if drift > target_m {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Ok((0.5 * (lo + hi)).exp())
    }
}

impl Scenario for ShakeTableRthsConfig {
    fn validate(&self) -> Result<(), StudyError> {
        crate::loop_step(
            self.dt_s,
            MAX_DT_S,
            "the table's valve and the damper's 3 ms lag need 200 Hz or faster",
        )?;
        if self.loss_factors.is_empty() {
            return Err(StudyError::parameter("loss_factors", 0.0, "at least one loss factor is needed"));
        }
        for (i, eta) in self.loss_factors.iter().enumerate() {
            positive(&format!("loss_factors[{i}]"), *eta)?;
        }
        positive("cfb_frequency_hz", self.cfb_frequency_hz)?;
        positive("nominal_frequency_hz", self.nominal_frequency_hz)?;
        if !(self.passive_on_voltage_v.is_finite()
            && self.passive_on_voltage_v > 0.0
            && self.passive_on_voltage_v <= self.damper.max_voltage_v)
        {
            return Err(StudyError::parameter(
                "passive_on_voltage_v",
                self.passive_on_voltage_v,
                "must be positive and at most damper.max_voltage_v",
            ));
        }
        if let Some(f) = self.prefilter {
            positive("prefilter.cutoff_hz", f.cutoff_hz)?;
            if !(1..=8).contains(&f.order) {
                return Err(StudyError::parameter("prefilter.order", f.order as f64, "must be 1 to 8"));
            }
        }
        crate::actuator::validate_records(&self.records)?;
        ControllerSpec::validate_warm_up_variants(&self.controllers)?;
        ControllerSpec::validate_names(&self.controllers)?;
        for c in &self.controllers {
            match c {
                ControllerSpec::CfbAt { name, frequency_hz } => {
                    positive(&format!("controllers.cfb_at({name}).frequency_hz"), *frequency_hz)?;
                }
                ControllerSpec::SemiActiveBound { name, .. } => {
                    return Err(StudyError::Scenario {
                        path: format!("controllers.semi_active_bound({name})").into(),
                        message: "the semi-active bound models the 200 kN damper of the actuator studies; \
                                  it is not available on the shake table"
                            .to_owned(),
                    });
                }
                ControllerSpec::ViscousEquivalent { name, .. } => {
                    return Err(StudyError::Scenario {
                        path: format!("controllers.viscous_equivalent({name})").into(),
                        message: "the shake-table experiments compare a matched viscous damper \
                                  (viscous_matched); viscous_equivalent belongs to the building studies' \
                                  numerical transfer"
                            .to_owned(),
                    });
                }
                ControllerSpec::ViscousMatched { name, peak_drift_of } => {
                    let earlier =
                        self.controllers.iter().take_while(|o| *o != c).any(|o| o.name() == peak_drift_of);
                    if !earlier {
                        return Err(StudyError::Scenario {
                            path: format!("controllers.viscous_matched({name}).peak_drift_of").into(),
                            message: format!(
                                "`{peak_drift_of}` must be one of the controllers listed before it"
                            ),
                        });
                    }
                }
                _ => {}
            }
        }
        if self.csv_decimation == 0 {
            return Err(StudyError::parameter("csv_decimation", 0.0, "must be at least 1"));
        }
        crate::engineering::check_spectrum_damping_ratio(self.spectrum_damping_ratio)?;
        let limits = |field: &str, value: f64| {
            StudyError::parameter(field.to_owned(), value, "must be positive (inf turns the limit off)")
        };
        self.limits
            .interlocks()
            .validate()
            .map_err(|(field, value)| limits(&format!("limits.{field}"), value))?;
        let t = &self.table_limits;
        for (field, value) in [
            ("table_limits.stroke_m", t.stroke_m),
            ("table_limits.velocity_m_per_s", t.velocity_m_per_s),
            ("table_limits.acceleration_m_per_s2", t.acceleration_m_per_s2),
        ] {
            if !(value > 0.0) {
                return Err(limits(field, value));
            }
        }
        let command = self
            .tracking
            .build::<f64>(self.dt_s)
            .map_err(|source| StudyError::Control { component: "tracking".into(), source })?;
        if rild_control::TrackingLaw::<f64>::command_unit(&command) != CommandUnit::Volts {
            return Err(StudyError::parameter("tracking", f64::NAN, "must command volts"));
        }
        self.validate_every_part()
    }
}

impl ShakeTableRthsConfig {
    /// Builds once the parts a run may leave out (the adaptive settings when no adaptive
    /// controller runs, the damper when only a matched viscous damper does, the table), so
    /// that a bad value there is refused by name now rather than in a later run, or never.
    fn validate_every_part(&self) -> Result<(), StudyError> {
        // The stiffness comes from the structure, not the scenario; any positive one checks
        // the rest. Every loss factor is a variant's.
        for &loss_factor in &self.loss_factors {
            let settings = ControllerSettings { loss_factor, ..build::settings(self) };
            settings.build(&ControllerSpec::AdaptiveVd, 1.0).map_err(|e| match e {
                StudyError::Control { source, .. } => {
                    StudyError::Control { component: "adaptive".into(), source }
                }
                other => other,
            })?;
        }
        self.damper.build(self.dt_s).map_err(|source| StudyError::Device { component: "damper", source })?;
        table(self).map(|_| ())
    }
}

impl Experiment for ShakeTableRthsConfig {
    /// The first loss factor's: a variant has one.
    fn shared(&self) -> Shared<'_> {
        Shared {
            dt_s: self.dt_s,
            loss_factor: self.loss_factors.first().copied().unwrap_or(f64::NAN),
            records: &self.records,
            controllers: &self.controllers,
            cfb_frequency_hz: self.cfb_frequency_hz,
            nominal_frequency_hz: self.nominal_frequency_hz,
            csv_decimation: self.csv_decimation,
        }
    }

    fn shared_mut(&mut self) -> SharedMut<'_> {
        SharedMut { dt_s: &mut self.dt_s, records: &mut self.records, controllers: &mut self.controllers }
    }

    fn set_loss_factor(&mut self, loss_factor: f64) {
        self.loss_factors = vec![loss_factor];
    }

    fn set_compensator(&mut self, compensator: CompensatorChoice) -> Result<(), StudyError> {
        match &mut self.table {
            TableChoice::Servo { compensator: c, .. } => {
                *c = compensator;
                Ok(())
            }
            TableChoice::Perfect => Err(StudyError::Scenario {
                path: "--compensator".into(),
                message: "the scenario's table is `perfect`, which has no compensator".into(),
            }),
        }
    }

    fn prepare(&self) -> Result<Prepared, StudyError> {
        let p = Prepared::load(&self.structure, &self.isolation_story, &self.roof_floor)?;
        if p.link > 0 && p.structure.links()[p.link].lower != Some(p.link - 1) {
            return Err(StudyError::Scenario {
                path: "isolation_story".into(),
                message: format!(
                    "story {:?} must join floor {} and the floor above it (a shear building)",
                    self.isolation_story,
                    p.link - 1
                ),
            });
        }
        Ok(p)
    }

    fn variants(&self) -> Vec<(String, Self)> {
        if self.loss_factors.len() == 1 {
            return vec![(String::new(), self.clone())];
        }
        self.loss_factors
            .iter()
            .map(|eta| (format!("eta-{eta}"), Self { loss_factors: vec![*eta], ..self.clone() }))
            .collect()
    }

    fn ground_motion(&self, scaled: Vec<f64>) -> Result<Vec<f64>, StudyError> {
        let Some(f) = self.prefilter else { return Ok(scaled) };
        let design = Butterworth::<f64>::highpass(f.order, f.cutoff_hz, self.dt_s)
            .map_err(|e| StudyError::parameter("prefilter.cutoff_hz", f.cutoff_hz, e.to_string()))?;
        let mut filter = design
            .cascade::<4>()
            .map_err(|e| StudyError::parameter("prefilter.order", f.order as f64, e.to_string()))?;
        Ok(scaled.into_iter().map(|a| filter.process(a)).collect())
    }

    fn run_case(
        &self,
        p: &Prepared,
        controller: &ControllerSpec,
        ground: &[f64],
        paced: Option<Pacing>,
        observer: &dyn Observer,
    ) -> Result<CaseOutcome, StudyError> {
        let mut calibrated = None;
        let mut viscous = None;
        if let ControllerSpec::ViscousMatched { peak_drift_of, .. } = controller {
            let other = ControllerSpec::parse(peak_drift_of, &self.controllers)?;
            let (s, _, _) = self.run_once(p, &other, None, ground, None, &rild_study_kit::Quiet)?;
            let target = rild_dsp::peak(s.get(Signal::Drift(p.link))).unwrap_or(0.0);
            let c = self.calibrate_viscous(p, controller, ground, target)?;
            calibrated = Some(Calibration {
                parameter: "viscous_coefficient_n_s_per_m".into(),
                value: c,
                matched: format!("peak drift of {peak_drift_of}, {target:.4} m"),
            });
            viscous = Some(c);
        }
        let (sim, stopped, latency) = self.run_loop(p, controller, viscous, ground, paced, observer)?;
        let mut signals = signals_of(sim.recorder(), p);
        // The loop folds a linear element into its integrator: its force follows the state.
        let folded = sim.specimen().elements().first().is_some_and(|e| e.linear().is_some());
        let device =
            if folded { engineering::DeviceForce::Continuous } else { engineering::DeviceForce::Held };
        signals.engineering = Some(engineering::of_table_run(
            sim.recorder(),
            p,
            device,
            self.dt_s,
            self.spectrum_damping_ratio,
            self.csv_decimation,
        )?);
        Ok(CaseOutcome { signals, stopped, latency, calibrated })
    }

    fn offline_estimate(
        &self,
        p: &Prepared,
        controller: &ControllerSpec,
        drift_m: &[f64],
        velocity_m_per_s: &[f64],
    ) -> Result<Vec<f64>, StudyError> {
        settings(self).offline_estimate(controller, p.stiffness_n_per_m, drift_m, velocity_m_per_s)
    }

    fn figures(&self, figures: &FigureSet<'_>) -> Result<(), StudyError> {
        table_tracking_figure(figures)
    }

    fn settings_json(&self, p: &Prepared) -> serde_json::Value {
        serde_json::json!({
            "structure": p.structure.name(),
            "structure_description": p.structure.description(),
            "isolation_story": self.isolation_story,
            "isolation_stiffness_n_per_m": p.stiffness_n_per_m,
            "dynamic_substructuring": p.link > 0,
            "integrator": self.integrator,
            "loss_factor": self.shared().loss_factor,
            "cfb_frequency_hz": self.cfb_frequency_hz,
            "nominal_frequency_hz": self.nominal_frequency_hz,
            "adaptive": self.adaptive,
            "prefilter": self.prefilter,
            "passive_on_voltage_v": self.passive_on_voltage_v,
            "damper": self.damper,
            "tracking": { "law": "feed-forward inverse of the force-voltage curve", "settings": self.tracking },
            "table": self.table,
            "table_limits": self.table_limits,
            "limits": self.limits,
            "reference": "noncausal frequency-domain solution with ideal RILD across the isolation story, same filtered record",
        })
    }

    fn spectrum_damping_ratio(&self) -> f64 {
        self.spectrum_damping_ratio
    }

    fn header_details(&self, p: &Prepared) -> Result<String, StudyError> {
        let table = match &self.table {
            TableChoice::Perfect => "perfect table".to_owned(),
            TableChoice::Servo { compensator, .. } => format!(
                "servo-hydraulic table, controller double integrator + {}",
                rild_rths::compensator::Compensator::describe(&compensator.build(self.dt_s)?)
            ),
        };
        let substructure = if p.link > 0 {
            format!(", floors below story {} numerical (dynamic substructuring)", self.isolation_story)
        } else {
            String::new()
        };
        let prefilter = self.prefilter.map_or(String::new(), |f| {
            format!(", record high-passed ({}-pole Butterworth, {} Hz)", f.order, f.cutoff_hz)
        });
        Ok(format!("{substructure}, η = {}, {table}{prefilter}", self.shared().loss_factor))
    }
}
