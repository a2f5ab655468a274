//! MR dampers: calibration envelopes, coil and lag dynamics, over-drive, step halving.

mod common;

use std::fmt::Write as _;

use common::{halving_difference, input, peak, run_harmonic};
use rild_devices::{CoilDrive, Device, LargeMrDamper, LargeMrDamperConfig, SmallMrDamperConfig};
use rild_dsp::Process;

const DT: f64 = 0.0005;

fn large(drive: CoilDrive) -> LargeMrDamper {
    LargeMrDamperConfig { drive, ..Default::default() }.build(DT).unwrap()
}

/// Force after holding velocity and current set-point long enough (2 s ≫ L/R + τ_f = 55 ms).
fn settled_force(velocity: f64, current: f64) -> f64 {
    let mut d = large(CoilDrive::CurrentRegulated);
    (0..4000).map(|_| d.process(input(0.0, velocity, current))).last().unwrap()
}

/// docs/devices.md §2 calibration: ≈ 18 kN at 0 A and ≈ 200 kN at 2.5 A, both at 0.1 m/s.
/// Tolerance 1% (the defaults hit 17.999 kN and 199.98 kN).
#[test]
fn large_damper_calibration() {
    let off = settled_force(0.1, 0.0);
    let on = settled_force(0.1, 2.5);
    println!("200 kN MR damper at 0.1 m/s: {:.3} kN at 0 A, {:.3} kN at 2.5 A", off / 1e3, on / 1e3);
    assert!((off - 18e3).abs() < 0.01 * 18e3, "{off}");
    assert!((on - 200e3).abs() < 0.01 * 200e3, "{on}");
}

/// Envelope shape: monotone in velocity and current; sharp pre-yield rise (≥ 40% of the
/// 0.1 m/s force at 0.01 m/s at full current), flat post-yield (≤ 15% more from 0.1 to 0.2 m/s);
/// the residual force is not undercut except at small velocity (≥ 85% of 18 kN from 0.05 m/s).
#[test]
fn large_damper_force_velocity_envelope() {
    let d = large(CoilDrive::CurrentRegulated);
    let velocities = [0.001, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.3];
    let currents = [0.0, 0.35, 0.7, 1.25, 2.0, 2.5];
    let mut table = String::new();
    for &i in &currents {
        let row: Vec<f64> = velocities.iter().map(|&v| d.steady_force_n(v, i)).collect();
        assert!(row.windows(2).all(|w| w[1] > w[0]), "not monotone in v at {i} A: {row:?}");
        writeln!(
            table,
            "{i:4.2} A: {:?}",
            row.iter().map(|f| (f / 100.0).round() / 10.0).collect::<Vec<_>>()
        )
        .unwrap();
    }
    for &v in &velocities {
        let col: Vec<f64> = currents.iter().map(|&i| d.steady_force_n(v, i)).collect();
        assert!(col.windows(2).all(|w| w[1] > w[0]), "not monotone in i at {v} m/s");
    }
    println!("force (kN) at v = {velocities:?} m/s\n{table}");
    assert!(d.steady_force_n(0.01, 2.5) > 0.4 * d.steady_force_n(0.1, 2.5));
    assert!(d.steady_force_n(0.2, 2.5) < 1.15 * d.steady_force_n(0.1, 2.5));
    assert!(d.steady_force_n(0.05, 0.0) > 0.85 * 18e3);
    // Odd in velocity (resisting convention).
    assert_eq!(d.steady_force_n(-0.1, 1.0), -d.steady_force_n(0.1, 1.0));
    // Field saturates at the rated current.
    assert_eq!(d.steady_force_n(0.1, 4.0), d.steady_force_n(0.1, 2.5));
}

/// The coil is integrated exactly: at the holding voltage the current is `i∞(1 − e^{−tR/L})`.
#[test]
fn coil_current_is_exact_rl_response() {
    let cfg = LargeMrDamperConfig::default();
    let mut d = cfg.build(DT).unwrap();
    let tau = cfg.coil_inductance_h / cfg.coil_resistance_ohm;
    for n in 1..=400 {
        d.process(input(0.0, 0.0, 10.0));
        let exact = 2.5 * (1.0 - (-(f64::from(n) * DT) / tau).exp());
        assert!((d.current_a() - exact).abs() < 1e-13, "n = {n}: {} vs {exact}", d.current_a());
    }
    assert!(d.status().is_ok());
}

/// Time (s) for the coil current to reach 90% of `target` under a given voltage law.
fn rise_time(law: impl Fn(f64) -> f64, target: f64) -> (f64, f64, LargeMrDamper) {
    let mut d = large(CoilDrive::Voltage);
    let mut t_current = f64::NAN;
    let mut t_force = f64::NAN;
    let f_final = d.steady_force_n(0.1, target);
    let f_start = d.steady_force_n(0.1, 0.0);
    for n in 1..=2000 {
        let f = d.process(input(0.0, 0.1, law(d.current_a())));
        let t = f64::from(n) * DT;
        if t_current.is_nan() && d.current_a() >= 0.9 * target {
            t_current = t;
        }
        if t_force.is_nan() && f >= f_start + 0.9 * (f_final - f_start) {
            t_force = t;
        }
    }
    (t_current, t_force, d)
}

/// Over-drive (driver maximum voltage until the current reaches its target, then the holding
/// voltage) reaches a current step, and the force step, faster than nominal drive (holding voltage
/// from the start). With `v_max = 4 R i_max`, the 90% current rise time drops from
/// `τ ln 10` = 92 ms to `τ ln(4/(4 − 0.9))` = 10 ms; the force also waits for the 15 ms field lag.
#[test]
fn over_drive_reaches_a_current_step_faster() {
    let cfg = LargeMrDamperConfig::default();
    let hold = cfg.coil_resistance_ohm * 2.5;
    let v_max = cfg.driver_max_voltage_v;
    let (tn_i, tn_f, nominal) = rise_time(|_| hold, 2.5);
    let (to_i, to_f, over) = rise_time(|i| if i < 2.5 { v_max } else { hold }, 2.5);
    println!(
        "90% rise: nominal current {:.1} ms force {:.1} ms; over-driven current {:.1} ms force {:.1} ms",
        tn_i * 1e3,
        tn_f * 1e3,
        to_i * 1e3,
        to_f * 1e3
    );
    let tau = cfg.coil_inductance_h / cfg.coil_resistance_ohm;
    assert!((tn_i - tau * 10f64.ln()).abs() <= DT, "{tn_i}");
    assert!((to_i - tau * (4.0f64 / 3.1).ln()).abs() <= DT, "{to_i}");
    assert!(to_f < 0.5 * tn_f, "force: over-driven {to_f} s vs nominal {tn_f} s");
    // Held at 2.5 A (the law switched to the holding voltage) without tripping the over-current flag.
    assert!((over.current_a() - 2.5).abs() < 0.01 && over.status().is_ok(), "{:?}", over.status());
    assert!(nominal.status().is_ok());
    // Back-drive: from 2.5 A, −v_max until zero current then 0 V, versus 0 V from the start.
    let fall = |law: &dyn Fn(f64) -> f64| {
        let mut d2 = large(CoilDrive::Voltage);
        // Charge to 2.5 A at the holding voltage.
        for _ in 0..2000 {
            d2.process(input(0.0, 0.1, hold));
        }
        (1..=2000).find(|_| {
            d2.process(input(0.0, 0.1, law(d2.current_a())));
            d2.current_a() <= 0.25
        })
    };
    let back = fall(&|i| if i > 0.0 { -v_max } else { 0.0 }).unwrap();
    let passive = fall(&|_| 0.0).unwrap();
    println!(
        "current fall to 10%: back-driven {:.1} ms, nominal {:.1} ms",
        f64::from(back) * DT * 1e3,
        f64::from(passive) * DT * 1e3
    );
    assert!(back * 4 < passive, "back-drive {back} vs {passive} samples");
}

#[test]
fn large_damper_flags_over_current_stroke_and_clipping() {
    let mut d = large(CoilDrive::Voltage);
    for _ in 0..400 {
        d.process(input(0.0, 0.0, 40.0)); // held over-drive: current heads for 10 A
    }
    assert!(d.status().command_out_of_range);
    d.reset();
    d.process(input(0.3, 0.0, 0.0));
    assert!(d.status().stroke_exceeded && !d.status().command_out_of_range);
    d.reset();
    d.process(input(0.0, 0.0, 100.0));
    assert!(d.status().command_out_of_range);
    assert!((d.driver_voltage_v() - 40.0).abs() < 1e-12);
    let e = LargeMrDamperConfig { driver_max_voltage_v: 5.0, ..Default::default() }.build(DT).unwrap_err();
    assert!(e.to_string().contains("driver_max_voltage_v = 5"), "{e}");
}

/// docs/devices.md §1: steady force is `f_MR(V) + c₀ v` at saturated tanh; the command lag has the
/// configured time constant (63.2% at τ, exact ZOH); clipping and stroke are flagged.
#[test]
fn small_damper_characteristic_and_lag() {
    let cfg = SmallMrDamperConfig::default();
    assert_eq!(cfg.viscous_damping_n_s_per_m, 0.0, "Eq. 6.1 is the total force");
    let with_c0 = SmallMrDamperConfig { viscous_damping_n_s_per_m: 150.0, ..cfg };
    for (cfg, c0) in [(cfg, 0.0), (with_c0, 150.0)] {
        let mut d = cfg.build(DT).unwrap();
        for &v in &[0.0, 10.0, 30.0, 50.0] {
            d.reset();
            let f = (0..400).map(|_| d.process(input(0.0, 0.3, v))).last().unwrap();
            let expected = 1e3 * (0.0001 * v * v + 0.0072 * v + 0.0489) + c0 * 0.3;
            assert!((f - expected).abs() < 1e-9 * expected + 1e-6 * 1e3, "{v} V: {f} vs {expected}");
        }
    }
    let mut d = cfg.build(DT).unwrap();
    d.reset();
    let n_tau = (cfg.lag_time_constant_s / DT).round() as usize;
    for _ in 0..n_tau {
        d.process(input(0.0, 0.3, 50.0));
    }
    assert!((d.effective_voltage_v() / 50.0 - (1.0 - (-1.0f64).exp())).abs() < 1e-12);
    assert!(d.status().is_ok());
    d.process(input(0.5, 0.0, 60.0));
    assert!(d.status().stroke_exceeded && d.status().command_out_of_range);
    // Passive-off force at ordinary velocity is Eq. 6.1's f_MR(0) = 48.9 N; the source's "about
    // 0.1 kN" needs the optional c₀ (docs/devices.md §1): 150 N·s/m gives 101.4 N at 0.35 m/s.
    d.reset();
    let off = (0..100).map(|_| d.process(input(0.0, 0.35, 0.0))).last().unwrap();
    assert!((off - 48.9).abs() < 1e-6, "{off}");
    let mut d = with_c0.build(DT).unwrap();
    let off = (0..100).map(|_| d.process(input(0.0, 0.35, 0.0))).last().unwrap();
    assert!((off - 101.4).abs() < 1e-6, "{off}");
}

/// Step halving with a command that switches only on the coarse grid: both MR models are
/// integrated exactly for a held command, so halving changes the force by rounding only.
#[test]
fn step_halving_mr_dampers_is_rounding_only() {
    let command = |t: f64| if (t / 0.05).floor() as i64 % 2 == 0 { 30.0 } else { 5.0 };
    let mut coarse_d = SmallMrDamperConfig::default().build(DT).unwrap();
    let mut fine_d = SmallMrDamperConfig::default().build(DT / 2.0).unwrap();
    // Commands are evaluated just before each sample instant so both grids see the same held value.
    let coarse = run_harmonic(&mut coarse_d, 0.2, 0.5, DT, 4000, |t| command(t - 0.25 * DT));
    let fine = run_harmonic(&mut fine_d, 0.2, 0.5, DT / 2.0, 8000, |t| command(t - 0.25 * DT));
    let d = halving_difference(&fine, &coarse) / peak(&coarse);
    println!("MR step halving (relative): small {d:.2e}");
    assert!(d < 1e-10, "small MR: {d}");
    let volts = |t: f64| if (t / 0.05).floor() as i64 % 2 == 0 { 40.0 } else { -10.0 };
    let mut c = large(CoilDrive::Voltage);
    let mut f = LargeMrDamperConfig::default().build(DT / 2.0).unwrap();
    let coarse = run_harmonic(&mut c, 0.1, 0.5, DT, 4000, |t| volts(t - 0.25 * DT));
    let fine = run_harmonic(&mut f, 0.1, 0.5, DT / 2.0, 8000, |t| volts(t - 0.25 * DT));
    let d = halving_difference(&fine, &coarse) / peak(&coarse);
    println!("MR step halving (relative): large {d:.2e}");
    assert!(d < 1e-10, "large MR: {d}");
}

/// The semi-active bound's drive: the commanded force is produced at once when the damper can
/// produce it at this velocity, and clipped to the nearer end of its steady band (zero- and
/// rated-current forces, both with the velocity's sign) otherwise; clipping raises no flag, and
/// the reported current is the one that gives the force (the band is the settled
/// current-regulated damper's, compared to 1e-9 relative: the same formula).
#[test]
fn lag_free_force_is_the_desired_force_clipped_to_the_band() {
    let mut d = large(CoilDrive::LagFreeForce);
    assert_eq!(d.command_unit(), rild_devices::CommandUnit::Newton);
    for v in [0.1, -0.25, 0.005] {
        let (off, on) = (d.steady_force_n(v, 0.0), d.steady_force_n(v, 2.5));
        let (low, high) = (off.min(on), off.max(on));
        let inside = 0.5 * (off + on);
        for (command, expect) in [(inside, inside), (3.0 * on, on), (0.0, off), (-on, off)] {
            let f = d.process(input(0.0, v, command));
            assert_eq!(f, expect.clamp(low, high), "v = {v}, command {command}");
            assert_eq!(f, expect, "v = {v}, command {command}");
            let back = d.steady_force_n(v, d.field_current_a());
            assert!(
                (back - f).abs() <= 1e-9 * f.abs().max(1.0),
                "current {} gives {back}, not {f}",
                d.field_current_a()
            );
        }
    }
    assert_eq!(d.status(), rild_devices::Status::default());
    let f = d.process(input(0.0, 0.1, f64::NAN));
    assert!(f.is_finite() && d.status().non_finite_input);
}
