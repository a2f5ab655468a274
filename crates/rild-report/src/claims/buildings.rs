//! Rows of the modal analyses, the shake-table specimen (ch. 6), the prototype's shake-table
//! RTHS (ch. 7 §7.4) and its numerical calibration (ch. 7 §7.2).

use crate::bands::Band::{B0, B2, B3, B4, B5, B6, B8, B9, B13, B14};
use crate::bands::Dir::{Down, Up};
use crate::bands::Test::{Compare, Difference, Failures, InPhase, Mac, Nrmse, Printed, Ratio, Skew};
use crate::claim::{Claim, own, setting, src};

/// A printed value with `digits` decimals: half a unit of the last one.
fn printed(value: f64, decimals: i32) -> crate::bands::Test {
    Printed { value, half_unit: 0.5 * 10f64.powi(-decimals) }
}

#[allow(clippy::too_many_lines, reason = "one table of printed values")]
pub(super) fn modal(c: &mut Vec<Claim>) {
    const IFB: &str = "§9.4, p. 117–119, l.3080–3088";
    const WHOLE: &str = "§9.4, p. 119, l.3088–3091";
    const PROTO: &str = "§7.1.2, p. 68–69, l.2063–2077";
    const FIVE: &str = "§9.4, p. 117, l.3046–3050";
    for (n, (f, z)) in
        [(0.25, 4.97), (3.16, 3.17), (5.94, 5.07)].into_iter().enumerate().map(|(j, v)| (j + 1, v))
    {
        c.push(src(
            format!("modal/base-isolated-5story/f{n}"),
            format!("5-story building: mode {n} at {f} Hz"),
            FIVE,
            (B2, printed(f, 2)),
            "printed to two decimals",
        ));
        c.push(setting(
            format!("modal/base-isolated-5story/zeta{n}"),
            format!("5-story building without the damper: {z} % damping in mode {n}"),
            FIVE,
            (B2, printed(z, 2)),
            "a calibration: Table 9.1's damping column as printed gives {modal/base-isolated-5story-printed/zeta1} in mode 1 (our own finding below), so our fixture multiplies the whole column by the round factor 3 (fixtures/structures/base-isolated-5story.ron; one uniform factor cannot fit the three modes, whose own factors are 3.02, 2.84 and 2.96), which gives {modal/base-isolated-5story/zeta1}, {modal/base-isolated-5story/zeta2} and {modal/base-isolated-5story/zeta3}: mode 1 falls 0.006 points short of the printed 4.97 %, a choice of ours, not a defect",
        ));
    }
    c.push(own(
        "modal/base-isolated-5story-printed/zeta1",
        "mode-1 damping of Table 9.1's damping column as printed (p. 118, l.3057–3067), %",
        "the source does not notice that its printed column gives about 1.7 %, not 4.97 %; we ship both variants",
    ));
    c.push(src(
        "modal/14story-superstructure/f1",
        "14-story superstructure alone, fixed base: 4.81 Hz",
        IFB,
        (B2, printed(4.81, 2)),
        "printed to two decimals",
    ));
    c.push(setting(
        "modal/14story-superstructure/zeta1",
        "… with 3 % damping in that mode (chosen)",
        IFB,
        (B2, printed(3.0, 0)),
        "the source chose the damping for this ratio",
    ));
    c.push(src(
        "modal/14story-isolated-superstructure/f1",
        "superstructure on the isolation story: 0.3 Hz",
        IFB,
        (B2, printed(0.3, 1)),
        "printed to one decimal",
    ));
    c.push(setting(
        "modal/14story-isolated-superstructure/zeta1",
        "… with 5 % damping (the isolation damping is chosen for it)",
        IFB,
        (B2, printed(5.0, 0)),
        "a choice of the source",
    ));
    c.push(src(
        "modal/14story-substructure/f1",
        "substructure below the isolation story: 1.02 Hz",
        IFB,
        (B2, printed(1.02, 2)),
        "printed to two decimals",
    ));
    c.push(setting(
        "modal/14story-substructure/zeta1",
        "… with 3 % damping (chosen)",
        IFB,
        (B2, printed(3.0, 0)),
        "a choice of the source",
    ));
    let whole =
        [(0.29, 5.0, 0), (1.05, 3.9, 1), (2.93, 9.64, 2), (4.95, 16.0, 0), (6.92, 5.63, 2), (7.26, 22.4, 1)];
    for (j, (f, z, zd)) in whole.into_iter().enumerate() {
        let n = j + 1;
        let damping_note = if n >= 5 {
            "the source's two ratios of modes 5 and 6, paired the other way: our 6.92 Hz mode ({modal/inter-story-isolated-14story/f5}) has {modal/inter-story-isolated-14story/zeta5} and our 7.26 Hz mode ({modal/inter-story-isolated-14story/f6}) {modal/inter-story-isolated-14story/zeta6}, each the other mode's printed ratio to its digits; in our model (the printed masses, stiffnesses and damping) the 7.26 Hz mode is the one whose largest story drift is across the isolation story (isolation drift over the largest story drift: {modal/inter-story-isolated-14story/isolation_drift_share6} against {modal/inter-story-isolated-14story/isolation_drift_share5} for the 6.92 Hz mode, our own findings below), which l.3091–3093 gives as the reason for mode 5's low ratio, so the source's list most likely swaps the two ratios (our ratios are those of the damped modes, matched to the undamped ones by ascending |λ|)"
        } else {
            "printed; the source does not say how it extracts the ratios of this non-classically damped model (our modal analysis: complex modes)"
        };
        c.push(src(
            format!("modal/inter-story-isolated-14story/f{n}"),
            format!("whole 14-story building, no supplemental damping: mode {n} at {f} Hz"),
            WHOLE,
            (B2, printed(f, 2)),
            "printed to two decimals; §7.1.2 (l.2065–2066) prints 1.04, 4.89 and 6.89 Hz for modes 2, 4 and 5 of the same model, an inconsistency of the source",
        ));
        c.push(src(
            format!("modal/inter-story-isolated-14story/zeta{n}"),
            format!("… with {z} % damping in mode {n}"),
            WHOLE,
            (B2, printed(z, zd)),
            damping_note,
        ));
    }
    for n in [5, 6] {
        c.push(own(
            format!("modal/inter-story-isolated-14story/isolation_drift_share{n}"),
            format!("whole 14-story building: mode {n}'s drift across the isolation story over its largest story drift"),
            "shows which of modes 5 and 6 moves the isolation layer (the pairing of the damping rows above)",
        ));
    }
    c.push(src(
        "modal/isolated-specimen-sdof/f1",
        "specimen with locked braces: a 5 t SDOF at 0.25 Hz",
        "§6.1.1, p. 56, l.1809–1819",
        (B2, printed(0.25, 2)),
        "printed to two decimals",
    ));
    c.push(setting(
        "modal/isolated-specimen-sdof/zeta1",
        "specimen: 2.4 % damping without the supplemental damper",
        "§7.1.2, p. 68, l.2071–2074",
        (B2, printed(2.4, 1)),
        "an input of our fixture",
    ));
    c.push(setting("modal/damping-comparison-sdof/f1", "the chapter-4 SDOF: 5 t at 0.25 Hz", "§4.2, l.1272–1274", (B2, printed(0.25, 2)), "the source's printed ηk = 4910 N/m and c = 3134 N·s/m imply 0.2494 Hz; our fixture is exactly 0.25 Hz"));
    for (j, (f, z, zd)) in
        [(0.24, 2.23, 2), (0.83, 2.80, 2), (2.32, 7.74, 2), (3.88, 12.9, 1), (5.49, 18.1, 1)]
            .into_iter()
            .enumerate()
    {
        let n = j + 1;
        c.push(src(
            format!("modal/inter-story-prototype-10dof/f{n}"),
            format!("10-DOF prototype: mode {n} at {f} Hz"),
            PROTO,
            (B2, printed(f, 2)),
            "printed to two decimals; our fixture is Table 7.1 as printed (p. 70, l.2079–2092) and its undamped modes are ours; the same model's damping ratios agree with the printed ones to their digits (rows below), so the model is the table's and the printed frequencies of modes 2–5 (0.83, 2.32, 3.88, 5.49 Hz) do not follow from it ({modal/inter-story-prototype-10dof/f2}, {modal/inter-story-prototype-10dof/f3}, {modal/inter-story-prototype-10dof/f4}, {modal/inter-story-prototype-10dof/f5}): an inconsistency of the source, largest in mode 4",
        ));
        c.push(src(
            format!("modal/inter-story-prototype-10dof/zeta{n}"),
            format!("… with {z} % damping in mode {n} (20.0 kN·s/m per substructure story)"),
            PROTO,
            (B2, printed(z, zd)),
            "printed; extraction method not stated (ours: complex modes)",
        ));
    }
    c.push(own(
        "modal/quarter-car/f1",
        "quarter car: body-bounce frequency, Hz",
        "Fig. 8.7 marks the modes but prints no value",
    ));
    c.push(own("modal/quarter-car/f2", "quarter car: wheel-hop frequency, Hz", "as above"));
}

#[allow(clippy::too_many_lines, reason = "one table of the chapter's statements")]
pub(super) fn specimen(c: &mut Vec<Claim>) {
    const H: &str = "§6.2.1, Fig. 6.4 (p. 62), l.1928–1938";
    const K: &str = "§6.2.1, Fig. 6.5 (p. 63), l.1942–1961";
    const LOOPS: &str = "§6.2.2, Fig. 6.6 (p. 65), l.1969–1977";
    let p = |q: &str| format!("shake-table-specimen/{q}");
    c.push(src(
        p("eta-0.6/hachinohe/cfb/drift_over_ideal"),
        "50 % Hachinohe: the causal (CFB) displacement agrees very well with the noncausal one (peaks)",
        H,
        (B4, Ratio(1.0)),
        "Q1. The filter first, then the loop: CFB with its force exact gives {shake-table-specimen/eta-0.6/hachinohe/cfb-ideal-force/drift_over_ideal} (the filter's causality alone) and the run is {shake-table-specimen/eta-0.6/hachinohe/cfb/drift_over_cfb_ideal_force} of that (the damper's passivity and 48.9 N floor, the table)",
    ));
    c.push(src(
        p("eta-0.6/hachinohe/cfb/nrmse_drift"),
        "… (whole history)",
        H,
        (B4, Nrmse),
        "Q2; CFB with its force exact already has {shake-table-specimen/eta-0.6/hachinohe/cfb-ideal-force/nrmse_drift}, the damper and the table add the rest",
    ));
    c.push(src(
        p("eta-0.6/hachinohe/cfb/accel_over_ideal"),
        "50 % Hachinohe: the causal acceleration peaks exceed the noncausal ones",
        H,
        (B9, Compare(Up)),
        "",
    ));
    c.push(src(
        p("eta-0.6/hachinohe/cfb/force_over_ideal"),
        "50 % Hachinohe: the measured force agrees very well with the noncausal force (peaks)",
        H,
        (B4, Ratio(1.0)),
        "Q1. The filter's, not the damper's: CFB with its force exact peaks at {shake-table-specimen/eta-0.6/hachinohe/cfb-ideal-force/force_over_ideal} of ideal RILD's force and the measured peak is {shake-table-specimen/eta-0.6/hachinohe/cfb/force_over_cfb_ideal_force} of that: the damper gives the filter's force, and the filter's force is not the noncausal one",
    ));
    c.push(src(
        p("eta-0.6/hachinohe/cfb/loop_skew"),
        "… and its loop is that of RILD",
        H,
        (B13, InPhase { strict: false }),
        "Q3. The filter's: with its force exact, CFB's loop has skew {shake-table-specimen/eta-0.6/hachinohe/cfb-ideal-force/loop_skew} (Hachinohe has content above f_n, where CFB stiffens, §5.3.2 l.1723–1724); the damper's loop is less skewed than that, not more",
    ));
    c.push(src(p("eta-0.6/hachinohe/passive-off/peak_force_n"), "at 0 V the damper cannot go below about 0.1 kN except at very small velocities", "§6.1.2, p. 60, l.1892–1895", (B3, Ratio(100.0)), "the passive-off run's peak force; an inconsistency of the source: its own Eq. 6.1 (l.1865), the damper model it designs the tracking law with, gives 48.9 N at 0 V, half the text's 0.1 kN, and our damper follows the equation (docs/devices.md §1), so the run's peak is the equation's constant"));
    c.push(src(
        p("eta-0.6/kobe/cfb/drift_over_ideal"),
        "30 % Kobe: the causal displacement resembles the noncausal one closely (peaks)",
        K,
        (B5, Ratio(1.0)),
        "Q1",
    ));
    c.push(src(
        p("eta-0.6/kobe/cfb/nrmse_drift"),
        "… (whole history)",
        K,
        (B5, Nrmse),
        "Q2. Mostly the loop: CFB with its force exact has {shake-table-specimen/eta-0.6/kobe/cfb-ideal-force/nrmse_drift}; the damper (it cannot push with the motion and never goes below Eq. 6.1's 48.9 N) and the table add the rest, and the run's peak drift is {shake-table-specimen/eta-0.6/kobe/cfb/drift_over_cfb_ideal_force} of the filter's",
    ));
    c.push(src(
        p("eta-0.6/kobe/cfb/force_over_ideal"),
        "30 % Kobe: the force resembles the noncausal one closely (peaks)",
        K,
        (B5, Ratio(1.0)),
        "Q1. The filter's: CFB with its force exact peaks at {shake-table-specimen/eta-0.6/kobe/cfb-ideal-force/force_over_ideal} of ideal RILD's force, the measured peak at {shake-table-specimen/eta-0.6/kobe/cfb/force_over_cfb_ideal_force} of that",
    ));
    c.push(src(
        p("eta-0.6/kobe/cfb/accel_over_ideal"),
        "30 % Kobe: the causal acceleration peaks are larger too",
        K,
        (B9, Compare(Up)),
        "",
    ));
    c.push(src(
        p("eta-0.6/cfb_accel_ratio_kobe_minus_hachinohe"),
        "… more so than under Hachinohe (forced response away from f_n)",
        K,
        (B9, Difference(Up)),
        "rule Δ on CFB/ideal peak acceleration. The filter alone shows it: with its force exact CFB gives {shake-table-specimen/eta-0.6/kobe/cfb-ideal-force/accel_over_ideal} under Kobe against {shake-table-specimen/eta-0.6/hachinohe/cfb-ideal-force/accel_over_ideal} under Hachinohe; the runs give {shake-table-specimen/eta-0.6/kobe/cfb/accel_over_ideal} and {shake-table-specimen/eta-0.6/hachinohe/cfb/accel_over_ideal}: the damper and the table flatten the difference",
    ));
    c.push(src(
        p("eta-0.6/kobe/cfb/loop_skew"),
        "30 % Kobe: content above f_n gives a positively skewed loop",
        K,
        (B9, Skew(Up)),
        "Q3",
    ));
    c.push(src(
        p("eta-0.6/cfb_force_nrmse_kobe_minus_hachinohe"),
        "Kobe's loop matches the noncausal one less well than Hachinohe's",
        "§6.2.1, l.1954–1957",
        (B9, Difference(Up)),
        "rule Δ on the force NRMSE against ideal RILD",
    ));
    for eta in ["0.4", "0.6"] {
        c.push(src(
            p(&format!("eta-{eta}/hachinohe/cfb/force_over_passive_on")),
            format!("η = {eta}, 50 % Hachinohe: the causal loop lies inside passive-on's (30 V)"),
            LOOPS,
            (B9, Compare(Down)),
            if eta == "0.4" { "peak force below passive-on's".into() } else { format!("peak force below passive-on's. The response asks for more: ideal RILD's own peak force is {{shake-table-specimen/eta-{eta}/hachinohe/noncausal/peak_force_n}} and CFB's with its force exact {{shake-table-specimen/eta-{eta}/hachinohe/cfb-ideal-force/peak_force_n}}, against passive-on's {{shake-table-specimen/eta-{eta}/hachinohe/passive-on/peak_force_n}} (Eq. 6.1 at 30 V); at η = 0.6 no RILD loop of our specimen under 50 % Hachinohe (peak drift {{shake-table-specimen/eta-{eta}/hachinohe/noncausal/peak_drift_m}} with ideal RILD) fits inside passive-on's, so the source's specimen moved less or its passive-on force was larger: a difference of the specimen model or the record's scale that we cannot pin") },
        ));
        c.push(src(
            p(&format!("eta-{eta}/hachinohe/cfb/force_over_passive_off")),
            format!("η = {eta}, 50 % Hachinohe: … and outside passive-off's (0 V)"),
            LOOPS,
            (B9, Compare(Up)),
            "peak force above passive-off's",
        ));
    }
    let not_ch6 = "chapter 6 runs η = 0.4 only for Fig. 6.6's loops under Hachinohe, no adaptive law, and passive-on/off under Hachinohe only (l.1906, 1969–1977)";
    for rec in ["hachinohe", "kobe"] {
        c.push(own(
            p(&format!("eta-0.4/{rec}/cfb/drift_over_ideal")),
            format!("η = 0.4, {rec}: CFB / ideal peak drift"),
            not_ch6,
        ));
        c.push(own(
            p(&format!("eta-0.4/{rec}/cfb/accel_over_ideal")),
            format!("η = 0.4, {rec}: CFB / ideal peak acceleration"),
            not_ch6,
        ));
        for eta in ["0.4", "0.6"] {
            c.push(own(
                p(&format!("eta-{eta}/{rec}/adaptive-vd/drift_over_ideal")),
                format!("η = {eta}, {rec}: adaptive V-D / ideal peak drift"),
                not_ch6,
            ));
        }
    }
    for eta in ["0.4", "0.6"] {
        c.push(own(
            p(&format!("eta-{eta}/kobe/cfb/force_over_passive_on")),
            format!("η = {eta}, kobe: CFB / passive-on peak force"),
            not_ch6,
        ));
        c.push(own(
            p(&format!("eta-{eta}/kobe/cfb/force_over_passive_off")),
            format!("η = {eta}, kobe: CFB / passive-off peak force"),
            not_ch6,
        ));
        for rec in ["hachinohe", "kobe"] {
            super::decomposition::cfb_ideal_force(c, &p(&format!("eta-{eta}/{rec}")));
            c.push(own(
                p(&format!("eta-{eta}/{rec}/cfb/force_tracking_nrmse_dissipative")),
                format!("η = {eta}, {rec}: CFB's measured against desired force where the desired force is dissipative, NRMSE"),
                "the part of the force tracking a semi-active damper can do at all",
            ));
        }
        c.push(own(p(&format!("eta-{eta}/cfb_nrmse_kobe_minus_hachinohe")), format!("η = {eta}: CFB drift NRMSE, Kobe minus Hachinohe"), "§6.2.1 speaks of the loop (graded above on the force NRMSE) and weakens its word for the displacement from \"very good\" to \"close\"; the drift difference is ours"));
    }
}

#[allow(clippy::too_many_lines, reason = "one table of the section's statements")]
pub(super) fn shake_table_inter_story(c: &mut Vec<Claim>) {
    for rec in ["kobe", "northridge"] {
        const RTHS: &str = "§7.4.1, Figs. 7.4–7.5 (p. 75–76), l.2190–2196";
        const VISC: &str = "§7.4.4, Figs. 7.9–7.10 (p. 81–82), l.2271–2293";
        const PASSIVE: &str = "§7.4.3, Figs. 7.7–7.8 (p. 78–79), l.2253–2263";
        let p = |q: &str| format!("shake-table-inter-story/{rec}/{q}");
        let n = |q: &str| format!("{{shake-table-inter-story/{rec}/{q}}}");
        c.push(src(
            p("cfb/drift_over_ideal"),
            format!("{rec}: the RTHS 10th-story drift matches the noncausal one very well (peaks)"),
            RTHS,
            (B4, Ratio(1.0)),
            "Q1",
        ));
        c.push(src(
            p("cfb/nrmse_drift"),
            format!("{rec}: … (whole history)"),
            RTHS,
            (B4, Nrmse),
            format!(
                "Q2. The filter's causality: CFB with its force exact has {} itself",
                n("cfb-ideal-force/nrmse_drift")
            ),
        ));
        c.push(src(
            p("cfb/accel_over_ideal"),
            format!("{rec}: the 10th-floor acceleration matches very well (peaks)"),
            RTHS,
            (B4, Ratio(1.0)),
            format!("Q1. The filter's causality: CFB with its force exact gives {} (tuned at 0.813 Hz, above the isolated floor's response) and the run is {} of that", n("cfb-ideal-force/accel_over_ideal"), n("cfb/accel_over_cfb_ideal_force")),
        ));
        let force_why = if rec == "kobe" {
            format!(
                "Q1. The damper's capacity: ideal RILD asks {} and CFB with its force exact {}, above the 658.9 N the damper gives at its 50 V limit (Eq. 6.1, l.1865), where the run's peak sits ({})",
                n("noncausal/peak_force_n"),
                n("cfb-ideal-force/peak_force_n"),
                n("cfb/peak_force_n")
            )
        } else {
            format!(
                "Q1. The filter first: CFB with its force exact peaks at {} of ideal RILD's force, and the run at {} of that",
                n("cfb-ideal-force/force_over_ideal"),
                n("cfb/force_over_cfb_ideal_force")
            )
        };
        c.push(src(
            p("cfb/force_over_ideal"),
            format!("{rec}: the damper force matches very well (peaks)"),
            RTHS,
            (B4, Ratio(1.0)),
            force_why,
        ));
        c.push(src(p("cfb-superstructure/skew_minus_cfb"), format!("{rec}: tuned to the superstructure, the loop is more (positively) skewed than tuned to the substructure"), "§7.4.2, Fig. 7.6 (p. 77), l.2216–2228", (B9, Difference(Up)), "rule Δ on the loop skew; the source shows Kobe"));
        c.push(src(
            p("cfb-superstructure/drift_over_ideal"),
            format!("{rec}: … but suppresses the drift similarly"),
            "§7.4.2, l.2228–2232",
            (B6, Ratio(1.0)),
            "Q1",
        ));
        c.push(src(
            p("cfb/force_over_passive_on"),
            format!("{rec}: in the strong motion CFB's force peaks slightly above passive-on's"),
            PASSIVE,
            (B8, Compare(Up)),
            format!("the semi-active voltage limit (50 V, up to 658.9 N by Eq. 6.1) is above passive-on's 30 V ({}), and our response asks for more than passive-on gives: ideal RILD's own peak force is {} and CFB's with its force exact {}, so CFB's cannot be only slightly above passive-on's; the source's response was smaller against its damper (a difference of the prototype, the specimen or the record's scale that we cannot pin)", n("passive-on/peak_force_n"), n("noncausal/peak_force_n"), n("cfb-ideal-force/peak_force_n")),
        ));
        c.push(src(
            p("cfb/drift_over_passive_on"),
            format!("{rec}: CFB suppresses the drift better than passive-on"),
            PASSIVE,
            (B9, Compare(Down)),
            "§11.2 (l.3696–3699) says \"same magnitude\" instead, an inconsistency of the source",
        ));
        c.push(src(
            p("cfb/drift_over_passive_off"),
            format!("{rec}: … and better than passive-off"),
            PASSIVE,
            (B9, Compare(Down)),
            "",
        ));
        c.push(src(
            p("cfb/accel_over_passive_on"),
            format!(
                "{rec}: with the same or slightly larger force, CFB's acceleration is lower than passive-on's"
            ),
            PASSIVE,
            (B9, Compare(Down)),
            "\"for all earthquakes\": both records",
        ));
        c.push(setting(
            p("cfb/drift_over_viscous"),
            format!("{rec}: the viscous coefficient gives CFB's peak 10th-story drift"),
            VISC,
            (B0, Ratio(1.0)),
            "the comparison's calibration; the source's is numerical, ours on the table loop",
        ));
        c.push(src(
            p("cfb/accel_over_viscous"),
            format!("{rec}: at equal drift CFB has lower acceleration than viscous damping"),
            VISC,
            (B9, Compare(Down)),
            "",
        ));
        c.push(src(
            p("cfb/force_over_viscous"),
            format!("{rec}: … and lower force"),
            VISC,
            (B9, Compare(Down)),
            "",
        ));
        c.push(own(
            p("viscous/coefficient"),
            format!("{rec}: the matched viscous coefficient, N·s/m"),
            "the source prints no value",
        ));
        super::decomposition::cfb_ideal_force(c, &format!("shake-table-inter-story/{rec}"));
        c.push(own(
            p("cfb/force_tracking_nrmse_dissipative"),
            format!(
                "{rec}: CFB's measured against desired force where the desired force is dissipative, NRMSE"
            ),
            "the part of the force tracking a semi-active damper can do at all",
        ));
    }
}

pub(super) fn calibration(c: &mut Vec<Claim>) {
    const SCALE: &str = "§7.2, p. 70, l.2097–2112";
    const FIG: &str = "§7.2, Fig. 7.3 (p. 71), l.2119–2139";
    let p = |q: &str| format!("prototype-calibration/{q}");
    c.push(setting(
        p("rild_worst_drift_relative_error"),
        "every record scaled so that ideal RILD (η = 0.4) gives 0.3 m isolation drift",
        SCALE,
        (B0, crate::bands::Test::Deviation),
        "largest |peak − 0.3 m| / 0.3 m; exact for a linear reference",
    ));
    c.push(setting(
        p("viscous_mean_drift"),
        "one viscous coefficient gives 0.3 m on average over the five records other than the long-period one",
        SCALE,
        (B0, Ratio(0.3)),
        "found by bisection",
    ));
    c.push(src(
        p("records_viscous_drift_not_similar"),
        "on the five records other than the long-period one, viscous damping and RILD give similar drifts",
        FIG,
        (B9, Failures),
        "Q6 over the five records of B6 (±20 %) on viscous / RILD peak drift",
    ));
    c.push(src(
        p("records_viscous_force_not_much_higher"),
        "… the viscous damper's forces are much higher",
        FIG,
        (B9, Failures),
        "Q6 over the five records of B10 (≥ 1.25) on viscous / RILD peak force",
    ));
    c.push(src(
        p("records_viscous_accel_not_higher"),
        "… and so its floor-10 accelerations higher",
        FIG,
        (B9, Failures),
        "Q6 over the five records of B9 (≥ 1.01) on viscous / RILD peak floor-10 acceleration",
    ));
    c.push(src(
        p("records_floor9_not_similar"),
        "floor-9 accelerations are similar for both on every record",
        "§7.2, l.2133–2134",
        (B9, Failures),
        "Q6 over the six records of B6 (±20 %) on viscous / RILD peak floor-9 acceleration",
    ));
    c.push(src(
        p("records_rild_accel_not_lower"),
        "overall RILD beats viscous damping: lower floor-10 acceleration on every record",
        "§7.2, l.2119–2139",
        (B9, Failures),
        "Q6 over the six records of B9 (viscous / RILD ≥ 1.01); the long-period one is the substitute record",
    ));
    c.push(own(
        p("viscous_coefficient"),
        "the calibrated viscous coefficient, N·s/m",
        "the source prints no value",
    ));
    c.push(own(
        p("rild_lower_accel_records"),
        "records with ideal RILD's floor-10 acceleration below viscous's (any margin)",
        "the count behind the Q6 row above",
    ));
    c.push(own(
        p("records"),
        "records run",
        "the six of §3.5 (l.1083–1098), Chi-Chi CHY101 N for the missing Sakishima",
    ));
    for n in 1..=3 {
        c.push(src(p(&format!("mode{n}_mac")), format!("the prototype's mode {n} shape is similar to the 15-DOF building's (10th-floor value repeated over floors 10–15)"), "§7.1.2, Fig. 7.2 (p. 69), l.2054–2069", (B14, Mac), "MAC"));
    }
}
