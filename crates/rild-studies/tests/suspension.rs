//! The suspension study's numerics against independent references: the quarter-car loop
//! against the rild-rths numerical loop, the two-mass transfer against the frequency-domain
//! solver, H1 of a time run against the exact transmissibility, the drive's distance against
//! its closed form, and the scenario's validation. Short records keep these fast in debug.

use rild_control::CfbConfig;
use rild_rths::channel::Channel;
use rild_rths::element::IdealActuator;
use rild_rths::fixed_step::{FixedStepLoop, Outcome};
use rild_rths::interlock::Limits;
use rild_rths::numerical::NumericalLoop;
use rild_structures::{NoiseLevel, Scheme, WhiteNoiseConfig};
use rild_studies::suspension::frequency::{
    LinearLaw, exact_grid, exact_transmissibility, force_gains, two_mass_transfer,
};
use rild_studies::suspension::simulate::{RoadRecord, simulate};
use rild_studies::suspension::{Controller, Kind, Suspension, SuspensionScenario, Vehicle, drive, force_law};
use rild_study_kit::{Scenario as _, Study as _};

fn white(duration_s: f64, dt_s: f64) -> RoadRecord {
    let noise = WhiteNoiseConfig {
        band_low_hz: 0.0,
        band_high_hz: 20.0,
        duration_s,
        level: NoiseLevel::Rms(0.005),
        seed: 5,
    }
    .build(dt_s)
    .unwrap();
    RoadRecord::periodic_from_displacement(dt_s, noise.samples)
}

fn scenario() -> SuspensionScenario {
    SuspensionScenario::load(&Suspension::default_scenario()).unwrap()
}

/// For a law that reads only the deflection (CFB), the study's loop and `NumericalLoop` with an
/// `IdealActuator` are the same coupling on the same ZOH integrator: they agree to rounding
/// (1e-9 of the peak, allowing for a different summation order).
#[test]
fn quarter_car_loop_matches_the_numerical_loop() {
    let s = scenario();
    let v = Vehicle::load("quarter-car").unwrap();
    let road = white(5.0, s.dt_s);
    let cfb = Controller { name: "cfb".into(), kind: Kind::Cfb, semi_active: false };
    let mut law = force_law(&s, &v, &cfb).unwrap();
    let ours = simulate(&v.structure, &v.parameters(), &road, &mut law).unwrap();

    let controller = CfbConfig {
        loss_factor: s.loss_factor,
        stiffness_n_per_m: v.car.suspension_stiffness_n_per_m,
        frequency_hz: v.modal_frequencies_hz()[0],
        clip_to_dissipative: false,
    }
    .build::<f64>(s.dt_s)
    .unwrap();
    let structure = rild_rths::controlled::ControlledStructure::new(
        &v.structure,
        Scheme::Zoh,
        s.dt_s,
        vec![(0, IdealActuator::new(controller))],
    )
    .unwrap();
    let mut reference = NumericalLoop::new(structure, Limits::OFF, road.len());
    assert_eq!(reference.run(&road.held_acceleration_m_per_s2, |_| {}), Outcome::Completed);
    let rec = reference.recorder();
    let qs = rec.column(Channel::Displacement(0)).unwrap();
    let qu = rec.column(Channel::Displacement(1)).unwrap();
    let force = rec.column(Channel::ElementForce(0)).unwrap();
    let peak = ours.deflection_m.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let peak_force = ours.force_n.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    for k in 0..road.len() {
        assert!((ours.deflection_m[k] - (qs[k] - qu[k])).abs() < 1e-9 * peak, "deflection at {k}");
        assert!((ours.force_n[k] - force[k]).abs() < 1e-9 * peak_force, "force at {k}");
    }
}

/// The two-mass transfer (Cramer's rule) equals the frequency-domain solver of rild-structures
/// for every link law, to 1e-9 relative: two independent solutions of the same equations.
#[test]
fn two_mass_transfer_matches_the_frequency_domain_solver() {
    let v = Vehicle::load("quarter-car").unwrap();
    let f: Vec<f64> = (1..=200).map(|k| 0.1 * f64::from(k)).collect();
    let w1 = v.modes.frequencies_rad_s[0];
    for law in [LinearLaw::Passive, LinearLaw::IdealRild, LinearLaw::Cfb { filter_frequency_rad_s: w1 }] {
        let solver = exact_transmissibility(&v.structure, &v.car, 0.0, law, 0.6, &f).unwrap();
        for (i, fi) in f.iter().enumerate() {
            let w = std::f64::consts::TAU * fi;
            let (zs, zu) = two_mass_transfer(&v.car, 0.0, w, force_gains(&v.car, &v.modes, law, 0.6, w));
            assert!((zs.norm() - solver.z_s[i]).abs() < 1e-9 * solver.z_s[i], "{law:?} z_s at {fi} Hz");
            assert!((zu.norm() - solver.z_u[i]).abs() < 1e-9 * solver.z_u[i], "{law:?} z_u at {fi} Hz");
        }
    }
}

/// MCFB with α = β = 1 is ideal RILD whenever each mode responds at its own frequency
/// (docs/theory.md §8): for the motion `q = φⱼ` at `ωⱼ` the MCFB force of the frequency-domain
/// gains equals `i η k_s (φ_sj − φ_uj)` to rounding (1e-12 relative).
#[test]
fn mcfb_is_ideal_rild_for_each_mode_at_its_own_frequency() {
    let v = Vehicle::load("quarter-car").unwrap();
    let mcfb = LinearLaw::Mcfb { first_mode_weight: 1.0, second_mode_weight: 1.0 };
    for j in 0..2 {
        let w = v.modes.frequencies_rad_s[j];
        let [ps, pu] = v.modes.mode_shapes[j];
        let [fs, fu, _] = force_gains(&v.car, &v.modes, mcfb, 0.6, w);
        let force = fs * ps + fu * pu;
        let ideal = num_complex::Complex::new(0.0, 0.6 * v.car.suspension_stiffness_n_per_m * (ps - pu));
        assert!((force - ideal).norm() < 1e-12 * ideal.norm(), "mode {j}: {force} vs {ideal}");
    }
}

/// H1 of a 98 s white-noise run of the discrete MCFB against the exact (continuous) MCFB
/// transmissibility: within 6 % from 0.5 to 15 Hz. The gap allowed covers the H1 random error
/// (23 averages, about 1/√(2·23) ≈ 15 % per bin for γ² → 1, much less here since the system
/// is linear and noiseless), the one-step force lag (0.04 rad at wheel hop) and the discrete
/// all-pass away from its pre-warping frequencies.
#[test]
fn h1_of_mcfb_matches_its_exact_transmissibility() {
    let v = Vehicle::load("quarter-car").unwrap();
    let s = scenario();
    let road = white(98.304, s.dt_s);
    let mcfb = Controller { name: "mcfb".into(), kind: Kind::Mcfb, semi_active: false };
    let mut law = force_law(&s, &v, &mcfb).unwrap();
    let r = simulate(&v.structure, &v.parameters(), &road, &mut law).unwrap();
    let seg = 8192;
    let zs = rild_dsp::welch_h1(&r.road_m, &r.sprung_m, s.dt_s, seg, seg / 2).unwrap();
    let zu = rild_dsp::welch_h1(&r.road_m, &r.unsprung_m, s.dt_s, seg, seg / 2).unwrap();
    let bins: Vec<usize> = (1..seg / 2).filter(|k| (0.5..=15.0).contains(&zs.frequency_hz[*k])).collect();
    let f: Vec<f64> = bins.iter().map(|k| zs.frequency_hz[*k]).collect();
    let mcfb_law = LinearLaw::Mcfb { first_mode_weight: 1.0, second_mode_weight: 1.0 };
    let exact = exact_transmissibility(&v.structure, &v.car, 0.0, mcfb_law, s.loss_factor, &f).unwrap();
    for (i, k) in bins.iter().enumerate() {
        let (a, b) = (zs.transfer[*k].norm(), zu.transfer[*k].norm());
        assert!((a / exact.z_s[i] - 1.0).abs() < 0.06, "z_s at {} Hz: {a} vs {}", f[i], exact.z_s[i]);
        assert!((b / exact.z_u[i] - 1.0).abs() < 0.06, "z_u at {} Hz: {b} vs {}", f[i], exact.z_u[i]);
    }
}

/// The road velocity of the white-noise record is the spectral derivative: exact for a
/// periodic band-limited signal (1e-9 of the amplitude for a sinusoid on a bin).
#[test]
fn periodic_velocity_is_exact() {
    let dt = 0.001;
    let n = 4000;
    let f = 5.0; // 20 periods in 4 s
    let w = std::f64::consts::TAU * f;
    let x: Vec<f64> = (0..n).map(|k| (w * k as f64 * dt).sin()).collect();
    let r = RoadRecord::periodic_from_displacement(dt, x);
    for k in 0..n {
        assert!((r.velocity_m_per_s[k] - w * (w * k as f64 * dt).cos()).abs() < 1e-9 * w);
    }
}

/// The stop-and-go distance is the integral of the trapezoidal speed profile.
#[test]
fn stop_and_go_distance_is_exact() {
    let s = scenario();
    let a = &s.adaptive;
    let d = drive::stop_and_go(a, 0.01).unwrap();
    let top = a.top_speed_kmh / 3.6;
    let exact = a.cycles as f64 * top * (0.5 * a.accelerate_s + a.cruise_s + 0.5 * a.brake_s);
    assert!((d.distance_m - exact).abs() < 1e-6 * exact, "{} vs {exact}", d.distance_m);
    assert_eq!(d.class_index.last().copied(), Some(a.classes.len() - 1));
}

/// Bad values are refused naming the field; the shipped scenario is valid.
#[test]
fn scenario_validation_names_the_field() {
    let s = scenario();
    let bad = SuspensionScenario { dt_s: -1.0, ..s.clone() };
    assert!(bad.validate().unwrap_err().to_string().contains("dt_s"));
    let bad = SuspensionScenario { speeds_kmh: vec![100.0, f64::NAN], ..s.clone() };
    assert!(bad.validate().unwrap_err().to_string().contains("speeds_kmh[1]"));
    let mut bad = s.clone();
    bad.criterion.iterations = 4_000_000_000;
    let err = bad.validate().unwrap_err().to_string();
    assert!(err.contains("criterion.iterations = 4000000000") && err.contains("at most 2100"), "{err}");
    let mut bad = s;
    bad.transmissibility.segment_samples = 4;
    assert!(bad.validate().unwrap_err().to_string().contains("transmissibility.segment_samples"));
    let Err(e) = Vehicle::load("base-isolated-5story") else { panic!("a building is not a quarter car") };
    assert!(e.to_string().contains("QuarterCar"), "{e}");
}

/// Maximum of `y` within an octave of `f0` on the grid `f`, and whether it lies inside (a
/// resonance) rather than on the octave's edge.
fn peak_near(f: &[f64], y: &[f64], f0: f64) -> (f64, bool) {
    let inside: Vec<f64> =
        f.iter().zip(y).filter(|(f, _)| (0.5 * f0..=2.0 * f0).contains(*f)).map(|(_, y)| *y).collect();
    let (k, max) = inside.iter().enumerate().fold((0, 0.0), |b, (k, &v)| if v > b.1 { (k, v) } else { b });
    (max, k > 0 && k + 1 < inside.len())
}

/// The study's H1 setting resolves the sharpest linear peaks: for the passive car (body bounce
/// of half-power width 0.23 Hz) and the active skyhook at the source's gain, the H1 of a
/// white-noise time run has its `z_s`, `z_u`, `A_s`, `A_u` peaks at both modes within 3 % of
/// the exact curve's peaks (issue 32 item d). Only resonances count: where the exact maximum
/// within the octave is on its edge (`A_u` near body bounce) there is no peak to resolve. The skyhook case also checks the exact skyhook
/// formula (its road term) against an independent time-domain run. 0.7 s in debug.
#[test]
fn h1_at_the_study_resolution_finds_the_exact_peaks() {
    use rild_control::SkyhookConfig;
    use rild_studies::suspension::laws::Law;
    use rild_studies::suspension::simulate::{ForceLaw, Realisation, Sensing};
    let v = Vehicle::load("quarter-car").unwrap();
    let s = scenario();
    let seg = s.transmissibility.segment_samples;
    // The study's record length: the leakage bias of H1 also depends on the number of averages.
    let road = white(s.white_noise.duration_s, s.dt_s);
    let sky = 1650.0;
    let skyhook = || ForceLaw {
        controller: Some(Law::Fixed(Box::new(
            SkyhookConfig { damping_n_s_per_m: sky, clip_to_dissipative: false }
                .build::<f64>(s.dt_s)
                .unwrap(),
        ))),
        realisation: Realisation::Ideal,
        sensing: Sensing::TrueStates,
    };
    let grid = exact_grid((0.2, 20.0));
    let [f1, f2] = v.modal_frequencies_hz();
    let mut misses = Vec::new();
    for (name, law, mut force) in [
        ("passive", LinearLaw::Passive, ForceLaw::passive()),
        ("skyhook", LinearLaw::Skyhook { damping_n_s_per_m: sky }, skyhook()),
    ] {
        let r = simulate(&v.structure, &v.parameters(), &road, &mut force).unwrap();
        let exact =
            exact_transmissibility(&v.structure, &v.car, v.tire_damping_n_s_per_m, law, 0.6, &grid).unwrap();
        {
            for (q, y, ex) in [
                ("z_s", &r.sprung_m, &exact.z_s),
                ("z_u", &r.unsprung_m, &exact.z_u),
                ("A_s", &r.sprung_accel_m_per_s2, &exact.a_s),
                ("A_u", &r.unsprung_accel_m_per_s2, &exact.a_u),
            ] {
                let e = rild_dsp::welch_h1(&r.road_m, y, s.dt_s, seg, seg / 2).unwrap();
                let mag: Vec<f64> = e.transfer.iter().map(|z| z.norm()).collect();
                for f0 in [f1, f2] {
                    let ((h, _), (x, resonance)) =
                        (peak_near(&e.frequency_hz, &mag, f0), peak_near(&grid, ex, f0));
                    if !resonance {
                        continue;
                    }
                    let line = format!(
                        "{name} seg {seg} {q} near {f0:.2} Hz: H1 {h:.4} exact {x:.4} error {:+.2} %",
                        100.0 * (h / x - 1.0)
                    );
                    println!("{line}");
                    if (h / x - 1.0).abs() >= 0.03 {
                        misses.push(line);
                    }
                }
            }
        }
    }
    assert!(misses.is_empty(), "{misses:#?}");
}
