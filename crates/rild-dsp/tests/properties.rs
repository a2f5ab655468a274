//! Property tests (proptest; failing cases are persisted under proptest-regressions/).
//! Case counts are kept modest so the suite stays fast.

use core::f64::consts::PI;

use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;
use rild_dsp::{
    AllPass, AllPassCoefficients, BackwardDifference, Band, Biquad, Butterworth, Cascade, FirstOrder,
    FirstOrderCoefficients, MovingMean, MovingRms, MovingSlope, MovingSum, Pi, PiCoefficients, Process,
    Trapezoid, WindowedSlope, WindowedSum,
};

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 64,
        failure_persistence: Some(Box::new(FileFailurePersistence::WithSource("proptest-regressions"))),
        ..ProptestConfig::default()
    }
}

/// Sample period and a tuning frequency in `[2π·0.01 Hz, 0.45·π/Δt]` (log-uniform).
fn dt_and_omega() -> impl Strategy<Value = (f64, f64)> {
    (-4.0_f64..-1.0, 0.0_f64..1.0).prop_map(|(log_dt, u)| {
        let dt = 10_f64.powf(log_dt);
        let (lo, hi) = (2.0 * PI * 0.01, 0.45 * PI / dt);
        (dt, lo * (hi / lo).powf(u))
    })
}

proptest! {
    #![proptest_config(config())]

    /// |H| = 1 at every frequency and phase exactly +π/2 at ω_f, in f64 (1e-12; 1e-9 rad, the
    /// round trip through the stored α costs ε/(1 − |α|) ≤ 1e-11 here). In f32 the stored α
    /// itself moves the tuning by up to 4·ε₃₂/(1 − |α|) in phase (0.4 % at ω_fΔt = 1e-5): that
    /// is the precision of the f32 filter, so the f32 phase is checked against that bound.
    #[test]
    fn allpass_unit_gain_and_quarter_turn((dt, w) in dt_and_omega(), probe in 0.0_f64..1.0) {
        let c = AllPassCoefficients::<f64>::new(w, dt).unwrap();
        let h = c.discrete_response(w, dt);
        prop_assert!((h.norm() - 1.0).abs() < 1e-12);
        prop_assert!((h.arg() - PI / 2.0).abs() < 1e-9, "phase {}", h.arg());
        let other = c.discrete_response(probe * PI / dt, dt);
        prop_assert!((other.norm() - 1.0).abs() < 1e-12);
        let c32 = AllPassCoefficients::<f32>::new(w as f32, dt as f32).unwrap();
        let h32 = c32.discrete_response(w as f32, dt as f32);
        prop_assert!((h32.norm() - 1.0).abs() < 1e-6);
        let alpha = f64::from(c32.alpha()).abs();
        let tol = 4.0 * f64::from(f32::EPSILON) / (1.0 - alpha) + 1e-6;
        prop_assert!((f64::from(h32.arg()) - PI / 2.0).abs() < tol, "f32 phase {} (tol {tol})", h32.arg());
    }

    /// Any re-tuning sequence, including NaN, ±∞, negative and above-Nyquist requests, keeps
    /// the output finite and within the bound `(1 + α_max)/(1 − α_max)·max|x|` of a
    /// first-order all-pass whose |α| never exceeds α_max (set by the retune clamp).
    #[test]
    fn allpass_retuning_stays_bounded(
        (dt, w0) in dt_and_omega(),
        steps in prop::collection::vec(
            (-1.0_f64..1.0, prop_oneof![
                4 => 0.0_f64..1e4,
                1 => Just(f64::NAN),
                1 => Just(f64::INFINITY),
                1 => Just(-5.0),
                1 => Just(1e12),
            ]),
            1..400,
        ),
    ) {
        let mut ap = AllPass::new(w0, dt).unwrap();
        let t_min = (0.5e-6 * PI).tan();
        let alpha_max = (1.0 - t_min) / (1.0 + t_min);
        let bound = (1.0 + alpha_max) / (1.0 - alpha_max);
        for (x, w) in steps {
            ap.retune(w);
            prop_assert!(ap.coefficients().alpha().abs() <= alpha_max + 1e-15);
            let y = ap.process(x);
            prop_assert!(y.is_finite() && y.abs() <= bound, "y = {y}");
        }
    }
}

/// Checks linearity `P(a·x + b·y) = a·P(x) + b·P(y)` and time invariance (delaying the input
/// by `shift` zero samples delays the output) of a block built at rest by `make`. Tolerance:
/// 1e-9 relative to the largest output, generous for the rounding of a few hundred steps of
/// a stable recursion yet far below any real nonlinearity.
fn check_lti<P: Process<f64>>(
    name: &str,
    make: impl Fn() -> P,
    x: &[f64],
    y: &[f64],
    a: f64,
    b: f64,
    shift: usize,
) {
    let run = |input: &[f64]| -> Vec<f64> {
        let mut p = make();
        input.iter().map(|&v| p.process(v)).collect()
    };
    let combined: Vec<f64> = x.iter().zip(y).map(|(u, v)| a * u + b * v).collect();
    let (px, py, pc) = (run(x), run(y), run(&combined));
    let scale = px.iter().chain(&py).chain(&pc).fold(1e-300_f64, |m, v| m.max(v.abs()));
    for ((c, u), v) in pc.iter().zip(&px).zip(&py) {
        assert!(
            (c - (a * u + b * v)).abs() <= 1e-9 * scale * (1.0 + a.abs() + b.abs()),
            "{name}: not linear"
        );
    }
    // A differentiator assumes the signal constant before its first sample, so its delayed
    // input repeats the first sample instead of starting at zero.
    let lead = if name.starts_with("backward") { x[0] } else { 0.0 };
    let mut delayed = vec![lead; shift];
    delayed.extend_from_slice(x);
    let pd = run(&delayed);
    assert!(pd[..shift].iter().all(|v| v.abs() <= 1e-9 * scale), "{name}: output before the input");
    for (d, u) in pd[shift..].iter().zip(&px) {
        assert!((d - u).abs() <= 1e-9 * scale, "{name}: not time invariant");
    }
}

fn signal_pair() -> impl Strategy<Value = (Vec<f64>, Vec<f64>)> {
    (10_usize..300)
        .prop_flat_map(|n| (prop::collection::vec(-1.0_f64..1.0, n), prop::collection::vec(-1.0_f64..1.0, n)))
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn every_lti_block_is_linear_and_time_invariant(
        (x, y) in signal_pair(),
        a in -3.0_f64..3.0,
        b in -3.0_f64..3.0,
        shift in 1_usize..20,
        (dt, w) in dt_and_omega(),
        order in 1_usize..=8,
        cutoff_fraction in 0.001_f64..0.45,
    ) {
        let fc = cutoff_fraction / dt;
        check_lti("allpass", || AllPass::new(w, dt).unwrap(), &x, &y, a, b, shift);
        check_lti("lowpass", || Cascade::<f64, 4>::butterworth_lowpass(order, fc, dt).unwrap(), &x, &y, a, b, shift);
        check_lti("highpass", || Cascade::<f64, 4>::butterworth_highpass(order, fc, dt).unwrap(), &x, &y, a, b, shift);
        let section = Butterworth::new(Band::LowPass, 2, fc, dt).unwrap().section(0).unwrap();
        check_lti("biquad", || Biquad::new(section), &x, &y, a, b, shift);
        check_lti("lag", || FirstOrder::new(FirstOrderCoefficients::lag(1.0 / w, dt).unwrap()), &x, &y, a, b, shift);
        let lead_lag = FirstOrderCoefficients::lead_lag(2.0, w, 10.0 * w, dt).unwrap();
        check_lti("lead-lag", || FirstOrder::new(lead_lag), &x, &y, a, b, shift);
        check_lti("pi", || Pi::new(PiCoefficients::new(2.0, 95.0, dt).unwrap()), &x, &y, a, b, shift);
        check_lti("trapezoid", || Trapezoid::new(dt).unwrap(), &x, &y, a, b, shift);
        for d in 1..=3 {
            for p in 1..=4 {
                check_lti("backward difference", || BackwardDifference::new(d, p, dt).unwrap(), &x, &y, a, b, shift);
            }
        }
    }

    /// Butterworth of any order: |H(f_c)| = 1/√2 (−3.01 dB) to 1e-9 or the coefficient-rounding
    /// floor of poles near z = 1 where that is larger, and the asymptotic slope
    /// ±20·N dB/decade measured over one octave well inside the stop band, to 2 % (the
    /// residuals are the bilinear warping, < 0.3 % below 0.02·f_s, and the
    /// `1 + (f_c/f)^{2N}` term, < 1 % an octave from 10·f_c).
    #[test]
    fn butterworth_cutoff_and_slope(
        order in 1_usize..=12,
        log_dt in -4.0_f64..-1.0,
        cutoff_fraction in 1e-4_f64..1e-3,
    ) {
        let dt = 10_f64.powf(log_dt);
        let fc = cutoff_fraction / dt;
        let w = |f: f64| 2.0 * PI * f;
        for band in [Band::LowPass, Band::HighPass] {
            let bw = Butterworth::new(band, order, fc, dt).unwrap();
            let at_cutoff = bw.discrete_response(w(fc), dt).norm();
            // Each biquad's poles sit within ≈ ω_c·Δt of z = 1, so a coefficient rounding of ε
            // moves its response near the cutoff by about ε/(ω_c·Δt)²; N/2 sections, a few
            // coefficients each: 4·N·ε/(ω_c·Δt)² (1e-9 where that is smaller).
            let rounding = 4.0 * order as f64 * f64::EPSILON / (w(fc) * dt).powi(2);
            let tolerance = rounding.max(1e-9);
            prop_assert!((at_cutoff - 0.5_f64.sqrt()).abs() < tolerance, "{band:?} N={order}: {at_cutoff}");
            let (f1, f2) = match band {
                Band::LowPass => (10.0 * fc, 20.0 * fc),
                Band::HighPass => (fc / 20.0, fc / 10.0),
            };
            let db = |f: f64| 20.0 * bw.discrete_response(w(f), dt).norm().log10();
            let slope = (db(f2) - db(f1)) / (f2 / f1).log10();
            let expect = if band == Band::LowPass { -20.0 } else { 20.0 } * order as f64;
            prop_assert!((slope - expect).abs() < 0.02 * expect.abs(), "{band:?} N={order}: {slope} dB/dec");
        }
    }

    /// Every moving statistic equals the direct recomputation over the window at every step,
    /// and the slice-backed variants are bit-identical to the array ones. Tolerances follow
    /// the rounding the design allows: the running values carry at most `N = 2·len` updates,
    /// each rounding at `ε` of the terms involved, so sums are checked to `4Nε·Σ|x|`; the
    /// shifted second moments to `4Nε·R²·N` with `R` the spread of the last `N` samples
    /// (the shift is one of them); the slope to the propagated `(δSxy + |b|·δSxx)/Sxx`.
    #[test]
    fn moving_statistics_match_direct_recomputation(
        data in prop::collection::vec((-100.0_f64..100.0, -100.0_f64..100.0), 1..600),
        length in 1_usize..64,
    ) {
        let mut sum = MovingSum::<f64, 64>::new(length).unwrap();
        let mut mean = MovingMean::<f64, 64>::new(length).unwrap();
        let mut rms = MovingRms::<f64, 64>::new(length).unwrap();
        let mut slope = MovingSlope::<f64, 64>::new(length).unwrap();
        let mut storage = vec![0.0; length];
        let mut pair_storage = vec![(0.0, 0.0); length];
        let mut slice_sum = WindowedSum::with_buffer(storage.as_mut_slice(), length).unwrap();
        let mut slice_slope = WindowedSlope::with_buffer(pair_storage.as_mut_slice(), length).unwrap();
        let eps = f64::EPSILON;
        for (i, &(x, y)) in data.iter().enumerate() {
            let s = sum.process(x);
            let m = mean.process(x);
            let r = rms.process(x);
            let b = slope.process((x, y));
            prop_assert_eq!(s, slice_sum.process(x));
            prop_assert_eq!(b, slice_slope.process((x, y)));
            let window = &data[(i + 1).saturating_sub(length)..=i];
            let recent = &data[(i + 1).saturating_sub(2 * length)..=i];
            let n = window.len() as f64;
            let big_n = 2.0 * length as f64;
            prop_assert_eq!(sum.count(), window.len());
            prop_assert_eq!(sum.is_full(), window.len() == length);
            let abs_sum: f64 = recent.iter().map(|p| p.0.abs()).sum();
            let sq_sum: f64 = recent.iter().map(|p| p.0 * p.0).sum();
            let direct: f64 = window.iter().map(|p| p.0).sum();
            let sq: f64 = window.iter().map(|p| p.0 * p.0).sum();
            prop_assert!((s - direct).abs() <= 4.0 * big_n * eps * abs_sum);
            prop_assert!((m - direct / n).abs() <= 4.0 * big_n * eps * abs_sum / n);
            prop_assert!((r * r - sq / n).abs() <= 4.0 * big_n * eps * sq_sum / n);
            let (mx, my) = (direct / n, window.iter().map(|p| p.1).sum::<f64>() / n);
            let sxx: f64 = window.iter().map(|p| (p.0 - mx).powi(2)).sum();
            let syy: f64 = window.iter().map(|p| (p.1 - my).powi(2)).sum();
            let sxy: f64 = window.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
            // The slope's sums are re-centred at every refresh on a shift that is the mean of an
            // earlier window, so its rounding reaches back up to 4·length samples (the module's
            // documented memory after a burst), not 2·length like the plain sums.
            let memory = &data[(i + 1).saturating_sub(4 * length)..=i];
            let spread = |f: fn(&(f64, f64)) -> f64| {
                let (lo, hi) = memory.iter().map(f).fold((f64::MAX, f64::MIN), |(l, h), v| (l.min(v), h.max(v)));
                hi - lo
            };
            let (rx, ry) = (spread(|p| p.0), spread(|p| p.1));
            let e_xx = 4.0 * big_n * eps * rx * rx * big_n;
            let e_xy = 4.0 * big_n * eps * rx * ry * big_n;
            prop_assert!((slope.centered_sum_xx() - sxx).abs() <= e_xx);
            prop_assert!((slope.centered_sum_yy() - syy).abs() <= 4.0 * big_n * eps * ry * ry * big_n);
            prop_assert!((slope.mean_x() - mx).abs() <= 4.0 * big_n * eps * (abs_sum / n + rx));
            if sxx > 100.0 * e_xx {
                let expect = sxy / sxx;
                prop_assert!((b - expect).abs() <= 2.0 * (e_xy + expect.abs() * e_xx) / sxx, "{b} vs {expect}");
            }
        }
    }
}

proptest! {
    #![proptest_config(config())]

    /// Whatever the samples and window length, at every refresh (each `len`-th sample) the
    /// moving sum is the window summed in arrival order from zero, bit for bit.
    #[test]
    fn moving_sum_is_the_direct_sum_at_every_window_boundary(
        len in 1_usize..48,
        offset in -1e6_f64..1e6,
        samples in prop::collection::vec(-1e3_f64..1e3, 1..400),
    ) {
        let mut sum = MovingSum::<f64, 48>::new(len).unwrap();
        let mut window = vec![0.0; len];
        for (i, &v) in samples.iter().enumerate() {
            let x = offset + v;
            window[i % len] = x;
            let s = sum.process(x);
            if (i + 1) % len == 0 {
                let direct = window.iter().fold(0.0, |a, &w| a + w);
                prop_assert_eq!(s.to_bits(), direct.to_bits(), "sample {}", i);
            }
        }
    }
}
