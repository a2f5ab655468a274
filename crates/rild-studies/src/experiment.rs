//! What the shared runner ([`crate::runner`]) needs from an experiment: the settings every
//! structural study has (step, loss factor, records, controllers), and how one controller's case
//! is built, run and read back. Two experiments implement it: the actuator RTHS of the building
//! studies ([`crate::actuator::ActuatorRthsConfig`]) and the shake-table tests, with or without
//! a numerical substructure ([`crate::shake_table::ShakeTableRthsConfig`]). Both compare a structure with
//! a device across one link against ideal noncausal RILD across the same link, so the
//! reference, the metrics, the summary and the figures are the runner's, written once.

use rild_rths::fixed_step::{FixedStepLoop, Outcome, Pacing};
use rild_rths::interlock::Trip;
use rild_rths::latency::LatencyReport;
use rild_structures::Structure;
use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::StudyError;
use crate::config::{CompensatorChoice, ControllerSpec, RecordChoice};
use crate::runner::Observer;
use crate::signals::Signals;
use crate::summary::Calibration;

/// The structure of an experiment and the indices a run needs, resolved once.
#[derive(Clone, Debug)]
pub struct Prepared {
    /// The whole structure (numerical and physical parts), as the reference sees it.
    pub structure: Structure,
    /// Index of the isolation link, where the device acts.
    pub link: usize,
    /// Index of the floor just above the isolation story.
    pub floor: usize,
    /// Index of the roof DOF.
    pub roof: usize,
    /// Stiffness of the isolation story (N/m), the `k` of `ηk`.
    pub stiffness_n_per_m: f64,
}

impl Prepared {
    /// Loads `structure` (fixture name or path) and resolves the isolation story and roof
    /// labels; errors name the scenario field.
    pub fn load(structure: &str, isolation_story: &str, roof_floor: &str) -> Result<Self, StudyError> {
        let loaded = Structure::load(structure)
            .map_err(|source| StudyError::Structure { context: format!("structure {structure}"), source })?;
        let lookup = |field: &'static str, label: &str| {
            let label = label.to_owned();
            move |source| StudyError::Structure { context: format!("{field} {label:?}"), source }
        };
        let link = loaded.link_index(isolation_story).map_err(lookup("isolation_story", isolation_story))?;
        let roof = loaded.dof_index(roof_floor).map_err(lookup("roof_floor", roof_floor))?;
        let l = &loaded.links()[link];
        let (floor, stiffness_n_per_m) = (l.upper, l.stiffness_n_per_m);
        Ok(Self { structure: loaded, link, floor, roof, stiffness_n_per_m })
    }
}

/// What one controller's case produced.
#[derive(Debug)]
pub struct CaseOutcome {
    /// Its signals at the loop rate.
    pub signals: Signals,
    /// The interlock that tripped or the stop request that ended the run early, if any.
    pub stopped: Option<Trip>,
    /// Step-latency statistics of a paced run.
    pub latency: Option<LatencyReport>,
    /// A device parameter the case found before its run.
    pub calibrated: Option<Calibration>,
}

/// A structural experiment the runner can drive. Units are in the names.
pub trait Experiment: Clone + Serialize + DeserializeOwned + Sync {
    /// Loop step (s).
    fn dt_s(&self) -> f64;

    /// The injected faults, each with its label and the loop steps it acts on (none by
    /// default).
    fn fault_windows(&self) -> Result<Vec<(String, rild_rths::fault::StepWindow)>, StudyError> {
        Ok(Vec::new())
    }
    /// Loss factor `η` of the ideal RILD reference and of the CFB controllers.
    fn loss_factor(&self) -> f64;
    /// Records run in turn.
    fn records(&self) -> &[RecordChoice];
    /// Controllers compared with the reference.
    fn controllers(&self) -> &[ControllerSpec];
    /// The fixed CFB's tuning frequency (Hz), drawn in the frequency figure.
    fn cfb_frequency_hz(&self) -> f64;
    /// Nominal frequency of the adaptive controllers (Hz).
    fn nominal_frequency_hz(&self) -> f64;
    /// Every how many loop samples a row goes into the CSV and the figures.
    fn csv_decimation(&self) -> usize;

    /// Replaces the records (`--record`).
    fn set_records(&mut self, records: Vec<RecordChoice>);
    /// Replaces the controllers (`--controller`).
    fn set_controllers(&mut self, controllers: Vec<ControllerSpec>);
    /// Sets `η` (`--eta`).
    fn set_loss_factor(&mut self, loss_factor: f64);
    /// Sets the loop step (`--dt`).
    fn set_dt_s(&mut self, dt_s: f64);
    /// Sets the compensator of the transfer system (`--compensator`).
    fn set_compensator(&mut self, compensator: CompensatorChoice);

    /// Checks every value a run depends on, before anything is built or written.
    fn validate(&self) -> Result<(), StudyError>;
    /// Loads the structure and resolves the labels.
    fn prepare(&self) -> Result<Prepared, StudyError>;

    /// The settings the study runs in turn, each with the name of its output subfolder (empty:
    /// the records' folders sit directly in the output folder). One by default; the shake-table
    /// specimen study runs one per loss factor.
    fn variants(&self) -> Vec<(String, Self)> {
        vec![(String::new(), self.clone())]
    }

    /// The ground motion the experiment and its reference see, from the scaled record at the
    /// loop step (a shake table's pre-filter goes here).
    fn ground_motion(&self, scaled: Vec<f64>) -> Result<Vec<f64>, StudyError> {
        Ok(scaled)
    }

    /// Runs one controller over `ground`.
    fn run_case(
        &self,
        p: &Prepared,
        controller: &ControllerSpec,
        ground: &[f64],
        paced: Option<Pacing>,
        observer: &dyn Observer,
    ) -> Result<CaseOutcome, StudyError>;

    /// An adaptive controller fed the reference response offline (drift and its velocity): its
    /// frequency estimate (rad/s) at every sample.
    fn offline_estimate(
        &self,
        p: &Prepared,
        controller: &ControllerSpec,
        drift_m: &[f64],
        velocity_m_per_s: &[f64],
    ) -> Result<Vec<f64>, StudyError>;

    /// The figures of this kind of experiment beyond the shared set (e.g. the table's tracking,
    /// the MR damper's force-error spectrum).
    fn figures(&self, _figures: &crate::figures::FigureSet<'_>) -> Result<(), StudyError> {
        Ok(())
    }

    /// The settings block of `summary.json`.
    fn settings_json(&self, p: &Prepared) -> serde_json::Value;

    /// What the record header says of the transfer system and devices, after the structure
    /// and `η` (e.g. `", compensator …"`).
    fn header_details(&self, p: &Prepared) -> Result<String, StudyError>;
}

/// Runs a built loop over `ground`, paced or as fast as possible with progress, and returns its
/// early stop, if any, and the latency statistics of a paced run.
pub fn drive<L: FixedStepLoop>(
    sim: &mut L,
    ground: &[f64],
    paced: Option<Pacing>,
    observer: &dyn Observer,
) -> (Option<Trip>, Option<LatencyReport>) {
    let (outcome, latency) = if let Some(pacing) = paced {
        let mut latencies = vec![0_u64; ground.len()];
        let (outcome, report) = sim.run_paced(ground, &mut latencies, pacing);
        (outcome, Some(report))
    } else {
        (sim.run(ground, |k| observer.case_progress(k)), None)
    };
    let stopped = match outcome {
        Outcome::Completed => None,
        Outcome::Stopped(trip) => Some(trip),
    };
    (stopped, latency)
}
