//! Rows of chapter 8: the quarter car.

use crate::bands::Band::{B2, B4, B5, B6, B7, B8, B9, B10, B11, B13};
use crate::bands::Dir::{Down, Up};
use crate::bands::Test::{Compare, InPhase, Nrmse, Printed, Rank, Ratio, Skew};
use crate::claim::{Claim, own, src};

/// Speeds of the road runs (§3.6, l.1134–1144).
pub(crate) const SPEEDS: [u32; 5] = [50, 80, 100, 120, 140];

const TR: &str = "exact peaks for MCFB and the passive car (linear), H1 estimates of the white-noise runs (0.0305 Hz bins, within 2.5 % of the exact resonance peaks for the linear laws) for the clipped skyhook and groundhook, which have no exact curve; the larger of the two modes' peaks";

#[allow(clippy::too_many_lines, reason = "one table")]
pub(super) fn suspension(c: &mut Vec<Claim>) {
    const WN: &str = "§8.3.1, Fig. 8.4 (p. 90), l.2481–2492";
    const FIG87: &str = "§8.4.1, Fig. 8.7 (p. 96), l.2575–2597";
    const FIG88: &str = "§8.4.1, Fig. 8.8 (p. 98), l.2614–2625";
    const FIG89: &str = "§8.4.2, Fig. 8.9 (p. 100), l.2639–2647";
    const ROB: &str = "§8.4.3, Figs. 8.12–8.13 (p. 104–105), l.2777–2789";
    let s = |q: &str| format!("suspension/{q}");
    c.push(src(s("white-noise/mcfb_force_nrmse_over_cfb"), "white noise: MCFB follows the noncausal force clearly better than CFB", WN, (B10, Compare(Down)), "force NRMSE against ideal, MCFB / CFB; \"clearly\" is B10 by the table (the inventory's proposal had B9)"));
    c.push(src(
        s("white-noise/cfb_force_deflection_correlation"),
        "white noise: CFB's force is clearly out of phase, its loop positively skewed",
        WN,
        (B9, Skew(Up)),
        "Q3 (correlation of force and deflection)",
    ));
    c.push(src(
        s("white-noise/mcfb_force_deflection_correlation"),
        "white noise: MCFB's force is almost completely in phase with RILD's",
        WN,
        (B13, InPhase { strict: true }),
        "Q3. The law is linear and driven by the ideal force here, so neither a damper nor tracking enters: each modal all-pass leads by exactly 90° only at its modal frequency, and the 0–20 Hz noise puts deflection between and beyond the two modes, where the lead is off. MCFB removes most of CFB's phase error (correlation {suspension/white-noise/cfb_force_deflection_correlation} → {suspension/white-noise/mcfb_force_deflection_correlation}) but not enough for \"almost completely\" (B13 with the adverb); the source judges the loop by eye (Fig. 8.4)",
    ));
    for v in SPEEDS {
        let r = |q: &str| s(&format!("road-{v}/{q}"));
        let cite = if v == 120 {
            "§8.3.2, Fig. 8.5 (p. 93), l.2506–2526"
        } else {
            "§8.3.2, Fig. 8.6 (p. 94), l.2528–2535"
        };
        c.push(src(
            r("mcfb_force_nrmse_over_cfb"),
            format!("ISO road at {v} km/h: MCFB matches RILD's force better than CFB"),
            cite,
            (B9, Compare(Down)),
            "force NRMSE ratio",
        ));
        c.push(src(
            r("cfb_force_deflection_correlation"),
            format!("{v} km/h: CFB's loop is positively skewed"),
            cite,
            (B9, Skew(Up)),
            "Q3",
        ));
        c.push(src(
            r("mcfb_force_deflection_correlation"),
            format!("{v} km/h: MCFB stays very much in phase with RILD"),
            cite,
            (B13, InPhase { strict: true }),
            format!("Q3. As under white noise: the ideal-force law's all-passes lead by 90° only at the modal frequencies, and the road's content between and beyond them keeps a correlation of {{suspension/road-{v}/mcfb_force_deflection_correlation}} (CFB: {{suspension/road-{v}/cfb_force_deflection_correlation}}); no damper or tracking enters"),
        ));
        c.push(src(
            r("cfb_accel_u_over_mcfb"),
            format!("{v} km/h: CFB's unsprung acceleration is higher than MCFB's"),
            cite,
            (B9, Compare(Up)),
            "peak A_u",
        ));
    }
    for q in ["z_s", "z_u", "a_s"] {
        c.push(src(
            s(&format!("road-120/cfb_over_mcfb_peak_{q}")),
            format!("120 km/h: CFB and MCFB track RILD almost identically in {q}"),
            "§8.3.2, Fig. 8.5 (p. 93), l.2506–2520",
            (B4, Ratio(1.0)),
            "peak CFB / MCFB. Where a_s differs: CFB's single all-pass at body bounce lags the wheel-hop content, so CFB's peak A_u is {suspension/road-120/cfb_accel_u_over_mcfb} × MCFB's and part of it reaches the body (z_s, z_u within 4 %)",
        ));
    }
    // Transmissibility peaks, Fig. 8.7.
    c.push(src(
        s("tr/skyhook_over_mcfb_z_u"),
        "at equal maximum z_s, skyhook has a higher unsprung-displacement transmissibility peak than MCFB",
        FIG87,
        (B9, Compare(Up)),
        TR,
    ));
    c.push(src(
        s("tr/skyhook_over_mcfb_a_s_mode1"),
        "skyhook's first-mode A_s peak is slightly below MCFB's",
        FIG87,
        (B8, Compare(Down)),
        "MCFB exact, clipped skyhook H1, body-bounce peak. Lower by more than \"slightly\" (B8's 10 %): at the source's 1650 N·s/m the clipped skyhook damps the body's absolute velocity harder at body bounce than MCFB's modal RILD at η = 0.6; no model difference found (open)",
    ));
    c.push(src(
        s("tr/skyhook_over_mcfb_a_s_mode2"),
        "… their second-mode A_s peaks are almost the same",
        FIG87,
        (B4, Ratio(1.0)),
        "MCFB exact, clipped skyhook H1, wheel-hop peak",
    ));
    c.push(src(
        s("tr/mcfb_over_skyhook_a_u"),
        "MCFB's A_u transmissibility peak is lower than skyhook's",
        FIG87,
        (B9, Compare(Down)),
        TR,
    ));
    c.push(src(
        s("tr/mcfb_over_skyhook_z_u"),
        "MCFB attenuates the unsprung transmissibilities much better than skyhook (z_u)",
        FIG87,
        (B10, Compare(Down)),
        TR,
    ));
    c.push(src(
        s("tr/mcfb_over_skyhook_z_s"),
        "… while doing almost as well on the sprung mass (z_s)",
        FIG87,
        (B7, Compare(Down)),
        TR,
    ));
    c.push(src(s("tr/mcfb_over_skyhook_a_s"), "… (A_s)", FIG87, (B7, Compare(Down)), TR));
    c.push(src(
        s("tr/groundhook_over_mcfb_z_s"),
        "groundhook has much higher z_s and A_s peaks than MCFB (z_s)",
        FIG87,
        (B10, Compare(Up)),
        TR,
    ));
    c.push(src(
        s("tr/groundhook_over_mcfb_a_s"),
        "… (A_s)",
        FIG87,
        (B10, Compare(Up)),
        "as above. Why not: the larger of |A_s/z_r|'s two peaks is the wheel-hop one for both laws (ω² lifts it), and groundhook damps the wheel there; at body bounce groundhook's peak is far higher (z_s {suspension/tr/groundhook_over_mcfb_z_s} ×), which is what the source's figure shows",
    ));
    c.push(src(
        s("tr/groundhook_over_mcfb_z_u"),
        "… and slightly lower unsprung peaks (z_u)",
        FIG87,
        (B8, Compare(Down)),
        TR,
    ));
    c.push(src(s("tr/groundhook_over_mcfb_a_u"), "… (A_u)", FIG87, (B8, Compare(Down)), TR));
    for (law, q, dir, what) in [
        ("mcfb", "z_s", Down, "MCFB improves the sprung mass against the uncontrolled car (z_s)"),
        ("mcfb", "a_s", Down, "… (A_s)"),
        ("mcfb", "z_u", Down, "… and the unsprung mass (z_u)"),
        ("mcfb", "a_u", Down, "… (A_u)"),
        ("skyhook", "z_s", Down, "skyhook improves the sprung mass (z_s)"),
        ("skyhook", "z_u", Up, "… but not the unsprung mass (z_u)"),
        ("groundhook", "z_u", Down, "groundhook improves the unsprung mass (z_u)"),
        ("groundhook", "z_s", Up, "… but not the sprung mass (z_s)"),
    ] {
        let note = if (law, q) == ("skyhook", "z_u") {
            format!(
                "{TR}. Why not: our clipped skyhook still adds force across the suspension whenever it is on, which damps wheel hop too (peak {{suspension/tr/skyhook_over_passive_z_u}} × the passive car's, though {{suspension/tr/skyhook_over_mcfb_z_u}} × MCFB's); no model difference found (open)"
            )
        } else {
            TR.to_owned()
        };
        c.push(src(
            s(&format!("tr/{law}_over_passive_{q}")),
            what,
            "§8.4.1, Fig. 8.7 (p. 96), l.2593–2597; ch. 8 intro, l.2300–2305",
            (B9, Compare(dir)),
            note,
        ));
    }
    // The gains, §8.4.1: equal maximum displacement to MCFB, read as the transmissibility peak.
    c.push(src(
        s("skyhook_gain"),
        "skyhook is designed for MCFB's maximum sprung displacement: 1650 N·s/m",
        "§8.4.1, l.2558–2565",
        (B2, Printed { value: 1650.0, half_unit: 5.0 }),
        "our gain by the same criterion for the clipped law, as the source ran it (its H1 peak |z_s/z_r| equal to MCFB's exact peak); the trailing zero of a design value is not a significant digit. Where it misses: clipping removes skyhook's force over much of each cycle, so the clipped law needs a larger gain for MCFB's peak (the metric at 0.5, 1 and 2 × 1650 N·s/m is printed by `cargo xtask suspension`); the unclipped law's gain (own findings) is nearer the source's",
    ));
    c.push(src(
        s("groundhook_gain"),
        "groundhook is designed for MCFB's maximum unsprung displacement: 300 N·s/m",
        "§8.4.1, l.2558–2565",
        (B2, Printed { value: 300.0, half_unit: 50.0 }),
        "as above on |z_u/z_r|; one significant digit",
    ));
    // Peaks under white noise, Fig. 8.8.
    c.push(src(
        s("white-noise/mcfb_deflection_rank"),
        "white noise: MCFB has the lowest peak suspension deflection of MCFB, skyhook and groundhook",
        FIG88,
        (B11, Rank(Down)),
        "MCFB / the lower of the other two. Why not: the peak of one 226 s realisation; by RMS MCFB's deflection is the lowest of all laws ({suspension/white-noise/mcfb_deflection_over_lowest_other} × the lowest other, own finding), and a single peak of a random record ranks noisily",
    ));
    c.push(src(
        s("white-noise/skyhook_a_s_rank"),
        "white noise: skyhook has the lowest sprung acceleration",
        FIG88,
        (B11, Rank(Down)),
        "peak A_s, skyhook / the lower of MCFB and groundhook",
    ));
    c.push(src(
        s("white-noise/mcfb_over_groundhook_a_s"),
        "… MCFB and groundhook have similar maximum A_s",
        FIG88,
        (B6, Ratio(1.0)),
        "peak",
    ));
    c.push(src(
        s("white-noise/groundhook_a_u_rank"),
        "white noise: groundhook has the lowest unsprung acceleration",
        FIG88,
        (B11, Rank(Down)),
        "peak A_u",
    ));
    c.push(src(
        s("white-noise/mcfb_over_groundhook_a_u"),
        "… MCFB almost as low",
        FIG88,
        (B7, Compare(Down)),
        "peak A_u",
    ));
    // The road at 120 and 50 km/h, Figs. 8.9–8.11.
    c.push(src(
        s("road-120/skyhook_over_mcfb_z_s"),
        "120 km/h: skyhook and MCFB give almost the same z_s",
        FIG89,
        (B4, Ratio(1.0)),
        "peak. Why partly: skyhook runs at the source's 1650 N·s/m, not at a gain matched on this road; the peak of one realisation of our ISO 8608 road (the source's realisation and level differ)",
    ));
    c.push(src(
        s("road-120/groundhook_over_mcfb_z_s"),
        "… lower than groundhook's",
        FIG89,
        (B9, Compare(Up)),
        "peak",
    ));
    c.push(src(
        s("road-120/skyhook_over_mcfb_z_u"),
        "120 km/h: all controllers give similar z_u (skyhook)",
        FIG89,
        (B6, Ratio(1.0)),
        "peak",
    ));
    c.push(src(s("road-120/groundhook_over_mcfb_z_u"), "… (groundhook)", FIG89, (B6, Ratio(1.0)), "peak"));
    c.push(src(
        s("road-120/skyhook_a_u_rank"),
        "120 km/h: skyhook gives the highest A_u peak",
        FIG89,
        (B11, Rank(Up)),
        "skyhook / the higher of MCFB and groundhook",
    ));
    c.push(src(
        s("road-120/groundhook_a_s_rank"),
        "… groundhook the highest A_s peak",
        FIG89,
        (B11, Rank(Up)),
        "groundhook / the higher of MCFB and skyhook. Why not: on our road MCFB's A_s peak is the highest ({suspension/road-120/mcfb_over_skyhook_a_s} × skyhook's); open: not explained by a model difference we know (the source's road realisation and level differ)",
    ));
    c.push(src(
        s("road-120/mcfb_over_skyhook_a_s"),
        "120 km/h: MCFB attenuates A_s nearly as much as skyhook",
        FIG89,
        (B7, Compare(Down)),
        "peak. Why partly: the same MCFB A_s peak as in the row above (open)",
    ));
    c.push(src(
        s("road-120/mcfb_over_groundhook_a_u"),
        "… and A_u nearly as much as groundhook",
        FIG89,
        (B7, Compare(Down)),
        "peak",
    ));
    for (v, cite) in
        [(50, "§8.4.2, Fig. 8.10 (p. 101), l.2649–2690"), (120, "§8.4.2, Fig. 8.11 (p. 102), l.2692–2701")]
    {
        c.push(src(s(&format!("road-{v}/mcfb_deflection_rank")), format!("{v} km/h: MCFB has the lowest suspension deflection"), cite, (B11, Rank(Down)), "peak, MCFB / the lower of skyhook and groundhook; the source's bar values are not comparable (its road realisation and level differ)"));
    }
    // Robustness, Figs. 8.12–8.13.
    c.push(src(
        s("robustness/mcfb_deflection_not_lowest"),
        "as m_s varies from 0.25 to 2 times nominal, MCFB keeps the suspension deflection lowest",
        ROB,
        (B9, crate::bands::Test::Failures),
        "Q6 over the m_s points of B11 on peak deflection against skyhook and groundhook",
    ));
    c.push(src(
        s("robustness/mcfb_sprung_not_as_skyhook"),
        "… and matches skyhook on the sprung mass at every m_s",
        ROB,
        (B9, crate::bands::Test::Failures),
        "Q6 of B7 on peak A_s, MCFB / skyhook. Why not: the nominal car already fails it on this road (120 km/h, {suspension/road-120/mcfb_over_skyhook_a_s} × skyhook's peak A_s), so the heavier and lighter cars near nominal do too; open, as above",
    ));
    c.push(src(
        s("robustness/mcfb_unsprung_not_as_groundhook"),
        "… and groundhook on the unsprung mass",
        ROB,
        (B9, crate::bands::Test::Failures),
        "Q6 of B7 on peak A_u, MCFB / groundhook",
    ));
    c.push(src(
        s("robustness/mcfb_force_growth"),
        "MCFB's robustness costs larger damping forces as m_s grows",
        ROB,
        (B9, Compare(Up)),
        "RMS force at 2 m_s / at 0.25 m_s",
    ));
    // The Kalman filter, §8.2 and §11.3.
    for v in SPEEDS {
        c.push(src(s(&format!("kalman-{v}/nrmse_force_vs_true_states")), format!("{v} km/h: a Kalman filter on the sprung accelerometer estimates the states accurately enough for MCFB"), "§8.2, l.2409–2413; §11.3, l.3743–3747", (B5, Nrmse), "MCFB force on Kalman estimates against on true states (Q2); the source reports no Kalman result"));
    }
    // Our own findings.
    c.push(own(
        s("skyhook_active_gain"),
        "active (unclipped) skyhook gain the same criterion gives on the exact curves, N·s/m",
        "the source clips skyhook (§8.4, l.2546–2553); the unclipped law is linear, so its gain is deterministic",
    ));
    c.push(own(s("groundhook_active_gain"), "active (unclipped) groundhook gain, N·s/m", "as above"));
    for tag in ["white-noise", "road-100"] {
        for (q, what) in [
            ("skyhook_comfort_over_passive", "skyhook W_k-weighted RMS A_s / passive car's"),
            ("skyhook_tire_over_passive", "skyhook RMS tire load / passive car's"),
            ("groundhook_comfort_over_passive", "groundhook W_k-weighted RMS A_s / passive car's"),
            ("groundhook_tire_over_passive", "groundhook RMS tire load / passive car's"),
            ("mcfb_zs_over_passive", "MCFB RMS z_s / passive car's"),
            ("mcfb_tire_over_passive", "MCFB RMS tire load / passive car's"),
            (
                "mcfb_deflection_over_lowest_other",
                "MCFB RMS deflection / lowest of passive, CFB, skyhook, groundhook",
            ),
        ] {
            c.push(own(s(&format!("{tag}/{q}")), format!("{tag}: {what}"), "W_k comfort, tire load and RMS against the passive car are our metrics; the source grades transmissibility peaks (rows above)"));
        }
    }
    c.push(own(s("f1"), "body-bounce frequency, Hz", "no value printed"));
    c.push(own(s("f2"), "wheel-hop frequency, Hz", "no value printed"));
}
