//! The lag-aware model-based tracking law against the 200 kN damper model of rild-devices (an
//! independent implementation of the same physics: the coil and field pair integrated by the
//! exact ZOH of the 2-state system, where the law itself only runs a first-order lag on the
//! measured coil current), and its properties: bounded, dissipative, no chatter.

use proptest::prelude::*;
use rild_control::{
    CommandUnit, LagAwareTracking, LagAwareTrackingConfig, MrDamperModel, OverdrivenClippedConfig,
    TrackingInput, TrackingLaw,
};
use rild_devices::{DeviceInput, LargeMrDamper, LargeMrDamperConfig};
use rild_dsp::Process;

const DT: f64 = 0.0005;

fn law() -> LagAwareTracking<f64> {
    LagAwareTrackingConfig::for_model(MrDamperModel::default(), 0.0).build(DT).unwrap()
}

fn damper() -> LargeMrDamper {
    LargeMrDamperConfig::default().build(DT).unwrap()
}

/// One closed-loop sample: the law reads the last measured force and coil current, the damper
/// takes its voltage. Returns (voltage, new force).
fn step(
    law: &mut dyn TrackingLaw<f64>,
    d: &mut LargeMrDamper,
    force: f64,
    desired: f64,
    velocity: f64,
) -> (f64, f64) {
    let volts = law.process(TrackingInput {
        desired_force_n: desired,
        measured_force_n: force,
        velocity_m_per_s: velocity,
        coil_current_a: d.current_a(),
    });
    let f = d.process(DeviceInput { displacement_m: 0.0, velocity_m_per_s: velocity, command: volts });
    (volts, f)
}

#[test]
fn default_model_is_the_default_damper() {
    let (m, d) = (MrDamperModel::default(), LargeMrDamperConfig::default());
    assert_eq!(m.coil_resistance_ohm, d.coil_resistance_ohm);
    assert_eq!(m.coil_inductance_h, d.coil_inductance_h);
    assert_eq!(m.max_voltage_v, d.driver_max_voltage_v);
    assert_eq!(m.max_current_a, d.max_current_a);
    assert_eq!(m.field_time_constant_s, d.field_time_constant_s);
    assert_eq!(m.saturation_current_a, d.saturation_current_a);
    assert_eq!(m.yield_force_off_n, d.yield_force_off_n);
    assert_eq!(m.yield_force_on_n, d.yield_force_on_n);
    assert_eq!(m.viscous_damping_off_n_s_per_m, d.viscous_damping_off_n_s_per_m);
    assert_eq!(m.viscous_damping_on_n_s_per_m, d.viscous_damping_on_n_s_per_m);
    assert_eq!(m.yield_velocity_m_per_s, d.yield_velocity_m_per_s);
    assert_eq!(law().command_unit(), CommandUnit::Volts);
}

/// At constant velocity and desired force the inversion is exact but for the law's `tanh`
/// approximant (within 1e-4 of `tanh`, so within α_on·1e-4 = 18 N of the force): the steady
/// force equals the desired one to 20 N (the law's field estimate converges to the damper's
/// field current once the coil current is constant), for forces across the band.
#[test]
fn steady_force_equals_a_feasible_desired_force() {
    for (v, fd) in [(0.1, 150e3), (0.1, 30e3), (0.4, 120e3), (-0.25, -90e3), (0.01, 40e3)] {
        let (mut law, mut d) = (law(), damper());
        let mut f = 0.0;
        for _ in 0..2000 {
            f = step(&mut law, &mut d, f, fd, v).1;
        }
        assert!((f - fd).abs() < 20.0, "v = {v}: force {f} for desired {fd}");
    }
}

/// Outside the band the force is the nearest end: above it the rated-current force, below it
/// (or with the wrong sign) the zero-current force.
#[test]
fn infeasible_desired_forces_give_the_band_ends() {
    let d0 = damper();
    for (v, fd, current) in [(0.1, 400e3, 2.5), (0.1, 5e3, 0.0), (0.1, -100e3, 0.0)] {
        let (mut law, mut d) = (law(), damper());
        let mut f = 0.0;
        for _ in 0..2000 {
            f = step(&mut law, &mut d, f, fd, v).1;
        }
        let end = d0.steady_force_n(v, current);
        assert!((f - end).abs() < 1e-6 * end, "desired {fd}: force {f}, band end {end}");
    }
}

/// Tracking a smooth desired force (0.5 Hz, in phase with a 0.3 m/s velocity, 30–170 kN,
/// inside the band except near the velocity's zeros): the lag-aware law's error is a fraction
/// of the over-driven law's and of the same law without its predictions.
#[test]
fn prediction_and_model_beat_the_relay() {
    let run = |law: &mut dyn TrackingLaw<f64>| {
        let mut d = damper();
        let (mut f, mut e2, mut r2) = (0.0, 0.0, 0.0);
        for n in 0..8000 {
            let t = f64::from(n) * DT;
            let phase = std::f64::consts::TAU * 0.5 * t;
            let v = 0.3 * phase.sin();
            let fd = (100e3 + 70e3 * (3.0 * phase).cos()) * phase.sin().signum();
            f = step(law, &mut d, f, fd, v).1;
            if n >= 2000 && v.abs() > 0.05 {
                e2 += (f - fd).powi(2);
                r2 += fd * fd;
            }
        }
        (e2 / r2).sqrt()
    };
    let mut over = OverdrivenClippedConfig {
        coil_resistance_ohm: 4.0,
        coil_inductance_h: 0.16,
        max_voltage_v: 40.0,
        max_current_a: 2.5,
        deadband_n: 2000.0,
    }
    .build(DT)
    .unwrap();
    let no_prediction = LagAwareTrackingConfig {
        force_horizon_s: 0.0,
        velocity_horizon_s: 0.0,
        field_response_time_s: MrDamperModel::default().field_time_constant_s,
        ..LagAwareTrackingConfig::for_model(MrDamperModel::default(), 0.0)
    };
    let e_lag = run(&mut law());
    let e_plain = run(&mut no_prediction.build(DT).unwrap());
    let e_over = run(&mut over);
    assert!(e_lag < 0.03, "lag-aware NRMSE {e_lag}");
    assert!(e_lag < 0.5 * e_plain, "lag-aware {e_lag} vs without prediction {e_plain}");
    assert!(e_lag < 0.5 * e_over, "lag-aware {e_lag} vs over-driven {e_over}");
}

#[test]
fn f32_follows_f64() {
    let c = LagAwareTrackingConfig::for_model(MrDamperModel::default(), 0.03);
    let (mut a, mut b) = (c.build::<f64>(DT).unwrap(), c.build::<f32>(DT).unwrap());
    for n in 0..4000 {
        let t = f64::from(n) * DT;
        let x = TrackingInput {
            desired_force_n: 120e3 * (2.0 * t).sin(),
            measured_force_n: 100e3 * (2.0 * t - 0.1).sin(),
            velocity_m_per_s: 0.3 * (2.0 * t).sin(),
            coil_current_a: 1.2 + (5.0 * t).sin(),
        };
        let y64 = a.process(x);
        #[allow(clippy::cast_possible_truncation, reason = "the f32 law is fed the same samples")]
        let y32 = b.process(TrackingInput {
            desired_force_n: x.desired_force_n as f32,
            measured_force_n: x.measured_force_n as f32,
            velocity_m_per_s: x.velocity_m_per_s as f32,
            coil_current_a: x.coil_current_a as f32,
        });
        // The dead-beat current gain (≈ 318 V/A) turns f32 rounding of the current target
        // (≈ 1e-7 A) into ≈ 1e-4 V; saturated samples agree exactly.
        assert!((f64::from(y32) - y64).abs() < 1e-2, "sample {n}: f32 {y32} vs f64 {y64}");
    }
}

#[test]
fn bad_settings_are_refused_by_name() {
    let ok = LagAwareTrackingConfig::for_model(MrDamperModel::default(), 0.0);
    let message = |c: LagAwareTrackingConfig| c.build::<f64>(DT).unwrap_err().to_string();
    let mut c = ok;
    c.model.max_voltage_v = 5.0;
    assert!(message(c).contains("max_voltage_v"), "{}", message(c));
    let mut c = ok;
    c.field_response_time_s = 0.05;
    assert!(message(c).contains("field_response_time_s"), "{}", message(c));
    let mut c = ok;
    c.field_response_time_s = 0.0;
    assert!(message(c).contains("field_response_time_s"), "{}", message(c));
    let mut c = ok;
    c.current_response_time_s = 1.0;
    assert!(message(c).contains("current_response_time_s"), "{}", message(c));
    let mut c = ok;
    c.force_horizon_s = f64::NAN;
    assert!(message(c).contains("force_horizon_s"), "{}", message(c));
    let mut c = ok;
    c.model.yield_force_on_n = 1e3;
    assert!(message(c).contains("yield_force_on_n"), "{}", message(c));
    let mut c = ok;
    c.force_correction_per_s = 30.0;
    assert!(message(c).contains("force_correction_per_s"), "{}", message(c));
    let mut c = ok;
    c.slope_filter_s = -1.0;
    assert!(message(c).contains("slope_filter_s"), "{}", message(c));
    assert!(ok.build::<f64>(0.0).is_err());
}

/// Non-finite input de-energises the coil and leaves the state usable.
#[test]
fn non_finite_input_back_drives_and_recovers() {
    let mut law = law();
    let v = law.process(TrackingInput { coil_current_a: 1.0, ..TrackingInput::forces(f64::NAN, 0.0) });
    assert_eq!(v, -40.0);
    let v = law.process(TrackingInput { velocity_m_per_s: 0.1, ..TrackingInput::forces(100e3, 0.0) });
    assert!(v.is_finite() && v > 0.0);
}

fn input() -> impl Strategy<Value = TrackingInput<f64>> {
    (-400e3..400e3_f64, -400e3..400e3_f64, -1.0..1.0_f64, -0.5..3.0_f64).prop_map(|(fd, fm, v, i)| {
        TrackingInput { desired_force_n: fd, measured_force_n: fm, velocity_m_per_s: v, coil_current_a: i }
    })
}

fn config() -> impl Strategy<Value = LagAwareTrackingConfig> {
    (0.0..0.05_f64, 0.0..0.08_f64, 0.001..0.03_f64, 0.001..0.015_f64, 0.0..0.04_f64, 0.0..50.0_f64).prop_map(
        |(fh, vh, slope, field, current, correction)| LagAwareTrackingConfig {
            model: MrDamperModel::default(),
            force_horizon_s: fh,
            velocity_horizon_s: vh,
            slope_filter_s: slope,
            field_response_time_s: field,
            current_response_time_s: current.min(field),
            // Anywhere up to the largest gain the build accepts.
            force_correction_per_s: correction.min(0.25 / (field + current + 2.0 * DT)),
        },
    )
}

proptest! {
    /// Any finite input sequence gives a finite voltage within the driver's ±v_max and a
    /// current target within [0, i_max].
    #[test]
    fn bounded(c in config(), inputs in prop::collection::vec(input(), 1..200)) {
        let mut law = c.build::<f64>(DT).unwrap();
        for x in inputs {
            let v = law.process(x);
            prop_assert!(v.is_finite() && v.abs() <= 40.0, "voltage {}", v);
            let i = law.current_target_a();
            prop_assert!((0.0..=2.5).contains(&i), "current target {}", i);
        }
    }

    /// Once a non-dissipative desired force (opposite to the velocity) has been held for
    /// 0.2 s, whatever came before, the law asks for no current and back-drives any current
    /// left in the coil (voltage ≤ 0 while the current is ≥ 0): it never tries to push.
    #[test]
    fn dissipative(c in config(), history in prop::collection::vec(input(), 0..100),
                   fd in 1e3..400e3_f64, v in 0.001..1.0_f64, sign in prop::bool::ANY, i in 0.0..3.0_f64) {
        let mut law = c.build::<f64>(DT).unwrap();
        for x in history {
            law.process(x);
        }
        let s = if sign { 1.0 } else { -1.0 };
        let held = TrackingInput { desired_force_n: -s * fd, measured_force_n: 0.0, velocity_m_per_s: s * v, coil_current_a: i };
        let mut volts = 0.0;
        for _ in 0..400 {
            volts = law.process(held);
        }
        prop_assert_eq!(law.current_target_a(), 0.0);
        prop_assert!(volts <= 0.0, "voltage {}", volts);
    }

    /// A constant desired force at constant velocity, with the damper in the loop: after
    /// 1.4 s the voltage is constant to 1 mV over the last 0.1 s (a relay would swing by
    /// ±v_max = 40 V; what is left is the slow convergence of a weak force correction).
    #[test]
    fn no_chatter_on_a_constant_desired_force(c in config(), fd in 0.0..300e3_f64, v in 0.02..0.8_f64) {
        let mut law = c.build::<f64>(DT).unwrap();
        let mut d = damper();
        let mut f = 0.0;
        let mut volts = Vec::new();
        for _ in 0..3000 {
            let (u, force) = step(&mut law, &mut d, f, fd, v);
            f = force;
            volts.push(u);
        }
        let tail = &volts[2800..];
        let spread = tail.iter().fold(f64::NEG_INFINITY, |m, x| m.max(*x)) - tail.iter().fold(f64::INFINITY, |m, x| m.min(*x));
        prop_assert!(spread < 1e-3, "voltage spread {} V over the last 0.1 s", spread);
    }
}
