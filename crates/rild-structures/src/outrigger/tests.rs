use std::fmt::Write as _;
use std::path::Path;

use faer::Mat;

use super::*;

fn building() -> OutriggerBuilding {
    OutriggerBuilding::load("tall-building-200m").unwrap()
}

#[test]
fn the_fixture_loads_and_a_bad_field_is_named_with_its_value() {
    let b = building();
    assert_eq!((b.outrigger_node, b.floor_heights_m().len()), (20, 50));
    assert!((b.column_stiffness_n_per_m() - 2.5e8).abs() < 1e-3);
    let mut file = b.file.clone();
    file.outrigger_height_m = 95.0;
    let e = OutriggerBuilding::new(file, Path::new("x.ron")).unwrap_err().to_string();
    assert!(e.contains("x.ron") && e.contains("outrigger_height_m") && e.contains("95"), "{e}");
    let mut file = b.file.clone();
    file.elements = 0;
    let e = OutriggerBuilding::new(file, Path::new("x.ron")).unwrap_err().to_string();
    assert!(e.contains("`elements` = 0"), "{e}");
    let mut file = b.file.clone();
    file.breadth_m = f64::NAN;
    let e = OutriggerBuilding::new(file, Path::new("x.ron")).unwrap_err().to_string();
    assert!(e.contains("breadth_m") && e.contains("NaN"), "{e}");
    let text = std::fs::read_to_string(outrigger_fixtures_dir().join("tall-building-200m.ron")).unwrap();
    let unknown = text.replace("breadth_m:", "width_m:");
    let e = ron::from_str::<OutriggerBuildingFile>(&unknown).unwrap_err().to_string();
    assert!(e.contains("width_m"), "{e}");
    let e = b.with_outrigger_at(81.0, "heights[2]").unwrap_err().to_string();
    assert!(e.contains("heights[2]") && e.contains("81"), "{e}");
}

/// The SDOF of primary stiffness `k0` with a spring `k1` in series with the device.
fn sdof(k0: f64, k1: f64) -> SeriesDeviceModel {
    SeriesDeviceModel::new(
        Mat::from_fn(1, 1, |_, _| 2.0e6),
        Mat::from_fn(1, 1, |_, _| k0),
        vec![1.0],
        1.0,
        k1,
    )
    .unwrap()
}

#[test]
fn the_rild_peak_of_a_spring_and_device_in_series_is_the_closed_form() {
    // η(g) = k1² g / (k0 k1² + (k0 + k1) g²) peaks at g = k1 √(k0/(k0+k1)) with
    // η_max = k1 / (2√(k0(k0+k1))), ζ = η/2. The search stops at 1e-6 in ln g, so the peak
    // value is exact to ~1e-12 and the argument to 1e-6: tolerances 1e-9 and 1e-5.
    for (k0, k1) in [(1.0e7, 2.0e6), (3.0e6, 3.0e7)] {
        let model = sdof(k0, k1);
        let (g, zeta) =
            maximise_over_log(1e3, 1e10, 61, |g| model.rild_modes(g, 1).map(|m| m[0].damping_ratio)).unwrap();
        let eta_max = k1 / (2.0 * (k0 * (k0 + k1)).sqrt());
        assert!((2.0 * zeta / eta_max - 1.0).abs() < 1e-9, "{zeta} vs {eta_max}");
        assert!((g / (k1 * (k0 / (k0 + k1)).sqrt()) - 1.0).abs() < 1e-5, "{g}");
    }
}

#[test]
fn bare_and_locked_frequencies_bracket_the_damped_one() {
    let b = building();
    let model = b.series_model().unwrap();
    let bare = model.undamped_frequencies_hz(false).unwrap()[0];
    let locked = model.undamped_frequencies_hz(true).unwrap()[0];
    let exact = CANTILEVER_BETA_L[0].powi(2) * (1.226e13_f64 / (6.0e4 * 200.0_f64.powi(4))).sqrt()
        / std::f64::consts::TAU;
    assert!((bare / exact - 1.0).abs() < 1e-4, "{bare} vs {exact}");
    assert!(locked > bare * 1.01, "{locked}");
    for c in [1e6, 1e7, 1e8] {
        let f = model.viscous_modes(c, 1).unwrap()[0].frequency_hz;
        assert!(f > bare && f < locked, "c = {c}: {f}");
    }
}

#[test]
fn the_viscous_modes_are_poles_of_the_direct_frequency_response() {
    // The state space (junction as a state) and the receptance (junction eliminated, solved
    // densely at s) are two assemblies of one model: each state-space eigenvalue must be a
    // pole of the receptance, |H(λ(1+ε))| growing as 1/ε. Between ε = 1e-3 and 1e-5 the ratio
    // is 100 up to the Laurent series' O(ε) term (~1e-3) and the eigenvalue's absolute accuracy
    // (‖A‖·1e-16 ≈ 1e-8 rad/s against ε|λ| ≈ 1e-5 rad/s, ~1e-3): 1 %. A λ off by 1e-4 of itself
    // would move the ratio tenfold. (At ε = 1e-7 the rounding of λ alone exceeds 0.1 %.)
    let b = building();
    let model = b.series_model().unwrap();
    let n = model.dof_count();
    let mut tip = vec![0.0; n];
    tip[n - 2] = 1.0;
    for c in [3e6, 8e7, 2e9] {
        for lambda in model.viscous_eigenvalues(c, 3).unwrap() {
            let h = |eps: f64| model.viscous_receptance(c, lambda * (1.0 + eps), &tip, &tip).norm();
            let ratio = h(1e-5) / h(1e-3);
            assert!((ratio / 100.0 - 1.0).abs() < 1e-2, "c = {c:e}, λ = {lambda}: ratio {ratio}");
        }
    }
}

#[test]
fn the_viscous_first_mode_damping_is_the_half_power_width_of_the_direct_response() {
    // Tip force, tip displacement, at the first mode's optimal c (ζ₁ ≈ 14 %). The half-power
    // frequencies of a viscous SDOF satisfy r = (ω₂² − ω₁²)/(ω₁² + ω₂²) = 2ζ√(1−ζ²)/(1−2ζ²)
    // exactly, so ζ² = (1 − 1/√(1+r²))/2. The device's damping is frequency dependent across
    // the ±14 % band and the junction's real pole and mode 2 add to the response: 5 %.
    let b = building();
    let model = b.series_model().unwrap();
    let (c, zeta) =
        maximise_over_log(1e5, 1e10, 41, |c| model.viscous_modes(c, 1).map(|m| m[0].damping_ratio)).unwrap();
    let n = model.dof_count();
    let mut tip = vec![0.0; n];
    tip[n - 2] = 1.0;
    let f0 = model.viscous_modes(c, 1).unwrap()[0].frequency_hz;
    let grid: Vec<f64> =
        (0..8001).map(|i| std::f64::consts::TAU * f0 * (0.5 + 1.0 * f64::from(i) / 8000.0)).collect();
    let amp: Vec<f64> = grid
        .iter()
        .map(|&w| model.viscous_receptance(c, num_complex::Complex::new(0.0, w), &tip, &tip).norm())
        .collect();
    let (peak_i, peak) = amp.iter().enumerate().fold((0, 0.0), |b, (i, &a)| if a > b.1 { (i, a) } else { b });
    let level = peak / 2.0_f64.sqrt();
    let cross = |mut range: Box<dyn Iterator<Item = usize>>| {
        let i = range.find(|&i| amp[i] < level).unwrap();
        let j = if i > peak_i { i - 1 } else { i + 1 };
        grid[i] + (level - amp[i]) * (grid[j] - grid[i]) / (amp[j] - amp[i])
    };
    let lo = cross(Box::new((0..peak_i).rev()));
    let hi = cross(Box::new(peak_i..grid.len()));
    let r = (hi * hi - lo * lo) / (hi * hi + lo * lo);
    let zeta_hp = ((1.0 - 1.0 / (1.0 + r * r).sqrt()) / 2.0).sqrt();
    assert!(zeta > 0.05, "{zeta}");
    assert!((zeta_hp / zeta - 1.0).abs() < 0.05, "half-power {zeta_hp} vs eigen {zeta} at c = {c:e}");
}

#[test]
#[ignore = "prints the optimum table"]
fn print_optimum_table() {
    let b = building();
    for frac in [0.4, 0.7, 1.0] {
        let at = b.with_outrigger_at(frac * 200.0, "h").unwrap();
        let m = at.series_model().unwrap();
        let locked = m.undamped_frequencies_hz(true).unwrap()[0];
        let bare = m.undamped_frequencies_hz(false).unwrap()[0];
        let mut line = format!("h_o/H {frac}: bare {bare:.4} Hz locked {locked:.4} Hz |");
        for mode in 0..3 {
            let (c, zv) =
                maximise_over_log(1e5, 1e11, 31, |c| m.viscous_modes(c, 3).map(|z| z[mode].damping_ratio))
                    .unwrap();
            let (g, zr) =
                maximise_over_log(1e5, 1e11, 31, |g| m.rild_modes(g, 3).map(|z| z[mode].damping_ratio))
                    .unwrap();
            write!(
                line,
                " mode {}: viscous c {c:.3e} zeta {:.2}% ; rild g {g:.3e} zeta {:.2}% |",
                mode + 1,
                100.0 * zv,
                100.0 * zr
            )
            .unwrap();
        }
        println!("{line}");
    }
}
