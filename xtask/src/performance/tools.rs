//! The sections measured by child processes: callgrind, the main job, paced mode, the
//! OpenSees comparisons, the firmware check and the Python package.

use std::path::Path;
use std::process::Command;
use std::time::Duration;

use super::Setting;
use super::child::{self, available, python_has};
use super::render::{Instructions, MainJob, Measured, Output, PacedRow, Steps};
use super::step::{RECORD, SCALE};

const MINUTE: Duration = Duration::from_mins(1);

/// This program with `args`.
fn xtask(setting: &Setting, args: &[&str]) -> Command {
    let mut c = Command::new(&setting.exe);
    c.args(args).current_dir(&setting.root);
    c
}

fn path_arg(path: &Path) -> String {
    path.to_string_lossy().into_owned()
}

/// `cargo xtask bench --repetitions 1` under callgrind, collecting inside `symbol` only.
fn callgrind_run(setting: &Setting, symbol: &str, file: &Path) -> crate::Result<(u64, usize, String)> {
    let mut c = Command::new("valgrind");
    c.arg("--tool=callgrind")
        .arg(format!("--callgrind-out-file={}", file.display()))
        .arg(format!("--toggle-collect={symbol}"))
        .arg(&setting.exe)
        .args(["bench", "--repetitions", "1", "--json"])
        .current_dir(&setting.root);
    let command = child::describe(&c);
    let done = child::run(c, 30 * MINUTE)?;
    let bench: serde_json::Value = serde_json::from_str(done.stdout.lines().last().unwrap_or_default())
        .map_err(|e| format!("`{command}` printed no JSON: {e}"))?;
    let steps = bench["steps"].as_u64().ok_or("the bench's JSON has no `steps`")? as usize;
    let data = std::fs::read_to_string(file).map_err(|e| format!("{}: {e}", file.display()))?;
    let total = data
        .lines()
        .find_map(|l| l.strip_prefix("summary: ").or_else(|| l.strip_prefix("totals: ")))
        .and_then(|v| v.trim().parse().ok())
        .ok_or_else(|| format!("{}: no `summary:` line", file.display()))?;
    Ok((total, steps, command))
}

/// Instructions per step of the full loop (with the functions it calls that are not
/// inlined) and of the building alone, as `cargo xtask bench` runs them.
pub fn callgrind(setting: &Setting) -> crate::Result<Measured<Instructions>> {
    if !available("valgrind", "--version") {
        return Ok(Measured::NotRun("valgrind is not installed (`apt-get install valgrind`)".into()));
    }
    let full_file = setting.work.join("callgrind.full_run.out");
    let (full, steps, full_command) = callgrind_run(setting, "xtask::bench::full_run", &full_file)?;
    let building_file = setting.work.join("callgrind.structure_only_run.out");
    let (building, _, building_command) =
        callgrind_run(setting, "xtask::bench::structure_only_run", &building_file)?;
    let mut annotate = Command::new("callgrind_annotate");
    annotate.args(["--inclusive=yes", "--threshold=100", "--auto=no"]).arg(&full_file);
    let annotate_command = child::describe(&annotate);
    let listing = child::run(annotate, 5 * MINUTE)?.stdout;
    let valgrind = child::run(
        {
            let mut c = Command::new("valgrind");
            c.arg("--version");
            c
        },
        MINUTE,
    )?
    .stdout;
    Ok(Measured::Done(Instructions {
        valgrind: valgrind.trim().to_owned(),
        commands: vec![full_command, building_command, annotate_command],
        steps,
        full: full as f64 / steps as f64,
        building: building as f64 / steps as f64,
        functions: inclusive_costs(&listing, full)
            .into_iter()
            .map(|(name, cost)| (name, cost as f64 / steps as f64))
            .collect(),
    }))
}

/// The functions below the collected one in `callgrind_annotate --inclusive=yes --auto=no`
/// output, with their inclusive cost, from 1 % of `total` up: lines
/// `1,234 (12.3%)  file:function [object]`. Only rows naming an object are a function's own
/// total (rows without one are code of another file inlined into it), so those are kept, one
/// per function (the largest); the collected function and its callers cost all of `total` and
/// are left out. The table ends at the first blank line after it starts.
pub fn inclusive_costs(listing: &str, total: u64) -> Vec<(String, u64)> {
    let mut rows: Vec<(String, u64)> = Vec::new();
    let mut in_table = false;
    for line in listing.lines() {
        let Some(row) = function_row(line) else {
            if in_table && line.trim().is_empty() {
                break;
            }
            continue;
        };
        in_table = true;
        let (function, cost) = row;
        if cost >= total || cost * 100 < total {
            continue;
        }
        match rows.iter_mut().find(|(f, _)| *f == function) {
            Some(seen) => seen.1 = seen.1.max(cost),
            None => rows.push((function, cost)),
        }
    }
    rows.sort_by(|a, b| b.1.cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
    rows
}

/// One `cost (percent)  file:function [object]` row: the shortened function and its cost;
/// `None` for headers, totals and rows without an object.
fn function_row(line: &str) -> Option<(String, u64)> {
    let (count, rest) = line.trim_start().split_once(' ')?;
    let cost: u64 = count.replace(',', "").parse().ok()?;
    let (_, located) = rest.trim_start().split_once(")  ")?;
    let (located, _object) = located.trim_end().strip_suffix(']')?.rsplit_once(" [")?;
    let (_, function) = located.split_once(':')?;
    Some((shorten(function.trim()), cost))
}

/// A function's name without the generic arguments of its types (`Foo<A, B<C>>` → `Foo`),
/// keeping the qualified form `<T as Trait>::f`.
pub fn shorten(name: &str) -> String {
    let mut out = String::with_capacity(name.len());
    // Depth inside a generic argument list being dropped.
    let mut skip_depth = 0usize;
    for c in name.chars() {
        match c {
            '<' if skip_depth > 0 => skip_depth += 1,
            '<' if out.ends_with(|p: char| p.is_alphanumeric() || p == '_') => skip_depth = 1,
            '>' if skip_depth > 0 => skip_depth -= 1,
            _ if skip_depth > 0 => {}
            _ => out.push(c),
        }
    }
    out
}

/// The main job as a child process: wall time and CPU time of each run.
pub fn main_job(setting: &Setting) -> crate::Result<Measured<MainJob>> {
    let mut runs = Vec::new();
    let mut command = String::new();
    for i in 0..setting.args.main_job_runs {
        let out = setting.work.join(format!("main-job-{i}"));
        let c = xtask(setting, &["rths", "base-isolated", "--out", &path_arg(&out)]);
        command = child::describe(&c).replace(&path_arg(&out), "DIR");
        let cpu_before = child::children_cpu_s();
        let done = child::run(c, 30 * MINUTE)?;
        let cpu = child::children_cpu_s().zip(cpu_before).map(|(after, before)| after - before);
        runs.push((done.wall.as_secs_f64(), cpu));
        if i == 0 {
            std::fs::write(setting.work.join("main-job.log"), &done.stdout)?;
        }
        // The run's outputs (hundreds of MB) are ours: this command made the folder's parent.
        std::fs::remove_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    }
    Ok(Measured::Done(MainJob { command, runs }))
}

/// Paced mode, spin and sleep: deadline misses and step latencies.
pub fn paced(setting: &Setting) -> crate::Result<Measured<Vec<PacedRow>>> {
    let mut rows = Vec::new();
    for pacing in ["spin", "sleep"] {
        let out = setting.work.join(format!("paced-{pacing}"));
        let c = xtask(
            setting,
            &[
                "rths",
                "base-isolated",
                "--paced",
                "--pacing",
                pacing,
                "--controller",
                "adaptive-vd",
                "--record",
                "hachinohe-ns",
                "--scale",
                "0.5",
                "--no-figures",
                "--json",
                "--out",
                &path_arg(&out),
            ],
        );
        let command = child::describe(&c).replace(&path_arg(&out), "DIR");
        let done = child::run(c, 30 * MINUTE)?;
        let summary: serde_json::Value =
            serde_json::from_str(&done.stdout).map_err(|e| format!("`{command}` printed no JSON: {e}"))?;
        let latency =
            find_latency(&summary).ok_or_else(|| format!("`{command}`: no latency in its summary"))?;
        let field = |name: &str| latency[name].as_u64().ok_or_else(|| format!("latency has no `{name}`"));
        rows.push(PacedRow {
            pacing: pacing.to_owned(),
            command,
            steps: field("steps")?,
            deadline_misses: field("deadline_misses")?,
            p50_ns: field("p50_ns")?,
            p99_ns: field("p99_ns")?,
            p999_ns: field("p999_ns")?,
            max_ns: field("max_ns")?,
        });
        std::fs::remove_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    }
    Ok(Measured::Done(rows))
}

/// The first non-null `latency` object anywhere in `value`.
fn find_latency(value: &serde_json::Value) -> Option<&serde_json::Value> {
    match value {
        serde_json::Value::Object(map) => {
            map.get("latency").filter(|l| l.is_object()).or_else(|| map.values().find_map(find_latency))
        }
        serde_json::Value::Array(items) => items.iter().find_map(find_latency),
        _ => None,
    }
}

/// OpenSees on the building alone against this run's step timings.
pub fn opensees(setting: &Setting, steps: &Measured<Steps>) -> crate::Result<Measured<Output>> {
    let python = &setting.args.python;
    if !python_has(python, "openseespy.opensees, numpy") {
        return Ok(Measured::NotRun(format!(
            "`{python}` cannot import openseespy and numpy (`examples/opensees/setup.sh` and `pip install numpy` install them)"
        )));
    }
    let Measured::Done(steps) = steps else {
        return Ok(Measured::NotRun(
            "the step timings above are missing, and the script compares with them".into(),
        ));
    };
    let vd = steps.loops.iter().find(|l| l.name == "adaptive-vd").ok_or("no adaptive-vd timing")?;
    let bench = serde_json::json!({
        "controller": vd.name,
        "record": RECORD,
        "scale": SCALE,
        "ns_per_step_median": vd.median_ns,
        "structure_only_ns_per_step_median": steps.building.median_ns,
    });
    let file = setting.work.join("rild-bench.json");
    std::fs::write(&file, bench.to_string())?;
    let mut c = Command::new(python);
    c.arg("benches/peers/opensees_base_isolated.py").arg("--rild-json").arg(&file).current_dir(&setting.root);
    let command = child::describe(&c).replace(&path_arg(&file), "FILE");
    let done = child::run(c, 30 * MINUTE)?;
    Ok(Measured::Done(Output { command, text: done.stdout }))
}

/// The coupled run of examples/opensees/run.sh: its speed lines.
pub fn coupled(setting: &Setting) -> crate::Result<Measured<Output>> {
    let python = &setting.args.python;
    if python != "python3" {
        return Ok(Measured::NotRun(
            "examples/opensees/run.sh runs `python3`; not run with `--python`".into(),
        ));
    }
    if !python_has(python, "openseespy.opensees") {
        return Ok(Measured::NotRun(
            "`python3` cannot import openseespy (`examples/opensees/setup.sh` installs it)".into(),
        ));
    }
    let out = setting.work.join("opensees-coupled");
    let mut c = Command::new("bash");
    c.arg("examples/opensees/run.sh").arg(&out).env("XTASK", &setting.exe).current_dir(&setting.root);
    let exe = setting.exe.strip_prefix(&setting.root).unwrap_or(&setting.exe);
    let command = format!("XTASK={} {}", exe.display(), child::describe(&c).replace(&path_arg(&out), "DIR"));
    child::run(c, 30 * MINUTE)?;
    let log = std::fs::read_to_string(out.join("site.log"))
        .map_err(|e| format!("{}/site.log: {e}", out.display()))?;
    let text: Vec<&str> = log
        .lines()
        .filter(|l| l.starts_with("round trip per step") || l.starts_with("coupled steps per second"))
        .collect();
    if text.is_empty() {
        return Err(format!("{}/site.log has no round-trip or steps-per-second line", out.display()).into());
    }
    Ok(Measured::Done(Output { command, text: text.join("\n") + "\n" }))
}

/// The firmware check's printout (QEMU's Cortex-M4F against the host).
pub fn firmware(setting: &Setting) -> crate::Result<Measured<Output>> {
    if !available("qemu-system-arm", "--version") {
        return Ok(Measured::NotRun(
            "qemu-system-arm is not installed (`.ci/run` lists what the check needs)".into(),
        ));
    }
    let out = setting.work.join("firmware");
    let c = xtask(setting, &["firmware-check", "--out", &path_arg(&out)]);
    let command = child::describe(&c).replace(&path_arg(&out), "DIR");
    let done = child::run(c, 60 * MINUTE)?;
    Ok(Measured::Done(Output { command, text: done.stdout }))
}

/// The Python package's per-run time and Dask throughput.
pub fn python(setting: &Setting) -> crate::Result<Measured<Output>> {
    let python = &setting.args.python;
    if !python_has(python, "rild, rild.sweep, dask.distributed") {
        return Ok(Measured::NotRun(format!(
            "`{python}` cannot import rild and dask.distributed (docs/python.md says how to install them; `--python` chooses the interpreter)"
        )));
    }
    let mut c = Command::new(python);
    c.arg("python/examples/throughput.py").current_dir(&setting.root);
    // This binary times the same sweep through the command line, for Dask's ratio to it.
    c.arg("--xtask").arg(std::env::current_exe()?);
    let command = child::describe(&c);
    let done = child::run(c, 60 * MINUTE)?;
    Ok(Measured::Done(Output { command, text: done.stdout }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn callgrind_listing_is_read_below_the_collected_function() {
        let listing = "\
--------------------------------------------------------------------------------
Ir                  file:function
--------------------------------------------------------------------------------
1,000,000 (100.0%)  ???:main [/x/xtask]
1,000,000 (100.0%)  /x/bench.rs:xtask::bench::full_run [/x/xtask]
  990,000 (99.00%)  /x/fixed_step.rs:xtask::bench::full_run
  731,000 (73.10%)  /x/substructure.rs:<rild_rths::substructure::LinearSubstructure as rild_dsp::Process<rild_rths::hybrid::SubstructureInput, rild_rths::hybrid::SubstructureOutput>>::process [/x/xtask]
  200,000 (20.00%)  /x/linalg.rs:<rild_rths::substructure::LinearSubstructure as rild_dsp::Process<A>>::process
   76,000 ( 7.60%)  ./s_tanh.c:tanh [/usr/lib/libm.so.6]
   80,000 ( 8.00%)  /x/zoh.rs:rild_structures::time::Integrator::step [/x/xtask]
   90,000 ( 9.00%)  /x/mod.rs:rild_structures::time::Integrator::step [/x/xtask]
    9,000 ( 0.90%)  ???:core::fmt::write [/x/xtask]

--------------------------------------------------------------------------------
-- Auto-annotated source: /x/hybrid.rs
--------------------------------------------------------------------------------
  500,000 (50.00%)  :MAX) [x]
";
        assert_eq!(
            inclusive_costs(listing, 1_000_000),
            vec![
                (
                    "<rild_rths::substructure::LinearSubstructure as rild_dsp::Process>::process".to_owned(),
                    731_000
                ),
                ("rild_structures::time::Integrator::step".to_owned(), 90_000),
                ("tanh".to_owned(), 76_000),
            ]
        );
    }

    #[test]
    fn generic_arguments_are_shortened() {
        assert_eq!(shorten("a::Foo<B, C<D>>::f"), "a::Foo::f");
        assert_eq!(shorten("<a::Foo<B> as c::T<D>>::f"), "<a::Foo as c::T>::f");
        assert_eq!(shorten("plain"), "plain");
    }

    #[test]
    fn the_latency_is_found_in_a_summary() {
        let v = serde_json::json!([{"runs": [{"latency": null}, {"latency": {"steps": 3}}]}]);
        assert_eq!(find_latency(&v), Some(&serde_json::json!({"steps": 3})));
        assert_eq!(find_latency(&serde_json::json!({"runs": []})), None);
    }
}
