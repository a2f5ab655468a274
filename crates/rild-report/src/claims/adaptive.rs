//! Rows of chapter 9: the 5-story base-isolated RTHS (§9.4–9.5.2), the 14-story inter-story
//! RTHS (§9.5.1.2) and the estimator study (§9.3).

use crate::bands::Band::{B3, B4, B5, B6, B7, B8, B9, B10, B12, B13};
use crate::bands::Dir::{Down, Up};
use crate::bands::Test::{Compare, Deviation, Difference, InPhase, Nrmse, Ratio, Skew};
use crate::claim::{Claim, own, setting, src, unsupported};

const LAWS: [&str; 2] = ["adaptive-vd", "adaptive-ad"];

/// Each semi-active bound and the law whose desired force it clips.
const BOUNDS: [(&str, &str); 3] = [
    ("semi-active-bound-cfb", "cfb"),
    ("semi-active-bound-vd", "adaptive-vd"),
    ("semi-active-bound-ad", "adaptive-ad"),
];

/// How the frequency-tracking rows are read.
const Q4: &str = "Q4: mean |estimate − energy-weighted scalogram frequency| over the 5–95 % Arias window of the ground motion, over the mean weighted frequency there; the argmax-ridge deviation over the whole record is shown below as our own finding";

#[allow(clippy::too_many_lines, reason = "one table")]
pub(super) fn base_isolated(c: &mut Vec<Claim>) {
    const H: &str = "§9.5.1.1, Fig. 9.9 (p. 125), l.3211–3234";
    const HF: &str = "§9.5.1.1, Fig. 9.10 (p. 125), l.3218–3224";
    const K: &str = "§9.5.1.1, Figs. 9.11–9.12 (p. 126), l.3238–3259";
    const SUM: &str = "§9.5.1.1, l.3261–3265; §11.4, l.3777–3781";
    const PASSIVE: &str = "§9.5.2, Fig. 9.17 (p. 133), l.3338–3351";
    const ALL: &str = "ch. 9 intro, l.2814–2816; §11.4, l.3781";
    let b = |q: &str| format!("base-isolated/{q}");
    c.push(src(b("hachinohe/cfb/loop_skew"), "50 % Hachinohe: fixed CFB's loop is positively skewed against the noncausal one (response above f_n)", H, (B9, Skew(Up)), "Q3"));
    c.push(src(
        b("hachinohe/cfb_accel_over_ideal"),
        "… and the slight stiffening raises its acceleration above ideal RILD's",
        H,
        (B9, Compare(Up)),
        "Q1",
    ));
    c.push(src(
        b("kobe/cfb/loop_skew"),
        "30 % Kobe: fixed CFB's loop is skewed (positively) again",
        K,
        (B9, Skew(Up)),
        "Q3",
    ));
    c.push(src(
        b("cfb_skew_kobe_minus_hachinohe"),
        "… even more than under Hachinohe",
        K,
        (B9, Difference(Up)),
        "rule Δ on the skew",
    ));
    c.push(src(
        b("kobe/cfb_accel_over_ideal"),
        "30 % Kobe: fixed CFB has high acceleration peaks against ideal RILD",
        K,
        (B9, Compare(Up)),
        "Q1",
    ));
    c.push(src(b("cfb_accel_ratio_kobe_minus_hachinohe"), "the adaptive laws' benefit is clearer under Kobe: CFB's acceleration excess over ideal is larger there", K, (B9, Difference(Up)), "implied rather than stated: the source says the benefit is \"even clearer\" and CFB's peaks \"high\"; rule Δ"));
    for law in LAWS {
        let q = |rec: &str, what: &str| b(&format!("{rec}/{law}/{what}"));
        let tag = law.trim_start_matches("adaptive-");
        let bound = |rec: &str| format!("base-isolated/{rec}/semi-active-bound-{tag}");
        let h_bound = format!("{{base-isolated/hachinohe/semi-active-bound-cfb/drift_over_bound_{tag}}}");
        c.push(src(q("hachinohe", "drift_over_cfb"), format!("50 % Hachinohe: fixed CFB's drift peak is slightly higher than {law}'s"), H, (B8, Compare(Down)), format!("adaptive / CFB, the estimators' window zero-filled until it is full (our reading of §9.3.3; docs/theory.md §7); the peaks fall at about 4.1 s, just as the window fills, and the hold and grow rows among our findings show the other two settings: none makes the adaptive peak lower. Not the tracking: the run's peak is {{{}}} of its semi-active bound's, and even the bounds (the desired forces without lag) give CFB {h_bound} of {law}'s peak drift; the difference is in the laws' desired forces", q("hachinohe", "drift_over_bound"))));
        c.push(src(
            q("hachinohe", "accel_over_cfb"),
            "… and its acceleration peak too".to_owned(),
            H,
            (B8, Compare(Down)),
            format!(
                "as above; the run's acceleration peak is {{{}}} of its semi-active bound's",
                q("hachinohe", "accel_over_bound")
            ),
        ));
        c.push(src(
            q("hachinohe", "abs_skew_over_cfb"),
            format!("50 % Hachinohe: {law} is more in phase with noncausal RILD than fixed CFB"),
            H,
            (B9, Compare(Down)),
            format!("|skew| of the law / |skew| of CFB (Q3); {law}'s skew is {{{}}} against CFB's {{base-isolated/hachinohe/cfb/loop_skew}} and its lag-free semi-active bound's {{{}/loop_skew}}: the law's estimate, not the tracking", q("hachinohe", "loop_skew"), bound("hachinohe")),
        ));
        c.push(src(q("hachinohe", "scalogram_deviation"), format!("50 % Hachinohe: {law} estimates the response frequency very well against the CWT of the noncausal drift"), HF, (B4, Deviation), format!("{Q4}. The estimator's own deviation, not the loop's: fed the ideal response offline it deviates {{{}}}, and its estimate lags the weighted frequency by {{{}}}: the V-D and A-D estimates average over a 4 s (T_n) window (§9.3) and so trail a frequency that changes within it", q("hachinohe", "offline_scalogram_deviation"), q("hachinohe", "lag_s"))));
        c.push(src(
            q("kobe", "accel_over_cfb"),
            format!("30 % Kobe: {law} has lower acceleration peaks than fixed CFB"),
            K,
            (B9, Compare(Down)),
            "Q1",
        ));
        c.push(src(
            q("kobe", "drift_over_cfb"),
            format!("30 % Kobe: {law} suppresses the drift better than fixed CFB"),
            SUM,
            (B9, Compare(Down)),
            format!("the Kobe paragraph speaks of acceleration; drift is in the chapter's summaries. With this damper no law does much better: the lag-free semi-active bounds give CFB {{base-isolated/kobe/semi-active-bound-cfb/drift_over_bound_{tag}}} of {law}'s peak drift, and the run is {{{}}} of its bound; {law}'s estimate runs {{{}}} above the scalogram's frequency (the Q4 row), which tunes its filter above the response and softens it", q("kobe", "drift_over_bound"), q("kobe", "weighted_bias_hz")),
        ));
        c.push(src(
            q("kobe", "abs_skew_over_cfb"),
            format!("30 % Kobe: {law}'s loop is closer to ideal than CFB's"),
            "§11.4, l.3778–3779",
            (B9, Compare(Down)),
            format!("|skew| ratio; general statement of the conclusions. {law}'s loop leans the other way ({{{}}} against CFB's {{base-isolated/kobe/cfb/loop_skew}}): its estimate runs {{{}}} above the scalogram's frequency (a broadband response's RMS frequency, docs/theory.md §7), so its filter is tuned above the response and acts as a softening stiffness; its lag-free semi-active bound has {{{}/loop_skew}}, so the skew is the law's, not the tracking's", q("kobe", "loop_skew"), q("kobe", "weighted_bias_hz"), bound("kobe")),
        ));
        c.push(src(q("kobe", "scalogram_deviation"), format!("30 % Kobe: {law}'s estimate almost equals the CWT's frequency, above all in the strong motion"), K, (B4, Deviation), format!("Q4; V-D and A-D return the response's RMS frequency (docs/theory.md §7), which Kobe's broadband strong motion (scalogram energy over 0.25–1 Hz) pulls above the energy-weighted mean (bias {{{}}}); fed the ideal response offline the same estimator deviates {{{}}}, so the deviation is the estimator's definition, not the loop's", q("kobe", "weighted_bias_hz"), q("kobe", "offline_scalogram_deviation"))));
        for rec in ["hachinohe", "kobe"] {
            c.push(src(
                q(rec, "nrmse_drift_over_cfb"),
                format!("{rec}: {law} mimics ideal RILD better than fixed CFB"),
                SUM,
                (B9, Compare(Down)),
                format!("drift NRMSE against ideal, law / CFB. The laws' desired forces, not the tracking: the lag-free semi-active bounds already rank them so ({{{}/nrmse_drift}} for {law}, {{base-isolated/{rec}/semi-active-bound-cfb/nrmse_drift}} for CFB)", bound(rec)),
            ));
            c.push(src(
                q(rec, "nrmse_accel_over_cfb"),
                format!("{rec}: … in acceleration too"),
                SUM,
                (B9, Compare(Down)),
                "acceleration NRMSE against ideal (the floor above the isolation story), law / CFB",
            ));
            c.push(src(
                q(rec, "drift_over_ideal"),
                format!("{rec}: {law}'s RTHS drift compares well with the noncausal simulation"),
                ALL,
                (B5, Ratio(1.0)),
                format!("Q1. The damper and the law, not the tracking: {law}'s lag-free semi-active bound gives {{{}/drift_over_ideal}} and the run is {{{}}} of it", bound(rec), q(rec, "drift_over_bound")),
            ));
            c.push(src(
                q(rec, "nrmse_drift"),
                format!("{rec}: … (whole history)"),
                ALL,
                (B5, Nrmse),
                format!(
                    "Q2; the lag-free semi-active bound has {{{}/nrmse_drift}}: the tracking adds little",
                    bound(rec)
                ),
            ));
        }
        c.push(src(
            q("kobe", "drift_over_passive_on"),
            format!("30 % Kobe: {law} suppresses the drift as effectively as passive-on (0.7 A)"),
            PASSIVE,
            (B7, Compare(Down)),
            "one-sided",
        ));
        c.push(src(
            q("kobe", "accel_over_passive_on"),
            "30 % Kobe: … with much lower acceleration".to_owned(),
            PASSIVE,
            (B10, Compare(Down)),
            "",
        ));
        c.push(setting(
            b(&format!("kobe/passive-on/force_over_{law}")),
            format!("30 % Kobe: passive-on at 0.7 A gives about the force level of {law}"),
            "§9.5.2, p. 132, l.3338–3345",
            (B6, Ratio(1.0)),
            "the source's choice of 0.7 A",
        ));
        for rec in ["hachinohe", "kobe"] {
            c.push(own(
                q(rec, "lag_s"),
                format!("{rec}: {law}'s lag behind the weighted scalogram frequency, s"),
                "Q4 shows the lag without a verdict",
            ));
            c.push(own(q(rec, "offline_scalogram_deviation"), format!("{rec}: {law}'s estimator fed the ideal response offline, Q4 deviation"), "what the estimator gives without the loop: the part of the deviation the estimator itself makes"));
            for warm_up in ["hold", "grow"] {
                let variant = format!("{law}-{warm_up}");
                let how = if warm_up == "hold" {
                    "holding the nominal frequency until its window is full"
                } else {
                    "growing its window from the first sample"
                };
                c.push(own(b(&format!("{rec}/{variant}/drift_over_cfb")), format!("{rec}: {law} {how} (not the default zero-filled window): drift peak / CFB's"), "issue 32 item a: the warm-up setting the source does not state; the default row above is graded"));
                c.push(own(
                    b(&format!("{rec}/{variant}/accel_over_cfb")),
                    format!("{rec}: … acceleration peak / CFB's"),
                    "as above",
                ));
            }
            c.push(own(q(rec, "ridge_deviation_hz"), format!("{rec}: {law}'s mean |estimate − argmax CWT ridge| over the whole record, Hz"), "our metric (issue 32 item b): the ridge jumps between bands and the whole record includes the quiet parts; the source reads the bright band during the strong motion"));
            c.push(own(
                q(rec, "loop_skew"),
                format!("{rec}: {law}'s loop skew"),
                "the source compares the skew with CFB's (graded above); an absolute bound is ours",
            ));
        }
        c.push(own(
            q("hachinohe", "drift_over_passive_on"),
            format!("50 % Hachinohe: {law} / passive-on peak drift"),
            "the source compares with passive-on under 30 % Kobe only (§9.5.2)",
        ));
        c.push(own(
            q("hachinohe", "accel_over_passive_on"),
            format!("50 % Hachinohe: {law} / passive-on peak acceleration"),
            "as above",
        ));
    }
    c.push(src(
        b("kobe/cfb/force_tracking_nrmse"),
        "30 % Kobe, CFB at 1.57 rad/s: the 200 kN damper's measured force tracks the desired one very well",
        "§9.4.1, Fig. 9.7 (p. 122), l.3132–3141",
        (B4, Nrmse),
        "Q2 on measured against desired force. Mostly the damper's passivity: for part of each cycle CFB's desired force pushes with the motion, which a semi-active damper cannot do; the lag-free semi-active bound, clipped to what the damper can give, already has {base-isolated/kobe/semi-active-bound-cfb/force_tracking_nrmse}, and where the desired force is dissipative the run tracks it within {base-isolated/kobe/cfb/force_tracking_nrmse_dissipative}. A model difference too: our tracking law is the lag-aware one (the scenario's choice, issue 12), not the source's over-driven back-driven clipped law (l.3132–3134), and our damper is representative (its 14 kN off-state yield against the source's 18 kN residual force, l.3140–3141)",
    ));
    for rec in ["hachinohe", "kobe"] {
        super::decomposition::cfb_ideal_force(c, &b(rec));
        super::decomposition::bounds(c, &b(rec), &BOUNDS);
        for law in ["cfb", "adaptive-vd", "adaptive-ad"] {
            c.push(own(
                b(&format!("{rec}/{law}/force_tracking_nrmse_dissipative")),
                format!("{rec}: {law}'s measured against desired force where the desired force is dissipative, NRMSE"),
                "the part of the force tracking a semi-active damper can do at all",
            ));
        }
        for law in LAWS {
            c.push(own(
                b(&format!("{rec}/{law}/weighted_bias_hz")),
                format!("{rec}: {law}'s mean estimate − energy-weighted scalogram frequency over the strong motion, Hz"),
                "the sign of Q4's deviation: above (positive) or below the scalogram",
            ));
        }
    }
}

pub(super) fn inter_story(c: &mut Vec<Claim>) {
    const H: &str = "§9.5.1.2, Fig. 9.13 (p. 128), l.3285–3298";
    const HF: &str = "§9.5.1.2, Fig. 9.14 (p. 129), l.3286–3293";
    const LP: &str = "§9.5.1.2, Fig. 9.15 (p. 130), l.3313–3320";
    const SAT: &str = "substitute record (Chi-Chi CHY101 N for Sakishima), scaled so that ideal RILD's peak force across story 10 is 80 % of the twenty dampers' 4 MN (3.2 MN), so the rows measure control, not saturation";
    let p = |q: &str| format!("inter-story/{q}");
    for law in LAWS {
        let tag = law.trim_start_matches("adaptive-");
        c.push(src(
            p(&format!("hachinohe/{law}/drift_over_cfb")),
            format!("20 % Hachinohe: {law} and fixed CFB perform similarly (drift)"),
            H,
            (B6, Ratio(1.0)),
            "Q1",
        ));
        c.push(src(
            p(&format!("hachinohe/{law}/accel_over_cfb")),
            "… (acceleration)".to_owned(),
            H,
            (B6, Ratio(1.0)),
            "Q1",
        ));
        c.push(src(
            p(&format!("hachinohe/{law}/scalogram_deviation")),
            format!("20 % Hachinohe: {law}'s dominant frequency matches the CWT well"),
            HF,
            (B5, Deviation),
            format!("{Q4}. The estimator's own deviation, not the loop's: fed the ideal response offline it deviates {{inter-story/hachinohe/{law}/offline_scalogram_deviation}}, and it lags the weighted frequency by {{inter-story/hachinohe/{law}/lag_s}} (a 4 s window, §9.3)"),
        ));
        c.push(own(
            p(&format!("hachinohe/{law}/lag_s")),
            format!("20 % Hachinohe: {law}'s lag behind the weighted scalogram frequency, s"),
            "Q4 shows the lag without a verdict",
        ));
        c.push(own(
            p(&format!("hachinohe/{law}/ridge_deviation_hz")),
            format!("20 % Hachinohe: {law}'s mean |estimate − argmax ridge|, whole record, Hz"),
            "our metric (issue 32 items b and g)",
        ));
        c.push(src(
            p(&format!("long-period/cfb/drift_over_{law}")),
            format!("long-period record: fixed CFB's drift is much higher than {law}'s"),
            LP,
            (B10, Compare(Up)),
            format!("{SAT}. The damper's passivity takes away most of CFB's disadvantage: with its force exact, CFB's peak drift would be {{inter-story/long-period/cfb-ideal-force/drift_over_ideal}} of ideal RILD's (the record's content lies far below the 1.02 Hz tuning, where CFB is a negative stiffness: loop skew {{inter-story/long-period/cfb-ideal-force/loop_skew}}); the dampers cannot give the part of that force that pushes with the motion, so CFB's lag-free semi-active bound is only {{inter-story/long-period/semi-active-bound-cfb/drift_over_bound_{tag}}} of {law}'s bound, and the run's ratio follows it"),
        ));
        c.push(src(
            p(&format!("long-period/{law}/accel_over_cfb")),
            format!("long-period record: fixed CFB's acceleration peaks are slightly higher than {law}'s"),
            LP,
            (B8, Compare(Down)),
            format!("Q1, floor 10 (above the isolation story; Fig. 9.15 shows the isolation layer). {SAT}"),
        ));
        c.push(src(
            p(&format!("long-period/{law}/loop_skew")),
            format!("long-period record: {law}'s loop is in phase, matching ideal RILD"),
            LP,
            (B13, InPhase { strict: false }),
            format!("{SAT}. Not the tracking: {law}'s lag-free semi-active bound has skew {{inter-story/long-period/semi-active-bound-{tag}/loop_skew}} and the run's peak drift is {{inter-story/long-period/{law}/drift_over_bound}} of the bound's; the estimate runs {{inter-story/long-period/{law}/weighted_bias_hz}} above the scalogram's frequency (a broadband response's RMS frequency, docs/theory.md §7), so the filter is tuned above the response and softens it"),
        ));
    }
    c.push(src(
        p("hachinohe/cfb/loop_skew"),
        "20 % Hachinohe: the superstructure content makes CFB's loop slightly negatively skewed",
        "§9.5.1.2, l.3293–3298",
        (B8, Skew(Down)),
        "Q3. The sign is the source's, the size the filter's: with its force exact, CFB tuned at the substructure's 1.02 Hz has skew {inter-story/hachinohe/cfb-ideal-force/loop_skew} under the 0.3 Hz superstructure response; the dampers give only the part of that force that opposes the motion, which brings the lag-free semi-active bound to {inter-story/hachinohe/semi-active-bound-cfb/loop_skew} and the run to this; \"slightly\" (B8: down to −0.10) would need less softening than this building and record give",
    ));
    c.push(src(
        p("long-period/cfb/accel_over_ideal"),
        "long-period record: fixed CFB's acceleration peaks are slightly higher than the noncausal simulation's",
        LP,
        (B8, Compare(Up)),
        format!("Q1, floor 10. {SAT}. The filter's part: with its force exact CFB gives {{inter-story/long-period/cfb-ideal-force/accel_over_ideal}}"),
    ));
    c.push(src(
        p("long-period/cfb/loop_skew"),
        "long-period record: fixed CFB's loop is negatively skewed (softer, more drift)",
        LP,
        (B9, Skew(Down)),
        SAT,
    ));
    for rec in ["hachinohe", "long-period"] {
        super::decomposition::bounds(c, &p(rec), &BOUNDS);
        super::decomposition::cfb_ideal_force(c, &p(rec));
    }
    c.push(unsupported(
        p("long-period/noncausal/peak_drift_m"),
        "75 % Sakishima (2011), a 500 s record shown over 150–300 s",
        "§9.5.1.2, l.3300–3311",
        "the record is not public; Chi-Chi CHY101 N stands in, scaled by us (shown: its ideal peak drift, m)",
    ));
    for (n, f) in [(1, 0.3), (2, 1.0)] {
        c.push(src(p(&format!("hachinohe/noncausal/scalogram_band{n}_hz")), format!("20 % Hachinohe: the CWT of the noncausal drift has a main band around {f} Hz"), HF, (B3, Ratio(f)), if n == 1 { "the two largest peaks over frequency of the scalogram energy integrated over the record, ascending. Open, no model difference found: the building's first mode is at {modal/inter-story-isolated-14story/f1} and ideal RILD adds no stiffness, and the second band ({inter-story/hachinohe/noncausal/scalogram_band2_hz}) is the source's 1.0 Hz; our first band is the peak of the energy integrated over the whole record, the source's is read off Fig. 9.14 by eye" } else { "the two largest peaks over frequency of the scalogram energy integrated over the record, ascending" }));
    }
}

pub(super) fn estimators(c: &mut Vec<Claim>) {
    const RATE: &str = "§9.3.1, Figs. 9.3–9.4 (p. 113–115), l.2985–3003";
    const RANGE: &str = "§9.3.2, Fig. 9.5 (p. 116), l.3010–3024";
    const METRIC: &str = "Q4's deviation (from the energy-weighted scalogram frequency over the 5–95 % Arias window), here relative to the fundamental frequency, the one frequency every cell shares";
    for (tag, name) in [("vd", "V-D"), ("ad", "A-D")] {
        let p = |q: &str| format!("estimator-sensitivity/{tag}/{q}");
        c.push(src(
            p("rate_spread_relative"),
            format!("{name}: above about 30 Hz the sampling rate has no noticeable influence"),
            RATE,
            (B12, Deviation),
            METRIC,
        ));
        c.push(src(
            p("dev_1hz_over_50hz"),
            format!("{name}: sampling at 1 Hz estimates poorly against 50 Hz"),
            RATE,
            (B10, Compare(Up)),
            "mean |deviation| at 1 Hz / at 50 Hz",
        ));
        c.push(src(
            p("dev_quarter_over_full"),
            format!("{name}: a T_n/4 window biases the estimate against a T_n window"),
            RANGE,
            (B10, Compare(Up)),
            "mean |deviation| at T_n/4 / at T_n, 250 Hz",
        ));
        c.push(src(
            p("dev_full_relative"),
            format!("{name}: a T_n window matches the CWT consistently"),
            RANGE,
            (B5, Deviation),
            METRIC,
        ));
        c.push(own(
            p("rate_spread_hz"),
            format!("{name}: spread of the mean |deviation| over 50–1000 Hz, Hz"),
            "absolute; the graded row is relative",
        ));
        c.push(own(
            p("dev_1hz_over_250hz"),
            format!("{name}: mean |deviation| at 1 Hz / at 250 Hz"),
            "the source compares with 50 Hz (graded above)",
        ));
        c.push(own(p("bias_quarter_hz"), format!("{name}: mean bias at T_n/4, Hz"), "our quantity"));
        c.push(own(p("bias_full_hz"), format!("{name}: mean bias at T_n, Hz"), "our quantity"));
    }
}
