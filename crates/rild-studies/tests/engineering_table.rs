//! The engineering outputs of the shake-table studies (issue 34): the whole structure's energy
//! balance closes once the work of the interface's error forces (`coupling_j`: the table's
//! tracking error, and with substructuring the delayed base shear) is counted, within the
//! step-and-hold bound of docs/theory.md §12; with a perfect table and no substructure there
//! is no error force, so the coupling is exactly zero.

use rild_rths::fixed_step::Pacing;
use rild_studies::engineering::Engineering;
use rild_studies::experiment::Experiment as _;
use rild_studies::shake_table::{ShakeTableRthsConfig, TableChoice};
use rild_studies::shake_table_inter_story::ShakeTableInterStory;
use rild_studies::shake_table_specimen::ShakeTableSpecimen;
use rild_studies::signals::Signal;
use rild_study_kit::{Quiet, Study, read_scenario};

/// Rounding of the sums over the ≤ 2·10⁴ steps here (as in tests/engineering.rs).
const ROUNDING: f64 = 1e-10;

struct Run {
    name: String,
    engineering: Engineering,
    /// `held_balance_factor` of the whole structure at the loop step.
    factor: f64,
    /// For an SDOF, the in-step term of docs/theory.md §12, `(Δt²/6)∫ẍᵀCẍ dt` (J): under a
    /// broadband record a 0.25 Hz isolator's relative acceleration is the ground's, not a
    /// free oscillation's, so the modal term alone does not bound the trapezoidal damping sum.
    in_step_j: f64,
}

fn run<S: Study<Scenario = ShakeTableRthsConfig>>(
    record: &str,
    scale: f64,
    seconds: f64,
    edit: impl Fn(&mut ShakeTableRthsConfig),
) -> Vec<Run> {
    let mut config: ShakeTableRthsConfig = read_scenario(&S::default_scenario()).unwrap();
    edit(&mut config);
    let p = config.prepare().unwrap();
    let mut scaled = rild_study_kit::records::load_ground_motion(record, scale, config.dt_s).unwrap();
    scaled.truncate((seconds / config.dt_s) as usize);
    let ground = config.ground_motion(scaled).unwrap();
    let factor = p.structure.held_balance_factor(config.dt_s).unwrap();
    config
        .controllers
        .iter()
        .map(|c| {
            let outcome = config.run_case(&p, c, &ground, None::<Pacing>, &Quiet).unwrap();
            assert!(outcome.stopped.is_none(), "{}: {:?}", c.name(), outcome.stopped);
            let engineering = outcome.signals.engineering.clone().unwrap();
            let in_step_j = if p.structure.dof_count() == 1 {
                let c = p.structure.damping()[(0, 0)];
                let absolute = outcome.signals.get(Signal::AbsoluteAcceleration(0));
                let sum: f64 = absolute.iter().zip(&ground).map(|(a, g)| (a - g).powi(2)).sum();
                config.dt_s.powi(2) / 6.0 * c * sum * config.dt_s
            } else {
                0.0
            };
            Run { name: c.name().to_owned(), engineering, factor, in_step_j }
        })
        .collect()
}

fn check_balance(runs: &[Run]) {
    for r in runs {
        let en = &r.engineering.energy;
        // Twice the in-step estimate, as `cargo xtask response`'s test takes it.
        let bound = (r.factor * en.inherent_damping_j + 2.0 * r.in_step_j) / en.input_j + ROUNDING;
        eprintln!(
            "{}: input {:.4e} J, coupling {:.4e} J ({:.2e} of input), balance error {:.3e} (bound {bound:.3e})",
            r.name,
            en.input_j,
            en.coupling_j.unwrap_or(f64::NAN),
            en.coupling_j.unwrap_or(f64::NAN) / en.input_j,
            en.balance_error
        );
        assert!(en.input_j > 0.0, "{}: {en:?}", r.name);
        assert!(
            en.coupling_j.is_some_and(f64::is_finite),
            "{}: a shake-table run reports its coupling",
            r.name
        );
        assert!(
            en.balance_error.abs() <= bound,
            "{}: balance error {:e} above its bound {bound:e}",
            r.name,
            en.balance_error
        );
    }
}

#[test]
fn specimen_on_the_servo_table_balances_with_the_table_error_counted() {
    let runs = run::<ShakeTableSpecimen>("kobe-jma-ns", 0.3, 12.0, |_| {});
    check_balance(&runs);
    // The servo table tracks imperfectly: its error does work.
    assert!(runs.iter().all(|r| r.engineering.energy.coupling_j.unwrap() != 0.0));
}

#[test]
fn specimen_on_a_perfect_table_has_no_coupling() {
    let runs = run::<ShakeTableSpecimen>("kobe-jma-ns", 0.3, 12.0, |c| c.table = TableChoice::Perfect);
    check_balance(&runs);
    for r in &runs {
        assert_eq!(r.engineering.energy.coupling_j, Some(0.0), "{}", r.name);
    }
}

#[test]
fn substructured_prototype_balances_with_the_interface_counted() {
    check_balance(&run::<ShakeTableInterStory>("kobe-jma-ns", 0.2, 8.0, |_| {}));
}

#[test]
fn substructured_prototype_on_a_perfect_table_still_pays_for_the_delay() {
    let runs = run::<ShakeTableInterStory>("kobe-jma-ns", 0.2, 8.0, |c| c.table = TableChoice::Perfect);
    check_balance(&runs);
    // The base shear reaches the substructure a step late: the interface is not conservative.
    assert!(runs.iter().all(|r| r.engineering.energy.coupling_j.unwrap() != 0.0));
}
