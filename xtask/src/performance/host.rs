//! The page's header: what machine, when, how loaded, which toolchain and commit.

use std::path::Path;
use std::process::Command;

/// The header, read before the measurements and completed after them.
#[derive(Clone, Debug, PartialEq)]
pub struct Header {
    /// `model name` of /proc/cpuinfo.
    pub cpu: String,
    /// Logical CPUs in /proc/cpuinfo.
    pub logical_cpus: usize,
    /// The CPU flags name a hypervisor (a virtual machine).
    pub virtual_machine: bool,
    /// MemTotal of /proc/meminfo (GiB).
    pub memory_gib: f64,
    /// `rustc -V` in the repository.
    pub rustc: String,
    /// `git rev-parse HEAD` (shortened) and whether tracked files differ from it.
    pub commit: String,
    pub tree_modified: bool,
    /// Start and end, UTC.
    pub started: String,
    pub finished: String,
    /// /proc/loadavg's 1, 5 and 15 minute averages before and after.
    pub load_before: [f64; 3],
    pub load_after: [f64; 3],
    /// The operator's line about the conditions (`--note`).
    pub note: Option<String>,
    /// How this page was made (`cargo xtask performance …`).
    pub command: String,
}

impl Header {
    /// Reads everything but the end.
    pub fn before(root: &Path, note: Option<String>, command: String) -> Self {
        let cpuinfo = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
        let meminfo = std::fs::read_to_string("/proc/meminfo").unwrap_or_default();
        let (cpu, logical_cpus, virtual_machine) = parse_cpuinfo(&cpuinfo);
        let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".to_owned());
        let commit =
            output(Command::new("git").arg("-C").arg(root).args(["rev-parse", "--short=12", "HEAD"]));
        let status = output(Command::new("git").arg("-C").arg(root).args([
            "status",
            "--porcelain",
            "--untracked-files=no",
        ]));
        let started = utc(unix_seconds());
        Self {
            cpu,
            logical_cpus,
            virtual_machine,
            memory_gib: parse_mem_total_kib(&meminfo).map_or(f64::NAN, |k| k as f64 / f64::from(1u32 << 20)),
            rustc: output(Command::new(rustc).current_dir(root).arg("-V")),
            commit: if commit.is_empty() { "unknown".to_owned() } else { commit },
            tree_modified: !status.is_empty(),
            started: started.clone(),
            finished: started,
            load_before: load_average(),
            load_after: [f64::NAN; 3],
            note,
            command,
        }
    }

    /// The same header with the end time and the load after.
    pub fn after(self) -> Self {
        Self { finished: utc(unix_seconds()), load_after: load_average(), ..self }
    }
}

/// A command's trimmed stdout, or empty when it cannot run or fails.
fn output(command: &mut Command) -> String {
    command
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_owned())
        .unwrap_or_default()
}

/// Model name, logical CPUs and the hypervisor flag.
fn parse_cpuinfo(text: &str) -> (String, usize, bool) {
    let value = |line: &str| line.split_once(':').map(|(_, v)| v.trim().to_owned());
    let model = text
        .lines()
        .find(|l| l.starts_with("model name"))
        .and_then(value)
        .unwrap_or_else(|| "unknown CPU".to_owned());
    let processors = text.lines().filter(|l| l.starts_with("processor")).count();
    let hypervisor = text
        .lines()
        .filter(|l| l.starts_with("flags"))
        .any(|l| l.split_whitespace().any(|f| f == "hypervisor"));
    (model, processors, hypervisor)
}

fn parse_mem_total_kib(text: &str) -> Option<u64> {
    let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// The three load averages of a /proc/loadavg line.
fn parse_loadavg(text: &str) -> Option<[f64; 3]> {
    let mut fields = text.split_whitespace().map(str::parse::<f64>);
    Some([fields.next()?.ok()?, fields.next()?.ok()?, fields.next()?.ok()?])
}

fn load_average() -> [f64; 3] {
    std::fs::read_to_string("/proc/loadavg").ok().as_deref().and_then(parse_loadavg).unwrap_or([f64::NAN; 3])
}

/// Seconds since the Unix epoch (0 if the clock is before it).
pub fn unix_seconds() -> u64 {
    std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs())
}

/// `YYYY-MM-DD HH:MM UTC` of a Unix time (the civil calendar from days, Hinnant's algorithm).
pub fn utc(seconds: u64) -> String {
    // Always fits: u64::MAX / 86 400 is below 2^48.
    let days = i64::try_from(seconds / 86_400).unwrap_or(i64::MAX);
    let in_day = seconds % 86_400;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!("{year:04}-{month:02}-{day:02} {:02}:{:02} UTC", in_day / 3600, in_day % 3600 / 60)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn utc_dates_match_the_calendar() {
        // Reference values from Python's datetime.fromtimestamp(s, timezone.utc).
        assert_eq!(utc(0), "1970-01-01 00:00 UTC");
        assert_eq!(utc(951_782_400), "2000-02-29 00:00 UTC");
        assert_eq!(utc(1_798_675_200 + 6 * 3600 + 36 * 60 + 59), "2026-12-31 06:36 UTC");
        assert_eq!(utc(1_830_297_600), "2028-01-01 00:00 UTC");
        assert_eq!(utc(4_102_444_799), "2099-12-31 23:59 UTC");
    }

    #[test]
    fn proc_files_are_read() {
        let cpuinfo = "processor\t: 0\nmodel name\t: AMD EPYC\nflags\t\t: fpu sse2 hypervisor avx2\n\n\
                       processor\t: 1\nmodel name\t: AMD EPYC\nflags\t\t: fpu sse2 hypervisor avx2\n";
        assert_eq!(parse_cpuinfo(cpuinfo), ("AMD EPYC".to_owned(), 2, true));
        assert_eq!(parse_cpuinfo("processor : 0\nflags : fpu\n"), ("unknown CPU".to_owned(), 1, false));
        assert_eq!(parse_mem_total_kib("MemTotal:       24681188 kB\nMemFree: 1 kB\n"), Some(24_681_188));
        assert_eq!(parse_loadavg("6.86 3.62 3.02 9/212 10773\n"), Some([6.86, 3.62, 3.02]));
        assert_eq!(parse_loadavg("6.86 x"), None);
    }
}
