//! `cargo xtask report [--quick] [--check [--full]]`: runs every study through
//! `rild_report` and writes, previews or checks `docs/validation.md`.

use std::fmt::Write as _;
use std::path::PathBuf;

use rild_report::{self as report, Committed, Mode};

/// Arguments of `cargo xtask report`.
#[derive(clap::Args)]
pub struct Args {
    /// Run the quick settings only; the report's tables then show them and say so (and the
    /// JSON has no full set for `--check --full`).
    #[arg(long)]
    quick: bool,
    /// Recompute the numbers and compare them with `docs/validation.json` (the quick set, or
    /// the full one with `--full`); exits non-zero listing every differing number.
    #[arg(long)]
    check: bool,
    /// With `--check`: compare the full set instead of the quick one.
    #[arg(long, requires = "check")]
    full: bool,
    /// Folder of `validation.md`, `validation.json` and `figures/`.
    #[arg(long, default_value = "docs")]
    docs: PathBuf,
    /// Folder for the studies' own outputs.
    #[arg(long, default_value = "target/rild/report")]
    work: PathBuf,
}

fn progress() -> impl FnMut(&str, Mode) {
    let started = std::time::Instant::now();
    move |study, mode| eprintln!("[{:>6.1} s] {mode:?}: {study}", started.elapsed().as_secs_f64())
}

fn timings(m: &report::Measured) -> String {
    let parts: Vec<String> = m.seconds.iter().map(|(s, t)| format!("{s} {t:.1} s")).collect();
    parts.join(", ")
}

/// Runs the report.
pub fn run(args: &Args) -> crate::Result {
    let mut p = progress();
    if args.check {
        let path = args.docs.join("validation.json");
        let committed = Committed::read(&path)?;
        let mode = if args.full { Mode::Full } else { Mode::Quick };
        let recomputed = report::measure(mode, &args.work, &mut p)?;
        let reference = if args.full { &committed.full } else { &committed.quick };
        if reference.is_empty() {
            return Err(format!(
                "{} has no {mode:?} numbers to check (written by `report --quick`?)",
                path.display()
            )
            .into());
        }
        let differences = report::compare(reference, &recomputed);
        crate::print_out(&format!("timings: {}\n", timings(&recomputed)))?;
        let problems = report::check_rendered(&args.docs, &committed)?;
        if !problems.is_empty() {
            let mut text = format!("{} problems with the committed report:\n", problems.len());
            for p in &problems {
                let _ = writeln!(text, "  {p}");
            }
            crate::print_out(&text)?;
        }
        if differences.is_empty() && problems.is_empty() {
            return crate::print_out(&format!(
                "report check passed: {} numbers ({mode:?} settings) match {}; {} verdicts and {} as rendered\n",
                reference.len(),
                path.display(),
                committed.verdicts.len(),
                args.docs.join("validation.md").display()
            ));
        }
        if differences.is_empty() {
            return Err(format!("{} problems with the committed report", problems.len()).into());
        }
        let mut text = format!(
            "{} of {} numbers differ from {} ({mode:?} settings):\n{:<24} {:<58} {:>14} {:>14} {:>10}\n",
            differences.len(),
            reference.len(),
            path.display(),
            "study",
            "quantity",
            "committed",
            "recomputed",
            "tolerance"
        );
        for d in &differences {
            let _ = writeln!(
                text,
                "{:<24} {:<58} {:>14.6e} {:>14.6e} {:>10.1e}   ({})",
                d.study, d.quantity, d.committed, d.recomputed, d.tolerance, d.id
            );
        }
        crate::print_out(&text)?;
        return Err(format!(
            "{} numbers differ; rerun `cargo xtask report` if the change is intended",
            differences.len()
        )
        .into());
    }
    if args.quick {
        let quick = report::measure(Mode::Quick, &args.work, &mut p)?;
        let written = report::write(&args.docs, None, &quick)?;
        return crate::print_out(&format!(
            "timings (quick): {}\nwrote {} files\n",
            timings(&quick),
            written.len()
        ));
    }
    let full = report::measure(Mode::Full, &args.work, &mut p)?;
    let quick = report::measure(Mode::Quick, &args.work, &mut p)?;
    let written = report::write(&args.docs, Some(&full), &quick)?;
    crate::print_out(&format!(
        "timings (full): {}\ntimings (quick): {}\nwrote {} files: {}\n",
        timings(&full),
        timings(&quick),
        written.len(),
        written.iter().map(|w| w.display().to_string()).collect::<Vec<_>>().join(", ")
    ))
}
