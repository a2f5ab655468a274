//! `cargo xtask rths benchmark [--case 1..4|all] [--controller NAME|all] [--perturbed N]
//! [--seed S] [--json] [--out DIR]`: the RTHS benchmark control problem (docs/rths.md, docs/studies.md §8).

use std::path::PathBuf;
use std::time::Instant;

use rild_studies::benchmark::cases::{BuildingCase, el_centro, fixtures_dir};
use rild_studies::benchmark::controller::ControllerKind;
use rild_studies::benchmark::outputs;
use rild_studies::benchmark::report::{self, SweepOptions};
use rild_studies::benchmark::signals::{
    CONVERTER_FULL_SCALE, CONVERTER_STEP, DISPLACEMENT_NOISE_POWER, FORCE_NOISE_POWER, NOISE_HOLD_S,
};
use rild_studies::benchmark::simulation::{BENCHMARK_LIMITS, DT_S, EL_CENTRO_SCALE};

/// Arguments of `rths benchmark`.
#[derive(clap::Args)]
pub struct Args {
    /// Case 1–4, or `all`.
    #[arg(long, default_value = "all")]
    pub case: String,
    /// Controller (`sample`, `ff-pi`, `model-based`, `adaptive`, `adaptive-ff`, `poly3`) or `all`; repeatable.
    #[arg(long, default_value = "all")]
    pub controller: Vec<String>,
    /// Number of perturbed plants per case, besides the nominal one.
    #[arg(long, default_value_t = 20)]
    pub perturbed: usize,
    /// Seed of the sensor noise and of the perturbed plants.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Cut the record to this many seconds (default: the whole 41.18 s).
    #[arg(long)]
    pub duration_s: Option<f64>,
    /// Print only `{"cases": [...]}`.
    #[arg(long)]
    pub json: bool,
    /// Output folder for summary.json, timeseries.csv and the figures.
    #[arg(long, default_value = "target/rild/rths-benchmark")]
    pub out: PathBuf,
}

fn parse_cases(text: &str) -> crate::Result<Vec<usize>> {
    if text == "all" {
        return Ok(vec![1, 2, 3, 4]);
    }
    let mut cases = Vec::new();
    for part in text.split(',') {
        match part.trim().parse::<usize>() {
            Ok(n @ 1..=4) => cases.push(n),
            _ => {
                return Err(
                    format!("--case {text:?}: expected 1, 2, 3, 4, a comma list of them, or all").into()
                );
            }
        }
    }
    Ok(cases)
}

fn parse_controllers(names: &[String]) -> crate::Result<Vec<ControllerKind>> {
    let mut out = Vec::new();
    for name in names.iter().flat_map(|n| n.split(',')) {
        if name == "all" {
            out.extend(ControllerKind::ALL);
        } else {
            out.push(ControllerKind::from_name(name.trim())?);
        }
    }
    out.dedup();
    Ok(out)
}

/// Runs the sweep, prints the tables (or the JSON) and writes the outputs.
pub fn run(args: &Args) -> crate::Result {
    let options = SweepOptions {
        cases: parse_cases(&args.case)?,
        controllers: parse_controllers(&args.controller)?,
        perturbed: args.perturbed,
        seed: args.seed,
        duration_s: args.duration_s,
    };
    let cases = BuildingCase::standard()?;
    let record = el_centro()?;
    // Writable before anything runs; the folder appears only when the sweep is complete.
    let staged = rild_studies::staging::StagedDir::create(&args.out)?;
    let start = Instant::now();
    let sweep = report::sweep(&options, &cases, &record, |done, total| {
        if !args.json {
            let elapsed = start.elapsed().as_secs_f64();
            let left = elapsed / done as f64 * (total - done) as f64;
            eprint!("\r{done}/{total} runs, {elapsed:.0} s elapsed, about {left:.0} s left   ");
        }
    })?;
    let total_runs: usize = sweep.summary.cases.len() * (options.perturbed + 1);
    let elapsed = start.elapsed().as_secs_f64();
    if args.json {
        println!("{}", serde_json::to_string_pretty(&sweep.summary)?);
    } else {
        eprintln!();
        println!("RTHS benchmark control problem (Silva et al. 2020), docs/rths.md \"The external check\"");
        println!(
            "record: El Centro 1940 NS ({}), scaled {EL_CENTRO_SCALE}, PGA {:.3} m/s² after scaling, resampled 0.02 s → {:.0} Hz by linear interpolation, {:.2} s",
            fixtures_dir().join("elcentro-1940-ns.txt").canonicalize().unwrap_or_default().display(),
            EL_CENTRO_SCALE * record.pga_m_per_s2(),
            1.0 / DT_S,
            options.duration_s.unwrap_or(record.duration_s()).min(record.duration_s()),
        );
        println!(
            "loop: RK4 substructure at {:.0} Hz, force one sample late; A/D on x_m and D/A on u: quantiser {CONVERTER_STEP:.3e}, saturation ±{CONVERTER_FULL_SCALE}; noise held {NOISE_HOLD_S} s, powers {DISPLACEMENT_NOISE_POWER:e} (x_m) and {FORCE_NOISE_POWER:e} (f_e), seed {}",
            1.0 / DT_S,
            options.seed
        );
        let limits = BENCHMARK_LIMITS;
        println!(
            "plants: nominal + {} perturbed (BenchmarkPlantConfig::perturbed(seed + {} + i)); limits {:.0} N, ±{:.0} mm, {:.0} mm/s",
            options.perturbed,
            report::PLANT_SEED_OFFSET,
            limits.actuator_force_n,
            limits.actuator_stroke_m * 1e3,
            limits.actuator_velocity_m_per_s * 1e3,
        );
        println!("controllers (tuned once from the nominal plant, the same for every case):");
        let mut seen = Vec::new();
        for r in &sweep.summary.cases {
            if !seen.contains(&r.controller) {
                println!("  {:<12} {}", r.controller, r.description);
                seen.push(r.controller.clone());
            }
        }
        print!("{}", report::table(&sweep.summary, &sweep.floors));
        println!(
            "\n(\"perfect\": the specimen follows the target exactly, no noise; its J4–J9 are what a perfect transfer system reaches: partitioning and held force on the nominal plant, plus, on perturbed plants, the specimen k_e, c_e differing from the nominal ones the reference assumes)"
        );
        println!("\n{total_runs} runs in {elapsed:.1} s");
    }
    let written = outputs::write_outputs(staged.path(), &sweep)?;
    let summary = serde_json::json!({
        "scenario": "rths-benchmark",
        "record": "elcentro-1940-ns",
        "scale": EL_CENTRO_SCALE,
        "dt_s": DT_S,
        "complete": !sweep.interrupted,
        "cases": sweep.summary.cases,
        "settings": {
            "perturbed": options.perturbed,
            "seed": options.seed,
            "duration_s": options.duration_s,
            "controllers": sweep.summary.cases.iter().map(|r| (r.controller.clone(), r.description.clone())).collect::<std::collections::BTreeMap<_, _>>(),
            "perfect_tracking": sweep.floors,
            "stops": sweep.summary.cases.iter().flat_map(|r| r.stops.iter().map(move |s| format!("case {} {}: {s}", r.case, r.controller))).collect::<Vec<_>>(),
        },
    });
    rild_studies::outputs::write_json(&staged.path().join("summary.json"), &summary)?;
    if sweep.interrupted {
        let kept = staged.keep_incomplete()?;
        return Err(format!(
            "interrupted after {} of the case × controller pairs; their outputs are in {} (summary.json has \"complete\": false)",
            sweep.summary.cases.len(),
            kept.display()
        )
        .into());
    }
    let dir = staged.commit()?;
    if !args.json {
        println!("wrote {} and {}", dir.join("summary.json").display(), written.join(", "));
    }
    Ok(())
}
