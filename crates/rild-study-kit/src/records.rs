//! Ground-motion records as studies choose them: a record by name or path with its scale
//! ([`RecordChoice`]), the name of its output folder, and loading it scaled and resampled to a
//! study's step, with the legal but suspicious inputs flagged.

use std::path::Path;

use rild_structures::GroundMotion;
use serde::{Deserialize, Serialize};

use crate::StudyError;

/// A record, its amplitude scale and how the study shows it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordChoice {
    /// Record name (`hachinohe-ns`, …) or path to a record file.
    pub name: String,
    /// Amplitude scale (e.g. 0.5 for "50% Hachinohe"); replaced by the scale found when
    /// `scale_to_reference_drift_m` or `scale_to_reference_force_n` is set.
    pub scale: f64,
    /// Scale the record so that the noncausal reference's peak interface drift is this (m).
    /// The reference is linear in the input, so the scale is exact: target / drift at scale 1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scale_to_reference_drift_m: Option<f64>,
    /// Scale the record so that the noncausal reference's peak interface force (the ideal RILD
    /// force `ηk·x̃`, all devices together) is this (N); exact for the same reason. Excludes
    /// `scale_to_reference_drift_m`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scale_to_reference_force_n: Option<f64>,
    /// A line printed with the record's results and kept in `summary.json` (e.g. that the
    /// record stands in for another).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
    /// A time window (s) of the record drawn on its own in the history figures (the strong
    /// motion of a long record).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub window_s: Option<(f64, f64)>,
}

/// Folder name of a record's outputs: the record's file stem and its scale in percent.
pub fn record_folder(name: &str, scale: f64) -> String {
    let stem = Path::new(name).file_stem().and_then(|s| s.to_str()).unwrap_or(name);
    format!("{stem}-{}pct", (scale * 100.0).round())
}

/// Refuses records that would write the same output folder ([`record_folder`]): a record
/// listed twice, or two scales that round to the same percent, naming both entries of `field`.
/// A record scaled to a reference drift is keyed by its target (its scale is found later; the
/// output's own check refuses a collision then).
pub fn check_unique_folders(records: &[RecordChoice], field: &str) -> Result<(), StudyError> {
    let mut seen: Vec<String> = Vec::with_capacity(records.len());
    for (i, r) in records.iter().enumerate() {
        let key = match r.scale_to_reference_drift_m {
            Some(drift) => format!("{} scaled to a reference drift of {drift} m", r.name),
            None => record_folder(&r.name, r.scale),
        };
        if let Some(j) = seen.iter().position(|k| *k == key) {
            return Err(StudyError::Scenario {
                path: format!("{field}[{i}]").into(),
                message: format!(
                    "record `{}` at scale {} writes the same output folder `{key}` as {field}[{j}] (`{}` at scale {}); list each record and scale once",
                    r.name, r.scale, records[j].name, records[j].scale
                ),
            });
        }
        seen.push(key);
    }
    Ok(())
}

/// Peak ground acceleration above which a scaled record is flagged (m/s², about 5 g; the
/// largest recorded are near 30 m/s²).
pub const SUSPICIOUS_PGA_M_PER_S2: f64 = 50.0;

/// Legal but suspicious inputs: a very short record, a loop step coarser than the record's
/// (content between the two Nyquist frequencies is lost), an implausible peak acceleration.
pub fn suspicious(record: &GroundMotion, scale: f64, dt_s: f64) -> Vec<String> {
    let mut out = Vec::new();
    let n = record.acceleration_m_per_s2.len();
    if n < 16 {
        out.push(format!("record {} has only {n} samples", record.name));
    }
    if dt_s > record.dt_s * (1.0 + 1e-9) {
        out.push(format!(
            "loop step {dt_s} s is coarser than the record's {} s: content above {:.3} Hz is lost in the resampling",
            record.dt_s,
            0.5 / dt_s
        ));
    }
    let pga = scale.abs() * record.pga_m_per_s2();
    if pga > SUSPICIOUS_PGA_M_PER_S2 {
        out.push(format!(
            "record {} scaled by {scale} peaks at {pga:.1} m/s², above {SUSPICIOUS_PGA_M_PER_S2} m/s² (≈ 5 g)",
            record.name
        ));
    }
    out
}

/// Loads a record by name or path, scales it and resamples it to the loop step.
pub fn load_ground_motion(name: &str, scale: f64, dt_s: f64) -> Result<Vec<f64>, StudyError> {
    crate::positive("scale", scale)?;
    let err = |source| StudyError::Record { record: name.to_owned(), source };
    ground_motion_of(GroundMotion::load(name).map_err(err)?, name, scale, dt_s)
}

/// [`load_ground_motion`] of a record already read (`name` for the errors), so that a caller
/// needing it at several scales reads and parses the file once.
pub fn ground_motion_of(
    record: GroundMotion,
    name: &str,
    scale: f64,
    dt_s: f64,
) -> Result<Vec<f64>, StudyError> {
    crate::positive("scale", scale)?;
    let err = |source| StudyError::Record { record: name.to_owned(), source };
    let accel = record.scaled(scale).resampled(dt_s).map_err(err)?.acceleration_m_per_s2;
    check_peak(name, scale, &accel)?;
    Ok(accel)
}

/// Largest ground acceleration a study accepts after scaling (m/s²): the bound every record
/// reader holds samples to ([`rild_structures::RECORD_MAX_ABS_M_PER_S2`], about 100 g), checked
/// again after the scale and the resampling.
pub const MAX_GROUND_ACCEL_M_PER_S2: f64 = rild_structures::RECORD_MAX_ABS_M_PER_S2;

/// Refuses a scaled record whose peak exceeds [`MAX_GROUND_ACCEL_M_PER_S2`], naming the record,
/// the sample, its value and the scale.
fn check_peak(name: &str, scale: f64, accel: &[f64]) -> Result<(), StudyError> {
    if let Some((i, a)) = accel.iter().enumerate().find(|(_, a)| a.abs() > MAX_GROUND_ACCEL_M_PER_S2) {
        return Err(StudyError::parameter(
            "scale",
            scale,
            format!(
                "record {name}: sample {i} scaled is {} m/s², beyond the {MAX_GROUND_ACCEL_M_PER_S2} m/s² (about 100 g) a study accepts",
                crate::error::readable(*a)
            ),
        ));
    }
    Ok(())
}

/// Loads `choice`'s record, scaled, resampled to `dt_s` when given (linear interpolation).
///
/// # Errors
///
/// The record cannot be read, the scale is not finite, or the step is refused.
pub fn load_record(
    choice: &RecordChoice,
    field: &str,
    dt_s: Option<f64>,
) -> Result<GroundMotion, StudyError> {
    if !choice.scale.is_finite() {
        return Err(StudyError::parameter(format!("{field}.scale"), choice.scale, "must be finite"));
    }
    let err = |source| StudyError::Record { record: choice.name.clone(), source };
    let mut record = GroundMotion::load(&choice.name).map_err(err)?.scaled(choice.scale);
    if let Some(dt) = dt_s {
        crate::positive("dt_s", dt)?;
        record = record.resampled(dt).map_err(err)?;
    }
    check_peak(&choice.name, choice.scale, &record.acceleration_m_per_s2)?;
    Ok(record)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 33: a scale of 1e300 gave a "complete" run with `rms: null`.
    #[test]
    fn a_record_scaled_past_100_g_is_refused_naming_record_sample_and_scale() {
        let err = load_ground_motion("hachinohe-ns", 1e300, 0.01).unwrap_err().to_string();
        assert!(err.starts_with("scale = 1e300: record hachinohe-ns: sample "), "{err}");
        assert!(err.contains("e299 m/s², beyond the 1000 m/s²") && err.contains("about 100 g"), "{err}");
        // 100 % of the record is far inside the bound.
        assert!(load_ground_motion("hachinohe-ns", 1.0, 0.01).is_ok());
    }

    #[test]
    fn records_that_share_an_output_folder_are_refused_by_name() {
        let r = |name: &str, scale: f64| crate::Edits::record(name, scale);
        assert!(check_unique_folders(&[r("kobe-jma-ns", 0.3), r("kobe-jma-ns", 0.5)], "records").is_ok());
        let twice = check_unique_folders(&[r("kobe-jma-ns", 0.3), r("kobe-jma-ns", 0.3)], "records")
            .unwrap_err()
            .to_string();
        assert!(
            twice.contains("records[1]")
                && twice.contains("records[0]")
                && twice.contains("kobe-jma-ns-30pct"),
            "{twice}"
        );
        let rounded =
            check_unique_folders(&[r("a/kobe.txt", 0.301), r("kobe", 0.304)], "records").unwrap_err();
        assert!(rounded.to_string().contains("kobe-30pct"), "{rounded}");
    }
}
