//! Band-limited white noise and ISO 8608 road profiles against their target spectra.
//!
//! Statistical tolerances come from the variance of Welch's estimate for a Gaussian process
//! (Welch 1967): with `K` Hann segments overlapping by `D` samples, the relative variance of a
//! bin (not DC or Nyquist) is `(1/K)[1 + 2 Σ_{j≥1} (1 − j/K) ρ(j)]`, `ρ(j)` the squared
//! normalised overlap correlation of the window shifted by `j` steps. In dB that is
//! `σ_dB = (10/ln 10)·√var`. Each test requires (a) every bin within ±4σ_dB of the target,
//! (b) at least 90 % of the bins within ±2σ_dB (95.4 % expected), (c) the mean dB error within
//! `3σ_dB/√(B/2)` (B bins, adjacent Hann bins being correlated) plus any stated deterministic
//! bias. The random-phase generator has deterministic harmonic amplitudes, so its Welch
//! scatter is at most that of a Gaussian process and the bounds are conservative.

use std::f64::consts::PI;

use rild_dsp::RealFftPlans;
use rild_structures::{
    ClassBoundary, NoiseLevel, RoadClass, RoadProfile, RoadProfileConfig, Roughness, WhiteNoiseConfig,
};

/// `σ_dB` of a Welch bin for `len` samples in segments of `m` overlapping by `m/2`.
fn welch_sigma_db(len: usize, m: usize) -> f64 {
    let step = m - m / 2;
    let k = (len - m) / step + 1;
    let w: Vec<f64> = (0..m).map(|i| 0.5 - 0.5 * (2.0 * PI * i as f64 / m as f64).cos()).collect();
    let power: f64 = w.iter().map(|x| x * x).sum();
    let mut sum = 0.0;
    for j in 1..k {
        let shift = j * step;
        if shift >= m {
            break;
        }
        let c: f64 = (0..m - shift).map(|i| w[i] * w[i + shift]).sum();
        sum += (1.0 - j as f64 / k as f64) * (c / power).powi(2);
    }
    let var = (1.0 + 2.0 * sum) / k as f64;
    10.0 / std::f64::consts::LN_10 * var.sqrt()
}

/// Applies criteria (a)–(c) of the module docs to dB errors `e` and returns (σ_dB, max |e|, mean e).
fn check_db_errors(what: &str, e: &[f64], sigma: f64, bias_db: f64) -> (f64, f64, f64) {
    assert!(e.len() >= 20, "{what}: only {} bins compared", e.len());
    let max = e.iter().fold(0.0_f64, |a, x| a.max(x.abs()));
    let within = e.iter().filter(|x| x.abs() <= 2.0 * sigma).count() as f64 / e.len() as f64;
    let mean = e.iter().sum::<f64>() / e.len() as f64;
    eprintln!(
        "{what}: {} bins, σ = {sigma:.3} dB, max |err| = {max:.3} dB, within 2σ = {:.1} %, mean = {mean:+.4} dB",
        e.len(),
        100.0 * within
    );
    assert!(max <= 4.0 * sigma, "{what}: max |err| {max} dB > 4σ = {} dB", 4.0 * sigma);
    assert!(within >= 0.9, "{what}: only {within} of bins within 2σ");
    let mean_tol = 3.0 * sigma / (e.len() as f64 / 2.0).sqrt() + bias_db;
    assert!(mean.abs() <= mean_tol, "{what}: mean error {mean} dB > {mean_tol} dB");
    (sigma, max, mean)
}

/// dB errors of the Welch PSD of `x` (sample spacing `dx`, segments of `m`) against `target`
/// over bins `k ≥ 10` whose frequency lies at least two Welch bins inside `[low, high]`.
/// `k ≥ 10` bounds the bias of Hann smoothing of an `n⁻²` spectrum, `(1/3 bin²)·G''/(2G) =
/// 1/k²`, by 1 % (0.043 dB); flat spectra have no such bias.
fn welch_errors(x: &[f64], dx: f64, m: usize, low: f64, high: f64, target: impl Fn(f64) -> f64) -> Vec<f64> {
    let psd = rild_dsp::welch_psd(x, dx, m, m / 2).unwrap();
    let df = psd.frequency_hz[1];
    psd.frequency_hz
        .iter()
        .zip(&psd.density)
        .enumerate()
        .filter(|&(k, (&f, _))| k >= 10 && f >= low + 2.0 * df && f <= high - 2.0 * df)
        .map(|(_, (&f, &d))| 10.0 * (d / target(f)).log10())
        .collect()
}

const CURVATURE_BIAS_DB: f64 = 0.043;

#[test]
fn profile_psd_matches_iso_8608_target() {
    let cfg = RoadProfileConfig { length_m: 5000.0, seed: 11, ..Default::default() };
    let road = cfg.generate().unwrap();
    let (low, high) = road.band_cycles_per_m();
    // Long segments resolve the low band (0.011 cycles/m is a 91 m wave), short ones give many
    // averages over the rest.
    for m in [16_384, 1024] {
        let h = road.elevation_m();
        let e = welch_errors(h, cfg.spacing_m, m, low, high, |n| road.displacement_psd_m3(n));
        check_db_errors(
            &format!("profile A-B, segment {m}"),
            &e,
            welch_sigma_db(h.len(), m),
            CURVATURE_BIAS_DB,
        );
    }
}

#[test]
fn profile_spectrum_holds_the_iso_amplitudes_exactly() {
    // One period's DFT recovers each harmonic's amplitude √(2 G_d(kΔn) Δn): the
    // superposition is exact, not only on average. Also for a rough class and w ≠ 2.
    for (roughness, waviness) in
        [(Roughness::Boundary(ClassBoundary::AB), 2.0), (Roughness::Class(RoadClass::E), 2.5)]
    {
        let cfg = RoadProfileConfig { roughness, waviness, seed: 5, ..Default::default() };
        let road = cfg.generate().unwrap();
        let h = road.elevation_m();
        let n = h.len() - 1; // 250 m is a whole number of spacings: the last sample closes the period.
        assert_eq!(h[n], h[0]);
        let mut buf = h[..n].to_vec();
        let fft = RealFftPlans::new().forward(n);
        let mut spec = fft.make_output_vec();
        fft.process(&mut buf, &mut spec).unwrap();
        let dn = 1.0 / cfg.length_m;
        assert_eq!(road.harmonic_spacing_cycles_per_m(), dn);
        let gd0 = roughness.displacement_psd_at_n0_m3();
        let a0 = (2.0 * gd0 * dn).sqrt();
        let mut variance = 0.0;
        for (k, x) in spec.iter().enumerate() {
            let nu = k as f64 * dn;
            let expected = if (0.011..=2.83).contains(&nu) && k > 0 {
                (2.0 * gd0 * (nu / 0.1).powf(-waviness) * dn).sqrt()
            } else {
                0.0
            };
            variance += expected * expected / 2.0;
            let got = 2.0 * x.norm() / n as f64;
            // FFT rounding: ~1e-13 of the largest amplitude for 5000 points.
            assert!((got - expected).abs() <= 1e-10 * a0, "k = {k}: amplitude {got}, expected {expected}");
        }
        // Orthogonality on the grid: the mean square over a period is Σ A²/2 exactly.
        let mean_square = h[..n].iter().map(|x| x * x).sum::<f64>() / n as f64;
        assert!((mean_square / variance - 1.0).abs() < 1e-10, "{mean_square} vs {variance}");
        if waviness == 2.0 {
            // ∫ G_d dn = G_d(n₀) n₀² (1/n_lo − 1/n_hi) to within the grid's rectangle rule.
            let integral = gd0 * 0.01 * (1.0 / 0.011 - 1.0 / 2.83);
            assert!((variance / integral - 1.0).abs() < 0.1, "{variance} vs {integral}");
        }
    }
}

#[test]
fn classes_and_boundaries_are_iso_values() {
    let means: Vec<f64> = RoadClass::ALL.iter().map(|c| c.geometric_mean_m3() * 1e6).collect();
    assert_eq!(means, [16.0, 64.0, 256.0, 1024.0, 4096.0, 16384.0, 65536.0, 262144.0]);
    let bounds = [
        ClassBoundary::AB,
        ClassBoundary::BC,
        ClassBoundary::CD,
        ClassBoundary::DE,
        ClassBoundary::EF,
        ClassBoundary::FG,
        ClassBoundary::GH,
    ];
    for (i, b) in bounds.iter().enumerate() {
        // Double the smoother class, half the rougher one.
        assert_eq!(b.value_m3(), 2.0 * RoadClass::ALL[i].geometric_mean_m3());
        assert_eq!(b.value_m3(), 0.5 * RoadClass::ALL[i + 1].geometric_mean_m3());
    }
    assert_eq!(RoadProfileConfig::default().roughness.displacement_psd_at_n0_m3(), 32e-6);
}

fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

#[test]
fn profile_is_seeded_and_spacing_independent() {
    let base = RoadProfileConfig { seed: 42, ..Default::default() };
    let a = base.generate().unwrap();
    let b = base.generate().unwrap();
    let bits = |r: &RoadProfile| r.elevation_m().iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a), bits(&b));
    let other = RoadProfileConfig { seed: 43, ..base }.generate().unwrap();
    let diff: Vec<f64> = a.elevation_m().iter().zip(other.elevation_m()).map(|(x, y)| x - y).collect();
    // Independent realisations differ by √2 · rms on average.
    assert!(rms(&diff) > rms(a.elevation_m()), "seeds 42 and 43 too alike");

    // Halving the spacing samples the same function: common points agree to rounding and the
    // coarse profile's Hermite interpolant meets the fine samples within spacing⁴/384·max|h⁗|,
    // with max|h⁗| ≤ Σ A_k (2π n_k)⁴.
    let fine = RoadProfileConfig { spacing_m: 0.025, ..base }.generate().unwrap();
    let scale = rms(a.elevation_m());
    for (i, &x) in a.elevation_m().iter().enumerate() {
        assert!((x - fine.elevation_m()[2 * i]).abs() < 1e-12 * scale.max(1e-3), "sample {i}");
    }
    let dn = a.harmonic_spacing_cycles_per_m();
    let h4: f64 = (1..=(2.83 / dn) as usize)
        .map(|k| k as f64 * dn)
        .map(|n| (2.0 * a.displacement_psd_m3(n) * dn).sqrt() * (2.0 * PI * n).powi(4))
        .sum();
    let bound = base.spacing_m.powi(4) / 384.0 * h4;
    let mut worst = 0.0_f64;
    for i in 0..a.elevation_m().len() - 1 {
        let (h, _) = a.elevation_and_slope_at((i as f64 + 0.5) * base.spacing_m).unwrap();
        worst = worst.max((h - fine.elevation_m()[2 * i + 1]).abs());
    }
    eprintln!("Hermite midpoint error {worst:.3e} m, bound {bound:.3e} m, profile rms {scale:.3e} m");
    assert!(worst <= bound, "interpolation error {worst} > bound {bound}");
}

#[test]
fn time_history_psd_scales_with_speed() {
    let road = RoadProfileConfig { length_m: 2000.0, seed: 3, ..Default::default() }.generate().unwrap();
    let (low, high) = road.band_cycles_per_m();
    let dt = 0.002;
    for kmh in [50.0, 140.0] {
        let v = kmh / 3.6;
        let input = road.to_time(v, dt).unwrap();
        let z = &input.displacement_m;
        let e = welch_errors(z, dt, 1024, low * v, high * v, |f| road.time_psd_m2_per_hz(f, v));
        check_db_errors(&format!("time, {kmh} km/h"), &e, welch_sigma_db(z.len(), 1024), CURVATURE_BIAS_DB);
    }
}

#[test]
fn every_speed_reads_the_same_realisation() {
    let road = RoadProfileConfig::default().generate().unwrap();
    let slow = road.to_time(50.0 / 3.6, 0.001).unwrap();
    let fast = road.to_time(100.0 / 3.6, 0.001).unwrap();
    // Sample j at 100 km/h and 2j at 50 km/h are the same point of the road.
    assert_eq!(fast.displacement_m.len(), 9001);
    assert_eq!(slow.displacement_m.len(), 18001);
    for (j, z) in fast.displacement_m.iter().enumerate() {
        assert!((z - slow.displacement_m[2 * j]).abs() < 1e-12, "sample {j}");
        assert!((fast.velocity_m_per_s[j] - 2.0 * slow.velocity_m_per_s[2 * j]).abs() < 1e-9, "sample {j}");
    }
    // When every sample falls on a profile sample, the input is the profile and its exact slope.
    let on_nodes = road.to_time(25.0, 0.002).unwrap();
    for (j, (z, zd)) in on_nodes.displacement_m.iter().zip(&on_nodes.velocity_m_per_s).enumerate() {
        assert!((z - road.elevation_m()[j]).abs() < 1e-12, "sample {j}");
        assert!((zd - 25.0 * road.slope()[j]).abs() < 1e-9, "sample {j}");
    }
}

#[test]
fn velocity_is_the_derivative_of_displacement() {
    let road = RoadProfileConfig::default().generate().unwrap();
    let (v, dt) = (140.0 / 3.6, 2e-4);
    let input = road.to_time(v, dt).unwrap();
    let z = &input.displacement_m;
    let cd: Vec<f64> = (1..z.len() - 1).map(|j| (z[j + 1] - z[j - 1]) / (2.0 * dt)).collect();
    let err: Vec<f64> = cd.iter().zip(&input.velocity_m_per_s[1..]).map(|(a, b)| a - b).collect();
    let rel = rms(&err) / rms(&input.velocity_m_per_s);
    // Central difference of a sinusoid errs by ≤ (ω dt)²/6; the Hermite interpolant's
    // derivative errs by ≤ (√3/216)θ³ relative, θ = 2π n Δx, which the difference sees twice.
    let omega_dt = 2.0 * PI * 2.83 * v * dt;
    let theta = 2.0 * PI * 2.83 * road.spacing_m();
    let tol = omega_dt * omega_dt / 6.0 + 2.0 * 3f64.sqrt() / 216.0 * theta.powi(3);
    eprintln!("velocity vs central difference: rms rel {rel:.2e}, bound {tol:.2e}");
    assert!(rel <= tol, "{rel} > {tol}");
}

#[test]
fn white_noise_band_and_level() {
    let dt = 0.001;
    for (lo, hi) in [(0.0, 20.0), (5.0, 15.0)] {
        let cfg = WhiteNoiseConfig {
            band_low_hz: lo,
            band_high_hz: hi,
            duration_s: 226.0,
            level: NoiseLevel::Rms(0.3),
            seed: 9,
        };
        let w = cfg.build(dt).unwrap();
        assert_eq!(w.samples.len(), 226_000);
        // Deterministic amplitudes: the RMS over the record is exact.
        assert!((rms(&w.samples) / 0.3 - 1.0).abs() < 1e-12);
        // S₀ = rms²/(harmonics·Δf) with harmonics·Δf = bandwidth (+ one bin for a closed band not from DC).
        let bins = if lo == 0.0 { 20.0 * 226.0 } else { 10.0 * 226.0 + 1.0 };
        assert!((w.one_sided_psd - 0.09 / (bins / 226.0)).abs() < 1e-15);

        let m = 4096;
        let psd = rild_dsp::welch_psd(&w.samples, dt, m, m / 2).unwrap();
        let df = psd.frequency_hz[1];
        let e: Vec<f64> = psd
            .frequency_hz
            .iter()
            .zip(&psd.density)
            .filter(|&(&f, _)| f >= (lo + 2.0 * df).max(2.0 * df) && f <= hi - 2.0 * df)
            .map(|(_, &d)| 10.0 * (d / w.one_sided_psd).log10())
            .collect();
        check_db_errors(&format!("white noise {lo}-{hi} Hz"), &e, welch_sigma_db(w.samples.len(), m), 0.0);
        // Outside the band by 4 Welch bins, Hann leakage is below −40 dB of the in-band level.
        // Bins 0–2 are skipped: welch_psd removes each segment's mean before windowing, which
        // adds −mean·w, the Hann main lobe, there.
        let leak = psd
            .frequency_hz
            .iter()
            .zip(&psd.density)
            .filter(|&(&f, _)| f >= hi + 4.0 * df || (lo > 0.0 && f <= lo - 4.0 * df && f >= 3.0 * df))
            .map(|(_, &d)| d / w.one_sided_psd)
            .fold(0.0_f64, f64::max);
        eprintln!("white noise {lo}-{hi} Hz: out-of-band max {:.1} dB", 10.0 * leak.log10());
        assert!(leak < 1e-4, "out-of-band level {leak}");

        // Gaussian marginal: N_eff = 2·B·T independent samples give σ(skew) = √(6/N_eff),
        // σ(kurtosis) = √(24/N_eff); allow 5σ.
        let n_eff = 2.0 * (hi - lo) * 226.0;
        let mean = w.samples.iter().sum::<f64>() / w.samples.len() as f64;
        let m2 = w.samples.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / w.samples.len() as f64;
        let m3 = w.samples.iter().map(|x| (x - mean).powi(3)).sum::<f64>() / w.samples.len() as f64;
        let m4 = w.samples.iter().map(|x| (x - mean).powi(4)).sum::<f64>() / w.samples.len() as f64;
        let (skew, kurt) = (m3 / m2.powf(1.5), m4 / (m2 * m2));
        eprintln!("white noise {lo}-{hi} Hz: skewness {skew:+.3}, kurtosis {kurt:.3}");
        assert!(skew.abs() <= 5.0 * (6.0 / n_eff).sqrt(), "skewness {skew}");
        assert!((kurt - 3.0).abs() <= 5.0 * (24.0 / n_eff).sqrt(), "kurtosis {kurt}");
    }
    // A PSD level gives variance S₀·(harmonics·Δf).
    let cfg = WhiteNoiseConfig {
        band_low_hz: 0.0,
        band_high_hz: 20.0,
        duration_s: 226.0,
        level: NoiseLevel::OneSidedPsd(2.0),
        seed: 1,
    };
    let w = cfg.build(dt).unwrap();
    assert!((rms(&w.samples).powi(2) / 40.0 - 1.0).abs() < 1e-12);
    assert_eq!(w.band_hz, (1.0 / 226.0, 20.0));
    // Seeds.
    let again = cfg.build(dt).unwrap();
    assert!(w.samples.iter().zip(&again.samples).all(|(a, b)| a.to_bits() == b.to_bits()));
    let other = WhiteNoiseConfig { seed: 2, ..cfg }.build(dt).unwrap();
    let diff: Vec<f64> = w.samples.iter().zip(&other.samples).map(|(a, b)| a - b).collect();
    assert!(rms(&diff) > rms(&w.samples));
}

#[test]
fn invalid_inputs_name_parameter_and_value() {
    let road = RoadProfileConfig::default();
    let cases: Vec<(RoadProfileConfig, &str)> = vec![
        (RoadProfileConfig { length_m: -1.0, ..road }, "length_m = -1"),
        (RoadProfileConfig { length_m: f64::NAN, ..road }, "length_m = NaN"),
        (RoadProfileConfig { spacing_m: 0.0, ..road }, "spacing_m = 0"),
        (RoadProfileConfig { spacing_m: 0.2, ..road }, "band_high_cycles_per_m = 2.83"),
        (RoadProfileConfig { band_low_cycles_per_m: 0.0, ..road }, "band_low_cycles_per_m = 0"),
        (RoadProfileConfig { band_high_cycles_per_m: 0.01, ..road }, "band_high_cycles_per_m = 0.01"),
        (RoadProfileConfig { roughness: Roughness::Explicit(-1e-6), ..road }, "roughness = -0.000001"),
        (RoadProfileConfig { waviness: f64::INFINITY, ..road }, "waviness = inf"),
        (
            RoadProfileConfig { band_low_cycles_per_m: 2.001, band_high_cycles_per_m: 2.003, ..road },
            "no harmonic",
        ),
    ];
    for (cfg, needle) in cases {
        let msg = cfg.generate().unwrap_err().to_string();
        assert!(msg.contains(needle), "`{msg}` lacks `{needle}`");
    }
    let profile = road.generate().unwrap();
    for (v, dt, needle) in [
        (0.0, 0.001, "speed_m_per_s = 0"),
        (f64::NAN, 0.001, "speed_m_per_s = NaN"),
        (-10.0, 0.001, "speed_m_per_s = -10"),
        (10.0, -0.001, "dt_s = -0.001"),
        (10.0, 100.0, "dt_s = 100"),
    ] {
        let msg = profile.to_time(v, dt).unwrap_err().to_string();
        assert!(msg.contains(needle), "`{msg}` lacks `{needle}`");
    }
    let msg = profile.elevation_and_slope_at(251.0).unwrap_err().to_string();
    assert!(msg.contains("distance_m = 251"), "{msg}");

    let noise = WhiteNoiseConfig {
        band_low_hz: 0.0,
        band_high_hz: 20.0,
        duration_s: 226.0,
        level: NoiseLevel::Rms(1.0),
        seed: 0,
    };
    for (cfg, dt, needle) in [
        (WhiteNoiseConfig { duration_s: -5.0, ..noise }, 0.001, "duration_s = -5"),
        (WhiteNoiseConfig { band_low_hz: -1.0, ..noise }, 0.001, "band_low_hz = -1"),
        (WhiteNoiseConfig { band_high_hz: 600.0, ..noise }, 0.001, "band_high_hz = 600"),
        (WhiteNoiseConfig { band_high_hz: f64::NAN, ..noise }, 0.001, "band_high_hz = NaN"),
        (WhiteNoiseConfig { level: NoiseLevel::Rms(f64::NAN), ..noise }, 0.001, "level.rms = NaN"),
        (
            WhiteNoiseConfig { level: NoiseLevel::OneSidedPsd(-1.0), ..noise },
            0.001,
            "level.one_sided_psd = -1",
        ),
        (noise, 0.0, "dt_s = 0"),
    ] {
        let msg = cfg.build(dt).unwrap_err().to_string();
        assert!(msg.contains(needle), "`{msg}` lacks `{needle}`");
    }
}
