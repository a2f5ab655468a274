//! Running the whole study, its metrics, the findings and the files it writes.

use std::collections::BTreeMap;

use rild_structures::{NoiseLevel, WhiteNoiseConfig};
use serde::Serialize;

use super::frequency::{LinearLaw, Transmissibility, exact_grid, noncausal_response};
use super::scenario::SuspensionScenario;
use super::simulate::{Response, RoadRecord, simulate};
use super::{Controller, Kind, Vehicle, controllers, force_law, kalman_mcfb};
use rild_study_kit::Observer;

use crate::StudyError;

mod adaptive;
mod criterion;
mod findings;
mod summary;
mod text;

use adaptive::adaptive_drive;
pub use adaptive::adaptive_force_laws;
pub use criterion::{Gains, SENSITIVITY_FACTORS, Sensitivity};
pub use findings::findings;
use findings::{inputs, label};
pub use summary::{Peak, Quantities, RunSummary, TransmissibilityPeaks, summarise};
use summary::{peaks, rms};

/// MCFB on Kalman estimates against MCFB on the true states, one speed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct KalmanComparison {
    /// Speed (km/h).
    pub speed_kmh: f64,
    /// Road velocity density the filter assumes (m²/s).
    pub road_velocity_density_m2_per_s: f64,
    /// MCFB on the true states.
    pub true_states: RunSummary,
    /// MCFB on the estimates.
    pub kalman: RunSummary,
    /// RMS(force_kalman − force_true)/RMS(force_true).
    pub nrmse_force_vs_true_states: f64,
}

/// The adaptive drive's results.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AdaptiveDrive {
    /// Distance (m).
    pub distance_m: f64,
    /// Duration (s).
    pub duration_s: f64,
    /// One row per controller.
    pub runs: Vec<RunSummary>,
    /// Mean estimate (Hz) while moving, per adaptive law: `[ω̂ or ω̂₁, ω̂₂]`.
    pub mean_estimates_hz: BTreeMap<String, [f64; 2]>,
}

/// One finding of the source, judged on our numbers.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Finding {
    /// The source's statement.
    pub statement: String,
    /// Whether our runs support it on every input.
    pub holds: bool,
    /// The numbers.
    pub evidence: String,
}

/// One force–deflection loop: controller, deflection (m), force (N).
pub type Loop = (String, Vec<f64>, Vec<f64>);
/// A finding's test on one input: whether it holds there, and the numbers.
type PerInput<'a> = &'a dyn Fn(&str, Option<f64>) -> Option<(bool, String)>;

/// The signals the figures draw (decimated where long).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FigureData {
    /// Per speed: `(speed, [(controller, deflection window, force window)])`.
    pub hysteresis: Vec<(f64, Vec<Loop>)>,
    /// Kalman comparison at the robustness speed: time, A_s true-state MCFB, A_s Kalman MCFB,
    /// deflection both.
    pub kalman: Vec<(String, Vec<f64>)>,
    /// The drive: time, speed, class, then per controller deflection and the estimates.
    pub drive: Vec<(String, Vec<f64>)>,
}

/// Everything the study computed.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    /// `suspension`.
    pub scenario: String,
    /// Structure fixture.
    pub structure: String,
    /// Loop step (s).
    pub dt_s: f64,
    /// Modal frequencies `[body bounce, wheel hop]` (Hz).
    pub modal_frequencies_hz: [f64; 2],
    /// Skyhook and groundhook gains.
    pub gains: Gains,
    /// H1 transmissibilities from the white-noise runs: `frequency_hz` and one entry per controller.
    pub transmissibility: serde_json::Value,
    /// Exact transmissibilities of the linear laws on their own (dense log) grid, `frequency_hz`
    /// included.
    pub transmissibility_exact: serde_json::Value,
    /// Peaks of every transmissibility.
    pub transmissibility_peaks: Vec<TransmissibilityPeaks>,
    /// Every controller × input.
    pub runs: Vec<RunSummary>,
    /// Sprung-mass sweep.
    pub robustness: Vec<RunSummary>,
    /// Kalman comparison per speed.
    pub kalman: Vec<KalmanComparison>,
    /// Stop-and-go drive.
    pub adaptive: AdaptiveDrive,
    /// The source's findings.
    pub findings: Vec<Finding>,
    /// Figure data (not serialised).
    #[serde(skip)]
    pub figures: FigureData,
    /// Transmissibility curves by name for the figures (not serialised).
    #[serde(skip)]
    pub curves: Vec<(String, bool, Transmissibility)>,
    /// The H1 frequency grid (Hz): the Welch bins in the band.
    #[serde(skip)]
    pub frequency_hz: Vec<f64>,
    /// The exact curves' grid (Hz).
    #[serde(skip)]
    pub exact_frequency_hz: Vec<f64>,
    /// H1 resolution (Hz): one Welch bin.
    pub h1_resolution_hz: f64,
    /// Time series at the robustness speed for the CSV (name, column).
    #[serde(skip)]
    pub timeseries: Vec<(String, Vec<f64>)>,
}

fn road_records(s: &SuspensionScenario) -> Result<(RoadRecord, Vec<RoadRecord>), StudyError> {
    let noise = WhiteNoiseConfig {
        band_low_hz: s.white_noise.band_low_hz,
        band_high_hz: s.white_noise.band_high_hz,
        duration_s: s.white_noise.duration_s,
        level: NoiseLevel::Rms(s.white_noise.rms_m),
        seed: s.white_noise.seed,
    }
    .build(s.dt_s)
    .map_err(|source| StudyError::Record { record: "white noise".into(), source })?;
    let white = RoadRecord::periodic_from_displacement(s.dt_s, noise.samples);
    let profile =
        s.road.generate().map_err(|source| StudyError::Record { record: "ISO 8608 road".into(), source })?;
    let roads = s
        .speeds_kmh
        .iter()
        .map(|v| {
            let input = profile.to_time(v / 3.6, s.dt_s).map_err(|source| StudyError::Record {
                record: format!("ISO 8608 road at {v} km/h"),
                source,
            })?;
            Ok(RoadRecord::new(s.dt_s, input.displacement_m, input.velocity_m_per_s, false))
        })
        .collect::<Result<Vec<_>, StudyError>>()?;
    Ok((white, roads))
}

/// `|H1|` of `y` against the road of `r` at the Welch bins `grid` (segments of
/// `transmissibility.segment_samples`, Hann, 50 % overlap).
fn h1_curve(s: &SuspensionScenario, r: &Response, y: &[f64], grid: &[usize]) -> Result<Vec<f64>, StudyError> {
    let seg = s.transmissibility.segment_samples;
    rild_dsp::welch_h1(&r.road_m, y, r.dt_s, seg, seg / 2)
        .map(|e| grid.iter().map(|&k| e.transfer[k].norm()).collect::<Vec<_>>())
        .map_err(|source| StudyError::Signal { context: "H1 transmissibility", source })
}

fn h1(s: &SuspensionScenario, r: &Response, grid: &[usize]) -> Result<Transmissibility, StudyError> {
    let est = |y: &[f64]| h1_curve(s, r, y, grid);
    Ok(Transmissibility {
        z_s: est(&r.sprung_m)?,
        z_u: est(&r.unsprung_m)?,
        a_s: est(&r.sprung_accel_m_per_s2)?,
        a_u: est(&r.unsprung_accel_m_per_s2)?,
    })
}

/// Runs the study (validated), reporting each simulation as a unit of the whole to `observer`.
#[allow(
    clippy::too_many_lines,
    reason = "not yet split (issue 31 item 5): its sections share the progress counter `tick` and the roads"
)]
pub fn run(s: &SuspensionScenario, observer: &dyn Observer) -> Result<Report, StudyError> {
    let vehicle = Vehicle::load(&s.structure)?;
    let car = vehicle.parameters();
    let tire = (car.tire_stiffness_n_per_m, car.tire_damping_n_s_per_m);
    let eta = s.loss_factor;
    let [f1, f2] = vehicle.modal_frequencies_hz();
    let (white, roads) = road_records(s)?;
    let nominal = controllers(s, (f64::NAN, f64::NAN));
    let total = 4
        + (nominal.len() + 3) * (1 + roads.len())
        + s.robustness.sprung_mass_factors.len() * 7
        + roads.len()
        + 6
        + 2 * (s.criterion.iterations + 13)
        + 2 * criterion::SENSITIVITY_FACTORS.len();
    let mut done = 0;
    let mut tick = |what: &str| {
        done += 1;
        observer.case_started(what, total);
        observer.case_progress(done);
    };
    let sim = |v: &Vehicle, c: &Controller, road: &RoadRecord| {
        let mut law = force_law(s, &vehicle, c)?;
        simulate(&v.structure, &v.parameters(), road, &mut law)
    };

    // White noise: the ideal, MCFB, then the criterion gains.
    let ideal_white = noncausal_response(&vehicle.structure, tire, eta, &white)?;
    tick("white noise: noncausal ideal RILD");
    let mcfb = Controller::new("mcfb", Kind::Mcfb, false);
    let mcfb_white = sim(&vehicle, &mcfb, &white)?;

    // Transmissibility grids: the Welch bins inside the band for H1, a dense log grid for the
    // exact curves (their peaks are not bin-quantised).
    let seg = s.transmissibility.segment_samples;
    let df = 1.0 / (seg as f64 * s.dt_s);
    let (lo, hi) = s.transmissibility.band_hz;
    let grid: Vec<usize> = (1..=seg / 2).filter(|k| *k as f64 * df >= lo && *k as f64 * df <= hi).collect();
    let frequency_hz: Vec<f64> = grid.iter().map(|k| *k as f64 * df).collect();
    let exact_frequency_hz = exact_grid(s.transmissibility.band_hz);

    let gains = criterion::gains(
        &criterion::Inputs {
            scenario: s,
            vehicle: &vehicle,
            exact_grid: &exact_frequency_hz,
            simulate: &|c| sim(&vehicle, c, &white),
            h1_max: &|r, y| Ok(h1_curve(s, r, y, &grid)?.into_iter().fold(f64::NAN, f64::max)),
        },
        &mut tick,
    )?;
    let all = controllers(s, (gains.skyhook_n_s_per_m, gains.groundhook_n_s_per_m));

    let mut runs = Vec::new();
    let mut curves = Vec::new();
    let mut transmissibility = serde_json::Map::new();
    transmissibility.insert("frequency_hz".into(), serde_json::json!(frequency_hz));
    let mut add_curve =
        |name: &str, t: Transmissibility, curves: &mut Vec<(String, bool, Transmissibility)>| {
            transmissibility.insert(name.to_owned(), serde_json::json!(t));
            curves.push((name.to_owned(), false, t));
        };
    runs.push(summarise("noncausal", "white-noise", None, &ideal_white, Some(&ideal_white))?);
    add_curve("noncausal", h1(s, &ideal_white, &grid)?, &mut curves);
    for c in &all {
        let r = if c.name == "mcfb" { mcfb_white.clone() } else { sim(&vehicle, c, &white)? };
        tick(&format!("white noise: {}", c.name));
        runs.push(summarise(&c.name, "white-noise", None, &r, Some(&ideal_white))?);
        add_curve(&c.name, h1(s, &r, &grid)?, &mut curves);
    }
    drop(ideal_white);

    // Exact transmissibilities of the linear laws, on their own grid. The study's skyhook,
    // groundhook and hybrid are clipped to the dissipative quadrants (as in the source), which
    // is not linear: they have H1 only; their active (unclipped) forms are linear.
    let mut exact = serde_json::Map::new();
    exact.insert("frequency_hz".into(), serde_json::json!(exact_frequency_hz));
    let sky_active = |c: f64| LinearLaw::Skyhook { damping_n_s_per_m: c };
    let gnd_active = |c: f64| LinearLaw::Groundhook { damping_n_s_per_m: c };
    let mut linear = vec![
        ("noncausal", LinearLaw::IdealRild),
        ("passive", LinearLaw::Passive),
        ("cfb", LinearLaw::Cfb { filter_frequency_rad_s: vehicle.modes.frequencies_rad_s[0] }),
        ("mcfb", LinearLaw::Mcfb { first_mode_weight: 1.0, second_mode_weight: 1.0 }),
        ("skyhook-active", sky_active(s.skyhook_damping_n_s_per_m)),
        ("groundhook-active", gnd_active(s.groundhook_damping_n_s_per_m)),
    ];
    if gains.skyhook_active_n_s_per_m.is_finite() {
        linear.push(("skyhook-active-criterion", sky_active(gains.skyhook_active_n_s_per_m)));
    }
    if gains.groundhook_active_n_s_per_m.is_finite() {
        linear.push(("groundhook-active-criterion", gnd_active(gains.groundhook_active_n_s_per_m)));
    }
    for (name, law) in linear {
        let t = criterion::exact_on(&vehicle, law, eta, &exact_frequency_hz)?;
        exact.insert(name.to_owned(), serde_json::json!(t));
        curves.push((name.to_owned(), true, t));
    }
    tick("exact transmissibilities");
    let transmissibility_peaks = curves
        .iter()
        .map(|(name, is_exact, t)| {
            let (method, grid) =
                if *is_exact { ("exact", &exact_frequency_hz) } else { ("h1", &frequency_hz) };
            peaks(name, method, grid, t, [f1, f2])
        })
        .collect();

    // Roads.
    let hysteresis_names = ["noncausal", "cfb", "mcfb", "skyhook", "groundhook"];
    let window = (s.hysteresis_window_s / s.dt_s).round() as usize;
    let mut figures = FigureData::default();
    let mut timeseries = Vec::new();
    let mut kalman = Vec::new();
    let mut mcfb_true_by_speed = Vec::new();
    for (road, &speed) in roads.iter().zip(&s.speeds_kmh) {
        let ideal = noncausal_response(&vehicle.structure, tire, eta, road)?;
        tick(&format!("road {speed} km/h: noncausal"));
        runs.push(summarise("noncausal", "road", Some(speed), &ideal, Some(&ideal))?);
        let start = (road.len() / 2).saturating_sub(window / 2);
        let end = (start + window).min(road.len());
        let mut loops = vec![(
            "noncausal".to_owned(),
            ideal.deflection_m[start..end].to_vec(),
            ideal.force_n[start..end].to_vec(),
        )];
        let keep_series = (speed - s.robustness.speed_kmh).abs() < 1e-9;
        let dec = s.csv_decimation;
        let decimate = |x: &[f64]| x.iter().step_by(dec).copied().collect::<Vec<_>>();
        if keep_series {
            timeseries.push((
                "time_s".to_owned(),
                (0..road.len()).step_by(dec).map(|k| k as f64 * s.dt_s).collect(),
            ));
            timeseries.push(("road_m".to_owned(), decimate(&road.displacement_m)));
            push_series(&mut timeseries, "noncausal", &ideal, &decimate);
        }
        for c in &all {
            let r = sim(&vehicle, c, road)?;
            tick(&format!("road {speed} km/h: {}", c.name));
            runs.push(summarise(&c.name, "road", Some(speed), &r, Some(&ideal))?);
            if hysteresis_names.contains(&c.name.as_str()) {
                loops.push((
                    c.name.clone(),
                    r.deflection_m[start..end].to_vec(),
                    r.force_n[start..end].to_vec(),
                ));
            }
            if keep_series {
                push_series(&mut timeseries, &c.name, &r, &decimate);
            }
            if c.name == "mcfb" {
                mcfb_true_by_speed.push(r);
            }
        }
        figures.hysteresis.push((speed, loops));
        // Kalman: MCFB on estimates.
        let (mut law, density) = kalman_mcfb(s, &vehicle, speed / 3.6)?;
        let r = simulate(&vehicle.structure, &car, road, &mut law)?;
        tick(&format!("road {speed} km/h: mcfb-kalman"));
        let truth = mcfb_true_by_speed.last().cloned().unwrap_or_default();
        let err: Vec<f64> = r.force_n.iter().zip(&truth.force_n).map(|(a, b)| a - b).collect();
        if keep_series {
            let t: Vec<f64> = (0..road.len()).map(|k| k as f64 * s.dt_s).collect();
            figures.kalman = vec![
                ("time_s".into(), t),
                ("a_s true states".into(), truth.sprung_accel_m_per_s2.clone()),
                ("a_s kalman".into(), r.sprung_accel_m_per_s2.clone()),
                ("force true states".into(), truth.force_n.clone()),
                ("force kalman".into(), r.force_n.clone()),
            ];
        }
        kalman.push(KalmanComparison {
            speed_kmh: speed,
            road_velocity_density_m2_per_s: density,
            true_states: summarise("mcfb", "road", Some(speed), &truth, Some(&ideal))?,
            kalman: summarise("mcfb-kalman", "road", Some(speed), &r, Some(&ideal))?,
            nrmse_force_vs_true_states: rms(&err) / rms(&truth.force_n),
        });
    }

    // Robustness: the designs stay those of the nominal car.
    let robust_road = {
        let profile = s
            .road
            .generate()
            .map_err(|source| StudyError::Record { record: "ISO 8608 road".into(), source })?;
        let v = s.robustness.speed_kmh;
        let input = profile
            .to_time(v / 3.6, s.dt_s)
            .map_err(|source| StudyError::Record { record: format!("ISO 8608 road at {v} km/h"), source })?;
        RoadRecord::new(s.dt_s, input.displacement_m, input.velocity_m_per_s, false)
    };
    let mut robustness = Vec::new();
    for &factor in &s.robustness.sprung_mass_factors {
        let v = vehicle.with_sprung_mass_factor(factor)?;
        let ideal = noncausal_response(&v.structure, tire, eta, &robust_road)?;
        let mut row =
            summarise("noncausal", "road-robustness", Some(s.robustness.speed_kmh), &ideal, Some(&ideal))?;
        row.sprung_mass_factor = factor;
        robustness.push(row);
        tick(&format!("robustness m_s x {factor}: noncausal"));
        for c in all.iter().filter(|c| !c.semi_active && !c.name.ends_with("criterion")) {
            let mut law = force_law(s, &vehicle, c)?;
            let r = simulate(&v.structure, &v.parameters(), &robust_road, &mut law)?;
            let mut row =
                summarise(&c.name, "road-robustness", Some(s.robustness.speed_kmh), &r, Some(&ideal))?;
            row.sprung_mass_factor = factor;
            robustness.push(row);
            tick(&format!("robustness m_s x {factor}: {}", c.name));
        }
    }

    let (adaptive, drive_figure) = adaptive_drive(s, &vehicle, &mut tick)?;
    figures.drive = drive_figure;
    let findings = findings(&runs);
    Ok(Report {
        scenario: "suspension".into(),
        structure: s.structure.clone(),
        dt_s: s.dt_s,
        modal_frequencies_hz: [f1, f2],
        gains,
        transmissibility: serde_json::Value::Object(transmissibility),
        transmissibility_exact: serde_json::Value::Object(exact),
        transmissibility_peaks,
        runs,
        robustness,
        kalman,
        adaptive,
        findings,
        figures,
        curves,
        frequency_hz,
        exact_frequency_hz,
        h1_resolution_hz: df,
        timeseries,
    })
}

fn push_series(
    out: &mut Vec<(String, Vec<f64>)>,
    name: &str,
    r: &Response,
    decimate: &dyn Fn(&[f64]) -> Vec<f64>,
) {
    out.push((format!("{name}.z_s_m"), decimate(&r.sprung_m)));
    out.push((format!("{name}.z_u_m"), decimate(&r.unsprung_m)));
    out.push((format!("{name}.a_s_m_per_s2"), decimate(&r.sprung_accel_m_per_s2)));
    out.push((format!("{name}.deflection_m"), decimate(&r.deflection_m)));
    out.push((format!("{name}.force_n"), decimate(&r.force_n)));
}

type DriveFigure = Vec<(String, Vec<f64>)>;
