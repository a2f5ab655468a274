//! `cargo xtask response STRUCTURE --record NAME_OR_PATH [--scale S] [--device SPEC]…
//! [--method frequency|time] [--integrator zoh|cr|rk4|newmark] [--dt SECONDS] [--format
//! csv|npy|both] --out DIR`.

use std::path::PathBuf;

use rild_rths::RthsError;
use rild_rths::channel::Channel;
use rild_rths::components::AnyElement;
use rild_rths::controlled::ControlledStructure;
use rild_rths::fixed_step::{FixedStepLoop as _, Outcome};
use rild_rths::interlock::Limits;
use rild_rths::numerical::NumericalLoop;
use rild_structures::{Element, FrequencyDomainModel, GroundMotion, Output, Padding, Scheme, Structure};
use rild_study_kit::columns_io;
use rild_study_kit::outputs::{write_json, write_with};
use rild_study_kit::staging::StagedDir;

/// Solution method.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum MethodArg {
    /// Noncausal frequency-domain solve (any device).
    Frequency,
    /// Time integration through rild-rths' numerical loop (viscous and CFB devices only).
    Time,
}

/// Format of the time series.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum FormatArg {
    /// `timeseries.csv`: a header row, then every value as its shortest round-trip decimal.
    Csv,
    /// `timeseries.npy`: one `rows × columns` float64 array (`numpy.load`, MATLAB `readNPY`);
    /// the column names are `npy_columns` in `summary.json`.
    Npy,
    /// Both files.
    Both,
}

/// Arguments of `response`.
#[derive(clap::Args)]
pub struct Args {
    /// Structure fixture: a name (see `fixtures/structures/`) or a path to a `.ron` file.
    pub structure: String,
    /// Ground motion: a name (see `fixtures/ground-motions/`) or a path (shared text, .AT2, K-NET).
    #[arg(long)]
    pub record: String,
    /// Amplitude scale applied to the record (0.3 for "30 % Kobe").
    #[arg(long, default_value_t = 1.0)]
    pub scale: f64,
    /// Device across a story, repeatable: `viscous:story=I:c=N_S_PER_M`, `rild:story=I:eta=E`,
    /// `cfb:story=I:eta=E:freq_hz=F`, `biot:story=I:eta=E:eps=RAD_S`,
    /// `makris:story=I:eta=E:eps=RAD_S` (rild, biot and makris are frequency-domain only).
    #[arg(long = "device")]
    pub devices: Vec<String>,
    /// Solution method.
    #[arg(long, value_enum, default_value = "frequency")]
    pub method: MethodArg,
    /// Integrator for `--method time`: `zoh`, `cr`, `rk4` or `newmark` (a scenario's names).
    #[arg(long, default_value = "zoh")]
    pub integrator: Scheme,
    /// Time step (s): the record is resampled to it by linear interpolation (default: the record's).
    #[arg(long)]
    pub dt: Option<f64>,
    /// Output directory for `timeseries.csv` (or `.npy`) and `summary.json`.
    #[arg(long)]
    pub out: PathBuf,
    /// Time-series format.
    #[arg(long, value_enum, default_value = "csv")]
    pub format: FormatArg,
    /// Damping ratio of the floor response spectra in `summary.json` (fraction of critical).
    #[arg(long, default_value_t = 0.05)]
    pub spectrum_damping_ratio: f64,
}

/// Runs the response and writes the outputs.
pub fn run(args: &Args) -> crate::Result {
    // Before any work: `--out` must be a new path or a folder an earlier run wrote.
    rild_study_kit::staging::check_destination(&args.out)?;
    let structure = Structure::load(&args.structure)?;
    if !args.scale.is_finite() {
        return Err(format!("--scale must be finite, got {}", args.scale).into());
    }
    let raw = GroundMotion::load(&args.record)?;
    let warnings = rild_study_kit::records::suspicious(&raw, args.scale, args.dt.unwrap_or(raw.dt_s));
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    let mut record = raw.scaled_within_bound(args.scale, "--scale")?;
    if let Some(dt) = args.dt {
        record = record.resampled(dt)?;
    }
    if record.acceleration_m_per_s2.len() < 2 {
        return Err(format!("record {}: a response needs at least 2 samples", args.record).into());
    }
    // Writable before anything is computed; the folder appears only when complete.
    let staged = StagedDir::create(&args.out)?;
    let elements =
        args.devices.iter().map(|s| Element::parse(&structure, s)).collect::<Result<Vec<_>, _>>()?;
    let n = structure.dof_count();
    let labels = structure.dof_labels();
    let mut names: Vec<String> = labels.iter().map(|l| format!("x_{l}_m")).collect();
    names.extend(labels.iter().map(|l| format!("a_abs_{l}_m_per_s2")));
    for (i, e) in elements.iter().enumerate() {
        let base = format!("{}_story{}", e.kind.name(), structure.links()[e.link].label);
        let dup = elements[..i].iter().any(|p| p.kind.name() == e.kind.name() && p.link == e.link);
        names.push(if dup { format!("f_{base}_{i}_n") } else { format!("f_{base}_n") });
    }
    let accumulator = accumulator(args, &structure, &elements, record.dt_s)?;
    let (solved, stopped_at_s) = match args.method {
        MethodArg::Frequency => (frequency(&structure, &elements, &record)?, None),
        MethodArg::Time => time(&structure, &elements, &record, args.integrator)?,
    };
    let engineering = engineering(accumulator, (args.method, &elements), &record, &solved);
    let Solved { columns, .. } = solved;
    debug_assert_eq!(columns.len(), 2 * n + elements.len());
    // An interrupted time run recorded fewer rows than the record has samples.
    let rows = columns.iter().map(Vec::len).min().unwrap_or(0);
    let time = sample_times(rows, record.dt_s);
    let mut header = vec!["time_s".to_string()];
    header.extend(names.iter().cloned());
    let mut table: Vec<&[f64]> = vec![&time];
    table.extend(columns.iter().map(Vec::as_slice));
    if args.format != FormatArg::Npy {
        write_with(&staged.path().join("timeseries.csv"), |out| columns_io::write_csv(out, &header, &table))?;
    }
    if args.format != FormatArg::Csv {
        write_with(&staged.path().join("timeseries.npy"), |out| columns_io::write_npy(out, &table))?;
    }
    let mut stats = serde_json::Map::new();
    println!("{:<32} {:>14} {:>14}", "column", "peak", "rms");
    for (name, c) in names.iter().zip(&columns) {
        let peak = c.iter().fold(0.0_f64, |a, &b| a.max(b.abs()));
        let rms = (c.iter().map(|v| v * v).sum::<f64>() / c.len().max(1) as f64).sqrt();
        println!("{name:<32} {peak:>14.6e} {rms:>14.6e}");
        stats.insert(name.clone(), serde_json::json!({ "peak": peak, "rms": rms }));
    }
    let summary = serde_json::json!({
        "structure": structure.name(),
        "record": args.record,
        "scale": args.scale,
        "dt_s": record.dt_s,
        "method": format!("{:?}", args.method).to_lowercase(),
        "integrator": matches!(args.method, MethodArg::Time).then(|| args.integrator.name()),
        "devices": args.devices,
        "columns": stats,
        "npy_columns": (args.format != FormatArg::Csv).then_some(&header),
        "energy": engineering.energy,
        "envelopes": engineering.envelopes,
        "base_shear": engineering.base_shear,
        "floor_spectra": engineering.floor_spectra,
        "complete": stopped_at_s.is_none(),
        "stopped_at_s": stopped_at_s,
        "warnings": warnings,
    });
    print_engineering(&engineering);
    write_json(&staged.path().join("summary.json"), &summary)?;
    if let Some(t) = stopped_at_s {
        let kept = staged.keep_incomplete()?;
        return Err(format!(
            "interrupted at t = {t} s; the partial outputs are in {} (summary.json has \"complete\": false)",
            kept.display()
        )
        .into());
    }
    staged.commit()?;
    println!(
        "structure {}, record {} ×{}, dt {} s, {} samples; wrote {}",
        structure.name(),
        args.record,
        args.scale,
        record.dt_s,
        record.acceleration_m_per_s2.len(),
        args.out.display()
    );
    Ok(())
}

/// `k·Δt`, computed as `k / f_s` when the rate is a whole number of hertz: the quotient is
/// correctly rounded, so a time such as 0.1045 s prints as `0.1045` and not as the product's
/// `0.10450000000000001`.
fn sample_times(count: usize, dt_s: f64) -> Vec<f64> {
    let rate = (1.0 / dt_s).round();
    if (rate * dt_s - 1.0).abs() < 1e-12 {
        (0..count).map(|i| i as f64 / rate).collect()
    } else {
        (0..count).map(|i| i as f64 * dt_s).collect()
    }
}

/// A solved response: the written columns (every DOF's displacement, then its absolute
/// acceleration, then each element's force) and every DOF's velocity (for the energy balance).
struct Solved {
    columns: Vec<Vec<f64>>,
    velocity: Vec<Vec<f64>>,
}

fn frequency(structure: &Structure, elements: &[Element], record: &GroundMotion) -> crate::Result<Solved> {
    let n = structure.dof_count();
    let model = FrequencyDomainModel::new(structure, elements)?;
    let mut outputs: Vec<Output> = (0..n).map(Output::Displacement).collect();
    outputs.extend((0..n).map(Output::AbsoluteAcceleration));
    outputs.extend((0..elements.len()).map(Output::ElementForce));
    outputs.extend((0..n).map(Output::Velocity));
    let mut columns =
        model.response(&record.acceleration_m_per_s2, record.dt_s, &outputs, &Padding::default())?;
    let velocity = columns.split_off(2 * n + elements.len());
    Ok(Solved { columns, velocity })
}

/// What sums the energy balance, envelopes, base shear and floor spectra of the response
/// (docs/studies.md, "Energy, envelopes and floor spectra"), built before the solve so a bad
/// `--spectrum-damping-ratio` costs nothing: the frequency-domain samples are instants of a
/// continuous response (trapezoidal sums); the loop's are ends of held steps, with the linear
/// elements the integrator folds into its matrices summed like the damping.
fn accumulator<'s>(
    args: &Args,
    structure: &'s Structure,
    elements: &[Element],
    dt_s: f64,
) -> crate::Result<rild_studies::engineering::Accumulator<'s>> {
    use rild_structures::WorkRule;
    let links: Vec<usize> = elements.iter().map(|e| e.link).collect();
    let rule = match args.method {
        MethodArg::Frequency => WorkRule::Trapezoid,
        MethodArg::Time => WorkRule::Held,
    };
    let mut acc = rild_studies::engineering::Accumulator::new(
        structure,
        &links,
        rule,
        dt_s,
        args.spectrum_damping_ratio,
        1,
    )
    .map_err(|e| format!("--spectrum-damping-ratio = {}: {e}", args.spectrum_damping_ratio))?;
    for (i, e) in elements.iter().enumerate() {
        if is_folded(e) {
            acc = acc.with_continuous_device(i);
        }
    }
    Ok(acc)
}

/// The engineering outputs of `solved` (an interrupted run's rows so far). The loop's row `k`
/// is the state at `t_k`, reached with the ground acceleration and the held forces of sample
/// `k − 1` (rild-rths' numerical loop), so for [`rild_structures::WorkRule::Held`] those are
/// shifted by one sample; a folded linear element's force is at `t_k` like the state.
fn engineering(
    mut acc: rild_studies::engineering::Accumulator<'_>,
    (method, elements): (MethodArg, &[Element]),
    record: &GroundMotion,
    solved: &Solved,
) -> rild_studies::engineering::Engineering {
    let n = solved.velocity.len();
    let rows = solved.columns.iter().chain(&solved.velocity).map(Vec::len).min().unwrap_or(0);
    let rows = rows.min(record.acceleration_m_per_s2.len());
    let held = |c: &[f64]| -> Vec<f64> {
        std::iter::once(0.0).chain(c[..rows].iter().copied()).take(rows).collect()
    };
    let (ground, forces): (Vec<f64>, Vec<Vec<f64>>) = match method {
        MethodArg::Frequency => (
            record.acceleration_m_per_s2[..rows].to_vec(),
            solved.columns[2 * n..].iter().map(|c| c[..rows].to_vec()).collect(),
        ),
        MethodArg::Time => (
            held(&record.acceleration_m_per_s2),
            solved.columns[2 * n..]
                .iter()
                .zip(elements)
                .map(|(c, e)| if is_folded(e) { c[..rows].to_vec() } else { held(c) })
                .collect(),
        ),
    };
    let columns: Vec<&[f64]> = solved.columns.iter().map(|c| &c[..rows]).collect();
    let velocity: Vec<&[f64]> = solved.velocity.iter().map(|c| &c[..rows]).collect();
    let forces: Vec<&[f64]> = forces.iter().map(Vec::as_slice).collect();
    acc.push(&rild_studies::engineering::Block {
        ground: &ground,
        displacement: &columns[..n],
        velocity: &velocity,
        acceleration: &columns[n..2 * n],
        forces: &forces,
        coupling: &[],
    });
    acc.finish(None)
}

/// Whether the loop folds `e` into the integrator's matrices (no one-step lag).
fn is_folded(e: &Element) -> bool {
    matches!(
        e.kind,
        rild_structures::ElementKind::Viscous { .. } | rild_structures::ElementKind::Spring { .. }
    )
}

fn print_engineering(e: &rild_studies::engineering::Engineering) {
    let en = &e.energy;
    println!(
        "energy (kJ): input {:.3}, inherent damping {:.3}, devices {:.3}, stored at the end {:.4}; balance error {:.2e}",
        en.input_j / 1e3,
        en.inherent_damping_j / 1e3,
        en.devices_j.iter().sum::<f64>() / 1e3,
        en.stored_end_j / 1e3,
        en.balance_error
    );
    let fs = &e.floor_spectra;
    let roof = fs.psa_m_per_s2.len().saturating_sub(1);
    let psa: Vec<String> = rild_studies::engineering::QUOTED_PERIODS_S
        .iter()
        .chain([&fs.first_mode_period_s])
        .map(|&t| {
            let v = rild_studies::engineering::psa_at(fs, roof, t).map_or("-".into(), |v| format!("{v:.4}"));
            format!("{t:.3} s: {v}")
        })
        .collect();
    println!(
        "peak base shear {:.4e} N (V/W {:.4}); roof PSA ({} % damped, m/s²) {}",
        e.base_shear.peak_n,
        e.base_shear.coefficient,
        fs.damping_ratio * 100.0,
        psa.join(", ")
    );
}

fn time(
    structure: &Structure,
    elements: &[Element],
    record: &GroundMotion,
    scheme: Scheme,
) -> crate::Result<(Solved, Option<f64>)> {
    let n = structure.dof_count();
    let dt = record.dt_s;
    for e in elements {
        if e.kind.is_frequency_domain_only() {
            return Err(format!(
                "device `{}` is frequency-domain only (noncausal or without a time-domain model): use --method frequency",
                e.kind.name()
            )
            .into());
        }
    }
    // Viscous devices are folded into the integrator's damping; CFB devices are ideal actuators
    // (rild-control's Cfb on their story drift), one step behind the state as in any loop.
    let placed = elements
        .iter()
        .map(|e| Ok((e.link, AnyElement::from_element(structure, e, dt)?)))
        .collect::<Result<Vec<_>, RthsError>>()?;
    let len = record.acceleration_m_per_s2.len();
    // The recorder: time, displacement, velocity and acceleration of every DOF and each
    // element's force and drift, at most.
    let channels = 8 + 4 * n as u128 + 2 * elements.len() as u128;
    rild_structures::budget::check((len as u128).saturating_mul(8 * channels), || {
        format!("the time-domain response: {len} samples × {channels} recorded values")
    })?;
    let mut sim =
        NumericalLoop::new(ControlledStructure::new(structure, scheme, dt, placed)?, Limits::OFF, len);
    let mut stopped_at_s = None;
    if let Outcome::Stopped(trip) = sim.run(&record.acceleration_m_per_s2, |_| {}) {
        if trip.limit != rild_rths::interlock::Limit::Interrupted {
            return Err(trip.to_string().into());
        }
        stopped_at_s = Some(trip.time_s);
    }
    let column = |c: Channel| -> crate::Result<Vec<f64>> {
        sim.recorder().column(c).ok_or_else(|| format!("the numerical loop did not record {c:?}").into())
    };
    let columns = (0..n)
        .map(Channel::Displacement)
        .chain((0..n).map(Channel::AbsoluteAcceleration))
        .chain((0..elements.len()).map(Channel::ElementForce))
        .map(column)
        .collect::<crate::Result<_>>()?;
    let velocity = (0..n).map(Channel::Velocity).map(column).collect::<crate::Result<_>>()?;
    Ok((Solved { columns, velocity }, stopped_at_s))
}

#[cfg(test)]
mod tests {
    use clap::Parser;

    #[derive(Parser)]
    struct Cli {
        #[command(flatten)]
        response: super::Args,
    }

    fn response(out: &std::path::Path) -> String {
        response_of("kobe-jma-ns", "0.3", out)
    }

    fn response_of(record: &str, scale: &str, out: &std::path::Path) -> String {
        let out = out.to_string_lossy().into_owned();
        let args = ["response", "base-isolated-5story", "--record", record, "--scale", scale];
        let cli = Cli::try_parse_from(args.into_iter().chain([
            "--device",
            "rild:story=0:eta=0.6",
            "--out",
            out.as_str(),
        ]))
        .unwrap();
        super::run(&cli.response).err().map(|e| e.to_string()).unwrap_or_default()
    }

    #[test]
    fn an_out_that_is_a_file_a_fifo_a_link_or_a_foreign_folder_is_refused_and_left_as_it_was() {
        // Before: `--out /dev/null` moved the device aside and put a folder in its place.
        let dir = std::env::temp_dir().join(format!("rild-xtask-response-out-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("notes.txt");
        std::fs::write(&file, "keep me\n").unwrap();
        let fifo = dir.join("fifo");
        assert!(std::process::Command::new("mkfifo").arg(&fifo).status().unwrap().success());
        let link = dir.join("link");
        std::os::unix::fs::symlink(&file, &link).unwrap();
        let foreign = dir.join("foreign");
        std::fs::create_dir(&foreign).unwrap();
        std::fs::write(foreign.join("data.csv"), "1,2\n").unwrap();
        for (path, kind) in [
            (&file, "a regular file"),
            (&fifo, "FIFO"),
            (&link, "a symbolic link"),
            (&foreign, "did not write"),
        ] {
            let before = std::fs::symlink_metadata(path).unwrap().file_type();
            let err = response(path);
            assert!(err.contains(&path.display().to_string()) && err.contains(kind), "{err}");
            assert_eq!(std::fs::symlink_metadata(path).unwrap().file_type(), before);
        }
        assert_eq!(std::fs::read_to_string(&file).unwrap(), "keep me\n");
        assert_eq!(std::fs::read_to_string(foreign.join("data.csv")).unwrap(), "1,2\n");
        assert_eq!(std::fs::read_dir(&foreign).unwrap().count(), 1);
        let mut names: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(names, ["fifo", "foreign", "link", "notes.txt"], "nothing staged or moved aside");
        // A new path is written, with the marker, and a second run replaces it.
        let out = dir.join("out");
        assert_eq!(response(&out), "");
        assert_eq!(response(&out), "");
        assert!(out.join("summary.json").is_file() && out.join(rild_study_kit::staging::MARKER).is_file());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// Issue 33: a record of 1e300 samples, or a scale carrying one past 100 g, ended in a
    /// "complete" response with `rms: null`; now refused with the file and line, or the flag.
    #[test]
    fn a_record_or_scale_past_100_g_is_refused_before_any_output() {
        let dir = std::env::temp_dir().join(format!("rild-xtask-response-bound-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let record = dir.join("huge.txt");
        std::fs::write(&record, "# dt_s: 0.01\n# npts: 3\n0.00 0.0\n0.01 1e300\n0.02 0.0\n").unwrap();
        let out = dir.join("out");
        let err = response_of(record.to_str().unwrap(), "1", &out);
        assert!(err.contains(&format!("{}:4: acceleration: `1e300`", record.display())), "{err}");
        let err = response_of("kobe-jma-ns", "1e300", &out);
        assert!(err.starts_with("--scale = 1e300: record `kobe-jma-ns` scaled has sample "), "{err}");
        assert!(err.contains("beyond the 1000 m/s²"), "{err}");
        assert!(!out.exists(), "nothing written");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// Issue 34: both methods write the energy balance, envelopes, base shear and floor
    /// spectra. A viscous device adding 20 % of critical to the 0.25 Hz isolated specimen
    /// (c = 2·0.2·m·ω = 3142 N·s/m) under 30 % Kobe at the record's Δt = 0.02 s. Bounds
    /// (docs/theory.md §12): the frequency-domain balance within the modal term
    /// 2(1 + ζ²)(ωΔt)²/3 (ζ = 0.224 with the device: 6.9e-4); the loop's, held at the record's
    /// own step, within that plus twice the in-step acceleration term
    /// (Δt²/6)·Σ c ẍ_rel² Δt / E_I. The device dissipates the same energy by either method within
    /// 2 % (the exact solution of the band-limited record against that of its zero-order
    /// hold; they differ by the hold's half-step delay and sinc roll-off, under 1 % of the
    /// energy at 0.25 Hz).
    #[test]
    fn both_methods_report_the_energy_balance_and_floor_spectra_and_agree() {
        let dir = std::env::temp_dir().join(format!("rild-xtask-response-energy-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let run = |method: &str| -> serde_json::Value {
            let out = dir.join(method);
            let out = out.to_string_lossy().into_owned();
            let args = ["response", "isolated-specimen-sdof", "--record", "kobe-jma-ns", "--scale", "0.3"];
            let cli = Cli::try_parse_from(args.into_iter().chain([
                "--device",
                "viscous:story=1:c=3142",
                "--method",
                method,
                "--out",
                out.as_str(),
            ]))
            .unwrap();
            super::run(&cli.response).unwrap();
            serde_json::from_str(&std::fs::read_to_string(dir.join(method).join("summary.json")).unwrap())
                .unwrap()
        };
        let (frequency, time) = (run("frequency"), run("time"));
        let omega_dt = std::f64::consts::TAU * 0.2496 * 0.02;
        let bound = 2.0 * (1.0 + 0.224_f64.powi(2)) * omega_dt.powi(2) / 3.0;
        let device = |s: &serde_json::Value| s["energy"]["devices_j"][0].as_f64().unwrap();
        // The in-step term from the loop's own rows: ẍ_rel = ẍ_abs − ẍ_g at each t_k.
        let csv = std::fs::read_to_string(dir.join("time").join("timeseries.csv")).unwrap();
        let ground = rild_structures::GroundMotion::load("kobe-jma-ns")
            .unwrap()
            .scaled_within_bound(0.3, "scale")
            .unwrap();
        let c_total = 3142.0 + 0.024 * 2.0 * (12300.0_f64 * 5000.0).sqrt();
        let in_step: f64 = csv
            .lines()
            .skip(1)
            .zip(&ground.acceleration_m_per_s2)
            .map(|(row, ag)| {
                let a_abs: f64 = row.split(',').nth(2).unwrap().parse().unwrap();
                c_total * (a_abs - ag).powi(2) * 0.02
            })
            .sum::<f64>()
            * 0.02_f64.powi(2)
            / 6.0;
        for s in [&frequency, &time] {
            let e = &s["energy"];
            let input = e["input_j"].as_f64().unwrap();
            let bound = if s["method"] == "time" { bound + 2.0 * in_step / input } else { bound };
            assert!(
                e["balance_error"].as_f64().unwrap().abs() < bound,
                "{} bound {bound:.2e}: {e}",
                s["method"]
            );
            assert!(e["input_j"].as_f64().unwrap() > device(s) && device(s) > 0.0, "{e}");
            assert!(e["coupling_j"].is_null(), "{e}");
            let fs = &s["floor_spectra"];
            let periods: Vec<f64> =
                fs["periods_s"].as_array().unwrap().iter().map(|p| p.as_f64().unwrap()).collect();
            assert!(periods.len() >= 65, "{}", periods.len());
            for t in [0.5, 1.0, 2.0, 4.0] {
                assert!(periods.contains(&t), "{t}");
            }
            let first = fs["first_mode_period_s"].as_f64().unwrap();
            assert!((first - 1.0 / 0.2496).abs() < 2e-3 && periods.contains(&first), "{first}");
            assert_eq!(fs["psa_m_per_s2"].as_array().unwrap().len(), 1, "one floor");
            assert!(s["base_shear"]["coefficient"].as_f64().unwrap() > 0.0);
            assert_eq!(s["envelopes"]["story_drift_m"].as_array().unwrap().len(), 1);
        }
        let (df, dt) = (device(&frequency), device(&time));
        assert!((df - dt).abs() < 0.02 * df, "device energy: frequency {df} J, time {dt} J");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
