//! Helpers shared by the study tests.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Writes the first `seconds` of the shipped record `name` into `dir` in the shared record
/// format, as `<name>-first-<seconds>s.txt`, and returns its path: a short record for end-to-end
/// runs that must stay fast.
pub fn record_prefix(dir: &Path, name: &str, seconds: f64) -> PathBuf {
    let record = rild_structures::GroundMotion::load(name).unwrap();
    let dt = record.dt_s;
    let n = ((seconds / dt).round() as usize).min(record.acceleration_m_per_s2.len());
    let stem = format!("{name}-first-{seconds}s");
    let mut text = format!(
        "# name: {stem}\n# dt_s: {dt}\n# npts: {n}\n# columns: time_s ground_acceleration_m_per_s2\n"
    );
    for (i, a) in record.acceleration_m_per_s2.iter().take(n).enumerate() {
        writeln!(text, "{:.4} {a:.6}", i as f64 * dt).unwrap();
    }
    let path = dir.join(format!("{stem}.txt"));
    std::fs::write(&path, text).unwrap();
    path
}
