//! The OpenSees site's outputs under failure (issue 33): `opensees_site::serve` against a
//! stand-in for OpenSees' adapter element on loopback. The staging contract
//! (`rild_study_kit::staging`): a complete run replaces an earlier complete folder; a run that
//! is interrupted (SIGINT's flag), or whose element hangs up mid-run, keeps what it has in
//! `<out>.incomplete` with `"complete": false` and leaves the earlier folder byte for byte; a run
//! that fails before its loop (no element to connect to) leaves the earlier folder and no staging
//! folder. One test, because the interrupt flag is process-wide.

use std::fmt::Write as _;
use std::io::{Read, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::thread::JoinHandle;

use rild_rths::adapter::AdapterSettings;
use rild_studies::actuator::ActuatorRthsConfig;
use rild_studies::opensees_site::{SiteOptions, serve};
use rild_study_kit::staging::MARKER;

/// How the stand-in ends the run.
#[derive(Clone, Copy, PartialEq)]
enum End {
    /// Every step the site asks for.
    Honest,
    /// Closes the connection at this step.
    HangUpAt(usize),
    /// Sets the process's stop request (what the SIGINT handler does) at this step.
    InterruptAt(usize),
}

fn read_doubles(s: &mut TcpStream, n: usize) -> Option<Vec<f64>> {
    let mut b = vec![0u8; 8 * n];
    s.read_exact(&mut b).ok()?;
    Some(b.chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().unwrap())).collect())
}

/// The element's side of `Adapter.cpp` for a one-node link of stiffness `k`: a prescribed
/// 1 mm sine as the deformation OpenSees reaches; returns the number of trial responses seen.
fn element(listener: TcpListener, k: f64, end: End) -> JoinHandle<usize> {
    std::thread::spawn(move || {
        let (mut s, _) = listener.accept().unwrap();
        let mut id = [0u8; 44];
        s.read_exact(&mut id).unwrap();
        let size = i32::from_le_bytes(id[40..44].try_into().unwrap()) as usize;
        let (mut daq_d, mut daq_f, mut steps) = (0.0_f64, 0.0_f64, 0_usize);
        while let Some(msg) = read_doubles(&mut s, size) {
            match msg[0] {
                10.0 => {
                    if end == End::HangUpAt(steps) {
                        return steps;
                    }
                    if end == End::InterruptAt(steps) {
                        rild_rths::interrupt::request();
                    }
                    let mut reply = vec![0.0_f64; size];
                    (reply[0], reply[1]) = (daq_d, daq_f);
                    let bytes: Vec<u8> = reply.iter().flat_map(|v| v.to_le_bytes()).collect();
                    if s.write_all(&bytes).is_err() {
                        return steps;
                    }
                }
                3.0 => {
                    steps += 1;
                    daq_d = 1e-3 * (0.05 * steps as f64).sin();
                    daq_f = -k * (daq_d - msg[1]);
                }
                _ => return steps,
            }
        }
        steps
    })
}

fn scratch() -> PathBuf {
    let d = std::env::temp_dir().join(format!("rild-site-staging-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A 0.5 s record at 200 Hz (1000 steps at the scenario's 0.5 ms), and the scenario running it.
fn scenario(dir: &Path) -> ActuatorRthsConfig {
    let record = dir.join("short.txt");
    let mut text = String::from("# dt_s: 0.005\n# npts: 101\n");
    for i in 0..101 {
        let t = f64::from(i) * 0.005;
        let accel = 2.0 * (2.0 * std::f64::consts::PI * 2.0 * t).sin();
        writeln!(text, "{t:.4} {accel:.6}").unwrap();
    }
    std::fs::write(&record, text).unwrap();
    let path = rild_structures::fixtures_dir().join("scenarios/base-isolated.ron");
    let mut config: ActuatorRthsConfig = rild_study_kit::read_scenario(&path).unwrap();
    config.records = vec![rild_study_kit::Edits::record(record.to_str().unwrap(), 1.0)];
    config
}

fn options(config: &ActuatorRthsConfig, port: u16, out: &Path) -> SiteOptions {
    SiteOptions {
        adapter: AdapterSettings {
            port,
            stiffness_n_per_m: 1e6,
            connect_timeout_s: 0.5,
            step_timeout_s: 2.0,
            ..AdapterSettings::default()
        },
        controller: "cfb".to_owned(),
        record: config.records[0].name.clone(),
        out_dir: out.to_owned(),
    }
}

/// Serves one run against a stand-in that ends as `end` says.
fn run(config: &ActuatorRthsConfig, out: &Path, end: End) -> rild_studies::opensees_site::SiteReport {
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let port = listener.local_addr().unwrap().port();
    let server = element(listener, 1e6, end);
    let report = serve(config, &options(config, port, out)).unwrap();
    let seen = server.join().unwrap();
    // A hang-up leaves the last trial the element saw unanswered, and an interrupt may stop the
    // site before or after it takes the answer to the step it was raised in.
    if end == End::Honest {
        assert_eq!(seen, report.steps_done, "the element and the site agree on the steps run");
    } else {
        assert!(seen.abs_diff(report.steps_done) <= 1, "element {seen}, site {}", report.steps_done);
    }
    report
}

/// Every file of a folder with its bytes, sorted.
fn contents(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (e.file_name().to_string_lossy().into_owned(), std::fs::read(e.path()).unwrap())
        })
        .collect();
    files.sort();
    files
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap()
}

/// Names in `parent` other than the ones given: staging folders left behind.
fn leftovers(parent: &Path, expected: &[&str]) -> Vec<String> {
    std::fs::read_dir(parent)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| !expected.contains(&n.as_str()))
        .collect()
}

#[test]
fn a_failed_or_interrupted_coupled_run_keeps_the_earlier_complete_folder() {
    let dir = scratch();
    let config = scenario(&dir);
    let out = dir.join("site");
    let incomplete = dir.join("site.incomplete");

    let first = run(&config, &out, End::Honest);
    assert!(first.completed && first.steps_done == first.steps && first.steps == 1001, "{first:?}");
    assert_eq!(summary(&out)["complete"], true);
    // The site's side of the balance only: the dampers' energy, the structure's terms null.
    let energy = &summary(&out)["energy"];
    assert!(energy["devices_j"][0].as_f64().is_some_and(f64::is_finite), "{energy}");
    assert!(energy["input_j"].is_null() && energy["coupling_j"].is_null(), "{energy}");
    let earlier = contents(&out);
    let names: Vec<&str> = earlier.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, [MARKER, "scenario.ron", "summary.json", "timeseries.csv"]);

    for (end, ended) in [(End::HangUpAt(300), "connection: "), (End::InterruptAt(400), "interlock: ")] {
        let report = run(&config, &out, end);
        rild_rths::interrupt::clear();
        assert!(!report.completed && report.ended.starts_with(ended), "{}", report.ended);
        assert!(report.steps_done < report.steps, "{report:?}");
        assert_eq!(contents(&out), earlier, "the earlier complete folder is untouched");
        let kept = summary(&incomplete);
        assert_eq!(kept["complete"], false);
        assert_eq!(kept["report"]["steps_done"], report.steps_done);
        assert!(incomplete.join(MARKER).is_file());
        let rows = std::fs::read_to_string(incomplete.join("timeseries.csv")).unwrap().lines().count();
        assert!(rows > 1, "the samples up to the stop are kept ({rows} lines)");
        assert_eq!(leftovers(&dir, &["short.txt", "site", "site.incomplete"]), Vec::<String>::new());
    }

    // No element at the port: the run fails before its loop, and leaves nothing of its own.
    let free = TcpListener::bind("127.0.0.1:0").unwrap().local_addr().unwrap().port();
    let err = serve(&config, &options(&config, free, &out)).unwrap_err().to_string();
    assert!(!err.is_empty());
    assert_eq!(contents(&out), earlier);
    assert_eq!(leftovers(&dir, &["short.txt", "site", "site.incomplete"]), Vec::<String>::new());

    // A complete run then replaces the folder and removes the incomplete one.
    let again = run(&config, &out, End::Honest);
    assert!(again.completed);
    assert_eq!(summary(&out)["complete"], true);
    assert_eq!(leftovers(&dir, &["short.txt", "site"]), Vec::<String>::new());
    std::fs::remove_dir_all(&dir).unwrap();
}
