//! Proves that the shake-table loop allocates nothing after construction, in its dynamic
//! substructuring form with a servo-hydraulic table under an inverse-model table controller:
//! a counting global allocator wraps the system one, and a full run must leave the allocation,
//! reallocation and deallocation counts unchanged. One test binary per loop, because the count
//! is process-wide.

mod counting;

use rild_control::{CfbConfig, MrVoltageInverseConfig};
use rild_devices::{DoubleIntegratorTrackerConfig, ShakeTableConfig, SmallMrDamperConfig};
use rild_rths::channel::Channel;
use rild_rths::compensator::ModelBasedFeedForward;
use rild_rths::components::{AnyCompensator, AnyController, AnyDevice, AnyElement, AnyTrackingLaw};
use rild_rths::controlled::ControlledStructure;
use rild_rths::element::ControlledDevice;
use rild_rths::fixed_step::{FixedStepLoop as _, Outcome};
use rild_rths::interlock::Limits;
use rild_rths::shake_table::{ShakeTableLoop, TableLimits, TableTarget};
use rild_rths::table::{CompensatedTracker, ControlledTable};
use rild_structures::{Element, Scheme, Structure};

fn main() {
    counting::run_test(
        "a_full_run_of_the_shake_table_loop_allocates_nothing_after_construction",
        a_full_run_of_the_shake_table_loop_allocates_nothing_after_construction,
    );
}

fn a_full_run_of_the_shake_table_loop_allocates_nothing_after_construction() {
    let dt = 0.0005;
    let steps = 40_000;
    let lower = Structure::load("base-isolated-5story").unwrap();
    let cfb = Element::parse(&lower, "cfb:story=0:eta=0.3:freq_hz=0.25").unwrap();
    let sub = ControlledStructure::with_interface(
        &lower,
        Scheme::Zoh,
        dt,
        vec![(cfb.link, AnyElement::from_element(&lower, &cfb, dt).unwrap())],
        "5",
    )
    .unwrap();
    let specimen = Structure::load("isolated-specimen-sdof").unwrap();
    let k = specimen.links()[0].stiffness_n_per_m;
    let controller =
        CfbConfig { loss_factor: 0.4, stiffness_n_per_m: k, frequency_hz: 0.25, clip_to_dissipative: true };
    let mr = ControlledDevice::new(
        AnyDevice::SmallMr(SmallMrDamperConfig::default().build(dt).unwrap()),
        AnyController::Cfb(controller.build(dt).unwrap()),
        AnyTrackingLaw::MrVoltageInverse(MrVoltageInverseConfig::default().build(dt).unwrap()),
    )
    .unwrap();
    let spec =
        ControlledStructure::new(&specimen, Scheme::Zoh, dt, vec![(0, AnyElement::Controlled(Box::new(mr)))])
            .unwrap();
    let inverse =
        ModelBasedFeedForward::from_coefficients([1.0, 1.0 / 30.0 + 0.005, 0.0, 0.0], 0.5, dt).unwrap();
    let table = ControlledTable::new(
        CompensatedTracker::new(
            DoubleIntegratorTrackerConfig::default().build(dt).unwrap(),
            AnyCompensator::ModelBased(inverse),
        ),
        ShakeTableConfig::default().build(dt).unwrap(),
    );
    let mut sim = ShakeTableLoop::new(
        table,
        spec,
        TableTarget::Substructure(sub),
        Limits::OFF,
        TableLimits::OFF,
        steps,
    )
    .unwrap();
    let ground: Vec<f64> =
        (0..steps).map(|i| 0.05 * (2.0 * std::f64::consts::PI * 0.3 * i as f64 * dt).sin()).collect();

    let outcome =
        counting::assert_allocation_free("a full run of the shake table loop", || sim.run(&ground, |_| {}));
    assert_eq!(outcome, Outcome::Completed);
    let recorder = sim.recorder();
    assert_eq!(recorder.len(), steps);
    let peak = |c| recorder.column(c).unwrap().iter().fold(0.0_f64, |m: f64, f| m.max(f.abs()));
    // The table moved, the specimen loaded it, and both structures' devices worked.
    assert!(peak(Channel::TableAcceleration) > 0.1, "{}", peak(Channel::TableAcceleration));
    assert!(peak(Channel::BaseShear) > 100.0, "{}", peak(Channel::BaseShear));
    for e in 0..2 {
        assert!(peak(Channel::ElementForce(e)) > 10.0, "element {e}: {}", peak(Channel::ElementForce(e)));
    }
}
