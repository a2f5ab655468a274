use super::*;

fn header() -> Header {
    Header {
        cpu: "AMD EPYC".to_owned(),
        logical_cpus: 2,
        virtual_machine: true,
        memory_gib: 23.54,
        rustc: "rustc 1.95.0 (59807616e 2026-04-14)".to_owned(),
        commit: "024e2e6abcde".to_owned(),
        tree_modified: false,
        started: "2026-12-24 00:10 UTC".to_owned(),
        finished: "2026-12-24 00:31 UTC".to_owned(),
        load_before: [6.86, 3.62, 3.02],
        load_after: [2.5, 3.0, 3.1],
        note: Some("two other builds running".to_owned()),
        command: "cargo xtask performance".to_owned(),
    }
}

fn output(command: &str, text: &str) -> Measured<Output> {
    Measured::Done(Output { command: command.to_owned(), text: text.to_owned() })
}

fn page() -> Page {
    // Wall times in ms; the thread was on a CPU for 9/10 of each.
    let ms = |ms: &[u64]| {
        ms.iter()
            .map(|&m| RunTime { wall: Duration::from_millis(m), cpu: Some(Duration::from_micros(900 * m)) })
            .collect::<Vec<_>>()
    };
    Page {
        header: header(),
        steps: Measured::Done(Steps {
            record: "kobe-jma-ns".to_owned(),
            scale: 0.3,
            step_count: 300_000,
            dt_s: 0.0005,
            repetitions: 3,
            // 60, 57 and 66 ms over 300 000 steps: 200, 190 and 220 ns per step, 180 ns median on CPU.
            loops: vec![LoopTime::of("adaptive-vd", &ms(&[60, 57, 66]), 300_000)],
            building: LoopTime::of("the building alone", &ms(&[15, 15, 15]), 300_000),
        }),
        instructions: Measured::Done(Instructions {
            valgrind: "valgrind-3.19.0".to_owned(),
            commands: vec!["valgrind --tool=callgrind … bench --repetitions 1 --json".to_owned()],
            steps: 300_000,
            full: 1973.4,
            building: 731.0,
            functions: vec![("tanh".to_owned(), 76.2)],
        }),
        main_job: Measured::Done(MainJob {
            command: "xtask rths base-isolated --out DIR".to_owned(),
            runs: vec![(1.9, Some(3.1)), (0.87, Some(1.6)), (1.2, None)],
        }),
        paced: Measured::Done(vec![PacedRow {
            pacing: "spin".to_owned(),
            command: "xtask rths base-isolated --paced".to_owned(),
            steps: 72_001,
            deadline_misses: 36,
            p50_ns: 880,
            p99_ns: 4_200,
            p999_ns: 6_700,
            max_ns: 52_000,
        }]),
        opensees: Measured::NotRun("`python3` cannot import openseespy".to_owned()),
        coupled: output("run.sh DIR", "round trip per step: mean 30.0 µs\n"),
        criterion: Measured::Done(vec![CriterionRun {
            command: "cargo bench -p rild-studies --bench step".to_owned(),
            package: "rild-studies".to_owned(),
            unit: "one RTHS step".to_owned(),
            rows: vec![
                CriterionRow {
                    id: "base-isolated step, adaptive-vd".to_owned(),
                    ns_per_unit: 200.0,
                    target_ns: Some(100.0),
                },
                CriterionRow {
                    id: "base-isolated step, adaptive-vd, two loops interleaved".to_owned(),
                    ns_per_unit: 500.0,
                    target_ns: None,
                },
                CriterionRow { id: "allpass/f64".to_owned(), ns_per_unit: 1.7, target_ns: Some(3.0) },
            ],
        }]),
        firmware: output(
            "xtask firmware-check --out DIR",
            "QEMU 7.2\n\n| case | n |\n|---|---|\n| cfb | 30 |\n\nlast line\n",
        ),
        python: Measured::NotRun("skipped (`--skip`)".to_owned()),
    }
}

#[test]
fn the_header_names_host_date_load_toolchain_and_commit() {
    let text = render(&page());
    for line in [
        "| host | AMD EPYC, 2 logical CPUs, virtual machine, 23.5 GiB of memory |",
        "| date | 2026-12-24 00:10 UTC to 2026-12-24 00:31 UTC |",
        "| load average (1, 5, 15 min) | before 6.86, 3.62, 3.02; after 2.50, 3.00, 3.10 |",
        "| conditions | two other builds running |",
        "| toolchain | rustc 1.95.0 (59807616e 2026-04-14) |",
        "| commit | 024e2e6abcde (working tree clean) |",
        "| command | `cargo xtask performance` |",
    ] {
        assert!(text.lines().any(|l| l == line), "missing {line:?} in\n{text}");
    }
    // One header: a single level-one heading, and the host named once.
    assert_eq!(text.lines().filter(|l| l.starts_with("# ")).count(), 1);
    assert_eq!(text.matches("| host |").count(), 1);
}

#[test]
fn the_numbers_are_rendered_with_their_targets() {
    let text = render(&page());
    for line in [
        "| full step, adaptive-vd | 180.0 ns | 200.0 ns | 190.0 ns | 220.0 ns | 2778 | **missed** |",
        "| the building alone | 45.0 ns | 50.0 ns | 50.0 ns | 50.0 ns | 11111 | |",
        "| full step (adaptive-vd, `xtask::bench::full_run`) | 1 973 |",
        "| difference: the step outside a building of its own | 1 242 |",
        "| `tanh` | 76 |",
        "| 3 | 1.20 s | – |",
        "Median wall time 1.20 s; target ≤ 1.3 s: met.",
        "| spin | 72 001 | 36 (0.05 %) | 880.0 ns | 4.20 µs | 6.70 µs | 52.0 µs |",
        "| `base-isolated step, adaptive-vd` | 200.0 ns | ≤ 100.0 ns | **missed** |",
        "| `allpass/f64` | 1.7 ns | ≤ 3.0 ns | met |",
    ] {
        assert!(text.lines().any(|l| l == line), "missing {line:?} in\n{text}");
    }
    assert!(text.contains("cost 2.50 times one loop"), "{text}");
}

#[test]
fn every_section_names_its_command_or_why_it_was_not_run() {
    let text = render(&page());
    for needle in [
        "`cargo xtask performance` on the library's loops",
        "- `valgrind --tool=callgrind … bench --repetitions 1 --json`",
        "`xtask rths base-isolated --out DIR` as a child process",
        "- `xtask rths base-isolated --paced`",
        "Not measured in this run: `python3` cannot import openseespy.",
        "`run.sh DIR`",
        "### rild-studies\n\n`cargo bench -p rild-studies --bench step`, per one RTHS step:",
        "`xtask firmware-check --out DIR` printed:",
        "## Python\n\nNot measured in this run: skipped (`--skip`).",
    ] {
        assert!(text.contains(needle), "missing {needle:?} in\n{text}");
    }
}

#[test]
fn a_printout_keeps_its_tables_and_fences_its_text() {
    let mut out = String::new();
    embed(&mut out, "QEMU 7.2\nsecond\n\n| case | n |\n|---|---|\n| cfb | 30 |\nafter the table\n");
    assert_eq!(
        out,
        "```text\nQEMU 7.2\nsecond\n```\n\n| case | n |\n|---|---|\n| cfb | 30 |\n\n```text\nafter the table\n```\n"
    );
}

#[test]
fn times_and_counts_read_well() {
    assert_eq!(time(45.04), "45.0 ns");
    assert_eq!(time(4_200.0), "4.20 µs");
    assert_eq!(time(52_000.0), "52.0 µs");
    assert_eq!(time(608e6), "608.0 ms");
    assert_eq!(time(1.5e9), "1.50 s");
    assert_eq!(count(1_973.4), "1 973");
    assert_eq!(count(72_001.0), "72 001");
    assert_eq!(count(999.0), "999");
    assert_eq!(count(1_000_000.0), "1 000 000");
}
