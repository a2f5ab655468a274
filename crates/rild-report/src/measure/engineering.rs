//! The report's numbers from the engineering outputs of a building run (issue 34 item 4;
//! `rild_studies::engineering`): the drift concentration of §2.3 and, as our own findings, the
//! energy balance, base-shear coefficient, roof spectra and acceleration envelope of the 5-story
//! base-isolated building under 30 % Kobe.

use rild_studies::engineering::{QUOTED_PERIODS_S, psa_at};
use rild_studies::runner::RecordResult;
use rild_study_kit::StudyError;

use super::run_of;
use crate::Measured;
use crate::claims::ENGINEERING_CONTROLLERS;

/// A run whose summary lacks an engineering block the report reads.
fn absent(p: &str, controller: &str, field: &str) -> StudyError {
    StudyError::parameter(
        "report",
        f64::NAN,
        format!("{p}: the {controller} run's summary.json has no `{field}`"),
    )
}

/// §2.3's "most of the inter-story drift in the isolation layer": for the reference (ideal
/// RILD), the isolation story's peak drift over the sum of the other stories' peak drifts
/// (story 0 is the isolation story of the 5-story fixture).
pub(super) fn drift_concentration(m: &mut Measured, p: &str, r: &RecordResult) -> Result<(), StudyError> {
    let c = "noncausal";
    let drifts = &run_of(r, c)?.envelopes.as_ref().ok_or_else(|| absent(p, c, "envelopes"))?.story_drift_m;
    let (isolation, rest) = drifts.split_first().ok_or_else(|| absent(p, c, "envelopes.story_drift_m"))?;
    m.put(
        &format!("{p}/{c}/isolation_drift_over_rest"),
        "ideal RILD: isolation-story peak drift / the sum of the other stories' peak drifts",
        "-",
        isolation / rest.iter().sum::<f64>(),
    );
    Ok(())
}

/// Our own findings for one record: per controller the energy shares, the balance error, the
/// RTHS coupling's share, the base-shear coefficient, the roof's pseudo-acceleration at the
/// quoted periods and its peak acceleration; then the adaptive laws' roof and floor
/// accelerations over passive-on's and CFB's over theirs.
pub(super) fn findings(m: &mut Measured, p: &str, r: &RecordResult) -> Result<(), StudyError> {
    let mut floor_accel: Vec<(&str, &[f64])> = Vec::new();
    for c in ENGINEERING_CONTROLLERS {
        let x = run_of(r, c)?;
        let id = |q: &str| format!("{p}/{c}/{q}");
        let e = x.energy.as_ref().ok_or_else(|| absent(p, c, "energy"))?;
        let devices: f64 = e.devices_j.iter().sum();
        m.put(&id("energy_input_j"), &format!("{c}: relative input energy"), "J", e.input_j);
        m.put(
            &id("device_energy_share"),
            &format!("{c}: energy the damper dissipated / input energy"),
            "-",
            devices / e.input_j,
        );
        m.put(
            &id("inherent_energy_share"),
            &format!("{c}: energy of the building's own damping / input energy"),
            "-",
            e.inherent_damping_j / e.input_j,
        );
        m.put(&id("energy_balance_error"), &format!("{c}: relative balance error"), "-", e.balance_error);
        if let Some(coupling) = e.coupling_j {
            m.put(
                &id("coupling_energy_share"),
                &format!("{c}: energy the RTHS interface added / input energy"),
                "-",
                coupling / e.input_j,
            );
        }
        let shear = x.base_shear.ok_or_else(|| absent(p, c, "base_shear"))?;
        m.put(
            &id("base_shear_coefficient"),
            &format!("{c}: peak base shear / weight"),
            "-",
            shear.coefficient,
        );
        let spectra = x.floor_spectra.as_ref().ok_or_else(|| absent(p, c, "floor_spectra"))?;
        let roof = spectra.psa_m_per_s2.len().checked_sub(1).ok_or_else(|| absent(p, c, "floor_spectra"))?;
        let damping = 100.0 * spectra.damping_ratio;
        for t in QUOTED_PERIODS_S {
            let psa = psa_at(spectra, roof, t).ok_or_else(|| absent(p, c, "floor_spectra.periods_s"))?;
            m.put(
                &id(&format!("roof_psa_{t}s")),
                &format!("{c}: roof pseudo-acceleration at {t} s ({damping:.0} % damping)"),
                "m/s²",
                psa,
            );
        }
        let envelopes = x.envelopes.as_ref().ok_or_else(|| absent(p, c, "envelopes"))?;
        let accel = envelopes.floor_accel_m_per_s2.as_slice();
        let top = accel.last().copied().ok_or_else(|| absent(p, c, "envelopes.floor_accel_m_per_s2"))?;
        m.put(&id("roof_peak_accel"), &format!("{c}: peak absolute roof acceleration"), "m/s²", top);
        floor_accel.push((c, accel));
    }
    let none: &[f64] = &[];
    let of = |c: &str| floor_accel.iter().find(|(name, _)| *name == c).map_or(none, |(_, a)| *a);
    let roof = |c: &str| of(c).last().copied().unwrap_or(f64::NAN);
    for law in ["adaptive-vd", "adaptive-ad"] {
        m.put(
            &format!("{p}/{law}/roof_accel_over_passive_on"),
            &format!("{law} / passive-on peak roof acceleration"),
            "-",
            roof(law) / roof("passive-on"),
        );
        let largest = of(law).iter().zip(of("passive-on")).map(|(a, b)| a / b).fold(f64::NAN, f64::max);
        m.put(
            &format!("{p}/{law}/max_floor_accel_ratio_over_passive_on"),
            &format!("largest over the floors of {law} / passive-on peak floor acceleration"),
            "-",
            largest,
        );
        m.put(
            &format!("{p}/cfb/roof_accel_over_{law}"),
            &format!("CFB / {law} peak roof acceleration"),
            "-",
            roof("cfb") / roof(law),
        );
    }
    Ok(())
}
