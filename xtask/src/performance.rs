//! `cargo xtask performance [--out docs/performance.md]`: measures what the project says about
//! its speed and writes it as one page, with the host, the date and the load in its header.
//!
//! Each section is measured here or by a child process this command starts, and names the
//! command that produced its numbers. A section whose tool is missing (valgrind, openseespy,
//! QEMU, the Python package) says so instead of a number. Nothing here is a test: the numbers
//! depend on the machine and on what else it runs, which is why the header records both.
//!
//! - `step`: the full RTHS step and the building alone, timed in this process on the library's
//!   loops (what `cargo xtask bench` times);
//! - `tools`: instructions per step under callgrind, and the children: the main job's wall time,
//!   paced mode, the firmware check, the OpenSees comparisons and the Python throughput;
//! - `criterion`: the crates' criterion benches, read back from criterion's JSON;
//! - `host`: the header (CPU, memory, load, toolchain, commit, date);
//! - `render`: the Markdown, from the numbers alone (its tests use fixed numbers).

mod child;
mod criterion;
mod host;
mod render;
mod step;
mod tools;

use std::path::{Path, PathBuf};

use clap::{Args as ClapArgs, ValueEnum};

use render::{Measured, Page};

/// Options of `cargo xtask performance`.
#[derive(ClapArgs)]
pub struct Args {
    /// The page to write (atomically).
    #[arg(long, default_value = "docs/performance.md")]
    out: PathBuf,
    /// Timed repetitions of each loop over the whole record (the median is reported).
    #[arg(long, default_value_t = 7)]
    step_repetitions: usize,
    /// Runs of the main job (`rths base-isolated`) as a child process (the median is reported).
    #[arg(long, default_value_t = 3)]
    main_job_runs: usize,
    /// Sections not to measure (repeatable); each then says it was skipped.
    #[arg(long, value_enum)]
    skip: Vec<Section>,
    /// A line for the header about the conditions (e.g. what else the machine is running).
    #[arg(long)]
    note: Option<String>,
    /// Python interpreter for the peer comparisons and the Python package.
    #[arg(long, default_value = "python3")]
    python: String,
    /// Folder for the children's outputs, logs and raw data (created; default
    /// `<target>/performance/<unix time>`).
    #[arg(long)]
    work: Option<PathBuf>,
}

/// The sections that can be skipped.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Section {
    /// Instructions per step under callgrind.
    Callgrind,
    /// The main job's wall time.
    MainJob,
    /// Paced mode's deadline misses and latencies.
    Paced,
    /// OpenSees on the building alone (benches/peers/opensees_base_isolated.py).
    Opensees,
    /// OpenSees coupled to rild's site (examples/opensees/run.sh).
    Coupled,
    /// The crates' criterion benches.
    Criterion,
    /// The firmware check on QEMU's Cortex-M4F.
    Firmware,
    /// The Python package's per-run time and sweep throughput.
    Python,
}

/// Where things are, and the options every section reads.
pub(crate) struct Setting<'a> {
    /// The repository root.
    pub root: PathBuf,
    /// This run's own folder (created by this command).
    pub work: PathBuf,
    /// This program, for the child processes.
    pub exe: PathBuf,
    pub args: &'a Args,
}

impl Setting<'_> {
    fn skipped(&self, section: Section) -> bool {
        self.args.skip.contains(&section)
    }
}

/// Runs one section unless skipped; a failure becomes the section's text, not an error of the
/// whole command, so one missing tool does not lose the other numbers.
fn section<T>(
    setting: &Setting,
    which: Section,
    measure: impl FnOnce() -> crate::Result<Measured<T>>,
) -> Measured<T> {
    if setting.skipped(which) {
        return Measured::NotRun("skipped (`--skip`)".to_owned());
    }
    let name = which.to_possible_value().map(|v| v.get_name().to_owned()).unwrap_or_default();
    eprintln!("performance: {name} …");
    measure().unwrap_or_else(|e| Measured::NotRun(format!("failed: {e}")))
}

/// Runs the command.
pub fn run(args: &Args) -> crate::Result {
    if args.step_repetitions == 0 || args.main_job_runs == 0 {
        return Err("--step-repetitions and --main-job-runs must be at least 1".into());
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap_or(Path::new(".")).to_path_buf();
    let target = std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root.join("target"), PathBuf::from);
    let work = match &args.work {
        Some(w) => w.clone(),
        None => target.join("performance").join(host::unix_seconds().to_string()),
    };
    std::fs::create_dir_all(work.parent().unwrap_or(Path::new(".")))
        .map_err(|e| format!("{}: {e}", work.display()))?;
    // A fresh folder: this run writes only below a path it created.
    std::fs::create_dir(&work).map_err(|e| format!("{}: {e} (choose a new --work)", work.display()))?;
    let exe = std::env::current_exe().map_err(|e| format!("cannot find this program's path: {e}"))?;
    let setting = Setting { root, work, exe, args };
    let quoted = |a: String| if a.contains(' ') { format!("'{a}'") } else { a };
    let command = std::iter::once("cargo xtask".to_owned())
        .chain(std::env::args().skip(1).map(quoted))
        .collect::<Vec<_>>()
        .join(" ");
    let header = host::Header::before(&setting.root, args.note.clone(), command);

    eprintln!("performance: step …");
    let steps = step::measure(args.step_repetitions)
        .map_or_else(|e| Measured::NotRun(format!("failed: {e}")), Measured::Done);
    let instructions = section(&setting, Section::Callgrind, || tools::callgrind(&setting));
    let main_job = section(&setting, Section::MainJob, || tools::main_job(&setting));
    let paced = section(&setting, Section::Paced, || tools::paced(&setting));
    let opensees = section(&setting, Section::Opensees, || tools::opensees(&setting, &steps));
    let coupled = section(&setting, Section::Coupled, || tools::coupled(&setting));
    let criterion = section(&setting, Section::Criterion, || criterion::run(&setting));
    let firmware = section(&setting, Section::Firmware, || tools::firmware(&setting));
    let python = section(&setting, Section::Python, || tools::python(&setting));

    let page = Page {
        header: header.after(),
        steps,
        instructions,
        main_job,
        paced,
        opensees,
        coupled,
        criterion,
        firmware,
        python,
    };
    rild_study_kit::outputs::write_text(&args.out, &render::render(&page))?;
    crate::print_out(&format!(
        "wrote {} (raw outputs and logs in {})\n",
        args.out.display(),
        setting.work.display()
    ))
}
