//! The benchmark as a study (`cargo xtask run benchmark`, alias `cargo xtask rths benchmark`):
//! its scenario (cases, controllers, perturbed plants, seed, duration), the sweep, the printed
//! tables and the outputs (`summary.json`, `timeseries.csv`, figures, `scenario.ron`).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::PathBuf;

use rild_study_kit::outputs::{write_json, write_text};
use rild_study_kit::{Context, Edits, Outcome, Scenario, Study, scenario_to_ron};
use serde::{Deserialize, Serialize};

use super::cases::{BuildingCase, el_centro, fixtures_dir};
use super::controller::ControllerKind;
use super::problem::DT_S;
use super::report::{self, PLANT_SEED_OFFSET, Sweep, SweepOptions};
use super::signals::{
    CONVERTER_FULL_SCALE, CONVERTER_STEP, DISPLACEMENT_NOISE_POWER, FORCE_NOISE_POWER, NOISE_HOLD_S,
};
use super::simulation::{BENCHMARK_LIMITS, EL_CENTRO_SCALE};
use crate::StudyError;

/// The scenario file (`fixtures/scenarios/benchmark.ron`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BenchmarkScenario {
    /// Case numbers (1–4).
    pub cases: Vec<usize>,
    /// Controllers by name (`sample`, `ff-pi`, `model-based`, `adaptive`, `adaptive-ff`, `poly3`).
    pub controllers: Vec<String>,
    /// Perturbed plants per case, besides the nominal one.
    pub perturbed: usize,
    /// Seed of the sensor noise and of the perturbed plants.
    pub seed: u64,
    /// Cut the record to this many seconds (`None`: the whole 41.18 s).
    pub duration_s: Option<f64>,
}

impl BenchmarkScenario {
    /// The sweep's options: the controllers resolved by name, in order, each once.
    pub fn options(&self) -> Result<SweepOptions, StudyError> {
        let mut controllers = Vec::new();
        for name in &self.controllers {
            let kind = ControllerKind::from_name(name)?;
            if !controllers.contains(&kind) {
                controllers.push(kind);
            }
        }
        Ok(SweepOptions {
            cases: self.cases.clone(),
            controllers,
            perturbed: self.perturbed,
            seed: self.seed,
            duration_s: self.duration_s,
        })
    }
}

impl Scenario for BenchmarkScenario {
    fn validate(&self) -> Result<(), StudyError> {
        if self.cases.is_empty() {
            return Err(StudyError::parameter("cases", 0.0, "at least one case is needed"));
        }
        for (i, &case) in self.cases.iter().enumerate() {
            if !(1..=4).contains(&case) {
                return Err(StudyError::parameter(
                    format!("cases[{i}]"),
                    case as f64,
                    "must be 1, 2, 3 or 4",
                ));
            }
        }
        if self.controllers.is_empty() {
            return Err(StudyError::parameter("controllers", 0.0, "at least one controller is needed"));
        }
        if let Some(d) = self.duration_s {
            crate::positive("duration_s", d)?;
        }
        self.options().map(drop)
    }
}

/// The study.
#[derive(Clone, Copy, Debug)]
pub struct Benchmark;

/// What the benchmark's run produced.
#[derive(Debug)]
pub struct BenchmarkOutcome {
    /// The sweep: every case × controller's criteria, the perfect-tracking floors, the nominal
    /// runs' recordings.
    pub sweep: Sweep,
    /// The folder written.
    pub folder: PathBuf,
}

impl Outcome for BenchmarkOutcome {
    /// `{"cases": [...]}`.
    fn json(&self) -> Result<String, StudyError> {
        rild_study_kit::study::pretty_json(&self.sweep.summary)
    }

    fn folders(&self) -> Vec<PathBuf> {
        vec![self.folder.clone()]
    }
}

impl Study for Benchmark {
    const NAME: &'static str = "benchmark";
    const DESCRIPTION: &'static str = "the RTHS benchmark control problem (Silva et al. 2020): cases 1–4, our compensators against the sample controller";

    type Scenario = BenchmarkScenario;
    type Outcome = BenchmarkOutcome;

    /// `--controller` chooses among the benchmark's controllers; the other shorthands have no
    /// meaning here.
    fn edit(scenario: &mut BenchmarkScenario, edits: &Edits) -> Result<(), StudyError> {
        Edits { controllers: None, ..edits.clone() }.refuse_shorthands(Self::NAME)?;
        if let Some(names) = &edits.controllers {
            scenario.controllers = names
                .iter()
                .flat_map(|n| n.split(','))
                .flat_map(|n| {
                    if n == "all" {
                        ControllerKind::ALL.iter().map(|k| k.name().to_owned()).collect()
                    } else {
                        vec![n.trim().to_owned()]
                    }
                })
                .collect();
        }
        Ok(())
    }

    fn run(scenario: &BenchmarkScenario, ctx: &Context<'_>) -> Result<BenchmarkOutcome, StudyError> {
        let options = scenario.options()?;
        let cases = BuildingCase::standard()?;
        let record = el_centro()?;
        // Writable before anything runs; the folder appears only when the sweep is complete.
        let staged = ctx.output.stage("")?;
        let started = std::time::Instant::now();
        let sweep = report::sweep(&options, &cases, &record, ctx.observer)?;
        ctx.observer.case_finished();
        let elapsed = started.elapsed().as_secs_f64();
        ctx.observer.report(&text(&options, &record, &sweep, elapsed));
        let written = super::outputs::write_outputs(staged.path(), &sweep)?;
        write_json(&staged.path().join("summary.json"), &summary_json(&options, &sweep))?;
        write_text(&staged.path().join("scenario.ron"), &(scenario_to_ron(scenario)? + "\n"))?;
        if sweep.interrupted {
            let kept = staged.keep_incomplete()?;
            return Err(StudyError::Scenario {
                path: kept.clone(),
                message: format!(
                    "interrupted after {} of the case × controller pairs; their outputs are in {} (summary.json has \"complete\": false)",
                    sweep.summary.cases.len(),
                    kept.display()
                ),
            });
        }
        let folder = staged.commit()?;
        ctx.observer.report(&format!(
            "wrote {} and {}",
            folder.join("summary.json").display(),
            written.join(", ")
        ));
        Ok(BenchmarkOutcome { sweep, folder })
    }
}

/// `summary.json`: the cases' criteria and the settings, with every stop named by case and
/// controller.
fn summary_json(options: &SweepOptions, sweep: &Sweep) -> serde_json::Value {
    serde_json::json!({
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
            "controllers": sweep.summary.cases.iter().map(|r| (r.controller.clone(), r.description.clone())).collect::<BTreeMap<_, _>>(),
            "perfect_tracking": sweep.floors,
            "stops": sweep.summary.cases.iter().flat_map(|r| r.stops.iter().map(move |s| format!("case {} {}: {s}", r.case, r.controller))).collect::<Vec<_>>(),
        },
        "stability": stability_json(&sweep.summary),
    })
}

/// Stopped runs by role (our compensators, the sample controller, the legacy RLS compensator)
/// and every pair that stopped, named by case and controller.
fn stability_json(summary: &super::report::BenchmarkSummary) -> serde_json::Value {
    use super::controller::ControllerRole;
    let role = |r: ControllerRole| {
        let (stopped, runs) = summary.stopped_runs(r);
        serde_json::json!({ "stopped_runs": stopped, "runs": runs })
    };
    serde_json::json!({
        "ours": role(ControllerRole::Ours),
        "sample": role(ControllerRole::Sample),
        "legacy": role(ControllerRole::Legacy),
        "failures": summary.failures(),
    })
}

/// The printed header, tables and run count.
fn text(
    options: &SweepOptions,
    record: &rild_structures::GroundMotion,
    sweep: &Sweep,
    elapsed_s: f64,
) -> String {
    let mut t = String::new();
    let _ = writeln!(
        t,
        "RTHS benchmark control problem (Silva et al. 2020), docs/rths.md \"The external check\""
    );
    let _ = writeln!(
        t,
        "record: El Centro 1940 NS ({}), scaled {EL_CENTRO_SCALE}, PGA {:.3} m/s² after scaling, resampled 0.02 s → {:.0} Hz by linear interpolation, {:.2} s",
        fixtures_dir().join("elcentro-1940-ns.txt").canonicalize().unwrap_or_default().display(),
        EL_CENTRO_SCALE * record.pga_m_per_s2(),
        1.0 / DT_S,
        options.duration_s.unwrap_or(record.duration_s()).min(record.duration_s()),
    );
    let _ = writeln!(
        t,
        "loop: RK4 substructure at {:.0} Hz, force one sample late; A/D on x_m and D/A on u: quantiser {CONVERTER_STEP:.3e}, saturation ±{CONVERTER_FULL_SCALE}; noise held {NOISE_HOLD_S} s, powers {DISPLACEMENT_NOISE_POWER:e} (x_m) and {FORCE_NOISE_POWER:e} (f_e), seed {}",
        1.0 / DT_S,
        options.seed
    );
    let limits = BENCHMARK_LIMITS;
    let _ = writeln!(
        t,
        "plants: nominal + {} perturbed (BenchmarkPlantConfig::perturbed(seed + {PLANT_SEED_OFFSET} + i)); limits {:.0} N, ±{:.0} mm, {:.0} mm/s",
        options.perturbed,
        limits.actuator_force_n,
        limits.actuator_stroke_m * 1e3,
        limits.actuator_velocity_m_per_s * 1e3,
    );
    let _ = writeln!(t, "controllers (tuned once from the nominal plant, the same for every case):");
    let mut seen = Vec::new();
    for r in &sweep.summary.cases {
        if !seen.contains(&r.controller) {
            let _ = writeln!(t, "  {:<12} {}", r.controller, r.description);
            seen.push(r.controller.clone());
        }
    }
    t.push_str(&report::table(&sweep.summary, &sweep.floors));
    t.push_str(
        "\n(\"perfect\": the specimen follows the target exactly, no noise; its J4–J9 are what a perfect transfer system reaches: partitioning and held force on the nominal plant, plus, on perturbed plants, the specimen k_e, c_e differing from the nominal ones the reference assumes)\n",
    );
    let _ = write!(t, "\nstability (runs not stopped by an interlock):\n{}", sweep.summary.stability_text());
    let total_runs = sweep.summary.cases.len() * (options.perturbed + 1);
    let _ = write!(t, "\n{total_runs} runs in {elapsed_s:.1} s");
    t
}
