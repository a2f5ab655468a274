//! `cargo xtask firmware-check`: runs every controller case of `examples/firmware` on an
//! emulated Cortex-M4F (QEMU `netduinoplus2`, STM32F405 at 168 MHz) and on the host in `f32`,
//! and checks that the target computes what the host computes, bit for bit; reports per case
//! the instructions per step, flash (code reachable from the step), RAM (state and peak stack)
//! and the share of a 500 µs period.
//!
//! How each number is obtained (details in examples/firmware/README.md):
//! - instructions: QEMU runs with `-icount shift=0` (one instruction per virtual ns); the
//!   firmware reads SysTick (168 MHz core clock) before and after each step; the ticks are
//!   converted with the firmware's calibration loop (`asm::delay`, `2(n + 1)` instructions)
//!   and the `null` case's overhead is subtracted;
//! - stack: the firmware paints the stack below its step loop; after the run QEMU's monitor
//!   dumps the RAM and the deepest overwritten word gives the peak;
//! - flash: `llvm-size` for the images, `llvm-nm` and `llvm-objdump` for the code reachable
//!   from each case's step function (its callees, panic machinery listed apart).
//!
//! Then `c_main` does the same for the C API's no-allocator build linked into a C `main`
//! (bit for bit against the host's Rust run, and no panic path from any exported function).

mod c_main;
mod qemu;
mod size;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use clap::Args as ClapArgs;

/// Options of `cargo xtask firmware-check`.
#[derive(ClapArgs)]
pub struct Args {
    /// Seconds one QEMU run may take before it is killed and the check fails.
    #[arg(long, default_value_t = 60)]
    qemu_timeout_s: u64,
    /// Folder for the inputs, outputs and RAM dumps (default: `<target>/firmware-check`).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print one JSON object (`{"cases": [...], ...}`) and nothing else; failures still end
    /// the check with an error.
    #[arg(long)]
    json: bool,
}

/// The cases in table order (their names as `rild_firmware::Case::name` spells them), and the
/// step function each one runs (several cases share one).
const CASES: [(&str, &str); 11] = [
    ("null", ""),
    ("cfb", "step_cfb"),
    ("adaptive-vd", "step_adaptive"),
    ("adaptive-ad", "step_adaptive"),
    ("adaptive-res", "step_adaptive"),
    ("kalman-mcfb", "step_kalman_mcfb"),
    ("mr-inverse", "step_mr_inverse"),
    ("clipped-optimal", "step_clipped_optimal"),
    ("overdriven-clipped", "step_overdriven"),
    ("lag-aware", "step_lag_aware"),
    ("lag-aware-corrected", "step_lag_aware"),
];
const PANIC_CASE: &str = "panic-self-test";
const INPUTS: [&str; 2] = ["clean", "faults"];
/// Core clock (Hz) the cycle estimate and the period share assume, and the loop period (s).
const CLOCK_HZ: f64 = 168e6;
const PERIOD_S: f64 = 500e-6;
/// Cycles per instruction assumed for the estimate: an upper figure for this code on a
/// Cortex-M4 (most ALU and FPU instructions take 1 cycle, loads 2, taken branches 2–4,
/// `VDIV`/`VSQRT` 14); not measured, QEMU models no cycle timing.
const CYCLES_PER_INSTRUCTION: f64 = 2.0;
const OUTPUT_HEADER_BYTES: usize = 16;
const OUTPUT_FIELDS: usize = 2;

/// Where the pieces are.
struct Paths {
    root: PathBuf,
    target: PathBuf,
    firmware: PathBuf,
    target_dir: PathBuf,
    work: PathBuf,
    record: PathBuf,
}

impl Paths {
    fn new(args: &Args) -> Self {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap_or(Path::new(".")).to_path_buf();
        let target = std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root.join("target"), PathBuf::from);
        Self {
            root: root.clone(),
            target: target.clone(),
            firmware: root.join("examples/firmware"),
            target_dir: target.join("firmware"),
            work: args.out.clone().unwrap_or_else(|| target.join("firmware-check")),
            record: root.join("crates/rild-control/tests/data/hachinohe-ns-20s.txt"),
        }
    }

    fn elf(&self, name: &str) -> PathBuf {
        self.target_dir.join("thumbv7em-none-eabihf/release").join(name)
    }
}

/// Runs `command`, failing with its stderr when it fails.
fn run_tool(command: &mut Command, what: &str) -> crate::Result<String> {
    let output = command.output().map_err(|e| format!("{what}: cannot start ({e}); is it installed?"))?;
    if !output.status.success() {
        return Err(format!(
            "{what} failed ({}):\n{}{}",
            output.status,
            String::from_utf8_lossy(&output.stdout),
            String::from_utf8_lossy(&output.stderr)
        )
        .into());
    }
    Ok(String::from_utf8_lossy(&output.stdout).into_owned())
}

fn host_triple() -> crate::Result<String> {
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".to_owned());
    let info = run_tool(Command::new(rustc).arg("-vV"), "rustc -vV")?;
    info.lines()
        .find_map(|l| l.strip_prefix("host: "))
        .map(str::to_owned)
        .ok_or_else(|| "rustc -vV printed no host line".into())
}

/// Builds the firmware (for the Cortex-M4F) and the host tool (for the host), both from the
/// firmware's own `Cargo.lock`; returns the host tool's path.
fn build(paths: &Paths) -> crate::Result<PathBuf> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned());
    // The firmware folder's .cargo/config.toml (target, linker script) applies from there.
    run_tool(
        Command::new(&cargo)
            .current_dir(&paths.firmware)
            .args(["build", "--release", "--locked", "--target-dir"])
            .arg(&paths.target_dir),
        "cargo build (firmware, thumbv7em-none-eabihf)",
    )?;
    let host = host_triple()?;
    run_tool(
        Command::new(&cargo)
            .current_dir(&paths.firmware)
            .args([
                "build",
                "--release",
                "--locked",
                "--features",
                "host",
                "--bin",
                "rild-firmware-host",
                "--target",
                &host,
                "--target-dir",
            ])
            .arg(&paths.target_dir),
        "cargo build (firmware host tool)",
    )?;
    Ok(paths.target_dir.join(host).join("release/rild-firmware-host"))
}

/// How a case's target outputs compare with the host's.
#[derive(Default)]
struct Comparison {
    values: usize,
    identical: usize,
    /// Both NaN with different bit patterns (sign or payload of a NaN the FPU generated).
    nan_payload: usize,
    different: usize,
    worst_relative: f64,
    non_finite: usize,
}

fn read_outputs(path: &Path) -> crate::Result<(Vec<u8>, Vec<f32>)> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let (header, data) = bytes
        .split_at_checked(OUTPUT_HEADER_BYTES)
        .ok_or_else(|| format!("{}: shorter than its header", path.display()))?;
    if &header[..8] != b"RILDFWO1" || data.len() % (4 * OUTPUT_FIELDS) != 0 {
        return Err(format!("{}: not an output file of whole rows", path.display()).into());
    }
    let values = data.chunks_exact(4).map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect();
    Ok((header.to_vec(), values))
}

fn compare(host_path: &Path, target_path: &Path) -> crate::Result<Comparison> {
    let (host_header, host) = read_outputs(host_path)?;
    let (target_header, target) = read_outputs(target_path)?;
    if host_header != target_header || host.len() != target.len() {
        return Err(format!(
            "{} and {}: different headers or lengths",
            host_path.display(),
            target_path.display()
        )
        .into());
    }
    let mut peak = [0.0_f32; OUTPUT_FIELDS];
    for (i, h) in host.iter().enumerate() {
        if h.is_finite() {
            peak[i % OUTPUT_FIELDS] = peak[i % OUTPUT_FIELDS].max(h.abs());
        }
    }
    let mut c = Comparison { values: host.len(), ..Comparison::default() };
    for (i, (h, t)) in host.iter().zip(&target).enumerate() {
        if !h.is_finite() {
            c.non_finite += 1;
        }
        if h.to_bits() == t.to_bits() {
            c.identical += 1;
        } else if h.is_nan() && t.is_nan() {
            c.nan_payload += 1;
        } else {
            c.different += 1;
            let scale = f64::from(peak[i % OUTPUT_FIELDS]).max(f64::MIN_POSITIVE);
            c.worst_relative = c.worst_relative.max((f64::from(*h) - f64::from(*t)).abs() / scale);
        }
    }
    Ok(c)
}

/// One case's measurements on the clean input.
struct Row {
    name: &'static str,
    mean_ticks: f64,
    max_ticks: u32,
    max_step: usize,
    state_bytes: u64,
    stack_bytes: u32,
    code: Option<size::Reach>,
    clean: Comparison,
    faults: Comparison,
}

/// Runs the check.
pub fn run(args: &Args) -> crate::Result {
    let started = Instant::now();
    let paths = Paths::new(args);
    let timeout = Duration::from_secs(args.qemu_timeout_s);
    let qemu_version = run_tool(Command::new("qemu-system-arm").arg("--version"), "qemu-system-arm")?;
    let host_tool = build(&paths)?;
    let prepared = run_tool(
        Command::new(&host_tool).arg("prepare").arg(&paths.record).arg(&paths.work),
        "rild-firmware-host prepare",
    )?;
    let qemu_elf = paths.elf("rild-firmware-qemu");
    let symbols = size::Symbols::read(&qemu_elf)?;

    let mut rows = Vec::new();
    let mut calibration = None;
    for (name, step) in CASES {
        let mut comparisons = Vec::new();
        let mut clean_run = None;
        for input in INPUTS {
            let dir = paths.work.join(input).join(name);
            run_tool(Command::new(&host_tool).arg("replay").arg(&dir), "rild-firmware-host replay")?;
            let run = qemu::run(&qemu_elf, &dir, timeout)?;
            let outcome = run.finished().map_err(|why| format!("{input}/{name}: {why}"))?;
            comparisons.push(compare(&dir.join("host-output.bin"), &dir.join("target-output.bin"))?);
            if input == "clean" {
                calibration.get_or_insert(outcome.calibration);
                clean_run = Some(outcome);
            }
        }
        let outcome = clean_run.ok_or("no clean run")?;
        let ticks = qemu::read_ticks(&paths.work.join("clean").join(name).join("ticks.bin"))?;
        let (max_step, max_ticks) =
            ticks.iter().copied().enumerate().max_by_key(|&(_, t)| t).ok_or("no steps recorded")?;
        let mean_ticks = ticks.iter().map(|&t| f64::from(t)).sum::<f64>() / ticks.len() as f64;
        let faults = comparisons.pop().ok_or("no faults run")?;
        let clean = comparisons.pop().ok_or("no clean run")?;
        let code = if step.is_empty() { None } else { Some(symbols.reach(step)?) };
        rows.push(Row {
            name,
            mean_ticks,
            max_ticks,
            max_step,
            state_bytes: outcome.state_bytes,
            stack_bytes: outcome.stack_bytes,
            code,
            clean,
            faults,
        });
    }

    // The panic handler reports: the self-test case must end QEMU with its message and 101.
    let dir = paths.work.join("clean").join(PANIC_CASE);
    let panic_run = qemu::run(&qemu_elf, &dir, timeout)?;
    let panic_report = panic_run.panicked().map_err(|why| format!("{PANIC_CASE}: {why}"))?;

    // The static panic search must see the self-test's panic, and no step may reach one.
    if symbols.reach("step_panic")?.panic_entries.is_empty() {
        return Err("the panic search found no panic path in step_panic, which panics".into());
    }

    let (instructions, ticks) = calibration.ok_or("no calibration")?;
    let per_tick = instructions as f64 / ticks as f64;
    let images = [size::image(&qemu_elf)?, size::image(&paths.elf("rild-firmware-example"))?];
    let qemu_version = qemu_version.lines().next().unwrap_or("");
    if !args.json {
        let text =
            report(&rows, per_tick, (instructions, ticks), &images, &panic_report, qemu_version, &prepared);
        crate::print_out(&text)?;
    }
    let c = c_main::check(&paths.root, &paths.target, &paths.work, timeout)?;
    if !args.json {
        crate::print_out(&c.text)?;
    }
    let mut failures: Vec<String> = rows
        .iter()
        .flat_map(|r| {
            [("clean", &r.clean), ("faults", &r.faults)].into_iter().filter(|(_, c)| c.different > 0).map(
                |(input, c)| {
                    format!(
                        "{input}/{}: {} of {} values differ (worst {:.3e} of the peak)",
                        r.name, c.different, c.values, c.worst_relative
                    )
                },
            )
        })
        .collect();
    failures.extend(rows.iter().filter_map(|r| {
        let code = r.code.as_ref()?;
        (!code.panic_entries.is_empty())
            .then(|| format!("{}: the step can reach {}", r.name, code.panic_entries.join(", ")))
    }));
    failures.extend(c.failures);
    if !failures.is_empty() {
        return Err(format!("target and host differ:\n{}", failures.join("\n")).into());
    }
    if args.json {
        return crate::print_out(&format!("{}\n", json_report(&rows, per_tick, qemu_version)));
    }
    crate::print_out(&format!("firmware-check passed in {:.1} s\n", started.elapsed().as_secs_f64()))
}

/// Instructions of a step that took `ticks` SysTick ticks, the `null` case's overhead off.
fn instructions(ticks: f64, null_ticks: f64, per_tick: f64) -> f64 {
    (ticks - null_ticks) * per_tick
}

/// The table as one JSON object: per case the instructions per step (mean and worst on the
/// clean input, the worst one's index), its share of the period, state, stack, step code and
/// the bit-identical counts.
fn json_report(rows: &[Row], per_tick: f64, qemu_version: &str) -> serde_json::Value {
    let null_ticks = rows.first().map_or(0.0, |r| r.mean_ticks);
    let period_cycles = CLOCK_HZ * PERIOD_S;
    let share = |insns: f64| 100.0 * insns * CYCLES_PER_INSTRUCTION / period_cycles;
    let cases: Vec<serde_json::Value> = rows
        .iter()
        .map(|r| {
            let mean = instructions(r.mean_ticks, null_ticks, per_tick);
            let max = instructions(f64::from(r.max_ticks), null_ticks, per_tick);
            serde_json::json!({
                "name": r.name,
                "instructions_mean": mean,
                "instructions_max": max,
                "max_step": r.max_step,
                "max_over_mean": if mean > 0.0 { serde_json::json!(max / mean) } else { serde_json::Value::Null },
                "percent_of_period_mean": share(mean),
                "percent_of_period_max": share(max),
                "step_code_bytes": r.code.as_ref().map(|c| c.bytes),
                "state_bytes": r.state_bytes,
                "peak_stack_bytes": r.stack_bytes,
                "clean": {"values": r.clean.values, "identical": r.clean.identical},
                "faults": {
                    "values": r.faults.values,
                    "identical": r.faults.identical,
                    "nan_payload": r.faults.nan_payload,
                },
            })
        })
        .collect();
    serde_json::json!({
        "qemu": qemu_version,
        "instructions_per_tick": per_tick,
        "null_overhead_ticks": null_ticks,
        "cycles_per_instruction": CYCLES_PER_INSTRUCTION,
        "period_cycles": period_cycles,
        "cases": cases,
    })
}

fn report(
    rows: &[Row],
    per_tick: f64,
    calibration: (u64, u64),
    images: &[size::Image; 2],
    panic_report: &str,
    qemu_version: &str,
    prepared: &str,
) -> String {
    let mut out = String::new();
    let null_ticks = rows.first().map_or(0.0, |r| r.mean_ticks);
    let period_cycles = CLOCK_HZ * PERIOD_S;
    let _ = writeln!(out, "{qemu_version}, machine netduinoplus2 (Cortex-M4F), -icount shift=0");
    let _ = writeln!(out, "{}", prepared.trim());
    let _ = writeln!(
        out,
        "calibration: {} instructions = {} SysTick ticks, {per_tick:.4} instructions per tick; null-case overhead {:.1} ticks per step subtracted",
        calibration.0, calibration.1, null_ticks
    );
    let _ = writeln!(
        out,
        "cycles estimated at {CYCLES_PER_INSTRUCTION} per instruction, {:.0} MHz, period {:.0} µs = {period_cycles:.0} cycles\n",
        CLOCK_HZ / 1e6,
        PERIOD_S * 1e6
    );
    let _ = writeln!(
        out,
        "| case | instructions/step mean | max (step) | est. cycles max | % of 500 µs mean / max | step code (B) | state (B) | peak stack (B) | clean: bit-identical | faults: bit-identical (NaN payload) |"
    );
    let _ = writeln!(out, "|---|---|---|---|---|---|---|---|---|---|");
    for r in rows {
        let mean = instructions(r.mean_ticks, null_ticks, per_tick);
        let max = instructions(f64::from(r.max_ticks), null_ticks, per_tick);
        let share = |insns: f64| 100.0 * insns * CYCLES_PER_INSTRUCTION / period_cycles;
        let code =
            r.code.as_ref().map_or_else(|| "–".to_owned(), |c| format!("{} ({} fns)", c.bytes, c.functions));
        let bits = |c: &Comparison| {
            if c.nan_payload > 0 {
                format!("{}/{} ({})", c.identical, c.values, c.nan_payload)
            } else {
                format!("{}/{}", c.identical, c.values)
            }
        };
        let _ = writeln!(
            out,
            "| {} | {mean:.0} | {max:.0} ({}) | {:.0} | {:.2} / {:.2} | {code} | {} | {} | {} | {} |",
            r.name,
            r.max_step,
            max * CYCLES_PER_INSTRUCTION,
            share(mean),
            share(max),
            r.state_bytes,
            r.stack_bytes,
            bits(&r.clean),
            bits(&r.faults),
        );
    }
    let _ = writeln!(out);
    let _ = writeln!(
        out,
        "panic paths reachable from the steps' code (direct branches): {}",
        rows.iter()
            .filter_map(|r| r.code.as_ref().map(|c| format!("{} {}", r.name, c.panic_entries.len())))
            .collect::<Vec<_>>()
            .join(", ")
    );
    for image in images {
        let _ = writeln!(
            out,
            "{}: flash {} B (vector table {}, text {}, rodata {}, data {}), static RAM {} B (data {}, bss {})",
            image.name,
            image.flash(),
            image.vector_table,
            image.text,
            image.rodata,
            image.data,
            image.ram(),
            image.data,
            image.bss
        );
    }
    let _ = writeln!(
        out,
        "non-finite host outputs on the fault input: {}",
        rows.iter().map(|r| format!("{} {}", r.name, r.faults.non_finite)).collect::<Vec<_>>().join(", ")
    );
    let _ = writeln!(out, "panic self-test: QEMU exited 101 with `{}`", panic_report.trim());
    out
}
