//! The figures the report keeps (copied from the studies' outputs, thinned to a size budget)
//! and the report's fixed text on how the toolkit is verified.

use std::path::{Path, PathBuf};

use super::Figure;
use rild_study_kit::StudyError;

/// Most points kept per polyline in a committed figure: the studies draw up to 12 000 per
/// force–drift loop, which is more than a reader on GitHub can see and makes files of megabytes.
/// 2000 points on a panel under 500 px wide is four per pixel column, still more than the eye
/// resolves; the full settings draw more controllers per figure than the quick ones.
const MAX_POLYLINE_POINTS: usize = 2000;
/// The committed figures together must stay below this (bytes).
pub(super) const BUDGET_BYTES: usize = 3_000_000;

/// Drops each point equal to the one before it: the studies print coordinates to 0.1 px, so
/// slow stretches of a history repeat the same pair many times and nothing drawn changes.
fn without_repeats<'a>(pairs: &[&'a str]) -> Vec<&'a str> {
    let mut out = pairs.to_vec();
    out.dedup();
    out
}

/// Drops repeated points of each `points="…"` list, then keeps every k-th point of a list still
/// longer than the limit (and its last).
fn thin(svg: &str) -> String {
    let mut out = String::with_capacity(svg.len());
    let mut rest = svg;
    while let Some(start) = rest.find("points=\"") {
        let (head, tail) = rest.split_at(start + 8);
        out.push_str(head);
        let Some(end) = tail.find('"') else {
            rest = tail;
            break;
        };
        let all: Vec<&str> = tail[..end].split_whitespace().collect();
        let pairs = without_repeats(&all);
        if pairs.len() > MAX_POLYLINE_POINTS {
            let stride = pairs.len().div_ceil(MAX_POLYLINE_POINTS);
            let mut kept: Vec<&str> = pairs.iter().step_by(stride).copied().collect();
            if let Some(last) = pairs.last()
                && kept.last() != Some(last)
            {
                kept.push(last);
            }
            out.push_str(&kept.join(" "));
        } else {
            out.push_str(&pairs.join(" "));
        }
        rest = &tail[end..];
    }
    out.push_str(rest);
    out
}

/// Copies `figures` into `dir`, thinned; fails when one is missing or the total exceeds the
/// budget.
pub(super) fn copy(figures: &[Figure], dir: &Path) -> Result<Vec<PathBuf>, StudyError> {
    let mut written = Vec::new();
    let mut total = 0;
    for f in figures {
        let svg = std::fs::read_to_string(&f.source)
            .map_err(|source| StudyError::Io { path: f.source.clone(), source })?;
        let thinned = thin(&svg);
        total += thinned.len();
        let path = dir.join(&f.name);
        rild_study_kit::outputs::write_text(&path, &thinned)?;
        written.push(path);
    }
    if total > BUDGET_BYTES {
        return Err(StudyError::parameter(
            "report figures",
            total as f64,
            format!("bytes in docs/figures exceed the budget of {BUDGET_BYTES}; thin them further"),
        ));
    }
    Ok(written)
}

/// The report's "How we verify" section (fixed text; the test files it names exist).
pub(super) const VERIFY: &str = "## How we verify

The report compares with the source; the test suite (`cargo test --workspace --all-features`)
checks the numerics against references that do not share code with what they test:

- **Closed forms.** The CFB all-pass's phase lead and gain (`crates/rild-control/tests/cfb.rs`),
  the adaptive estimators on sinusoids (`adaptive.rs`, `resonator.rs`), skyhook, groundhook,
  viscous and MHF laws (`laws.rs`), the passive elements and the theory's Maxwell + negative
  stiffness identities (`crates/rild-devices/tests/passive.rs`), the integrators against the
  closed-form SDOF response (`crates/rild-structures/src/time/tests.rs`), the energy per cycle
  of each damping type (`rild_studies::background::damping_types` unit tests).
- **Independent methods.** The time-stepped numerical loop against the noncausal
  frequency-domain solver (`crates/rild-rths/tests/numerical.rs`); the shake-table loop with a
  perfect table against the numerical loop and against the whole-structure solution
  (`crates/rild-rths/tests/shake_table.rs`, `crates/rild-studies/tests/shake_table.rs`); the
  quarter-car loop against the numerical loop and its transfer functions against the
  frequency-domain solver, and the H1 estimate of time runs of the passive car and of active
  skyhook at the study's resolution (0.0305 Hz) against their exact transmissibility peaks,
  within 3 % at every resonance (`crates/rild-studies/tests/suspension.rs`; the quarter car's
  H1 bias at the peaks is printed by the study); the benchmark plant
  against an independent transfer-function evaluation (`crates/rild-devices/tests/plants.rs`)
  and the benchmark's reference on rild-structures' RK4 (`benchmark_structures.rs`); the
  lag-aware tracking law against the damper model of rild-devices (`lag_aware.rs`); modal
  analysis and the matrix exponential against direct solves (unit tests in
  `crates/rild-structures/src/{modal,expm,linalg}.rs`).
- **Reference vectors.** rild-dsp's filters, Hilbert transform, Welch PSD and CWT against scipy
  vectors regenerated by `crates/rild-dsp/tests/data/make_reference.py`
  (`crates/rild-dsp/tests/reference.rs`).
- **Property tests** (proptest, failing seeds persisted): filter and moving-window bounds
  (`crates/rild-dsp/tests/properties.rs`), bounded and dissipative controller output and f32/f64
  agreement (`crates/rild-control/tests/properties.rs`), non-negative work of dissipative
  devices over closed cycles (`crates/rild-devices/tests/energy.rs`).
- **Statistics.** Band-limited white noise and ISO 8608 road profiles against their target
  spectra, with tolerances from the variance of Welch's estimate
  (`crates/rild-structures/tests/road.rs`).
- **Device calibrations.** The MR dampers' force envelopes, coil and field lags, over-drive and
  step halving (`crates/rild-devices/tests/mr.rs`, `bouc_wen.rs`).
- **The loops themselves.** Zero allocation after construction, by a counting allocator, for
  every loop the studies build (`zero_allocation*.rs` in rild-rths and rild-studies,
  `no_allocation.rs` in rild-structures); the classic delay instability and every interlock
  (`crates/rild-rths/tests/instability.rs`, `crates/rild-studies/tests/base_isolated.rs`);
  the benchmark's converters, noise, discretisation and J1–J9 (`benchmark.rs`); each study end
  to end on a short record (`scenario_outputs.rs`, `inter_story.rs`,
  `prototype_calibration.rs`, `estimator_sensitivity.rs`).
- **Inputs.** Unknown fields and malformed files rejected by name
  (`crates/rild-structures/tests/strict_inputs.rs`, `crates/rild-control/tests/serde.rs`).

The oracle for every structural study is the noncausal frequency-domain solution with ideal
RILD (`rild_structures::FrequencyDomainModel`), computed before the runs and never inside the
loop; the report's NRMSE, skew and ratio rows are all measured against it.
";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thinning_keeps_short_lists_and_the_ends_of_long_ones() {
        let short = r#"<polyline points="1,2 3,4"/>"#;
        assert_eq!(thin(short), short);
        let long: Vec<String> = (0..10_000).map(|i| format!("{i},0")).collect();
        let svg = format!(r#"<a points="{}"/><b points="5,5"/>"#, long.join(" "));
        let out = thin(&svg);
        let kept = out.split('"').nth(1).unwrap_or("").split_whitespace().count();
        assert!(kept <= MAX_POLYLINE_POINTS + 1, "{kept}");
        assert!(out.contains("0,0 ") && out.contains("9999,0\""));
        assert!(out.ends_with(r#"<b points="5,5"/>"#));
    }

    #[test]
    fn repeated_points_go_and_each_line_keeps_its_ends() {
        let svg = r#"<polyline points="1,1 1,1 1,1 2,2 2,2 3,3 3,3"/>"#;
        assert_eq!(thin(svg), r#"<polyline points="1,1 2,2 3,3"/>"#);
    }
}
