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
