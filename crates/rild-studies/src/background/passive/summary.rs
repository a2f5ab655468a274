//! What `study passive` found: its `summary.json`, and the findings the validation report
//! reads. Fields in alphabetical order (see [`super::super::SdofOutcome`]).

use serde::Serialize;

use super::PassiveParameters;

/// The study's summary.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct PassiveSummary {
    /// Relative departure of the template's stiffness from `−ηk` that counts as nonlinear.
    pub departure_fraction: f64,
    /// Loss factor `η`.
    pub loss_factor: f64,
    /// Mass of the SDOF (kg).
    pub mass_kg: f64,
    /// The passive network of docs/theory.md §9.
    #[serde(serialize_with = "super::super::sorted_keys")]
    pub network: PassiveParameters,
    /// One entry per record.
    pub records: Vec<PassiveRecord>,
    /// `passive`.
    pub scenario: &'static str,
    /// Stiffness `k` of the SDOF (N/m).
    pub stiffness_n_per_m: f64,
    /// Structure fixture.
    pub structure: String,
    /// Smallest `|x|` (m) at which the template's tangent stiffness departs from `−ηk` by the
    /// fraction; `None` when it stays within the stroke.
    pub template_departure_drift_m: Option<f64>,
    /// As above for the template's force against `−ηk·x`.
    pub template_force_departure_drift_m: Option<f64>,
    /// The template's tangent stiffness at the origin (N/m).
    pub template_slope_at_origin_n_per_m: f64,
}

/// The cases under one record.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct PassiveRecord {
    /// `max |Δx| / peak x` of Maxwell with the exact discretisation + ideal NSD against CFB.
    pub cfb_vs_maxwell_exact_discretisation_max_relative_drift_difference: f64,
    /// `max |Δx| / peak x` of Maxwell + ideal NSD (same discretisation) against CFB.
    pub cfb_vs_maxwell_ideal_nsd_max_relative_drift_difference: f64,
    /// `max |ΔF| / peak F` of the same pair's total forces.
    pub cfb_vs_maxwell_ideal_nsd_max_relative_force_difference: f64,
    /// Integration step (s).
    pub dt_s: f64,
    /// Record name.
    pub record: String,
    /// One row per case (noncausal, CFB, the three networks).
    pub runs: Vec<PassiveRun>,
    /// Scale of the record.
    pub scale: f64,
    /// Time (s) at which the template case's drift first reaches the tangent departure drift;
    /// `None` when it never does.
    pub template_first_passes_departure_drift_s: Option<f64>,
    /// Whether the template case's peak drift passes the force departure drift.
    pub template_passes_force_departure_drift: bool,
    /// Peak drift of the template case (m).
    pub template_peak_drift_m: f64,
    /// The template's tangent stiffness at that peak (N/m).
    pub template_tangent_stiffness_at_peak_n_per_m: f64,
    /// Drift NRMSE of the template case against the ideal NSD case.
    pub template_vs_ideal_nsd_nrmse_drift: f64,
}

/// One case under one record, against the noncausal reference.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct PassiveRun {
    /// Case name.
    pub case: &'static str,
    /// Absolute-acceleration NRMSE against the reference.
    pub nrmse_abs_accel: f64,
    /// Drift NRMSE against the reference.
    pub nrmse_drift: f64,
    /// Total-force NRMSE against the reference.
    pub nrmse_force: f64,
    /// Peak absolute acceleration (m/s²).
    pub peak_abs_accel_m_per_s2: f64,
    /// Peak drift (m).
    pub peak_drift_m: f64,
    /// Peak total damping-network force (N).
    pub peak_force_n: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_summary_keeps_its_keys_in_alphabetical_order() {
        let record = PassiveRecord { runs: vec![PassiveRun::default()], ..PassiveRecord::default() };
        let summary = PassiveSummary { records: vec![record], ..PassiveSummary::default() };
        super::super::super::assert_keys_sorted(&summary);
    }
}
