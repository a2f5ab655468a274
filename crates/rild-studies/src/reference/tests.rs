//! The scaled, cached reference against a fresh solve of the scaled record.

use rild_structures::{ElementKind, Structure};

use super::{EngineeringSpec, ReferenceSpec, causal_filter, linear, noncausal};
use crate::signals::{Signal, Signals};

/// A 20 s ground motion at 100 Hz: three decaying sines (m/s²), not a record, so the test reads
/// no file.
fn ground(seed: f64) -> Vec<f64> {
    (0..2000_u32)
        .map(|k| {
            let t = f64::from(k) * 0.01;
            (-0.15 * t).exp()
                * (1.3 * (2.1 * t + seed).sin() + 0.7 * (7.9 * t).sin() + 0.4 * (0.45 * t + 2.0 * seed).sin())
        })
        .collect()
}

/// `|a − b| ≤ tol·max|b|` sample by sample (`tol` relative to the series' peak: the FFT's and
/// the solve's rounding is relative to it, not to each sample).
fn close_series(a: &[f64], b: &[f64], tol: f64, what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    let peak = b.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    assert!(peak > 0.0, "{what}: the fresh solve is all zero, so the comparison proves nothing");
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        assert!((x - y).abs() <= tol * peak, "{what}[{k}]: {x} against {y} (peak {peak})");
    }
}

fn close(a: f64, b: f64, tol: f64, what: &str) {
    assert!((a - b).abs() <= tol * b.abs().max(f64::MIN_POSITIVE), "{what}: {a} against {b}");
}

/// Every series, peak and engineering output of `cached` against `fresh`.
fn same_response(cached: &Signals, fresh: &Signals, signals: &[Signal]) {
    // Rounding of a linear solve is a few ulps of the peak times log2 of the FFT length; 1e-12
    // leaves a thousandfold margin and still catches any wrong power of the scale (0.3 vs 0.09).
    const TOL: f64 = 1e-12;
    for &s in signals {
        close_series(cached.get(s), fresh.get(s), TOL, &format!("{s:?}"));
    }
    assert_eq!(cached.floors.len(), fresh.floors.len());
    for (a, b) in cached.floors.iter().zip(&fresh.floors) {
        assert_eq!(a.floor, b.floor);
        close(a.peak_displacement_m, b.peak_displacement_m, TOL, "peak displacement");
        close(a.peak_drift_m, b.peak_drift_m, TOL, "peak drift");
        close(a.peak_abs_accel_m_per_s2, b.peak_abs_accel_m_per_s2, TOL, "peak acceleration");
    }
    let (Some(a), Some(b)) = (&cached.engineering, &fresh.engineering) else {
        assert!(cached.engineering.is_none() && fresh.engineering.is_none());
        return;
    };
    let (ea, eb) = (&a.energy, &b.energy);
    close(ea.input_j, eb.input_j, TOL, "input energy");
    close(ea.inherent_damping_j, eb.inherent_damping_j, TOL, "inherent damping");
    close(ea.stored_end_j.abs(), eb.stored_end_j.abs(), 1e-6, "stored at the end");
    close_series(&ea.devices_j, &eb.devices_j, TOL, "device energy");
    // A ratio of differences of the terms: absolute, as the terms' rounding is relative to input.
    assert!((ea.balance_error - eb.balance_error).abs() <= TOL, "balance error");
    close_series(&a.envelopes.story_drift_m, &b.envelopes.story_drift_m, TOL, "drift envelope");
    close_series(&a.envelopes.floor_accel_m_per_s2, &b.envelopes.floor_accel_m_per_s2, TOL, "accel envelope");
    close_series(&a.envelopes.story_shear_n, &b.envelopes.story_shear_n, TOL, "shear envelope");
    for (x, y) in a.envelopes.story_drift_ratio.iter().zip(&b.envelopes.story_drift_ratio) {
        assert_eq!(x.is_some(), y.is_some());
        if let (Some(x), Some(y)) = (x, y) {
            close(*x, *y, TOL, "drift ratio");
        }
    }
    // A structure with yielding stories reports its residual drifts (the reference's own).
    let (ra, rb) = (&a.envelopes.residual_story_drift_m, &b.envelopes.residual_story_drift_m);
    assert_eq!(ra.is_some(), rb.is_some(), "residual drifts reported alike");
    if let (Some(x), Some(y)) = (ra, rb) {
        close_series(x, y, TOL, "residual drift");
    }
    let (ra, rb) = (&a.envelopes.residual_story_drift_ratio, &b.envelopes.residual_story_drift_ratio);
    assert_eq!(ra.is_some(), rb.is_some(), "residual drift ratios reported alike");
    for (x, y) in ra.iter().flatten().zip(rb.iter().flatten()) {
        if let (Some(x), Some(y)) = (x, y) {
            close(*x, *y, TOL, "residual drift ratio");
        }
    }
    close(a.base_shear.peak_n, b.base_shear.peak_n, TOL, "base shear");
    close(a.base_shear.coefficient, b.base_shear.coefficient, TOL, "base shear coefficient");
    assert_eq!(a.floor_spectra.periods_s, b.floor_spectra.periods_s);
    for (x, y) in a.floor_spectra.psa_m_per_s2.iter().zip(&b.floor_spectra.psa_m_per_s2) {
        close_series(x, y, TOL, "floor spectrum");
    }
    close_series(&a.history.input_j, &b.history.input_j, TOL, "input history");
    close_series(&a.history.inherent_damping_j, &b.history.inherent_damping_j, TOL, "damping history");
    close_series(&a.history.devices_j, &b.history.devices_j, TOL, "device history");
    close_series(&a.history.stored_j, &b.history.stored_j, TOL, "stored history");
}

fn setting() -> (Structure, [usize; 2]) {
    let s = Structure::load("base-isolated-5story").unwrap();
    let roof = s.dof_count() - 1;
    (s, [0, roof])
}

const SIGNALS: [Signal; 5] = [
    Signal::Drift(0),
    Signal::DriftVelocity(0),
    Signal::DeviceForce,
    Signal::AbsoluteAcceleration(0),
    Signal::AbsoluteAcceleration(5),
];

#[test]
fn the_scaled_cached_reference_is_a_fresh_solve_of_the_scaled_record() {
    let (linear_building, keep) = setting();
    // The building with yielding stories too: its reference is linear, its envelopes carry residuals.
    let yielding = Structure::load("base-isolated-5story-nonlinear").unwrap();
    for s in [&linear_building, &yielding] {
        scaled_reference_is_fresh(s, &keep);
    }
}

fn scaled_reference_is_fresh(s: &Structure, keep: &[usize]) {
    let spec = ReferenceSpec { structure: s, link: 0, loss_factor: 0.35, keep_floors: keep };
    let engineering = Some(EngineeringSpec { damping_ratio: 0.05, history_every: 4 });
    let unit = ground(0.3);
    let rild = ElementKind::Rild { loss_factor: 0.35 };
    for scale in [0.3, 1.0, 2.7] {
        let scaled: Vec<f64> = unit.iter().map(|a| a * scale).collect();
        let fresh = linear(&spec, rild, ("test", "test"), (&scaled, 0.01), engineering).unwrap();
        // The first call may solve or find the unit solve; the second finds it: both the same.
        let first = noncausal(&spec, &unit, scale, 0.01, engineering).unwrap();
        let again = noncausal(&spec, &unit, scale, 0.01, engineering).unwrap();
        same_response(&first, &fresh, &SIGNALS);
        for sig in SIGNALS {
            assert_eq!(first.get(sig), again.get(sig), "a cached result is the solved one, bit for bit");
        }
    }
    let cfb = ElementKind::Cfb { loss_factor: 0.35, filter_frequency_rad_s: std::f64::consts::TAU * 0.4 };
    let scaled: Vec<f64> = unit.iter().map(|a| a * 0.6).collect();
    let fresh = linear(&spec, cfb, ("test", "test"), (&scaled, 0.01), None).unwrap();
    same_response(&causal_filter(&spec, 0.4, &unit, 0.6, 0.01).unwrap(), &fresh, &SIGNALS);
}

#[test]
fn another_record_structure_or_element_is_not_served_from_the_cache() {
    let (s, keep) = setting();
    let spec = ReferenceSpec { structure: &s, link: 0, loss_factor: 0.35, keep_floors: &keep };
    let (a, b) = (ground(0.1), ground(1.7));
    let rild = |eta| ElementKind::Rild { loss_factor: eta };
    let _ = noncausal(&spec, &a, 1.0, 0.01, None).unwrap();
    let fresh_b = linear(&spec, rild(0.35), ("test", "test"), (&b, 0.01), None).unwrap();
    same_response(&noncausal(&spec, &b, 1.0, 0.01, None).unwrap(), &fresh_b, &SIGNALS);
    // Another loss factor.
    let other = ReferenceSpec { loss_factor: 0.2, ..spec };
    let fresh = linear(&other, rild(0.2), ("test", "test"), (&a, 0.01), None).unwrap();
    same_response(&noncausal(&other, &a, 1.0, 0.01, None).unwrap(), &fresh, &SIGNALS);
    // Another structure of the same name and labels: an SDOF of another frequency.
    let (soft, stiff) = (Structure::sdof(1e5, 3.0, 0.02).unwrap(), Structure::sdof(1e5, 4.0, 0.02).unwrap());
    assert_eq!((soft.name(), soft.dof_labels()), (stiff.name(), stiff.dof_labels()));
    let one = [Signal::Drift(0), Signal::DeviceForce, Signal::AbsoluteAcceleration(0)];
    let sdof = |s| ReferenceSpec { structure: s, link: 0, loss_factor: 0.35, keep_floors: &[0] };
    let first = noncausal(&sdof(&soft), &a, 1.0, 0.01, None).unwrap();
    let fresh = linear(&sdof(&stiff), rild(0.35), ("test", "test"), (&a, 0.01), None).unwrap();
    let second = noncausal(&sdof(&stiff), &a, 1.0, 0.01, None).unwrap();
    same_response(&second, &fresh, &one);
    let peak = |x: &Signals| rild_dsp::peak(x.get(Signal::Drift(0))).unwrap();
    assert!((peak(&first) - peak(&second)).abs() > 1e-3 * peak(&second), "solved apart");
    let (_, bytes) = super::cache::held();
    assert!(bytes <= 192 << 20, "the cache holds {bytes} bytes, past its bound");
}

#[test]
fn a_scale_that_is_not_positive_is_refused_by_name() {
    let (s, keep) = setting();
    let spec = ReferenceSpec { structure: &s, link: 0, loss_factor: 0.35, keep_floors: &keep };
    for scale in [0.0, -1.0, f64::NAN] {
        let e = noncausal(&spec, &ground(0.0), scale, 0.01, None).unwrap_err().to_string();
        assert!(e.contains("scale"), "{e}");
    }
}
