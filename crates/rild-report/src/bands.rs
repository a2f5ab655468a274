//! The one table of tolerance bands: each qualifying word of the source gets one band, defined
//! here once and referred to by code from every row ([`Band`]), together with the quantity
//! rules Q1–Q6 ([`RULES`]). The bands were fixed from the source's wording alone, before any
//! number was read; the report prints this table at its top.
//!
//! A band says how a number is read; a row also says *what* number it reads ([`Test`]): a ratio
//! to a comparator, a printed value, a skew, an NRMSE. [`grade`] turns the pair into a verdict.

use super::Verdict;

/// A tolerance band, one per qualifying word (see [`BANDS`] for the words and the reasons).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Band {
    /// Design and calibration equalities the source made.
    B0,
    /// Algebraic identities ("exact", "completely identical").
    B1,
    /// A printed number, to half a unit of its last digit.
    B2,
    /// "About", "approximately", "around".
    B3,
    /// "Very close", "almost identical", "very well".
    B4,
    /// "Close", "match well", "accurately".
    B5,
    /// "Similar", "comparable", "acceptable match".
    B6,
    /// One-sided "as effectively as", "almost as good as".
    B7,
    /// "Slightly" with a direction.
    B8,
    /// Plain comparatives and signs.
    B9,
    /// "Much", "significantly", "clearly" with a direction.
    B10,
    /// Superlatives ("lowest", "best", "closest").
    B11,
    /// "Negligible", "no noticeable influence".
    B12,
    /// Loop and phase shape ("in phase", "little skew").
    B13,
    /// Mode shapes "similar", "can well represent".
    B14,
}

/// One line of the band table.
pub struct BandDef {
    /// The band.
    pub band: Band,
    /// The source's qualifying words it covers.
    pub words: &'static str,
    /// Reproduced (and, in brackets, partly); outside both is "not".
    pub reading: &'static str,
    /// Why a reader of the sentence would accept this.
    pub why: &'static str,
}

/// The band table, in code order.
pub const BANDS: [BandDef; 15] = [
    BandDef {
        band: Band::B0,
        words: "design and calibration equalities the source made: \"calibrated to have identical\", \"the same maximum drift\", \"scaled so that … is 0.3 m\", \"chosen so that … similar level\", \"identical energy dissipation\"",
        reading: "ratio within ±1 % of the target [±3 %]",
        why: "the source tells how it set its model; a calibration that misses by more than 1 % is another design. Where the inputs are the source's printed values, the row checks the source's arithmetic and says so",
    },
    BandDef {
        band: Band::B1,
        words: "\"exact\", \"exactly\", \"completely identical\", \"the exact same\" of quantities that are algebraically equal",
        reading: "relative difference ≤ 1e-6 [≤ 1e-3]",
        why: "the equality is algebra; anything beyond rounding or integration error is a bug, not a model difference",
    },
    BandDef {
        band: Band::B2,
        words: "a number printed with n significant digits",
        reading: "within half a unit of the last printed digit [±2 %]",
        why: "\"0.24 Hz\" means 0.235–0.245 Hz; 2 % covers table rounding and method choices (how modal damping of a non-classically damped model is extracted)",
    },
    BandDef {
        band: Band::B3,
        words: "\"about\", \"approximately\", \"around\", \"nominally\", \"about twice\"",
        reading: "±10 % [±20 %]",
        why: "\"about 0.1 kN\" reads as 0.09–0.11 kN; a factor 1.2 is still the right order but no longer \"about\"",
    },
    BandDef {
        band: Band::B4,
        words: "\"very close\", \"almost identical\", \"nearly identical\", \"almost equal\", \"very good match\", \"very well\", \"very good\" (tracking), \"almost the same\"",
        reading: "ratio within ±5 % [±10 %]; an NRMSE (Q2) ≤ 10 % [≤ 20 %]",
        why: "curves that differ by up to 5 % at their peaks lie on top of each other in a figure",
    },
    BandDef {
        band: Band::B5,
        words: "\"close\", \"closely\", \"close resemblance\", \"match well\", \"good match\", \"compare well\", \"accurately\", \"well\", \"match\" with no adverb, \"adequate\"",
        reading: "ratio within ±15 % [±30 %]; an NRMSE (Q2) ≤ 30 % [≤ 60 %]",
        why: "curves a reader calls close are distinguishable but of the same shape and size; 15 % is about where peaks on a shared axis look clearly different",
    },
    BandDef {
        band: Band::B6,
        words: "\"similar\", \"similar level\", \"same magnitude\", \"comparable\", \"acceptable match\", \"robust to\"",
        reading: "ratio within ±20 % [±40 %]; an NRMSE (Q2) ≤ 40 % [≤ 80 %]",
        why: "\"similar\" asserts the same size class, not closeness",
    },
    BandDef {
        band: Band::B7,
        words: "one-sided: \"as effectively as\", \"as much as\", \"almost as good as\", \"nearly as much as\"",
        reading: "ours at most 20 % worse than the comparator, no limit on the better side [at most 40 % worse]",
        why: "\"nearly as much as X\" concedes that X may be a little better; it does not ask for equality",
    },
    BandDef {
        band: Band::B8,
        words: "\"slightly\" with a direction (\"slightly higher\", \"slightly lower\", \"slightly negatively skewed\", \"slight increase\")",
        reading: "the stated direction by more than 0.1 % and at most 10 % [the stated direction, more than 10 %]; no change or the opposite direction is not. A skew: the stated sign and |skew| ≤ 0.10 [the stated sign, > 0.10]",
        why: "\"slightly\" concedes the difference is small but asserts it exists; a larger one in the right direction still supports the direction",
    },
    BandDef {
        band: Band::B9,
        words: "plain comparatives and signs: \"higher\", \"lower\", \"larger\", \"smaller\", \"reduced\", \"better\", \"more\", \"less\", \"positively/negatively skewed\", \"more skewed\", \"falls between\"",
        reading: "the stated direction by ≥ 1 % [a tie: less than 1 % either way, or the opposite by less than 2 %]. A skew or correlation: the stated sign with |skew| ≥ 0.02 [a tie: the opposite by less than 0.04]. A difference of two ratios or NRMSEs: the stated sign by ≥ 0.01 [the opposite by less than 0.02]",
        why: "a plotted difference under 1 % is invisible, so the sentence cannot rest on it; within 2 % the two are a tie on a figure",
    },
    BandDef {
        band: Band::B10,
        words: "\"much\", \"significantly\", \"substantially\", \"greatly\", \"clearly\" with a direction; \"poor\", \"demonstrably less accurate\" against a named alternative",
        reading: "ratio ≥ 1.25 (or ≤ 0.80) in the stated direction [1.10–1.25 (0.80–0.91)]",
        why: "a difference called \"much\" is seen at once on a bar chart; a quarter is the usual threshold, 10 % is visible but not \"much\"",
    },
    BandDef {
        band: Band::B11,
        words: "superlatives: \"lowest\", \"highest\", \"best\", \"most effective\", \"closest\"",
        reading: "first among the named set [within 5 % of the first]",
        why: "a tie within 5 % cannot be ranked on a figure",
    },
    BandDef {
        band: Band::B12,
        words: "\"negligible\", \"minimal\", \"no noticeable influence\", \"nearly identical with or without\"",
        reading: "change ≤ 5 % [≤ 10 %]",
        why: "the same reading as B4: no visible effect",
    },
    BandDef {
        band: Band::B13,
        words: "loop and phase shape: \"in phase\", \"in-phase hysteresis\", \"oval with little skew\", \"matching ideal RILD\" (of a loop); with \"almost completely\" or \"very much\"",
        reading: "|skew| ≤ 0.10 [≤ 0.20]; with the adverb |skew| ≤ 0.05 [≤ 0.10] (Q3)",
        why: "a force–drift slope of a tenth of ηk tilts the ideal ellipse barely visibly; the adverb halves it",
    },
    BandDef {
        band: Band::B14,
        words: "mode shapes \"similar\", \"can well represent\"",
        reading: "MAC ≥ 0.90 [≥ 0.80]",
        why: "common modal-correlation practice: above 0.9 two shapes are the same mode",
    },
];

/// The quantity rules that go with the bands (fixed with them).
pub const RULES: [(&str, &str); 7] = [
    (
        "Q1",
        "Peaks. A statement about overlaid histories or bars is graded on the ratio of peaks (what a reader reads off the figure).",
    ),
    (
        "Q2",
        "Histories. Where a whole history is said to match, an NRMSE row gets twice the adjective's band (NRMSE adds amplitude and phase error over the record).",
    ),
    (
        "Q3",
        "Loops. Buildings: least-squares slope of force on drift over ηk (loop skew); quarter car: the correlation of force and deflection (zero for ideal RILD).",
    ),
    (
        "Q4",
        "Frequency tracking. Mean |estimate − energy-weighted scalogram frequency| over the 5–95 % Arias window, over the mean scalogram frequency there; the lag is shown without a verdict; the ridge stays in the figure.",
    ),
    (
        "Q5",
        "Transmissibility. Exact transfer functions for linear laws; estimates only for clipped or MR laws, with their resolution stated.",
    ),
    (
        "Q6",
        "\"For all records\", \"as m_s varies\". Every case must pass: none failing is reproduced, one failing is partly.",
    ),
    (
        "Δ",
        "A statement about a difference between two cases (\"more pronounced on Kobe\") uses B9 on the difference of the two ratios or NRMSEs.",
    ),
];

/// The direction a comparative states.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dir {
    /// Ours is larger than the comparator (ratio above 1, sign positive).
    Up,
    /// Ours is smaller (ratio below 1, sign negative).
    Down,
}

/// What number a row reads under its band.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Test {
    /// A ratio (ours over the target or comparator) that should be `target`, usually 1.
    Ratio(f64),
    /// A relative deviation that should be small (`|x|` within the band's half-width).
    Deviation,
    /// A printed value and half a unit of its last digit (B2).
    Printed {
        /// The printed value.
        value: f64,
        /// Half a unit of its last printed digit.
        half_unit: f64,
    },
    /// A relative difference that is zero in exact arithmetic (B1).
    Zero,
    /// A ratio in a stated direction (B7, B8, B9, B10): `Up` means ours > comparator.
    Compare(Dir),
    /// A skew or correlation of stated sign (B8, B9).
    Skew(Dir),
    /// A difference of two ratios or NRMSEs, of stated sign (B9, rule Δ).
    Difference(Dir),
    /// |skew| small (B13); `strict` for "almost completely" / "very much in phase".
    InPhase {
        /// The adverb halves the band.
        strict: bool,
    },
    /// An NRMSE under twice the band (Q2; B4, B5, B6).
    Nrmse,
    /// Ours over the best of the others (B11): `Down` for "lowest", `Up` for "highest".
    Rank(Dir),
    /// A MAC (B14).
    Mac,
    /// A count of failing cases (Q6).
    Failures,
}

fn pick(reproduced: bool, partly: bool) -> Verdict {
    if reproduced {
        Verdict::Reproduced
    } else if partly {
        Verdict::Partly
    } else {
        Verdict::Not
    }
}

/// Relative half-widths of the ratio bands, reproduced and partly.
fn ratio_widths(band: Band) -> Option<(f64, f64)> {
    Some(match band {
        Band::B0 => (0.01, 0.03),
        Band::B3 => (0.10, 0.20),
        Band::B4 | Band::B12 => (0.05, 0.10),
        Band::B5 => (0.15, 0.30),
        Band::B6 => (0.20, 0.40),
        _ => return None,
    })
}

/// Whether `band` can read `test` (a row pairing them otherwise is a bug the tests catch).
pub fn accepts(band: Band, test: Test) -> bool {
    match test {
        Test::Ratio(_) | Test::Deviation => ratio_widths(band).is_some(),
        Test::Nrmse => ratio_widths(band).is_some() && band != Band::B0,
        Test::Printed { .. } => band == Band::B2,
        Test::Zero => band == Band::B1,
        Test::Compare(_) => matches!(band, Band::B7 | Band::B8 | Band::B9 | Band::B10),
        Test::Skew(_) => matches!(band, Band::B8 | Band::B9),
        Test::Difference(_) | Test::Failures => band == Band::B9,
        Test::InPhase { .. } => band == Band::B13,
        Test::Rank(_) => band == Band::B11,
        Test::Mac => band == Band::B14,
    }
}

/// Ours mapped so that "larger" is the stated direction.
fn oriented(dir: Dir, x: f64) -> f64 {
    match dir {
        Dir::Up => x,
        Dir::Down => -x,
    }
}

/// The verdict of `ours` read by `test` under `band`; NaN or an unreadable pairing is "not".
#[allow(clippy::too_many_lines, reason = "one arm per band reading, each a line or two")]
pub fn grade(band: Band, test: Test, ours: f64) -> Verdict {
    if !ours.is_finite() || !accepts(band, test) {
        return Verdict::Not;
    }
    match test {
        Test::Ratio(target) => {
            let (r, p) = ratio_widths(band).unwrap_or((0.0, 0.0));
            let dev = (ours / target - 1.0).abs();
            pick(dev <= r, dev <= p)
        }
        Test::Nrmse => {
            let (r, p) = ratio_widths(band).unwrap_or((0.0, 0.0));
            pick(ours <= 2.0 * r, ours <= 2.0 * p)
        }
        Test::Deviation => {
            let (r, p) = ratio_widths(band).unwrap_or((0.0, 0.0));
            pick(ours.abs() <= r, ours.abs() <= p)
        }
        Test::Printed { value, half_unit } => {
            let dev = (ours - value).abs();
            pick(dev <= half_unit, dev <= half_unit.max(0.02 * value.abs()))
        }
        Test::Zero => pick(ours.abs() <= 1e-6, ours.abs() <= 1e-3),
        Test::Compare(dir) => {
            // In log terms so that Up and Down are mirror images: Down reads 1/ours as Up.
            let r = match dir {
                Dir::Up => ours,
                Dir::Down => 1.0 / ours,
            };
            if ours <= 0.0 {
                return Verdict::Not;
            }
            match band {
                Band::B7 => {
                    // "As effectively as": r is the comparator's advantage seen from ours.
                    pick(r >= 1.0 / 1.2, r >= 1.0 / 1.4)
                }
                Band::B8 => pick(r > 1.001 && r <= 1.10, r > 1.10),
                Band::B9 => pick(r >= 1.01, r > 1.0 / 1.02),
                _ => pick(r >= 1.25, r >= 1.10),
            }
        }
        Test::Skew(dir) => {
            let s = oriented(dir, ours);
            match band {
                Band::B8 => pick(s > 0.0 && s <= 0.10, s > 0.10),
                _ => pick(s >= 0.02, s > -0.04),
            }
        }
        Test::Difference(dir) => {
            let d = oriented(dir, ours);
            pick(d >= 0.01, d > -0.02)
        }
        Test::InPhase { strict } => {
            let (r, p) = if strict { (0.05, 0.10) } else { (0.10, 0.20) };
            pick(ours.abs() <= r, ours.abs() <= p)
        }
        Test::Rank(dir) => {
            let r = oriented(dir, ours.ln());
            // Ours over the best other: first when ours beats it, partly within 5 %.
            pick(r >= 0.0, r >= -(1.05_f64).ln())
        }
        Test::Mac => pick(ours >= 0.90, ours >= 0.80),
        Test::Failures => pick(ours < 0.5, ours < 1.5),
    }
}

/// Four significant digits, plain where that reads well.
pub(crate) fn fmt(v: f64) -> String {
    if !v.is_finite() {
        return if v.is_nan() { "—".to_owned() } else { format!("{v}") };
    }
    if v == 0.0 {
        return "0".to_owned();
    }
    let a = v.abs();
    if (1e-3..1e5).contains(&a) {
        let digits = (3 - a.log10().floor() as i32).max(0) as usize;
        format!("{v:.digits$}")
    } else {
        format!("{v:.3e}")
    }
}

/// The band's line of the table.
pub fn def(band: Band) -> &'static BandDef {
    BANDS.iter().find(|d| d.band == band).unwrap_or(&BANDS[0])
}

/// The band's code (`"B4"`).
pub fn code(band: Band) -> String {
    format!("{band:?}")
}

/// What the row asks of its number, in the table's words (for the "source" column).
pub fn asks(band: Band, test: Test) -> String {
    let f = fmt;
    match test {
        Test::Ratio(t) => {
            let (r, _) = ratio_widths(band).unwrap_or((0.0, 0.0));
            format!("{} ± {:.0} %", f(t), 100.0 * r)
        }
        Test::Nrmse => {
            let (r, _) = ratio_widths(band).unwrap_or((0.0, 0.0));
            format!("NRMSE ≤ {:.0} %", 200.0 * r)
        }
        Test::Deviation => {
            let (r, _) = ratio_widths(band).unwrap_or((0.0, 0.0));
            format!("|deviation| ≤ {:.0} %", 100.0 * r)
        }
        Test::Printed { value, half_unit } => format!("{} ± {}", f(value), f(half_unit)),
        Test::Zero => "≤ 1e-6".to_owned(),
        Test::Compare(d) => {
            let (up, down) = match band {
                Band::B7 => ("≥ 0.83", "≤ 1.20"),
                Band::B8 => ("1.001–1.10", "0.91–0.999"),
                Band::B9 => ("≥ 1.01", "≤ 0.99"),
                _ => ("≥ 1.25", "≤ 0.80"),
            };
            if d == Dir::Up { up } else { down }.to_owned()
        }
        Test::Skew(d) => match (band, d) {
            (Band::B8, Dir::Up) => "0 < skew ≤ 0.10".to_owned(),
            (Band::B8, Dir::Down) => "−0.10 ≤ skew < 0".to_owned(),
            (_, Dir::Up) => "≥ 0.02".to_owned(),
            (_, Dir::Down) => "≤ −0.02".to_owned(),
        },
        Test::Difference(Dir::Up) => "≥ 0.01".to_owned(),
        Test::Difference(Dir::Down) => "≤ −0.01".to_owned(),
        Test::InPhase { strict } => if strict { "|skew| ≤ 0.05" } else { "|skew| ≤ 0.10" }.to_owned(),
        Test::Rank(Dir::Down) => "≤ 1 (lowest)".to_owned(),
        Test::Rank(Dir::Up) => "≥ 1 (highest)".to_owned(),
        Test::Mac => "≥ 0.90".to_owned(),
        Test::Failures => "0 failing".to_owned(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_lists_every_band_once_in_order() {
        for (i, d) in BANDS.iter().enumerate() {
            assert_eq!(code(d.band), format!("B{i}"));
        }
    }

    #[test]
    fn ratio_bands_read_both_sides() {
        assert_eq!(grade(Band::B4, Test::Ratio(1.0), 1.049), Verdict::Reproduced);
        assert_eq!(grade(Band::B4, Test::Ratio(1.0), 0.92), Verdict::Partly);
        assert_eq!(grade(Band::B4, Test::Ratio(1.0), 1.11), Verdict::Not);
        assert_eq!(grade(Band::B5, Test::Nrmse, 0.29), Verdict::Reproduced);
        assert_eq!(grade(Band::B5, Test::Nrmse, 0.59), Verdict::Partly);
        assert_eq!(grade(Band::B4, Test::Ratio(1.0), f64::NAN), Verdict::Not);
    }

    #[test]
    fn comparatives_need_the_stated_direction() {
        assert_eq!(grade(Band::B9, Test::Compare(Dir::Up), 1.02), Verdict::Reproduced);
        assert_eq!(grade(Band::B9, Test::Compare(Dir::Up), 0.995), Verdict::Partly);
        assert_eq!(grade(Band::B9, Test::Compare(Dir::Up), 0.97), Verdict::Not);
        assert_eq!(grade(Band::B9, Test::Compare(Dir::Down), 0.98), Verdict::Reproduced);
        assert_eq!(grade(Band::B8, Test::Compare(Dir::Down), 0.95), Verdict::Reproduced);
        assert_eq!(grade(Band::B8, Test::Compare(Dir::Down), 0.80), Verdict::Partly);
        assert_eq!(grade(Band::B8, Test::Compare(Dir::Down), 1.0), Verdict::Not);
        assert_eq!(grade(Band::B10, Test::Compare(Dir::Down), 0.79), Verdict::Reproduced);
        assert_eq!(grade(Band::B10, Test::Compare(Dir::Down), 0.85), Verdict::Partly);
        assert_eq!(grade(Band::B7, Test::Compare(Dir::Down), 0.5), Verdict::Reproduced);
        assert_eq!(grade(Band::B7, Test::Compare(Dir::Down), 1.3), Verdict::Partly);
        assert_eq!(grade(Band::B7, Test::Compare(Dir::Down), 1.5), Verdict::Not);
    }

    #[test]
    fn signs_ranks_and_counts() {
        assert_eq!(grade(Band::B9, Test::Skew(Dir::Down), -0.03), Verdict::Reproduced);
        assert_eq!(grade(Band::B9, Test::Skew(Dir::Down), 0.01), Verdict::Partly);
        assert_eq!(grade(Band::B8, Test::Skew(Dir::Down), -0.2), Verdict::Partly);
        assert_eq!(grade(Band::B13, Test::InPhase { strict: true }, 0.07), Verdict::Partly);
        assert_eq!(grade(Band::B11, Test::Rank(Dir::Down), 0.99), Verdict::Reproduced);
        assert_eq!(grade(Band::B11, Test::Rank(Dir::Down), 1.04), Verdict::Partly);
        assert_eq!(grade(Band::B11, Test::Rank(Dir::Up), 0.9), Verdict::Not);
        assert_eq!(grade(Band::B9, Test::Failures, 0.0), Verdict::Reproduced);
        assert_eq!(grade(Band::B9, Test::Failures, 1.0), Verdict::Partly);
        assert_eq!(
            grade(Band::B2, Test::Printed { value: 0.24, half_unit: 0.005 }, 0.2423),
            Verdict::Reproduced
        );
        assert_eq!(grade(Band::B2, Test::Printed { value: 5.94, half_unit: 0.005 }, 5.85), Verdict::Partly);
        assert_eq!(grade(Band::B14, Test::Mac, 0.85), Verdict::Partly);
    }

    #[test]
    fn a_band_cannot_read_a_test_it_was_not_defined_for() {
        assert!(!accepts(Band::B4, Test::Zero));
        assert_eq!(grade(Band::B4, Test::Zero, 0.0), Verdict::Not);
    }
}
