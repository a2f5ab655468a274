use rild_dsp::Process;
use std::f64::consts::PI;

use super::*;
use crate::{ForceInput, IntegratorConfig, Scheme, StepInput, Structure};

fn sdof(m: f64, w: f64, zeta: f64) -> Structure {
    Structure::sdof(m, w, zeta).unwrap()
}

/// Runs the exact ZOH integrator over `ag` with a device force `device(v_drift)` held over
/// each step (one sample behind, as in a loop), feeding the accumulator; returns the terms
/// after every sample.
fn run(s: &Structure, dt: f64, ag: &[f64], device: impl Fn(f64) -> f64) -> Vec<EnergyTerms> {
    let cfg = IntegratorConfig {
        scheme: Scheme::Zoh,
        dt_s: dt,
        forces: vec![ForceInput::Link(0)],
        elements: vec![],
    };
    let mut integ = cfg.build(s).unwrap();
    let mut acc = EnergyAccumulator::new(s, &[0], WorkRule::Held, dt);
    let mut out = Vec::with_capacity(ag.len());
    for &a in ag {
        let f = device(integ.velocity_m_per_s()[0]);
        integ.process(StepInput { ground_acceleration_m_per_s2: a, forces_n: &[f] });
        acc.push(a, integ.displacement_m(), integ.velocity_m_per_s(), &[f]);
        out.push(acc.terms());
    }
    out
}

/// Undamped, no device, a half-sine pulse then free vibration: with the held input the
/// integrator is exact and the input work `Σ a·ιᵀMΔx` is exact, so the input energy equals the
/// stored energy to rounding (1e-12 relative over 20 000 steps), and stays constant after the
/// pulse.
#[test]
fn undamped_sdof_under_a_pulse_conserves_energy() {
    let (m, w, dt) = (1000.0, 2.0 * PI, 0.001);
    let s = sdof(m, w, 0.0);
    let ag: Vec<f64> =
        (0..20_000).map(|i| if i < 400 { 3.0 * (PI * f64::from(i) / 400.0).sin() } else { 0.0 }).collect();
    let terms = run(&s, dt, &ag, |_| 0.0);
    let end = terms.last().unwrap();
    assert!(end.input_j > 1.0, "{end:?}");
    assert_eq!(end.inherent_damping_j, 0.0);
    assert!(end.balance_error().abs() < 1e-12, "{end:?}: {}", end.balance_error());
    let after = &terms[400];
    assert!((after.input_j - end.input_j).abs() < 1e-12 * end.input_j, "no input after the pulse");
    assert!((after.stored_end_j - end.stored_end_j).abs() < 1e-10 * end.input_j, "{after:?} {end:?}");
}

/// Viscous SDOF (ζ = 5 %, 1 Hz) under `A sin Ωt`, Ω = 0.8ω: in the steady state it dissipates
/// `π c Ω X²` per cycle, `X = A / √((ω² − Ω²)² + (2ζωΩ)²)`. Measured over the ten cycles
/// ending at 60 s (the transient is down to e^{−ζω·50 s} ≈ 1e-7): the staircase input changes
/// the amplitude by `(ΩΔt)²/24` (3e-7 here) and the trapezoidal damping sum errs by at most
/// `(1 + ζ²)(ωΔt)²/3` (1.3e-5), so 1e-4 relative holds with room.
#[test]
fn viscous_sdof_dissipation_matches_its_closed_form() {
    let (m, w, zeta, dt, amp) = (1000.0, 2.0 * PI, 0.05, 0.001, 2.0);
    let big = 0.8 * w;
    let s = sdof(m, w, zeta);
    let n = 60_000;
    let ag: Vec<f64> = (0..n).map(|i| amp * (big * f64::from(i) * dt).sin()).collect();
    let terms = run(&s, dt, &ag, |_| 0.0);
    let period_steps = (2.0 * PI / big / dt).round() as usize;
    assert!(((2.0 * PI / big / dt) - period_steps as f64).abs() < 1e-9, "a whole number of steps per cycle");
    let (a, b) = (&terms[n as usize - 1 - 10 * period_steps], &terms[n as usize - 1]);
    let dissipated = b.inherent_damping_j - a.inherent_damping_j;
    let x = amp / ((w * w - big * big).powi(2) + (2.0 * zeta * w * big).powi(2)).sqrt();
    let c = 2.0 * zeta * m * w;
    let exact = 10.0 * PI * c * big * x * x;
    assert!((dissipated - exact).abs() < 1e-4 * exact, "{dissipated} vs {exact}");
    // The whole run balances within the held bound.
    let bound = s.held_balance_factor(dt).unwrap() * b.inherent_damping_j / b.input_j;
    assert!(b.balance_error().abs() < bound, "{} vs bound {bound}", b.balance_error());
}

/// A device force held over each step (viscous on the last velocity): its work is exact, so
/// the balance of an otherwise undamped SDOF closes to rounding, and the device's work is the
/// whole dissipation.
#[test]
fn a_held_device_force_closes_the_balance() {
    let (m, w, dt) = (1000.0, 2.0 * PI, 0.0005);
    let s = sdof(m, w, 0.0);
    let ag: Vec<f64> =
        (0..40_000).map(|i| (3.0 * f64::from(i) * dt).sin() * (-f64::from(i) * dt / 5.0).exp()).collect();
    let c_device = 2.0 * 0.1 * m * w;
    let end = run(&s, dt, &ag, |v| c_device * v).pop().unwrap();
    assert!(end.devices_j[0] > 0.5 * end.input_j, "{end:?}");
    assert!(end.balance_error().abs() < 1e-11, "{end:?}: {}", end.balance_error());
}

/// The trapezoidal rule on a sampled free vibration: energy decays as the damping sum says, to
/// the rule's `O((ωΔt)²)`.
#[test]
fn trapezoid_rule_on_a_sampled_free_decay() {
    let (m, w, zeta, dt) = (2.0, 2.0 * PI, 0.02, 0.001);
    let s = sdof(m, w, zeta);
    let wd = w * (1.0 - zeta * zeta).sqrt();
    let mut acc = EnergyAccumulator::new(&s, &[], WorkRule::Trapezoid, dt);
    for i in 0..10_000 {
        let t = f64::from(i) * dt;
        let e = (-zeta * w * t).exp();
        let x = e * ((wd * t).cos() + zeta * w / wd * (wd * t).sin());
        let v = -e * (w * w / wd) * (wd * t).sin();
        acc.push(0.0, &[x], &[v], &[]);
    }
    let t = acc.terms();
    assert!((t.stored_start_j - 0.5 * m * w * w).abs() < 1e-12);
    let bound = (1.0 + zeta * zeta) * (w * dt).powi(2) / 3.0 * t.inherent_damping_j;
    let residual = t.stored_start_j - t.stored_end_j - t.inherent_damping_j;
    assert!(residual.abs() < bound, "{residual} vs {bound}");
}

#[test]
fn story_shears_are_the_inertia_forces_above_each_story() {
    let s = Structure::load("base-isolated-5story").unwrap();
    let a = [1.0, 2.0, 0.0, -1.0, 0.5, 3.0];
    let mut v = [0.0; 6];
    s.story_shears(&a, &mut v);
    let masses: Vec<f64> = (0..6).map(|i| s.mass()[(i, i)]).collect();
    for (l, shear) in v.iter().enumerate() {
        let expected: f64 = (l..6).map(|j| masses[j] * a[j]).sum();
        assert!((shear - expected).abs() < 1e-9 * expected.abs().max(1.0), "story {l}");
    }
    assert!((s.weight_n() - crate::G0_M_PER_S2 * masses.iter().sum::<f64>()).abs() < 1e-6);
}
