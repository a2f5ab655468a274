//! The shake-table and suspension scenarios are validated whole, as the actuator studies' are:
//! a bad value in a part the run would not build (the adaptive settings when only CFB runs,
//! the damper when only a matched viscous damper does, the suspension's semi-active, Kalman
//! and adaptive parts) is refused naming the field, before any work.

use rild_studies::config::ControllerSpec;
use rild_studies::shake_table::ShakeTableRthsConfig;
use rild_studies::shake_table_inter_story::ShakeTableInterStory;
use rild_studies::shake_table_specimen::ShakeTableSpecimen;
use rild_studies::suspension::{Suspension, SuspensionScenario};
use rild_study_kit::{Scenario as _, Study as _, read_scenario};

#[test]
fn a_bad_value_in_a_part_no_shake_table_run_builds_is_refused_naming_it() {
    for path in [ShakeTableSpecimen::default_scenario(), ShakeTableInterStory::default_scenario()] {
        let base: ShakeTableRthsConfig = read_scenario(&path).unwrap();
        base.validate().unwrap();
        let check = |edit: &dyn Fn(&mut ShakeTableRthsConfig), field: &str| {
            let mut c = base.clone();
            edit(&mut c);
            let err = c.validate().expect_err(field).to_string();
            assert!(err.contains(field), "{}: {field}: {err}", path.display());
        };
        let cfb_only = |c: &mut ShakeTableRthsConfig| c.controllers = vec![ControllerSpec::Cfb];
        check(
            &|c| {
                cfb_only(c);
                c.adaptive.sampling_range_s = f64::NAN;
            },
            "sampling_range_s",
        );
        check(
            &|c| {
                cfb_only(c);
                c.adaptive.max_frequency_hz = -1.0;
            },
            "adaptive",
        );
        check(
            &|c| {
                c.controllers = vec![ControllerSpec::PassiveOff];
                c.damper.lag_time_constant_s = f64::NAN;
            },
            "lag_time_constant_s",
        );
    }
}

#[test]
fn a_bad_value_in_a_part_only_some_suspension_runs_build_is_refused_naming_it() {
    let base = SuspensionScenario::load(&Suspension::default_scenario()).unwrap();
    let check = |edit: &dyn Fn(&mut SuspensionScenario), field: &str| {
        let mut s = base.clone();
        edit(&mut s);
        let err = s.validate().expect_err(field).to_string();
        assert!(err.contains(field), "{field}: {err}");
    };
    check(&|s| s.adaptive.sampling_range_s = f64::NAN, "sampling_range_s");
    check(&|s| s.semi_active.damper.lag_time_constant_s = f64::NAN, "lag_time_constant_s");
    check(&|s| s.kalman.accelerometer.noise_rms = f64::NAN, "noise_rms");
    check(&|s| s.hybrid.skyhook_fraction = f64::NAN, "skyhook_fraction");
    // A reversed band would have panicked in the adaptive laws' clamp to it.
    check(&|s| s.adaptive.band_hz = (10.0, 1.0), "adaptive.band_hz");
    check(&|s| s.adaptive.band_hz = (f64::NAN, 1.0), "adaptive.band_hz");
}

/// A controller listed twice would write two CSV columns of one name (the first's values lost
/// to whoever reads by name): refused in every study with a controller list, naming both entries.
#[test]
fn a_controller_listed_twice_is_refused_naming_both_entries() {
    use rild_studies::actuator::ActuatorRthsConfig;
    use rild_studies::base_isolated::BaseIsolated;
    let mut actuator: ActuatorRthsConfig = read_scenario(&BaseIsolated::default_scenario()).unwrap();
    actuator.validate().unwrap();
    actuator.controllers = vec![ControllerSpec::Cfb, ControllerSpec::PassiveOn, ControllerSpec::Cfb];
    let err = actuator.validate().unwrap_err().to_string();
    assert!(
        err.contains("controllers[2]") && err.contains("controllers[0]") && err.contains("`cfb`"),
        "{err}"
    );
    let mut table: ShakeTableRthsConfig = read_scenario(&ShakeTableSpecimen::default_scenario()).unwrap();
    table.controllers = vec![ControllerSpec::PassiveOff, ControllerSpec::PassiveOff];
    let err = table.validate().unwrap_err().to_string();
    assert!(err.contains("controllers[1]") && err.contains("listed twice"), "{err}");
}
