//! The shake-table experiment on short records: on a perfect table the dynamically
//! substructured prototype with a viscous damper reproduces the frequency-domain solution of
//! the whole structure, the matched viscous coefficient reproduces the other controller's peak
//! drift, an interlock trip keeps every row and file, the pre-filter removes what the table
//! cannot carry, and bad settings are refused by name.

mod common;

use rild_structures::{Element, ElementKind, FrequencyDomainModel, Output, Padding};
use rild_studies::config::ControllerSpec;
use rild_studies::experiment::Experiment as _;
use rild_studies::shake_table::{ShakeTableRthsConfig, TableChoice};
use rild_studies::shake_table_inter_story::ShakeTableInterStory;
use rild_studies::shake_table_specimen::ShakeTableSpecimen;
use rild_study_kit::{Quiet, Scenario as _, Study as _};
use rild_study_kit::{RecordChoice, read_scenario};

fn temp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("rild-shake-table-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn record(path: &std::path::Path, scale: f64) -> RecordChoice {
    RecordChoice {
        name: path.display().to_string(),
        scale,
        scale_to_reference_drift_m: None,
        scale_to_reference_force_n: None,
        note: None,
        window_s: None,
    }
}

fn nrmse(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let num: f64 = a[..n].iter().zip(&b[..n]).map(|(x, y)| (x - y) * (x - y)).sum();
    let den: f64 = b[..n].iter().map(|y| y * y).sum();
    (num / den).sqrt()
}

#[test]
fn a_substructured_viscous_prototype_on_a_perfect_table_matches_the_whole_structure() {
    let dir = temp("viscous");
    let path = common::record_prefix(&dir, "kobe-jma-ns", 12.0);
    let mut config: ShakeTableRthsConfig = read_scenario(&ShakeTableInterStory::default_scenario()).unwrap();
    config.table = TableChoice::Perfect;
    config.prefilter = None;
    config.records = vec![record(&path, 0.2)];
    config.controllers = vec![
        ControllerSpec::Cfb,
        ControllerSpec::ViscousMatched { name: "viscous".into(), peak_drift_of: "cfb".into() },
    ];
    let p = config.prepare().unwrap();
    let ag =
        rild_study_kit::records::load_ground_motion(&path.display().to_string(), 0.2, config.dt_s).unwrap();
    let case = config.run_case(&p, &config.controllers[1], &ag, None, &Quiet).unwrap();
    let c = case.calibrated.as_ref().unwrap().value;
    // The whole 10-DOF structure with the same dashpot across story 10, solved exactly in the
    // frequency domain.
    let element = Element::new(&p.structure, "10", ElementKind::Viscous { damping_n_s_per_m: c }).unwrap();
    let model = FrequencyDomainModel::new(&p.structure, &[element]).unwrap();
    let exact = model.response(&ag, config.dt_s, &[Output::Drift(p.link)], &Padding::default()).unwrap();
    let drift = case.signals.get(rild_studies::signals::Signal::Drift(p.link));
    let error = nrmse(drift, &exact[0]);
    println!("substructured viscous prototype, c = {c:.1} N·s/m: story-10 drift NRMSE {error:.2e}");
    // The loop holds the ground and table accelerations over each step and feeds the base
    // shear back one step late (first order in Δt = 1 ms against 0.25-2.3 Hz response); the
    // frequency-domain solution interpolates the record band-limited. Both differences are
    // 2.9e-3 here; the bound allows twice that.
    assert!(error < 6e-3, "{error}");

    // The calibrated coefficient reproduces CFB's peak drift to the calibration tolerance.
    let cfb = config.run_case(&p, &ControllerSpec::Cfb, &ag, None, &Quiet).unwrap();
    let peak = |s: &rild_studies::signals::Signals| {
        rild_dsp::peak(s.get(rild_studies::signals::Signal::Drift(p.link))).unwrap()
    };
    let (target, matched) = (peak(&cfb.signals), peak(&case.signals));
    assert!((matched - target).abs() <= 1e-4 * target, "{matched} vs {target}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_interlock_trip_keeps_the_rows_and_files_and_says_why() {
    let dir = temp("trip");
    let path = common::record_prefix(&dir, "kobe-jma-ns", 10.0);
    let mut config: ShakeTableRthsConfig = read_scenario(&ShakeTableSpecimen::default_scenario()).unwrap();
    config.loss_factors = vec![0.4];
    config.records = vec![record(&path, 0.3)];
    config.controllers = vec![ControllerSpec::Cfb, ControllerSpec::PassiveOff];
    // A 1 mm table stroke: the table stops within the first strong cycle.
    config.table_limits.stroke_m = 1e-3;
    let options = common::RunOptions { out_dir: dir.join("out"), figures: true, paced: None };
    let results = common::run::<ShakeTableSpecimen>(&config, &options, &Quiet).unwrap();
    let summary = &results[0].summary;
    for file in ["summary.json", "timeseries.csv", "scenario.ron", "table-tracking.svg", "drift.svg"] {
        assert!(results[0].out_dir.join(file).is_file(), "{file}");
    }
    // Every row of the untripped reference is kept, and each tripped case's columns hold
    // exactly its rows up to and including the tripping step, then nothing.
    let csv = std::fs::read_to_string(results[0].out_dir.join("timeseries.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let column = |name: &str| header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("{name}"));
    let samples = {
        let ground =
            rild_study_kit::records::load_ground_motion(&path.display().to_string(), 0.3, config.dt_s);
        config.ground_motion(ground.unwrap()).unwrap().len()
    };
    assert_eq!(rows.len(), samples.div_ceil(config.csv_decimation), "the reference runs the whole record");
    let last_s: f64 = rows.last().unwrap()[column("time_s")].parse().unwrap();
    assert!(rows.iter().all(|r| !r[column("drift_noncausal_m")].is_empty()));
    for row in &summary.runs[1..] {
        let stopped = row.stopped.as_deref().unwrap_or_default();
        assert!(stopped.contains("table displacement"), "{}: {stopped}", row.controller);
        // "… = <value> m at t = <time> s": beyond the 1 mm stroke, within the record.
        let number = |after: &str| -> f64 {
            let rest = &stopped[stopped.rfind(after).unwrap() + after.len()..];
            rest.split_whitespace().next().unwrap().parse().unwrap()
        };
        let (value, trip_s) = (number("= "), number("t = "));
        assert!(value.abs() > 1e-3 && trip_s > 0.0 && trip_s < last_s, "{stopped}");
        let drift = column(&format!("drift_{}_m", row.controller.replace('-', "_")));
        let filled = rows.iter().take_while(|r| !r[drift].is_empty()).count();
        assert!(rows[filled..].iter().all(|r| r[drift].is_empty()), "{}: a gap", row.controller);
        let trip_step = (trip_s / config.dt_s).round() as usize;
        assert_eq!(filled, trip_step / config.csv_decimation + 1, "{}: {stopped}", row.controller);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_prefilter_removes_a_constant_offset() {
    let config: ShakeTableRthsConfig = read_scenario(&ShakeTableSpecimen::default_scenario()).unwrap();
    let filtered = config.ground_motion(vec![1.0; 20_000]).unwrap();
    // A 2-pole high-pass at 0.25 Hz: a step decays with time constant ≈ 1/(ω_c ζ) ≈ 0.9 s;
    // after 20 s nothing is left.
    assert!(filtered[0] > 0.9, "{}", filtered[0]);
    assert!(filtered[19_999].abs() < 1e-6, "{}", filtered[19_999]);
}

#[test]
fn bad_settings_are_refused_by_name() {
    let base: ShakeTableRthsConfig = read_scenario(&ShakeTableInterStory::default_scenario()).unwrap();
    let check = |edit: &dyn Fn(&mut ShakeTableRthsConfig), field: &str| {
        let mut c = base.clone();
        edit(&mut c);
        let err = c.validate().unwrap_err().to_string();
        assert!(err.contains(field), "{field}: {err}");
    };
    check(&|c| c.loss_factors = vec![0.6, f64::NAN], "loss_factors[1]");
    check(&|c| c.loss_factors.clear(), "loss_factors");
    check(&|c| c.dt_s = 0.02, "dt_s");
    check(&|c| c.passive_on_voltage_v = 80.0, "passive_on_voltage_v");
    check(&|c| c.table_limits.velocity_m_per_s = -1.0, "table_limits.velocity_m_per_s");
    check(
        &|c| {
            c.controllers =
                vec![ControllerSpec::ViscousMatched { name: "viscous".into(), peak_drift_of: "cfb".into() }];
        },
        "peak_drift_of",
    );
    check(
        &|c| c.prefilter = Some(rild_studies::shake_table::Prefilter { order: 0, cutoff_hz: 0.25 }),
        "prefilter.order",
    );
}
