//! The report's measurements of the SDOF background studies: damping types (ch. 4), causal
//! models (ch. 5) and the passive realisation (ch. 10).

use std::path::Path;

use rild_studies::background::causal_models::CausalModels;
use rild_studies::background::damping_types::DampingTypes;
use rild_studies::background::passive::Passive;
use rild_study_kit::StudyError;

use super::Measured;
use super::measure::run_default;
use super::measure::short_record;

fn missing(study: &str, what: &str) -> StudyError {
    StudyError::parameter("report", f64::NAN, format!("{study}'s summary has no {what}"))
}

pub(super) fn passive(dir: &Path, m: &mut Measured) -> Result<(), StudyError> {
    let s = run_default::<Passive>(dir)?.summary;
    let study = "passive";
    m.put(
        "passive/template_slope",
        "template NSD slope at the origin",
        "N/m",
        s.template_slope_at_origin_n_per_m,
    );
    m.put("passive/minus_eta_k", "−ηk of the SDOF", "N/m", -s.loss_factor * s.stiffness_n_per_m);
    let n = &s.network;
    m.put(
        "passive/maxwell_stiffness_n_per_m",
        "Maxwell element stiffness k_M",
        "N/m",
        n.maxwell_stiffness_n_per_m,
    );
    m.put(
        "passive/maxwell_damping_n_s_per_m",
        "Maxwell element damping c_M",
        "N·s/m",
        n.maxwell_damping_n_s_per_m,
    );
    m.put(
        "passive/negative_stiffness_n_per_m",
        "ideal NSD stiffness k_N",
        "N/m",
        n.negative_stiffness_n_per_m,
    );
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
        let run = |case: &str| r.runs.iter().find(|x| x.case == case).ok_or_else(|| missing(study, case));
        let (template, cfb) = (run("maxwell_template_nsd")?, run("cfb")?);
        m.put(
            &p("template_over_cfb_drift"),
            "template network / CFB peak drift",
            "-",
            template.peak_drift_m / cfb.peak_drift_m,
        );
        m.put(
            &p("template_over_cfb_force"),
            "template network / CFB peak total force",
            "-",
            template.peak_force_n / cfb.peak_force_n,
        );
    }
    let n = |r: &str| m.value(&format!("passive/{r}/template_nrmse"));
    let others = n("hachinohe").max(n("kobe"));
    m.put(
        "passive/template_nrmse_northridge_over_others",
        "template NRMSE on Northridge / largest of Hachinohe and Kobe",
        "-",
        n("northridge") / others,
    );
    m.figure(
        study,
        dir.join("passive")
            .join(rild_study_kit::records::record_folder("northridge-sylmar-ns", 1.0))
            .join("hysteresis.svg"),
        "passive-northridge-hysteresis.svg",
        "Total force against drift under Northridge: ideal RILD, CFB and the Maxwell + NSD networks",
    );
    Ok(())
}

#[allow(clippy::too_many_lines, reason = "one list of the study's numbers, in the order of its rows")]
pub(super) fn damping_types(dir: &Path, m: &mut Measured) -> Result<(), StudyError> {
    let s = run_default::<DampingTypes>(dir)?.summary;
    let study = "damping-types";
    let sine = |element: &str, a: f64, f: f64| {
        s.sines
            .iter()
            .find(|x| x.element == element && x.amplitude_m == a && x.frequency_hz == f)
            .ok_or_else(|| missing(study, &format!("{element} sine at {a} m, {f} Hz")))
    };
    let first: Vec<f64> = ["viscous", "coulomb", "rild"]
        .iter()
        .map(|e| sine(e, 0.25, 0.25).map(|x| x.energy_per_cycle_j))
        .collect::<Result<_, _>>()?;
    let (lo, hi) = first.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), e| (a.min(*e), b.max(*e)));
    m.put("damping-types/energy_min_j", "smallest element energy per cycle, 0.25 m at 0.25 Hz", "J", lo);
    m.put("damping-types/energy_max_j", "largest element energy per cycle, 0.25 m at 0.25 Hz", "J", hi);
    m.put(
        "damping-types/energy_spread",
        "(largest − smallest) / smallest energy per cycle",
        "-",
        (hi - lo) / lo,
    );
    m.put(
        "damping-types/crossover_hz",
        "frequency where the viscous force per displacement equals ηk",
        "Hz",
        s.crossover_hz,
    );
    m.put(
        "damping-types/viscous_force_0p5_over_0p25hz",
        "viscous peak force at 0.5 Hz / at 0.25 Hz (0.25 m)",
        "-",
        sine("viscous", 0.25, 0.5)?.peak_force_n / sine("viscous", 0.25, 0.25)?.peak_force_n,
    );
    m.put(
        "damping-types/coulomb_over_rild_energy_0p5m",
        "Coulomb / RILD energy per cycle at 0.5 m, 0.25 Hz",
        "-",
        sine("coulomb", 0.5, 0.25)?.energy_per_cycle_j / sine("rild", 0.5, 0.25)?.energy_per_cycle_j,
    );
    m.put(
        "damping-types/rild_energy_frequency_change",
        "|RILD energy per cycle at 0.5 Hz / at 0.25 Hz − 1| (0.25 m)",
        "-",
        (sine("rild", 0.25, 0.5)?.energy_per_cycle_j / sine("rild", 0.25, 0.25)?.energy_per_cycle_j - 1.0)
            .abs(),
    );
    // Eqs. 3.3, 3.11 and 4.5: how each element's energy per cycle scales when the frequency or
    // the amplitude is doubled, as |ratio / the law's factor − 1| (every loop has the same
    // samples per cycle, so quadrature cancels from the frequency ratios).
    let energy = |element: &str, a: f64, f: f64| sine(element, a, f).map(|x| x.energy_per_cycle_j);
    for (id, quantity, element, (a, f), factor) in [
        (
            "viscous_energy_frequency_law",
            "viscous energy per cycle at 0.5 Hz / at 0.25 Hz (0.25 m), over 2",
            "viscous",
            (0.25, 0.5),
            2.0,
        ),
        (
            "viscous_energy_amplitude_law",
            "viscous energy per cycle at 0.5 m / at 0.25 m (0.25 Hz), over 4",
            "viscous",
            (0.5, 0.25),
            4.0,
        ),
        (
            "rild_energy_amplitude_law",
            "RILD energy per cycle at 0.5 m / at 0.25 m (0.25 Hz), over 4",
            "rild",
            (0.5, 0.25),
            4.0,
        ),
        (
            "coulomb_energy_amplitude_law",
            "Coulomb energy per cycle at 0.5 m / at 0.25 m (0.25 Hz), over 2",
            "coulomb",
            (0.5, 0.25),
            2.0,
        ),
        (
            "coulomb_energy_frequency_law",
            "Coulomb energy per cycle at 0.5 Hz / at 0.25 Hz (0.25 m)",
            "coulomb",
            (0.25, 0.5),
            1.0,
        ),
    ] {
        let ratio = energy(element, a, f)? / energy(element, 0.25, 0.25)?;
        m.put(
            &format!("damping-types/{id}"),
            &format!("|{quantity} − 1|"),
            "-",
            (ratio / factor - 1.0).abs(),
        );
    }
    m.put(
        "damping-types/energy_sweep_closed_form_error",
        "largest |loop energy per cycle / closed form − 1| of the three elements over the sweep",
        "-",
        s.energy_sweep_max_relative_difference,
    );
    let sdof = |damping: &str| {
        s.sdof
            .runs
            .iter()
            .find(|r| r.damping == damping)
            .ok_or_else(|| missing(study, &format!("SDOF run of {damping}")))
    };
    let (visc, rild, mhf) = (sdof("viscous")?, sdof("rild")?, sdof("mhf")?);
    m.put(
        "damping-types/mhf_drift_over_rild",
        "MHF peak drift / RILD's (gain found for equal drift)",
        "-",
        mhf.peak_drift_m / rild.peak_drift_m,
    );
    m.put(
        "damping-types/sdof/viscous_drift_over_rild",
        "Kobe SDOF: viscous / RILD peak drift",
        "-",
        visc.peak_drift_m / rild.peak_drift_m,
    );
    m.put(
        "damping-types/sdof/viscous_force_over_rild",
        "Kobe SDOF: viscous / RILD peak damper force",
        "-",
        visc.peak_force_n / rild.peak_force_n,
    );
    m.put(
        "damping-types/sdof/viscous_accel_over_rild",
        "Kobe SDOF: viscous / RILD peak acceleration",
        "-",
        visc.peak_abs_accel_m_per_s2 / rild.peak_abs_accel_m_per_s2,
    );
    m.put(
        "damping-types/sdof/mhf_accel_over_viscous",
        "Kobe SDOF: MHF / viscous peak acceleration",
        "-",
        mhf.peak_abs_accel_m_per_s2 / visc.peak_abs_accel_m_per_s2,
    );
    let rec = |record: &str, damping: &str| {
        s.records
            .iter()
            .find(|r| short_record(&r.record) == record && r.damping == damping)
            .ok_or_else(|| missing(study, &format!("{damping} run on {record}")))
    };
    for record in ["kobe", "long-period"] {
        let (v, r) = (rec(record, "viscous")?, rec(record, "rild")?);
        let p = |q: &str| format!("damping-types/{record}/{q}");
        m.put(
            &p("viscous_drift_over_rild"),
            &format!("{record}: viscous / RILD peak drift"),
            "-",
            v.peak_drift_m / r.peak_drift_m,
        );
        m.put(
            &p("viscous_force_over_rild"),
            &format!("{record}: viscous / RILD peak force coefficient"),
            "-",
            v.peak_force_coefficient / r.peak_force_coefficient,
        );
        m.put(
            &p("viscous_accel_over_rild"),
            &format!("{record}: viscous / RILD peak acceleration"),
            "-",
            v.peak_abs_accel_m_per_s2 / r.peak_abs_accel_m_per_s2,
        );
        m.put(
            &p("rild_force_over_viscous"),
            &format!("{record}: RILD / viscous peak force coefficient"),
            "-",
            r.peak_force_coefficient / v.peak_force_coefficient,
        );
        m.put(
            &p("rild_drift_over_viscous"),
            &format!("{record}: RILD / viscous peak drift"),
            "-",
            r.peak_drift_m / v.peak_drift_m,
        );
    }
    m.put(
        "damping-types/psv_peak_cm_s",
        "pseudo-velocity spectrum peak of the long-period record",
        "cm/s",
        100.0 * s.pseudo_velocity.peak_m_per_s,
    );
    m.put("damping-types/psv_peak_period_s", "its period", "s", s.pseudo_velocity.peak_period_s);
    m.figure(
        study,
        dir.join(study).join("element_loops.svg"),
        "damping-types-element-loops.svg",
        "Viscous, Coulomb and RILD element loops under the equal-energy calibration",
    );
    Ok(())
}

#[allow(clippy::too_many_lines, reason = "one list of the study's numbers, in the order of its rows")]
pub(super) fn causal_models(dir: &Path, m: &mut Measured) -> Result<(), StudyError> {
    let s = run_default::<CausalModels>(dir)?.summary;
    let study = "causal-models";
    m.put(
        "causal-models/biot1_check",
        "Biot 1: |K_B(ω_n) − k| / ηk at its ε",
        "-",
        s.biot1_check_abs_k_minus_k_over_eta_k,
    );
    m.put("causal-models/biot1_epsilon_rad_s", "Biot 1's ε", "rad/s", s.biot1_epsilon_rad_s);
    let at = |model: &str| {
        s.at_natural_frequency
            .iter()
            .find(|x| x.model == model)
            .ok_or_else(|| missing(study, &format!("{model} at ω_n")))
    };
    let ideal = at("noncausal")?;
    for model in ["makris", "cfb"] {
        let x = at(model)?;
        let rel = |a: f64, b: f64| (a / b - 1.0).abs();
        let p = |q: &str| format!("causal-models/{model}/{q}_error_at_wn");
        m.put(
            &p("storage"),
            &format!("{model}: |storage / ideal − 1| at ω_n"),
            "-",
            rel(x.storage_over_k, ideal.storage_over_k),
        );
        m.put(
            &p("loss"),
            &format!("{model}: |loss / ideal − 1| at ω_n"),
            "-",
            rel(x.loss_over_k, ideal.loss_over_k),
        );
        m.put(
            &p("force_magnitude"),
            &format!("{model}: |force magnitude / ideal − 1| at ω_n"),
            "-",
            rel(x.force_magnitude_over_eta_k, ideal.force_magnitude_over_eta_k),
        );
        m.put(
            &p("force_phase"),
            &format!("{model}: |phase / 90° − 1| at ω_n"),
            "-",
            rel(x.force_phase_deg, 90.0),
        );
    }
    let worst =
        s.cfb_sines.iter().fold(0.0_f64, |w, s| w.max((s.phase_lead_deg - s.closed_form_lead_deg).abs()));
    m.put(
        "causal-models/cfb_lead_error_deg",
        "largest |discrete CFB phase lead − closed form| over the sines",
        "deg",
        worst,
    );
    let at_fn = s
        .cfb_sines
        .iter()
        .min_by(|a, b| (a.frequency_hz - 0.25).abs().total_cmp(&(b.frequency_hz - 0.25).abs()))
        .ok_or_else(|| missing(study, "CFB sine"))?;
    m.put(
        "causal-models/cfb/sine_phase_error_at_fn",
        "|CFB lead − 90°| / 90° for the sine nearest 0.25 Hz",
        "-",
        at_fn.phase_error_deg.abs() / 90.0,
    );
    let run =
        |model: &str| s.record.runs.iter().find(|r| r.model == model).ok_or_else(|| missing(study, model));
    let (ideal, cfb, makris, b1, b2) =
        (run("noncausal")?, run("cfb")?, run("makris")?, run("biot1")?, run("biot2")?);
    let best_biot = b1.nrmse_drift.min(b2.nrmse_drift);
    m.put(
        "causal-models/makris_over_cfb_nrmse_drift",
        "Makris / CFB drift NRMSE, full Hachinohe",
        "-",
        makris.nrmse_drift / cfb.nrmse_drift,
    );
    m.put(
        "causal-models/cfb_over_best_biot_nrmse_drift",
        "CFB / better Biot drift NRMSE",
        "-",
        cfb.nrmse_drift / best_biot,
    );
    m.put(
        "causal-models/best_pair_over_best_biot_nrmse_drift",
        "better of CFB and Makris / better Biot drift NRMSE",
        "-",
        cfb.nrmse_drift.min(makris.nrmse_drift) / best_biot,
    );
    m.put(
        "causal-models/biot1_over_biot2_nrmse_drift",
        "Biot 1 / Biot 2 drift NRMSE",
        "-",
        b1.nrmse_drift / b2.nrmse_drift,
    );
    for (model, x) in [("cfb", cfb), ("makris", makris)] {
        m.put(
            &format!("causal-models/{model}/accel_over_ideal"),
            &format!("{model} / ideal peak acceleration"),
            "-",
            x.peak_abs_accel_m_per_s2 / ideal.peak_abs_accel_m_per_s2,
        );
        m.put(
            &format!("causal-models/{model}/force_over_ideal"),
            &format!("{model} / ideal peak force"),
            "-",
            x.peak_force_n / ideal.peak_force_n,
        );
    }
    let peak = |model: &str| {
        s.sdof_transfer_peaks
            .iter()
            .find(|x| x.model == model)
            .map(|x| x.peak_displacement_transfer_s2)
            .ok_or_else(|| missing(study, model))
    };
    m.put(
        "causal-models/biot_over_pair_peak_displacement_transfer",
        "lower Biot displacement-transfer peak / higher of Makris and CFB",
        "-",
        peak("biot1")?.min(peak("biot2")?) / peak("makris")?.max(peak("cfb")?),
    );
    m.put(
        "causal-models/preceded_nrmse",
        "CFB preceded displacement NRMSE against −H{x}",
        "-",
        s.preceded_displacement.nrmse,
    );
    m.put("causal-models/preceded_lag_s", "its cross-correlation lag", "s", s.preceded_displacement.lag_s);
    m.figure(
        study,
        dir.join(study).join("cfb_sine_loops.svg"),
        "causal-models-cfb-sine-loops.svg",
        "CFB loops under 0.25 m sines at 0.1, 0.25 and 0.4 Hz against the ideal ellipse",
    );
    Ok(())
}
