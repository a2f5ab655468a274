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
    let (columns, stopped_at_s) = match args.method {
        MethodArg::Frequency => (frequency(&structure, &elements, &record)?, None),
        MethodArg::Time => time(&structure, &elements, &record, args.integrator)?,
    };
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
        "complete": stopped_at_s.is_none(),
        "stopped_at_s": stopped_at_s,
        "warnings": warnings,
    });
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

fn frequency(
    structure: &Structure,
    elements: &[Element],
    record: &GroundMotion,
) -> crate::Result<Vec<Vec<f64>>> {
    let n = structure.dof_count();
    let model = FrequencyDomainModel::new(structure, elements)?;
    let mut outputs: Vec<Output> = (0..n).map(Output::Displacement).collect();
    outputs.extend((0..n).map(Output::AbsoluteAcceleration));
    outputs.extend((0..elements.len()).map(Output::ElementForce));
    Ok(model.response(&record.acceleration_m_per_s2, record.dt_s, &outputs, &Padding::default())?)
}

fn time(
    structure: &Structure,
    elements: &[Element],
    record: &GroundMotion,
    scheme: Scheme,
) -> crate::Result<(Vec<Vec<f64>>, Option<f64>)> {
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
    let channels = (0..n)
        .map(Channel::Displacement)
        .chain((0..n).map(Channel::AbsoluteAcceleration))
        .chain((0..elements.len()).map(Channel::ElementForce));
    let columns = channels
        .map(|c| {
            sim.recorder().column(c).ok_or_else(|| format!("the numerical loop did not record {c:?}").into())
        })
        .collect::<crate::Result<_>>()?;
    Ok((columns, stopped_at_s))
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
}
