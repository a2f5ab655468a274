//! The IDA planner (hunt, bracket, fill) on synthetic rows whose response is a known function of
//! the scale, the sweep file's `ida` block, and one short IDA through `run_sweep` on the
//! base-isolated study.

use std::path::Path;

use rild_studies::sweep::ida::{self, next_wave, rows_from_json};
use rild_studies::sweep::{PlannedRun, Row, SweepOptions, SweepSpec, run_sweep};
use rild_study_kit::Quiet;
use serde_json::json;

fn spec(ida: &str) -> SweepSpec {
    SweepSpec::parse(&format!(r#"(study: "base-isolated", ida: ({ida}))"#), Path::new("ida.ron")).unwrap()
}

const TWO_CURVES: &str = r#"records: ["kobe-jma-ns", "hachinohe-ns"], controllers: ["cfb"],
    max_scale: 2.0, resolution: 0.01, runs_per_curve: 12,
    limit: (column: "drift", value: 0.002),
    limit_states: [(name: "half", column: "drift", value: 0.001)]"#;

/// A synthetic row: drift `0.004 s^1.5` for kobe (crossing 0.002 at s = 0.5^(2/3) = 0.62996),
/// `0.001 s` for hachinohe (never crossing below scale 2).
fn row_of(p: &PlannedRun, stop_at: Option<f64>) -> Row {
    let s = p.run.scale;
    let drift = if p.run.record == "kobe-jma-ns" { 0.004 * s.powf(1.5) } else { 0.001 * s };
    let stopped = if stop_at.is_some_and(|t| s >= t) { "interlock" } else { "" };
    vec![("id".into(), json!(p.id)), ("drift".into(), json!(drift)), ("stopped".into(), json!(stopped))]
}

/// Runs waves to the end, checking each wave against a JSON round trip and a reversed order of
/// the rows (resuming from disk plans the same runs); returns the rows and the waves' sizes.
fn run_all(spec: &SweepSpec, stop_at: Option<f64>) -> (Vec<Row>, Vec<usize>) {
    let (mut rows, mut waves) = (Vec::new(), Vec::new());
    loop {
        let wave = next_wave(spec, &rows).unwrap();
        let back = rows_from_json(&serde_json::to_string(&rows).unwrap()).unwrap();
        let mut reversed = back.clone();
        reversed.reverse();
        assert_eq!(next_wave(spec, &reversed).unwrap(), wave, "the same wave from rows read back");
        if wave.is_empty() {
            return (rows, waves);
        }
        waves.push(wave.len());
        rows.extend(wave.iter().map(|p| row_of(p, stop_at)));
    }
}

fn scales_of(spec: &SweepSpec, rows: &[Row], record: &str) -> Vec<(f64, bool)> {
    let by_id = ida::rows_by_id(rows);
    let curves = ida::trace(spec, &mut |id| by_id.get(id).map(|r| (*r).clone())).unwrap();
    let c = curves.iter().find(|c| c.record == record).unwrap();
    c.done.iter().map(|(p, r)| (p.run.scale, ida::passes(r, "drift", 0.002).unwrap())).collect()
}

#[test]
fn the_hunt_grows_its_steps_and_the_bracket_closes_on_the_crossing_within_resolution() {
    let spec = spec(TWO_CURVES);
    let (rows, waves) = run_all(&spec, None);
    // Both curves spend their whole budget; one run per curve per wave.
    assert_eq!(rows.len(), 24);
    assert!(waves.iter().all(|&w| w <= 2), "{waves:?}");
    let kobe = scales_of(&spec, &rows, "kobe-jma-ns");
    // Hunt: steps 0.1, 0.15, 0.2, 0.25 from 0.1; 0.8 is the first past 0.62996.
    let hunt: Vec<f64> = kobe.iter().take(5).map(|p| p.0).collect();
    assert_eq!(hunt, [0.1, 0.2, 0.35, 0.55, 0.8]);
    let crossing = 0.5f64.powf(2.0 / 3.0);
    let hi = kobe.iter().filter(|p| p.1).map(|p| p.0).fold(f64::INFINITY, f64::min);
    let lo = kobe.iter().filter(|p| !p.1 && p.0 < hi).map(|p| p.0).fold(0.0, f64::max);
    assert!(lo < crossing && crossing <= hi && hi - lo <= 0.01, "bracket [{lo}, {hi}] of {crossing}");
    // Bisection: 0.25 halves five times to under 0.01 (midpoints rounded half away from zero:
    // 0.62815 → 0.6282); then two fill runs, widest gaps first.
    let bisect: Vec<f64> = kobe[5..10].iter().map(|p| p.0).collect();
    assert_eq!(bisect, [0.675, 0.6125, 0.6438, 0.6282, 0.636]);
    let fill: Vec<f64> = kobe[10..].iter().map(|p| p.0).collect();
    assert_eq!(fill, [0.45, 0.275]);
    // Every scale has at most 4 decimals.
    assert!(kobe.iter().all(|p| (p.0 * 1e4 - (p.0 * 1e4).round()).abs() < 1e-9));
    // Hachinohe never passes: the hunt ends at max_scale, the rest fills below it.
    let hachi = scales_of(&spec, &rows, "hachinohe-ns");
    assert!(hachi.iter().all(|p| !p.1));
    assert_eq!(hachi.iter().map(|p| p.0).fold(0.0, f64::max), 2.0);
    let hunt: Vec<f64> = hachi[..9].iter().map(|p| p.0).collect();
    assert_eq!(hunt, [0.1, 0.2, 0.35, 0.55, 0.8, 1.1, 1.45, 1.85, 2.0], "2.3 overshoots: max_scale instead");
}

#[test]
fn the_budget_bounds_every_curve_and_a_narrow_bracket_ends_one_early() {
    for budget in [1usize, 3, 7] {
        let spec = spec(&TWO_CURVES.replace("runs_per_curve: 12", &format!("runs_per_curve: {budget}")));
        let (rows, _) = run_all(&spec, None);
        assert_eq!(rows.len(), 2 * budget);
    }
    // A coarse resolution: the bracket stops at the hunt's (0.55, 0.8]; fill until the gaps are
    // all at or below 0.3 (none here), so the curve ends after 5 of its 50 runs.
    let coarse = spec(&TWO_CURVES.replace("resolution: 0.01", "resolution: 0.3").replace("12", "50"));
    let (rows, _) = run_all(&coarse, None);
    assert_eq!(scales_of(&coarse, &rows, "kobe-jma-ns").len(), 5);
}

#[test]
fn a_stopped_run_counts_as_passed() {
    let spec = spec(TWO_CURVES);
    let (rows, _) = run_all(&spec, Some(0.35));
    for record in ["kobe-jma-ns", "hachinohe-ns"] {
        let points = scales_of(&spec, &rows, record);
        let hi = points.iter().filter(|p| p.1).map(|p| p.0).fold(f64::INFINITY, f64::min);
        let lo = points.iter().filter(|p| !p.1 && p.0 < hi).map(|p| p.0).fold(0.0, f64::max);
        // Stopped from 0.35 on, so the bracket closes on 0.35 from below.
        assert!(lo < 0.35 && hi >= 0.35 && hi - lo <= 0.01, "{record}: [{lo}, {hi}]");
        assert_eq!(points[..3].iter().map(|p| p.0).collect::<Vec<_>>(), [0.1, 0.2, 0.35]);
    }
}

#[test]
fn a_row_without_the_limit_column_is_refused_naming_it() {
    let spec = spec(TWO_CURVES);
    let wave = next_wave(&spec, &[]).unwrap();
    let row: Row = vec![("id".into(), json!(wave[0].id)), ("peak_drift_m".into(), json!(0.1))];
    let err = next_wave(&spec, &[row]).unwrap_err().to_string();
    assert!(err.contains("`drift`") && err.contains("peak_drift_m") && err.contains("ida.limit"), "{err}");
}

#[test]
fn bad_ida_blocks_are_refused_naming_the_field() {
    let err = |ida: &str| {
        SweepSpec::parse(&format!(r#"(study: "base-isolated", ida: ({ida}))"#), Path::new("s.ron"))
            .unwrap_err()
            .to_string()
    };
    for (from, to, expect) in [
        ("max_scale: 2.0", "max_scale: -2.0", "ida.max_scale = -2"),
        ("max_scale: 2.0", "max_scale: 0.05", "ida.max_scale = 0.05 is below ida.first_scale = 0.1"),
        ("resolution: 0.01", "resolution: 0.00001", "ida.resolution = 0.00001"),
        ("runs_per_curve: 12", "runs_per_curve: 0", "ida.runs_per_curve = 0"),
        ("max_scale: 2.0,", "max_scale: 2.0, step: 0.00001,", "ida.step = 0.00001 must be ≥ 0.0001"),
        (r#"controllers: ["cfb"]"#, "controllers: []", "ida.controllers is empty"),
        (r#"controllers: ["cfb"]"#, r#"controllers: ["cfb", "cfb"]"#, "ida.controllers[1]"),
        ("value: 0.002", "value: inf", "ida.limit.value = inf"),
        (r#"(name: "half""#, r#"(name: """#, "ida.limit_states[0].name is empty"),
        ("max_scale: 2.0,", "max_scale: 2.0, step_increase: -0.1,", "ida.step_increase = -0.1"),
        ("max_scale: 2.0,", "max_scale: 2.0, steps: 3,", "steps"),
        ("max_scale: 2.0,", "", "max_scale"),
    ] {
        let text = TWO_CURVES.replace(from, to);
        assert_ne!(text, TWO_CURVES, "{from}");
        let e = err(&text);
        assert!(e.contains(expect), "{to}: {e}");
    }
    let both = SweepSpec::parse(
        &format!(
            r#"(study: "base-isolated", ida: ({TWO_CURVES}), runs: [(record: "kobe-jma-ns", scale: 1.0, controller: "cfb")])"#
        ),
        Path::new("s.ron"),
    )
    .unwrap_err()
    .to_string();
    assert!(both.contains("`ida`") && both.contains("without `grid` and `runs`"), "{both}");
}

/// One curve of three runs on the base-isolated study at 1 kHz (as fixtures/sweeps/smoke.ron):
/// the waves run, a second call resumes with nothing to run, and the IDA's files are written.
#[test]
fn an_ida_runs_through_run_sweep_and_resumes() {
    let dir = std::env::temp_dir().join(format!("rild-sweep-ida-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let spec = SweepSpec::parse(
        r#"(study: "base-isolated", set: ["dt_s=0.001"], ida: (
            records: ["northridge-sylmar-ns"], controllers: ["cfb"],
            first_scale: 0.2, step: 0.4, max_scale: 1.0, resolution: 0.05, runs_per_curve: 3,
            limit: (column: "peak_drift_m", value: 0.05),
            limit_states: [(name: "drift 5 cm", column: "peak_drift_m", value: 0.05),
                           (name: "drift 1 mm", column: "peak_drift_m", value: 0.001)]))"#,
        Path::new("ida.ron"),
    )
    .unwrap();
    let options = SweepOptions { out_dir: dir.clone(), keep_timeseries: false };
    let report = run_sweep(&spec, &options, &Quiet).unwrap();
    assert!(report.failed.is_empty(), "{:?}", report.failed);
    assert_eq!((report.rows.len(), report.skipped), (3, 0));
    let again = run_sweep(&spec, &options, &Quiet).unwrap();
    assert_eq!((again.rows.len(), again.skipped), (3, 3));
    // Rows are read back from disk in both calls, so the tables are the same to the bit.
    assert_eq!(again.rows, report.rows);
    // The table's rows are the whole IDA: the pure planner has nothing left to plan from them.
    assert_eq!(ida::cell(&report.rows[0], "scale"), Some(0.2));
    assert!(next_wave(&spec, &report.rows).unwrap().is_empty());
    for f in ["ida.json", "fragility.json", "fragility.csv", "ida-curves.svg", "fragility.svg", "results.csv"]
    {
        assert!(dir.join(f).is_file(), "{f}");
    }
    let ida: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("ida.json")).unwrap()).unwrap();
    let points = ida["curves"][0]["points"].as_array().unwrap();
    assert_eq!(points.len(), 3);
    let unit = ida["curves"][0]["pga_g_at_scale_1"].as_f64().unwrap();
    for p in points {
        assert_eq!(p["pga_g"].as_f64().unwrap(), p["scale"].as_f64().unwrap() * unit);
    }
    // One curve: no fit (fewer than 2 uncensored capacities), said so.
    let csv = std::fs::read_to_string(dir.join("fragility.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3, "{csv}");
    assert!(csv.contains("at least 2"), "{csv}");
    std::fs::remove_dir_all(&dir).unwrap();
}
