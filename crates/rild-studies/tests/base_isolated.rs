//! The base-isolated scenario's loop: determinism, and every interlock provoked.

mod common;

use rild_rths::channel::Channel;
use rild_rths::fixed_step::FixedStepLoop as _;
use rild_rths::hybrid::Outcome;
use rild_rths::interlock::Limit;
use rild_studies::actuator::{self, ActuatorRthsConfig as BaseIsolatedConfig};
use rild_studies::base_isolated::BaseIsolated;
use rild_studies::config::{CompensatorChoice, ControllerSpec as ControllerName};
use rild_study_kit::read_scenario;
use rild_study_kit::{Quiet, Study as _};

fn config() -> BaseIsolatedConfig {
    read_scenario(&BaseIsolated::default_scenario()).expect("the shipped scenario file parses")
}

fn kobe(scale: f64, seconds: f64, dt: f64) -> Vec<f64> {
    let mut ag = rild_study_kit::records::load_ground_motion("kobe-jma-ns", scale, dt).unwrap();
    ag.truncate((seconds / dt) as usize);
    ag
}

fn run(
    config: &BaseIsolatedConfig,
    name: &ControllerName,
    ag: &[f64],
) -> (Outcome, rild_rths::recorder::Recorder) {
    let prepared = actuator::prepare(config).unwrap();
    let mut sim = actuator::build_loop(config, &prepared, name, ag.len()).unwrap();
    let outcome = sim.run(ag, |_| {});
    (outcome, sim.into_recorder())
}

#[test]
fn same_scenario_gives_bit_identical_output() {
    let mut c = config();
    // Noisy sensors exercise the seeded generators too.
    c.sensors.displacement.noise_rms = 1e-5;
    c.sensors.force.noise_rms = 50.0;
    let ag = kobe(0.3, 12.0, c.dt_s);
    let (a, ra) = run(&c, &ControllerName::AdaptiveVd, &ag);
    let (b, rb) = run(&c, &ControllerName::AdaptiveVd, &ag);
    assert_eq!(a, Outcome::Completed);
    assert_eq!(a, b);
    // Equal lengths and a non-trivial run: a zip over empty recorders would pass.
    assert_eq!((ra.len(), ra.columns().count()), (rb.len(), rb.columns().count()));
    assert_eq!(ra.len(), ag.len());
    let force = ra.column(rild_rths::channel::Channel::MeasuredForce).unwrap();
    assert!(force.iter().any(|f| f.abs() > 1e3), "the damper works");
    for (x, y) in ra.columns().zip(rb.columns()) {
        assert_eq!(x.len(), y.len());
        assert!(x.iter().zip(&y).all(|(p, q)| p.to_bits() == q.to_bits()));
    }
}

fn residual_delay_s(c: &BaseIsolatedConfig, ag: &[f64]) -> f64 {
    let (outcome, r) = run(c, &ControllerName::Cfb, ag);
    assert_eq!(outcome, Outcome::Completed);
    let target = r.column(rild_rths::channel::Channel::TargetDisplacement).unwrap();
    let measured = r.column(rild_rths::channel::Channel::InterfaceDisplacement).unwrap();
    rild_dsp::cross_correlation_delay(&target, &measured, c.dt_s, 200).unwrap().delay_s
}

#[test]
fn compensation_removes_most_of_the_actuator_delay() {
    // Uncompensated, the actuator loaded by the damper lags ≈ 20 ms on this record; the
    // scenario's adaptive model-based compensator must remove at least 70 % of that.
    let c = config();
    let ag = kobe(0.3, 20.0, c.dt_s);
    let compensated = residual_delay_s(&c, &ag);
    let bare =
        residual_delay_s(&BaseIsolatedConfig { compensator: CompensatorChoice::None, ..c.clone() }, &ag);
    assert!(bare > 0.01, "uncompensated delay {} ms", bare * 1e3);
    assert!(compensated.abs() < 0.3 * bare, "compensated {} ms vs bare {} ms", compensated * 1e3, bare * 1e3);
}

fn trip_of(outcome: Outcome) -> rild_rths::interlock::Trip {
    match outcome {
        Outcome::Stopped(t) => t,
        Outcome::Completed => panic!("the interlock did not trip"),
    }
}

#[test]
fn each_limit_trips_with_its_name_value_and_time() {
    type Tweak = fn(&mut BaseIsolatedConfig);
    let ag = kobe(0.6, 20.0, 0.0005);
    // Each limit with the value it is set to and the recorded signal it watches.
    let cases: [(&str, Tweak, f64, Limit, Channel); 4] = [
        (
            "specimen stroke",
            |c| c.limits.specimen_stroke_m = 0.02,
            0.02,
            Limit::SpecimenStroke,
            Channel::InterfaceDisplacement,
        ),
        (
            "actuator stroke",
            |c| c.limits.actuator_stroke_m = 0.015,
            0.015,
            Limit::ActuatorStroke,
            Channel::InterfaceDisplacement,
        ),
        (
            "actuator velocity",
            |c| c.limits.actuator_velocity_m_per_s = 0.02,
            0.02,
            Limit::ActuatorVelocity,
            Channel::InterfaceVelocity,
        ),
        (
            "actuator force",
            |c| c.limits.actuator_force_n = 30e3,
            30e3,
            Limit::ActuatorForce,
            Channel::SpecimenForce,
        ),
    ];
    for (label, tweak, threshold, limit, channel) in cases {
        let mut c = config();
        tweak(&mut c);
        let (outcome, r) = run(&c, &ControllerName::PassiveOn, &ag);
        let trip = trip_of(outcome);
        assert_eq!(trip.limit, limit, "{label}: {trip}");
        assert!(!r.is_empty() && r.len() < ag.len());
        // The trip is the first recorded sample beyond the limit, and it says which, when
        // and by how much: the recorder's last row is the tripping step.
        let signal = r.column(channel).unwrap();
        let (last, before) = signal.split_last().unwrap();
        assert_eq!(trip.threshold, threshold, "{label}: {trip}");
        assert_eq!(trip.value.to_bits(), last.to_bits(), "{label}: {trip} vs recorded {last}");
        assert!(trip.value.abs() > threshold, "{label}: {trip}");
        assert!(before.iter().all(|v| v.abs() <= threshold), "{label}: an earlier sample is beyond");
        assert_eq!(trip.time_s, (r.len() - 1) as f64 * c.dt_s, "{label}: {trip}");
        let text = trip.to_string();
        for part in [
            label.to_owned(),
            format!("±{threshold}"),
            format!("{:.6}", trip.value),
            format!("t = {:.4} s", trip.time_s),
        ] {
            assert!(text.contains(&part), "{part} in {text}");
        }
    }
    let mut c = config();
    let mut bad = ag.clone();
    bad[4000] = f64::NAN;
    c.limits.divergence_m = 10.0;
    let (outcome, r) = run(&c, &ControllerName::Cfb, &bad);
    let trip = trip_of(outcome);
    assert_eq!(trip.limit, Limit::NonFinite, "{trip}");
    assert_eq!(r.len(), 4001);
}

/// Breaks one field of a scenario.
type Spoil = fn(&mut BaseIsolatedConfig);

#[test]
fn bad_scenario_values_are_refused_naming_field_and_value() {
    let options = |dir: &str| common::RunOptions {
        out_dir: std::env::temp_dir().join(format!("rild-bad-scenario-{}-{dir}", std::process::id())),
        figures: false,
        paced: None,
    };
    let cases: [(&str, Spoil, &str); 14] = [
        ("dt-zero", |c| c.dt_s = 0.0, "dt_s = 0"),
        ("dt-long", |c| c.dt_s = 0.3, "dt_s = 0.3: must be at most 0.01 s"),
        ("eta", |c| c.loss_factor = -0.5, "loss_factor = -0.5"),
        ("scale", |c| c.records[0].scale = f64::NAN, "records.scale = NaN"),
        ("records", |c| c.records.clear(), "at least one record"),
        ("csv", |c| c.csv_decimation = 0, "csv_decimation = 0"),
        ("devices", |c| c.device_count = 0, "device_count = 0"),
        ("limit-negative", |c| c.limits.actuator_force_n = -1.0, "limits.actuator_force_n = -1"),
        ("limit-nan", |c| c.limits.divergence_m = f64::NAN, "limits.divergence_m = NaN"),
        ("window", |c| c.records[0].window_s = Some((5.0, 1.0)), "records[0].window_s = 1"),
        // Clipped by the damper's driver, never silently: refused, naming both values.
        (
            "passive-on",
            |c| c.passive_on_current_a = 1e9,
            "passive_on_current_a = 1000000000: exceeds the damper's damper.max_current_a = 2.5 A",
        ),
        // Parts this run does not build are checked too: only `cfb` runs here.
        (
            "unused-adaptive",
            |c| {
                c.controllers = vec![ControllerName::Cfb];
                c.adaptive.sampling_range_s = f64::NAN;
            },
            "sampling_range_s",
        ),
        (
            "unused-deadband",
            |c| {
                c.tracking.law = rild_studies::config::TrackingLawChoice::LagAware;
                c.tracking_deadband_n = f64::NAN;
            },
            "tracking_deadband_n",
        ),
        ("nominal", |c| c.nominal_frequency_hz = f64::NAN, "nominal_frequency_hz = NaN"),
    ];
    for (name, spoil, expect) in cases {
        let mut c = config();
        spoil(&mut c);
        let err = common::run::<BaseIsolated>(&c, &options(name), &Quiet).unwrap_err().to_string();
        assert!(err.contains(expect), "{name}: {err}");
        // Refused before anything was written.
        assert!(!options(name).out_dir.exists(), "{name}: wrote outputs");
    }
}

#[test]
fn errors_name_the_field_and_keep_their_source() {
    let mut c = config();
    c.isolation_story = "13".into();
    let options = common::RunOptions {
        out_dir: std::env::temp_dir().join("rild-never-written"),
        figures: false,
        paced: None,
    };
    let err = common::run::<BaseIsolated>(&c, &options, &Quiet).unwrap_err();
    let text = err.to_string();
    assert!(text.contains("isolation_story") && text.contains("\"13\""), "{text}");
    assert!(std::error::Error::source(&err).is_some(), "the structure's error is kept as the source");
    c = config();
    c.records[0].name = "no-such-record".into();
    let err = common::run::<BaseIsolated>(&c, &options, &Quiet).unwrap_err();
    assert!(err.to_string().contains("no-such-record"), "{err}");
    assert!(std::error::Error::source(&err).is_some());
}

/// The semi-active bound applies the controller's desired force without lag, clipped to the
/// damper's steady band at the specimen's velocity: the recorded force is exactly that clip
/// (the device evaluates the same formula on the same velocity sample).
#[test]
fn semi_active_bound_is_the_clipped_desired_force() {
    use rild_rths::channel::Channel;
    let c = config();
    let bound = c
        .controllers
        .iter()
        .find(|s| s.name() == "semi-active-bound-cfb")
        .expect("the shipped scenario runs the CFB bound")
        .clone();
    assert_eq!(bound.controller(), &ControllerName::Cfb);
    let ag = kobe(0.3, 6.0, c.dt_s);
    let (outcome, r) = run(&c, &bound, &ag);
    assert_eq!(outcome, Outcome::Completed);
    let damper = c.damper.build(c.dt_s).unwrap();
    let (f, fd, v) = (
        r.column(Channel::SpecimenForce).unwrap(),
        r.column(Channel::DesiredForce).unwrap(),
        r.column(Channel::InterfaceVelocity).unwrap(),
    );
    let mut clipped = 0;
    for k in 0..f.len() {
        let (off, on) = (damper.steady_force_n(v[k], 0.0), damper.steady_force_n(v[k], 2.5));
        let expect = fd[k].clamp(off.min(on), off.max(on));
        assert_eq!(f[k], expect, "sample {k}");
        clipped += usize::from(expect != fd[k]);
    }
    // Both regimes occur: the bound is not the desired force itself.
    assert!(clipped > 100 && clipped < f.len() - 100, "{clipped} of {} samples clipped", f.len());
}

/// Over the first 12 s of 30 % Kobe, the lag-aware law's dissipative tracking NRMSE is well
/// below the over-driven law's (measured 0.142 against 0.220 when written, before the strong
/// motion; the margin allows for retuning, not for losing the improvement).
#[test]
fn lag_aware_tracks_better_than_the_overdriven_law() {
    use rild_rths::channel::Channel;
    use rild_studies::config::TrackingLawChoice;
    let mut c = config();
    let ag = kobe(0.3, 12.0, c.dt_s);
    let mut nrmse = |law| {
        c.tracking.law = law;
        let (outcome, r) = run(&c, &ControllerName::Cfb, &ag);
        assert_eq!(outcome, Outcome::Completed);
        let (f, fd, v) = (
            r.column(Channel::SpecimenForce).unwrap(),
            r.column(Channel::DesiredForce).unwrap(),
            r.column(Channel::InterfaceVelocity).unwrap(),
        );
        rild_dsp::dissipative_tracking(&fd, &f, &v).unwrap().nrmse.unwrap()
    };
    let lag_aware = nrmse(TrackingLawChoice::LagAware);
    let overdriven = nrmse(TrackingLawChoice::Overdriven);
    assert!(lag_aware < 0.8 * overdriven, "lag-aware {lag_aware}, over-driven {overdriven}");
}

/// `--set tracking.law=…` selects the law; an unknown law, a bound of a controller without a
/// desired force and a bad lag-aware setting are refused naming the field.
#[test]
fn tracking_settings_are_selected_and_checked() {
    use rild_studies::config::TrackingLawChoice;
    use rild_study_kit::overrides::{Override, apply};
    let c = config();
    assert_eq!(c.tracking.law, TrackingLawChoice::LagAware);
    let set = |text: &str| apply(&c, &[Override::parse(text).unwrap()]);
    assert_eq!(set("tracking.law=overdriven").unwrap().tracking.law, TrackingLawChoice::Overdriven);
    let e = set("tracking.law=relay").unwrap_err().to_string();
    assert!(e.contains("tracking.law") && e.contains("lag_aware"), "{e}");
    let bad = set("tracking.field_response_time_s=0.5").unwrap();
    let e = actuator::validate(&bad).unwrap_err().to_string();
    assert!(e.contains("tracking") && e.contains("field_response_time_s") && e.contains("0.5"), "{e}");
    let mut bound_of_passive = c.clone();
    bound_of_passive.controllers.push(ControllerName::SemiActiveBound {
        name: "bound-of-passive".into(),
        of: Box::new(ControllerName::PassiveOn),
    });
    let e = actuator::validate(&bound_of_passive).unwrap_err().to_string();
    assert!(e.contains("bound-of-passive") && e.contains("passive-on"), "{e}");
}

fn hachinohe(scale: f64, seconds: f64, dt: f64) -> Vec<f64> {
    let mut ag = rild_study_kit::records::load_ground_motion("hachinohe-ns", scale, dt).unwrap();
    ag.truncate((seconds / dt) as usize);
    ag
}

fn desired_force(c: &BaseIsolatedConfig, name: &str, ag: &[f64]) -> Vec<f64> {
    let spec = ControllerName::parse(name, &c.controllers).unwrap();
    let (outcome, r) = run(c, &spec, ag);
    assert_eq!(outcome, Outcome::Completed, "{name}");
    r.column(rild_rths::channel::Channel::DesiredForce).unwrap()
}

/// Issue 32 (a): the warm-up is a scenario setting (zero-filled window by default), and the
/// shipped scenario runs the adaptive laws under the other two settings beside it. Over the
/// first 3 s of 50 % Hachinohe (the 4 s window not yet full) holding the nominal frequency asks
/// for exactly fixed CFB's force; the zero-filled and growing windows estimate and differ.
#[test]
fn the_warm_up_setting_decides_what_the_adaptive_laws_ask_for_before_the_window_fills() {
    let c = config();
    assert_eq!(c.adaptive.warm_up, rild_control::WarmUp::ZeroFilled);
    for (name, warm_up) in [
        ("adaptive-vd-hold", rild_control::WarmUp::HoldNominal),
        ("adaptive-ad-hold", rild_control::WarmUp::HoldNominal),
        ("adaptive-vd-grow", rild_control::WarmUp::GrowWindow),
        ("adaptive-ad-grow", rild_control::WarmUp::GrowWindow),
    ] {
        let spec = ControllerName::parse(name, &c.controllers).unwrap();
        assert_eq!(spec.warm_up_override(), Some(warm_up), "{name}");
        assert!(spec.is_adaptive(), "{name}");
    }
    let ag = hachinohe(0.5, 3.0, c.dt_s);
    let cfb = desired_force(&c, "cfb", &ag);
    let hold = desired_force(&c, "adaptive-vd-hold", &ag);
    assert!(cfb.iter().any(|f| f.abs() > 1e3), "the run asks for force");
    assert!(cfb.iter().zip(&hold).all(|(a, b)| a.to_bits() == b.to_bits()), "hold-nominal is CFB");
    let largest_gap = |other: &[f64]| cfb.iter().zip(other).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    let peak = rild_dsp::peak(&cfb).unwrap();
    for name in ["adaptive-vd", "adaptive-vd-grow", "adaptive-ad"] {
        let gap = largest_gap(&desired_force(&c, name, &ag));
        assert!(gap > 0.05 * peak, "{name}: {gap} N of {peak} N");
    }
    // A warm-up variant must set an adaptive law of its own.
    let mut bad = c.clone();
    bad.controllers.push(ControllerName::WithWarmUp {
        name: "cfb-hold".into(),
        of: Box::new(ControllerName::Cfb),
        warm_up: rild_control::WarmUp::HoldNominal,
    });
    let err = actuator::validate(&bad).unwrap_err().to_string();
    assert!(err.contains("with_warm_up(cfb-hold)"), "{err}");
}
