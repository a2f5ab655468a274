//! `--set path=value` overrides on a real scenario: nested fields, the printed scenario read
//! back, and errors that name the path.

use rild_studies::actuator::ActuatorRthsConfig;
use rild_studies::base_isolated::BaseIsolated;
use rild_study_kit::overrides::{Override, apply};
use rild_study_kit::{Study as _, read_scenario, scenario_to_ron};

fn read_config() -> ActuatorRthsConfig {
    read_scenario(&BaseIsolated::default_scenario()).unwrap()
}

#[test]
fn overrides_reach_nested_fields_and_keep_the_rest() {
    let base = read_config();
    let sets: Vec<Override> = [
        "tracking_deadband_n=5000",
        "adaptive.sampling_range_s=3.4",
        "integrator=cr",
        "controllers=[\"cfb\"]",
    ]
    .iter()
    .map(|s| Override::parse(s).unwrap())
    .collect();
    let c = apply(&base, &sets).unwrap();
    assert_eq!(c.tracking_deadband_n, 5000.0);
    assert_eq!(c.adaptive.sampling_range_s, 3.4);
    assert_eq!(c.integrator, rild_structures::Scheme::Cr);
    assert_eq!(c.controllers.len(), 1);
    assert_eq!(c.damper, base.damper);
    assert_eq!(apply(&base, &[]).unwrap(), base);
}

#[test]
fn the_printed_scenario_reads_back_to_the_same_configuration() {
    let base = read_config();
    let c = apply(&base, &[Override::parse("adaptive.sampling_range_s=3.4").unwrap()]).unwrap();
    let text = scenario_to_ron(&c).unwrap();
    assert!(text.contains("sampling_range_s: 3.4"), "{text}");
    let back: ActuatorRthsConfig = ron::from_str(&text).unwrap();
    assert_eq!(back, c);
}

#[test]
fn bad_overrides_name_the_path() {
    let base = read_config();
    let err = |s: &str| apply(&base, &[Override::parse(s).unwrap()]).unwrap_err().to_string();
    let unknown = err("adaptive.sampling_rate=3");
    assert!(
        unknown.contains("no field `sampling_rate`") && unknown.contains("sampling_rate_hz"),
        "{unknown}"
    );
    let typed = err("dt_s=fast");
    assert!(typed.contains("dt_s") && typed.contains("fast"), "{typed}");
    let scheme = err("integrator=euler");
    assert!(
        scheme.contains("integrator")
            && scheme.contains("unknown integrator `euler`; choose from zoh, cr, rk4, newmark"),
        "{scheme}"
    );
    let leaf = err("dt_s.x=1");
    assert!(leaf.contains("`dt_s` has no fields"), "{leaf}");
    let mut nan = base.clone();
    nan.records[0].scale = f64::NAN;
    let carried = apply(&nan, &[Override::parse("dt_s=0.001").unwrap()]).unwrap_err().to_string();
    assert!(carried.contains("records[0].scale") && carried.contains("not a finite number"), "{carried}");
}

#[test]
fn an_unset_optional_field_does_not_stop_an_override() {
    // JSON writes `None` as `null`, as it writes NaN: the benchmark's `duration_s: None` once
    // made every `--set` on it fail as "not a finite number".
    use rild_studies::benchmark::{Benchmark, BenchmarkScenario};
    let base: BenchmarkScenario = read_scenario(&Benchmark::default_scenario()).unwrap();
    assert_eq!(base.duration_s, None);
    let c = apply(&base, &[Override::parse("perturbed=3").unwrap()]).unwrap();
    assert_eq!((c.perturbed, c.duration_s), (3, None));
    let c = apply(&base, &[Override::parse("duration_s=2.5").unwrap()]).unwrap();
    assert_eq!(c.duration_s, Some(2.5));
}

#[test]
fn an_unknown_integrator_in_a_file_is_refused_naming_the_file_line_and_the_schemes() {
    let text = std::fs::read_to_string(BaseIsolated::default_scenario()).unwrap();
    assert!(text.contains("integrator: \"zoh\","));
    let dir = std::env::temp_dir().join(format!("rild-integrator-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.ron");
    std::fs::write(&path, text.replace("integrator: \"zoh\",", "integrator: \"euler\",")).unwrap();
    let err = read_scenario::<ActuatorRthsConfig>(&path).unwrap_err().to_string();
    std::fs::remove_dir_all(&dir).unwrap();
    let line = text.lines().position(|l| l.contains("integrator:")).unwrap() + 1;
    assert!(err.contains("bad.ron") && err.contains(&format!("{line}:")), "{err}");
    assert!(err.contains("unknown integrator `euler`; choose from zoh, cr, rk4, newmark"), "{err}");
}

#[test]
fn the_documented_inf_of_limits_and_fault_durations_is_accepted_by_set_and_a_sweeps_set() {
    let mut base = read_config();
    // A scenario with a fault, so that `faults` is a field `--set` can reach (an empty list is
    // left out of the scenario's serde form).
    base.faults = vec![rild_rths::fault::Fault::CoilOpenCircuit { start_s: 2.0, duration_s: 1.0 }];
    let set = |texts: &[&str]| {
        let sets: Vec<Override> = texts.iter().map(|s| Override::parse(s).unwrap()).collect();
        apply(&base, &sets)
    };
    // `--set`: the bare word, and "inf" inside a JSON value (JSON has no infinity).
    let c = set(&[
        "limits.divergence_m=inf",
        r#"faults=[{"frame_overrun": {"start_s": 1.0, "duration_s": "inf"}}]"#,
    ])
    .unwrap();
    assert_eq!(c.limits.divergence_m, f64::INFINITY);
    let rild_rths::fault::Fault::FrameOverrun { duration_s, .. } = c.faults[0] else {
        panic!("{:?}", c.faults)
    };
    assert_eq!(duration_s, f64::INFINITY);
    rild_studies::actuator::validate(&c).unwrap();
    // Only `inf` means off: another word is refused naming the path and what is accepted.
    let e = set(&["limits.divergence_m=off"]).unwrap_err().to_string();
    assert!(e.contains("limits.divergence_m") && e.contains("a number or `inf`"), "{e}");
    // A scenario that already holds the documented inf takes further overrides and keeps it;
    // an infinity where none is documented is still refused, naming its path.
    let mut off = base.clone();
    off.limits.actuator_stroke_m = f64::INFINITY;
    off.faults = vec![rild_rths::fault::Fault::CoilOpenCircuit { start_s: 2.0, duration_s: f64::INFINITY }];
    let c = apply(&off, &[Override::parse("dt_s=0.001").unwrap()]).unwrap();
    assert_eq!((c.dt_s, c.limits.actuator_stroke_m), (0.001, f64::INFINITY));
    assert_eq!(c.faults, off.faults);
    let mut wrong = base.clone();
    wrong.cfb_frequency_hz = f64::INFINITY;
    let e = apply(&wrong, &[Override::parse("dt_s=0.001").unwrap()]).unwrap_err().to_string();
    assert!(e.contains("cfb_frequency_hz") && e.contains("not a finite number"), "{e}");
    // A sweep's `set` goes through the same overrides.
    let spec: rild_studies::sweep::SweepSpec = ron::from_str(
        r#"(study: "base-isolated", set: ["limits.actuator_force_n=inf"],
            runs: [(record: "kobe-jma-ns", scale: 0.3, controller: "cfb", set: ["limits.specimen_stroke_m=inf"])])"#,
    )
    .unwrap();
    let edits = spec.edits(&spec.runs[0]).unwrap();
    let c = apply(&base, &edits.overrides).unwrap();
    assert_eq!((c.limits.actuator_force_n, c.limits.specimen_stroke_m), (f64::INFINITY, f64::INFINITY));
}
