//! The report's measurements of the quarter car (ch. 8).

use std::path::Path;

use rild_studies::suspension::Suspension;
use rild_studies::suspension::report::{Quantities, RunSummary as CarRun, TransmissibilityPeaks};
use rild_study_kit::StudyError;

use super::Measured;
use super::bands::{Band, Dir, Test, grade};
use super::claims::SPEEDS;
use super::measure::run_default;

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

/// A peak quantity by its tag.
fn q(x: &Quantities, tag: &str) -> f64 {
    match tag {
        "z_s" => x.z_s_m,
        "z_u" => x.z_u_m,
        "a_s" => x.a_s_m_per_s2,
        "a_u" => x.a_u_m_per_s2,
        _ => x.suspension_deflection_m,
    }
}

/// The larger of the two modes' transmissibility peaks of `tag` (or mode `only`).
fn tr(t: &TransmissibilityPeaks, tag: &str, only: Option<usize>) -> f64 {
    let pair = match tag {
        "z_s" => t.z_s,
        "z_u" => t.z_u,
        "a_s" => t.a_s,
        _ => t.a_u,
    };
    only.map_or(pair[0].value.max(pair[1].value), |k| pair[k].value)
}

fn put(m: &mut Measured, id: &str, quantity: &str, v: f64) {
    m.put(&format!("suspension/{id}"), quantity, "-", v);
}

#[allow(clippy::too_many_lines, reason = "one list of ratios, each a line")]
pub(super) fn suspension(dir: &Path, m: &mut Measured) -> Result<(), StudyError> {
    let outcome = run_default::<Suspension>(dir)?;
    let report = &outcome.report;
    m.figure(
        "suspension",
        outcome.folder.join("transmissibility.svg"),
        "suspension-transmissibility.svg",
        &format!(
            "Quarter car: transmissibilities, exact for the linear laws (solid), H1 from white noise ({:.4} Hz bins) for the clipped skyhook, groundhook and hybrid (dashed), modal frequencies marked",
            report.h1_resolution_hz
        ),
    );
    let g = &report.gains;
    m.put(
        "suspension/skyhook_gain",
        "clipped skyhook gain whose H1 peak |z_s/z_r| equals MCFB's exact one",
        "N·s/m",
        g.skyhook_n_s_per_m,
    );
    m.put(
        "suspension/groundhook_gain",
        "clipped groundhook gain whose H1 peak |z_u/z_r| equals MCFB's exact one",
        "N·s/m",
        g.groundhook_n_s_per_m,
    );
    m.put(
        "suspension/skyhook_active_gain",
        "active (unclipped) skyhook gain whose exact peak |z_s/z_r| equals MCFB's",
        "N·s/m",
        g.skyhook_active_n_s_per_m,
    );
    m.put(
        "suspension/groundhook_active_gain",
        "active (unclipped) groundhook gain whose exact peak |z_u/z_r| equals MCFB's",
        "N·s/m",
        g.groundhook_active_n_s_per_m,
    );
    let runs = &report.runs;
    let wn = |c: &str| car(runs, c, "white-noise", None);
    let road = |c: &str, v: u32| car(runs, c, "road", Some(f64::from(v)));
    let mut inputs = vec![("white-noise".to_owned(), None)];
    inputs.extend(SPEEDS.iter().map(|v| (format!("road-{v}"), Some(f64::from(*v)))));
    for (tag, speed) in &inputs {
        let input = if speed.is_some() { "road" } else { "white-noise" };
        let p = |c: &str| car(runs, c, input, *speed);
        let (mcfb, cfb, passive, sky, gnd) =
            (p("mcfb")?, p("cfb")?, p("passive")?, p("skyhook")?, p("groundhook")?);
        let id = |what: &str| format!("{tag}/{what}");
        put(
            m,
            &id("mcfb_force_nrmse_over_cfb"),
            &format!("{tag}: MCFB force NRMSE against ideal / CFB's"),
            mcfb.nrmse_force_vs_ideal / cfb.nrmse_force_vs_ideal,
        );
        put(
            m,
            &id("cfb_force_deflection_correlation"),
            &format!("{tag}: CFB correlation of force and deflection"),
            cfb.force_deflection_correlation,
        );
        put(
            m,
            &id("mcfb_force_deflection_correlation"),
            &format!("{tag}: MCFB correlation of force and deflection"),
            mcfb.force_deflection_correlation,
        );
        put(
            m,
            &id("cfb_accel_u_over_mcfb"),
            &format!("{tag}: CFB / MCFB peak A_u"),
            cfb.peak.a_u_m_per_s2 / mcfb.peak.a_u_m_per_s2,
        );
        if tag != "white-noise" && tag != "road-100" {
            continue;
        }
        let wk = |r: &CarRun| r.iso2631_weighted_rms_m_per_s2 / passive.iso2631_weighted_rms_m_per_s2;
        let tire = |r: &CarRun| r.dynamic_tire_load_ratio_rms / passive.dynamic_tire_load_ratio_rms;
        put(
            m,
            &id("skyhook_comfort_over_passive"),
            &format!("{tag}: skyhook W_k-weighted RMS A_s / passive car's"),
            wk(sky),
        );
        put(
            m,
            &id("skyhook_tire_over_passive"),
            &format!("{tag}: skyhook RMS tire load / passive car's"),
            tire(sky),
        );
        put(
            m,
            &id("groundhook_comfort_over_passive"),
            &format!("{tag}: groundhook W_k-weighted RMS A_s / passive car's"),
            wk(gnd),
        );
        put(
            m,
            &id("groundhook_tire_over_passive"),
            &format!("{tag}: groundhook RMS tire load / passive car's"),
            tire(gnd),
        );
        put(
            m,
            &id("mcfb_zs_over_passive"),
            &format!("{tag}: MCFB RMS z_s / passive car's"),
            mcfb.rms.z_s_m / passive.rms.z_s_m,
        );
        put(
            m,
            &id("mcfb_tire_over_passive"),
            &format!("{tag}: MCFB RMS tire load / passive car's"),
            tire(mcfb),
        );
        let others = [cfb, passive, sky, gnd]
            .iter()
            .map(|r| r.rms.suspension_deflection_m)
            .fold(f64::INFINITY, f64::min);
        put(
            m,
            &id("mcfb_deflection_over_lowest_other"),
            &format!("{tag}: MCFB RMS deflection / lowest of passive, CFB, skyhook, groundhook"),
            mcfb.rms.suspension_deflection_m / others,
        );
    }
    for what in ["z_s", "z_u", "a_s"] {
        let (c, mc) = (road("cfb", 120)?, road("mcfb", 120)?);
        put(
            m,
            &format!("road-120/cfb_over_mcfb_peak_{what}"),
            &format!("120 km/h: CFB / MCFB peak {what}"),
            q(&c.peak, what) / q(&mc.peak, what),
        );
    }
    // Peaks among MCFB, skyhook and groundhook (Figs. 8.8–8.11).
    let w = three(wn)?;
    put(
        m,
        "white-noise/mcfb_deflection_rank",
        "white noise: MCFB peak deflection / lower of skyhook and groundhook",
        w[0] / w[1].min(w[2]),
    );
    put(
        m,
        "white-noise/skyhook_a_s_rank",
        "white noise: skyhook peak A_s / lower of MCFB and groundhook",
        w[10] / w[9].min(w[11]),
    );
    put(m, "white-noise/mcfb_over_groundhook_a_s", "white noise: MCFB / groundhook peak A_s", w[9] / w[11]);
    put(
        m,
        "white-noise/groundhook_a_u_rank",
        "white noise: groundhook peak A_u / lower of MCFB and skyhook",
        w[14] / w[12].min(w[13]),
    );
    put(m, "white-noise/mcfb_over_groundhook_a_u", "white noise: MCFB / groundhook peak A_u", w[12] / w[14]);
    let r120 = three(|c| road(c, 120))?;
    put(m, "road-120/skyhook_over_mcfb_z_s", "120 km/h: skyhook / MCFB peak z_s", r120[4] / r120[3]);
    put(m, "road-120/groundhook_over_mcfb_z_s", "120 km/h: groundhook / MCFB peak z_s", r120[5] / r120[3]);
    put(m, "road-120/skyhook_over_mcfb_z_u", "120 km/h: skyhook / MCFB peak z_u", r120[7] / r120[6]);
    put(m, "road-120/groundhook_over_mcfb_z_u", "120 km/h: groundhook / MCFB peak z_u", r120[8] / r120[6]);
    put(
        m,
        "road-120/skyhook_a_u_rank",
        "120 km/h: skyhook peak A_u / higher of MCFB and groundhook",
        r120[13] / r120[12].max(r120[14]),
    );
    put(
        m,
        "road-120/groundhook_a_s_rank",
        "120 km/h: groundhook peak A_s / higher of MCFB and skyhook",
        r120[11] / r120[9].max(r120[10]),
    );
    put(m, "road-120/mcfb_over_skyhook_a_s", "120 km/h: MCFB / skyhook peak A_s", r120[9] / r120[10]);
    put(m, "road-120/mcfb_over_groundhook_a_u", "120 km/h: MCFB / groundhook peak A_u", r120[12] / r120[14]);
    for v in [50, 120] {
        let r = three(|c| road(c, v))?;
        put(
            m,
            &format!("road-{v}/mcfb_deflection_rank"),
            &format!("{v} km/h: MCFB peak deflection / lower of skyhook and groundhook"),
            r[0] / r[1].min(r[2]),
        );
    }
    transmissibility(m, &report.transmissibility_peaks)?;
    robustness(m, &report.robustness)?;
    for k in &report.kalman {
        let v = k.speed_kmh.round() as u32;
        put(
            m,
            &format!("kalman-{v}/nrmse_force_vs_true_states"),
            &format!("{v} km/h: MCFB force on Kalman estimates against on true states, NRMSE"),
            k.nrmse_force_vs_true_states,
        );
    }
    let [f1, f2] = report.modal_frequencies_hz;
    m.put("suspension/f1", "body-bounce frequency", "Hz", f1);
    m.put("suspension/f2", "wheel-hop frequency", "Hz", f2);
    Ok(())
}

/// Peaks of MCFB, skyhook and groundhook for deflection, z_s, z_u, A_s and A_u, in that order.
fn three<'a>(pick: impl Fn(&str) -> Result<&'a CarRun, StudyError>) -> Result<[f64; 15], StudyError> {
    let (mc, sk, gn) = (pick("mcfb")?, pick("skyhook")?, pick("groundhook")?);
    let mut out = [0.0; 15];
    for (k, w) in ["deflection", "z_s", "z_u", "a_s", "a_u"].iter().enumerate() {
        out[3 * k] = q(&mc.peak, w);
        out[3 * k + 1] = q(&sk.peak, w);
        out[3 * k + 2] = q(&gn.peak, w);
    }
    Ok(out)
}

/// Ratios of the transmissibility peaks (Fig. 8.7): exact where the law is linear (MCFB, the
/// passive car), the white-noise H1 estimate for the clipped skyhook and groundhook.
fn transmissibility(m: &mut Measured, peaks: &[TransmissibilityPeaks]) -> Result<(), StudyError> {
    let best = |c: &str| {
        let of = |method: &str| peaks.iter().find(|t| t.controller == c && t.method == method);
        of("exact").or_else(|| of("h1")).ok_or_else(|| {
            StudyError::parameter("suspension", f64::NAN, format!("no transmissibility of {c}"))
        })
    };
    let (mc, sk, gn, pa) = (best("mcfb")?, best("skyhook")?, best("groundhook")?, best("passive")?);
    let r =
        |a: &TransmissibilityPeaks, b: &TransmissibilityPeaks, tag: &str| tr(a, tag, None) / tr(b, tag, None);
    put(m, "tr/skyhook_over_mcfb_z_u", "skyhook / MCFB z_u transmissibility peak", r(sk, mc, "z_u"));
    put(
        m,
        "tr/skyhook_over_mcfb_a_s_mode1",
        "skyhook / MCFB A_s peak at body bounce",
        tr(sk, "a_s", Some(0)) / tr(mc, "a_s", Some(0)),
    );
    put(
        m,
        "tr/skyhook_over_mcfb_a_s_mode2",
        "skyhook / MCFB A_s peak at wheel hop",
        tr(sk, "a_s", Some(1)) / tr(mc, "a_s", Some(1)),
    );
    for tag in ["z_s", "z_u", "a_s", "a_u"] {
        put(
            m,
            &format!("tr/mcfb_over_skyhook_{tag}"),
            &format!("MCFB / skyhook {tag} transmissibility peak"),
            r(mc, sk, tag),
        );
        put(
            m,
            &format!("tr/groundhook_over_mcfb_{tag}"),
            &format!("groundhook / MCFB {tag} transmissibility peak"),
            r(gn, mc, tag),
        );
        for (law, t) in [("mcfb", mc), ("skyhook", sk), ("groundhook", gn)] {
            put(
                m,
                &format!("tr/{law}_over_passive_{tag}"),
                &format!("{law} / uncontrolled {tag} transmissibility peak"),
                r(t, pa, tag),
            );
        }
    }
    Ok(())
}

/// The sprung-mass sweep (Figs. 8.12–8.13): failing points per statement, by the bands.
fn robustness(m: &mut Measured, runs: &[CarRun]) -> Result<(), StudyError> {
    let mut factors: Vec<f64> = runs.iter().map(|r| r.sprung_mass_factor).collect();
    factors.sort_by(f64::total_cmp);
    factors.dedup();
    let at = |c: &str, f: f64| {
        runs.iter().find(|r| r.controller == c && r.sprung_mass_factor == f).ok_or_else(|| {
            StudyError::parameter("suspension robustness", f, format!("no {c} run at this m_s factor"))
        })
    };
    let (mut deflection, mut sprung, mut unsprung) = (0, 0, 0);
    for f in &factors {
        let (mc, sk, gn) = (at("mcfb", *f)?, at("skyhook", *f)?, at("groundhook", *f)?);
        let fails =
            |band: Band, test: Test, v: f64| usize::from(grade(band, test, v) != super::Verdict::Reproduced);
        let d = mc.peak.suspension_deflection_m
            / sk.peak.suspension_deflection_m.min(gn.peak.suspension_deflection_m);
        deflection += fails(Band::B11, Test::Rank(Dir::Down), d);
        sprung += fails(Band::B7, Test::Compare(Dir::Down), mc.peak.a_s_m_per_s2 / sk.peak.a_s_m_per_s2);
        unsprung += fails(Band::B7, Test::Compare(Dir::Down), mc.peak.a_u_m_per_s2 / gn.peak.a_u_m_per_s2);
    }
    let n = factors.len();
    m.put(
        "suspension/robustness/mcfb_deflection_not_lowest",
        &format!("m_s points (of {n}) where MCFB's peak deflection is not the lowest (B11)"),
        "count",
        deflection as f64,
    );
    m.put(
        "suspension/robustness/mcfb_sprung_not_as_skyhook",
        &format!("m_s points (of {n}) where MCFB's peak A_s is not as low as skyhook's (B7)"),
        "count",
        sprung as f64,
    );
    m.put(
        "suspension/robustness/mcfb_unsprung_not_as_groundhook",
        &format!("m_s points (of {n}) where MCFB's peak A_u is not as low as groundhook's (B7)"),
        "count",
        unsprung as f64,
    );
    let (lo, hi) =
        (factors.first().copied().unwrap_or(f64::NAN), factors.last().copied().unwrap_or(f64::NAN));
    put(
        m,
        "robustness/mcfb_force_growth",
        &format!("MCFB RMS force at {hi} m_s / at {lo} m_s"),
        at("mcfb", hi)?.rms_force_n / at("mcfb", lo)?.rms_force_n,
    );
    Ok(())
}
