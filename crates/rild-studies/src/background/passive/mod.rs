//! `study passive` (docs/studies.md §6; the source's chapter 10): the passive realisation of
//! CFB. An SDOF with `η`, `ω_f = ω_n` under full records: noncausal RILD (frequency domain),
//! the CFB controller as an ideal actuator, Maxwell + ideal negative stiffness (docs/theory.md §9:
//! `k_N = −ηk`, `k_M = 2ηk`, `c_M = 2ηk/ω_f`), and Maxwell + the curved-template NSD. The
//! three causal cases run in the same numerical loop (exact ZOH structure, element forces
//! held over the step); the Maxwell element uses the bilinear discretisation pre-warped at its
//! corner, so that with the ideal NSD it is algebraically the CFB all-pass and the difference
//! is rounding. A fourth causal case uses the Maxwell element's exact piecewise-linear
//! discretisation, to show how large a discretisation difference is beside that rounding.

use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::Path;

use rild_devices::{MaxwellConfig, MaxwellDiscretisation, NegativeStiffnessConfig, TemplateNsdConfig};
use rild_structures::ElementKind;
use serde::{Deserialize, Serialize};

use super::elements::{cfb, passive};
use super::{
    Report, Sdof, SdofOutcome, SdofRun, frequency_response, load_record, nrmse, peak,
    relative_max_difference, time_response,
};
use rild_study_kit::{Context, Scenario, Study};

use crate::StudyError;
use rild_study_kit::RecordChoice;
use rild_study_kit::outputs::create_dir;
use rild_study_kit::records::record_folder;

mod figures;
use figures::template_figure;
mod summary;

pub use summary::{PassiveRecord, PassiveRun, PassiveSummary};

/// The scenario of `study passive` (`fixtures/scenarios/passive.ron`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PassiveConfig {
    /// SDOF structure fixture (docs/models.md B: 5 t, 0.25 Hz, no inherent damping).
    pub structure: String,
    /// Loss factor `η`.
    pub loss_factor: f64,
    /// CFB tuning `ω_f/(2π)` (Hz); `None` means the SDOF's natural frequency.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub filter_frequency_hz: Option<f64>,
    /// Integration step (s): each record is resampled to it by linear interpolation.
    pub dt_s: f64,
    /// Records and scales.
    pub records: Vec<RecordChoice>,
    /// The curved-template negative-stiffness device (docs/theory.md §9).
    pub template: TemplateNsdConfig,
    /// Relative departure of the template's tangent stiffness from `−ηk` reported as the
    /// drift where it "turns nonlinear" (0.1 = 10%).
    pub departure_fraction: f64,
}

/// docs/theory.md §9 parameters of the passive network.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct PassiveParameters {
    /// `k_M = 2ηk` (N/m).
    pub maxwell_stiffness_n_per_m: f64,
    /// `c_M = 2ηk/ω_f` (N·s/m).
    pub maxwell_damping_n_s_per_m: f64,
    /// `k_N = −ηk` (N/m).
    pub negative_stiffness_n_per_m: f64,
    /// `ω_f` (rad/s).
    pub filter_frequency_rad_s: f64,
}

impl PassiveParameters {
    /// From `η`, the SDOF's `k` and `ω_f`.
    ///
    /// ```
    /// let p = rild_studies::background::passive::PassiveParameters::new(0.4, 12_337.0, 1.5708);
    /// assert_eq!(p.negative_stiffness_n_per_m, -0.4 * 12_337.0);
    /// assert!((p.maxwell_damping_n_s_per_m - 2.0 * 0.4 * 12_337.0 / 1.5708).abs() < 1e-9);
    /// ```
    pub fn new(loss_factor: f64, stiffness_n_per_m: f64, filter_frequency_rad_s: f64) -> Self {
        let eta_k = loss_factor * stiffness_n_per_m;
        Self {
            maxwell_stiffness_n_per_m: 2.0 * eta_k,
            maxwell_damping_n_s_per_m: 2.0 * eta_k / filter_frequency_rad_s,
            negative_stiffness_n_per_m: -eta_k,
            filter_frequency_rad_s,
        }
    }

    fn maxwell(&self, discretisation: MaxwellDiscretisation) -> MaxwellConfig {
        MaxwellConfig {
            stiffness_n_per_m: self.maxwell_stiffness_n_per_m,
            damping_n_s_per_m: self.maxwell_damping_n_s_per_m,
            discretisation,
        }
    }
}

/// The smallest `|x|` (m) at which the template's tangent stiffness differs from `target`
/// (N/m, negative) by `fraction·|target|`, or `None` within `limit_m`. Found by a scan at
/// 0.1 mm and bisection to 1 nm; the tangent stiffness is even and monotone in `|x|` over
/// the template's first half-wave, which the scan does not assume.
///
/// # Errors
///
/// The template refuses its parameters.
pub fn template_departure_m(
    template: &TemplateNsdConfig,
    target_n_per_m: f64,
    fraction: f64,
    limit_m: f64,
) -> Result<Option<f64>, StudyError> {
    let nsd = template.build(1.0).map_err(|source| StudyError::Device { component: "template", source })?;
    Ok(first_departure(&|x| nsd.tangent_stiffness_n_per_m(x), target_n_per_m, fraction, limit_m))
}

/// As [`template_departure_m`] for the secant stiffness `F(x)/x`: where the force itself is
/// `fraction` away from the ideal NSD's `−ηk·x`.
///
/// # Errors
///
/// The template refuses its parameters.
pub fn template_force_departure_m(
    template: &TemplateNsdConfig,
    target_n_per_m: f64,
    fraction: f64,
    limit_m: f64,
) -> Result<Option<f64>, StudyError> {
    let nsd = template.build(1.0).map_err(|source| StudyError::Device { component: "template", source })?;
    Ok(first_departure(&|x| nsd.elastic_force_n(x) / x, target_n_per_m, fraction, limit_m))
}

fn first_departure(stiffness: &dyn Fn(f64) -> f64, target: f64, fraction: f64, limit_m: f64) -> Option<f64> {
    let off = |x: f64| (stiffness(x) - target).abs() - fraction * target.abs();
    let step = 1e-4;
    let mut x = step;
    while x < limit_m {
        let next = (x + step).min(limit_m);
        if off(next) >= 0.0 {
            let (mut lo, mut hi) = (x, next);
            while hi - lo > 1e-9 {
                let mid = 0.5 * (lo + hi);
                if off(mid) >= 0.0 { hi = mid } else { lo = mid }
            }
            return Some(hi);
        }
        x = next;
    }
    None
}

const CASES: [&str; 5] =
    ["noncausal", "cfb", "maxwell_ideal_nsd", "maxwell_template_nsd", "maxwell_exact_ideal_nsd"];
const LABELS: [&str; 5] = [
    "noncausal RILD",
    "CFB (controller)",
    "Maxwell + ideal NSD (covers CFB)",
    "Maxwell + template NSD",
    "Maxwell (exact disc.) + ideal NSD",
];

/// One row per case under one record, against the noncausal reference (`runs[0]`), each
/// printed as it is made.
fn case_rows(choice: &RecordChoice, runs: &[SdofRun], text: &mut String) -> Vec<PassiveRun> {
    let reference = &runs[0];
    let mut rows = Vec::new();
    for (name, run) in CASES.iter().zip(runs) {
        let total = run.total_force_n();
        let row = PassiveRun {
            case: name,
            peak_drift_m: peak(&run.drift_m),
            peak_abs_accel_m_per_s2: peak(&run.abs_accel_m_per_s2),
            peak_force_n: peak(&total),
            nrmse_drift: nrmse(&run.drift_m, &reference.drift_m),
            nrmse_abs_accel: nrmse(&run.abs_accel_m_per_s2, &reference.abs_accel_m_per_s2),
            nrmse_force: nrmse(&total, &reference.total_force_n()),
        };
        let _ = writeln!(
            text,
            "{:<34} {:<24} {:>10.4} {:>10.4} {:>10.1} {:>10.3} {:>10.3}",
            format!("{} ×{}", choice.name, choice.scale),
            name,
            row.peak_drift_m,
            row.peak_abs_accel_m_per_s2,
            row.peak_force_n,
            100.0 * row.nrmse_drift,
            100.0 * row.nrmse_abs_accel,
        );
        rows.push(row);
    }
    rows
}

impl PassiveConfig {
    /// Runs the study (validated), writing its files under `out_dir`.
    fn run_into(&self, out_dir: &Path) -> Result<Report<PassiveSummary>, StudyError> {
        let sdof = Sdof::load(&self.structure)?;
        let k = sdof.stiffness_n_per_m;
        let eta_k = self.loss_factor * k;
        let wf = self.filter_frequency_hz.map_or(sdof.natural_frequency_rad_s, |f| 2.0 * PI * f);
        let params = PassiveParameters::new(self.loss_factor, k, wf);
        let nsd = self
            .template
            .build(self.dt_s)
            .map_err(|source| StudyError::Device { component: "template", source })?;
        let template_slope = nsd.tangent_stiffness_n_per_m(0.0);
        let departure =
            template_departure_m(&self.template, -eta_k, self.departure_fraction, self.template.stroke_m)?;
        let force_departure = template_force_departure_m(
            &self.template,
            -eta_k,
            self.departure_fraction,
            self.template.stroke_m,
        )?;
        let mut text = format!(
            "study passive: {} (m = {:.0} kg, k = {:.1} N/m, f_n = {:.4} Hz), η = {}, ω_f = {:.4} rad/s ({:.4} Hz), dt = {} s\n\
             docs/theory.md §9 network: k_M = 2ηk = {:.1} N/m, c_M = 2ηk/ω_f = {:.1} N·s/m, k_N = −ηk = {:.1} N/m\n\
             template NSD: slope at origin {:.1} N/m ({:+.2}% from −ηk); tangent stiffness departs from −ηk by {:.0}% at |x| = {}, its force from −ηk·x at |x| = {}\n",
            self.structure,
            sdof.mass_kg,
            k,
            sdof.natural_frequency_rad_s / (2.0 * PI),
            self.loss_factor,
            wf,
            wf / (2.0 * PI),
            self.dt_s,
            params.maxwell_stiffness_n_per_m,
            params.maxwell_damping_n_s_per_m,
            params.negative_stiffness_n_per_m,
            template_slope,
            100.0 * (template_slope / -eta_k - 1.0),
            100.0 * self.departure_fraction,
            departure.map_or_else(|| "never within the stroke".to_owned(), |x| format!("{x:.4} m")),
            force_departure.map_or_else(|| "never within the stroke".to_owned(), |x| format!("{x:.4} m")),
        );
        template_figure(out_dir, &self.template, -eta_k, departure)?;
        let mut records = Vec::new();
        let _ = writeln!(
            text,
            "\n{:<34} {:<24} {:>10} {:>10} {:>10} {:>10} {:>10}",
            "record", "case", "peak x m", "peak a m/s²", "peak F N", "nrmse x %", "nrmse a %"
        );
        for (i, choice) in self.records.iter().enumerate() {
            let record = load_record(choice, &format!("records[{i}]"), Some(self.dt_s))?;
            let ag = &record.acceleration_m_per_s2;
            let runs = self.cases(&sdof, &params, ag)?;
            let folder = out_dir.join(record_folder(&choice.name, choice.scale));
            create_dir(&folder)?;
            let rows = case_rows(choice, &runs, &mut text);
            let (cfb_run, ideal, template, exact) = (&runs[1], &runs[2], &runs[3], &runs[4]);
            let coincide_drift = relative_max_difference(&ideal.drift_m, &cfb_run.drift_m);
            let coincide_force = relative_max_difference(&ideal.total_force_n(), &cfb_run.total_force_n());
            let exact_drift = relative_max_difference(&exact.drift_m, &cfb_run.drift_m);
            let template_peak = peak(&template.drift_m);
            let tangent_at_peak = nsd.tangent_stiffness_n_per_m(template_peak);
            let template_vs_ideal = nrmse(&template.drift_m, &ideal.drift_m);
            let first_departure_s = departure
                .and_then(|x| template.drift_m.iter().position(|d| d.abs() >= x))
                .map(|i| i as f64 * self.dt_s);
            let passes_force_departure = force_departure.is_some_and(|x| template_peak >= x);
            let _ = writeln!(
                text,
                "  CFB vs Maxwell + ideal NSD (same discretisation): max |Δx|/peak = {coincide_drift:.2e}, max |ΔF|/peak = {coincide_force:.2e}; \
                 with the exact Maxwell discretisation instead: {exact_drift:.2e}\n  \
                 template vs ideal NSD: drift NRMSE {:.2}%, peak drift {:.4} m vs {:.4} m; tangent stiffness at that peak {:.1} N/m ({:+.1}% from −ηk), force {:+.1}% from −ηk·x; {}",
                100.0 * template_vs_ideal,
                template_peak,
                peak(&ideal.drift_m),
                tangent_at_peak,
                100.0 * (tangent_at_peak / -eta_k - 1.0),
                100.0 * (nsd.elastic_force_n(template_peak) / (-eta_k * template_peak) - 1.0),
                first_departure_s.map_or_else(
                    || "the drift stays inside the linear range".to_owned(),
                    |t| format!("the drift first passes the tangent departure drift at t = {t:.2} s"),
                ),
            );
            if let Some(note) = &choice.note {
                let _ = writeln!(text, "  note: {note}");
            }
            self.record_outputs(&folder, choice, &runs)?;
            records.push(PassiveRecord {
                record: choice.name.clone(),
                scale: choice.scale,
                dt_s: self.dt_s,
                runs: rows,
                cfb_vs_maxwell_ideal_nsd_max_relative_drift_difference: coincide_drift,
                cfb_vs_maxwell_ideal_nsd_max_relative_force_difference: coincide_force,
                cfb_vs_maxwell_exact_discretisation_max_relative_drift_difference: exact_drift,
                template_vs_ideal_nsd_nrmse_drift: template_vs_ideal,
                template_peak_drift_m: template_peak,
                template_tangent_stiffness_at_peak_n_per_m: tangent_at_peak,
                template_first_passes_departure_drift_s: first_departure_s,
                template_passes_force_departure_drift: passes_force_departure,
            });
        }
        let summary = PassiveSummary {
            scenario: <Passive as Study>::NAME,
            structure: self.structure.clone(),
            mass_kg: sdof.mass_kg,
            stiffness_n_per_m: k,
            loss_factor: self.loss_factor,
            network: params,
            template_slope_at_origin_n_per_m: template_slope,
            departure_fraction: self.departure_fraction,
            template_departure_drift_m: departure,
            template_force_departure_drift_m: force_departure,
            records,
        };
        Ok(Report { text, summary })
    }
}

impl Scenario for PassiveConfig {
    fn validate(&self) -> Result<(), StudyError> {
        crate::positive("loss_factor", self.loss_factor)?;
        crate::positive("dt_s", self.dt_s)?;
        crate::positive("departure_fraction", self.departure_fraction)?;
        rild_study_kit::records::check_unique_folders(&self.records, "records")?;
        if let Some(f) = self.filter_frequency_hz {
            crate::positive("filter_frequency_hz", f)?;
        }
        Ok(())
    }
}

/// The study.
#[derive(Clone, Copy, Debug)]
pub struct Passive;

impl Study for Passive {
    const NAME: &'static str = "passive";
    const DESCRIPTION: &'static str = "the Maxwell element plus negative stiffness (ideal and curved template) against CFB and ideal RILD on an SDOF";

    type Scenario = PassiveConfig;
    type Outcome = SdofOutcome<PassiveSummary>;

    fn run(scenario: &PassiveConfig, ctx: &Context<'_>) -> Result<SdofOutcome<PassiveSummary>, StudyError> {
        super::run(scenario, ctx, PassiveConfig::run_into)
    }
}

impl PassiveConfig {
    /// The five cases of [`CASES`] under `ag`.
    fn cases(&self, sdof: &Sdof, p: &PassiveParameters, ag: &[f64]) -> Result<Vec<SdofRun>, StudyError> {
        let dt = self.dt_s;
        let k = sdof.stiffness_n_per_m;
        let device = |source| StudyError::Device { component: "passive network", source };
        let maxwell = |d| p.maxwell(d).build(dt).map_err(device);
        let ideal_nsd = || {
            NegativeStiffnessConfig { stiffness_n_per_m: p.negative_stiffness_n_per_m }
                .build(dt)
                .map_err(device)
        };
        let bilinear = MaxwellDiscretisation::PrewarpedBilinear;
        let noncausal =
            frequency_response(sdof, &[ElementKind::Rild { loss_factor: self.loss_factor }], ag, dt)?;
        let cfb_run = time_response(
            sdof,
            vec![cfb(self.loss_factor, k, p.filter_frequency_rad_s / (2.0 * PI), dt)?],
            ag,
            dt,
        )?;
        let ideal = time_response(sdof, vec![passive(maxwell(bilinear)?)?, passive(ideal_nsd()?)?], ag, dt)?;
        let template_nsd = self.template.build(dt).map_err(device)?;
        let template =
            time_response(sdof, vec![passive(maxwell(bilinear)?)?, passive(template_nsd)?], ag, dt)?;
        let exact = time_response(
            sdof,
            vec![passive(maxwell(MaxwellDiscretisation::ExactPiecewiseLinear)?)?, passive(ideal_nsd()?)?],
            ag,
            dt,
        )?;
        Ok(vec![noncausal, cfb_run, ideal, template, exact])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sdof() -> Sdof {
        Sdof::load("damping-comparison-sdof").unwrap()
    }

    #[test]
    fn template_departure_matches_the_closed_form_tangent() {
        // Tangent k_s(f'² + c f''): at the returned drift the deviation is the fraction, to the
        // bisection tolerance; just inside it is smaller.
        let t = TemplateNsdConfig::default();
        let target = -0.4 * sdof().stiffness_n_per_m;
        let x = template_departure_m(&t, target, 0.1, t.stroke_m).unwrap().unwrap();
        let nsd = t.build(1.0).unwrap();
        // The secant (force) departs later than the tangent: the force integrates the tangent.
        let xf = template_force_departure_m(&t, target, 0.1, t.stroke_m).unwrap().unwrap();
        let secant = (nsd.elastic_force_n(xf) / xf - target).abs() / target.abs();
        assert!(xf > x && (secant - 0.1).abs() < 1e-5, "{xf} {secant}");
        let dev = |x: f64| (nsd.tangent_stiffness_n_per_m(x) - target).abs() / target.abs();
        assert!((dev(x) - 0.1).abs() < 1e-5, "{}", dev(x));
        assert!(dev(0.99 * x) < 0.1);
        assert!(x > 0.05 && x < 1.0, "{x}");
    }

    #[test]
    fn cfb_and_maxwell_with_ideal_nsd_coincide_to_rounding() {
        // docs/theory.md §9: same discretisation (pre-warped bilinear) and the same one-step
        // coupling, so the two differ only by rounding: 1e-10 of the peak on a short pulse.
        let s = sdof();
        let dt = 0.005;
        let ag: Vec<f64> =
            (0..2000).map(|i| if i < 200 { (f64::from(i) * 0.05).sin() } else { 0.0 }).collect();
        let config = PassiveConfig {
            structure: "damping-comparison-sdof".into(),
            loss_factor: 0.4,
            filter_frequency_hz: None,
            dt_s: dt,
            records: Vec::new(),
            template: TemplateNsdConfig::default(),
            departure_fraction: 0.1,
        };
        let p = PassiveParameters::new(0.4, s.stiffness_n_per_m, s.natural_frequency_rad_s);
        let runs = config.cases(&s, &p, &ag).unwrap();
        let d = relative_max_difference(&runs[2].drift_m, &runs[1].drift_m);
        assert!(d < 1e-10, "{d}");
        // The exact Maxwell discretisation differs at the discretisation level, far above rounding.
        let e = relative_max_difference(&runs[4].drift_m, &runs[1].drift_m);
        assert!(e > 1e3 * d.max(1e-16), "{e} vs {d}");
        // And the causal CFB follows the noncausal ideal loosely at ω_f = ω_n.
        assert!(nrmse(&runs[1].drift_m, &runs[0].drift_m) < 0.5);
    }
}
