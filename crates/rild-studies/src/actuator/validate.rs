//! Checks of an actuator-RTHS scenario before anything is built or written: every value a
//! run depends on, and every part a run may build whichever controllers it runs.

use rild_study_kit::RecordChoice;

use rild_rths::fault::Fault;

use super::{ActuatorRthsConfig, Transfer, controller_settings, damper_model, overdriven_clipped};
use crate::config::ControllerSpec;
use crate::{StudyError, positive};

/// Longest loop step accepted (s).
const MAX_DT_S: f64 = 0.01;
/// Most devices in parallel accepted.
const MAX_DEVICES: usize = 1000;

/// Checks the values a run depends on, before anything is built or written.
pub fn validate(config: &ActuatorRthsConfig) -> Result<(), StudyError> {
    crate::loop_step(
        config.dt_s,
        MAX_DT_S,
        "the loop must run at 100 Hz or faster to resolve the damper and the building",
    )?;
    positive("loss_factor", config.loss_factor)?;
    positive("passive_on_current_a", config.passive_on_current_a)?;
    if config.passive_on_current_a > config.damper.max_current_a {
        // The coil driver would clip it silently while summary.json recorded the asked value.
        return Err(StudyError::parameter(
            "passive_on_current_a",
            config.passive_on_current_a,
            format!("exceeds the damper's damper.max_current_a = {} A", config.damper.max_current_a),
        ));
    }
    crate::engineering::check_spectrum_damping_ratio(config.spectrum_damping_ratio)?;
    positive("cfb_frequency_hz", config.cfb_frequency_hz)?;
    positive("nominal_frequency_hz", config.nominal_frequency_hz)?;
    if !(1..=MAX_DEVICES).contains(&config.device_count) {
        return Err(StudyError::parameter("device_count", config.device_count as f64, "must be 1 to 1000"));
    }
    validate_records(&config.records)?;
    ControllerSpec::validate_warm_up_variants(&config.controllers)?;
    ControllerSpec::validate_names(&config.controllers)?;
    for c in &config.controllers {
        if let ControllerSpec::CfbAt { name, frequency_hz } = c {
            positive(&format!("controllers.cfb_at({name}).frequency_hz"), *frequency_hz)?;
        }
        if let ControllerSpec::SemiActiveBound { name, of } = c
            && (!of.has_desired_force() || matches!(**of, ControllerSpec::SemiActiveBound { .. }))
        {
            return Err(StudyError::Scenario {
                path: format!("controllers.semi_active_bound({name}).of").into(),
                message: format!("`{}` asks for no force of its own to bound", of.name()),
            });
        }
        if let ControllerSpec::ViscousEquivalent { name, frequency_hz } = c {
            positive(&format!("controllers.viscous_equivalent({name}).frequency_hz"), *frequency_hz)?;
            if config.transfer == Transfer::Actuator {
                return Err(StudyError::Scenario {
                    path: format!("controllers.viscous_equivalent({name})").into(),
                    message: "the actuator's specimen is the MR damper; a viscous damper in its place needs \
                              `transfer: numerical`"
                        .to_owned(),
                });
            }
        }
        if let ControllerSpec::ViscousMatched { name, .. } = c {
            return Err(StudyError::Scenario {
                path: format!("controllers.viscous_matched({name})").into(),
                message: "the actuator experiment's specimen is the MR damper; a matched viscous damper \
                          is available in the shake-table experiments"
                    .to_owned(),
            });
        }
    }
    validate_every_part(config)?;
    for (i, fault) in config.faults.iter().enumerate() {
        fault.window(config.dt_s)?;
        if config.transfer == Transfer::Numerical && !matches!(fault, Fault::CoilOpenCircuit { .. }) {
            return Err(StudyError::Scenario {
                path: format!("faults[{i}]").into(),
                message: format!(
                    "`{}` acts on the laboratory (sensors, actuator, frame clock); with `transfer: numerical` \
                     only the damper's coil_open_circuit applies",
                    fault.label()
                ),
            });
        }
    }
    if config.csv_decimation == 0 {
        return Err(StudyError::parameter("csv_decimation", 0.0, "must be at least 1"));
    }
    config.limits.validate().map_err(|(field, value)| {
        StudyError::parameter(format!("limits.{field}"), value, "must be positive (inf turns the limit off)")
    })
}

/// Builds once every part a run may build, whichever controllers and tracking law this run
/// uses, so that a bad value in a part this run leaves out (the adaptive settings when only
/// `cfb` runs, the over-driven law's deadband under the lag-aware law) is refused by name
/// now rather than in a later run, or never.
fn validate_every_part(config: &ActuatorRthsConfig) -> Result<(), StudyError> {
    let dt = config.dt_s;
    let control = |component: &str| {
        let component = component.to_owned();
        move |source| StudyError::Control { component, source }
    };
    // The stiffness does not come from the scenario; any positive one checks the rest.
    controller_settings(config).build(&ControllerSpec::AdaptiveVd, 1.0).map_err(|e| match e {
        StudyError::Control { source, .. } => StudyError::Control { component: "adaptive".into(), source },
        other => other,
    })?;
    config.tracking.lag_aware(damper_model(&config.damper)).build::<f64>(dt).map_err(control("tracking"))?;
    overdriven_clipped(config)
        .build::<f64>(dt)
        .map_err(|source| StudyError::Control { component: "tracking_deadband_n".into(), source })?;
    config.damper.build(dt).map_err(|source| StudyError::Device { component: "damper", source })?;
    config.compensator.build(dt)?;
    Ok(())
}

/// Checks the records of a scenario: at least one, positive scales, valid windows.
pub fn validate_records(records: &[RecordChoice]) -> Result<(), StudyError> {
    if records.is_empty() {
        return Err(StudyError::parameter("records", 0.0, "at least one record is needed"));
    }
    for (i, r) in records.iter().enumerate() {
        if !(r.scale.is_finite() && r.scale > 0.0) {
            return Err(StudyError::parameter("records.scale", r.scale, "must be finite and positive"));
        }
        if let Some(d) = r.scale_to_reference_drift_m {
            positive(&format!("records[{i}].scale_to_reference_drift_m"), d)?;
        }
        if let Some(f) = r.scale_to_reference_force_n {
            positive(&format!("records[{i}].scale_to_reference_force_n"), f)?;
            if r.scale_to_reference_drift_m.is_some() {
                return Err(StudyError::parameter(
                    format!("records[{i}].scale_to_reference_force_n"),
                    f,
                    "give either scale_to_reference_drift_m or scale_to_reference_force_n, not both",
                ));
            }
        }
        if let Some((a, b)) = r.window_s
            && !(a.is_finite() && b.is_finite() && a >= 0.0 && b > a)
        {
            return Err(StudyError::parameter(
                format!("records[{i}].window_s"),
                b,
                "must be (start, end) with 0 ≤ start < end",
            ));
        }
    }
    Ok(())
}
