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
use rild_study_kit::{Observer, RecordChoice, Scenario};

use crate::StudyError;
use crate::case::{CaseOutcome, Prepared};
use crate::config::{CompensatorChoice, ControllerSpec};
use crate::figures::FigureSet;

/// The settings every experiment shares, read from its scenario.
#[derive(Clone, Copy, Debug)]
pub struct Shared<'a> {
    /// Loop step (s).
    pub dt_s: f64,
    /// Loss factor `η` of the ideal RILD reference and of the CFB controllers.
    pub loss_factor: f64,
    /// Records run in turn.
    pub records: &'a [RecordChoice],
    /// Controllers compared with the reference.
    pub controllers: &'a [ControllerSpec],
    /// The fixed CFB's tuning frequency (Hz), drawn in the frequency figure.
    pub cfb_frequency_hz: f64,
    /// Nominal frequency of the adaptive controllers (Hz).
    pub nominal_frequency_hz: f64,
    /// Every how many loop samples a row goes into the CSV and the figures.
    pub csv_decimation: usize,
}

/// The shared settings the command line's shorthand flags edit (`--record`, `--controller`,
/// `--dt`), borrowed mutably from the scenario.
#[derive(Debug)]
pub struct SharedMut<'a> {
    /// Loop step (s).
    pub dt_s: &'a mut f64,
    /// Records.
    pub records: &'a mut Vec<RecordChoice>,
    /// Controllers.
    pub controllers: &'a mut Vec<ControllerSpec>,
}

/// A structural experiment the runner can drive. Units are in the names.
pub trait Experiment: Scenario {
    /// The shared settings.
    fn shared(&self) -> Shared<'_>;
    /// The shared settings the shorthand flags edit.
    fn shared_mut(&mut self) -> SharedMut<'_>;
    /// Sets `η` (`--eta`).
    fn set_loss_factor(&mut self, loss_factor: f64);
    /// Sets the transfer system's compensator (`--compensator`); refused where there is none.
    fn set_compensator(&mut self, compensator: CompensatorChoice) -> Result<(), StudyError>;

    /// The injected faults, each with its label and the loop steps it acts on (none by
    /// default).
    fn fault_windows(&self) -> Result<Vec<(String, rild_rths::fault::StepWindow)>, StudyError> {
        Ok(Vec::new())
    }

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
    fn figures(&self, _figures: &FigureSet<'_>) -> Result<(), StudyError> {
        Ok(())
    }

    /// The settings block of `summary.json`.
    fn settings_json(&self, p: &Prepared) -> serde_json::Value;

    /// Damping ratio of the floor response spectra (fraction of critical).
    fn spectrum_damping_ratio(&self) -> f64 {
        0.05
    }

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
