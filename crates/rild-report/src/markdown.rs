//! `docs/validation.md`: the summary of verdicts, one section per study (figures, then the
//! rows), how we verify, and the quick settings. Deterministic: no dates or timings.

use std::fmt::Write as _;

use super::bands::{BANDS, RULES, asks, code, fmt};
use super::{CHECK_ABSOLUTE, CHECK_RELATIVE, Claim, Measured, Part, Verdict, claims, quick_shortenings};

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
    ("outrigger", "Beyond the source: a damped outrigger", "cargo xtask study outrigger"),
];

const VERDICTS: [Verdict; 5] =
    [Verdict::Reproduced, Verdict::Partly, Verdict::Not, Verdict::Unsupported, Verdict::Reported];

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

/// A row's note with the numbers it cites (`{study/…}`) filled in from `tables`, each with its
/// unit. A cited id without a number cannot reach here: [`super::unmeasured`] lists it and the
/// report refuses to run; should one slip through it shows as `{id: no number}`.
fn note(c: &Claim, tables: &Measured) -> String {
    super::claim::fill(&c.note, |id| {
        let n = tables.numbers.get(id).filter(|n| !n.value.is_nan())?;
        Some(with_unit(n.value, &n.unit))
    })
    .unwrap_or_else(|| {
        let missing: Vec<&str> = super::claim::references(&c.note)
            .into_iter()
            .filter(|id| tables.numbers.get(*id).is_none_or(|n| n.value.is_nan()))
            .collect();
        format!("{} {{{}: no number}}", c.note, missing.join(", "))
    })
}

fn with_unit(v: f64, unit: &str) -> String {
    if v.is_nan() {
        return "—".to_owned();
    }
    let u = if unit == "-" || unit.is_empty() { String::new() } else { format!(" {unit}") };
    format!("{}{u}", fmt(v))
}

/// The band table and the quantity rules, at the top of the report.
fn band_table(s: &mut String) {
    let _ = writeln!(s, "<a id=\"bands\"></a>\n## Tolerance bands\n");
    let _ = writeln!(
        s,
        "One band per qualifying word of the source, fixed from the wording before any number was \
         read and defined once (`crates/rild-report/src/bands.rs`); every row names its band. \
         Reproduced inside the band, partly inside the bracket, not outside both.\n"
    );
    let _ = writeln!(s, "| band | the source's words | reproduced [partly] | why |\n|---|---|---|---|");
    for d in &BANDS {
        let _ =
            writeln!(s, "| {} | {} | {} | {} |", code(d.band), cell(d.words), cell(d.reading), cell(d.why));
    }
    let _ = writeln!(s, "\n| rule | how the number is taken |\n|---|---|");
    for (code, text) in RULES {
        let _ = writeln!(s, "| {code} | {} |", cell(text));
    }
    s.push('\n');
}

/// One study's graded rows (the source's, or the benchmark paper's).
fn graded_table(s: &mut String, rows: &[&(Claim, f64)], tables: &Measured) {
    let _ = writeln!(
        s,
        "| the statement (our words) | where | band | asks | ours | verdict | why |\n|---|---|---|---|---|---|---|"
    );
    for (c, v) in rows {
        let unit = tables.numbers.get(&c.id).map_or("", |n| n.unit.as_str());
        let (band, asked) = c.band().map_or_else(
            || ("—".to_owned(), "—".to_owned()),
            |(b, t)| {
                (
                    format!(
                        "[{}](#bands) {}",
                        code(b),
                        if c.part == Part::Setting { "(setting)" } else { "" }
                    ),
                    asks(b, t),
                )
            },
        );
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} |",
            cell(&c.statement),
            cell(c.citation),
            band.trim_end(),
            cell(&asked),
            with_unit(*v, unit),
            c.verdict(*v).word(),
            cell(&note(c, tables)),
        );
    }
    s.push('\n');
}

/// One section per study: its figures, the graded rows, then our own findings.
fn study_sections(s: &mut String, rows: &[(Claim, f64)], tables: &Measured) {
    for (study, title, command) in STUDIES {
        let _ = writeln!(s, "<a id=\"{study}\"></a>\n## {title}\n");
        let _ = writeln!(s, "`{command}`\n");
        for f in tables.figures.iter().filter(|f| f.study == *study) {
            let _ = writeln!(s, "![{}](figures/{})\n\n*{}*\n", f.caption, f.name, f.caption);
        }
        let mine: Vec<&(Claim, f64)> = rows.iter().filter(|(c, _)| c.study() == *study).collect();
        let graded: Vec<&(Claim, f64)> = mine.iter().copied().filter(|(c, _)| c.part != Part::Own).collect();
        let own: Vec<&(Claim, f64)> = mine.iter().copied().filter(|(c, _)| c.part == Part::Own).collect();
        if !graded.is_empty() {
            if graded.iter().any(|(c, _)| c.part == Part::External) {
                let _ = writeln!(
                    s,
                    "### Statements of {}\n\nThese rows grade the benchmark's paper, not the dissertation (which \
                     never mentions the benchmark).\n",
                    super::claims::SILVA
                );
            } else {
                let _ = writeln!(s, "### Statements of the source\n");
            }
            graded_table(s, &graded, tables);
        }
        if !own.is_empty() {
            let _ = writeln!(
                s,
                "### Our own findings\n\nComputed and shown; the source does not state these, so they get no \
                 verdict.\n\n| what | ours | why it is ours |\n|---|---|---|"
            );
            for (c, v) in own {
                let unit = tables.numbers.get(&c.id).map_or("", |n| n.unit.as_str());
                let _ = writeln!(
                    s,
                    "| {} | {} | {} |",
                    cell(&c.statement),
                    with_unit(*v, unit),
                    cell(&note(c, tables))
                );
            }
            s.push('\n');
        }
    }
}

/// The whole report: tables from `full`, or from `quick` when the report was made with
/// `--quick` (`full: None`), which the report then says.
pub fn render(full_settings: Option<&Measured>, quick: &Measured) -> String {
    let tables = full_settings.unwrap_or(quick);
    let rows: Vec<(Claim, f64)> = claims()
        .into_iter()
        .map(|c| {
            let v = tables.value(&c.id);
            (c, v)
        })
        .collect();
    let mut s = String::new();
    let _ = writeln!(s, "# Validation report\n");
    let _ = writeln!(
        s,
        "Generated by `cargo xtask report` from the studies as shipped; do not edit by hand. \
         `cargo xtask report --check` (run by `.ci/run`) recomputes the quick numbers and fails if any \
         differs from [validation.json](validation.json) by more than its tolerance, if this file differs \
         from the one the committed numbers render, or if a verdict differs from the committed one \
         (so a band cannot change silently).\n"
    );
    let _ = writeln!(
        s,
        "Each row puts a statement of the source (the 2018 dissertation on rate-independent linear \
         damping), in our words and cited by section, figure, table or equation, page and line of the \
         plain text (`l.`), beside the number this program computes. Its band comes from the source's \
         qualifying word through [one table](#bands). Verdicts: **reproduced** inside the band, \
         **partly** inside its wider bracket, **not** outside both; **not supported** where the \
         statement needs what this program does not have (a record that is not public). Rows the source does not state are **our own findings**, shown per study without a verdict. A row that \
         is not reproduced says why: a model difference with the number that shows it, or an open \
         defect.\n"
    );
    if full_settings.is_some() {
        let _ = writeln!(s, "**These tables show the full settings** (the scenario files as shipped).\n");
    } else {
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
        "Graded rows by verdict, and our own findings (no verdict).\n\n\
         | study | reproduced | partly | not | not supported | own findings |\n|---|---|---|---|---|---|"
    );
    let mut total = [0; 5];
    for (study, title, _) in STUDIES {
        let n = counts(rows.iter().filter(|(c, _)| c.study() == *study));
        for i in 0..5 {
            total[i] += n[i];
        }
        let _ = writeln!(s, "| [{title}](#{study}) | {} | {} | {} | {} | {} |", n[0], n[1], n[2], n[3], n[4]);
    }
    let _ = writeln!(
        s,
        "| **all** | **{}** | **{}** | **{}** | **{}** | **{}** |\n",
        total[0], total[1], total[2], total[3], total[4]
    );
    band_table(&mut s);
    study_sections(&mut s, &rows, tables);
    s.push_str(super::figures::VERIFY);
    settings(&mut s, full_settings, quick);
    s
}

fn settings(s: &mut String, full_settings: Option<&Measured>, quick: &Measured) {
    let _ = writeln!(s, "\n<a id=\"settings\"></a>\n## Settings, quick mode and the check\n");
    let _ = writeln!(
        s,
        "The full settings are the scenario files as shipped. CI cannot afford \
         every full run, so the report also computes every number under the quick settings, which \
         differ only as listed here; [validation.json](validation.json) keeps both sets (`full`, \
         `quick`) and the verdicts of the tables. `cargo xtask report --check` recomputes the quick set \
         and `--check --full` the full one, and each fails, listing study, quantity, committed and \
         recomputed value and tolerance, when a number differs by more than \
         max({CHECK_RELATIVE:e}·|committed|, {CHECK_ABSOLUTE:e}) in its own unit, or when a number \
         appears or disappears; it also renders this file from the committed numbers and fails when \
         the text or a verdict differs. The runs are seeded, so the tolerance only absorbs rounding \
         differences between machines.\n"
    );
    for sh in quick_shortenings() {
        let _ = writeln!(s, "- `{}`: {}", sh.study, sh.change);
    }
    let Some(full) = full_settings else {
        return;
    };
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
        "\nNumbers that the quick settings change ({} of {}):\n",
        changed.len(),
        quick.numbers.len()
    );
    if !changed.is_empty() {
        let _ = writeln!(s, "| number | full | quick |\n|---|---|---|");
        for (id, f, q) in &changed {
            let _ = writeln!(s, "| `{id}` | {} | {} |", fmt(*f), fmt(*q));
        }
    }
}
