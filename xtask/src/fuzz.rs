//! `cargo xtask fuzz [--seconds N] [--target NAME]…`: runs the libFuzzer targets of `fuzz/`
//! (the three record readers, the structure and scenario loaders, `--set` parsing) for a
//! bounded time each, seeded from `fixtures/`. Installs `cargo-fuzz` from crates.io and the
//! nightly toolchain through rustup when they are missing (the `-Z` sanitizer flags cargo-fuzz
//! passes need nightly); without rustup it falls back to the stable toolchain with
//! `RUSTC_BOOTSTRAP=1`. The normal build never compiles `fuzz/` (excluded from the workspace). A crash is saved under `fuzz/artifacts/<target>/` and
//! the command fails: turn the input into a regression test.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Every target in `fuzz/Cargo.toml`.
pub const TARGETS: [&str; 6] =
    ["record_shared", "record_at2", "record_knet", "structure_ron", "scenario_ron", "set_override"];

/// Arguments of `fuzz`.
#[derive(clap::Args)]
pub struct Args {
    /// Seconds per target (libFuzzer's `-max_total_time`).
    #[arg(long, default_value_t = 60)]
    pub seconds: u64,
    /// Targets to run (repeatable; default all).
    #[arg(long = "target")]
    pub targets: Vec<String>,
}

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().map_or_else(|| PathBuf::from("."), Path::to_path_buf)
}

fn succeeds(command: &mut Command) -> bool {
    command.output().is_ok_and(|o| o.status.success())
}

/// Seeds for `target` from the fixtures, written into its corpus folder.
fn seed(root: &Path, target: &str, corpus: &Path) -> crate::Result {
    std::fs::create_dir_all(corpus)?;
    let fixtures = root.join("fixtures");
    let mut seeds: Vec<(String, String)> = Vec::new();
    let head = |path: &Path, lines: usize| -> crate::Result<String> {
        Ok(std::fs::read_to_string(path)?.lines().take(lines).collect::<Vec<_>>().join("\n"))
    };
    match target {
        "record_shared" => {
            for entry in std::fs::read_dir(fixtures.join("ground-motions"))? {
                let path = entry?.path();
                if path.extension().is_some_and(|e| e == "txt") {
                    // The header and the first rows: libFuzzer mutates short inputs best.
                    let mut text = head(&path, 40)?;
                    let npts = text.lines().filter(|l| !l.starts_with('#')).count();
                    text = text
                        .lines()
                        .map(|l| if l.starts_with("# npts") { format!("# npts: {npts}") } else { l.to_owned() })
                        .collect::<Vec<_>>()
                        .join("\n");
                    seeds.push((path.file_stem().unwrap_or_default().to_string_lossy().into_owned(), text));
                }
            }
        }
        "record_at2" => seeds.push((
            "peer".into(),
            "PEER NGA STRONG MOTION DATABASE RECORD\nIMPERIAL VALLEY 05/19/40, EL CENTRO ARRAY #9, 180\nACCELERATION TIME SERIES IN UNITS OF G\nNPTS=  8,   DT=  .0100 SEC\n  .0063  .0036  .0024  .0016  .0013\n  .0012  .0010 -.0004\n".into(),
        )),
        "record_knet" => seeds.push((
            "knet".into(),
            "Origin Time       2011/03/11 14:46:00\nLat.              38.103\nLong.             142.860\nDepth. (km)       24\nMag.              9.0\nStation Code      MYG004\nStation Lat.      38.7292\nStation Long.     141.0217\nStation Height(m) 230\nRecord Time       2011/03/11 14:46:31\nSampling Freq(Hz) 100Hz\nDuration Time(s)  0.08\nDir.              N-S\nScale Factor      3920(gal)/6182761\nMax. Acc. (gal)   0.1\nLast Correction   2011/03/11 14:46:16\nMemo.\n  -2  -1  0  3  5  2  -4  -3\n".into(),
        )),
        "structure_ron" => {
            for entry in std::fs::read_dir(fixtures.join("structures"))? {
                let path = entry?.path();
                seeds.push((path.file_stem().unwrap_or_default().to_string_lossy().into_owned(), std::fs::read_to_string(&path)?));
            }
        }
        "scenario_ron" => {
            let path = fixtures.join("scenarios").join("base-isolated.ron");
            seeds.push(("base-isolated".into(), std::fs::read_to_string(path)?));
        }
        "set_override" => {
            for (name, text) in [
                ("deadband", "tracking_deadband_n=5000"),
                ("noise", "sensors.force.noise_rms=200"),
                ("range", "adaptive.sampling_range_s=3.4\ndt_s=0.001"),
                ("record", "records[0].scale=0.5"),
            ] {
                seeds.push((name.into(), text.into()));
            }
        }
        other => return Err(format!("unknown fuzz target `{other}`; targets: {}", TARGETS.join(", ")).into()),
    }
    for (name, text) in seeds {
        std::fs::write(corpus.join(format!("seed-{name}")), text)?;
    }
    Ok(())
}

/// Installs what is missing and runs each target.
pub fn run(args: &Args) -> crate::Result {
    let root = workspace_root();
    let fuzz_dir = root.join("fuzz");
    if !succeeds(Command::new("cargo").args(["fuzz", "--version"])) {
        eprintln!("installing cargo-fuzz from crates.io (once)");
        let status = Command::new("cargo").args(["install", "cargo-fuzz", "--locked"]).status()?;
        if !status.success() {
            return Err("cargo install cargo-fuzz failed".into());
        }
    }
    let mut nightly = succeeds(Command::new("rustup").args(["run", "nightly", "rustc", "--version"]));
    if !nightly && succeeds(Command::new("rustup").arg("--version")) {
        eprintln!("installing the nightly toolchain through rustup (once)");
        nightly = Command::new("rustup")
            .args(["toolchain", "install", "nightly", "--profile", "minimal"])
            .status()?
            .success();
    }
    let targets: Vec<&str> = if args.targets.is_empty() {
        TARGETS.to_vec()
    } else {
        args.targets.iter().map(String::as_str).collect()
    };
    for target in targets {
        let corpus = fuzz_dir.join("corpus").join(target);
        seed(&root, target, &corpus)?;
        eprintln!(
            "== fuzz {target} for {} s ({})",
            args.seconds,
            if nightly { "nightly" } else { "stable, RUSTC_BOOTSTRAP=1" }
        );
        let mut command = Command::new("cargo");
        if nightly {
            command.arg("+nightly");
        } else {
            command.env("RUSTC_BOOTSTRAP", "1");
        }
        // 2 GiB resident at most: a reader that sizes a buffer by a header count fails here
        // even below the 4 GiB budget, as an out-of-memory crash.
        let status = command
            .current_dir(&fuzz_dir)
            .args(["fuzz", "run", target])
            .arg(&corpus)
            .args(["--", &format!("-max_total_time={}", args.seconds), "-rss_limit_mb=2048", "-max_len=8192"])
            .status()?;
        if !status.success() {
            return Err(format!(
                "fuzz target {target} found a crash: see fuzz/artifacts/{target}/ and make it a regression test"
            )
            .into());
        }
    }
    Ok(())
}
