//! Passive elements: closed forms, docs/theory.md §9 identities, convergence and step halving.

mod common;

use std::f64::consts::PI;

use common::{halving_difference, harmonic, input, peak, run_harmonic};
use rild_devices::{
    CoulombConfig, Device, DeviceInput, InerterConfig, MaxwellConfig, MaxwellDiscretisation,
    NegativeStiffnessConfig, TemplateNsdConfig, ViscousConfig, absorbed_work_j, drive,
};
use rild_dsp::{AllPass, Process};

#[test]
fn every_device_runs_through_the_generic_driver_with_the_resisting_sign() {
    let dt = 1e-3;
    let mut devices: Vec<(&str, Box<dyn Device>)> = vec![
        ("viscous", Box::new(ViscousConfig { damping_n_s_per_m: 100.0 }.build(dt).unwrap())),
        (
            "coulomb",
            Box::new(
                CoulombConfig { friction_force_n: 10.0, regularisation_velocity_m_per_s: 1e-3 }
                    .build(dt)
                    .unwrap(),
            ),
        ),
        ("maxwell", Box::new(MaxwellConfig::cfb_equivalent(4910.0, PI / 2.0).build(dt).unwrap())),
        (
            "template_nsd",
            Box::new(
                TemplateNsdConfig { friction_coefficient: 0.05, ..Default::default() }.build(dt).unwrap(),
            ),
        ),
        ("small_mr", Box::new(rild_devices::SmallMrDamperConfig::default().build(dt).unwrap())),
        ("large_mr", Box::new(rild_devices::LargeMrDamperConfig::default().build(dt).unwrap())),
        ("bouc_wen", Box::new(rild_devices::BoucWenMrDamperConfig::default().build(dt).unwrap())),
    ];
    let (x, v) = harmonic(0.05, 0.5, dt, 4000);
    let u = vec![1.0; x.len()];
    for (name, d) in &mut devices {
        let mut f = vec![0.0; x.len()];
        drive(d.as_mut(), &x, &v, &u, &mut f);
        let w = absorbed_work_j(&f, &v, dt);
        assert!(w > 0.0, "{name}: absorbed work {w} J over two cycles must be positive");
        assert!(d.status().is_ok(), "{name}: {:?}", d.status());
    }
}

#[test]
fn non_finite_input_is_flagged_and_skipped() {
    let mut d = ViscousConfig { damping_n_s_per_m: 100.0 }.build(1e-3).unwrap();
    assert_eq!(d.process(input(0.0, 0.5, 0.0)), 50.0);
    assert_eq!(d.process(input(f64::NAN, 1.0, 0.0)), 50.0);
    assert!(d.status().non_finite_input);
    assert_eq!(d.status().first_violation(), Some("non-finite input"));
    d.clear_status();
    assert!(d.status().is_ok());
}

#[test]
fn configuration_errors_name_parameter_and_value() {
    let e = ViscousConfig { damping_n_s_per_m: -2.5 }.build(1e-3).unwrap_err().to_string();
    assert!(e.contains("viscous") && e.contains("damping_n_s_per_m") && e.contains("-2.5"), "{e}");
    let e = MaxwellConfig {
        stiffness_n_per_m: 1.0,
        damping_n_s_per_m: f64::NAN,
        discretisation: MaxwellDiscretisation::default(),
    }
    .build(1e-3)
    .unwrap_err()
    .to_string();
    assert!(e.contains("damping_n_s_per_m") && e.contains("NaN"), "{e}");
    let e = TemplateNsdConfig { template_height_m: 0.4, ..Default::default() }
        .build(1e-3)
        .unwrap_err()
        .to_string();
    assert!(e.contains("template_height_m") && e.contains("0.4"), "{e}");
    assert!(
        CoulombConfig { friction_force_n: 1.0, regularisation_velocity_m_per_s: 0.0 }.build(1e-3).is_err()
    );
    assert!(InerterConfig { inertance_kg: 1.0 }.build(0.0).is_err());
}

#[test]
fn configs_load_from_ron_and_reject_unknown_fields() {
    let c: TemplateNsdConfig = ron::from_str("(friction_coefficient: 0.1)").unwrap();
    assert_eq!(c.spring_stiffness_n_per_m, 8000.0);
    assert_eq!(c.friction_coefficient, 0.1);
    let m: MaxwellConfig = ron::from_str(
        "(stiffness_n_per_m: 9820.0, damping_n_s_per_m: 6252.0, discretisation: PrewarpedBilinear)",
    )
    .unwrap();
    assert_eq!(m.discretisation, MaxwellDiscretisation::PrewarpedBilinear);
    assert!(ron::from_str::<ViscousConfig>("(damping: 1.0)").is_err());
}

/// Energy per cycle of regularised Coulomb friction converges to the sign law's `4 μN u₀` as
/// `v_ε → 0`; the deficit is a boundary layer at the velocity reversals and scales as `v_ε²`.
#[test]
fn coulomb_energy_converges_as_regularisation_vanishes() {
    let (mu_n, u0, f_hz, dt): (f64, f64, f64, f64) = (981.0, 0.25, 0.25, 1e-4);
    let n = (1.0 / f_hz / dt).round() as usize;
    let (x, v) = harmonic(u0, f_hz, dt, n + 1);
    let exact = 4.0 * mu_n * u0;
    let errors: Vec<f64> = [1e-1, 1e-2, 1e-3]
        .iter()
        .map(|&ve| {
            let mut d = CoulombConfig { friction_force_n: mu_n, regularisation_velocity_m_per_s: ve }
                .build(dt)
                .unwrap();
            let mut f = vec![0.0; x.len()];
            drive(&mut d, &x, &v, &vec![0.0; x.len()], &mut f);
            (absorbed_work_j(&f, &v, dt) - exact).abs() / exact
        })
        .collect();
    println!("Coulomb relative energy error for v_eps = 0.1, 0.01, 0.001 m/s: {errors:?}");
    assert!(errors[0] > errors[1] && errors[1] > errors[2], "{errors:?}");
    // Quadratic convergence: a tenfold smaller v_ε cuts the error by ~100 (≥ 50 allows the
    // higher-order terms at v_ε = 0.1 m/s, a quarter of the peak velocity).
    assert!(errors[0] / errors[1] > 50.0, "{errors:?}");
    // At 1 mm/s the error is far below 0.1 % (quadrature error of the trapezoid at Δt = 0.1 ms included).
    assert!(errors[2] < 1e-4, "{errors:?}");
}

/// Exact update for piecewise-linear input: ramp at `s` for `T₁`, then hold. Closed form:
/// `F = c s (1 − e^{−t/τ})` during the ramp, `F(T₁) e^{−(t−T₁)/τ}` after. Agreement to rounding.
#[test]
fn maxwell_exact_update_matches_closed_form_ramp_and_hold() {
    let (k, c, dt) = (2.0e4, 1.0e3, 1e-3);
    let tau = c / k;
    let mut m = MaxwellConfig {
        stiffness_n_per_m: k,
        damping_n_s_per_m: c,
        discretisation: MaxwellDiscretisation::default(),
    }
    .build(dt)
    .unwrap();
    let (s, n1) = (0.3, 150);
    let t1 = f64::from(n1) * dt;
    let f_t1 = c * s * (1.0 - (-t1 / tau).exp());
    let mut worst = 0.0_f64;
    for n in 1..=400 {
        let t = f64::from(n) * dt;
        let x = s * t.min(t1);
        let f = m.process(DeviceInput::motion(x, 0.0));
        let exact = if n <= n1 { c * s * (1.0 - (-t / tau).exp()) } else { f_t1 * (-(t - t1) / tau).exp() };
        worst = worst.max((f - exact).abs() / (c * s));
    }
    assert!(worst < 1e-13, "relative error {worst}");
    let f_end = f_t1 * (-(0.4 - t1) / tau).exp();
    assert!((m.stored_energy_j() - 0.5 * f_end * f_end / k).abs() <= 1e-12 * m.stored_energy_j());
}

/// On a smooth input the exact-for-linear update is second-order accurate: the error against
/// the closed-form sinusoidal response falls by 4 when Δt halves.
#[test]
fn maxwell_on_sinusoid_converges_at_second_order() {
    let (k, c, amp, w) = (2.0e4, 1.0e3, 0.1, 2.0 * PI * 2.0);
    let a = k / c;
    let exact =
        |t: f64| k * amp * w * (a * (w * t).cos() + w * (w * t).sin() - a * (-a * t).exp()) / (a * a + w * w);
    let err = |dt: f64| {
        let mut m = MaxwellConfig {
            stiffness_n_per_m: k,
            damping_n_s_per_m: c,
            discretisation: MaxwellDiscretisation::default(),
        }
        .build(dt)
        .unwrap();
        let n = (1.0 / dt).round() as usize;
        (1..=n)
            .map(|i| {
                let t = i as f64 * dt;
                (m.process(DeviceInput::motion(amp * (w * t).sin(), 0.0)) - exact(t)).abs()
            })
            .fold(0.0, f64::max)
    };
    let (e1, e2) = (err(2e-3), err(1e-3));
    println!("Maxwell sinusoid max error: {e1:.3e} N at 2 ms, {e2:.3e} N at 1 ms");
    assert!((e1 / e2 - 4.0).abs() < 0.3, "order ratio {}", e1 / e2);
    // Step halving: at 1 ms the error is below 0.1 % of the force amplitude k·amp·w/sqrt(a²+w²).
    assert!(e2 < 1e-3 * k * amp * w / (a * a + w * w).sqrt());
}

/// Runs Maxwell(2ηk, 2ηk/ω_f) ∥ k_N = −ηk and ηk·AllPass(ω_f) over the same displacement
/// history; returns the largest difference relative to ηk·max|x|.
fn maxwell_vs_allpass(discretisation: MaxwellDiscretisation, dt: f64) -> f64 {
    let (eta_k, w_f) = (4910.0, 2.0 * PI * 0.25);
    let mut maxwell =
        MaxwellConfig { discretisation, ..MaxwellConfig::cfb_equivalent(eta_k, w_f) }.build(dt).unwrap();
    let mut nsd = NegativeStiffnessConfig { stiffness_n_per_m: -eta_k }.build(dt).unwrap();
    let mut ap = AllPass::<f64>::new(w_f, dt).unwrap();
    // A broadband history: two harmonics plus a drifting term (nothing special about the tuning frequency).
    let n = (40.0 / dt) as usize;
    let mut worst = 0.0_f64;
    let mut x_peak = 0.0_f64;
    for i in 1..=n {
        let t = i as f64 * dt;
        let x = 0.2 * (0.9 * t).sin() + 0.05 * (7.3 * t + 0.4).cos() + 0.01 * t;
        let m = DeviceInput::motion(x, 0.0);
        let f_passive = maxwell.process(m) + nsd.process(m);
        let f_cfb = eta_k * ap.process(x);
        worst = worst.max((f_passive - f_cfb).abs());
        x_peak = x_peak.max(x.abs());
    }
    worst / (eta_k * x_peak)
}

/// docs/theory.md §9: Maxwell + negative stiffness equals the CFB force `ηk·AllPass(x)`.
///
/// With the pre-warped bilinear Maxwell the two are the same difference equation
/// (pole `α`, gain `1 + α`; see `MaxwellDiscretisation`), so they agree to rounding
/// (1e-12 relative allows error accumulation through the pole α ≈ 0.9992 over 2e5 samples).
/// With the exact-for-piecewise-linear update the pole is `e^{−ω_fΔt}` instead of
/// `(1 − t)/(1 + t)` and the gain `2(1 − e^{−ω_fΔt})/(ω_fΔt)` instead of `1 + α`: they differ
/// at `O((ω_fΔt)²)`, which the test bounds by `(ω_fΔt)²` and checks to shrink fourfold when Δt halves.
#[test]
fn maxwell_plus_negative_stiffness_equals_cfb_allpass() {
    let dt = 1.0 / 2000.0;
    let bilinear = maxwell_vs_allpass(MaxwellDiscretisation::PrewarpedBilinear, dt);
    assert!(bilinear < 1e-12, "bilinear Maxwell vs all-pass: {bilinear:e}");
    let exact = maxwell_vs_allpass(MaxwellDiscretisation::ExactPiecewiseLinear, dt);
    let exact_half = maxwell_vs_allpass(MaxwellDiscretisation::ExactPiecewiseLinear, dt / 2.0);
    let wdt = 2.0 * PI * 0.25 * dt;
    println!(
        "Maxwell+NSD vs all-pass: bilinear {bilinear:.2e}, exact-PWL {exact:.2e} (dt), {exact_half:.2e} (dt/2); (w dt)^2 = {:.2e}",
        wdt * wdt
    );
    assert!(exact < wdt * wdt, "exact-PWL vs all-pass {exact:e} > (ω_fΔt)² = {:e}", wdt * wdt);
    assert!((exact / exact_half - 4.0).abs() < 0.5, "ratio {}", exact / exact_half);
}

/// docs/theory.md §9 template: slope `k_s ΔL f''(0) = −k_s ΔL h (π/L)²` ≈ −4.92 kN/m near the origin.
#[test]
fn template_nsd_slope_and_departure_from_linear() {
    let cfg = TemplateNsdConfig::default();
    let mut nsd = cfg.build(1e-3).unwrap();
    let closed =
        -cfg.spring_stiffness_n_per_m * cfg.precompression_m * cfg.template_height_m * (PI / 1.7).powi(2);
    assert!((closed + 4920.0).abs() < 5.0, "{closed}"); // "≈ −4.92 kN/m" to the digits quoted
    // Central difference of the device's own force output at ±0.1 mm: error O(x²·K''), ~1e-5 relative.
    let h = 1e-4;
    let slope =
        (nsd.process(DeviceInput::motion(h, 0.0)) - nsd.process(DeviceInput::motion(-h, 0.0))) / (2.0 * h);
    assert!((slope - closed).abs() < 1e-4 * closed.abs(), "slope {slope} vs {closed}");
    assert!((nsd.tangent_stiffness_n_per_m(0.0) - closed).abs() < 1e-9 * closed.abs());
    // Where the tangent and the secant stiffness depart from k_N by 10% (bisection; both grow monotonically).
    let k0 = closed;
    let bisect = |g: &dyn Fn(f64) -> f64| {
        let (mut lo, mut hi) = (1e-6, 1.0);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if g(mid) < 0.1 { lo = mid } else { hi = mid }
        }
        0.5 * (lo + hi)
    };
    let tangent = bisect(&|x| (nsd.tangent_stiffness_n_per_m(x) / k0 - 1.0).abs());
    let secant = bisect(&|x| (nsd.elastic_force_n(x) / (k0 * x) - 1.0).abs());
    println!(
        "template NSD: slope {slope:.2} N/m; tangent stiffness departs 10% at |x| = {tangent:.4} m, secant at {secant:.4} m"
    );
    // The bisection result is a 10% point, and the whole range below it is within 10%.
    assert!(((nsd.tangent_stiffness_n_per_m(tangent) / k0 - 1.0).abs() - 0.1).abs() < 1e-9);
    for i in 1..100 {
        let x = tangent * f64::from(i) / 100.0;
        assert!((nsd.tangent_stiffness_n_per_m(x) / k0 - 1.0).abs() < 0.1);
    }
    assert!(secant > tangent, "the secant departs later than the tangent");
}

/// Without friction the NSD is conservative: the work done on it from 0 to x is U(x) − U(0)
/// (stored), and a closed cycle returns it (net work ≈ 0 to the trapezoid's O(Δt²)).
#[test]
fn template_nsd_stores_and_returns_energy_without_friction() {
    let dt = 1e-3;
    let mut nsd = TemplateNsdConfig::default().build(dt).unwrap();
    // One full cycle at 0.2 Hz, t = 0 … 5 s inclusive, so the path is closed.
    let w = 2.0 * PI * 0.2;
    let (x, v): (Vec<f64>, Vec<f64>) =
        (0..=5000).map(|n| f64::from(n) * dt).map(|t| (0.8 * (w * t).sin(), 0.8 * w * (w * t).cos())).unzip();
    let mut f = vec![0.0; x.len()];
    drive(&mut nsd, &x, &v, &vec![0.0; x.len()], &mut f);
    let quarter = 1250;
    let stored = absorbed_work_j(&f[..=quarter], &v[..=quarter], dt);
    let expected = nsd.potential_energy_j(x[quarter]) - nsd.potential_energy_j(x[0]);
    assert!((stored - expected).abs() < 1e-4 * expected.abs(), "stored {stored} vs U difference {expected}");
    assert!(expected < 0.0, "a negative-stiffness element releases energy as it moves away from the origin");
    let net = absorbed_work_j(&f, &v, dt);
    assert!(net.abs() < 1e-6 * expected.abs(), "closed-cycle work {net} J");
    // With friction the same cycle dissipates.
    let mut rough = TemplateNsdConfig { friction_coefficient: 0.05, ..Default::default() }.build(dt).unwrap();
    drive(&mut rough, &x, &v, &vec![0.0; x.len()], &mut f);
    assert!(absorbed_work_j(&f, &v, dt) > 0.0);
    rough.process(DeviceInput::motion(2.0, 0.0));
    assert!(rough.status().stroke_exceeded);
}

/// Step halving on smooth harmonic input. Tolerances: algebraic elements are exact (rounding);
/// the inerter's backward difference is first order: its force error is ≈ b ω³ X Δt/2, halving
/// changes the force by ≈ b ω³ X Δt/4, i.e. ωΔt/4 of the amplitude (here 3.9e-3).
type Make = Box<dyn Fn(f64) -> Box<dyn Device>>;

#[test]
fn step_halving_passive_elements() {
    let (amp, f_hz, dt, n) = (0.1, 1.0, 1e-3, 2000);
    let cases: [(&str, Make, f64); 4] = [
        (
            "viscous",
            Box::new(|dt| Box::new(ViscousConfig { damping_n_s_per_m: 3134.0 }.build(dt).unwrap())),
            1e-12,
        ),
        (
            "coulomb",
            Box::new(|dt| {
                Box::new(
                    CoulombConfig { friction_force_n: 981.0, regularisation_velocity_m_per_s: 1e-3 }
                        .build(dt)
                        .unwrap(),
                )
            }),
            1e-12,
        ),
        ("nsd", Box::new(|dt| Box::new(TemplateNsdConfig::default().build(dt).unwrap())), 1e-12),
        (
            "inerter",
            Box::new(|dt| Box::new(InerterConfig { inertance_kg: 100.0 }.build(dt).unwrap())),
            0.6 * 2.0 * PI * dt,
        ),
    ];
    for (name, make, rel_tol) in cases {
        let coarse = run_harmonic(make(dt).as_mut(), amp, f_hz, dt, n, |_| 0.0);
        let fine = run_harmonic(make(dt / 2.0).as_mut(), amp, f_hz, dt / 2.0, 2 * n, |_| 0.0);
        // Skip the inerter's first sample (start from rest is a velocity jump).
        let d = halving_difference(&fine[2..], &coarse[1..]);
        let scale = peak(&coarse[1..]);
        println!("step halving {name}: {:.2e} relative", d / scale);
        assert!(d <= rel_tol * scale, "{name}: halving changed the force by {d} (scale {scale})");
    }
}

#[test]
fn inerter_force_is_mass_times_acceleration() {
    let (b, f_hz, dt) = (250.0, 2.0, 1e-4);
    let w = 2.0 * PI * f_hz;
    let mut d = InerterConfig { inertance_kg: b }.build(dt).unwrap();
    let f = run_harmonic(&mut d, 0.01, f_hz, dt, 10_000, |_| 0.0);
    // Backward difference at t_n equals the exact force at mid-sample to O(Δt²).
    let worst = (1..f.len())
        .map(|n| {
            let t_mid = (n as f64 + 0.5) * dt;
            (f[n] + b * 0.01 * w * w * (w * t_mid).sin()).abs()
        })
        .fold(0.0, f64::max);
    assert!(worst < 1e-5 * b * 0.01 * w * w, "{worst}");
}

/// With friction the roller's statics, solved in angles (vertical balance for `N`, then the
/// horizontal force), give the device's force; for small `μ` it is the elastic force plus
/// `μ k_s c (1 + f'²)` (first order, so the difference is O(μ²): checked at 1e-3 of the term).
#[test]
fn template_nsd_friction_follows_the_roller_statics() {
    let cfg = TemplateNsdConfig { friction_coefficient: 0.3, ..Default::default() };
    let (ks, h, l, dl) = (
        cfg.spring_stiffness_n_per_m,
        cfg.template_height_m,
        cfg.template_half_period_m,
        cfg.precompression_m,
    );
    let mut nsd = cfg.build(1e-3).unwrap();
    for &(x, v) in &[(0.3, 0.2), (0.3, -0.2), (-0.9, 0.05), (1.2, -1.0), (0.0, 0.5)] {
        let c = dl - h + h * (PI * x / l).cos();
        let alpha = (-h * PI / l * (PI * x / l).sin()).atan();
        let s = (v / cfg.regularisation_velocity_m_per_s).tanh();
        let mu = cfg.friction_coefficient;
        let normal = ks * c / (alpha.cos() - mu * s * alpha.sin());
        let expected = normal * (alpha.sin() + mu * s * alpha.cos());
        let f = nsd.process(DeviceInput::motion(x, v));
        assert!((f - expected).abs() < 1e-9 * expected.abs().max(1.0), "x {x} v {v}: {f} vs {expected}");
    }
    let small = 1e-3;
    let mut nsd =
        TemplateNsdConfig { friction_coefficient: small, ..Default::default() }.build(1e-3).unwrap();
    let (x, v) = (0.8, 0.3);
    let fp = -h * PI / l * (PI * x / l).sin();
    let c = dl - h + h * (PI * x / l).cos();
    let first_order = small * ks * c * (1.0 + fp * fp);
    let term = nsd.process(DeviceInput::motion(x, v)) - nsd.elastic_force_n(x);
    assert!((term - first_order).abs() < 1e-3 * first_order, "{term} vs {first_order}");
}

#[test]
fn template_nsd_refuses_a_self_locking_friction() {
    // μ h π / L = 1.9 · 0.3 π / 1.7 ≈ 1.05.
    let err = TemplateNsdConfig { friction_coefficient: 1.9, ..Default::default() }.build(1e-3).unwrap_err();
    assert!(err.to_string().contains("friction_coefficient"), "{err}");
    assert!(TemplateNsdConfig { friction_coefficient: 1.7, ..Default::default() }.build(1e-3).is_ok());
}
