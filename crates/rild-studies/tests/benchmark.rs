//! The RTHS benchmark scenario: converters, noise, the sample controller's discretisation,
//! J1–J9, and short closed-loop runs (the structures are in `benchmark_structures.rs`).
//! Full-length runs and the 4 × 21 sweep belong to `cargo xtask rths benchmark`.

use std::f64::consts::PI;
use std::path::Path;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use rild_devices::BenchmarkPlantConfig;
use rild_dsp::{Complex, Process};
use rild_rths::channel::Channel;
use rild_rths::compensator::CompensatorInput;
use rild_rths::interlock::Limit;
use rild_studies::benchmark::cases::{BuildingCase, el_centro};
use rild_studies::benchmark::controller::{
    ControllerKind, FIT_BAND_HZ, SAMPLE_KI_PER_S, SAMPLE_KP, SAMPLE_LEAD_DENOMINATOR, SAMPLE_LEAD_NUMERATOR,
    SampleController, fit_inverse, plant_response,
};
use rild_studies::benchmark::criteria::{EvaluationSignals, evaluate, tracking_lag_samples};
use rild_studies::benchmark::problem::DT_S;
use rild_studies::benchmark::problem::Problem;
use rild_studies::benchmark::signals::{BandLimitedWhiteNoise, CONVERTER_STEP, Converter};
use rild_studies::benchmark::simulation::{EL_CENTRO_SCALE, LoopSettings, run};

fn case(n: usize) -> BuildingCase {
    BuildingCase::standard().unwrap().into_iter().find(|c| c.number == n).unwrap()
}

fn problem(n: usize, duration_s: Option<f64>) -> Problem {
    Problem::new(case(n), &el_centro().unwrap(), EL_CENTRO_SCALE, duration_s).unwrap()
}

#[test]
fn converter_quantises_then_saturates_exactly() {
    let q = CONVERTER_STEP;
    assert_eq!(q, 2f64.powi(-18));
    let mut c = Converter::benchmark();
    // Exact multiples of the step pass unchanged; halves round away from zero (MATLAB round);
    // everything is bit-exact because q is a power of two.
    for (x, want) in [
        (0.0, 0.0),
        (5.0 * q, 5.0 * q),
        (2.4 * q, 2.0 * q),
        (2.5 * q, 3.0 * q),
        (-2.5 * q, -3.0 * q),
        (1e-3, 262.0 * q),
        (3.8, 996_147.0 * q),
        (3.9, 3.8),
        (-1e6, -3.8),
    ] {
        assert_eq!(c.process(x), want, "x = {x}");
    }
    // Quantising first, saturating second: 3.8 is not a multiple of 2⁻¹⁸ (3.8 itself rounds
    // down to 996147·q), so a value that rounds above it is clipped to exactly 3.8.
    assert_eq!(c.process(3.8 + 0.4 * q), 3.8);
    assert!(Converter::new(0.0, 1.0).unwrap_err().to_string().contains("converter.step"));
}

#[test]
fn noise_has_the_stated_variance_and_is_held() {
    let power = 1.16e-3;
    let hold = 2e-4;
    // Benchmark rate: each 4096 Hz sample reads hold interval ⌊k·Δt/0.2 ms⌋, so the values are
    // exactly the ChaCha8 stream's draws at those indices, skipped draws discarded.
    let mut noise = BandLimitedWhiteNoise::new(power, hold, DT_S, 42).unwrap();
    let mut stream = ChaCha8Rng::seed_from_u64(42);
    let draws: Vec<f64> = (0..130_000).map(|_| stream.sample::<f64, _>(StandardNormal)).collect();
    let sd = (power / hold).sqrt();
    assert!((sd - 5.8_f64.sqrt()).abs() < 1e-12);
    let n = 100_000_u32;
    let mut sum_sq = 0.0;
    for k in 0..n {
        let v = noise.process(0.0);
        let j = (f64::from(k) * DT_S / hold + 1e-9).floor() as usize;
        assert_eq!(v, sd * draws[j], "sample {k}");
        sum_sq += v * v;
    }
    // Every loop sample holds a different draw (Δt > hold), so n independent values: the
    // variance estimate has relative standard deviation sqrt(2/n) = 0.45 %; 2 % is 4.5σ.
    let variance = sum_sq / f64::from(n);
    assert!((variance / (power / hold) - 1.0).abs() < 0.02, "variance {variance}");
    // Displacement noise RMS is the quoted 0.018 mm.
    assert!(((6.25e-14_f64 / hold).sqrt() - 1.768e-5).abs() < 1e-8);

    // Faster loop (4 samples per hold): values come in runs of exactly four.
    let mut fast = BandLimitedWhiteNoise::new(power, hold, hold / 4.0, 9).unwrap();
    let v: Vec<f64> = (0..4000).map(|_| fast.process(1.0)).collect();
    for chunk in v.chunks(4) {
        assert!(chunk.iter().all(|x| *x == chunk[0]));
    }
    assert!(v.chunks(4).zip(v.chunks(4).skip(1)).all(|(a, b)| a[0] != b[0]));
    assert!(v.iter().all(|x| (x - 1.0).abs() < 10.0 * sd), "offset added to the signal");
}

/// Steady-state response of a compensator to `sin(ωt)` on the target (measured = 0), by
/// projection over whole periods of an integer number of samples.
fn measured_response(mut c: SampleController, samples_per_period: usize) -> Complex<f64> {
    let w = 2.0 * PI / (samples_per_period as f64 * DT_S);
    let settle = 4096;
    let periods = 8;
    let (mut re, mut im) = (0.0, 0.0);
    for k in 0..settle + periods * samples_per_period {
        let t = k as f64 * DT_S;
        let u = c.process(CompensatorInput { target_m: (w * t).sin(), ..Default::default() });
        if k >= settle {
            re += u * (w * t).sin();
            im += u * (w * t).cos();
        }
    }
    let n = (periods * samples_per_period) as f64;
    Complex::new(2.0 * re / n, 2.0 * im / n)
}

#[test]
fn sample_controller_is_the_tustin_image_of_its_continuous_design() {
    let continuous = |w: f64| {
        let s = Complex::new(0.0, w);
        let lead = (s * SAMPLE_LEAD_NUMERATOR[0] + SAMPLE_LEAD_NUMERATOR[1])
            / (s * SAMPLE_LEAD_DENOMINATOR[0] + SAMPLE_LEAD_DENOMINATOR[1]);
        (Complex::from(SAMPLE_KP) + Complex::from(SAMPLE_KI_PER_S) / s) * lead
    };
    for samples_per_period in [4096, 512, 64, 32] {
        let f = 1.0 / (samples_per_period as f64 * DT_S);
        let w = 2.0 * PI * f;
        let got = measured_response(SampleController::new(DT_S).unwrap(), samples_per_period);
        // Tustin maps the analogue frequency ω_a = (2/Δt)·tan(ωΔt/2) onto ω exactly; the
        // projection over whole periods is exact to rounding, and the lead's transient
        // (pole 8570 rad/s) has decayed by e^-8570 within the 1 s settling time.
        let wa = 2.0 / DT_S * (w * DT_S / 2.0).tan();
        let want = continuous(wa);
        assert!((got - want).norm() < 1e-9 * want.norm(), "{f} Hz: {got} vs {want}");
        // Against the unwarped design the difference is the warping itself, O((ωΔt)²/12).
        let rel = (got - continuous(w)).norm() / continuous(w).norm();
        // Each first-order factor has |d ln H/d ln ω| ≤ 1, so the product moves by at most
        // twice the relative frequency shift (ωΔt)²/12 (plus second-order terms).
        let bound = 2.1 * (w * DT_S).powi(2) / 12.0;
        assert!(rel < bound.max(1e-9), "{f} Hz: unwarped difference {rel} above {bound}");
    }
}

#[test]
fn criteria_on_synthetic_signals() {
    let n = 20_000;
    let y: Vec<f64> = (0..n)
        .map(|k| {
            let t = k as f64 * DT_S;
            (2.0 * PI * 1.7 * t).sin() + 0.3 * (2.0 * PI * 6.1 * t).sin()
        })
        .collect();
    // Measured trails the command by 7 samples: J1 = 7Δt exactly.
    let delayed: Vec<f64> = (0..n).map(|k| if k >= 7 { y[k - 7] } else { 0.0 }).collect();
    assert_eq!(tracking_lag_samples(&delayed, &y, 49), 7);
    // Measured 10 % too large: J2 = J3 = 10 %; floors with 5 % and −20 % errors.
    let big: Vec<f64> = y.iter().map(|v| 1.1 * v).collect();
    let r2: Vec<f64> = y.iter().map(|v| 2.0 * v).collect();
    let x2: Vec<f64> = r2.iter().map(|v| 1.05 * v).collect();
    let x3: Vec<f64> = y.iter().map(|v| 0.8 * v).collect();
    let c = evaluate(&EvaluationSignals {
        target_m: &y,
        measured_m: &big,
        substructure_floors_m: [&x2, &x3],
        reference_floors_m: [&y, &r2, &y],
        dt_s: DT_S,
    });
    let want = [0.0, 10.0, 10.0, 10.0, 10.0, 5.0, 20.0, 5.0, 20.0];
    for (i, (got, want)) in c.values().iter().zip(want).enumerate() {
        assert!((got - want).abs() < 1e-9, "J{}: {got} vs {want}", i + 1);
    }
    let c = evaluate(&EvaluationSignals {
        target_m: &y,
        measured_m: &delayed,
        substructure_floors_m: [&y, &y],
        reference_floors_m: [&y, &y, &y],
        dt_s: DT_S,
    });
    assert!((c.j1 - 7.0 / 4.096).abs() < 1e-12, "J1 = {}", c.j1);
    // A constant offset has zero standard deviation: J2 ignores it, J3 does not.
    let offset: Vec<f64> = y.iter().map(|v| v + 0.01).collect();
    let c = evaluate(&EvaluationSignals {
        target_m: &y,
        measured_m: &offset,
        substructure_floors_m: [&y, &y],
        reference_floors_m: [&y, &y, &y],
        dt_s: DT_S,
    });
    assert!(c.j2 < 1e-9 && (c.j3 - 1.0 / y.iter().fold(0.0_f64, |m, v| m.max(v.abs()))).abs() < 1e-9);
}

#[test]
fn sample_controller_short_run_is_stable_with_the_closed_loop_delay() {
    let p = problem(1, Some(8.0));
    let rec = run(
        &p,
        &BenchmarkPlantConfig::default(),
        SampleController::new(DT_S).unwrap(),
        LoopSettings::default(),
    )
    .unwrap();
    assert!(rec.stable(), "{:?}", rec.trip());
    assert_eq!(rec.len(), p.len());
    let j = p.criteria(&rec);
    // The phase delay of the discrete closed loop T = G_d·G_C·G_T/(1 + G_d·G_C) at the first
    // mode (3.61 Hz), from the plant's frequency response; checked against an independent
    // time-domain measurement below (stepping the plant and the controller on a sine).
    let f = 3.61;
    let w = 2.0 * PI * f;
    let z1 = Complex::from_polar(1.0, -w * DT_S);
    let g = plant_response(&BenchmarkPlantConfig::default(), DT_S, f).unwrap();
    let s = (Complex::from(1.0) - z1) / (Complex::from(1.0) + z1) * (2.0 / DT_S);
    let lead = (s * SAMPLE_LEAD_NUMERATOR[0] + SAMPLE_LEAD_NUMERATOR[1]) / (s + SAMPLE_LEAD_DENOMINATOR[1]);
    let pi = Complex::from(SAMPLE_KP) + Complex::from(SAMPLE_KI_PER_S) / s;
    let t = g * pi * lead / (Complex::from(1.0) + g * pi);
    let delay_ms = -t.arg() / w * 1e3;
    let stepped_ms = stepped_closed_loop_delay_ms(f);
    // The sine fit over 10 s resolves the phase to far better than 1 µs; the two methods share
    // only the plant's and controller's definitions.
    assert!(
        (delay_ms - stepped_ms).abs() < 1e-3,
        "closed-loop delay {delay_ms} ms vs stepped {stepped_ms} ms"
    );
    assert!((1.0..20.0).contains(&delay_ms), "a delay of a few ms: {delay_ms}");
    // J1 is a whole number of samples (0.244 ms each) and sees the noise: within 2 samples.
    assert!((j.j1 - delay_ms).abs() < 0.5, "J1 = {} ms vs {delay_ms}", j.j1);
    // The sensor noise alone (0.018 mm RMS) sets a floor under J2 of 0.018 mm / std(y).
    assert!(j.j2 > 0.0 && j.j2 < 30.0, "J2 = {}", j.j2);

    // Same seed, same plant: bit-identical recording.
    let again = run(
        &p,
        &BenchmarkPlantConfig::default(),
        SampleController::new(DT_S).unwrap(),
        LoopSettings::default(),
    )
    .unwrap();
    assert_eq!(rec, again);
}

#[test]
fn feed_forward_fit_inverts_the_nominal_plant_over_its_band() {
    let plant = BenchmarkPlantConfig::default();
    let c = fit_inverse(&plant, DT_S, FIT_BAND_HZ, 4).unwrap();
    let residual = |f: f64| {
        let s = Complex::new(0.0, 2.0 * PI * f);
        let backward = (Complex::from(1.0) - (-s * DT_S).exp()) / DT_S;
        let inverse = Complex::from(c[0]) + s * c[1] + s * s * c[2] + backward * s * s * c[3];
        (plant_response(&plant, DT_S, f).unwrap() * inverse - 1.0).norm()
    };
    // Four terms cannot invert a fifth-order plant exactly. Where the four cases' fundamentals
    // lie (3.2–3.6 Hz) the loop is unity to 0.5 %; over the whole fitted band to 2.5 % (the
    // residual grows towards the band edge, 2.3 % at 20 Hz), where the plant alone is off by
    // up to 60 % in magnitude and 25 ms in delay.
    for f in [3.17, 3.4, 3.61] {
        assert!(residual(f) < 0.005, "{f} Hz: |G·F − 1| = {}", residual(f));
    }
    let worst = (1..=200).map(|i| residual(FIT_BAND_HZ * f64::from(i) / 200.0)).fold(0.0, f64::max);
    assert!(worst < 0.025, "worst |G·F − 1| over the band = {worst}");
    assert!((plant_response(&plant, DT_S, 10.0).unwrap() - 1.0).norm() > 0.5);
    assert!(fit_inverse(&plant, DT_S, 5000.0, 4).is_err());
}

#[test]
fn project_controllers_run_short_and_feed_forward_beats_the_sample() {
    let p = problem(2, Some(8.0));
    let plant = BenchmarkPlantConfig::default();
    let sample = p.criteria(
        &run(&p, &plant, ControllerKind::Sample.build(DT_S).unwrap(), LoopSettings::default()).unwrap(),
    );
    let ours =
        run(&p, &plant, ControllerKind::FeedForwardPi.build(DT_S).unwrap(), LoopSettings::default()).unwrap();
    assert!(ours.stable());
    let ours = p.criteria(&ours);
    assert!(ours.j1 < sample.j1 && ours.j2 < sample.j2, "ours {ours:?} vs sample {sample:?}");
}

#[test]
fn an_unstable_loop_trips_an_interlock_and_keeps_its_samples() {
    let p = problem(1, Some(8.0));
    // A tenfold proportional gain destabilises the loop around a 25 ms actuator lag.
    let wild = SampleController::with_gains(20.0, 95.0, SAMPLE_LEAD_NUMERATOR, SAMPLE_LEAD_DENOMINATOR, DT_S)
        .unwrap();
    let rec = run(&p, &BenchmarkPlantConfig::default(), wild, LoopSettings::default()).unwrap();
    let trip = rec.trip().expect("the loop must trip");
    assert!(
        matches!(trip.limit, Limit::ActuatorStroke | Limit::ActuatorVelocity | Limit::ActuatorForce),
        "{trip}"
    );
    assert_eq!(rec.len(), (trip.time_s / DT_S).round() as usize + 1);
    assert!(rec.len() < p.len());
    // The tripping sample is the last one recorded.
    if trip.limit == Limit::ActuatorStroke {
        assert_eq!(rec.column(Channel::InterfaceDisplacement).last(), Some(&trip.value));
    }
}

#[test]
fn bad_inputs_are_named() {
    // The shared record reader names the file and the line.
    let header = "# dt_s: 0.02\n# npts: 2\n";
    let e = rild_structures::GroundMotion::parse_shared(
        &format!("{header}0.0 0\n0.02 x\n"),
        Path::new("rec.txt"),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("rec.txt:4") && e.contains("`x`"), "{e}");
    let e = rild_structures::GroundMotion::parse_shared(
        &format!("{header}0.0 0\n0.05 1\n"),
        Path::new("rec.txt"),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("non-uniform time step"), "{e}");
    let dir = std::env::temp_dir().join(format!("rild-benchmark-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("cases.json");
    std::fs::write(&file, r#"{"cases": {"case_1": {"mass_kg": [[1,0,0],[0,1,0],[0,0,1]], "stiffness_n_per_m": [[1,0,0],[0,1,0],[0,0,1]], "modal_damping_ratios": [0.05, 1.5, 0.05]}}}"#).unwrap();
    let e = BuildingCase::load_all(&file).unwrap_err().to_string();
    assert!(
        e.contains("cases.json")
            && e.contains("case_1")
            && e.contains("modal_damping_ratios")
            && e.contains("1.5"),
        "{e}"
    );
    std::fs::write(&file, r#"{"cases": {"case_1": {"mass_kg": [[1,0,0],[0,1,0],[0,0,1]]}}}"#).unwrap();
    let e = BuildingCase::load_all(&file).unwrap_err().to_string();
    assert!(e.contains("stiffness_n_per_m"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(ControllerKind::from_name("pid").unwrap_err().to_string().contains("sample"));
}

/// The sample controller and the nominal plant stepped in closed loop on a target sine of
/// `f` Hz (the controller reads the plant's displacement of the previous step, as in the
/// loop), and the delay of the displacement behind the target from least-squares sine fits
/// over the last 10 s of 12 s (the first 2 s let the PI's integrator settle).
fn stepped_closed_loop_delay_ms(f: f64) -> f64 {
    use rild_devices::PlantInput;
    let mut plant = BenchmarkPlantConfig::default().build(DT_S).unwrap();
    let mut controller = SampleController::new(DT_S).unwrap();
    let w = 2.0 * PI * f;
    let settle = (2.0 / DT_S) as usize;
    // Correlated over a whole number of periods (36 at 3.61 Hz, about 10 s): over a fractional
    // one the sin/cos sums leak into each other and bias the phase by about 0.1 sample.
    let periods = (10.0 * f).floor();
    let steps = settle + (periods / f / DT_S).round() as usize;
    let mut measured = 0.0;
    // Σ x·sin, Σ x·cos for the target (r) and the displacement (x).
    let (mut rs, mut rc, mut xs, mut xc) = (0.0, 0.0, 0.0, 0.0);
    for k in 0..steps {
        let t = k as f64 * DT_S;
        let r = 1e-3 * (w * t).sin();
        let u = controller.process(CompensatorInput {
            target_m: r,
            target_velocity_m_per_s: 0.0,
            target_acceleration_m_per_s2: 0.0,
            measured_m: measured,
        });
        if k >= settle {
            rs += r * (w * t).sin();
            rc += r * (w * t).cos();
            xs += measured * (w * t).sin();
            xc += measured * (w * t).cos();
        }
        measured = plant.process(PlantInput { command_m: u, reaction_force_n: 0.0 }).displacement_m;
    }
    let lag = rc.atan2(rs) - xc.atan2(xs);
    let lag = (lag + PI).rem_euclid(2.0 * PI) - PI;
    lag / w * 1e3
}

/// Issue 32 (f): the stability count names every failed pair by case and controller and keeps
/// the sample controller and the legacy RLS compensator apart from ours.
#[test]
fn stopped_runs_are_counted_by_role_and_named_by_case_and_controller() {
    use rild_studies::benchmark::{BenchmarkSummary, CaseResult, ControllerRole};
    let row = |case: usize, kind: ControllerKind, stops: &[&str]| CaseResult {
        case,
        controller: kind.name().to_owned(),
        role: kind.role(),
        runs: 21,
        stopped_runs: stops.len(),
        nominal: rild_studies::benchmark::Criteria::from_values([0.0; 9]),
        perturbed: None,
        all_stable: stops.is_empty(),
        stops: stops.iter().map(|s| (*s).to_owned()).collect(),
        description: String::new(),
    };
    assert_eq!(ControllerKind::Sample.role(), ControllerRole::Sample);
    assert_eq!(ControllerKind::Adaptive.role(), ControllerRole::Legacy);
    let summary = BenchmarkSummary {
        cases: vec![
            row(1, ControllerKind::Sample, &[]),
            row(1, ControllerKind::Adaptive, &["nominal: velocity", "perturbed 2: velocity"]),
            row(1, ControllerKind::ModelBased, &[]),
            row(2, ControllerKind::Polynomial, &["perturbed 7: stroke"]),
        ],
    };
    assert_eq!(summary.stopped_runs(ControllerRole::Ours), (1, 42));
    assert_eq!(summary.stopped_runs(ControllerRole::Legacy), (2, 21));
    assert_eq!(summary.stopped_runs(ControllerRole::Sample), (0, 21));
    let failures = summary.failures();
    let named: Vec<(usize, &str, usize, &str)> =
        failures.iter().map(|f| (f.case, f.controller.as_str(), f.stopped_runs, f.first.as_str())).collect();
    assert_eq!(named, [(1, "adaptive", 2, "nominal: velocity"), (2, "poly3", 1, "perturbed 7: stroke")]);
    let text = summary.stability_text();
    assert!(
        text.contains("our compensators: 41 of 42 runs completed; stopped: case 2 poly3 (1 of 21)"),
        "{text}"
    );
    assert!(text.contains("the sample controller: 21 of 21 runs completed\n"), "{text}");
    assert!(text.contains("case 1 adaptive (2 of 21)"), "{text}");
}
