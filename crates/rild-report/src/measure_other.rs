//! The report's measurements of the studies beside the shared runner: the RTHS benchmark,
//! the quarter car, the prototype calibration, the estimator sensitivity and the SDOF
//! background studies.

use std::path::Path;

use rild_studies::background::causal_models::CausalModels;
use rild_studies::background::damping_types::DampingTypes;
use rild_studies::background::inerter::InerterRild;
use rild_studies::background::nonlinear_isolation::NonlinearIsolation;
use rild_studies::background::passive::Passive;
use rild_studies::benchmark::controller::ControllerKind;
use rild_studies::benchmark::{Benchmark, BenchmarkScenario};
use rild_studies::estimator_sensitivity::{self, EstimatorSensitivity};
use rild_studies::prototype_calibration::PrototypeCalibration;
use rild_studies::suspension::Suspension;
use rild_studies::suspension::report::RunSummary as CarRun;
use rild_study_kit::{Study, StudyError, read_scenario};

use super::measure::{run_study, short_record};
use super::{Measured, Mode, Progress};

/// Perturbed plants per benchmark case in quick mode (full: the command's default, 20).
const QUICK_PERTURBED: usize = 3;
const FULL_PERTURBED: usize = 20;

/// What `--quick` changes in these studies.
pub(super) const SHORTENINGS: &[(&str, &str)] = &[(
    "benchmark",
    "3 perturbed plants per case instead of 20 (same seed, so they are the first 3 of the full 20)",
)];

pub(super) fn all(
    mode: Mode,
    dir: &Path,
    m: &mut Measured,
    progress: Progress<'_>,
) -> Result<(), StudyError> {
    let mut progress = progress;
    m.timed("benchmark", mode, &mut progress, |m| benchmark(mode, dir, m))?;
    m.timed("suspension", mode, &mut progress, |m| suspension(dir, m))?;
    m.timed("prototype-calibration", mode, &mut progress, |m| calibration(dir, m))?;
    m.timed(estimator_sensitivity::NAME, mode, &mut progress, |m| estimators(dir, m))?;
    m.timed("passive", mode, &mut progress, |m| passive(dir, m))?;
    m.timed("damping-types", mode, &mut progress, |m| damping_types(dir, m))?;
    m.timed("causal-models", mode, &mut progress, |m| causal_models(dir, m))?;
    m.timed("inerter-rild", mode, &mut progress, |m| inerter(dir, m))?;
    m.timed("nonlinear-isolation", mode, &mut progress, |m| nonlinear(dir, m))
}

/// Runs study `S` on its own scenario file.
fn run_default<S: Study>(dir: &Path) -> Result<S::Outcome, StudyError> {
    run_study::<S>(&read_scenario(&S::default_scenario())?, dir)
}

fn benchmark(mode: Mode, dir: &Path, m: &mut Measured) -> Result<(), StudyError> {
    let perturbed = if mode == Mode::Quick { QUICK_PERTURBED } else { FULL_PERTURBED };
    let config = BenchmarkScenario {
        cases: vec![1, 2, 3, 4],
        controllers: ControllerKind::ALL.iter().map(|k| k.name().to_owned()).collect(),
        perturbed,
        seed: 1,
        duration_s: None,
    };
    let result = run_study::<Benchmark>(&config, dir)?.sweep;
    for case in 1..=4 {
        let rows: Vec<_> = result.summary.cases.iter().filter(|r| r.case == case).collect();
        let sample = rows.iter().find(|r| r.controller == "sample").ok_or_else(|| {
            StudyError::parameter("benchmark", case as f64, "the sweep has no sample-controller row")
        })?;
        for (j, v) in sample.nominal.values().into_iter().enumerate() {
            let unit = if j == 0 { "ms" } else { "%" };
            m.put(
                &format!("benchmark/case{case}/sample/J{}", j + 1),
                &format!("case {case}, sample controller, nominal plant: J{}", j + 1),
                unit,
                v,
            );
        }
        let mean = |r: &rild_studies::benchmark::CaseResult, j: usize| {
            r.perturbed.map_or(r.nominal.values()[j], |p| p.mean.values()[j])
        };
        let own: Vec<&rild_studies::benchmark::CaseResult> =
            rows.iter().copied().filter(|r| r.controller != "sample").collect();
        for (j, what) in [(0, "J1"), (1, "J2"), (3, "J4")] {
            let best = own
                .iter()
                .min_by(|a, b| mean(a, j).total_cmp(&mean(b, j)))
                .ok_or_else(|| StudyError::parameter("benchmark", case as f64, "no own controller ran"))?;
            m.put(
                &format!("benchmark/case{case}/best_{what}_over_sample"),
                &format!("case {case}: lowest mean {what} of our compensators ({}) / the sample controller's, perturbed plants", best.controller),
                "-",
                mean(best, j) / mean(sample, j),
            );
        }
        let unstable = rows.iter().filter(|r| !r.all_stable).count();
        m.put(
            &format!("benchmark/case{case}/unstable_controllers"),
            &format!("case {case}: controllers with a run stopped by an interlock"),
            "count",
            unstable as f64,
        );
    }
    Ok(())
}

fn car<'a>(
    runs: &'a [CarRun],
    controller: &str,
    input: &str,
    speed: Option<f64>,
) -> Result<&'a CarRun, StudyError> {
    runs.iter().find(|r| r.controller == controller && r.input == input && r.speed_kmh == speed).ok_or_else(
        || StudyError::parameter("suspension", f64::NAN, format!("no {controller} run on {input}")),
    )
}

fn suspension(dir: &Path, m: &mut Measured) -> Result<(), StudyError> {
    let outcome = run_default::<Suspension>(dir)?;
    let report = &outcome.report;
    {
        let out = &outcome.folder;
        m.figure(
            "suspension",
            out.join("transmissibility.svg"),
            "suspension-transmissibility.svg",
            "Quarter car: transmissibilities of every law (H1 from white noise), modal frequencies marked",
        );
    }
    let g = &report.gains;
    m.put(
        "suspension/skyhook_gain",
        "skyhook gain by the equal-peak criterion",
        "N·s/m",
        g.skyhook_n_s_per_m,
    );
    m.put(
        "suspension/groundhook_gain",
        "groundhook gain by the equal-peak criterion",
        "N·s/m",
        g.groundhook_n_s_per_m,
    );
    let runs = &report.runs;
    for (input, speed, tag) in [("white-noise", None, "white-noise"), ("road", Some(100.0), "road-100")] {
        let p = |c: &str| car(runs, c, input, speed);
        let (mcfb, cfb, passive) = (p("mcfb")?, p("cfb")?, p("passive")?);
        let (sky, gnd) = (p("skyhook")?, p("groundhook")?);
        let put = |m: &mut Measured, what: &str, q: &str, v: f64| {
            m.put(&format!("suspension/{tag}/{what}"), &format!("{tag}: {q}"), "-", v);
        };
        put(
            m,
            "mcfb_force_nrmse_over_cfb",
            "MCFB force NRMSE against ideal / CFB's",
            mcfb.nrmse_force_vs_ideal / cfb.nrmse_force_vs_ideal,
        );
        put(
            m,
            "cfb_force_deflection_correlation",
            "CFB correlation of force and deflection",
            cfb.force_deflection_correlation,
        );
        let wk = |r: &CarRun| r.iso2631_weighted_rms_m_per_s2 / passive.iso2631_weighted_rms_m_per_s2;
        let tire = |r: &CarRun| r.dynamic_tire_load_ratio_rms / passive.dynamic_tire_load_ratio_rms;
        put(m, "skyhook_comfort_over_passive", "skyhook W_k-weighted RMS A_s / passive car's", wk(sky));
        put(m, "skyhook_tire_over_passive", "skyhook RMS tire load / passive car's", tire(sky));
        put(m, "groundhook_comfort_over_passive", "groundhook W_k-weighted RMS A_s / passive car's", wk(gnd));
        put(m, "groundhook_tire_over_passive", "groundhook RMS tire load / passive car's", tire(gnd));
        put(m, "mcfb_zs_over_passive", "MCFB RMS z_s / passive car's", mcfb.rms.z_s_m / passive.rms.z_s_m);
        put(m, "mcfb_tire_over_passive", "MCFB RMS tire load / passive car's", tire(mcfb));
        let others = [cfb, passive, sky, gnd]
            .iter()
            .map(|r| r.rms.suspension_deflection_m)
            .fold(f64::INFINITY, f64::min);
        put(
            m,
            "mcfb_deflection_over_lowest_other",
            "MCFB RMS deflection / lowest of passive, CFB, skyhook, groundhook",
            mcfb.rms.suspension_deflection_m / others,
        );
    }
    let [f1, f2] = report.modal_frequencies_hz;
    m.put("suspension/f1", "body-bounce frequency", "Hz", f1);
    m.put("suspension/f2", "wheel-hop frequency", "Hz", f2);
    Ok(())
}

fn calibration(dir: &Path, m: &mut Measured) -> Result<(), StudyError> {
    let outcome = run_default::<PrototypeCalibration>(dir)?;
    let (s, out) = (&outcome.summary, &outcome.folder);
    let config = &s.settings;
    let worst = s
        .records
        .iter()
        .map(|r| (r.rild.peak_drift_m - config.target_peak_drift_m).abs())
        .fold(0.0, f64::max);
    m.put(
        "prototype-calibration/rild_worst_drift_error",
        "largest |ideal RILD peak drift − 0.3 m| over the records",
        "m",
        worst,
    );
    m.put(
        "prototype-calibration/viscous_mean_drift",
        "viscous mean peak drift over the five records other than the long-period one",
        "m",
        s.viscous_mean_peak_drift_m,
    );
    m.put(
        "prototype-calibration/viscous_coefficient",
        "viscous coefficient found",
        "N·s/m",
        s.viscous_coefficient_n_s_per_m,
    );
    let lower = s
        .records
        .iter()
        .filter(|r| r.rild.peak_abs_accel_10_m_per_s2 < r.viscous.peak_abs_accel_10_m_per_s2)
        .count();
    m.put(
        "prototype-calibration/rild_lower_accel_records",
        "records on which ideal RILD's floor-10 peak acceleration is below the viscous damper's",
        "count",
        lower as f64,
    );
    m.put("prototype-calibration/records", "records", "count", s.records.len() as f64);
    if let Some(mode1) = s.modes.first() {
        m.put(
            "prototype-calibration/mode1_mac",
            "MAC of the prototype's and the 15-DOF building's first modes",
            "-",
            mode1.mac,
        );
    }
    {
        m.figure(
            "prototype-calibration",
            out.join("peaks.svg"),
            "prototype-calibration-peaks.svg",
            "Prototype: peak responses of ideal RILD, CFB and the calibrated viscous damper per record",
        );
    }
    Ok(())
}

fn estimators(dir: &Path, m: &mut Measured) -> Result<(), StudyError> {
    let name = estimator_sensitivity::NAME;
    let outcome = run_default::<EstimatorSensitivity>(dir)?;
    let (s, out) = (&outcome.summary, &outcome.folder);
    // The cell of `estimator` at `rate` whose range is nearest `range_s` (within 5 %: the
    // study rounds a window to whole samples).
    let cell = |estimator: &str, rate: f64, range_s: f64| {
        s.cells
            .iter()
            .filter(|c| c.estimator == estimator && c.sampling_rate_hz == rate)
            .min_by(|a, b| {
                (a.sampling_range_s - range_s).abs().total_cmp(&(b.sampling_range_s - range_s).abs())
            })
            .filter(|c| (c.sampling_range_s - range_s).abs() <= 0.05 * range_s)
            .ok_or_else(|| {
                StudyError::parameter(
                    "grid",
                    rate,
                    format!(
                        "the report needs the {estimator} cell at this rate (Hz) and a {range_s:.2} s range"
                    ),
                )
            })
    };
    let tn = 1.0 / s.fundamental_frequency_hz;
    for (est, tag) in [("V-D", "vd"), ("A-D", "ad")] {
        let spread = [50.0, 250.0, 1000.0]
            .iter()
            .map(|r| cell(est, *r, tn).map(|c| c.mean_abs_deviation_hz))
            .collect::<Result<Vec<_>, _>>()?;
        let (lo, hi) =
            spread.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
        m.put(
            &format!("{name}/{tag}/rate_spread_hz"),
            &format!("{est}: spread of the mean |deviation| over 50–1000 Hz"),
            "Hz",
            hi - lo,
        );
        let at1 = cell(est, 1.0, tn)?.mean_abs_deviation_hz;
        let at250 = cell(est, 250.0, tn)?.mean_abs_deviation_hz;
        m.put(
            &format!("{name}/{tag}/dev_1hz_over_250hz"),
            &format!("{est}: mean |deviation| at 1 Hz / at 250 Hz"),
            "-",
            at1 / at250,
        );
        let quarter = cell(est, 250.0, tn / 4.0)?;
        m.put(
            &format!("{name}/{tag}/bias_quarter_hz"),
            &format!("{est}: mean bias at T_n/4, 250 Hz"),
            "Hz",
            quarter.mean_bias_hz,
        );
        m.put(
            &format!("{name}/{tag}/bias_full_hz"),
            &format!("{est}: mean bias at T_n, 250 Hz"),
            "Hz",
            cell(est, 250.0, tn)?.mean_bias_hz,
        );
    }
    {
        m.figure(
            name,
            out.join("estimates.svg"),
            "estimator-sensitivity-estimates.svg",
            "Estimates of V-D, A-D and the resonator against the CWT ridge, per sampling rate and range",
        );
    }
    Ok(())
}

fn passive(dir: &Path, m: &mut Measured) -> Result<(), StudyError> {
    let s = run_default::<Passive>(dir)?.summary;
    let study = "passive";
    m.put(
        "passive/template_slope",
        "template NSD slope at the origin",
        "N/m",
        s.template_slope_at_origin_n_per_m,
    );
    m.put("passive/minus_eta_k", "−ηk of the SDOF", "N/m", -s.loss_factor * s.stiffness_n_per_m);
    for r in &s.records {
        let rec = short_record(&r.record).to_owned();
        let p = |q: &str| format!("passive/{rec}/{q}");
        m.put(
            &p("cfb_vs_network"),
            "max |CFB − Maxwell + ideal NSD| drift / peak drift",
            "-",
            r.cfb_vs_maxwell_ideal_nsd_max_relative_drift_difference,
        );
        m.put(
            &p("template_nrmse"),
            "template NSD drift NRMSE against ideal NSD",
            "-",
            r.template_vs_ideal_nsd_nrmse_drift,
        );
        m.put(&p("template_peak_drift_m"), "template NSD peak drift", "m", r.template_peak_drift_m);
    }
    let n = |r: &str| m.value(&format!("passive/{r}/template_nrmse"));
    let others = n("hachinohe").max(n("kobe"));
    m.put(
        "passive/template_nrmse_northridge_over_others",
        "template NRMSE on Northridge / largest of Hachinohe and Kobe",
        "-",
        n("northridge") / others,
    );
    {
        m.figure(
            study,
            dir.join("passive")
                .join(rild_study_kit::records::record_folder("northridge-sylmar-ns", 1.0))
                .join("hysteresis.svg"),
            "passive-northridge-hysteresis.svg",
            "Total force against drift under Northridge: ideal RILD, CFB and the Maxwell + NSD networks",
        );
    }
    Ok(())
}

fn damping_types(dir: &Path, m: &mut Measured) -> Result<(), StudyError> {
    let s = run_default::<DampingTypes>(dir)?.summary;
    let study = "damping-types";
    let first: Vec<f64> = s
        .sines
        .iter()
        .filter(|s| s.amplitude_m == 0.25 && s.frequency_hz == 0.25)
        .map(|s| s.energy_per_cycle_j)
        .collect();
    let (lo, hi) = first.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), e| (a.min(*e), b.max(*e)));
    m.put("damping-types/energy_min_j", "smallest element energy per cycle, 0.25 m at 0.25 Hz", "J", lo);
    m.put("damping-types/energy_max_j", "largest element energy per cycle, 0.25 m at 0.25 Hz", "J", hi);
    m.put(
        "damping-types/energy_spread",
        "(largest − smallest) / smallest energy per cycle",
        "-",
        (hi - lo) / lo,
    );
    let drift = |damping: &str| {
        s.sdof.runs.iter().find(|r| r.damping == damping).map(|r| r.peak_drift_m).ok_or_else(|| {
            StudyError::parameter(
                "report",
                f64::NAN,
                format!("{study}'s summary has no SDOF run of {damping}"),
            )
        })
    };
    m.put(
        "damping-types/mhf_drift_over_rild",
        "MHF peak drift / RILD's (gain found for equal drift)",
        "-",
        drift("mhf")? / drift("rild")?,
    );
    m.put(
        "damping-types/psv_peak_cm_s",
        "pseudo-velocity spectrum peak of the long-period record",
        "cm/s",
        100.0 * s.pseudo_velocity.peak_m_per_s,
    );
    m.put("damping-types/psv_peak_period_s", "its period", "s", s.pseudo_velocity.peak_period_s);
    {
        m.figure(
            study,
            dir.join(study).join("element_loops.svg"),
            "damping-types-element-loops.svg",
            "Viscous, Coulomb and RILD element loops under the equal-energy calibration",
        );
    }
    Ok(())
}

fn causal_models(dir: &Path, m: &mut Measured) -> Result<(), StudyError> {
    let s = run_default::<CausalModels>(dir)?.summary;
    let study = "causal-models";
    m.put(
        "causal-models/biot1_check",
        "Biot 1: |K_B(ω_n) − k| / ηk at its ε",
        "-",
        s.biot1_check_abs_k_minus_k_over_eta_k,
    );
    let worst =
        s.cfb_sines.iter().fold(0.0_f64, |w, s| w.max((s.phase_lead_deg - s.closed_form_lead_deg).abs()));
    m.put(
        "causal-models/cfb_lead_error_deg",
        "largest |discrete CFB phase lead − closed form| over the sines",
        "deg",
        worst,
    );
    m.put(
        "causal-models/preceded_nrmse",
        "CFB preceded displacement NRMSE against −H{x}",
        "-",
        s.preceded_displacement.nrmse,
    );
    m.put("causal-models/preceded_lag_s", "its cross-correlation lag", "s", s.preceded_displacement.lag_s);
    {
        m.figure(
            study,
            dir.join(study).join("cfb_sine_loops.svg"),
            "causal-models-cfb-sine-loops.svg",
            "CFB loops under 0.25 m sines at 0.1, 0.25 and 0.4 Hz against the ideal ellipse",
        );
    }
    Ok(())
}

fn inerter(dir: &Path, m: &mut Measured) -> Result<(), StudyError> {
    let band = run_default::<InerterRild>(dir)?.summary.in_band;
    let study = "inerter-rild";
    m.put(
        "inerter-rild/phase_error_deg",
        "inerter network: worst phase error in the band",
        "deg",
        band.inerter_worst_phase_error_deg,
    );
    m.put(
        "inerter-rild/nsd_phase_error_deg",
        "inerter network + NSD: worst phase error in the band",
        "deg",
        band.inerter_nsd_worst_phase_error_deg,
    );
    m.put(
        "inerter-rild/cfb_phase_error_deg",
        "CFB: worst phase error in the band",
        "deg",
        band.cfb_worst_phase_error_deg,
    );
    {
        m.figure(
            study,
            dir.join(study).join("dynamic_stiffness.svg"),
            "inerter-rild-dynamic-stiffness.svg",
            "Fitted inerter networks, CFB and ideal RILD: dynamic stiffness over the band",
        );
    }
    Ok(())
}

fn nonlinear(dir: &Path, m: &mut Measured) -> Result<(), StudyError> {
    let verdict = run_default::<NonlinearIsolation>(dir)?.summary.verdict;
    let study = "nonlinear-isolation";
    for w in &verdict {
        let iso = w.isolator;
        m.put(
            &format!("{study}/{iso}/cfb_accel_ratio"),
            &format!("{iso}: mean CFB / equal-drift viscous peak acceleration"),
            "-",
            w.cfb_mean_accel_ratio,
        );
        m.put(
            &format!("{study}/{iso}/adaptive_accel_ratio"),
            &format!("{iso}: mean adaptive / equal-drift viscous peak acceleration"),
            "-",
            w.adaptive_mean_accel_ratio,
        );
    }
    {
        m.figure(study, dir.join(study).join("peak_acceleration.svg"), "nonlinear-isolation-peak-acceleration.svg", "Peak acceleration of CFB and the adaptive law against equal-drift viscous dashpots, per isolator and record");
    }
    Ok(())
}
