//! The building studies with no transfer system (`transfer: numerical`, issue 37): the damper
//! across the isolation story of the nonlinear building on the numerical loop. The energy
//! balance closes with the yielding stories as one of its terms, the viscous equivalent of ideal
//! RILD has the coefficient its definition gives, and what belongs to the laboratory is refused
//! by name.

use rild_rths::fixed_step::Pacing;
use rild_structures::ElementKind;
use rild_studies::actuator::{ActuatorRthsConfig, StoryDevice, Transfer, story_device};
use rild_studies::config::ControllerSpec;
use rild_studies::experiment::Experiment as _;
use rild_study_kit::{Quiet, Scenario as _, read_scenario};

fn config() -> ActuatorRthsConfig {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/scenarios/base-isolated-numerical.ron");
    read_scenario(&path).unwrap()
}

/// Rounding of the sums over the 3·10⁴ steps: `N·ε ≈ 7e-12`, taken ×15.
const ROUNDING: f64 = 1e-10;

#[test]
fn every_controller_balances_its_energy_with_the_yielding_stories_a_term() {
    let config = config();
    assert_eq!(config.transfer, Transfer::Numerical);
    let p = config.prepare().unwrap();
    assert!(p.structure.is_nonlinear());
    // Full-scale Kobe, its strong part: the lead core and the lower stories yield.
    let mut ground = rild_study_kit::records::load_ground_motion("kobe-jma-ns", 1.0, config.dt_s).unwrap();
    ground.truncate((15.0 / config.dt_s) as usize);
    // The bound of the held inputs with exact integration (docs/theory.md §12): the damping's
    // trapezoidal sum errs by at most 2(1+ζ²)(ωΔt)²/3 of the damping energy. Newmark's average
    // acceleration closes the kinetic, elastic and story terms exactly on the same samples and
    // errs on the damping by (Δt/4)·ΔvᵀCΔv a step, at most (ωΔt)²/4 of it: inside the bound.
    let factor = p.structure.held_balance_factor(config.dt_s).unwrap();
    for c in &config.controllers {
        let outcome = config.run_case(&p, c, &ground, None::<Pacing>, &Quiet).unwrap();
        assert!(outcome.stopped.is_none(), "{}: {:?}", c.name(), outcome.stopped);
        let e = outcome.signals.engineering.unwrap().energy;
        let stories = e.nonlinear_stories_j.unwrap();
        assert!(stories > 0.01 * e.input_j, "{}: the stories dissipate: {e:?}", c.name());
        let bound = factor * e.inherent_damping_j / e.input_j + ROUNDING;
        assert!(
            e.balance_error.abs() <= bound,
            "{}: balance error {:e} above {bound:e}",
            c.name(),
            e.balance_error
        );
        assert!(e.coupling_j.is_none(), "{}: no interface, no coupling term", c.name());
    }
}

#[test]
fn the_viscous_equivalent_dissipates_what_ideal_rild_does_at_its_frequency() {
    let config = config();
    let p = config.prepare().unwrap();
    let spec = ControllerSpec::ViscousEquivalent { name: "viscous".into(), frequency_hz: 0.25 };
    let StoryDevice::Viscous(e) = story_device(&config, &p, &spec).unwrap() else { panic!("a dashpot") };
    // Per cycle of amplitude X at ω: ideal RILD dissipates πηkX², a dashpot πcωX².
    let c = config.loss_factor * p.stiffness_n_per_m / (2.0 * std::f64::consts::PI * 0.25);
    assert_eq!(
        rild_rths::element::LinkElement::linear(&e),
        Some(ElementKind::Viscous { damping_n_s_per_m: c })
    );
    assert!((c - 0.6 * 3_287_000.0 / (0.5 * std::f64::consts::PI)).abs() < 1e-6 * c);
}

#[test]
fn what_belongs_to_the_laboratory_is_refused_by_name() {
    let mut lab = config();
    lab.transfer = Transfer::Actuator;
    let err = lab.validate().unwrap_err().to_string();
    assert!(err.contains("viscous_equivalent(viscous)") && err.contains("transfer: numerical"), "{err}");
    let mut faulty = config();
    faulty.faults = vec![rild_rths::fault::Fault::FrameOverrun { start_s: 1.0, duration_s: 0.5 }];
    let err = faulty.validate().unwrap_err().to_string();
    assert!(err.contains("faults[0]") && err.contains("laboratory"), "{err}");
    faulty.faults = vec![rild_rths::fault::Fault::CoilOpenCircuit { start_s: 1.0, duration_s: 0.5 }];
    faulty.validate().unwrap();
}

/// An independent method: on the linear building with the viscous equivalent (folded into the
/// exact ZOH integrator, so the only step error is the ground held over each step), the
/// numerical transfer's isolation drift is the frequency-domain solution of the same building
/// and dashpot. The hold delays the input by half a step, a phase error of `ωΔt/2`, 0.8 % at
/// 5 Hz, beyond any content the isolation drift has: 1 % NRMSE.
#[test]
fn the_linear_building_with_a_dashpot_matches_its_frequency_domain_solution() {
    let mut config = config();
    config.structure = "base-isolated-5story".into();
    config.integrator = rild_structures::Scheme::Zoh;
    let p = config.prepare().unwrap();
    let spec = ControllerSpec::ViscousEquivalent { name: "viscous".into(), frequency_hz: 0.25 };
    let mut ground = rild_study_kit::records::load_ground_motion("kobe-jma-ns", 0.3, config.dt_s).unwrap();
    ground.truncate((40.0 / config.dt_s) as usize);
    let outcome = config.run_case(&p, &spec, &ground, None::<Pacing>, &Quiet).unwrap();
    let drift = outcome.signals.get(rild_studies::signals::Signal::Drift(p.link));
    let c = config.loss_factor * p.stiffness_n_per_m / (2.0 * std::f64::consts::PI * 0.25);
    let label = p.structure.links()[p.link].label.clone();
    let dashpot =
        rild_structures::Element::new(&p.structure, &label, ElementKind::Viscous { damping_n_s_per_m: c })
            .unwrap();
    let model = rild_structures::FrequencyDomainModel::new_direct(&p.structure, &[dashpot]).unwrap();
    let reference = model
        .response(
            &ground,
            config.dt_s,
            &[rild_structures::Output::Displacement(p.structure.links()[p.link].upper)],
            &rild_structures::Padding::default(),
        )
        .unwrap()
        .remove(0);
    let rms = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
    let error: Vec<f64> = drift.iter().zip(&reference).map(|(a, b)| a - b).collect();
    let nrmse = rms(&error) / rms(&reference);
    assert!(nrmse < 0.01, "NRMSE {nrmse:.2e} of the isolation drift against the frequency domain");
    eprintln!("isolation drift against the frequency-domain solution: NRMSE {nrmse:.2e}");
}
