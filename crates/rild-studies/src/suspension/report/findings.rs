//! The source's findings, judged on our runs.

use super::{Finding, PerInput, RunSummary};

pub(super) fn find<'a>(
    runs: &'a [RunSummary],
    controller: &str,
    input: &str,
    speed: Option<f64>,
) -> Option<&'a RunSummary> {
    runs.iter().find(|r| r.controller == controller && r.input == input && r.speed_kmh == speed)
}

pub(super) fn inputs(runs: &[RunSummary]) -> Vec<(String, Option<f64>)> {
    let mut out: Vec<(String, Option<f64>)> = Vec::new();
    for r in runs {
        let key = (r.input.clone(), r.speed_kmh);
        if !out.contains(&key) {
            out.push(key);
        }
    }
    out
}

pub(super) fn label(input: &str, speed: Option<f64>) -> String {
    speed.map_or_else(|| input.to_owned(), |v| format!("{v} km/h"))
}

/// Judges the source's findings on the runs (every input; ideal-actuator controllers).
pub fn findings(runs: &[RunSummary]) -> Vec<Finding> {
    let keys = inputs(runs);
    let mut out = Vec::new();
    let mut judge = |statement: &str, per_input: PerInput<'_>| {
        let mut holds = true;
        let mut evidence = Vec::new();
        for (input, speed) in &keys {
            if let Some((ok, text)) = per_input(input, *speed) {
                holds &= ok;
                evidence.push(format!(
                    "{}: {text}{}",
                    label(input, *speed),
                    if ok { "" } else { " (does not hold)" }
                ));
            }
        }
        out.push(Finding { statement: statement.to_owned(), holds, evidence: evidence.join("; ") });
    };
    judge("MCFB follows ideal RILD closely while CFB's loop is positively skewed", &|input, speed| {
        let (m, c) = (find(runs, "mcfb", input, speed)?, find(runs, "cfb", input, speed)?);
        let ok = m.nrmse_force_vs_ideal < c.nrmse_force_vs_ideal && c.force_deflection_correlation > 0.0;
        Some((
            ok,
            format!(
                "force NRMSE vs ideal mcfb {:.3} / cfb {:.3}, corr(F, x) ideal {:.3} / mcfb {:.3} / cfb {:.3}",
                m.nrmse_force_vs_ideal,
                c.nrmse_force_vs_ideal,
                find(runs, "noncausal", input, speed).map_or(f64::NAN, |n| n.force_deflection_correlation),
                m.force_deflection_correlation,
                c.force_deflection_correlation
            ),
        ))
    });
    // Sprung response: weighted A_s (comfort) and RMS z_s; unsprung: tire load (road holding).
    let ratios = |x: &RunSummary, p: &RunSummary| {
        (
            x.iso2631_weighted_rms_m_per_s2 / p.iso2631_weighted_rms_m_per_s2,
            x.rms.z_s_m / p.rms.z_s_m,
            x.dynamic_tire_load_ratio_rms / p.dynamic_tire_load_ratio_rms,
        )
    };
    // Sprung = ISO 2631-1 comfort, unsprung = road holding (the study's two measures), against
    // the passive car and against MCFB (the design the source matched the gains to).
    let trade = |controller: &'static str, reference: &'static str, sprung_better: bool| {
        move |input: &str, speed: Option<f64>| {
            let (x, m) = (find(runs, controller, input, speed)?, find(runs, reference, input, speed)?);
            let (wk, zs, tire) = ratios(x, m);
            let ok = if sprung_better { wk < 1.0 && tire > 1.0 } else { wk > 1.0 && tire < 1.0 };
            Some((ok, format!("weighted A_s {wk:.3}, tire load {tire:.3}, RMS z_s {zs:.3} of {reference}")))
        }
    };
    for reference in ["passive", "mcfb"] {
        judge(
            &format!(
                "skyhook trades road holding (tire load) for comfort (W_k-weighted A_s), against {reference}"
            ),
            &trade("skyhook", reference, true),
        );
        judge(
            &format!(
                "groundhook trades comfort (W_k-weighted A_s) for road holding (tire load), against {reference}"
            ),
            &trade("groundhook", reference, false),
        );
    }
    judge(
        "MCFB improves sprung (RMS z_s) and unsprung (tire load) response at once, against the passive car",
        &|input, speed| {
            let (x, p) = (find(runs, "mcfb", input, speed)?, find(runs, "passive", input, speed)?);
            let (_, zs, tire) = ratios(x, p);
            Some((zs < 1.0 && tire < 1.0, format!("RMS z_s {zs:.3}, tire load {tire:.3} of passive")))
        },
    );
    judge(
        "MCFB improves ISO 2631-1 comfort (W_k-weighted A_s) and road holding at once, against the passive car",
        &|input, speed| {
            let (x, p) = (find(runs, "mcfb", input, speed)?, find(runs, "passive", input, speed)?);
            let (wk, _, tire) = ratios(x, p);
            Some((wk < 1.0 && tire < 1.0, format!("weighted A_s {wk:.3}, tire load {tire:.3} of passive")))
        },
    );
    judge(
        "MCFB has the lowest suspension deflection (RMS, among the source's causal laws: passive, CFB, MCFB, skyhook, groundhook)",
        &|input, speed| {
            let candidates = ["passive", "cfb", "mcfb", "skyhook", "groundhook"];
            let mut best: Option<&RunSummary> = None;
            for c in candidates {
                let r = find(runs, c, input, speed)?;
                if best.is_none_or(|b| r.rms.suspension_deflection_m < b.rms.suspension_deflection_m) {
                    best = Some(r);
                }
            }
            let best = best?;
            let m = find(runs, "mcfb", input, speed)?;
            let hybrid =
                find(runs, "hybrid", input, speed).map_or(f64::NAN, |h| h.rms.suspension_deflection_m);
            Some((
                best.controller == "mcfb",
                format!(
                    "lowest {} {:.2} mm, mcfb {:.2} mm (our hybrid {:.2} mm)",
                    best.controller,
                    1e3 * best.rms.suspension_deflection_m,
                    1e3 * m.rms.suspension_deflection_m,
                    1e3 * hybrid
                ),
            ))
        },
    );
    out
}
