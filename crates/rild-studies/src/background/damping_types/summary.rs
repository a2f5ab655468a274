//! What `study damping-types` found: its `summary.json`, and the findings the validation
//! report reads. Fields in alphabetical order (see [`super::super::SdofOutcome`]).

use serde::Serialize;

use super::ElementCalibration;

/// The study's summary.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct DampingTypesSummary {
    /// Frequency (Hz) at which `|c·iω| = ηk`.
    pub crossover_hz: f64,
    /// The element calibration.
    #[serde(serialize_with = "super::super::sorted_keys")]
    pub elements: ElementCalibration,
    /// Largest relative difference of the swept loops' energies from the closed forms.
    pub energy_sweep_max_relative_difference: f64,
    /// Mass of the SDOF (kg).
    pub mass_kg: f64,
    /// The pseudo-velocity spectrum of the long-period record.
    pub pseudo_velocity: PseudoVelocity,
    /// RILD against viscous, one row per record and damping.
    pub records: Vec<RecordRun>,
    /// `damping-types`.
    pub scenario: &'static str,
    /// Viscous, MHF and RILD on the SDOF under the MHF record.
    pub sdof: MhfComparison,
    /// Element loops under the prescribed sines, one row per sine and element.
    pub sines: Vec<SineEnergy>,
    /// Stiffness of the SDOF (N/m).
    pub stiffness_n_per_m: f64,
    /// Structure fixture.
    pub structure: String,
    /// RILD against viscous transfer functions, one row per damping.
    pub transfer: Vec<TransferRow>,
}

/// One element's loop under one prescribed sine.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct SineEnergy {
    /// Amplitude `u₀` (m).
    pub amplitude_m: f64,
    /// Closed-form energy per cycle (J).
    pub closed_form_j: f64,
    /// Element name.
    pub element: &'static str,
    /// Energy per cycle from the loop (J).
    pub energy_per_cycle_j: f64,
    /// Frequency (Hz).
    pub frequency_hz: f64,
    /// Peak force (N).
    pub peak_force_n: f64,
}

/// Viscous `ζ`, MHF and RILD `η` on the SDOF under one record.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct MhfComparison {
    /// MHF gain (N/m) found for RILD's peak drift.
    pub mhf_gain_n_per_m: f64,
    /// Record name.
    pub record: String,
    /// One row per damping (viscous, MHF, RILD).
    pub runs: Vec<SdofRunRow>,
    /// Scale of the record.
    pub scale: f64,
    /// Viscous coefficient of `ζ` (N·s/m).
    pub viscous_damping_n_s_per_m: f64,
}

/// One damping's response in [`MhfComparison`].
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct SdofRunRow {
    /// `viscous`, `mhf` or `rild`.
    pub damping: &'static str,
    /// Energy the damper dissipated over the record (J).
    pub dissipated_energy_j: f64,
    /// Peak absolute acceleration (m/s²).
    pub peak_abs_accel_m_per_s2: f64,
    /// Peak drift (m).
    pub peak_drift_m: f64,
    /// Peak damper force (N).
    pub peak_force_n: f64,
}

/// Transfer-function magnitudes of one damping.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct TransferRow {
    /// `|H_a|` at the top of the band.
    pub abs_accel_at_band_top: f64,
    /// `|H_a|` at the natural frequency.
    pub abs_accel_at_fn: f64,
    /// `viscous` or `rild`.
    pub damping: &'static str,
    /// `|H_d|` at the natural frequency (s²).
    pub displacement_at_fn_s2: f64,
    /// `|H_F|` at the top of the band.
    pub force_coefficient_at_band_top: f64,
}

/// One damping's response under one record.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct RecordRun {
    /// `viscous` or `rild`.
    pub damping: &'static str,
    /// Peak absolute acceleration (m/s²).
    pub peak_abs_accel_m_per_s2: f64,
    /// Peak drift (m).
    pub peak_drift_m: f64,
    /// Peak damper force over the weight.
    pub peak_force_coefficient: f64,
    /// Record name.
    pub record: String,
    /// Scale of the record.
    pub scale: f64,
}

/// The pseudo-velocity spectrum's peak beside the source's.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct PseudoVelocity {
    /// Damping ratio of the oscillators.
    pub damping_ratio: f64,
    /// What the record stands for.
    pub note: String,
    /// Peak pseudo-velocity (m/s).
    pub peak_m_per_s: f64,
    /// Its period (s).
    pub peak_period_s: f64,
    /// Record name.
    pub record: String,
    /// The source's published peak (m/s).
    pub source_peak_m_per_s: f64,
    /// Its period (s).
    pub source_peak_period_s: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_summary_keeps_its_keys_in_alphabetical_order() {
        let summary = DampingTypesSummary {
            records: vec![RecordRun::default()],
            sdof: MhfComparison { runs: vec![SdofRunRow::default()], ..MhfComparison::default() },
            sines: vec![SineEnergy::default()],
            transfer: vec![TransferRow::default()],
            ..DampingTypesSummary::default()
        };
        super::super::super::assert_keys_sorted(&summary);
    }
}
