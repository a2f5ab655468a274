//! `cargo xtask sweep SPEC.ron [--out DIR] [--jobs N] [--no-timeseries]`: the runs of a sweep
//! file in parallel (rild_studies::sweep), resuming from what `--out` holds, with a progress
//! bar; one row per run in `results.csv`, and its numeric columns in `results.npy`
//! (named in `results.json`). An `ida` sweep file runs wave by wave (hunt and fill) and writes
//! its curves, capacities and lognormal fragilities beside the tables (`ida.json`,
//! `fragility.json`, `fragility.csv`, `ida-curves.svg`, `fragility.svg`).

use std::path::PathBuf;

use rild_studies::sweep::{SweepOptions, SweepSpec, run_sweep};
use rild_study_kit::Observer;

/// Arguments of `sweep`.
#[derive(clap::Args)]
pub struct Args {
    /// Sweep file (RON): `study`, shared `set` overrides, a `grid` and/or a list of `runs`, or
    /// an `ida` block (fixtures/sweeps/ has examples; docs/python.md describes them).
    pub spec: PathBuf,
    /// Output folder; default `target/rild/sweep/<file stem>`.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Parallel runs (default: one per core).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Delete each run's timeseries.csv once its row is written.
    #[arg(long)]
    pub no_timeseries: bool,
}

/// The progress bar on stderr; failures and the resume note on stdout above it.
struct Bar(indicatif::ProgressBar);

impl Observer for Bar {
    fn case_started(&self, _label: &str, steps: usize) {
        self.0.set_length(steps as u64);
    }

    fn case_progress(&self, done: usize) {
        self.0.set_position(done as u64);
    }

    fn report(&self, text: &str) {
        // Not a terminal: indicatif draws nothing, `println` included.
        if self.0.is_hidden() {
            eprintln!("{text}");
        } else {
            self.0.println(text);
        }
    }
}

/// Runs the sweep.
pub fn run(args: &Args) -> crate::Result {
    let spec = SweepSpec::read(&args.spec)?;
    let stem = args.spec.file_stem().map_or_else(|| "sweep".into(), |s| s.to_string_lossy().into_owned());
    let out_dir = args.out.clone().unwrap_or_else(|| PathBuf::from("target/rild/sweep").join(stem));
    if let Some(jobs) = args.jobs {
        // Before anything else touches rayon's global pool, which the sweep runs on.
        rayon::ThreadPoolBuilder::new()
            .num_threads(jobs)
            .build_global()
            .map_err(|e| format!("--jobs {jobs}: cannot size the thread pool: {e}"))?;
    }
    let options = SweepOptions { out_dir, keep_timeseries: !args.no_timeseries };
    let bar = indicatif::ProgressBar::new(0);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{pos:>5}/{len} runs [{bar:40}] {elapsed_precise} eta {eta}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let start = std::time::Instant::now();
    let report = run_sweep(&spec, &options, &Bar(bar.clone()))?;
    bar.finish_and_clear();
    let ran = report.rows.len().saturating_sub(report.skipped);
    let wall = start.elapsed().as_secs_f64();
    let busy: f64 = report
        .rows
        .iter()
        .flat_map(|r| r.iter())
        .filter(|(n, _)| n == "seconds")
        .filter_map(|(_, v)| v.as_f64())
        .sum();
    crate::print_out(&format!(
        "{} runs: {ran} ran, {} skipped (row present), {} failed; {wall:.1} s wall; {busy:.1} s summed over every row's own run time\nwrote {}, {} and {}\n",
        report.rows.len() + report.failed.len(),
        report.skipped,
        report.failed.len(),
        report.tables[0].display(),
        report.tables[1].display(),
        report.tables[2].display(),
    ))?;
    if !report.ida_files.is_empty() {
        let files: Vec<String> = report.ida_files.iter().map(|p| p.display().to_string()).collect();
        crate::print_out(&format!("IDA: wrote {}\n", files.join(", ")))?;
    }
    if report.failed.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "{} runs failed (listed above); rerun the same command to retry only them",
            report.failed.len()
        )
        .into())
    }
}
