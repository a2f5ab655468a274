//! External loads on the numerical loop's structure (`ControlledStructure::with_loads`, for wind
//! on the floors): exact for a held load, the same response as the ground motion they stand
//! for, and a non-finite load stops the run by name.

use rild_dsp::Process as _;
use rild_rths::channel::Channel;
use rild_rths::controlled::ControlledStructure;
use rild_rths::element::LinearElement;
use rild_rths::fixed_step::{FixedStepLoop as _, Outcome};
use rild_rths::interlock::{Limit, Limits};
use rild_rths::numerical::NumericalLoop;
use rild_structures::{Scheme, Structure};

fn sdof(m: f64, w: f64, zeta: f64) -> Structure {
    Structure::sdof(m, w, zeta).unwrap()
}

/// Steps `sim` with `loads[k]` set before step `k`, under no ground motion.
fn run_with_loads(
    sim: &mut NumericalLoop<LinearElement>,
    loads: &[Vec<f64>],
) -> Option<rild_rths::interlock::Trip> {
    for l in loads {
        sim.set_loads(l);
        if let Some(trip) = sim.process(0.0) {
            return Some(trip);
        }
    }
    None
}

#[test]
fn a_held_load_on_an_sdof_gives_the_exact_step_response() {
    let (m, w, zeta, f) = (2000.0, 2.0 * std::f64::consts::PI * 0.7, 0.05, 3.0e3);
    let s = sdof(m, w, zeta);
    let dt = 0.01;
    let steps = 600;
    let structure =
        ControlledStructure::<LinearElement>::with_loads(&s, Scheme::Zoh, dt, vec![], &[0]).unwrap();
    let mut sim = NumericalLoop::new(structure, Limits::OFF, steps);
    assert!(run_with_loads(&mut sim, &vec![vec![f]; steps]).is_none());
    let x = sim.recorder().column(Channel::Displacement(0)).unwrap();
    // Row k is the state at t_k, the load held from t_0: x(t) = F/k (1 − e^{−ζωt}(cos ω_d t +
    // ζ/√(1−ζ²) sin ω_d t)). ZOH is exact for a held input, so only rounding separates them.
    let wd = w * (1.0 - zeta * zeta).sqrt();
    let static_m = f / (m * w * w);
    let worst = x
        .iter()
        .enumerate()
        .map(|(k, xk)| {
            let t = k as f64 * dt;
            let exact = static_m
                * (1.0
                    - (-zeta * w * t).exp()
                        * ((wd * t).cos() + zeta / (1.0 - zeta * zeta).sqrt() * (wd * t).sin()));
            (xk - exact).abs()
        })
        .fold(0.0, f64::max);
    assert!(worst <= 1e-12 * static_m, "largest error {worst:e} m against a static {static_m:e} m");
}

#[test]
fn loads_equal_to_the_inertia_of_a_ground_motion_give_its_response() {
    let s = Structure::load("base-isolated-5story").unwrap();
    let n = s.dof_count();
    let dt = 0.001;
    let steps = 4000;
    let ag: Vec<f64> =
        (0..steps).map(|k| 0.8 * (2.0 * std::f64::consts::PI * 0.9 * k as f64 * dt).sin()).collect();
    let by_ground = {
        let structure = ControlledStructure::<LinearElement>::new(&s, Scheme::Zoh, dt, vec![]).unwrap();
        let mut sim = NumericalLoop::new(structure, Limits::OFF, steps);
        assert_eq!(sim.run(&ag, |_| {}), Outcome::Completed);
        sim.recorder().column(Channel::Displacement(n - 1)).unwrap()
    };
    // −M ι ẍ_g on every DOF.
    let m_iota: Vec<f64> =
        (0..n).map(|i| (0..n).map(|j| s.mass()[(i, j)] * s.influence()[j]).sum()).collect();
    let dofs: Vec<usize> = (0..n).collect();
    let structure =
        ControlledStructure::<LinearElement>::with_loads(&s, Scheme::Zoh, dt, vec![], &dofs).unwrap();
    let mut sim = NumericalLoop::new(structure, Limits::OFF, steps);
    let loads: Vec<Vec<f64>> = ag.iter().map(|a| m_iota.iter().map(|mi| -mi * a).collect()).collect();
    assert!(run_with_loads(&mut sim, &loads).is_none());
    let by_loads = sim.recorder().column(Channel::Displacement(n - 1)).unwrap();
    let peak = by_ground.iter().fold(0.0_f64, |p, x| p.max(x.abs()));
    let worst = by_ground.iter().zip(&by_loads).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    // The same linear map applied along two paths: rounding only (4000 steps of ~1e-16 each).
    assert!(
        peak > 1e-3 && worst <= 1e-10 * peak,
        "roof: largest difference {worst:e} m of a {peak:e} m peak"
    );
}

#[test]
fn a_non_finite_load_stops_the_run_by_name_and_bad_load_dofs_are_refused() {
    let s = sdof(1000.0, 3.0, 0.02);
    let structure =
        ControlledStructure::<LinearElement>::with_loads(&s, Scheme::Zoh, 0.01, vec![], &[0]).unwrap();
    let mut sim = NumericalLoop::new(structure, Limits::OFF, 10);
    let mut loads = vec![vec![1.0]; 10];
    loads[4] = vec![f64::NAN];
    let trip = run_with_loads(&mut sim, &loads).expect("the NaN load trips");
    assert_eq!(trip.limit, Limit::NonFinite);
    assert!(trip.to_string().contains("external load"), "{trip}");
    assert_eq!(sim.recorder().len(), 5, "the step with the NaN load is recorded, then the loop stops");
    for bad in [vec![1], vec![0, 0]] {
        let e = ControlledStructure::<LinearElement>::with_loads(&s, Scheme::Zoh, 0.01, vec![], &bad)
            .err()
            .expect("refused")
            .to_string();
        assert!(e.contains("load_dofs"), "{e}");
    }
}
