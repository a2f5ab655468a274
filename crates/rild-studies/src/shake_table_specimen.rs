//! `shake-table specimen` (docs/studies.md §3): the base-isolated SDOF specimen (5000 kg,
//! 12.3 kN/m, 0.25 Hz, 2.4 % inherent damping) with the small voltage-driven MR damper across
//! its isolation layer, on the simulated servo-hydraulic table driven by the record high-passed
//! at 0.25 Hz; CFB at the specimen's natural frequency and the adaptive laws, each through the
//! feed-forward inverse of the damper's force–voltage curve, against passive-off (0 V),
//! passive-on (30 V) and ideal noncausal RILD under the same filtered record, for η = 0.4 and
//! 0.6. Everything is in `fixtures/scenarios/shake-table-specimen.ron`; the experiment is
//! [`crate::shake_table`]'s.

use crate::StudyError;
use crate::experiment::Prepared;
use crate::runner::Study;
use crate::shake_table::ShakeTableRthsConfig;

/// The study.
#[derive(Clone, Copy, Debug)]
pub struct ShakeTableSpecimen;

impl Study for ShakeTableSpecimen {
    const NAME: &'static str = "shake-table-specimen";

    type Config = ShakeTableRthsConfig;

    fn describe(config: &ShakeTableRthsConfig, p: &Prepared) -> Result<Vec<String>, StudyError> {
        let m = p.structure.modal().map_err(|source| StudyError::Structure {
            context: "modal analysis of the specimen".into(),
            source,
        })?;
        let (f, z) = (m.frequencies_hz.first().copied(), m.damping_ratios.first().copied());
        Ok(vec![format!(
            "specimen {}: natural frequency {:.4} Hz, damping {:.2} %; cfb at {} Hz; loss factors {:?}",
            p.structure.name(),
            f.unwrap_or(f64::NAN),
            z.unwrap_or(f64::NAN) * 100.0,
            config.cfb_frequency_hz,
            config.loss_factors
        )])
    }
}
