//! Rows of the SDOF chapters: damping types (ch. 4), causal models (ch. 5) and the passive
//! realisation (ch. 10).

use crate::bands::Band::{B0, B1, B2, B4, B5, B6, B8, B9, B10, B11};
use crate::bands::Dir::{Down, Up};
use crate::bands::Test::{Compare, Deviation, Nrmse, Printed, Rank, Ratio, Zero};
use crate::claim::{Claim, own, setting, src, unsupported};

/// The source's ch. 10 values come from ηk = 4910 N/m and ω_n ≈ 1.567 rad/s; our fixture is
/// exactly 0.25 Hz, 0.5 % stiffer.
const NETWORK: &str = "printed to three digits; a model difference, not a failed check: the source's values follow from ηk = 4910 N/m and ω_n = 1.567 rad/s (0.2494 Hz), our fixture is exactly 0.25 Hz (ηk = 4935 N/m), and 2ηk, 2ηk/ω_n and −ηk on it are 0.5 % larger";

pub(super) fn passive(c: &mut Vec<Claim>) {
    const NET: &str = "§10.4, p. 139, l.3518–3523";
    let p = |q: &str| format!("passive/{q}");
    c.push(src(
        p("maxwell_stiffness_n_per_m"),
        "CFB at 1.57 rad/s is a Maxwell element of 9.82 kN/m …",
        NET,
        (B2, Printed { value: 9820.0, half_unit: 5.0 }),
        NETWORK,
    ));
    c.push(src(
        p("maxwell_damping_n_s_per_m"),
        "… and 6.27 kN·s/m …",
        NET,
        (B2, Printed { value: 6270.0, half_unit: 5.0 }),
        NETWORK,
    ));
    c.push(src(
        p("negative_stiffness_n_per_m"),
        "… beside an ideal NSD of −4.91 kN/m",
        NET,
        (B2, Printed { value: -4910.0, half_unit: 5.0 }),
        NETWORK,
    ));
    c.push(src(
        p("template_slope"),
        "the proposed (template) NSD is a linear negative stiffness closely matching the ideal NSD",
        "§10.4, Fig. 10.7 (p. 141), l.3574–3578",
        (B5, Ratio(-4910.0)),
        "slope at the origin against the printed −4.91 kN/m",
    ));
    for (rec, cite) in [
        ("hachinohe", "§10.4, Fig. 10.6 (p. 140), l.3566–3567"),
        ("kobe", "§10.4, Fig. 10.8 (p. 142), l.3588–3596"),
        ("northridge", "§10.4, Fig. 10.9 (p. 143), l.3596–3613"),
    ] {
        let note = if rec == "northridge" {
            "implied: Fig. 10.9 shows the same models, the text discusses only the proposed NSD"
        } else {
            "max |difference| / peak drift"
        };
        c.push(src(
            p(&format!("{rec}/cfb_vs_network")),
            format!("{rec}: CFB and Maxwell + ideal NSD give completely identical responses"),
            cite,
            (B1, Zero),
            note,
        ));
    }
    c.push(src(
        p("hachinohe/template_over_cfb_drift"),
        "Hachinohe: Maxwell + the proposed NSD matches CFB very closely (peak drift)",
        "§10.4, Fig. 10.6 (p. 140), l.3567–3570",
        (B4, Ratio(1.0)),
        "Q1",
    ));
    c.push(src(
        p("hachinohe/template_nrmse"),
        "… (drift history against the ideal NSD's)",
        "§10.4, Fig. 10.6 (p. 140), l.3567–3570",
        (B4, Nrmse),
        "Q2",
    ));
    c.push(src(
        p("hachinohe/template_over_cfb_force"),
        "its force history closely matches CFB's (peak)",
        "§10.4, Fig. 10.7 (p. 141), l.3570–3574",
        (B5, Ratio(1.0)),
        "Q1",
    ));
    c.push(src(
        p("kobe/template_nrmse"),
        "Kobe: the same conclusions; the responses closely match",
        "§10.4, Fig. 10.8 (p. 142), l.3588–3596",
        (B5, Nrmse),
        "Q2",
    ));
    c.push(src(
        p("northridge/template_nrmse"),
        "Northridge: the network still matches CFB acceptably",
        "§10.4, Fig. 10.9 (p. 143), l.3609–3613",
        (B6, Nrmse),
        "Q2",
    ));
    c.push(src(
        p("northridge/template_over_cfb_drift"),
        "… (peak drift)",
        "§10.4, Fig. 10.9 (p. 143), l.3609–3613",
        (B6, Ratio(1.0)),
        "Q1",
    ));
    c.push(own(
        p("template_nrmse_northridge_over_others"),
        "template NRMSE on Northridge / the largest of Hachinohe and Kobe",
        "the source says the NSD loop becomes slightly nonlinear there (l.3596–3609); the factor is ours",
    ));
    for rec in ["hachinohe", "kobe", "northridge"] {
        c.push(own(
            p(&format!("{rec}/template_peak_drift_m")),
            format!("{rec}: template NSD peak drift, m"),
            "our number",
        ));
    }
}

#[allow(clippy::too_many_lines, reason = "one table")]
pub(super) fn damping_types(c: &mut Vec<Claim>) {
    const F42: &str = "§4.1, Fig. 4.2 (p. 30), l.1227–1242";
    const F43: &str = "§4.2, Fig. 4.3 (p. 32), l.1279–1285";
    const F46: &str = "§4.3, Figs. 4.6–4.7 (p. 35–36), l.1334–1344";
    const EQ33: &str = "§3.1, Eq. 3.3, l.785–792";
    const COULOMB: &str = "§4.1, Eq. 4.5, l.1242–1254";
    const REGULARISED: &str = "our Coulomb element is regularised (sgn ẋ as tanh(ẋ/v_ε), v_ε = 0.1 mm/s) and sampled at 4000 points per cycle, so its loops approach 4μN u₀ only to that resolution (the study's own test allows 2e-3); a deviation at that level is our element's, not the law's";
    let p = |q: &str| format!("damping-types/{q}");
    c.push(src(
        p("crossover_hz"),
        "the viscous coefficient gives RILD's force per displacement at the natural frequency",
        "§4.1, Fig. 4.1 (p. 29), l.1189–1200",
        (B2, Printed { value: 0.25, half_unit: 0.005 }),
        "ηk / (2πc) with the source's ηk = 4910 N/m and c = 3134 N·s/m, against 0.25 Hz",
    ));
    c.push(setting(p("energy_spread"), "the three elements dissipate identical energy per cycle at 0.25 m, 0.25 Hz", F42, (B0, Deviation), "(largest − smallest) / smallest; a rounding of the source's inputs, not a model difference: its printed c = 3134 N·s/m, ηk = 4910 N/m and N = 981 N, which our elements use, give {damping-types/energy_min_j} to {damping-types/energy_max_j} per cycle (our own findings below), so \"identical\" holds only to the three-digit rounding of those inputs"));
    c.push(src(
        p("viscous_force_0p5_over_0p25hz"),
        "as the frequency rises the viscous force becomes much larger",
        F42,
        (B10, Compare(Up)),
        "viscous peak force at 0.5 Hz / at 0.25 Hz, same 0.25 m",
    ));
    c.push(src(
        p("coulomb_over_rild_energy_0p5m"),
        "Coulomb dissipates less than RILD when the amplitude grows",
        F42,
        (B9, Compare(Down)),
        "energy per cycle at 0.5 m, 0.25 Hz",
    ));
    c.push(src(
        p("rild_energy_frequency_change"),
        "RILD's energy per cycle is frequency independent",
        F42,
        (B1, Zero),
        "|energy at 0.5 Hz / at 0.25 Hz − 1|, 0.25 m",
    ));
    c.push(src(
        p("viscous_energy_frequency_law"),
        "a viscous element's energy per cycle is proportional to the forcing frequency",
        EQ33,
        (B1, Zero),
        "|E(0.5 Hz) / E(0.25 Hz) / 2 − 1| at 0.25 m; Eq. 3.3 is 2πζ(ω/ω_n)k u₀² (OCR-garbled, read from the sentence after it)",
    ));
    c.push(src(
        p("viscous_energy_amplitude_law"),
        "… and to the square of the amplitude",
        EQ33,
        (B1, Zero),
        "|E(0.5 m) / E(0.25 m) / 4 − 1| at 0.25 Hz",
    ));
    c.push(src(
        p("rild_energy_amplitude_law"),
        "RILD's energy per cycle, πηk u₀², is proportional to the square of the amplitude",
        "§3.1, Eq. 3.11, l.841–847",
        (B1, Zero),
        "|E(0.5 m) / E(0.25 m) / 4 − 1| at 0.25 Hz; its independence of frequency is graded three rows above",
    ));
    c.push(src(
        p("coulomb_energy_amplitude_law"),
        "Coulomb's energy per cycle, 4μN u₀, is proportional to the amplitude",
        COULOMB,
        (B1, Zero),
        format!("|E(0.5 m) / E(0.25 m) / 2 − 1| at 0.25 Hz; {REGULARISED}"),
    ));
    c.push(src(
        p("coulomb_energy_frequency_law"),
        "… and independent of the frequency",
        COULOMB,
        (B1, Zero),
        format!("|E(0.5 Hz) / E(0.25 Hz) − 1| at 0.25 m; {REGULARISED}"),
    ));
    c.push(own(
        p("energy_sweep_closed_form_error"),
        "largest |loop energy per cycle / closed form − 1| of the viscous, Coulomb and RILD elements, 0.25 m over 0.05–1 Hz",
        "a check of our elements and loop quadrature: Eqs. 3.3, 3.11 and 4.5 are algebra, so this number grades our program, not the source; the figure energy_per_cycle.svg of the study shows the sweep",
    ));
    c.push(setting(
        p("mhf_drift_over_rild"),
        "the MHF gain is set for a similar peak displacement to RILD's",
        "§4.2, l.1272–1277",
        (B0, Ratio(1.0)),
        "our tuning of a setting the source made",
    ));
    c.push(src(
        p("sdof/viscous_drift_over_rild"),
        "Kobe: the viscous and RILD designs' displacements match well",
        F43,
        (B5, Ratio(1.0)),
        "Q1",
    ));
    c.push(src(
        p("sdof/viscous_force_over_rild"),
        "Kobe: viscous damping gives much larger damping forces",
        F43,
        (B10, Compare(Up)),
        "Q1",
    ));
    c.push(src(
        p("sdof/viscous_accel_over_rild"),
        "… and so larger accelerations",
        F43,
        (B9, Compare(Up)),
        "Q1",
    ));
    c.push(src(
        p("sdof/mhf_accel_over_viscous"),
        "MHF (like RILD) has lower acceleration than viscous",
        F43,
        (B9, Compare(Down)),
        "Q1; a model choice the source leaves open: it adjusts the MHF gain for a similar displacement without printing the gain, and ours is the gain that gives RILD's peak drift exactly ({damping-types/mhf_drift_over_rild} of it); at that drift MHF's acceleration peak is within 1 % of viscous's while RILD's is lower by a factor {damping-types/sdof/viscous_accel_over_rild}; the source itself says MHF's square loop can keep its acceleration from falling below a level (l.1285–1288)",
    ));
    c.push(src(
        p("kobe/viscous_drift_over_rild"),
        "JMA Kobe NS: viscous (ζ = 0.2) and RILD (η = 0.4) give almost identical displacement",
        F46,
        (B4, Ratio(1.0)),
        "Q1",
    ));
    c.push(src(
        p("kobe/viscous_force_over_rild"),
        "… with a substantially higher viscous damping force",
        F46,
        (B10, Compare(Up)),
        "peak force coefficient",
    ));
    c.push(src(
        p("kobe/viscous_accel_over_rild"),
        "… and a higher acceleration",
        F46,
        (B9, Compare(Up)),
        "Q1",
    ));
    c.push(unsupported(p("psv_peak_cm_s"), "Sakishima's pseudo-velocity spectrum peaks at 41.8 cm/s at 6.6 s", "§4.3, Fig. 4.8 (p. 36), l.1350–1357", "the record is not public; shown: the substitute's peak (cm/s); the source does not state the spectrum's damping (ours 5 %)"));
    c.push(unsupported(p("long-period/rild_force_over_viscous"), "Sakishima: RILD's force peaks are slightly larger and its displacement slightly lower, the difference very small", "§4.3, Figs. 4.9–4.10 (p. 37), l.1366–1370", "needs the Sakishima record; shown: RILD / viscous peak force on the substitute"));
    c.push(own(
        p("energy_min_j"),
        "smallest element energy per cycle, 0.25 m at 0.25 Hz, J",
        "965 and 981 J are not printed in the source (graded above as a spread)",
    ));
    c.push(own(p("energy_max_j"), "largest element energy per cycle, J", "as above"));
    c.push(own(
        p("long-period/rild_drift_over_viscous"),
        "substitute record: RILD / viscous peak drift",
        "the source's statement is about Sakishima",
    ));
}

pub(super) fn causal_models(c: &mut Vec<Claim>) {
    // No model difference found: the same SDOF, η, record and (frequency-domain) method.
    const EXACT: &str = "Q1; no model difference found: the source's SDOF (5 t, 0.25 Hz), η = 0.4 and full Hachinohe, solved exactly in the frequency domain as the source does (l.1710–1711), and every property of the two models at ω_n is reproduced (rows above); the peaks are larger than \"slightly\" (B8: at most 10 %) because above ω_n both models add stiffness (CFB's storage modulus rises from 0 at ω_n toward +ηk), where Hachinohe has much of its content (l.1723–1724); the source's figures print no number to compare";
    const AT_WN: &str = "§5.3, Figs. 5.3–5.4 (p. 47–48), l.1615–1643, 1658–1674";
    const F58: &str = "§5.3.2, Figs. 5.8–5.9 (p. 52–53), l.1711–1742";
    let p = |q: &str| format!("causal-models/{q}");
    c.push(src(
        p("biot1_epsilon_rad_s"),
        "Biot 1's ε = 0.611 rad/s gives the ideal damping-force magnitude at ω_n",
        "§5.3, l.1607–1609",
        (B2, Printed { value: 0.611, half_unit: 0.0005 }),
        "ε solving |K_B(ω_n) − k| = ηk",
    ));
    for model in ["makris", "cfb"] {
        for (q, what) in [
            ("storage", "storage modulus"),
            ("loss", "loss modulus"),
            ("force_magnitude", "force magnitude"),
            ("force_phase", "90° force phase"),
        ] {
            c.push(src(
                p(&format!("{model}/{q}_error_at_wn")),
                format!("{model}: the ideal {what} at ω_n"),
                AT_WN,
                (B1, Zero),
                "relative difference from the noncausal model at ω_n",
            ));
        }
    }
    c.push(src(
        p("cfb/sine_phase_error_at_fn"),
        "a sine at the filter frequency gives exactly the ideal loop",
        "§5.4, Fig. 5.10 (p. 55), l.1756–1765",
        (B1, Zero),
        "|CFB lead − 90°| / 90° at 0.25 Hz",
    ));
    c.push(src(
        p("makris_over_cfb_nrmse_drift"),
        "full Hachinohe: Makris and CFB respond alike",
        F58,
        (B6, Ratio(1.0)),
        "drift NRMSE against noncausal, Makris / CFB",
    ));
    c.push(src(
        p("cfb_over_best_biot_nrmse_drift"),
        "… and follow the noncausal response better than the Biot models",
        F58,
        (B9, Compare(Down)),
        "CFB / the better Biot",
    ));
    c.push(src(
        p("best_pair_over_best_biot_nrmse_drift"),
        "overall CFB and Makris perform best of the causal models",
        F58,
        (B11, Rank(Down)),
        "the better of CFB and Makris / the better Biot, drift NRMSE",
    ));
    c.push(src(
        p("biot1_over_biot2_nrmse_drift"),
        "Hachinohe's content above ω_n makes Biot 1 perform poorly against Biot 2",
        F58,
        (B10, Compare(Up)),
        "drift NRMSE",
    ));
    for model in ["cfb", "makris"] {
        c.push(src(
            p(&format!("{model}/accel_over_ideal")),
            format!("{model}'s acceleration peak is slightly larger than ideal RILD's"),
            F58,
            (B8, Compare(Up)),
            EXACT,
        ));
        c.push(src(
            p(&format!("{model}/force_over_ideal")),
            "… and its force peak".to_owned(),
            F58,
            (B8, Compare(Up)),
            "as above",
        ));
    }
    c.push(src(
        p("biot_over_pair_peak_displacement_transfer"),
        "both Biot models peak higher than Makris and CFB in the SDOF transfer functions",
        "§5.3.1, Figs. 5.5–5.7 (p. 49–50), l.1686–1687",
        (B9, Compare(Up)),
        "the lower Biot peak / the higher of Makris and CFB, displacement transfer",
    ));
    c.push(own(
        p("biot1_check"),
        "Biot 1: |K_B(ω_n) − k| / ηk at its ε",
        "the identity our solver imposes (a test)",
    ));
    c.push(own(
        p("cfb_lead_error_deg"),
        "largest |discrete CFB lead − π + 2 atan(ω/ω_f)| over the sines, °",
        "our closed form, a numerics check",
    ));
    c.push(own(p("preceded_nrmse"), "CFB's preceded displacement against −H of its own displacement (time-stepped, 50 % Hachinohe + 30 s free vibration), NRMSE", "the source's Fig. 5.2 compares a continuous all-pass with the Hilbert transform of the noncausal analysis, in the frequency domain (§5.2, l.1531–1587): a different comparison"));
    c.push(own(p("preceded_lag_s"), "… its cross-correlation lag, s", "our number"));
}
