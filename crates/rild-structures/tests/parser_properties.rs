//! Properties of the three record readers and the structure loader: writing a record or a
//! structure and reading it back gives it again (to the printed precision), and no input,
//! however mangled (mutated fixture bytes, arbitrary text), panics or allocates by a header
//! count: each returns `Ok` or an error. The coverage-guided fuzz targets in `fuzz/` search
//! the same space further (`cargo xtask fuzz`).

use std::fmt::Write as _;
use std::path::Path;

use proptest::prelude::*;
use rild_structures::{G0_M_PER_S2, GroundMotion, StructureFile};

fn shared_text(dt: f64, values: &[f64]) -> String {
    let mut s = format!("# name: prop\n# dt_s: {dt}\n# npts: {}\n", values.len());
    for (i, a) in values.iter().enumerate() {
        writeln!(s, "{:.4} {a:e}", i as f64 * dt).unwrap();
    }
    s
}

fn at2_text(dt: f64, values_g: &[f64], per_line: usize) -> String {
    let mut s = format!(
        "PEER NGA STRONG MOTION DATABASE RECORD\nprop event, station\nACCELERATION TIME SERIES IN UNITS OF G\nNPTS= {}, DT= {dt} SEC\n",
        values_g.len()
    );
    for chunk in values_g.chunks(per_line) {
        let line: Vec<String> = chunk.iter().map(|v| format!("{v:e}")).collect();
        s.push_str(&line.join("  "));
        s.push('\n');
    }
    s
}

fn knet_text(freq_hz: u32, counts: &[i64], numerator: u32, denominator: u32) -> String {
    let duration = counts.len() as f64 / f64::from(freq_hz);
    let mut s = String::new();
    for (key, value) in [
        ("Origin Time", "1995/01/17 05:46:00".to_owned()),
        ("Lat.", "34.6".into()),
        ("Long.", "135.0".into()),
        ("Depth. (km)", "16".into()),
        ("Mag.", "7.3".into()),
        ("Station Code", "PROP01".into()),
        ("Station Lat.", "34.6".into()),
        ("Station Long.", "135.0".into()),
        ("Station Height(m)", "10".into()),
        ("Record Time", "1995/01/17 05:46:10".into()),
        ("Sampling Freq(Hz)", format!("{freq_hz}Hz")),
        ("Duration Time(s)", format!("{duration}")),
        ("Dir.", "N-S".into()),
        ("Scale Factor", format!("{numerator}(gal)/{denominator}")),
        ("Max. Acc. (gal)", "1.0".into()),
        ("Last Correction", "1995/01/17 05:46:00".into()),
        ("Memo.", String::new()),
    ] {
        writeln!(s, "{key:<18}{value}").unwrap();
    }
    for chunk in counts.chunks(8) {
        let line: Vec<String> = chunk.iter().map(i64::to_string).collect();
        writeln!(s, "{}", line.join(" ")).unwrap();
    }
    s
}

fn fixture(name: &str) -> String {
    std::fs::read_to_string(rild_structures::fixtures_dir().join(name)).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn shared_format_round_trips(
        dt in prop::sample::select(vec![0.001, 0.005, 0.01, 0.02]),
        values in prop::collection::vec(-50.0..50.0_f64, 1..300),
    ) {
        let r = GroundMotion::parse_shared(&shared_text(dt, &values), Path::new("p.txt")).unwrap();
        prop_assert_eq!(r.dt_s, dt);
        prop_assert_eq!(r.name.as_str(), "prop");
        // `{:e}` prints the shortest representation that reads back exactly.
        prop_assert_eq!(r.acceleration_m_per_s2, values);
    }

    #[test]
    fn at2_round_trips(
        dt in prop::sample::select(vec![0.005, 0.01, 0.02]),
        values_g in prop::collection::vec(-2.0..2.0_f64, 1..300),
        per_line in 1_usize..9,
    ) {
        let r = GroundMotion::parse_at2(&at2_text(dt, &values_g, per_line), Path::new("p.AT2")).unwrap();
        prop_assert_eq!(r.dt_s, dt);
        prop_assert_eq!(r.acceleration_m_per_s2.len(), values_g.len());
        for (a, g) in r.acceleration_m_per_s2.iter().zip(&values_g) {
            prop_assert_eq!(*a, g * G0_M_PER_S2);
        }
    }

    #[test]
    fn knet_round_trips(
        freq_hz in prop::sample::select(vec![50_u32, 100, 200]),
        counts in prop::collection::vec(-8_000_000_i64..8_000_000, 1..300),
        numerator in 1_u32..8000,
        denominator in 1_000_000_u32..9_000_000,
    ) {
        let r = GroundMotion::parse_knet(&knet_text(freq_hz, &counts, numerator, denominator), Path::new("p.knet")).unwrap();
        prop_assert_eq!(r.dt_s, 1.0 / f64::from(freq_hz));
        prop_assert_eq!(r.acceleration_m_per_s2.len(), counts.len());
        let scale = f64::from(numerator) / f64::from(denominator);
        let mean = counts.iter().map(|&c| c as f64 * scale).sum::<f64>() / counts.len() as f64;
        for (a, &c) in r.acceleration_m_per_s2.iter().zip(&counts) {
            let expected = (c as f64 * scale - mean) / 100.0;
            // Rounding of the mean's sum: a few ulps of the largest gal value.
            prop_assert!((a - expected).abs() <= 1e-12 * (8e6 * scale).max(1.0), "{a} vs {expected}");
        }
    }

    #[test]
    fn structure_files_round_trip_through_ron(
        name in prop::sample::select(vec![
            "base-isolated-5story", "inter-story-isolated-14story", "isolated-specimen-sdof",
            "quarter-car", "damping-comparison-sdof", "inter-story-prototype-10dof",
        ]),
    ) {
        let path = rild_structures::fixtures_dir().join("structures").join(format!("{name}.ron"));
        let file = StructureFile::read(&path).unwrap();
        let text = ron::ser::to_string_pretty(&file, ron::ser::PrettyConfig::new()).unwrap();
        let back: StructureFile = ron::from_str(&text).unwrap();
        prop_assert_eq!(back, file);
    }

    #[test]
    fn mutated_fixture_records_never_panic(
        which in 0_usize..3,
        edits in prop::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 1..12),
        cut in any::<prop::sample::Index>(),
    ) {
        let (text, file) = match which {
            0 => (fixture("ground-motions/hachinohe-ns.txt"), "m.txt"),
            1 => (at2_text(0.01, &[0.1, -0.2, 0.3, 0.05], 3), "m.AT2"),
            _ => (knet_text(100, &[1, -2, 3, 4, 5], 3920, 6_182_761), "m.knet"),
        };
        let mut bytes = text.into_bytes();
        for (at, byte) in &edits {
            let i = at.index(bytes.len());
            bytes[i] = *byte;
        }
        bytes.truncate(cut.index(bytes.len() + 1));
        let text = String::from_utf8_lossy(&bytes);
        let path = Path::new(file);
        let _ = GroundMotion::parse_shared(&text, path);
        let _ = GroundMotion::parse_at2(&text, path);
        let _ = GroundMotion::parse_knet(&text, path);
    }

    #[test]
    fn arbitrary_text_never_panics_any_reader(text in "(# (dt_s|npts): [-0-9e.]{0,24}\n|[ -~]{0,40}\n|NPTS= ?[0-9]{0,30}, DT= ?[-0-9e.]{0,12} SEC\n){0,12}") {
        let path = Path::new("a");
        let _ = GroundMotion::parse_shared(&text, path);
        let at2 = format!("t\ne\nACCELERATION TIME SERIES IN UNITS OF G\n{text}");
        let _ = GroundMotion::parse_at2(&at2, path);
        let _ = GroundMotion::parse_knet(&text, path);
        let _ = ron::from_str::<StructureFile>(&text);
    }
}
