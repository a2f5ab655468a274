//! The classic RTHS failure: an elastic specimen behind an uncompensated actuator delay. The
//! delayed restoring force `k·x(t − τ) ≈ k·x − kτ·ẋ` acts as negative damping `kτ`; when that
//! exceeds the structure's own damping the loop diverges, and the divergence interlock must
//! stop it and keep what was recorded. With the delay compensated the same loop stays stable.

use rild_control::{CommandUnit, ConstantCommandConfig};
use rild_devices::{MaxwellConfig, MaxwellDiscretisation, PerfectSensor, ServoActuatorConfig};
use rild_rths::channel::Channel;
use rild_rths::compensator::PolynomialExtrapolation;
use rild_rths::components::{AnyCompensator, AnyController, AnyTrackingLaw};
use rild_rths::fixed_step::FixedStepLoop as _;
use rild_rths::hybrid::{Components, HybridSimulation, Outcome, Sensors};
use rild_rths::interlock::{Limit, Limits};
use rild_rths::recorder::Recorder;

mod common;
use common::Sdof;

fn run(delay_ms: f64, compensator: AnyCompensator) -> (Outcome, Recorder) {
    let dt = 0.0005;
    let (m, k) = (1000.0_f64, 1.0e5_f64);
    // Elastic specimen: a Maxwell element whose dashpot is so stiff it acts as a 4e5 N/m spring.
    let specimen = MaxwellConfig {
        stiffness_n_per_m: 4.0e5,
        damping_n_s_per_m: 1.0e12,
        discretisation: MaxwellDiscretisation::ExactPiecewiseLinear,
    }
    .build(dt)
    .unwrap();
    let omega = ((k + 4.0e5) / m).sqrt();
    let components = Components {
        substructure: Sdof::new(m, 0.02 * 2.0 * m * omega, k, dt),
        controller: AnyController::Passive,
        tracking_law: AnyTrackingLaw::Constant(
            ConstantCommandConfig { command: 0.0, unit: CommandUnit::Volts }.build(dt).unwrap(),
        ),
        compensator,
        // Hydraulic limits far away, so that the divergence interlock is what stops the run.
        plant: ServoActuatorConfig {
            delay_ms,
            velocity_limit_m_per_s: 100.0,
            stroke_m: 10.0,
            force_capacity_n: 1e9,
            ..Default::default()
        }
        .build(dt)
        .unwrap(),
        specimen,
        sensors: Sensors {
            displacement: PerfectSensor,
            velocity: PerfectSensor,
            acceleration: PerfectSensor,
            force: PerfectSensor,
        },
    };
    let steps = 20_000;
    // A short ground pulse, then free vibration.
    let ground: Vec<f64> = (0..steps).map(|i| if i < 200 { 2.0 } else { 0.0 }).collect();
    let limits = Limits { divergence_m: 0.2, ..Limits::OFF };
    let mut sim = HybridSimulation::new(components, limits, dt, steps, &["mass".to_owned()]);
    let outcome = sim.run(&ground, |_| {});
    (outcome, sim.into_recorder())
}

#[test]
fn uncompensated_delay_diverges_and_the_interlock_stops_the_run() {
    let (outcome, recorder) = run(20.0, AnyCompensator::PassThrough(rild_rths::compensator::PassThrough));
    let recorded = recorder.len();
    let Outcome::Stopped(trip) = outcome else { panic!("the loop stayed stable") };
    assert_eq!(trip.limit, Limit::Divergence, "{trip}");
    assert!(
        trip.to_string().contains("divergence limit ±0.2 m tripped: numerical substructure displacement"),
        "{trip}"
    );
    // Every step up to and including the tripping one is kept.
    assert_eq!(recorded as f64, (trip.time_s / 0.0005).round() + 1.0);
}

#[test]
fn the_same_loop_with_delay_compensation_stays_stable() {
    // The bare actuator lags ≈ 7 ms plus the 20 ms delay: predict that far ahead.
    let comp = AnyCompensator::Polynomial(PolynomialExtrapolation::new(2, 27.0, 0.0005).unwrap());
    let (outcome, r) = run(20.0, comp);
    assert_eq!(outcome, Outcome::Completed);
    assert_eq!(r.len(), 20_000);
    // Completing is not enough (a loop that never moved completes too): after the 0.1 s pulse
    // the mass rings and its free vibration decays, as the structure's own 2 % damping
    // (plus what the over-predicting compensator adds) makes it. At 2 % of critical and
    // ω = 22.4 rad/s the envelope falls by e^(−0.02·22.4·t): by more than ×20 over 7 s.
    let x = r.column(Channel::Displacement(0)).unwrap();
    let peak = |from_s: f64, to_s: f64| {
        rild_dsp::peak(&x[(from_s / 0.0005) as usize..(to_s / 0.0005) as usize]).unwrap()
    };
    let (early, late) = (peak(0.1, 1.1), peak(8.0, 9.0));
    assert!(early > 1e-3, "the pulse moves the mass: {early} m");
    assert!(late < early / 20.0, "free vibration decays: {late} m late vs {early} m early");
    // The specimen's 4e5 N/m is in the loop: the free vibration rings at
    // √((k + 4e5)/m)/2π = 3.56 Hz, not the bare structure's 1.59 Hz (zero crossings over
    // 1–8 s; 5 %: one crossing in the count is 2 %, plus the compensator's residual phase).
    let ring = &x[(1.0 / 0.0005) as usize..(8.0 / 0.0005) as usize];
    let crossings = ring.windows(2).filter(|w| w[0].signum() != w[1].signum()).count();
    let frequency_hz = crossings as f64 / 2.0 / 7.0;
    let expected_hz = ((1.0e5 + 4.0e5) / 1000.0_f64).sqrt() / std::f64::consts::TAU;
    assert!((frequency_hz - expected_hz).abs() < 0.05 * expected_hz, "{frequency_hz} Hz vs {expected_hz} Hz");
    // The actuator follows the target: what the compensator is for.
    let target = r.column(Channel::TargetDisplacement).unwrap();
    let imposed = r.column(Channel::InterfaceDisplacement).unwrap();
    let error = target.iter().zip(&imposed).fold(0.0_f64, |m, (t, i)| m.max((t - i).abs()));
    assert!(error < 0.1 * early, "tracking error {error} m vs peak {early} m");
}
