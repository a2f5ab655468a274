//! docs/performance.md from the numbers alone: no measuring here, so the tests render fixed
//! numbers.

use std::fmt::Write as _;
use std::time::Duration;

pub use super::host::Header;

/// A section's numbers, or why there are none.
pub enum Measured<T> {
    Done(T),
    NotRun(String),
}

/// What a child command printed, shown as it printed it.
pub struct Output {
    pub command: String,
    pub text: String,
}

/// ns per step of one loop over its repetitions.
pub struct LoopTime {
    pub name: String,
    /// Per step, from the wall time of each run.
    pub median_ns: f64,
    pub min_ns: f64,
    pub max_ns: f64,
    /// Per step, the median of the thread's on-CPU time of each run (when every run has one).
    pub cpu_median_ns: Option<f64>,
}

/// One timed run over the whole record: wall time and the thread's on-CPU time.
#[derive(Clone, Copy)]
pub struct RunTime {
    pub wall: Duration,
    pub cpu: Option<Duration>,
}

fn median_per_step(runs: impl Iterator<Item = Duration>, steps: usize) -> Vec<f64> {
    let mut ns: Vec<f64> = runs.map(|d| d.as_secs_f64() * 1e9 / steps.max(1) as f64).collect();
    ns.sort_by(f64::total_cmp);
    ns
}

impl LoopTime {
    /// From the times of each run over `steps` steps.
    pub fn of(name: &str, runs: &[RunTime], steps: usize) -> Self {
        let wall = median_per_step(runs.iter().map(|r| r.wall), steps);
        let cpu: Option<Vec<Duration>> = runs.iter().map(|r| r.cpu).collect();
        let cpu = cpu.map(|c| median_per_step(c.into_iter(), steps));
        Self {
            name: name.to_owned(),
            median_ns: wall.get(wall.len() / 2).copied().unwrap_or(f64::NAN),
            min_ns: wall.first().copied().unwrap_or(f64::NAN),
            max_ns: wall.last().copied().unwrap_or(f64::NAN),
            cpu_median_ns: cpu.and_then(|c| c.get(c.len() / 2).copied()),
        }
    }

    /// The time a step costs: on-CPU when known, wall otherwise.
    fn per_step_ns(&self) -> f64 {
        self.cpu_median_ns.unwrap_or(self.median_ns)
    }
}

/// The RTHS step section.
pub struct Steps {
    pub record: String,
    pub scale: f64,
    pub step_count: usize,
    pub dt_s: f64,
    pub repetitions: usize,
    pub loops: Vec<LoopTime>,
    pub building: LoopTime,
}

/// Instructions per step under callgrind.
pub struct Instructions {
    pub valgrind: String,
    pub commands: Vec<String>,
    pub steps: usize,
    pub full: f64,
    pub building: f64,
    /// Inclusive instructions per step of the functions the full step calls out of line.
    pub functions: Vec<(String, f64)>,
}

/// The main job's runs: wall time and children's CPU time (s).
pub struct MainJob {
    pub command: String,
    pub runs: Vec<(f64, Option<f64>)>,
}

/// One paced run's latency statistics.
pub struct PacedRow {
    pub pacing: String,
    pub command: String,
    pub steps: u64,
    pub deadline_misses: u64,
    pub p50_ns: u64,
    pub p99_ns: u64,
    pub p999_ns: u64,
    pub max_ns: u64,
}

/// One bench target's results.
pub struct CriterionRun {
    pub command: String,
    pub package: String,
    pub unit: String,
    pub rows: Vec<CriterionRow>,
}

/// One criterion benchmark: its median per unit and its target.
pub struct CriterionRow {
    pub id: String,
    pub ns_per_unit: f64,
    pub target_ns: Option<f64>,
}

/// Everything on the page.
pub struct Page {
    pub header: Header,
    pub steps: Measured<Steps>,
    pub instructions: Measured<Instructions>,
    pub main_job: Measured<MainJob>,
    pub paced: Measured<Vec<PacedRow>>,
    pub opensees: Measured<Output>,
    pub coupled: Measured<Output>,
    pub criterion: Measured<Vec<CriterionRun>>,
    pub firmware: Measured<Output>,
    pub python: Measured<Output>,
}

/// The full RTHS step's target (ns) and the main job's (s).
const STEP_TARGET_NS: f64 = 100.0;
const MAIN_JOB_TARGET_S: f64 = 1.3;
/// OpenSees' whole-record solve against rild's building alone: the ratio aimed at.
const OPENSEES_RATIO_TARGET: f64 = 40.0;

/// The page.
pub fn render(page: &Page) -> String {
    let mut out = String::new();
    header(&mut out, &page.header);
    section(&mut out, "The RTHS step", &page.steps, steps);
    section(&mut out, "Instructions per step (callgrind)", &page.instructions, instructions);
    section(&mut out, "The main job", &page.main_job, main_job);
    section(&mut out, "Paced mode", &page.paced, paced);
    section(&mut out, "OpenSees on the building alone", &page.opensees, opensees);
    section(&mut out, "OpenSees coupled to rild's site", &page.coupled, coupled);
    section(&mut out, "Criterion benches", &page.criterion, criterion);
    section(&mut out, "Firmware on QEMU's Cortex-M4F", &page.firmware, firmware);
    section(&mut out, "Python", &page.python, python);
    out
}

fn header(out: &mut String, h: &Header) {
    let load = |l: [f64; 3]| format!("{:.2}, {:.2}, {:.2}", l[0], l[1], l[2]);
    let vm = if h.virtual_machine { ", virtual machine" } else { "" };
    let tree = if h.tree_modified { "tracked files modified" } else { "working tree clean" };
    let _ = write!(
        out,
        "# Performance\n\n\
         <!-- Written by `cargo xtask performance`; edit the command (xtask/src/performance), not this page. -->\n\n\
         What rild's loops, studies and firmware cost, measured in one run of `cargo xtask performance`\n\
         on the machine below. Each section names the command that produced its numbers. Times\n\
         depend on the machine and on what else it ran (the load averages), so compare pages by\n\
         their headers; instruction counts (callgrind, QEMU) do not depend on the load. A target is\n\
         the goal the code was built to.\n\n\
         | | |\n|---|---|\n\
         | host | {}, {} logical CPUs{vm}, {:.1} GiB of memory |\n\
         | date | {} to {} |\n\
         | load average (1, 5, 15 min) | before {}; after {} |\n",
        h.cpu,
        h.logical_cpus,
        h.memory_gib,
        h.started,
        h.finished,
        load(h.load_before),
        load(h.load_after),
    );
    if let Some(note) = &h.note {
        let _ = writeln!(out, "| conditions | {note} |");
    }
    let _ = writeln!(out, "| toolchain | {} |", h.rustc);
    let _ = writeln!(out, "| commit | {} ({tree}) |", h.commit);
    let _ = writeln!(out, "| command | `{}` |", h.command);
}

fn section<T>(out: &mut String, title: &str, m: &Measured<T>, body: fn(&mut String, &T)) {
    let _ = write!(out, "\n## {title}\n\n");
    match m {
        Measured::Done(value) => body(out, value),
        Measured::NotRun(why) => {
            let _ = writeln!(out, "Not measured in this run: {why}.");
        }
    }
}

/// `value` against `target`: "met" or "**missed**".
fn verdict(value: f64, target: f64) -> &'static str {
    if value <= target { "met" } else { "**missed**" }
}

/// A duration in ns, in the unit that reads best.
pub fn time(ns: f64) -> String {
    match ns {
        n if n >= 1e9 => format!("{:.2} s", n * 1e-9),
        n if n >= 1e6 => format!("{:.1} ms", n * 1e-6),
        n if n >= 1e4 => format!("{:.1} µs", n * 1e-3),
        n if n >= 1e3 => format!("{:.2} µs", n * 1e-3),
        n => format!("{n:.1} ns"),
    }
}

/// Whole numbers with a thin space every three digits (`1 973`).
fn count(n: f64) -> String {
    let digits = format!("{:.0}", n.max(0.0));
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            out.push(' ');
        }
        out.push(c);
    }
    out
}

fn steps(out: &mut String, s: &Steps) {
    let _ = write!(
        out,
        "The base-isolated hybrid-simulation loop of `fixtures/scenarios/base-isolated.ron` over {} × {} \
         ({} steps of {} s): the 6-DOF building by ZOH, the 200 kN MR damper, the servo actuator with\n\
         its delay, the adaptive compensator, the controller, the tracking law, four sensors, the\n\
         recorder and the interlocks. Each loop is built outside the timing (construction allocates,\n\
         a step does not) and run over the whole record {} times; the building alone is the loop's\n\
         own substructure under the same record with no device force. Timed in this process by\n\
         `cargo xtask performance` on the library's loops, as `cargo xtask bench [--controller NAME]` times them.\n\
         Per step: the median on-CPU time of the timing thread (`/proc/thread-self/schedstat`; what a\n\
         loaded machine inflates least, and what the real-time factor and the target use) and the\n\
         wall time's median, min and max.\n\n\
         | loop | on CPU | wall median | wall min | wall max | × real time | target ≤ {} |\n\
         |---|---|---|---|---|---|---|\n",
        s.record,
        s.scale,
        count(s.step_count as f64),
        s.dt_s,
        s.repetitions,
        time(STEP_TARGET_NS),
    );
    let cpu = |l: &LoopTime| l.cpu_median_ns.map_or_else(|| "not reported".to_owned(), time);
    for l in &s.loops {
        let _ = writeln!(
            out,
            "| full step, {} | {} | {} | {} | {} | {:.0} | {} |",
            l.name,
            cpu(l),
            time(l.median_ns),
            time(l.min_ns),
            time(l.max_ns),
            s.dt_s * 1e9 / l.per_step_ns(),
            verdict(l.per_step_ns(), STEP_TARGET_NS)
        );
    }
    let b = &s.building;
    let _ = writeln!(
        out,
        "| {} | {} | {} | {} | {} | {:.0} | |",
        b.name,
        cpu(b),
        time(b.median_ns),
        time(b.min_ns),
        time(b.max_ns),
        s.dt_s * 1e9 / b.per_step_ns()
    );
}

fn instructions(out: &mut String, i: &Instructions) {
    let _ = write!(
        out,
        "Instructions the CPU executes, counted by callgrind ({}) in `cargo xtask bench`'s own\n\
         timed functions over the whole record ({} steps), divided by the steps. Deterministic for a\n\
         given build and record, unlike the times above. Commands:\n\n",
        i.valgrind,
        count(i.steps as f64)
    );
    for c in &i.commands {
        let _ = writeln!(out, "- `{c}`");
    }
    let _ = write!(
        out,
        "\n| | instructions per step |\n|---|---:|\n\
         | full step (adaptive-vd, `xtask::bench::full_run`) | {} |\n\
         | the building alone (`xtask::bench::structure_only_run`) | {} |\n\
         | difference: the step outside a building of its own | {} |\n\n\
         Where the full step's instructions go: every function it calls that the compiler did not\n\
         inline, with everything it calls (inclusive), from 1 % of the step up.\n\n\
         | function | instructions per step |\n|---|---:|\n",
        count(i.full),
        count(i.building),
        count(i.full - i.building),
    );
    for (name, per_step) in &i.functions {
        let _ = writeln!(out, "| `{name}` | {} |", count(*per_step));
    }
}

fn main_job(out: &mut String, m: &MainJob) {
    let mut walls: Vec<f64> = m.runs.iter().map(|r| r.0).collect();
    walls.sort_by(f64::total_cmp);
    let median = walls.get(walls.len() / 2).copied().unwrap_or(f64::NAN);
    let _ = write!(
        out,
        "`{}` as a child process of `cargo xtask performance` (the release binary): the scenario's\n\
         records and controllers with the noncausal reference, the metrics, the tables and the\n\
         figures, the cases of a record in parallel. Wall time from start to exit; CPU time is\n\
         the child's user plus system time.\n\n\
         | run | wall | CPU |\n|---|---|---|\n",
        m.command
    );
    for (k, (wall, cpu)) in m.runs.iter().enumerate() {
        let cpu = cpu.map_or_else(|| "–".to_owned(), |c| format!("{c:.2} s"));
        let _ = writeln!(out, "| {} | {wall:.2} s | {cpu} |", k + 1);
    }
    let _ = writeln!(
        out,
        "\nMedian wall time {median:.2} s; target ≤ {MAIN_JOB_TARGET_S} s: {}.",
        verdict(median, MAIN_JOB_TARGET_S)
    );
}

fn paced(out: &mut String, rows: &Vec<PacedRow>) {
    let _ = write!(
        out,
        "The loop against the wall clock at its rate, one controller: deadline misses (steps that\n\
         finished after the next release time) and step latencies. Commands:\n\n"
    );
    for r in rows {
        let _ = writeln!(out, "- `{}`", r.command);
    }
    let _ = write!(
        out,
        "\n| pacing | steps | deadline misses | p50 | p99 | p99.9 | max |\n|---|---|---|---|---|---|---|\n"
    );
    for r in rows {
        let _ = writeln!(
            out,
            "| {} | {} | {} ({:.2} %) | {} | {} | {} | {} |",
            r.pacing,
            count(r.steps as f64),
            count(r.deadline_misses as f64),
            100.0 * r.deadline_misses as f64 / r.steps.max(1) as f64,
            time(r.p50_ns as f64),
            time(r.p99_ns as f64),
            time(r.p999_ns as f64),
            time(r.max_ns as f64),
        );
    }
}

fn opensees(out: &mut String, o: &Output) {
    let _ = write!(
        out,
        "OpenSees (openseespy) integrates the same building under the same record, the structure\n\
         alone with a linear viscous damper; rild's numbers are the step timings above, handed to\n\
         the script. Target: OpenSees' one `analyze(N)` at least {OPENSEES_RATIO_TARGET:.0} times rild's building alone.\n\
         `{}`:\n\n",
        o.command
    );
    embed(out, &o.text);
}

fn coupled(out: &mut String, o: &Output) {
    let _ = write!(
        out,
        "OpenSees stepping the building with rild's damper, controller and actuator served over\n\
         loopback as its `adapter` element (docs/opensees.md); the round trip runs from sending the\n\
         trial response to reading the reply, so it includes OpenSees' whole step. The speed lines\n\
         of the site's log, `{}`:\n\n",
        o.command
    );
    embed(out, &o.text);
}

fn criterion(out: &mut String, runs: &Vec<CriterionRun>) {
    let _ = writeln!(
        out,
        "Medians of criterion's samples, per unit of work. The benches are built in the release\n\
         profile (the bench profile's optimisation, with line tables) and with one package list\n\
         for every bench, so that they reuse the release build's dependencies."
    );
    for run in runs {
        let _ = write!(
            out,
            "\n### {}\n\n`{}`, per {}:\n\n| bench | median | target | |\n|---|---|---|---|\n",
            run.package, run.command, run.unit
        );
        for r in &run.rows {
            let (target, met) = r
                .target_ns
                .map_or((String::new(), ""), |t| (format!("≤ {}", time(t)), verdict(r.ns_per_unit, t)));
            let _ = writeln!(out, "| `{}` | {} | {target} | {met} |", r.id, time(r.ns_per_unit));
        }
        step_ratios(out, &run.rows);
    }
}

/// The RTHS step bench's two comparisons, where its rows are present.
fn step_ratios(out: &mut String, rows: &[CriterionRow]) {
    let find = |id: &str| rows.iter().find(|r| r.id == id).map(|r| r.ns_per_unit);
    let Some(one) = find("base-isolated step, adaptive-vd") else { return };
    if let Some(two) = find("base-isolated step, adaptive-vd, two loops interleaved") {
        let _ = writeln!(
            out,
            "\nTwo independent loops stepped alternately on one thread cost {:.2} times one loop. A step\n\
             bound by a chain of dependent operations would overlap with the other loop's and cost\n\
             less than twice; about twice means the step is bound by the instructions it issues.",
            two / one
        );
    }
    if let Some(replayed) = find("base-isolated step, adaptive-vd, building replayed from a recording") {
        let _ = writeln!(
            out,
            "\nWith the building replaced by a recording of its interface targets, the step costs {:.2}\n\
             of the full step ({}): the floor that no faster substructure can go below.",
            replayed / one,
            time(replayed)
        );
    }
}

fn firmware(out: &mut String, o: &Output) {
    let _ = write!(
        out,
        "Every controller case of `examples/firmware` on QEMU's emulated Cortex-M4F against the\n\
         host's `f32` run: instructions per 2 kHz step (exact under `-icount`, the same on every run),\n\
         code reachable from each step, state and peak stack; examples/firmware/README.md says how\n\
         each is measured. The goal is 5 % of the 500 µs period per step. `{}` printed:\n\n",
        o.command
    );
    embed(out, &o.text);
}

fn python(out: &mut String, o: &Output) {
    let _ = write!(
        out,
        "One `rild.run` (the noncausal reference and one controller, what a sweep row costs) and\n\
         sweep throughput on Dask LocalClusters of one and two worker processes. `{}` printed:\n\n",
        o.command
    );
    embed(out, &o.text);
}

/// A command's printout: its Markdown table lines as tables, the rest as text blocks.
fn embed(out: &mut String, text: &str) {
    let mut in_text = false;
    for line in text.lines() {
        let blank = line.trim().is_empty();
        if in_text && (blank || line.starts_with('|')) {
            out.push_str("```\n\n");
            in_text = false;
        }
        if line.starts_with('|') {
            out.push_str(line);
            out.push('\n');
        } else if blank {
            if out.ends_with("|\n") {
                out.push('\n');
            }
        } else {
            if !in_text {
                if out.ends_with("|\n") {
                    out.push('\n');
                }
                out.push_str("```text\n");
                in_text = true;
            }
            out.push_str(line);
            out.push('\n');
        }
    }
    if in_text {
        out.push_str("```\n");
    }
}

#[cfg(test)]
mod tests;
