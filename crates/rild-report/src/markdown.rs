//! `docs/validation.md`: the summary of verdicts, one section per study (figures, then the
//! rows), how we verify, and the quick settings. Deterministic: no dates or timings.

use std::fmt::Write as _;

use super::{CHECK_ABSOLUTE, CHECK_RELATIVE, Claim, Expect, Measured, Verdict, claims, quick_shortenings};

/// Studies in report order, with their heading and the command that runs them alone.
pub(super) const STUDIES: &[(&str, &str, &str)] = &[
    ("modal", "Modal analyses of the fixtures", "cargo xtask modal <fixture>"),
    (
        "base-isolated",
        "5-story base-isolated building, actuator RTHS (the main job)",
        "cargo xtask rths base-isolated",
    ),
    ("inter-story", "14-story inter-story isolated building, actuator RTHS", "cargo xtask rths inter-story"),
    ("shake-table-specimen", "Isolated specimen on a shake table", "cargo xtask shake-table specimen"),
    (
        "shake-table-inter-story",
        "10-DOF prototype, shake-table RTHS with dynamic substructuring",
        "cargo xtask rths shake-table-inter-story",
    ),
    (
        "prototype-calibration",
        "The prototype's numerical calibration",
        "cargo xtask study prototype-calibration",
    ),
    ("suspension", "Quarter car", "cargo xtask suspension"),
    ("passive", "Maxwell element plus negative stiffness", "cargo xtask study passive"),
    ("damping-types", "Viscous, Coulomb, MHF and RILD damping", "cargo xtask study damping-types"),
    ("causal-models", "Causal models of RILD", "cargo xtask study causal-models"),
    (
        "estimator-sensitivity",
        "The adaptive estimators against the CWT ridge",
        "cargo xtask study estimator-sensitivity",
    ),
    ("benchmark", "The RTHS benchmark control problem", "cargo xtask rths benchmark"),
    ("inerter-rild", "Beyond the source: inerter networks", "cargo xtask study inerter-rild"),
    (
        "nonlinear-isolation",
        "Beyond the source: nonlinear isolators",
        "cargo xtask study nonlinear-isolation",
    ),
];

const VERDICTS: [Verdict; 5] =
    [Verdict::Reproduced, Verdict::Partly, Verdict::Not, Verdict::Unsupported, Verdict::Reported];

/// Four significant digits, plain where that reads well.
pub(super) fn fmt(v: f64) -> String {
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

fn source_column(e: Expect, unit: &str) -> String {
    let u = if unit == "-" || unit.is_empty() { String::new() } else { format!(" {unit}") };
    match e {
        Expect::Near { value, tolerance, .. } => format!("{} ± {}{u}", fmt(value), fmt(tolerance)),
        Expect::Above { bound, .. } => format!("> {}{u}", fmt(bound)),
        Expect::Below { bound, .. } => format!("< {}{u}", fmt(bound)),
        Expect::Unsupported | Expect::Reported => "—".to_owned(),
    }
}

fn difference(e: Expect, ours: f64) -> String {
    match e {
        Expect::Near { value, .. } => fmt(ours - value),
        Expect::Above { bound, .. } | Expect::Below { bound, .. } => fmt(ours - bound),
        Expect::Unsupported | Expect::Reported => "—".to_owned(),
    }
}

fn band(e: Expect) -> String {
    match e {
        Expect::Near { tolerance, partly, .. } => {
            format!("reproduced within ±{}, partly within ±{}", fmt(tolerance), fmt(partly))
        }
        Expect::Above { bound, partly } => {
            format!("reproduced above {}, partly above {}", fmt(bound), fmt(partly))
        }
        Expect::Below { bound, partly } => {
            format!("reproduced below {}, partly below {}", fmt(bound), fmt(partly))
        }
        Expect::Unsupported | Expect::Reported => String::new(),
    }
}

fn cell(text: &str) -> String {
    text.replace('|', "\\|")
}

/// The verdict counts of a set of rows.
fn counts<'a>(rows: impl Iterator<Item = &'a (Claim, f64)>) -> [usize; 5] {
    let mut n = [0; 5];
    for (c, v) in rows {
        let verdict = c.verdict(*v);
        if let Some(i) = VERDICTS.iter().position(|x| *x == verdict) {
            n[i] += 1;
        }
    }
    n
}

/// One section per study: its figures and a row per claim beside our number.
fn study_sections(s: &mut String, rows: &[(Claim, f64)], full: &Measured) {
    for (study, title, command) in STUDIES {
        let _ = writeln!(s, "<a id=\"{study}\"></a>\n## {title}\n");
        let _ = writeln!(s, "`{command}`\n");
        for f in full.figures.iter().filter(|f| f.study == *study && f.source.is_file()) {
            let _ = writeln!(s, "![{}](figures/{})\n\n*{}*\n", f.caption, f.name, f.caption);
        }
        let _ = writeln!(
            s,
            "| the source says | source | ours | difference | verdict | why |\n|---|---|---|---|---|---|"
        );
        for (c, v) in rows.iter().filter(|(c, _)| c.study() == *study) {
            let unit = full.numbers.get(&c.id).map_or("", |n| n.unit.as_str());
            let u = if unit == "-" || unit.is_empty() { String::new() } else { format!(" {unit}") };
            let ours = if v.is_nan() { "—".to_owned() } else { format!("{}{u}", fmt(*v)) };
            let b = band(c.expect);
            let why = if b.is_empty() { c.note.to_owned() } else { format!("{}; {b}", c.note) };
            let _ = writeln!(
                s,
                "| {} ({}) | {} | {ours} | {} | {} | {} |",
                cell(&c.statement),
                cell(c.citation),
                cell(&source_column(c.expect, unit)),
                difference(c.expect, *v),
                c.verdict(*v).word(),
                cell(&why),
            );
        }
        s.push('\n');
    }
}

/// The whole report: tables from `full`, or from `quick` when the report was made with
/// `--quick` (`full: None`), which the report then says.
pub fn render(full_settings: Option<&Measured>, quick: &Measured) -> String {
    let full = full_settings.unwrap_or(quick);
    let rows: Vec<(Claim, f64)> = claims()
        .into_iter()
        .map(|c| {
            let v = full.value(&c.id);
            (c, v)
        })
        .collect();
    let mut s = String::new();
    let _ = writeln!(s, "# Validation report\n");
    let _ = writeln!(
        s,
        "Generated by `cargo xtask report` from the studies as shipped; do not edit by hand. \
         `cargo xtask report --check` (run by `.ci/run`) recomputes the numbers and fails if any \
         differs from [validation.json](validation.json) by more than its tolerance (below).\n"
    );
    let _ = writeln!(
        s,
        "Each row puts a statement of the source work (in our words, with where it is made) beside \
         the number this program computes. The verdict is computed from the number and the row's \
         bands: **reproduced** inside the tolerance the row states, **partly** inside its wider band, \
         **not** outside both; **not supported** where the statement needs something this program \
         does not have (a record that is not public, a quantity the report does not extract); \
         **no claim** where the source states nothing to compare with (our own numbers, the studies \
         beyond the source). \"Difference\" is ours minus the source's value, or minus the bound. \
         The tolerances are ours: the source's statements are mostly qualitative (\"about\", \
         \"larger\", \"close\"), and each row says how we read it.\n"
    );
    if full_settings.is_none() {
        let _ = writeln!(
            s,
            "**These tables were made with `cargo xtask report --quick`**: the shortened settings \
             listed under [Settings](#settings) apply to them. `cargo xtask report` makes them with \
             the full settings.\n"
        );
    }
    let _ = writeln!(s, "![Force–drift loops of the main job](figures/base-isolated-kobe-hysteresis.svg)\n");
    let _ = writeln!(s, "## Summary\n");
    let _ = writeln!(
        s,
        "| study | reproduced | partly | not | not supported | no claim |\n|---|---|---|---|---|---|"
    );
    let mut total = [0; 5];
    for (study, title, _) in STUDIES {
        let n = counts(rows.iter().filter(|(c, _)| c.study() == *study));
        for i in 0..5 {
            total[i] += n[i];
        }
        let anchor = study.to_owned();
        let _ =
            writeln!(s, "| [{title}](#{anchor}) | {} | {} | {} | {} | {} |", n[0], n[1], n[2], n[3], n[4]);
    }
    let _ = writeln!(
        s,
        "| **all** | **{}** | **{}** | **{}** | **{}** | **{}** |\n",
        total[0], total[1], total[2], total[3], total[4]
    );

    study_sections(&mut s, &rows, full);
    s.push_str(super::figures::VERIFY);
    let _ = writeln!(s, "\n<a id=\"settings\"></a>\n## Settings, quick mode and the check\n");
    let _ = writeln!(
        s,
        "The full settings are the scenario files as shipped. CI cannot afford \
         every full run, so the report also computes every number under the quick settings, which \
         differ only as listed here; [validation.json](validation.json) keeps both sets (`full`, \
         `quick`). `cargo xtask report --check` recomputes the quick set and `--check --full` the \
         full one, and each fails, listing study, quantity, committed and recomputed value and \
         tolerance, when a number differs by more than max({CHECK_RELATIVE:e}·|committed|, \
         {CHECK_ABSOLUTE:e}) in its own unit, or when a number appears or disappears. The runs are \
         seeded, so the tolerance only absorbs rounding differences between machines.\n"
    );
    for sh in quick_shortenings() {
        let _ = writeln!(s, "- `{}`: {}", sh.study, sh.change);
    }
    if full_settings.is_none() {
        return s;
    }
    let changed: Vec<(&String, f64, f64)> = quick
        .numbers
        .iter()
        .filter_map(|(id, n)| {
            let f = full.value(id);
            let same = (f - n.value).abs() <= super::tolerance(f) || (f.is_nan() && n.value.is_nan());
            (!same).then_some((id, f, n.value))
        })
        .collect();
    let _ = writeln!(
        s,
        "\nNumbers of the rows above that the quick settings change ({} of {}):\n",
        changed.len(),
        quick.numbers.len()
    );
    if !changed.is_empty() {
        let _ = writeln!(s, "| number | full | quick |\n|---|---|---|");
        for (id, f, q) in &changed {
            let _ = writeln!(s, "| `{id}` | {} | {} |", fmt(*f), fmt(*q));
        }
    }
    s
}
