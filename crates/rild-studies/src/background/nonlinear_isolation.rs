//! `study nonlinear-isolation` (beyond the source; its last chapter proposes it): does the
//! RILD advantage, lower absolute acceleration than viscous damping at equal peak drift,
//! survive a nonlinear isolator? A base-isolated SDOF (docs/models.md A: 5 t, the 12.3 kN/m
//! isolation stiffness as the post-yield or pendulum stiffness, 2.4% inherent damping) with
//! three isolators: linear, bilinear (lead-rubber-like: the linear stiffness plus an
//! elastic–perfectly-plastic part of strength `Q` and yield displacement `u_y`) and friction
//! pendulum (the linear stiffness as `W/R` plus regularised Coulomb friction `μW`). Each
//! carries fixed CFB or the adaptive V-D law (ideal actuators, `ηk` with the linear
//! stiffness), and a viscous dashpot whose coefficient is found by bisection for the same peak
//! drift as each of those. Records are scaled so that the linear isolator with ideal RILD
//! peaks at a stated drift (docs/studies.md §4's numerical study does the same).

use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::Path;

use rild_control::{AdaptiveCfbConfig, FrequencyEstimator};
use rild_devices::CoulombConfig;
use rild_rths::components::{ADAPTIVE_WINDOW_CAPACITY, AnyController};
use rild_rths::element::{IdealActuator, LinearElement};
use rild_structures::ElementKind;
use serde::{Deserialize, Serialize};

use super::elements::{Elastoplastic, cfb, passive};
use super::{
    AnyLink, Report, Sdof, SdofOutcome, SdofRun, frequency_response, load_record, peak, time_response, times,
    write_figure,
};
use rild_study_kit::{Context, Scenario, Study};

use crate::StudyError;
use crate::config::AdaptiveSettings;
use rild_study_kit::RecordChoice;
use rild_study_kit::plot::{BarPanel, Chart, Series, bar_charts};

/// The scenario of `study nonlinear-isolation` (`fixtures/scenarios/nonlinear-isolation.ron`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NonlinearIsolationConfig {
    /// SDOF structure fixture (its stiffness is the isolator's post-yield / pendulum stiffness).
    pub structure: String,
    /// Loss factor `η` of CFB and the adaptive law.
    pub loss_factor: f64,
    /// Time step (s; records resampled to it).
    pub dt_s: f64,
    /// Peak drift (m) of the linear isolator with ideal RILD that each record is scaled to.
    pub reference_drift_m: f64,
    /// Records (their `scale` is replaced by the one that gives `reference_drift_m`).
    pub records: Vec<RecordChoice>,
    /// Bilinear isolator: characteristic strength `Q` (N) and yield displacement `u_y` (m).
    pub bilinear: BilinearSettings,
    /// Friction pendulum: friction coefficient and regularisation velocity.
    pub friction_pendulum: FrictionSettings,
    /// Adaptive V-D settings (the sampling rate must divide `1/dt_s`).
    pub adaptive: AdaptiveSettings,
    /// Most regula-falsi steps for the equal-drift viscous coefficient.
    pub equal_drift_iterations: usize,
}

/// Bilinear isolator.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BilinearSettings {
    /// Characteristic strength `Q` (N).
    pub yield_force_n: f64,
    /// Yield displacement `u_y` (m).
    pub yield_displacement_m: f64,
}

/// Friction pendulum.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionSettings {
    /// Friction coefficient `μ` (the friction force is `μ m g`).
    pub friction_coefficient: f64,
    /// `v_ε` of `tanh(v/v_ε)` (m/s).
    pub regularisation_velocity_m_per_s: f64,
}

const ISOLATORS: [&str; 3] = ["linear", "bilinear", "friction_pendulum"];

/// What `study nonlinear-isolation` found: its `summary.json`, and the findings the
/// validation report reads. Fields in alphabetical order (see [`SdofOutcome`]).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct NonlinearIsolationSummary {
    /// Bilinear isolator settings.
    #[serde(serialize_with = "super::sorted_keys")]
    pub bilinear: BilinearSettings,
    /// Time step (s).
    pub dt_s: f64,
    /// Friction pendulum settings.
    #[serde(serialize_with = "super::sorted_keys")]
    pub friction_pendulum: FrictionSettings,
    /// Loss factor `η`.
    pub loss_factor: f64,
    /// Peak drift (m) of the linear isolator with ideal RILD that each record is scaled to.
    pub reference_drift_m: f64,
    /// One row per isolator and record.
    pub runs: Vec<IsolationRun>,
    /// `nonlinear-isolation`.
    pub scenario: &'static str,
    /// Structure fixture.
    pub structure: String,
    /// One entry per isolator, over the records.
    pub verdict: Vec<IsolatorVerdict>,
}

/// One isolator × record row.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct IsolationRun {
    /// Peak absolute acceleration with the adaptive law (m/s²).
    pub adaptive_peak_abs_accel_m_per_s2: f64,
    /// Peak drift with the adaptive law (m).
    pub adaptive_peak_drift_m: f64,
    /// Peak absolute acceleration with CFB (m/s²).
    pub cfb_peak_abs_accel_m_per_s2: f64,
    /// Peak drift with CFB (m).
    pub cfb_peak_drift_m: f64,
    /// Isolator name.
    pub isolator: &'static str,
    /// Record name.
    pub record: String,
    /// Scale that gives the reference drift.
    pub scale: f64,
    /// Peak drift without a damper (m).
    pub undamped_peak_drift_m: f64,
    /// Viscous coefficient with the adaptive law's peak drift (N·s/m).
    pub viscous_at_adaptive_drift_n_s_per_m: f64,
    /// Its peak absolute acceleration (m/s²).
    pub viscous_at_adaptive_drift_peak_abs_accel_m_per_s2: f64,
    /// Viscous coefficient with CFB's peak drift (N·s/m).
    pub viscous_at_cfb_drift_n_s_per_m: f64,
    /// Its peak absolute acceleration (m/s²).
    pub viscous_at_cfb_drift_peak_abs_accel_m_per_s2: f64,
}

/// How one isolator fared over the records.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct IsolatorVerdict {
    /// Mean adaptive / equal-drift viscous peak acceleration.
    pub adaptive_mean_accel_ratio: f64,
    /// Records on which the adaptive law's peak acceleration is below the viscous one's.
    pub adaptive_wins: usize,
    /// Mean CFB / equal-drift viscous peak acceleration.
    pub cfb_mean_accel_ratio: f64,
    /// Records on which CFB's peak acceleration is below the viscous one's.
    pub cfb_wins: usize,
    /// Isolator name.
    pub isolator: &'static str,
    /// Number of records.
    pub records: usize,
}

impl NonlinearIsolationConfig {
    fn isolator(&self, which: usize, sdof: &Sdof) -> Result<Option<AnyLink>, StudyError> {
        Ok(match which {
            1 => Some(AnyLink(Box::new(Elastoplastic::new(
                self.bilinear.yield_force_n,
                self.bilinear.yield_displacement_m,
            )?))),
            2 => {
                let f = self.friction_pendulum;
                crate::positive("friction_pendulum.friction_coefficient", f.friction_coefficient)?;
                let coulomb = CoulombConfig {
                    friction_force_n: f.friction_coefficient * sdof.weight_n(),
                    regularisation_velocity_m_per_s: f.regularisation_velocity_m_per_s,
                }
                .build(self.dt_s)
                .map_err(|source| StudyError::Device { component: "friction_pendulum", source })?;
                Some(passive(coulomb)?)
            }
            _ => None,
        })
    }

    fn run_with(
        &self,
        which: usize,
        sdof: &Sdof,
        ag: &[f64],
        damper: Option<AnyLink>,
    ) -> Result<SdofRun, StudyError> {
        let mut elements: Vec<AnyLink> = self.isolator(which, sdof)?.into_iter().collect();
        elements.extend(damper);
        time_response(sdof, elements, ag, self.dt_s)
    }

    fn adaptive(&self, sdof: &Sdof) -> Result<AnyLink, StudyError> {
        let a = self.adaptive;
        let c = AdaptiveCfbConfig {
            loss_factor: self.loss_factor,
            stiffness_n_per_m: sdof.stiffness_n_per_m,
            estimator: FrequencyEstimator::VelocityDisplacement,
            nominal_frequency_hz: sdof.natural_frequency_rad_s / (2.0 * PI),
            sampling_rate_hz: a.sampling_rate_hz,
            sampling_range_s: a.sampling_range_s,
            min_frequency_hz: a.min_frequency_hz,
            max_frequency_hz: a.max_frequency_hz,
            min_rms_displacement_m: a.min_rms_displacement_m,
            clip_to_dissipative: false,
            warm_up: rild_control::WarmUp::HoldNominal,
        };
        let controller = c
            .build::<f64, ADAPTIVE_WINDOW_CAPACITY>(self.dt_s)
            .map_err(|source| StudyError::Control { component: "controller adaptive_vd".into(), source })?;
        Ok(AnyLink(Box::new(IdealActuator::new(AnyController::Adaptive(Box::new(controller))))))
    }

    /// Viscous coefficient (N·s/m) giving peak drift `target`: regula falsi (Illinois) on
    /// `ln c ↦ ln peak − ln target` over `c ∈ [10, 10⁷]`, to a relative drift of 1e-5 or
    /// `equal_drift_iterations` steps. The bracket's ends are checked, not assumed.
    fn equal_drift_viscous(
        &self,
        which: usize,
        sdof: &Sdof,
        ag: &[f64],
        target: f64,
    ) -> Result<(f64, SdofRun), StudyError> {
        let run = |ln_c: f64| -> Result<(f64, SdofRun), StudyError> {
            let dashpot = LinearElement::new(ElementKind::Viscous { damping_n_s_per_m: ln_c.exp() })?;
            let r = self.run_with(which, sdof, ag, Some(AnyLink(Box::new(dashpot))))?;
            Ok(((peak(&r.drift_m) / target).ln(), r))
        };
        let (mut a, mut b) = (10.0_f64.ln(), 1e7_f64.ln());
        let (mut fa, _) = run(a)?;
        let (mut fb, mut best) = run(b)?;
        if fa < 0.0 || fb > 0.0 {
            return Err(StudyError::parameter(
                "viscous coefficient",
                target,
                "no dashpot between 10 and 1e7 N·s/m gives this peak drift",
            ));
        }
        let mut c = b;
        let mut side = 0;
        for _ in 0..self.equal_drift_iterations {
            c = (a * fb - b * fa) / (fb - fa);
            let (fc, r) = run(c)?;
            best = r;
            if fc.abs() < 1e-5 {
                break;
            }
            if fc > 0.0 {
                a = c;
                fa = fc;
                if side == 1 {
                    fb *= 0.5;
                }
                side = 1;
            } else {
                b = c;
                fb = fc;
                if side == -1 {
                    fa *= 0.5;
                }
                side = -1;
            }
        }
        Ok((c.exp(), best))
    }
}

impl NonlinearIsolationConfig {
    /// Runs the study (validated), writing its files under `out_dir`.
    fn run_into(&self, out_dir: &Path) -> Result<Report<NonlinearIsolationSummary>, StudyError> {
        let sdof = Sdof::load(&self.structure)?;
        let k = sdof.stiffness_n_per_m;
        let fn_hz = sdof.natural_frequency_rad_s / (2.0 * PI);
        let mut text = format!(
            "study nonlinear-isolation: {} (m = {:.0} kg, k = {k:.0} N/m, f_n = {fn_hz:.4} Hz), η = {}, dt = {} s\n\
             bilinear: Q = {} N ({:.1}% of W), u_y = {} m; friction pendulum: μ = {} (μW = {:.0} N, v_ε = {} m/s), W/R = k (R = {:.2} m)\n\
             records scaled so that the linear isolator with ideal RILD peaks at {} m\n\n\
             {:<18} {:<40} {:>7} {:>9} {:>9} {:>9} {:>8} {:>9} {:>9} {:>9} {:>8}\n",
            self.structure,
            sdof.mass_kg,
            self.loss_factor,
            self.dt_s,
            self.bilinear.yield_force_n,
            100.0 * self.bilinear.yield_force_n / sdof.weight_n(),
            self.bilinear.yield_displacement_m,
            self.friction_pendulum.friction_coefficient,
            self.friction_pendulum.friction_coefficient * sdof.weight_n(),
            self.friction_pendulum.regularisation_velocity_m_per_s,
            sdof.weight_n() / k,
            self.reference_drift_m,
            "isolator",
            "record",
            "scale",
            "cfb x m",
            "cfb a",
            "visc a",
            "a ratio",
            "adapt x m",
            "adapt a",
            "visc a",
            "a ratio"
        );
        let mut rows = Vec::new();
        let mut kept = Vec::new();
        for (i, choice) in self.records.iter().enumerate() {
            let unit = load_record(
                &RecordChoice { scale: 1.0, ..choice.clone() },
                &format!("records[{i}]"),
                Some(self.dt_s),
            )?;
            let reference = frequency_response(
                &sdof,
                &[ElementKind::Rild { loss_factor: self.loss_factor }],
                &unit.acceleration_m_per_s2,
                self.dt_s,
            )?;
            let scale = self.reference_drift_m / peak(&reference.drift_m);
            let ag: Vec<f64> = unit.acceleration_m_per_s2.iter().map(|a| a * scale).collect();
            for (which, isolator) in ISOLATORS.iter().enumerate() {
                let cfb_run =
                    self.run_with(which, &sdof, &ag, Some(cfb(self.loss_factor, k, fn_hz, self.dt_s)?))?;
                let adaptive_run = self.run_with(which, &sdof, &ag, Some(self.adaptive(&sdof)?))?;
                let undamped = self.run_with(which, &sdof, &ag, None)?;
                let (c_cfb, visc_cfb) =
                    self.equal_drift_viscous(which, &sdof, &ag, peak(&cfb_run.drift_m))?;
                let (c_ad, visc_ad) =
                    self.equal_drift_viscous(which, &sdof, &ag, peak(&adaptive_run.drift_m))?;
                let row = IsolationRun {
                    isolator,
                    record: choice.name.clone(),
                    scale,
                    cfb_peak_drift_m: peak(&cfb_run.drift_m),
                    cfb_peak_abs_accel_m_per_s2: peak(&cfb_run.abs_accel_m_per_s2),
                    viscous_at_cfb_drift_n_s_per_m: c_cfb,
                    viscous_at_cfb_drift_peak_abs_accel_m_per_s2: peak(&visc_cfb.abs_accel_m_per_s2),
                    adaptive_peak_drift_m: peak(&adaptive_run.drift_m),
                    adaptive_peak_abs_accel_m_per_s2: peak(&adaptive_run.abs_accel_m_per_s2),
                    viscous_at_adaptive_drift_n_s_per_m: c_ad,
                    viscous_at_adaptive_drift_peak_abs_accel_m_per_s2: peak(&visc_ad.abs_accel_m_per_s2),
                    undamped_peak_drift_m: peak(&undamped.drift_m),
                };
                let _ = writeln!(
                    text,
                    "{:<18} {:<40} {:>7.3} {:>9.4} {:>9.4} {:>9.4} {:>8.3} {:>9.4} {:>9.4} {:>9.4} {:>8.3}",
                    isolator,
                    choice.name,
                    scale,
                    row.cfb_peak_drift_m,
                    row.cfb_peak_abs_accel_m_per_s2,
                    row.viscous_at_cfb_drift_peak_abs_accel_m_per_s2,
                    row.cfb_peak_abs_accel_m_per_s2 / row.viscous_at_cfb_drift_peak_abs_accel_m_per_s2,
                    row.adaptive_peak_drift_m,
                    row.adaptive_peak_abs_accel_m_per_s2,
                    row.viscous_at_adaptive_drift_peak_abs_accel_m_per_s2,
                    row.adaptive_peak_abs_accel_m_per_s2
                        / row.viscous_at_adaptive_drift_peak_abs_accel_m_per_s2,
                );
                if i == 0 {
                    kept.push((*isolator, cfb_run, adaptive_run, visc_cfb));
                }
                rows.push(row);
            }
        }
        text.push_str("(a ratio: peak absolute acceleration of the RILD law over that of the viscous dashpot with the same peak drift; below 1 the RILD advantage holds)\n");
        let wins = verdicts(&rows, &mut text);
        self.figures(out_dir, &rows, &kept)?;
        let summary = NonlinearIsolationSummary {
            bilinear: self.bilinear,
            dt_s: self.dt_s,
            friction_pendulum: self.friction_pendulum,
            loss_factor: self.loss_factor,
            reference_drift_m: self.reference_drift_m,
            runs: rows,
            scenario: <NonlinearIsolation as Study>::NAME,
            structure: self.structure.clone(),
            verdict: wins,
        };
        Ok(Report { text, summary })
    }

    /// The peak-acceleration bars and the first record's drift and loop figure.
    fn figures(
        &self,
        out_dir: &Path,
        rows: &[IsolationRun],
        kept: &[(&str, SdofRun, SdofRun, SdofRun)],
    ) -> Result<(), StudyError> {
        let panels: Vec<BarPanel> = ISOLATORS
            .iter()
            .map(|isolator| {
                let mine: Vec<&IsolationRun> = rows.iter().filter(|r| r.isolator == *isolator).collect();
                BarPanel {
                    title: format!("{isolator} isolator: peak absolute acceleration (m/s²); \"viscous =x\": dashpot of equal peak drift"),
                    categories: mine.iter().map(|r| short(&r.record)).collect(),
                    groups: vec![
                        ("CFB".into(), mine.iter().map(|r| r.cfb_peak_abs_accel_m_per_s2).collect()),
                        ("viscous =x CFB".into(), mine.iter().map(|r| r.viscous_at_cfb_drift_peak_abs_accel_m_per_s2).collect()),
                        ("adaptive".into(), mine.iter().map(|r| r.adaptive_peak_abs_accel_m_per_s2).collect()),
                        ("viscous =x adapt.".into(), mine.iter().map(|r| r.viscous_at_adaptive_drift_peak_abs_accel_m_per_s2).collect()),
                    ],
                }
            })
            .collect();
        rild_study_kit::outputs::write_text(&out_dir.join("peak_acceleration.svg"), &bar_charts(&panels))?;
        if let Some(first) = self.records.first() {
            let totals: Vec<[Vec<f64>; 3]> = kept
                .iter()
                .map(|(_, c, a, v)| [c.total_force_n(), a.total_force_n(), v.total_force_n()])
                .collect();
            let mut charts = Vec::new();
            let t = times(kept.first().map_or(0, |k| k.1.drift_m.len()), self.dt_s);
            for ((isolator, c, a, v), total) in kept.iter().zip(&totals) {
                charts.push(Chart {
                    title: format!("{isolator} isolator, {}: drift", short(&first.name)),
                    x_label: "time (s)".into(),
                    y_label: "drift x (m)".into(),
                    series: vec![
                        Series { label: "CFB".into(), x: &t, y: &c.drift_m, dashed: false },
                        Series { label: "adaptive V-D".into(), x: &t, y: &a.drift_m, dashed: false },
                        Series { label: "viscous, CFB's drift".into(), x: &t, y: &v.drift_m, dashed: true },
                    ],
                    x_range: first.window_s,
                });
                charts.push(Chart {
                    title: format!(
                        "{isolator} isolator, {}: isolator (without k·x) + damper force",
                        short(&first.name)
                    ),
                    x_label: "drift x (m)".into(),
                    y_label: "force (N)".into(),
                    series: vec![
                        Series { label: "CFB".into(), x: &c.drift_m, y: &total[0], dashed: false },
                        Series { label: "adaptive V-D".into(), x: &a.drift_m, y: &total[1], dashed: false },
                        Series {
                            label: "viscous, CFB's drift".into(),
                            x: &v.drift_m,
                            y: &total[2],
                            dashed: true,
                        },
                    ],
                    x_range: None,
                });
            }
            write_figure(out_dir, "first_record", &charts)?;
        }
        Ok(())
    }
}

impl Scenario for NonlinearIsolationConfig {
    fn validate(&self) -> Result<(), StudyError> {
        crate::positive("loss_factor", self.loss_factor)?;
        crate::positive("dt_s", self.dt_s)?;
        crate::positive("reference_drift_m", self.reference_drift_m)?;
        Ok(())
    }
}

/// The study.
#[derive(Clone, Copy, Debug)]
pub struct NonlinearIsolation;

impl Study for NonlinearIsolation {
    const NAME: &'static str = "nonlinear-isolation";
    const DESCRIPTION: &'static str = "beyond the source: bilinear and friction-pendulum isolators with CFB and the adaptive law against equal-drift viscous damping";

    type Scenario = NonlinearIsolationConfig;
    type Outcome = SdofOutcome<NonlinearIsolationSummary>;

    fn run(
        scenario: &NonlinearIsolationConfig,
        ctx: &Context<'_>,
    ) -> Result<SdofOutcome<NonlinearIsolationSummary>, StudyError> {
        super::run(scenario, ctx, NonlinearIsolationConfig::run_into)
    }
}

/// How each isolator fared over the records, each printed as it is made.
fn verdicts(rows: &[IsolationRun], text: &mut String) -> Vec<IsolatorVerdict> {
    let mut wins = Vec::new();
    for isolator in ISOLATORS {
        let mine: Vec<&IsolationRun> = rows.iter().filter(|r| r.isolator == isolator).collect();
        let cfb_wins = mine
            .iter()
            .filter(|r| r.cfb_peak_abs_accel_m_per_s2 < r.viscous_at_cfb_drift_peak_abs_accel_m_per_s2)
            .count();
        let ad_wins = mine
            .iter()
            .filter(|r| {
                r.adaptive_peak_abs_accel_m_per_s2 < r.viscous_at_adaptive_drift_peak_abs_accel_m_per_s2
            })
            .count();
        let mean = |f: &dyn Fn(&IsolationRun) -> f64| {
            mine.iter().map(|r| f(r)).sum::<f64>() / mine.len().max(1) as f64
        };
        let cfb_mean =
            mean(&|r| r.cfb_peak_abs_accel_m_per_s2 / r.viscous_at_cfb_drift_peak_abs_accel_m_per_s2);
        let ad_mean = mean(&|r| {
            r.adaptive_peak_abs_accel_m_per_s2 / r.viscous_at_adaptive_drift_peak_abs_accel_m_per_s2
        });
        let _ = writeln!(
            text,
            "{isolator:<18}: CFB lower than viscous on {cfb_wins}/{} records (mean ratio {cfb_mean:.3}); adaptive on {ad_wins}/{} (mean ratio {ad_mean:.3})",
            mine.len(),
            mine.len()
        );
        wins.push(IsolatorVerdict {
            adaptive_mean_accel_ratio: ad_mean,
            adaptive_wins: ad_wins,
            cfb_mean_accel_ratio: cfb_mean,
            cfb_wins,
            isolator,
            records: mine.len(),
        });
    }
    wins
}

/// A record name short enough for a bar label.
fn short(name: &str) -> String {
    match name {
        "hachinohe-ns" => "hachinohe".into(),
        "kobe-jma-ns" => "kobe".into(),
        "northridge-sylmar-ns" => "northridge".into(),
        "tohoku-myg004-ns" => "tohoku-ns".into(),
        "tohoku-myg004-ew" => "tohoku-ew".into(),
        n if n.starts_with("SUBSTITUTE") => "substitute".into(),
        n => n.chars().take(12).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elastoplastic_loop_dissipates_the_closed_form_energy() {
        // Cycles ±u₀ beyond yield: a parallelogram of area 4Q(u₀ − u_y).
        let (q, uy, u0) = (1000.0, 0.01, 0.05);
        let mut e = Elastoplastic::new(q, uy).unwrap();
        let x: Vec<f64> = (0..=8000).map(|i| u0 * (2.0 * PI * f64::from(i) / 4000.0).sin()).collect();
        let f: Vec<f64> = x.iter().map(|&x| e.force(x)).collect();
        let energy = super::super::elements::loop_energy_j(&x[4000..], &f[4000..]);
        assert!((energy / (4.0 * q * (u0 - uy)) - 1.0).abs() < 1e-3, "{energy}");
    }

    #[test]
    fn the_summary_keeps_its_keys_in_alphabetical_order() {
        let summary = NonlinearIsolationSummary {
            runs: vec![IsolationRun::default()],
            verdict: vec![IsolatorVerdict::default()],
            ..NonlinearIsolationSummary::default()
        };
        super::super::assert_keys_sorted(&summary);
    }
}
