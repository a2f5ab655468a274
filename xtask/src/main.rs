//! `cargo xtask`: the command-line front end of the rild workspace.
//!
//! Each subcommand lives in its own module with an `Args` struct (clap derive) and a
//! `run(args) -> Result<(), Box<dyn Error>>`; adding one means adding a module and a variant
//! of [`Command`].

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// mimalloc, not the system allocator: glibc's dynamic mmap threshold moved the large per-record
/// buffers onto the heap once the first was freed, and a run's peak memory grew with its record
/// count (100 records: 334 MB, against 53 MB with a fixed threshold); see ARCHITECTURE.md.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

mod aliases;
mod bench;
mod firmware_check;
mod fuzz;
mod modal;
mod opensees_site;
mod performance;
mod report;
mod response;
mod run;
mod sweep;

#[cfg(test)]
mod cli_properties;

/// Result type of every subcommand.
type Result<T = ()> = std::result::Result<T, Box<dyn std::error::Error>>;

#[derive(Parser)]
#[command(name = "cargo xtask", about = "rild workspace tasks: analyses, scenarios and reports")]
struct Cli {
    /// Memory an input may imply before it is refused (GiB); every command sizes its buffers
    /// (samples, FFT length, DOFs, runs) against it before allocating.
    #[arg(long, global = true, default_value_t = 4.0)]
    memory_budget_gib: f64,
    /// Floating-point operations one analysis step may take before it is refused (Gflop).
    #[arg(long, global = true, default_value_t = 1000.0)]
    work_budget_gflop: f64,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Natural frequencies, damping ratios and mode shapes of a structure fixture.
    Modal(modal::Args),
    /// ns per step and real-time factor of the base-isolated hybrid-simulation loop.
    Bench(bench::Args),
    /// Run any study by name (`cargo xtask run --list` lists them): `cargo xtask run
    /// base-isolated [flags]`.
    Run(run::RunArgs),
    /// Real-time hybrid simulations (docs/studies.md §1, §2, §4, §8); aliases of `run <study>`.
    Rths(aliases::RthsArgs),
    /// Shake-table tests (docs/studies.md §3): `cargo xtask shake-table specimen`, an alias of
    /// `run shake-table-specimen`.
    ShakeTable(aliases::ShakeTableArgs),
    /// Response of a structure with devices to a ground motion: timeseries.csv and summary.json.
    Response(response::Args),
    /// Studies beside the RTHS runs (numerical, background and beyond-the-source studies,
    /// docs/studies.md): `cargo xtask study passive`, an alias of `run passive`.
    Study(aliases::StudyCommandArgs),
    /// rild's damper, controller and actuator as the experimental site behind OpenSees'
    /// `adapter` element (docs/opensees.md).
    OpenseesSite(opensees_site::Args),
    /// The vehicle-suspension study on the quarter car (docs/studies.md §5), an alias of `run
    /// suspension`.
    Suspension(run::StudyArgs),
    /// Every controller on an emulated Cortex-M4F (QEMU) against the host's f32 run: bit
    /// exactness, instructions per step, flash, RAM and stack (examples/firmware/README.md).
    FirmwareCheck(firmware_check::Args),
    /// Every study against the source's statements: docs/validation.md (`--check` verifies it).
    Report(report::Args),
    /// Measures the loops, the main job, the peers, the benches and the firmware, and writes
    /// docs/performance.md with the host, date and load in its header (takes minutes).
    Performance(performance::Args),
    /// Coverage-guided fuzzing (libFuzzer) of the readers, loaders and `--set`, bounded in time.
    Fuzz(fuzz::Args),
    /// A parameter sweep (records × scales × η × controllers × overrides) in parallel,
    /// resumable, one row per run in results.csv and results.npy.
    Sweep(sweep::Args),
}

/// Writes `text` to stdout; a reader that stops early (`| head`) closes the pipe, which is not
/// an error.
fn print_out(text: &str) -> Result {
    use std::io::Write as _;
    match std::io::stdout().lock().write_all(text.as_bytes()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        other => Ok(other?),
    }
}

/// The budgets the flags give (bytes, flop), range-checked.
fn budgets(cli: &Cli) -> Result<(u64, u64)> {
    let bytes = cli.memory_budget_gib * f64::from(1u32 << 30);
    if !(1.0..1.8e19).contains(&bytes) {
        return Err(format!(
            "--memory-budget-gib {}: must be positive and below 1.6e10",
            cli.memory_budget_gib
        )
        .into());
    }
    let flops = cli.work_budget_gflop * 1e9;
    if !(1.0..1.8e19).contains(&flops) {
        return Err(format!(
            "--work-budget-gflop {}: must be positive and below 1.8e10",
            cli.work_budget_gflop
        )
        .into());
    }
    #[allow(clippy::cast_sign_loss, reason = "checked positive and in range above")]
    let limits = (bytes as u64, flops as u64);
    Ok(limits)
}

/// Sets the process-wide budgets from the flags.
fn set_budgets(cli: &Cli) -> Result {
    let (bytes, flops) = budgets(cli)?;
    rild_structures::budget::set_limit_bytes(bytes);
    rild_structures::budget::set_limit_flops(flops);
    Ok(())
}

/// SIGINT/SIGTERM: the first asks every loop to stop at its next step boundary (the runner
/// then writes what was computed, marked incomplete); a second one exits at once.
fn install_stop_handler() {
    let result = ctrlc::set_handler(|| {
        if rild_rths::interrupt::requested() {
            std::process::exit(130);
        }
        rild_rths::interrupt::request();
        eprintln!("\nstopping at the next step; interrupt again to quit at once");
    });
    if let Err(e) = result {
        eprintln!(
            "warning: no SIGINT/SIGTERM handler ({e}); an interrupted run leaves only its staging folder"
        );
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    if let Err(e) = set_budgets(&cli) {
        eprintln!("error: {e}");
        return ExitCode::FAILURE;
    }
    install_stop_handler();
    let result = match cli.command {
        Command::Modal(args) => modal::run(&args),
        Command::Run(args) => run::run(&args),
        Command::Rths(args) => aliases::rths(&args),
        Command::ShakeTable(args) => aliases::shake_table(&args),
        Command::Bench(args) => bench::run(&args),
        Command::Response(args) => response::run(&args),
        Command::Study(args) => aliases::study(&args),
        Command::Suspension(args) => aliases::suspension(&args),
        Command::FirmwareCheck(args) => firmware_check::run(&args),
        Command::Report(args) => report::run(&args),
        Command::Performance(args) => performance::run(&args),
        Command::OpenseesSite(args) => opensees_site::run(&args),
        Command::Fuzz(args) => fuzz::run(&args),
        Command::Sweep(args) => sweep::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
