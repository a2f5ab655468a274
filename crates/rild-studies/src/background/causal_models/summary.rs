//! What `study causal-models` found: its `summary.json`, and the findings the validation
//! report reads. Fields in alphabetical order (see [`super::super::SdofOutcome`]).

use serde::Serialize;

/// The study's summary.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct CausalModelsSummary {
    /// Each model's added dynamic stiffness at the natural frequency.
    pub at_natural_frequency: Vec<ModelAtNaturalFrequency>,
    /// `|K_B(ω_n) − k| / ηk` of Biot 1 at its `ε` (1 by construction).
    pub biot1_check_abs_k_minus_k_over_eta_k: f64,
    /// Biot 1's `ε` (rad/s).
    pub biot1_epsilon_rad_s: f64,
    /// Biot 2's `ε` (rad/s).
    pub biot2_epsilon_rad_s: f64,
    /// CFB's tuning `ω_f` (rad/s).
    pub cfb_frequency_rad_s: f64,
    /// The discrete CFB under prescribed sines, one row per frequency.
    pub cfb_sines: Vec<CfbSine>,
    /// Loss factor `η`.
    pub loss_factor: f64,
    /// Mass of the SDOF (kg).
    pub mass_kg: f64,
    /// The discrete CFB's preceded displacement against `−H{x}`.
    pub preceded_displacement: PrecededDisplacement,
    /// The models under the record.
    pub record: RecordResponses,
    /// `causal-models`.
    pub scenario: &'static str,
    /// Peaks of each model's SDOF transfer functions.
    pub sdof_transfer_peaks: Vec<TransferPeak>,
    /// Stiffness of the SDOF (N/m).
    pub stiffness_n_per_m: f64,
    /// Structure fixture.
    pub structure: String,
}

/// One model's `k + K_add(ω_n)`.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct ModelAtNaturalFrequency {
    /// `|K_add| / ηk`.
    pub force_magnitude_over_eta_k: f64,
    /// Phase of `K_add` (°).
    pub force_phase_deg: f64,
    /// Loss modulus over `k`.
    pub loss_over_k: f64,
    /// Model name.
    pub model: &'static str,
    /// Storage modulus (with the structure's `k`) over `k`.
    pub storage_over_k: f64,
}

/// Peaks of one model's SDOF transfer functions over the band.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct TransferPeak {
    /// Frequency of the displacement peak (Hz).
    pub at_hz: f64,
    /// Model name.
    pub model: &'static str,
    /// Peak `|ẍ_abs / ẍ_g|`.
    pub peak_abs_accel_transfer: f64,
    /// Peak `|x / ẍ_g|` (s²).
    pub peak_displacement_transfer_s2: f64,
    /// Peak `|F / (m ẍ_g)|`.
    pub peak_force_transfer_over_mass: f64,
}

/// The models' responses under the record.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct RecordResponses {
    /// Time step (s).
    pub dt_s: f64,
    /// Record name.
    pub name: String,
    /// One row per model.
    pub runs: Vec<ModelRun>,
    /// Scale of the record.
    pub scale: f64,
}

/// One model's response under the record, against noncausal RILD's.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct ModelRun {
    /// Energy the damping dissipated (J).
    pub dissipated_energy_j: f64,
    /// Model name.
    pub model: &'static str,
    /// Absolute-acceleration NRMSE against noncausal RILD.
    pub nrmse_abs_accel: f64,
    /// Drift NRMSE against noncausal RILD.
    pub nrmse_drift: f64,
    /// Peak absolute acceleration (m/s²).
    pub peak_abs_accel_m_per_s2: f64,
    /// Peak drift (m).
    pub peak_drift_m: f64,
    /// Peak damping force (N).
    pub peak_force_n: f64,
}

/// The discrete CFB's last cycle under one prescribed sine.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct CfbSine {
    /// Force amplitude over `ηk u₀`.
    pub amplitude_over_eta_k_u0: f64,
    /// Closed-form energy per cycle over the ideal's.
    pub closed_form_energy_ratio: f64,
    /// Closed-form phase lead `π − 2 atan(ω/ω_f)` (°).
    pub closed_form_lead_deg: f64,
    /// Energy per cycle over the ideal's, from the loops.
    pub energy_ratio_to_ideal: f64,
    /// Frequency (Hz).
    pub frequency_hz: f64,
    /// Measured lead minus 90° (°).
    pub phase_error_deg: f64,
    /// Measured phase lead of the force over the displacement (°).
    pub phase_lead_deg: f64,
}

/// The preceded-displacement comparison.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct PrecededDisplacement {
    /// Peak normalised cross-correlation.
    pub correlation: f64,
    /// Cross-correlation lag of the all-pass `x̃` behind `−H{x}` (s).
    pub lag_s: f64,
    /// Loss factor of the CFB controller.
    pub loss_factor: f64,
    /// NRMSE of the all-pass `x̃` against `−H{x}`.
    pub nrmse: f64,
    /// Record name.
    pub record: String,
    /// Scale of the record.
    pub scale: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_summary_keeps_its_keys_in_alphabetical_order() {
        let summary = CausalModelsSummary {
            at_natural_frequency: vec![ModelAtNaturalFrequency::default()],
            cfb_sines: vec![CfbSine::default()],
            record: RecordResponses { runs: vec![ModelRun::default()], ..RecordResponses::default() },
            sdof_transfer_peaks: vec![TransferPeak::default()],
            ..CausalModelsSummary::default()
        };
        super::super::super::assert_keys_sorted(&summary);
    }
}
