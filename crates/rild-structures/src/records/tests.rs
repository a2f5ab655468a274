use super::*;

fn file() -> &'static Path {
    Path::new("test-record")
}

fn format_error(r: Result<GroundMotion, RecordError>) -> (usize, String) {
    match r {
        Err(RecordError::Format { line, message, .. }) => (line, message),
        other => panic!("expected a format error, got {other:?}"),
    }
}

const SHARED: &str = "# name: test\n# dt_s: 0.01\n# npts: 3\n# columns: time_s ground_acceleration_m_s2\n\
0.0000 0.000000\n0.0100 1.500000\n0.0200 -0.250000\n";

#[test]
fn shared_format_reads_and_rejects_malformed_files() {
    let r = GroundMotion::parse_shared(SHARED, file()).unwrap();
    assert_eq!(
        (r.name.as_str(), r.dt_s, r.acceleration_m_per_s2.clone()),
        ("test", 0.01, vec![0.0, 1.5, -0.25])
    );
    let (_, m) = format_error(GroundMotion::parse_shared(&SHARED.replace("npts: 3", "npts: 4"), file()));
    assert!(m.contains("npts 4") && m.contains("3 rows"), "{m}");
    let (line, m) = format_error(GroundMotion::parse_shared(&SHARED.replace("1.500000", "1.5x"), file()));
    assert!(line == 6 && m.contains("`1.5x`"), "{line} {m}");
    let (line, m) = format_error(GroundMotion::parse_shared(&SHARED.replace("0.0200 ", "0.0250 "), file()));
    assert!(line == 7 && m.contains("non-uniform"), "{m}");
    let (_, m) = format_error(GroundMotion::parse_shared(&SHARED.replace("# dt_s: 0.01\n", ""), file()));
    assert!(m.contains("`dt_s`"), "{m}");
    let (_, m) = format_error(GroundMotion::parse_shared(&SHARED.replace("# npts: 3\n", ""), file()));
    assert!(m.contains("`npts`"), "{m}");
}

/// Layout of a PEER NGA AT2 file (values in g, five per line).
const AT2: &str = "PEER NGA STRONG MOTION DATABASE RECORD\n\
IMPERIAL VALLEY 10/15/79 2316, EL CENTRO ARRAY #6, 230\n\
ACCELERATION TIME SERIES IN UNITS OF G\n\
NPTS=    7, DT=   .0050 SEC\n\
  .1000000E-01  .2000000E-01 -.1000000E+00  .0000000E+00  .5000000E-02\n\
 -.2500000E-02  .1000000E-02\n";

#[test]
fn at2_reads_both_header_layouts_and_rejects_malformed_files() {
    let r = GroundMotion::parse_at2(AT2, file()).unwrap();
    assert_eq!(r.dt_s, 0.005);
    assert_eq!(r.acceleration_m_per_s2.len(), 7);
    assert!((r.acceleration_m_per_s2[2] + 0.1 * G0_M_PER_S2).abs() < 1e-15);
    let old = AT2.replace("NPTS=    7, DT=   .0050 SEC", "    7    .0050    NPTS, DT");
    assert_eq!(GroundMotion::parse_at2(&old, file()).unwrap().acceleration_m_per_s2, r.acceleration_m_per_s2);
    let (_, m) = format_error(GroundMotion::parse_at2(&AT2.replace("NPTS=    7", "NPTS=    8"), file()));
    assert!(m.contains("NPTS is 8") && m.contains("7 values"), "{m}");
    let (line, m) =
        format_error(GroundMotion::parse_at2(&AT2.replace("-.2500000E-02", "-.25OOE-02"), file()));
    assert!(line == 6 && m.contains("-.25OOE-02"), "{m}");
    // Finite in g, infinite in m/s²: refused at its line, not later as a NaN sample.
    let (line, m) = format_error(GroundMotion::parse_at2(&AT2.replace(".1000000E-01", "1.0E+308"), file()));
    assert!(line == 5 && m.contains("1.0E+308") && m.contains("overflows"), "{line} {m}");
    let (line, _) =
        format_error(GroundMotion::parse_at2(&AT2.replace("UNITS OF G", "UNITS OF CM/S2"), file()));
    assert_eq!(line, 3);
    let (line, _) =
        format_error(GroundMotion::parse_at2(&AT2.replace("NPTS=    7, DT=   .0050 SEC", "garbage"), file()));
    assert_eq!(line, 4);
}

/// Layout of a K-NET ASCII file as described in SOURCES.md (MYG004 header, 8 counts a line),
/// shortened to 0.1 s at 100 Hz.
const KNET: &str = "Origin Time       2011/03/11 14:46:00\n\
Lat.              38.103\n\
Long.             142.860\n\
Depth. (km)       24\n\
Mag.              9.0\n\
Station Code      MYG004\n\
Station Lat.      38.7292\n\
Station Long.     141.0217\n\
Station Height(m) 230\n\
Record Time       2011/03/11 14:46:51\n\
Sampling Freq(Hz) 100Hz\n\
Duration Time(s)  0.1\n\
Dir.              N-S\n\
Scale Factor      3920(gal)/6182761\n\
Max. Acc. (gal)   0.001\n\
Last Correction   2011/03/11 14:46:36\n\
Memo.\n\
  -32245  -32250  -32241  -32260  -32244  -32250  -32246  -32252\n\
  -32249  -32247\n";

#[test]
fn knet_reads_counts_removes_mean_and_rejects_malformed_files() {
    let r = GroundMotion::parse_knet(KNET, file()).unwrap();
    assert_eq!((r.name.as_str(), r.dt_s, r.acceleration_m_per_s2.len()), ("MYG004 N-S", 0.01, 10));
    let scale = 3920.0 / 6182761.0;
    let counts =
        [-32245.0, -32250.0, -32241.0, -32260.0, -32244.0, -32250.0, -32246.0, -32252.0, -32249.0, -32247.0];
    let mean = counts.iter().sum::<f64>() / 10.0;
    for (got, c) in r.acceleration_m_per_s2.iter().zip(counts) {
        assert!((got - (c - mean) * scale / 100.0).abs() < 1e-15);
    }
    let (_, m) =
        format_error(GroundMotion::parse_knet(&KNET.replace("-32249  -32247\n", "-32249\n"), file()));
    assert!(m.contains("10 samples") && m.contains("has 9"), "{m}");
    let (line, m) = format_error(GroundMotion::parse_knet(&KNET.replace("-32244", "-322x4"), file()));
    assert!(line == 18 && m.contains("-322x4"), "{m}");
    let (_, m) = format_error(GroundMotion::parse_knet(
        &KNET.replace("Scale Factor      3920(gal)/6182761\n", ""),
        file(),
    ));
    assert!(m.contains("missing header field `Scale Factor`"), "{m}");
    let (_, m) = format_error(GroundMotion::parse_knet(
        &KNET.replace("Sampling Freq(Hz) 100Hz", "Sampling Freq(Hz) fastHz"),
        file(),
    ));
    assert!(m.contains("fast"), "{m}");
    // Values that parse but are not usable are refused where they are read, with the line.
    for (scale, shown) in [("3920(gal)/0", "is inf"), ("0(gal)/6182761", "is 0"), ("0(gal)/0", "is NaN")] {
        let text = KNET.replace("3920(gal)/6182761", scale);
        let (line, m) = format_error(GroundMotion::parse_knet(&text, file()));
        assert!(line == 14 && m.contains("Scale Factor") && m.contains(shown), "{scale}: line {line}: {m}");
    }
    let text = KNET.replace("3920(gal)/6182761", "1e300(gal)/1e-10");
    let (line, m) = format_error(GroundMotion::parse_knet(&text, file()));
    assert!(line == 14 && m.contains("Scale Factor"), "line {line}: {m}");
    // The first count of the line, so that it overflows before a smaller one passes the bound.
    let text = KNET.replace("3920(gal)/6182761", "1e300(gal)/1").replace("-32245", "900000000000000000");
    let (line, m) = format_error(GroundMotion::parse_knet(&text, file()));
    assert!(line == 18 && m.contains("900000000000000000") && m.contains("overflows"), "line {line}: {m}");
}

#[test]
fn files_dispatch_on_format_and_names_load() {
    let dir = std::env::temp_dir().join(format!("rild-records-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let at2 = dir.join("x.AT2");
    std::fs::write(&at2, AT2).unwrap();
    let knet = dir.join("MYG0041103111446.NS");
    std::fs::write(&knet, KNET).unwrap();
    assert_eq!(GroundMotion::load(at2.to_str().unwrap()).unwrap().acceleration_m_per_s2.len(), 7);
    assert_eq!(GroundMotion::load(knet.to_str().unwrap()).unwrap().acceleration_m_per_s2.len(), 10);
    std::fs::remove_dir_all(&dir).unwrap();
    for name in [
        "kobe-jma-ns",
        "hachinohe-ns",
        "northridge-sylmar-ns",
        "tohoku-myg004-ns",
        "tohoku-myg004-ew",
        "SUBSTITUTE-for-sakishima-chichi-chy101-n",
    ] {
        let r = GroundMotion::load(name).unwrap();
        assert!(r.pga_m_per_s2() > 1.0, "{name}");
    }
    // PGA as stated in SOURCES.md.
    assert!((GroundMotion::load("kobe-jma-ns").unwrap().pga_m_per_s2() - 8.1782).abs() < 1e-6);
    let e = GroundMotion::load("sakishima").unwrap_err().to_string();
    assert!(e.contains("SUBSTITUTE-for-sakishima"), "{e}");
}

#[test]
fn processing_scales_resamples_and_corrects_the_baseline() {
    let r = GroundMotion::load("hachinohe-ns").unwrap();
    let half = r.clone().scaled(0.5);
    assert!((half.pga_m_per_s2() - 1.125).abs() < 1e-12);
    let fine = r.resampled(0.0005).unwrap();
    assert_eq!(fine.acceleration_m_per_s2.len(), 72_001);
    // Linear interpolation reproduces every original sample and the midpoints' averages.
    assert_eq!(fine.acceleration_m_per_s2[20 * 418], r.acceleration_m_per_s2[418]);
    let mid = 0.5 * (r.acceleration_m_per_s2[100] + r.acceleration_m_per_s2[101]);
    assert!((fine.acceleration_m_per_s2[20 * 100 + 10] - mid).abs() < 1e-12);
    // SOURCES.md: 1.72 m of drift uncorrected; the correction brings it to the mm level.
    let (_, d0) = r.integrated_end();
    assert!((d0 - 1.721).abs() < 1e-3, "{d0}");
    // The correction ends the ground at rest by construction (rounding of 3600 sums only).
    let (v1, d1) = r.baseline_corrected().integrated_end();
    assert!(v1.abs() < 1e-12 && d1.abs() < 1e-10, "{v1} {d1}");
    // High-passes against their designed response: a 0.5 Hz sine through the 2-pole 0.25 Hz
    // Butterworth comes out as |H| sin(ωt + arg H) (causal) and |H|² sin(ωt) (zero-phase),
    // checked in the middle of the record where start-up and edge transients (time constant
    // ≈ 1 s) have decayed below 1e-6.
    let (dt, w) = (0.01, 2.0 * std::f64::consts::PI * 0.5);
    let sine = GroundMotion {
        name: "sine".into(),
        dt_s: dt,
        acceleration_m_per_s2: (0..6000).map(|i| (w * f64::from(i) * dt).sin()).collect(),
    };
    let h = rild_dsp::Butterworth::<f64>::highpass(2, 0.25, dt).unwrap().discrete_response(w, dt);
    let causal = sine.highpassed_causal(2, 0.25).unwrap();
    let zero = sine.highpassed_zero_phase(2, 0.25).unwrap();
    for i in 2000..4000 {
        let t = i as f64 * dt;
        assert!((causal.acceleration_m_per_s2[i] - h.norm() * (w * t + h.arg()).sin()).abs() < 1e-6);
        assert!((zero.acceleration_m_per_s2[i] - h.norm_sqr() * (w * t).sin()).abs() < 1e-6);
    }
    assert!(r.resampled(0.0).is_err());
    assert!(matches!(r.highpassed_causal(2, 80.0), Err(RecordError::Filter(_))));
}

/// Issue 33: a record saved with CR-only line endings was "missing header field `dt_s` and
/// `npts`" (`str::lines` splits at LF only). Every reader reads LF, CRLF and CR alike, by text
/// and by file (where the format is chosen from the content).
#[test]
fn every_reader_accepts_lf_crlf_and_cr_only_line_endings() {
    type Parse = fn(&str, &Path) -> Result<GroundMotion, RecordError>;
    let shipped = std::fs::read_to_string(ground_motion_dir().join("hachinohe-ns.txt")).unwrap();
    let readers: [(&str, &str, Parse); 4] = [
        ("shared.txt", SHARED, GroundMotion::parse_shared),
        ("hachinohe.txt", &shipped, GroundMotion::parse_shared),
        ("x.AT2", AT2, GroundMotion::parse_at2),
        ("MYG004.NS", KNET, GroundMotion::parse_knet),
    ];
    let dir = std::env::temp_dir().join(format!("rild-line-endings-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (name, lf, parse) in readers {
        let want = parse(lf, file()).unwrap();
        assert!(want.acceleration_m_per_s2.len() >= 3, "{name}");
        for (ending, kind) in [("\r\n", "CRLF"), ("\r", "CR")] {
            let text = lf.replace('\n', ending);
            assert_eq!(parse(&text, file()).unwrap(), want, "{name} with {kind}");
            let path = dir.join(name);
            std::fs::write(&path, &text).unwrap();
            let mut read = GroundMotion::read(&path).unwrap();
            read.name.clone_from(&want.name);
            assert_eq!(read, want, "{name} with {kind}, read from its file");
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
    // Line numbers count a CR alone, a CRLF and an LF each as one line end.
    let mixed = SHARED.replacen('\n', "\r", 2).replacen('\n', "\r\n", 2).replace("1.500000", "1.5x");
    let (line, m) = format_error(GroundMotion::parse_shared(&mixed, file()));
    assert!(line == 6 && m.contains("`1.5x`"), "{line} {m}");
    assert_eq!(lines_any_ending("a\r\rb\r\n\nc\n").collect::<Vec<_>>(), ["a", "", "b", "", "c"]);
    assert_eq!(lines_any_ending("").count(), 0);
    assert_eq!(lines_any_ending("\r").collect::<Vec<_>>(), [""]);
}

/// Issue 33: a record of 1e300 samples (finite, so every parse took it) gave a "complete" run
/// with `rms: null` wherever no study checked it. Each reader refuses a sample beyond 100 g
/// at its line, quoting it; a scale that carries a record past it is refused naming the scale.
#[test]
fn samples_beyond_100_g_are_refused_where_they_are_read_or_scaled() {
    let (line, m) = format_error(GroundMotion::parse_shared(&SHARED.replace("1.500000", "1e300"), file()));
    assert!(
        line == 6 && m.contains("acceleration: `1e300` is 1e300 m/s²") && m.contains("100 g"),
        "{line} {m}"
    );
    let (line, m) = format_error(GroundMotion::parse_shared(&SHARED.replace("-0.250000", "-1000.1"), file()));
    assert!(line == 7 && m.contains("`-1000.1`"), "{line} {m}");
    assert!(GroundMotion::parse_shared(&SHARED.replace("-0.250000", "-1000"), file()).is_ok());
    // 102 g is past 1000 m/s²; 101 g is not (101 × 9.80665 = 990.5).
    let (line, m) = format_error(GroundMotion::parse_at2(&AT2.replace(".1000000E-01", "102.0"), file()));
    assert!(line == 5 && m.contains("`102.0`") && m.contains("100 g"), "{line} {m}");
    assert!(GroundMotion::parse_at2(&AT2.replace(".1000000E-01", "101.0"), file()).is_ok());
    let text = KNET.replace("3920(gal)/6182761", "1e300(gal)/1");
    let (line, m) = format_error(GroundMotion::parse_knet(&text, file()));
    assert!(line == 18 && m.contains("`-32245`") && m.contains("count × Scale Factor"), "{line} {m}");

    let r = GroundMotion::parse_shared(SHARED, file()).unwrap();
    assert_eq!(r.clone().scaled_within_bound(2.0, "--scale").unwrap(), r.clone().scaled(2.0));
    let m = r.clone().scaled_within_bound(1e300, "--scale").unwrap_err().to_string();
    assert_eq!(
        m,
        "--scale = 1e300: record `test` scaled has sample 1 = 1.5e300 m/s², beyond the 1000 m/s² (about 100 g) a record may reach"
    );
    // The first sample is 0: zero times an infinite scale is NaN, refused too.
    for bad in [f64::INFINITY, f64::NAN] {
        let m = r.clone().scaled_within_bound(bad, "records[1].scale").unwrap_err().to_string();
        assert!(m.starts_with("records[1].scale = ") && m.contains("sample 0"), "{m}");
    }
}

/// The resampler's rounding is `f64::round` bit for bit: exact halves, the floats next to
/// them, integers and their neighbours, and a spread of positions up to 2⁴⁰.
#[test]
fn resampling_rounds_as_f64_round() {
    let mut xs = vec![0.0, 0.5, 1.5, 2.5, 0.49999999999999994, 2.0f64.powi(40) + 0.5];
    for k in 0..2000_u32 {
        let half = f64::from(k) + 0.5;
        xs.extend([
            half,
            half.next_up(),
            half.next_down(),
            f64::from(k).next_up(),
            f64::from(k + 1).next_down(),
        ]);
        xs.push(f64::from(k).mul_add(1.000_123_7, 0.37) * 1e6 % 2.0f64.powi(40));
    }
    for x in xs {
        assert_eq!(super::round_non_negative(x).to_bits(), x.round().to_bits(), "{x:e}");
    }
}
