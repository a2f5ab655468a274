//! Proves that the hybrid-simulation loop allocates nothing after construction: a counting
//! global allocator wraps the system one, and a full run of `process` calls must leave the
//! allocation, reallocation and deallocation counts unchanged.

use rild_rths::fixed_step::FixedStepLoop as _;
mod counting;

use rild_control::{CfbConfig, LagAwareTrackingConfig, MrDamperModel, OverdrivenClippedConfig};
use rild_devices::{LargeMrDamperConfig, PerfectSensor, ServoActuatorConfig};
use rild_rths::compensator::{AdaptiveFeedForwardConfig, PolynomialExtrapolation};
use rild_rths::components::{AnyCompensator, AnyController, AnyTrackingLaw};
use rild_rths::hybrid::{Components, HybridSimulation, Outcome, Sensors};
use rild_rths::interlock::Limits;

mod common;
use common::Sdof;

fn main() {
    counting::run_test(
        "a_full_run_allocates_nothing_after_construction",
        a_full_run_allocates_nothing_after_construction,
    );
}

fn a_full_run_allocates_nothing_after_construction() {
    let dt = 0.0005;
    let damper = LargeMrDamperConfig::default();
    let overdriven = AnyTrackingLaw::Overdriven(
        OverdrivenClippedConfig {
            coil_resistance_ohm: damper.coil_resistance_ohm,
            coil_inductance_h: damper.coil_inductance_h,
            max_voltage_v: damper.driver_max_voltage_v,
            max_current_a: damper.max_current_a,
            deadband_n: 2000.0,
        }
        .build(dt)
        .unwrap(),
    );
    // MrDamperModel::default() is LargeMrDamperConfig::default()'s damper.
    let lag_aware = AnyTrackingLaw::LagAware(
        LagAwareTrackingConfig::for_model(MrDamperModel::default(), 0.0).build(dt).unwrap(),
    );
    let polynomial = || AnyCompensator::Polynomial(PolynomialExtrapolation::new(3, 10.0, dt).unwrap());
    let adaptive = AdaptiveFeedForwardConfig {
        coefficients: [1.0, 0.012, 7.2e-5, 0.0],
        feedback_gain: 0.2,
        step_size: 2e-4,
        power_time_constant_s: 1.0,
        dead_zone_m: 2e-5,
        min_excitation_m: 1e-3,
        max_correction: [0.02, 0.3, 0.5],
    };
    full_run(&overdriven, polynomial(), dt);
    full_run(&lag_aware, polynomial(), dt);
    full_run(&overdriven, AnyCompensator::AdaptiveFeedForward(adaptive.build(dt).unwrap()), dt);
}

fn full_run(law: &AnyTrackingLaw, compensator: AnyCompensator, dt: f64) {
    let steps = 40_000;
    let k = 3.287e6;
    let m = k / (2.0 * std::f64::consts::PI * 0.25_f64).powi(2);
    let controller = AnyController::Cfb(
        CfbConfig { loss_factor: 0.6, stiffness_n_per_m: k, frequency_hz: 0.25, clip_to_dissipative: false }
            .build(dt)
            .unwrap(),
    );
    let specimen = LargeMrDamperConfig::default().build(dt).unwrap();
    let actuator = ServoActuatorConfig {
        // The stiff pre-yield branch of the damper needs the linearly implicit coupling.
        interface_damping_n_s_per_m: specimen.max_tangent_damping_n_s_per_m(),
        ..Default::default()
    };
    let components = Components {
        substructure: Sdof::new(m, 0.02 * 2.0 * (k * m).sqrt(), k, dt),
        controller,
        tracking_law: *law,
        compensator,
        plant: actuator.build(dt).unwrap(),
        specimen,
        sensors: Sensors {
            displacement: PerfectSensor,
            velocity: PerfectSensor,
            acceleration: PerfectSensor,
            force: PerfectSensor,
        },
    };
    let ground: Vec<f64> =
        (0..steps).map(|i| 0.2 * (2.0 * std::f64::consts::PI * 0.3 * i as f64 * dt).sin()).collect();
    let mut sim = HybridSimulation::new(components, Limits::OFF, dt, steps, &["base".to_owned()]);

    let outcome = counting::assert_allocation_free("a full run", || sim.run(&ground, |_| {}));
    assert_eq!(outcome, Outcome::Completed);
    let recorder = sim.recorder();
    assert_eq!(recorder.len(), steps);
    // The run did something physical: the damper moved and produced force.
    let peak_force = recorder
        .column(rild_rths::channel::Channel::SpecimenForce)
        .unwrap()
        .iter()
        .fold(0.0_f64, |m, f| m.max(f.abs()));
    assert!(peak_force > 10e3, "peak force {peak_force}");
}
