//! Rows of the engineering outputs of the 5-story base-isolated RTHS (issue 34 item 4): the one
//! statement of the source they can grade (§2.3, the drift concentrated in the isolation layer)
//! and, as our own findings, the energy balance, base shear, roof spectra and accelerations over
//! the height under 30 % Kobe. The source states no energy balance, base shear, floor spectrum or
//! acceleration above the isolation layer for its buildings: its ch. 9 figures show the isolation
//! layer (Figs. 9.9–9.17, p. 125–133), and the rows of those figures are in `adaptive.rs`.

use rild_studies::engineering::QUOTED_PERIODS_S;

use crate::bands::Band::B9;
use crate::bands::Dir::Up;
use crate::bands::Test::Compare;
use crate::claim::{Claim, own, src};

/// The base-isolated runs the engineering rows read: those of the quick report too
/// (passive-off runs in the full report only).
pub(crate) const ENGINEERING_CONTROLLERS: [&str; 5] =
    ["noncausal", "cfb", "adaptive-vd", "adaptive-ad", "passive-on"];

/// Why these numbers carry no verdict.
const OURS: &str = "the source states no energy balance, base shear, floor spectrum or acceleration above the isolation layer of its buildings (its ch. 9 figures show the isolation layer); issue 34's outputs, summary.json `energy`, `base_shear`, `floor_spectra`, `envelopes`";

pub(super) fn base_isolated(c: &mut Vec<Claim>) {
    let b = |q: &str| format!("base-isolated/{q}");
    for (rec, record) in [("hachinohe", "50 % Hachinohe"), ("kobe", "30 % Kobe")] {
        c.push(src(
            b(&format!("{rec}/noncausal/isolation_drift_over_rest")),
            format!("{record}: base isolation puts most of the inter-story drift in the isolation layer"),
            "§2.3, p. 6, l.627–630",
            (B9, Compare(Up)),
            "ideal RILD in the isolation story; its peak drift over the sum of the five stories' above it (\"most\": more than all the others together; their peaks fall at different times, so the sum overstates them). A statement of the literature review (it cites [13, 14]), not a result of the source",
        ));
    }
    let k = |q: &str| b(&format!("kobe/{q}"));
    for ctl in ENGINEERING_CONTROLLERS {
        let who = if ctl == "noncausal" { "ideal RILD" } else { ctl };
        let row =
            |q: &str, what: &str| own(k(&format!("{ctl}/{q}")), format!("30 % Kobe, {who}: {what}"), OURS);
        c.push(row("energy_input_j", "relative input energy, J"));
        c.push(row("device_energy_share", "energy the damper dissipated / input energy"));
        c.push(row("inherent_energy_share", "energy of the building's own damping / input energy"));
        c.push(row("energy_balance_error", "relative energy balance error (docs/theory.md §12 bounds it)"));
        if ctl != "noncausal" {
            c.push(row(
                "coupling_energy_share",
                "energy the RTHS interface added to the numerical building / input energy (a lagging actuator adds, a leading one removes)",
            ));
        }
        c.push(row("base_shear_coefficient", "peak base shear / weight"));
        for t in QUOTED_PERIODS_S {
            c.push(row(
                &format!("roof_psa_{t}s"),
                &format!("roof pseudo-acceleration at {t} s (the scenario's 5 % damping), m/s²"),
            ));
        }
        c.push(row("roof_peak_accel", "peak absolute roof acceleration, m/s²"));
    }
    for law in ["adaptive-vd", "adaptive-ad"] {
        c.push(own(
            k(&format!("{law}/roof_accel_over_passive_on")),
            format!("30 % Kobe: {law} / passive-on peak roof acceleration"),
            format!("§9.5.2's \"much lower acceleration\" than passive-on is graded at the isolation layer, where Fig. 9.17 shows it ({{base-isolated/kobe/{law}/accel_over_passive_on}}); the roof is ours"),
        ));
        c.push(own(
            k(&format!("{law}/max_floor_accel_ratio_over_passive_on")),
            format!("30 % Kobe: largest over the six floors of {law} / passive-on peak floor acceleration"),
            "as above: whether the isolation layer's reading holds over the height",
        ));
        c.push(own(
            k(&format!("cfb/roof_accel_over_{law}")),
            format!("30 % Kobe: CFB / {law} peak roof acceleration"),
            format!("§9.5.1.1's \"high acceleration peaks\" of CFB are graded at the isolation layer ({{base-isolated/kobe/{law}/accel_over_cfb}}: the law over CFB); the roof is ours"),
        ));
    }
}
