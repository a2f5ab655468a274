//! The report's measurements of the modal analyses and of the four studies on the shared
//! runner (base-isolated, inter-story, shake-table specimen, shake-table inter-story).

use std::path::Path;

use rild_structures::Structure;

use rild_studies::base_isolated::BaseIsolated;
use rild_studies::config::ControllerSpec;
use rild_studies::experiment::Experiment;
use rild_studies::inter_story::InterStory;
use rild_studies::runner::RecordResult;
use rild_studies::shake_table_inter_story::ShakeTableInterStory;
use rild_studies::shake_table_specimen::ShakeTableSpecimen;
use rild_studies::summary::RunSummary;
use rild_study_kit::registry::run_typed;
use rild_study_kit::{Context, Output, Quiet, RunOptions, Study, StudyError, read_scenario};

use super::{Measured, Mode, Progress};

mod engineering;

/// What `--quick` changes in these studies.
pub(super) const SHORTENINGS: &[(&str, &str)] = &[
    (
        "base-isolated",
        "only the controllers the rows read (cfb, adaptive-vd, adaptive-ad, passive-on, the four warm-up variants adaptive-{vd,ad}-{hold,grow} and the three semi-active bounds); passive-off is not run",
    ),
    (
        "inter-story",
        "the 300 s Tohoku record is not run, and only cfb, adaptive-vd, adaptive-ad and their semi-active bounds (the controllers the rows read)",
    ),
    (
        "shake-table-specimen",
        "only cfb, adaptive-vd, passive-on and passive-off (the controllers the rows read)",
    ),
];

/// Short record names for ids.
pub(super) fn short_record(name: &str) -> &str {
    match name {
        "hachinohe-ns" => "hachinohe",
        "kobe-jma-ns" => "kobe",
        "northridge-sylmar-ns" => "northridge",
        "tohoku-myg004-ns" => "tohoku-ns",
        "tohoku-myg004-ew" => "tohoku-ew",
        n if n.starts_with("SUBSTITUTE") => "long-period",
        n => n,
    }
}

pub(super) fn all(
    mode: Mode,
    dir: &Path,
    m: &mut Measured,
    progress: Progress<'_>,
) -> Result<(), StudyError> {
    let mut progress = progress;
    m.timed("modal", mode, &mut progress, modal)?;
    m.timed(BaseIsolated::NAME, mode, &mut progress, |m| base_isolated(mode, dir, m))?;
    m.timed(InterStory::NAME, mode, &mut progress, |m| inter_story(mode, dir, m))?;
    m.timed(ShakeTableSpecimen::NAME, mode, &mut progress, |m| specimen(mode, dir, m))?;
    m.timed(ShakeTableInterStory::NAME, mode, &mut progress, |m| shake_table_inter_story(dir, m))
}

fn structure_error(context: &str) -> impl Fn(rild_structures::StructureError) -> StudyError + '_ {
    move |source| StudyError::Structure { context: context.to_owned(), source }
}

/// Frequencies and damping ratios of the fixtures (and of the 14-story building's parts).
fn modal(m: &mut Measured) -> Result<(), StudyError> {
    let put_modes = |m: &mut Measured, id: &str, s: &Structure, count: usize| -> Result<(), StudyError> {
        let modal = s.modal().map_err(structure_error(id))?;
        for (j, (f, z)) in modal.frequencies_hz.iter().zip(&modal.damping_ratios).take(count).enumerate() {
            let n = j + 1;
            m.put(&format!("modal/{id}/f{n}"), &format!("{id}: mode {n} frequency"), "Hz", *f);
            m.put(&format!("modal/{id}/zeta{n}"), &format!("{id}: mode {n} damping ratio"), "%", 100.0 * z);
        }
        Ok(())
    };
    for (name, count) in [
        ("base-isolated-5story", 3),
        ("base-isolated-5story-printed", 3),
        ("inter-story-isolated-14story", 6),
        ("inter-story-prototype-10dof", 5),
        ("isolated-specimen-sdof", 1),
        ("damping-comparison-sdof", 1),
        ("quarter-car", 2),
    ] {
        let s = Structure::load(name).map_err(structure_error(name))?;
        put_modes(m, name, &s, count)?;
    }
    let building = "inter-story-isolated-14story";
    let s = Structure::load(building).map_err(structure_error(building))?;
    let link = s.link_index("10").map_err(structure_error(building))?;
    // Which of modes 5 and 6 moves the isolation story (the source gives that as the reason for
    // its mode 5's low damping, §9.4 l.3091–3093): its drift over the largest story drift.
    let modal = s.modal().map_err(structure_error(building))?;
    for n in [5, 6] {
        let Some(shape) = modal.mode_shapes.get(n - 1) else { continue };
        let drifts: Vec<f64> =
            s.links().iter().map(|l| (shape[l.upper] - l.lower.map_or(0.0, |i| shape[i])).abs()).collect();
        let largest = drifts.iter().copied().fold(0.0, f64::max);
        m.put(
            &format!("modal/{building}/isolation_drift_share{n}"),
            &format!("{building}: mode {n}'s isolation-story drift over its largest story drift"),
            "-",
            drifts[link] / largest,
        );
    }
    for (what, part) in rild_studies::inter_story::parts(building, link)? {
        let id = if what.starts_with("substructure") {
            "14story-substructure"
        } else if what.starts_with("isolated superstructure") {
            "14story-isolated-superstructure"
        } else {
            "14story-superstructure"
        };
        put_modes(m, id, &part, 1)?;
    }
    Ok(())
}

/// Runs study `S` on `config` with figures, its outputs in `dir/<name>`, and its typed outcome.
pub(super) fn run_study<S: Study>(config: &S::Scenario, dir: &Path) -> Result<S::Outcome, StudyError> {
    let output = Output::new(dir.join(S::NAME));
    let options = RunOptions { figures: true, paced: None };
    run_typed::<S>(config, &Context { observer: &Quiet, output: &output, options: &options })
}

/// Runs study `S` on its own scenario file.
pub(super) fn run_default<S: Study>(dir: &Path) -> Result<S::Outcome, StudyError> {
    run_study::<S>(&read_scenario(&S::default_scenario())?, dir)
}

fn only(config: &mut impl Experiment, names: &[&str]) -> Result<(), StudyError> {
    let controllers = config.shared_mut().controllers;
    let configured = controllers.clone();
    *controllers =
        names.iter().map(|n| ControllerSpec::parse(n, &configured)).collect::<Result<Vec<_>, _>>()?;
    Ok(())
}

/// The row of `controller` (`cfb-ideal-force`: the summary's CFB-with-ideal-force row).
pub(super) fn run_of<'a>(r: &'a RecordResult, controller: &str) -> Result<&'a RunSummary, StudyError> {
    let cfb = r.summary.cfb_with_ideal_force.iter();
    r.summary.runs.iter().chain(cfb).find(|x| x.controller == controller).ok_or_else(|| {
        StudyError::parameter("controllers", f64::NAN, format!("the report needs the `{controller}` run"))
    })
}

/// The record id of a result, with its variant folder (`eta-0.4/kobe`) when there is one.
fn record_id(r: &RecordResult, root: &Path) -> String {
    let record = short_record(&r.summary.record).to_owned();
    let variant = r
        .out_dir
        .parent()
        .and_then(|p| p.strip_prefix(root).ok())
        .map(|p| p.to_string_lossy().into_owned())
        .unwrap_or_default();
    if variant.is_empty() { record } else { format!("{variant}/{record}") }
}

/// The per-controller numbers every runner study stores.
fn put_runs(
    m: &mut Measured,
    prefix: &str,
    r: &RecordResult,
    controllers: &[&str],
) -> Result<(), StudyError> {
    for c in controllers {
        let x = run_of(r, c)?;
        let id = |q: &str| format!("{prefix}/{c}/{q}");
        m.put(&id("peak_drift_m"), &format!("{c}: peak isolation drift"), "m", x.peak_drift_m);
        m.put(
            &id("peak_accel"),
            &format!("{c}: peak absolute acceleration above the isolation"),
            "m/s²",
            x.peak_abs_accel_m_per_s2,
        );
        m.put(&id("peak_force_n"), &format!("{c}: peak damper force"), "N", x.peak_force_n);
        m.put(&id("nrmse_drift"), &format!("{c}: drift NRMSE against ideal RILD"), "-", x.nrmse_drift);
        m.put(&id("nrmse_force"), &format!("{c}: force NRMSE against ideal RILD"), "-", x.nrmse_force);
        if let Some(t) = x.force_tracking_nrmse_dissipative {
            m.put(
                &id("force_tracking_nrmse_dissipative"),
                &format!("{c}: measured against desired force where the desired force is dissipative, NRMSE"),
                "-",
                t,
            );
        }
        if let Some(t) = x.force_tracking_nrmse {
            m.put(
                &id("force_tracking_nrmse"),
                &format!("{c}: measured against desired force, NRMSE"),
                "-",
                t,
            );
        }
        m.put(&id("loop_skew"), &format!("{c}: loop skew (force–drift slope / ηk)"), "-", x.loop_skew);
        if let Some(f) = x.frequency_tracking {
            m.put(
                &id("ridge_deviation_hz"),
                &format!("{c}: mean |estimate − CWT ridge|"),
                "Hz",
                f.mean_abs_deviation_hz,
            );
            m.put(&id("ridge_bias_hz"), &format!("{c}: mean estimate − CWT ridge"), "Hz", f.mean_bias_hz);
            let (from, to) = f.strong_motion_s;
            let window = format!("over the strong motion {from:.1}–{to:.1} s");
            m.put(
                &id("weighted_deviation_hz"),
                &format!("{c}: mean |estimate − energy-weighted scalogram frequency| {window}"),
                "Hz",
                f.weighted_mean_abs_deviation_hz,
            );
            m.put(
                &id("scalogram_deviation"),
                &format!("{c}: the same over the mean weighted frequency, {:.3} Hz (Q4)", f.weighted_mean_hz),
                "-",
                f.weighted_mean_abs_deviation_hz / f.weighted_mean_hz,
            );
            m.put(
                &id("weighted_bias_hz"),
                &format!("{c}: mean estimate − weighted scalogram frequency {window}"),
                "Hz",
                f.weighted_mean_bias_hz,
            );
            m.put(
                &id("lag_s"),
                &format!("{c}: the estimate's lag behind the weighted frequency {window}"),
                "s",
                f.lag_s,
            );
            m.put(
                &id("offline_scalogram_deviation"),
                &format!("{c}'s estimator fed the ideal response offline: Q4 deviation"),
                "-",
                f.offline_weighted_mean_abs_deviation_hz / f.weighted_mean_hz,
            );
        }
    }
    Ok(())
}

/// Which peak of a run a [`peak_ratio`] compares.
#[derive(Clone, Copy)]
enum Peak {
    Drift,
    Accel,
    Force,
}

impl Peak {
    /// The run's stored number, its tag in ratio ids and its name in the table.
    fn names(self) -> (&'static str, &'static str, &'static str) {
        match self {
            Self::Drift => ("peak_drift_m", "drift", "peak drift"),
            Self::Accel => ("peak_accel", "accel", "peak acceleration"),
            Self::Force => ("peak_force_n", "force", "peak force"),
        }
    }
}

/// Stores `{p}/{x}/{peak}_over_{y_tag}`, run `x`'s peak over run `y`'s; `x_label` and
/// `y_label` name the runs in the table.
fn peak_ratio(
    m: &mut Measured,
    p: &str,
    peak: Peak,
    (x, x_label): (&str, &str),
    (y, y_tag, y_label): (&str, &str, &str),
) {
    let (key, tag, label) = peak.names();
    ratio(
        m,
        &format!("{p}/{x}/{tag}_over_{y_tag}"),
        &format!("{x_label} {label} / {y_label}'s"),
        &format!("{p}/{x}/{key}"),
        &format!("{p}/{y}/{key}"),
    );
}

/// The decomposition of fixed CFB's gap to ideal RILD: CFB with its force produced exactly
/// (the filter's causality alone) over ideal RILD, and the run over that (the damper and the
/// loop), for the drift, acceleration and force peaks.
fn put_cfb_decomposition(m: &mut Measured, p: &str, r: &RecordResult) -> Result<(), StudyError> {
    put_runs(m, p, r, &[CFB_IDEAL])?;
    for peak in [Peak::Drift, Peak::Accel, Peak::Force] {
        peak_ratio(m, p, peak, (CFB_IDEAL, "CFB with ideal force"), ("noncausal", "ideal", "ideal RILD"));
        peak_ratio(m, p, peak, ("cfb", "CFB"), (CFB_IDEAL, "cfb_ideal_force", "CFB with ideal force"));
    }
    Ok(())
}

/// The name of the CFB-with-ideal-force row.
const CFB_IDEAL: &str = "cfb-ideal-force";

/// `a / b` for two stored numbers.
fn ratio(m: &mut Measured, id: &str, quantity: &str, a: &str, b: &str) {
    let v = m.value(a) / m.value(b);
    m.put(id, quantity, "-", v);
}

/// The base-isolated scenario's adaptive laws under the other two warm-up settings (issue 32
/// item a), run in the quick report too: the Hachinohe peaks fall where the window fills.
pub(crate) const WARM_UP_VARIANTS: [&str; 4] =
    ["adaptive-vd-hold", "adaptive-ad-hold", "adaptive-vd-grow", "adaptive-ad-grow"];

fn base_isolated(mode: Mode, dir: &Path, m: &mut Measured) -> Result<(), StudyError> {
    let mut config: <BaseIsolated as Study>::Scenario = read_scenario(&BaseIsolated::default_scenario())?;
    let warm_up_variants = WARM_UP_VARIANTS;
    if mode == Mode::Quick {
        let mut names = vec!["cfb", "adaptive-vd", "adaptive-ad", "passive-on"];
        names.extend(warm_up_variants);
        names.extend(BOUNDS.iter().map(|(bound, _)| *bound));
        only(&mut config, &names)?;
    }
    let results = run_study::<BaseIsolated>(&config, dir)?.results;
    let name = BaseIsolated::NAME;
    for r in &results {
        let rec = short_record(&r.summary.record).to_owned();
        let p = format!("{name}/{rec}");
        put_runs(m, &p, r, &["noncausal", "cfb", "adaptive-vd", "adaptive-ad", "passive-on"])?;
        engineering::drift_concentration(m, &p, r)?;
        if rec == "kobe" {
            engineering::findings(m, &p, r)?;
        }
        put_runs(m, &p, r, &warm_up_variants)?;
        put_cfb_decomposition(m, &p, r)?;
        put_bounds(m, &p, r)?;
        for variant in warm_up_variants {
            peak_ratio(m, &p, Peak::Drift, (variant, variant), ("cfb", "cfb", "CFB"));
            peak_ratio(m, &p, Peak::Accel, (variant, variant), ("cfb", "cfb", "CFB"));
        }
        ratio(
            m,
            &format!("{p}/cfb_accel_over_ideal"),
            "CFB peak acceleration / ideal RILD's",
            &format!("{p}/cfb/peak_accel"),
            &format!("{p}/noncausal/peak_accel"),
        );
        for law in ["adaptive-vd", "adaptive-ad"] {
            peak_ratio(m, &p, Peak::Drift, (law, law), ("cfb", "cfb", "CFB"));
            peak_ratio(m, &p, Peak::Accel, (law, law), ("cfb", "cfb", "CFB"));
            peak_ratio(m, &p, Peak::Drift, (law, law), ("passive-on", "passive_on", "passive-on"));
            peak_ratio(m, &p, Peak::Accel, (law, law), ("passive-on", "passive_on", "passive-on"));
            peak_ratio(m, &p, Peak::Drift, (law, law), ("noncausal", "ideal", "ideal RILD"));
            peak_ratio(m, &p, Peak::Force, ("passive-on", "passive-on"), (law, law, law));
            let v = |c: &str, q: &str| m.value(&format!("{p}/{c}/{q}"));
            let skew = v(law, "loop_skew").abs() / v("cfb", "loop_skew").abs();
            let nrmse = v(law, "nrmse_drift") / v("cfb", "nrmse_drift");
            m.put(
                &format!("{p}/{law}/abs_skew_over_cfb"),
                &format!("|{law} loop skew| / |CFB's|"),
                "-",
                skew,
            );
            m.put(
                &format!("{p}/{law}/nrmse_drift_over_cfb"),
                &format!("{law} / CFB drift NRMSE"),
                "-",
                nrmse,
            );
            let accel = run_of(r, law)?.nrmse_abs_accel / run_of(r, "cfb")?.nrmse_abs_accel;
            m.put(
                &format!("{p}/{law}/nrmse_accel_over_cfb"),
                &format!("{law} / CFB acceleration NRMSE (floor above the isolation story)"),
                "-",
                accel,
            );
        }
        if rec == "kobe" {
            m.figure(
                name,
                r.out_dir.join("hysteresis.svg"),
                "base-isolated-kobe-hysteresis.svg",
                "Force–drift loops of the 200 kN damper under 30 % Kobe, each controller against ideal RILD",
            );
            m.figure(
                name,
                r.out_dir.join("drift.svg"),
                "base-isolated-kobe-drift.svg",
                "Isolation drift under 30 % Kobe, each controller against ideal RILD",
            );
            m.figure(name, r.out_dir.join("frequency.svg"), "base-isolated-kobe-frequency.svg", "The adaptive laws' frequency estimates against the CWT ridge of the ideal response, 30 % Kobe");
        }
    }
    let skew = |r: &str| m.value(&format!("{name}/{r}/cfb/loop_skew"));
    let accel = |r: &str| m.value(&format!("{name}/{r}/cfb_accel_over_ideal"));
    let (ds, da) = (skew("kobe") - skew("hachinohe"), accel("kobe") - accel("hachinohe"));
    m.put(&format!("{name}/cfb_skew_kobe_minus_hachinohe"), "CFB loop skew, Kobe minus Hachinohe", "-", ds);
    m.put(
        &format!("{name}/cfb_accel_ratio_kobe_minus_hachinohe"),
        "CFB acceleration / ideal, Kobe minus Hachinohe",
        "-",
        da,
    );
    Ok(())
}

/// The semi-active bounds and the laws they bound.
const BOUNDS: [(&str, &str); 3] = [
    ("semi-active-bound-cfb", "cfb"),
    ("semi-active-bound-vd", "adaptive-vd"),
    ("semi-active-bound-ad", "adaptive-ad"),
];

/// Each semi-active bound's peaks over ideal RILD's, and each law's RTHS peaks over its bound's.
fn put_bounds(m: &mut Measured, p: &str, r: &RecordResult) -> Result<(), StudyError> {
    for (bound, of) in BOUNDS {
        put_runs(m, p, r, &[bound])?;
        peak_ratio(m, p, Peak::Drift, (bound, bound), ("noncausal", "ideal", "ideal RILD"));
        peak_ratio(m, p, Peak::Accel, (bound, bound), ("noncausal", "ideal", "ideal RILD"));
        peak_ratio(m, p, Peak::Drift, (of, of), (bound, "bound", bound));
        peak_ratio(m, p, Peak::Accel, (of, of), (bound, "bound", bound));
    }
    for (bound, tag) in [("semi-active-bound-vd", "bound_vd"), ("semi-active-bound-ad", "bound_ad")] {
        let cfb = "semi-active-bound-cfb";
        peak_ratio(m, p, Peak::Drift, (cfb, cfb), (bound, tag, bound));
    }
    Ok(())
}

fn inter_story(mode: Mode, dir: &Path, m: &mut Measured) -> Result<(), StudyError> {
    let mut config: <InterStory as Study>::Scenario = read_scenario(&InterStory::default_scenario())?;
    if mode == Mode::Quick {
        config.records.retain(|r| !r.name.starts_with("tohoku"));
        only(
            &mut config,
            &[
                "cfb",
                "adaptive-vd",
                "adaptive-ad",
                "semi-active-bound-cfb",
                "semi-active-bound-vd",
                "semi-active-bound-ad",
            ],
        )?;
    }
    let results = run_study::<InterStory>(&config, dir)?.results;
    let name = InterStory::NAME;
    for r in &results {
        let rec = short_record(&r.summary.record).to_owned();
        if rec.starts_with("tohoku") {
            // Shown in the study's own outputs; no statement of the source reads it.
            continue;
        }
        let p = format!("{name}/{rec}");
        put_runs(m, &p, r, &["noncausal", "cfb", "adaptive-vd", "adaptive-ad"])?;
        put_bounds(m, &p, r)?;
        put_cfb_decomposition(m, &p, r)?;
        for (n, hz) in r.summary.scalogram_bands_hz.iter().enumerate() {
            m.put(
                &format!("{p}/noncausal/scalogram_band{}_hz", n + 1),
                &format!(
                    "ideal RILD drift: band {} of the time-integrated scalogram energy (ascending)",
                    n + 1
                ),
                "Hz",
                *hz,
            );
        }
        peak_ratio(m, &p, Peak::Accel, ("cfb", "CFB"), ("noncausal", "ideal", "ideal RILD"));
        for law in ["adaptive-vd", "adaptive-ad"] {
            peak_ratio(m, &p, Peak::Drift, (law, law), ("cfb", "cfb", "CFB"));
            peak_ratio(m, &p, Peak::Accel, (law, law), ("cfb", "cfb", "CFB"));
            peak_ratio(m, &p, Peak::Drift, ("cfb", "CFB"), (law, law, law));
        }
        if rec == "long-period" {
            m.figure(name, r.out_dir.join("hysteresis.svg"), "inter-story-long-period-hysteresis.svg", "Force–drift loops across story 10 under the long-period substitute record (20 dampers together)");
        }
    }
    Ok(())
}

fn specimen(mode: Mode, dir: &Path, m: &mut Measured) -> Result<(), StudyError> {
    let mut config: <ShakeTableSpecimen as Study>::Scenario =
        read_scenario(&ShakeTableSpecimen::default_scenario())?;
    if mode == Mode::Quick {
        only(&mut config, &["cfb", "adaptive-vd", "passive-on", "passive-off"])?;
    }
    let results = run_study::<ShakeTableSpecimen>(&config, dir)?.results;
    let name = ShakeTableSpecimen::NAME;
    let root = dir.join(name);
    for r in &results {
        let rec = record_id(r, &root);
        let p = format!("{name}/{rec}");
        put_runs(m, &p, r, &["noncausal", "cfb", "adaptive-vd", "passive-on", "passive-off"])?;
        for law in ["cfb", "adaptive-vd"] {
            peak_ratio(m, &p, Peak::Drift, (law, law), ("noncausal", "ideal", "ideal RILD"));
            peak_ratio(m, &p, Peak::Accel, (law, law), ("noncausal", "ideal", "ideal RILD"));
            peak_ratio(m, &p, Peak::Force, (law, law), ("passive-on", "passive_on", "passive-on"));
            peak_ratio(m, &p, Peak::Force, (law, law), ("passive-off", "passive_off", "passive-off"));
        }
        peak_ratio(m, &p, Peak::Force, ("cfb", "CFB"), ("noncausal", "ideal", "ideal RILD"));
        put_cfb_decomposition(m, &p, r)?;
        if rec == "eta-0.6/kobe" {
            m.figure(
                name,
                r.out_dir.join("hysteresis.svg"),
                "shake-table-specimen-kobe-hysteresis.svg",
                "Force–drift loops of the small MR damper on the specimen, 30 % Kobe, η = 0.6",
            );
        }
    }
    let v = |r: &str, q: &str| m.value(&format!("{name}/eta-0.6/{r}/cfb/{q}"));
    let accel = v("kobe", "accel_over_ideal") - v("hachinohe", "accel_over_ideal");
    let force = v("kobe", "nrmse_force") - v("hachinohe", "nrmse_force");
    m.put(
        &format!("{name}/eta-0.6/cfb_accel_ratio_kobe_minus_hachinohe"),
        "CFB / ideal peak acceleration, Kobe minus Hachinohe",
        "-",
        accel,
    );
    m.put(
        &format!("{name}/eta-0.6/cfb_force_nrmse_kobe_minus_hachinohe"),
        "CFB force NRMSE, Kobe minus Hachinohe",
        "-",
        force,
    );
    for eta in ["eta-0.4", "eta-0.6"] {
        let n = |r: &str| m.value(&format!("{name}/{eta}/{r}/cfb/nrmse_drift"));
        let d = n("kobe") - n("hachinohe");
        m.put(
            &format!("{name}/{eta}/cfb_nrmse_kobe_minus_hachinohe"),
            "CFB drift NRMSE, Kobe minus Hachinohe",
            "-",
            d,
        );
    }
    Ok(())
}

fn shake_table_inter_story(dir: &Path, m: &mut Measured) -> Result<(), StudyError> {
    let config: <ShakeTableInterStory as Study>::Scenario =
        read_scenario(&ShakeTableInterStory::default_scenario())?;
    let results = run_study::<ShakeTableInterStory>(&config, dir)?.results;
    let name = ShakeTableInterStory::NAME;
    for r in &results {
        let rec = short_record(&r.summary.record).to_owned();
        let p = format!("{name}/{rec}");
        put_runs(
            m,
            &p,
            r,
            &["noncausal", "cfb", "cfb-superstructure", "viscous", "passive-on", "passive-off"],
        )?;
        peak_ratio(m, &p, Peak::Accel, ("cfb", "CFB"), ("viscous", "viscous", "equal-drift viscous damper"));
        peak_ratio(m, &p, Peak::Force, ("cfb", "CFB"), ("viscous", "viscous", "equal-drift viscous damper"));
        for peak in [Peak::Drift, Peak::Accel, Peak::Force] {
            peak_ratio(m, &p, peak, ("cfb", "CFB"), ("noncausal", "ideal", "ideal RILD"));
            peak_ratio(m, &p, peak, ("cfb", "CFB"), ("passive-on", "passive_on", "passive-on"));
        }
        peak_ratio(m, &p, Peak::Drift, ("cfb", "CFB"), ("passive-off", "passive_off", "passive-off"));
        put_cfb_decomposition(m, &p, r)?;
        peak_ratio(
            m,
            &p,
            Peak::Drift,
            ("cfb-superstructure", "CFB at 0.25 Hz"),
            ("noncausal", "ideal", "ideal RILD"),
        );
        let skew = |c: &str| m.value(&format!("{p}/{c}/loop_skew"));
        let d = skew("cfb-superstructure") - skew("cfb");
        m.put(
            &format!("{p}/cfb-superstructure/skew_minus_cfb"),
            "loop skew of CFB at the superstructure's frequency minus at the substructure's",
            "-",
            d,
        );
        peak_ratio(m, &p, Peak::Drift, ("cfb", "CFB"), ("viscous", "viscous", "the matched viscous damper"));
        if let Some(c) = run_of(r, "viscous")?.calibrated.as_ref() {
            m.put(
                &format!("{p}/viscous/coefficient"),
                "viscous coefficient matching CFB's peak drift",
                "N·s/m",
                c.value,
            );
        }
        if rec == "kobe" {
            m.figure(
                name,
                r.out_dir.join("hysteresis.svg"),
                "shake-table-inter-story-kobe-hysteresis.svg",
                "Force–drift loops of story 10 on the table, 20 % Kobe",
            );
        }
    }
    Ok(())
}
