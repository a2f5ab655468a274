//! The benchmark sweep (cases × controllers × nominal and perturbed plants), its JSON and text
//! tables; its figures and CSV are in [`super::outputs`].

use std::fmt::Write as _;

use rild_devices::BenchmarkPlantConfig;
use serde::Serialize;

use rild_structures::GroundMotion;
use rild_study_kit::Observer;

use super::cases::BuildingCase;
use super::controller::{ControllerKind, ControllerRole};
use super::criteria::Criteria;
use super::problem::DT_S;
use super::problem::Problem;
use super::recording::Recording;
use super::simulation::{LoopSettings, run};
use rild_rths::RthsError;
use rild_rths::compensator::Compensator;

/// Offset added to the seed for perturbed plant `i`: plant `i` is
/// `BenchmarkPlantConfig::perturbed(seed + PLANT_SEED_OFFSET + i)`, away from the noise seeds
/// `seed` and `seed + 1`.
pub const PLANT_SEED_OFFSET: u64 = 1000;

/// What to run.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepOptions {
    /// Case numbers (1–4).
    pub cases: Vec<usize>,
    /// Controllers.
    pub controllers: Vec<ControllerKind>,
    /// Number of perturbed plants per case (the nominal plant always runs too).
    pub perturbed: usize,
    /// Seed of the noise and of the perturbed plants.
    pub seed: u64,
    /// Cut the record to this duration (s); `None` runs all 41.18 s.
    pub duration_s: Option<f64>,
}

impl Default for SweepOptions {
    fn default() -> Self {
        Self {
            cases: vec![1, 2, 3, 4],
            controllers: ControllerKind::ALL.to_vec(),
            perturbed: 20,
            seed: 1,
            duration_s: None,
        }
    }
}

/// Mean, minimum and maximum of each criterion over the perturbed plants.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Spread {
    /// Means.
    pub mean: Criteria,
    /// Minima.
    pub min: Criteria,
    /// Maxima.
    pub max: Criteria,
}

impl Spread {
    /// Over `runs` (`None` when empty).
    pub fn of(runs: &[Criteria]) -> Option<Self> {
        if runs.is_empty() {
            return None;
        }
        let mut mean = [0.0; 9];
        let mut min = [f64::INFINITY; 9];
        let mut max = [f64::NEG_INFINITY; 9];
        for r in runs {
            for (i, v) in r.values().into_iter().enumerate() {
                mean[i] += v / runs.len() as f64;
                min[i] = min[i].min(v);
                max[i] = max[i].max(v);
            }
        }
        Some(Self {
            mean: Criteria::from_values(mean),
            min: Criteria::from_values(min),
            max: Criteria::from_values(max),
        })
    }
}

/// One case × controller row of the JSON output.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CaseResult {
    /// Case number.
    pub case: usize,
    /// Controller name.
    pub controller: String,
    /// Whether it is the sample controller, the legacy RLS compensator or one of ours.
    pub role: ControllerRole,
    /// Runs of the pair: the nominal plant and every perturbed one.
    pub runs: usize,
    /// Runs an interlock stopped.
    pub stopped_runs: usize,
    /// J1–J9 with the nominal plant.
    pub nominal: Criteria,
    /// Spread over the perturbed plants (`null` when none ran).
    pub perturbed: Option<Spread>,
    /// True when no run (nominal or perturbed) tripped an interlock.
    pub all_stable: bool,
    /// Interlock messages of the runs that stopped (`"nominal: …"`, `"perturbed 3: …"`).
    #[serde(skip)]
    pub stops: Vec<String>,
    /// The controller's settings as built.
    #[serde(skip)]
    pub description: String,
}

/// `{"cases": [...]}`.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct BenchmarkSummary {
    /// One row per case and controller, case-major.
    pub cases: Vec<CaseResult>,
}

/// A case × controller pair with at least one run stopped by an interlock.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Failure {
    /// Case number.
    pub case: usize,
    /// Controller name.
    pub controller: String,
    /// Its role in the comparison.
    pub role: ControllerRole,
    /// Runs stopped, of `runs`.
    pub stopped_runs: usize,
    /// Runs of the pair.
    pub runs: usize,
    /// The first stop (`"nominal: …"`, `"perturbed 3: …"`).
    pub first: String,
}

impl BenchmarkSummary {
    /// Every pair with a stopped run, case-major, named by case and controller.
    pub fn failures(&self) -> Vec<Failure> {
        self.cases
            .iter()
            .filter(|r| r.stopped_runs > 0)
            .map(|r| Failure {
                case: r.case,
                controller: r.controller.clone(),
                role: r.role,
                stopped_runs: r.stopped_runs,
                runs: r.runs,
                first: r.stops.first().cloned().unwrap_or_default(),
            })
            .collect()
    }

    /// `(stopped, total)` runs of the controllers of `role`, over every case.
    pub fn stopped_runs(&self, role: ControllerRole) -> (usize, usize) {
        self.cases
            .iter()
            .filter(|r| r.role == role)
            .fold((0, 0), |(s, t), r| (s + r.stopped_runs, t + r.runs))
    }

    /// One line per role: how many of its runs completed, and which pairs stopped.
    pub fn stability_text(&self) -> String {
        let mut s = String::new();
        for (role, what) in [
            (ControllerRole::Ours, "our compensators"),
            (ControllerRole::Sample, "the sample controller"),
            (ControllerRole::Legacy, "the legacy RLS compensator (adaptive)"),
        ] {
            let (stopped, total) = self.stopped_runs(role);
            if total == 0 {
                continue;
            }
            let _ = write!(s, "{what}: {} of {total} runs completed", total - stopped);
            let failed: Vec<String> = self
                .failures()
                .into_iter()
                .filter(|f| f.role == role)
                .map(|f| format!("case {} {} ({} of {})", f.case, f.controller, f.stopped_runs, f.runs))
                .collect();
            if failed.is_empty() {
                let _ = writeln!(s);
            } else {
                let _ = writeln!(s, "; stopped: {}", failed.join(", "));
            }
        }
        s
    }
}

/// The nominal-plant recordings kept for figures and CSV.
#[derive(Clone, Debug)]
pub struct NominalRun {
    /// Case number.
    pub case: usize,
    /// Controller.
    pub controller: ControllerKind,
    /// Its recording.
    pub recording: Recording,
}

/// J1–J9 of perfect tracking without noise (controller-independent floors), per case.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TrackingFloor {
    /// Case number.
    pub case: usize,
    /// With the nominal specimen: partitioning and the held force only.
    pub nominal: Criteria,
    /// With each perturbed plant's specimen (`k_e`, `c_e` off nominal while the reference
    /// assumes the nominal ones).
    pub perturbed: Option<Spread>,
}

/// Everything a sweep produced.
#[derive(Clone, Debug)]
pub struct Sweep {
    /// The rows.
    pub summary: BenchmarkSummary,
    /// Perfect-tracking floors, per case.
    pub floors: Vec<TrackingFloor>,
    /// Nominal recordings, case-major.
    pub nominal: Vec<NominalRun>,
    /// The problems, in case order (they hold the reference responses).
    pub problems: Vec<Problem>,
    /// A stop request ended the sweep early: only the finished case × controller pairs are in
    /// `summary`.
    pub interrupted: bool,
}

/// Runs the sweep. `progress` is called after each run (every plant of every case ×
/// controller) with `(done, total)` runs. Sized against the memory budget before anything is
/// allocated; a stop request ([`rild_rths::interrupt`]) ends it after the current run, with
/// `interrupted` set and the rows of the case × controller pairs that finished.
pub fn sweep(
    options: &SweepOptions,
    cases: &[BuildingCase],
    record: &GroundMotion,
    observer: &dyn Observer,
) -> Result<Sweep, RthsError> {
    let plants_per_pair = options.perturbed.checked_add(1);
    let pairs = options.cases.len().checked_mul(options.controllers.len());
    let total_runs = plants_per_pair.zip(pairs).and_then(|(a, b)| a.checked_mul(b)).unwrap_or(usize::MAX);
    let per_plant = std::mem::size_of::<BenchmarkPlantConfig>()
        + std::mem::size_of::<Criteria>() * (1 + options.controllers.len());
    rild_structures::budget::check((options.perturbed as u128).saturating_mul(per_plant as u128), || {
        format!(
            "{} perturbed plants ({per_plant} bytes each with their criteria; {total_runs} runs in all)",
            options.perturbed
        )
    })?;
    let plants: Vec<BenchmarkPlantConfig> = (0..options.perturbed as u64)
        .map(|i| BenchmarkPlantConfig::perturbed(options.seed.wrapping_add(PLANT_SEED_OFFSET + i)))
        .collect();
    let settings = LoopSettings { noise_seed: options.seed, ..LoopSettings::default() };
    let mut out = Sweep {
        summary: BenchmarkSummary::default(),
        floors: Vec::new(),
        nominal: Vec::new(),
        problems: Vec::new(),
        interrupted: false,
    };
    let mut done = 0;
    observer.case_started("benchmark runs", total_runs);
    let mut tick = |out: &mut Sweep| {
        done += 1;
        observer.case_progress(done);
        out.interrupted = rild_rths::interrupt::requested();
        out.interrupted
    };
    for &number in &options.cases {
        let case = cases.iter().find(|c| c.number == number).ok_or(RthsError::Parameter {
            parameter: "case",
            value: number as f64,
            reason: "no such case in building-cases.json",
        })?;
        let problem =
            Problem::new(case.clone(), record, super::simulation::EL_CENTRO_SCALE, options.duration_s)?;
        let mut floor = Vec::with_capacity(plants.len());
        for plant in &plants {
            let rec = problem.perfect_tracking_with_specimen(
                plant.specimen_stiffness_n_per_m,
                plant.specimen_damping_n_s_per_m(),
            )?;
            floor.push(problem.criteria(&rec));
        }
        out.floors.push(TrackingFloor {
            case: number,
            nominal: problem.criteria(&problem.perfect_tracking()?),
            perturbed: Spread::of(&floor),
        });
        for &kind in &options.controllers {
            let controller = kind.build(DT_S)?;
            let description = controller.describe();
            let nominal = run(&problem, &BenchmarkPlantConfig::default(), controller, settings)?;
            if tick(&mut out) {
                out.problems.push(problem);
                return Ok(out);
            }
            let mut stops = Vec::new();
            if let Some(t) = nominal.trip() {
                stops.push(format!("nominal: {t}"));
            }
            let mut perturbed = Vec::with_capacity(plants.len());
            for (i, plant) in plants.iter().enumerate() {
                let rec = run(&problem, plant, kind.build(DT_S)?, settings)?;
                if let Some(t) = rec.trip() {
                    stops.push(format!("perturbed {i}: {t}"));
                }
                perturbed.push(problem.criteria(&rec));
                if tick(&mut out) {
                    out.problems.push(problem);
                    return Ok(out);
                }
            }
            out.summary.cases.push(CaseResult {
                case: number,
                controller: kind.name().to_owned(),
                role: kind.role(),
                runs: 1 + plants.len(),
                stopped_runs: stops.len(),
                nominal: problem.criteria(&nominal),
                perturbed: Spread::of(&perturbed),
                all_stable: stops.is_empty(),
                stops,
                description,
            });
            out.nominal.push(NominalRun { case: number, controller: kind, recording: nominal });
        }
        out.problems.push(problem);
    }
    Ok(out)
}

/// The text tables: per case, each controller's nominal J1–J9 and the perturbed mean, min
/// and max, and whether every run was stable.
/// `floors` adds, per case, the perfect-tracking rows ("perfect", no noise).
pub fn table(summary: &BenchmarkSummary, floors: &[TrackingFloor]) -> String {
    let mut s = String::new();
    let mut last_case = None;
    let line = |s: &mut String, name: &str, label: &str, c: &Criteria, stable: &str| {
        let _ = write!(s, "{name:<12} {label:<9}");
        for v in c.values() {
            let _ = write!(s, " {v:>7.3}");
        }
        let _ = writeln!(s, "  {stable}");
    };
    for r in &summary.cases {
        if last_case != Some(r.case) {
            if let Some(f) = last_case.and_then(|c| floors.iter().find(|f| f.case == c)) {
                write_floor(&mut s, f, &line);
            }
            last_case = Some(r.case);
            let _ = writeln!(s, "\ncase {} (J1 in ms, J2–J9 in %)", r.case);
            let _ = write!(s, "{:<12} {:<9}", "controller", "plant");
            for j in 1..=9 {
                let _ = write!(s, " {:>7}", format!("J{j}"));
            }
            let _ = writeln!(s, "  stable");
        }
        line(&mut s, &r.controller, "nominal", &r.nominal, if r.all_stable { "all" } else { "NO" });
        if let Some(p) = &r.perturbed {
            line(&mut s, "", "mean", &p.mean, "");
            line(&mut s, "", "min", &p.min, "");
            line(&mut s, "", "max", &p.max, "");
        }
        let stopped = r.stops.len();
        if let Some(first) = r.stops.first() {
            let _ = writeln!(s, "    {stopped} run(s) stopped; first: {first}");
        }
    }
    if let Some(f) = last_case.and_then(|c| floors.iter().find(|f| f.case == c)) {
        write_floor(&mut s, f, &line);
    }
    s
}

fn write_floor(s: &mut String, f: &TrackingFloor, line: &impl Fn(&mut String, &str, &str, &Criteria, &str)) {
    line(s, "perfect", "nominal", &f.nominal, "");
    if let Some(p) = &f.perturbed {
        line(s, "", "mean", &p.mean, "");
        line(s, "", "min", &p.min, "");
        line(s, "", "max", &p.max, "");
    }
}
