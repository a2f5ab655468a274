//! Our own findings that split a causal run's gap to ideal RILD into its parts (issue 32
//! item 3): CFB with its force produced exactly (the filter's causality alone; CFB is linear,
//! so the frequency-domain solution is exact), the semi-active bound (the desired force
//! without lag, clipped to what the damper can give: its passivity and capacity), and the
//! run itself over these (tracking, actuator, table). The graded rows' notes cite them.

use crate::claim::{Claim, own};

/// The CFB-with-ideal-force rows of record prefix `p` (`study/record`).
pub(super) fn cfb_ideal_force(c: &mut Vec<Claim>, p: &str) {
    const WHY: &str = "the filter's causality alone: CFB's force ηk·(all-pass of the drift) applied exactly, no damper, no actuator (frequency domain, continuous all-pass at the fixed CFB's frequency)";
    let rows = [
        ("cfb-ideal-force/drift_over_ideal", "CFB with ideal force / ideal RILD, peak drift", WHY),
        ("cfb-ideal-force/accel_over_ideal", "… peak acceleration", "as above"),
        ("cfb-ideal-force/force_over_ideal", "… peak force", "as above"),
        ("cfb-ideal-force/loop_skew", "CFB with ideal force: loop skew", "as above"),
        ("cfb-ideal-force/nrmse_drift", "CFB with ideal force: drift NRMSE against ideal RILD", "as above"),
        ("cfb-ideal-force/nrmse_force", "CFB with ideal force: force NRMSE against ideal RILD", "as above"),
        (
            "cfb/drift_over_cfb_ideal_force",
            "fixed CFB's run / CFB with ideal force, peak drift",
            "the damper's and the loop's part (passivity, capacity, tracking)",
        ),
        ("cfb/accel_over_cfb_ideal_force", "… peak acceleration", "as above"),
        ("cfb/force_over_cfb_ideal_force", "… peak force", "as above"),
    ];
    for (q, what, why) in rows {
        c.push(own(format!("{p}/{q}"), format!("{}: {what}", record(p)), why));
    }
}

/// The semi-active bound rows of record prefix `p` for the laws in `laws` (`(bound, law)`).
pub(super) fn bounds(c: &mut Vec<Claim>, p: &str, laws: &[(&str, &str)]) {
    let rec = record(p);
    for (bound, of) in laws {
        c.push(own(
            format!("{p}/{bound}/drift_over_ideal"),
            format!("{rec}: {of}'s desired force applied without lag, clipped to what the dampers can give (semi-active bound): peak drift / ideal RILD's"),
            "issue 32 item c: the best any tracking law can do with this force; the gap to 1 is the damper's passivity and capacity (and, for CFB, the filter's causality)",
        ));
        c.push(own(
            format!("{p}/{bound}/accel_over_ideal"),
            format!("{rec}: … peak acceleration / ideal RILD's"),
            "as above",
        ));
        c.push(own(
            format!("{p}/{bound}/loop_skew"),
            format!("{rec}: {of}'s semi-active bound: loop skew"),
            "as above",
        ));
        c.push(own(
            format!("{p}/{bound}/force_tracking_nrmse"),
            format!("{rec}: {of}'s semi-active bound: its force against the desired one, NRMSE"),
            "what passivity and capacity alone cost in force tracking: the bound has no lag",
        ));
        c.push(own(
            format!("{p}/{of}/drift_over_bound"),
            format!("{rec}: {of}'s RTHS peak drift / its semi-active bound's"),
            "the gap to 1 is the tracking's (lag, residual force)",
        ));
        c.push(own(
            format!("{p}/{of}/accel_over_bound"),
            format!("{rec}: … peak acceleration / its bound's"),
            "as above",
        ));
    }
    for tag in ["vd", "ad"] {
        c.push(own(
            format!("{p}/semi-active-bound-cfb/drift_over_bound_{tag}"),
            format!("{rec}: CFB's semi-active bound / adaptive-{tag}'s, peak drift"),
            "the laws compared without tracking: what the source's CFB-against-adaptive statements can show with this damper",
        ));
    }
}

/// The record (with its variant folder) in a row's words: the prefix without the study.
fn record(p: &str) -> &str {
    p.split_once('/').map_or(p, |(_, r)| r)
}
