//! A record's files: `summary.json`, `scenario.ron`, `timeseries.csv` and the figures, and the
//! header the command line prints above its table.

use rild_study_kit::RecordChoice;
use rild_study_kit::outputs::{write_json, write_text};
use rild_study_kit::scenario_to_ron;

use super::LoadedRecord;
use crate::case::{CaseSignals, Prepared};
use crate::experiment::Experiment;
use crate::figures::{self, FigureSet};
use crate::summary::{Summary, table};
use crate::{StudyError, timeseries};

/// Writes the record's files into `out_dir`: `summary.json`, `scenario.ron`, `timeseries.csv`
/// and, when asked for and not interrupted, the figures.
pub(super) fn write_record<E: Experiment>(
    config: &E,
    p: &Prepared,
    loaded: &LoadedRecord<'_>,
    summary: &Summary,
    cases: &[CaseSignals],
    out_dir: &std::path::Path,
    figures: bool,
) -> Result<(), StudyError> {
    let shared = config.shared();
    let (dt_s, decimation) = (shared.dt_s, shared.csv_decimation);
    write_json(&out_dir.join("summary.json"), summary)?;
    // The effective scenario (file plus overrides), so `--scenario <dir>/scenario.ron`
    // reruns exactly this.
    write_text(&out_dir.join("scenario.ron"), &(scenario_to_ron(config)? + "\n"))?;
    let reference = loaded.reference.decimated(decimation);
    let ground: Vec<f64> = loaded.ground.iter().step_by(decimation).copied().collect();
    let timeseries = || {
        timeseries::write(
            &out_dir.join("timeseries.csv"),
            p,
            dt_s * decimation as f64,
            &ground,
            &reference,
            cases,
        )
    };
    let set = FigureSet {
        out_dir,
        cfb_frequency_hz: shared.cfb_frequency_hz,
        prepared: p,
        record: loaded.record,
        dt_s: dt_s * decimation as f64,
        reference: &reference,
        cases,
        ridge: &loaded.ridge,
        decimation,
    };
    // The figures when asked for, and not when the operator asked to stop: what was
    // computed is kept, figures skipped. The table and the figures are independent files,
    // written side by side on the pool.
    let figures = figures && summary.stopped_at_s.is_none();
    let (written, drawn) = rayon::join(timeseries, || {
        if !figures {
            return Ok(());
        }
        let (shared, own) = rayon::join(|| figures::shared(&set), || config.figures(&set));
        shared.and(own)
    });
    written.and(drawn)
}

pub(super) fn header<E: Experiment>(
    config: &E,
    p: &Prepared,
    record: &RecordChoice,
    scale: f64,
    samples: usize,
    summary: &Summary,
) -> Result<String, StudyError> {
    let scaled_by = match (record.scale_to_reference_drift_m, record.scale_to_reference_force_n) {
        (Some(d), _) => format!(" (scale found: noncausal peak isolation drift {d} m)"),
        (None, Some(f)) => format!(" (scale found: noncausal peak interface force {} MN)", f / 1e6),
        (None, None) => String::new(),
    };
    let note = record.note.as_ref().map_or(String::new(), |n| format!("\nnote: {n}"));
    Ok(format!(
        "record {} × {}{scaled_by} ({} s at Δt = {} s), structure {}{}{note}\n{}",
        record.name,
        format_scale(scale),
        samples as f64 * config.shared().dt_s,
        config.shared().dt_s,
        p.structure.name(),
        config.header_details(p)?,
        table(summary)
    ))
}

/// A scale as given (0.5), or to four significant digits when it was found.
fn format_scale(scale: f64) -> String {
    let short = format!("{scale}");
    if short.len() <= 6 { short } else { format!("{scale:.4}") }
}
