//! Inputs that used to exhaust memory, hang or panic (issue #18), each refused before anything
//! is allocated, with the numbers and the limit in the message. The default 4 GiB budget is in
//! force (nothing in this binary changes it).

use std::path::Path;

use rild_structures::{
    FrequencyDomainModel, GroundMotion, Output, Padding, RecordError, Structure, StructureFile,
    fft_friendly_length,
};

fn at2(npts: &str) -> String {
    format!("title\nevent\nACCELERATION TIME SERIES IN UNITS OF G\nNPTS= {npts}, DT= 0.01 SEC\n0.1 0.2\n")
}

#[test]
fn an_at2_sample_count_beyond_the_file_is_refused_not_allocated() {
    // Before: `Vec::with_capacity(99999999999999)` aborted (800 TB); u64::MAX panicked with a
    // capacity overflow.
    for npts in ["99999999999999", "18446744073709551615", "340282366920938463463374607431768211455"] {
        let err = GroundMotion::parse_at2(&at2(npts), Path::new("big.AT2")).unwrap_err().to_string();
        assert!(err.contains(&format!("NPTS = {npts}")) && err.contains("holds at most"), "{err}");
    }
    let err = GroundMotion::parse_at2(&at2("1e9"), Path::new("big.AT2")).unwrap_err().to_string();
    assert!(err.contains("not a count"), "{err}");
    // A consistent small file still reads.
    let ok = GroundMotion::parse_at2(&at2("2"), Path::new("ok.AT2")).unwrap();
    assert_eq!(ok.acceleration_m_per_s2.len(), 2);
}

#[test]
fn a_record_step_outside_the_physical_range_is_refused() {
    // Before: dt_s = 1e-300 passed the reader and then looped forever in the FFT-length
    // search (decay time / dt = inf).
    for dt in ["1e-300", "2", "1e-7"] {
        let text = format!("# dt_s: {dt}\n# npts: 3\n0 0.1\n0 0.2\n0 0.3\n");
        let err = GroundMotion::parse_shared(&text, Path::new("tiny.txt")).unwrap_err().to_string();
        let written = format!("{:e}", dt.parse::<f64>().unwrap());
        assert!(err.contains(&format!("dt_s = {written} s")) && err.contains("physical range"), "{err}");
    }
}

#[test]
fn resampling_to_a_tiny_step_is_refused_with_the_sample_count() {
    // Before: `--dt 1e-9` aborted on a 288 GB allocation; `--dt 1e-7` grew to 24 GB.
    let kobe = GroundMotion::load("kobe-jma-ns").unwrap();
    for dt in [1e-9, 1e-7] {
        let err = kobe.resampled(dt).unwrap_err();
        assert!(matches!(err, RecordError::Budget(_)), "{err:?}");
        let text = err.to_string();
        let samples = (kobe.duration_s() / dt).floor();
        assert!(text.contains("samples") && text.contains("GiB") && text.contains("4.000 GiB"), "{text}");
        let needed: f64 = text.split(" needs ").nth(1).unwrap().split(' ').next().unwrap().parse().unwrap();
        let expected = samples * 8.0 / f64::from(1u32 << 30);
        assert!((needed / expected - 1.0).abs() < 1e-2, "{needed} GiB vs {expected} GiB: {text}");
    }
    // A step longer than the record: before, one all-zero sample without a word.
    let err = kobe.resampled(1e9).unwrap_err().to_string();
    assert!(err.contains("single sample"), "{err}");
    // A legal step still resamples, to the expected count.
    assert_eq!(
        kobe.resampled(kobe.dt_s / 2.0).unwrap().acceleration_m_per_s2.len(),
        2 * kobe.acceleration_m_per_s2.len() - 1
    );
}

fn sdof(ratio: f64) -> Structure {
    let text = format!(
        "(name: \"sdof\", description: \"\", model: Sdof((mass_kg: 5000.0, stiffness: NPerM(12300.0), damping: RatioOfCritical({ratio}))))"
    );
    let file: StructureFile = ron::from_str(&text).unwrap();
    Structure::from_file(&file).unwrap()
}

fn shear_building(stories: usize) -> Structure {
    let row = "(mass: 200000, stiffness: 300000, damping: 300)";
    let rows = vec![row; stories].join(", ");
    let text = format!(
        "(name: \"b{stories}\", description: \"\", model: ShearBuilding((first_floor: 1, units: (mass: \"kg\", stiffness: \"kN/m\", damping: \"kN*s/m\"), stories: [{rows}])))"
    );
    let file: StructureFile = ron::from_str(&text).unwrap();
    Structure::from_file(&file).unwrap()
}

#[test]
fn an_almost_undamped_mode_does_not_pad_the_fft_past_the_budget() {
    // Before: ζ = 1e-6 under `response` padded to ln(10⁶)/σ ≈ 7e6 s of decay and grew to 24 GB.
    let model = FrequencyDomainModel::new(&sdof(1e-6), &[]).unwrap();
    let kobe = GroundMotion::load("kobe-jma-ns").unwrap();
    let err = model
        .response(&kobe.acceleration_m_per_s2, kobe.dt_s, &[Output::Displacement(0)], &Padding::default())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("slowest decay rate") && err.contains("padding.decay_time_s") && err.contains("GiB"),
        "{err}"
    );
    // With the decay time given, the same model runs.
    let padding = Padding { decay_time_s: Some(60.0), ..Padding::default() };
    let y =
        model.response(&kobe.acceleration_m_per_s2, kobe.dt_s, &[Output::Displacement(0)], &padding).unwrap();
    assert_eq!(y[0].len(), kobe.acceleration_m_per_s2.len());
    assert!(y[0].iter().any(|v| v.abs() > 1e-3), "the response is not trivial");
    // A decay time of 1e300 s (or a record step of 1e-300 s) is refused, not looped over.
    let huge = Padding { decay_time_s: Some(1e300), ..Padding::default() };
    assert!(model.padded_length(1000, 0.01, &huge).unwrap_err().to_string().contains("GiB"));
    assert!(model.padded_length(1000, 1e-300, &Padding::default()).is_err());
}

#[test]
fn the_fft_length_search_is_bounded_and_unchanged_below_the_bound() {
    let brute = |n: usize| {
        // A power of two lies in [n, 2n]: the search is finite.
        (n.max(2)..=2 * n.max(2))
            .find(|&m| {
                let mut r = m;
                for p in [2, 3, 5, 7] {
                    while r.is_multiple_of(p) {
                        r /= p;
                    }
                }
                r == 1 && m.is_multiple_of(2)
            })
            .unwrap()
    };
    for n in (0..3000).chain([1_000_001, 65_537, 1 << 20]) {
        assert_eq!(fft_friendly_length(n), brute(n), "n = {n}");
    }
    // Before: a linear search from n, which for n near 2⁶² visits ~10¹³ candidates (and, for
    // an infinite padding, never ended); this test would not end either.
    assert_eq!(fft_friendly_length(usize::MAX), usize::MAX);
    for n in [(1_usize << 62) + 1, 3_000_000_000_000_000_017, 1 << 40] {
        let m = fft_friendly_length(n);
        assert!(m >= n && m.is_multiple_of(2) && m <= n.next_power_of_two(), "{n} -> {m}");
        let mut r = m;
        for p in [2, 3, 5, 7] {
            while r.is_multiple_of(p) {
                r /= p;
            }
        }
        assert_eq!(r, 1, "{m} is 7-smooth");
    }
}

#[test]
fn a_very_tall_building_is_refused_by_the_work_budget_before_the_modal_self_check() {
    // Before: 2000 stories never finished (4n dense complex solves of n³ each in the modal
    // self-check); refused now in well under a second, naming the DOFs and the estimate.
    let tall = shear_building(2000);
    let err = FrequencyDomainModel::new(&tall, &[]).err().expect("refused").to_string();
    assert!(
        err.contains("2000 DOFs") && err.contains("work budget") && err.contains("floating-point"),
        "{err}"
    );
    // 40 stories are well inside it and build.
    assert!(FrequencyDomainModel::new(&shear_building(40), &[]).is_ok());
}
