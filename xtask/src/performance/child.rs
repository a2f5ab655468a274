//! Child processes with a time limit, their output captured.

use std::io::Read as _;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// What a finished child printed.
pub struct Finished {
    pub stdout: String,
    pub wall: Duration,
}

/// The command as a reader would type it: the program's file name and the arguments.
pub fn describe(command: &Command) -> String {
    let program = Path::new(command.get_program())
        .file_name()
        .map_or_else(|| command.get_program().to_string_lossy(), |n| n.to_string_lossy())
        .into_owned();
    std::iter::once(program)
        .chain(command.get_args().map(|a| a.to_string_lossy().into_owned()))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Runs `command` to its end, or kills it (it is ours, by its handle) after `limit`; fails
/// with the last lines of its stderr when it exits non-zero.
pub fn run(mut command: Command, limit: Duration) -> crate::Result<Finished> {
    let what = describe(&command);
    let start = Instant::now();
    let mut child = command
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("`{what}`: cannot start ({e})"))?;
    let drain = |pipe: Option<Box<dyn std::io::Read + Send>>| {
        std::thread::spawn(move || {
            let mut bytes = Vec::new();
            if let Some(mut p) = pipe {
                let _ = p.read_to_end(&mut bytes);
            }
            String::from_utf8_lossy(&bytes).into_owned()
        })
    };
    let stdout = drain(child.stdout.take().map(|p| Box::new(p) as Box<dyn std::io::Read + Send>));
    let stderr = drain(child.stderr.take().map(|p| Box::new(p) as Box<dyn std::io::Read + Send>));
    let status = loop {
        if let Some(status) = child.try_wait().map_err(|e| format!("`{what}`: {e}"))? {
            break status;
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            return Err(
                format!("`{what}` did not finish within {} s and was stopped", limit.as_secs()).into()
            );
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let wall = start.elapsed();
    let stdout = stdout.join().unwrap_or_default();
    let stderr = stderr.join().unwrap_or_default();
    if !status.success() {
        return Err(format!("`{what}` failed ({status}): {}", tail(&stderr, 6)).into());
    }
    Ok(Finished { stdout, wall })
}

/// The last `lines` non-empty lines of `text`, joined by " / ".
pub fn tail(text: &str, lines: usize) -> String {
    let kept: Vec<&str> = text.lines().map(str::trim).filter(|l| !l.is_empty()).collect();
    kept[kept.len().saturating_sub(lines)..].join(" / ")
}

/// Whether `python` imports every module of `modules`.
pub fn python_has(python: &str, modules: &str) -> bool {
    Command::new(python)
        .args(["-c", &format!("import {modules}")])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// Whether `program` runs with `arg` (e.g. `--version`).
pub fn available(program: &str, arg: &str) -> bool {
    Command::new(program)
        .arg(arg)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// User plus system CPU time of this process's waited-for children so far (s), from
/// /proc/self/stat (fields 16 and 17, in the user ABI's clock ticks of 1/100 s).
pub fn children_cpu_s() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    parse_children_cpu_s(&stat)
}

fn parse_children_cpu_s(stat: &str) -> Option<f64> {
    // The command name (field 2) may hold spaces; the fields after its closing ')' start at 3.
    let after = &stat[stat.rfind(')')? + 1..];
    let fields: Vec<&str> = after.split_whitespace().collect();
    let ticks = |n: usize| fields.get(n - 3)?.parse::<u64>().ok();
    Some((ticks(16)? + ticks(17)?) as f64 / 100.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn children_cpu_time_is_read_after_the_command_name() {
        // Fields 14–17 are utime, stime, cutime, cstime; the name holds a space and a ')'.
        let stat = "4242 (x) task) S 1 4242 4242 0 -1 4194560 100 0 0 0 7 3 250 130 20 0 1 0 99 1 1";
        assert_eq!(parse_children_cpu_s(stat), Some(3.8));
        assert_eq!(parse_children_cpu_s("4242 (x) S 1"), None);
    }

    #[test]
    fn a_childs_output_and_failure_are_reported() {
        let mut ok = Command::new("sh");
        ok.args(["-c", "echo out; echo err >&2"]);
        assert_eq!(run(ok, Duration::from_secs(30)).unwrap().stdout, "out\n");
        let mut bad = Command::new("sh");
        bad.args(["-c", "echo first >&2; echo last >&2; exit 3"]);
        let e = run(bad, Duration::from_secs(30)).err().unwrap().to_string();
        assert!(e.contains("sh -c") && e.contains("first / last"), "{e}");
        let mut slow = Command::new("sleep");
        slow.arg("30");
        let e = run(slow, Duration::from_millis(100)).err().unwrap().to_string();
        assert!(e.contains("did not finish"), "{e}");
    }
}
