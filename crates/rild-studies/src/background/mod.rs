//! The background studies of the source's chapters 4, 5 and 10 (docs/studies.md §6–§7): an
//! SDOF with damping elements, solved in the frequency domain (linear elements, the noncausal
//! reference) or stepped in time through rild-rths' numerical loop (causal and nonlinear
//! elements). Each study is a scenario file plus a module here; this module holds what they
//! share: the staged run, the SDOF, the time-domain run with any element.

pub mod causal_models;
pub mod damping_types;
pub mod elements;
pub mod inerter;
pub mod nonlinear_isolation;
pub mod passive;

use std::path::Path;

use rild_dsp::Process;
use rild_rths::channel::Channel;
use rild_rths::controlled::ControlledStructure;
use rild_rths::element::{ElementOutput, LinkElement, LinkMotion, Reports};
use rild_rths::fixed_step::{FixedStepLoop as _, Outcome as LoopOutcome};
use rild_rths::interlock::Limits;
use rild_rths::numerical::NumericalLoop;
use rild_structures::{Element, ElementKind, FrequencyDomainModel, Output, Padding, Scheme, Structure};
use rild_study_kit::outputs::{write_json, write_text};
use rild_study_kit::{Context, FolderOutcome, Scenario, scenario_to_ron};
use serde::{Serialize, Serializer};

use crate::StudyError;

/// What a study's body reports: the text a reader checks, and its typed summary (the content
/// of `summary.json`, and the findings the validation report reads).
#[derive(Clone, Debug)]
pub struct Report<T> {
    /// Printed tables and findings.
    pub text: String,
    /// The summary.
    pub summary: T,
}

/// What a background study's run produced: its typed summary and folder.
///
/// Every summary type declares its fields in alphabetical order, nested ones too: the order
/// `summary.json` has held them in since it was written through `serde_json::Value` (whose
/// maps sort their keys). Types that keep another order for their own file (a scenario's
/// settings, written to `scenario.ron` in declared order) go in through [`sorted_keys`].
pub type SdofOutcome<T> = FolderOutcome<T>;

/// Runs a background study's `body` into the staged output folder, adds `summary.json` and
/// `scenario.ron` beside its own files, commits the folder and reports the text.
///
/// # Errors
///
/// The study's error, or a failed write.
pub fn run<C: Scenario, T: Serialize>(
    config: &C,
    ctx: &Context<'_>,
    body: fn(&C, &Path) -> Result<Report<T>, StudyError>,
) -> Result<SdofOutcome<T>, StudyError> {
    ctx.in_one_folder(|out_dir| {
        let report = body(config, out_dir)?;
        write_json(&out_dir.join("summary.json"), &report.summary)?;
        write_text(&out_dir.join("scenario.ron"), &(scenario_to_ron(config)? + "\n"))?;
        Ok((report.summary, report.text))
    })
}

/// Serialises `value` with the keys of its objects in alphabetical order, at every level: for
/// a type declared in another order inside a summary (see [`SdofOutcome`]).
///
/// # Errors
///
/// `value` cannot be represented as JSON.
pub fn sorted_keys<T: Serialize, S: Serializer>(value: &T, serializer: S) -> Result<S::Ok, S::Error> {
    serde_json::to_value(value).map_err(serde::ser::Error::custom)?.serialize(serializer)
}

/// The SDOF every background study uses: mass, stiffness and natural frequency of a
/// one-DOF structure fixture.
pub struct Sdof {
    /// The structure (one DOF, one link to the ground).
    pub structure: Structure,
    /// Mass (kg).
    pub mass_kg: f64,
    /// Stiffness `k` (N/m), the `k` of `ηk`.
    pub stiffness_n_per_m: f64,
    /// `ω_n = √(k/m)` (rad/s).
    pub natural_frequency_rad_s: f64,
}

impl Sdof {
    /// Loads the fixture `name` and checks that it is an SDOF.
    ///
    /// # Errors
    ///
    /// The fixture cannot be loaded, or has more than one DOF.
    pub fn load(name: &str) -> Result<Self, StudyError> {
        let structure = Structure::load(name)
            .map_err(|source| StudyError::Structure { context: format!("structure {name:?}"), source })?;
        if structure.dof_count() != 1 {
            return Err(StudyError::parameter(
                "structure",
                structure.dof_count() as f64,
                format!("`{name}` has this many DOFs; the background studies need an SDOF"),
            ));
        }
        let mass_kg = structure.mass()[(0, 0)];
        let stiffness_n_per_m = structure.links()[0].stiffness_n_per_m;
        Ok(Self {
            natural_frequency_rad_s: (stiffness_n_per_m / mass_kg).sqrt(),
            structure,
            mass_kg,
            stiffness_n_per_m,
        })
    }

    /// Weight `m·g` (N).
    pub fn weight_n(&self) -> f64 {
        self.mass_kg * rild_structures::G0_M_PER_S2
    }
}

/// Drift, velocity, absolute acceleration and element forces of one SDOF response.
#[derive(Clone, Debug, Default)]
pub struct SdofRun {
    /// Drift `x` (m).
    pub drift_m: Vec<f64>,
    /// Absolute acceleration (m/s²).
    pub abs_accel_m_per_s2: Vec<f64>,
    /// One force history per element (N), resisting convention.
    pub forces_n: Vec<Vec<f64>>,
}

impl SdofRun {
    /// Sum of the element forces (N).
    pub fn total_force_n(&self) -> Vec<f64> {
        let n = self.drift_m.len();
        (0..n).map(|i| self.forces_n.iter().map(|f| f[i]).sum()).collect()
    }
}

/// Frequency-domain response of `sdof` with `kinds` across its link (noncausal where an
/// element is; exact continuous-time otherwise).
///
/// # Errors
///
/// An element's parameters are refused, or the solver fails.
pub fn frequency_response(
    sdof: &Sdof,
    kinds: &[ElementKind],
    ag: &[f64],
    dt_s: f64,
) -> Result<SdofRun, StudyError> {
    let analysis = |source| StudyError::Analysis { context: "frequency-domain response", source };
    let label = sdof.structure.links()[0].label.clone();
    let elements = kinds
        .iter()
        .map(|&kind| Element::new(&sdof.structure, &label, kind))
        .collect::<Result<Vec<_>, _>>()
        .map_err(analysis)?;
    let model = FrequencyDomainModel::new_direct(&sdof.structure, &elements).map_err(analysis)?;
    let mut outputs = vec![Output::Displacement(0), Output::AbsoluteAcceleration(0)];
    outputs.extend((0..elements.len()).map(Output::ElementForce));
    let mut columns = model.response(ag, dt_s, &outputs, &Padding::default()).map_err(analysis)?.into_iter();
    let drift_m = columns.next().unwrap_or_default();
    let abs_accel_m_per_s2 = columns.next().unwrap_or_default();
    Ok(SdofRun { drift_m, abs_accel_m_per_s2, forces_n: columns.collect() })
}

/// Any element as a boxed [`LinkElement`], so one study can put different models side by side.
pub struct AnyLink(pub Box<dyn LinkElement + Send>);

impl Process<LinkMotion, ElementOutput> for AnyLink {
    #[inline]
    fn process(&mut self, m: LinkMotion) -> ElementOutput {
        self.0.process(m)
    }
}

impl LinkElement for AnyLink {
    fn reports(&self) -> Reports {
        self.0.reports()
    }
    fn status(&self) -> rild_devices::Status {
        self.0.status()
    }
    fn linear(&self) -> Option<ElementKind> {
        self.0.linear()
    }
    fn reset(&mut self) {
        self.0.reset();
    }
}

/// Time-domain response of `sdof` with `elements` across its link, stepped by the numerical
/// loop (exact ZOH integration of the structure, each element's force held over the step).
///
/// # Errors
///
/// The loop refuses the structure, or the response diverges.
pub fn time_response(
    sdof: &Sdof,
    elements: Vec<AnyLink>,
    ag: &[f64],
    dt_s: f64,
) -> Result<SdofRun, StudyError> {
    let count = elements.len();
    let mut sim = time_loop(sdof, elements, ag.len(), dt_s)?;
    if let LoopOutcome::Stopped(trip) = sim.run(ag, |_| {}) {
        return Err(StudyError::parameter("time response", trip.time_s, format!("stopped: {trip}")));
    }
    let column = |c: Channel| sim.recorder().column(c).unwrap_or_default();
    Ok(SdofRun {
        drift_m: column(Channel::Displacement(0)),
        abs_accel_m_per_s2: column(Channel::AbsoluteAcceleration(0)),
        forces_n: (0..count).map(|i| column(Channel::ElementForce(i))).collect(),
    })
}

/// The loop [`time_response`] runs, built for `steps` samples: `sdof` with `elements` across
/// its link, ZOH at `dt_s`, stopped only by a 100 m divergence.
///
/// # Errors
///
/// The loop refuses the structure.
pub fn time_loop(
    sdof: &Sdof,
    elements: Vec<AnyLink>,
    steps: usize,
    dt_s: f64,
) -> Result<NumericalLoop<AnyLink>, StudyError> {
    let placed = elements.into_iter().map(|e| (0, e)).collect();
    let structure = ControlledStructure::new(&sdof.structure, Scheme::Zoh, dt_s, placed)?;
    let limits = Limits { divergence_m: 100.0, ..Limits::OFF };
    Ok(NumericalLoop::new(structure, limits, steps))
}

pub use crate::metrics::peak;
pub use rild_study_kit::records::load_record;

/// `max |a − b| / max |b|` (0 when `b` is zero).
pub fn relative_max_difference(a: &[f64], b: &[f64]) -> f64 {
    let d = a.iter().zip(b).fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
    let scale = peak(b);
    if scale > 0.0 { d / scale } else { d }
}

/// NRMSE `rms(a − b)/rms(b)`.
pub fn nrmse(a: &[f64], b: &[f64]) -> f64 {
    rild_dsp::nrmse(a, b).unwrap_or(f64::NAN)
}

/// Sample times `i·dt` for `n` samples (s).
pub fn times(n: usize, dt_s: f64) -> Vec<f64> {
    (0..n).map(|i| i as f64 * dt_s).collect()
}

/// Writes an SVG figure.
///
/// # Errors
///
/// The write fails.
pub fn write_figure(
    out_dir: &Path,
    name: &str,
    charts: &[rild_study_kit::plot::Chart<'_>],
) -> Result<(), StudyError> {
    write_text(&out_dir.join(format!("{name}.svg")), &rild_study_kit::plot::render(charts))
}

/// Fails unless `value` serialises to the same text directly as through `serde_json::Value`
/// (whose maps sort their keys): every object's keys in alphabetical order, the order
/// [`SdofOutcome`] requires of a summary. Every array must hold an element, so that each
/// element type is checked too.
#[cfg(test)]
pub(crate) fn assert_keys_sorted<T: Serialize>(value: &T) {
    fn no_empty_array(v: &serde_json::Value, at: &str) {
        match v {
            serde_json::Value::Object(map) => {
                for (k, v) in map {
                    no_empty_array(v, &format!("{at}/{k}"));
                }
            }
            serde_json::Value::Array(items) => {
                assert!(!items.is_empty(), "empty array at {at}: give it an element to check");
                for v in items {
                    no_empty_array(v, &format!("{at}/0"));
                }
            }
            _ => {}
        }
    }
    let through_value = serde_json::to_value(value).expect("a summary is JSON");
    no_empty_array(&through_value, "");
    let direct = serde_json::to_string_pretty(value).expect("a summary is JSON");
    assert_eq!(direct, serde_json::to_string_pretty(&through_value).expect("JSON"), "keys out of order");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_stepped_cfb_matches_the_frequency_domain_cfb() {
        // Two independent methods on the same linear SDOF: the numerical loop with the discrete
        // pre-warped all-pass (one-step coupling lag) against the continuous K_CFB solved per
        // FFT bin. At dt = 5 ms the phase lag ωΔt/2 is 4e-3 rad at 0.25 Hz, so the drifts agree
        // to 1% NRMSE on a pulse whose response decays inside the record.
        let sdof = Sdof::load("damping-comparison-sdof").unwrap();
        let dt = 0.005;
        let ag: Vec<f64> =
            (0..12_000).map(|i| if i < 400 { (f64::from(i) * dt * 3.0).sin() } else { 0.0 }).collect();
        let k = sdof.stiffness_n_per_m;
        let wn = sdof.natural_frequency_rad_s;
        let time = time_response(
            &sdof,
            vec![elements::cfb(0.4, k, wn / (2.0 * std::f64::consts::PI), dt).unwrap()],
            &ag,
            dt,
        )
        .unwrap();
        let freq = frequency_response(
            &sdof,
            &[ElementKind::Cfb { loss_factor: 0.4, filter_frequency_rad_s: wn }],
            &ag,
            dt,
        )
        .unwrap();
        let e = nrmse(&time.drift_m, &freq.drift_m);
        assert!(e < 1e-2, "{e}");
    }

    #[test]
    fn a_multi_dof_structure_is_refused_by_name() {
        let e = Sdof::load("base-isolated-5story").err().unwrap().to_string();
        assert!(e.contains("base-isolated-5story") && e.contains("SDOF"), "{e}");
    }
}
