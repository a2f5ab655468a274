//! The engineering outputs of the shipped actuator studies (issue 34 item 5): every
//! controller's energy balance closes within the bound derived for the step and the hold
//! (docs/theory.md §12), and the envelopes and floor spectra have the promised shape.

use rild_rths::fixed_step::Pacing;
use rild_structures::Structure;
use rild_studies::actuator::ActuatorRthsConfig;
use rild_studies::base_isolated::BaseIsolated;
use rild_studies::engineering::{Engineering, QUOTED_PERIODS_S};
use rild_studies::experiment::Experiment as _;
use rild_studies::inter_story::InterStory;
use rild_studies::signals::Signal;
use rild_study_kit::{Quiet, Study, read_scenario};

/// Rounding of the sums over the 2·10⁴ steps here: each adds a term at most the record's input
/// energy with a relative error of 1 ulp, so `N·ε ≈ 4e-12`, taken ×25.
const ROUNDING: f64 = 1e-10;

fn run<S: Study<Scenario = ActuatorRthsConfig>>(
    record: &str,
    scale: f64,
    seconds: f64,
) -> Vec<(String, Engineering, f64)> {
    let config: ActuatorRthsConfig = read_scenario(&S::default_scenario()).unwrap();
    let p = config.prepare().unwrap();
    let mut ground = rild_study_kit::records::load_ground_motion(record, scale, config.dt_s).unwrap();
    ground.truncate((seconds / config.dt_s) as usize);
    let factor = p.structure.held_balance_factor(config.dt_s).unwrap();
    config
        .controllers
        .iter()
        .map(|c| {
            let outcome = config.run_case(&p, c, &ground, None::<Pacing>, &Quiet).unwrap();
            assert!(outcome.stopped.is_none(), "{}: {:?}", c.name(), outcome.stopped);
            let e = outcome.signals.engineering.clone().unwrap();
            // The streamed roof spectrum is the one of the roof's acceleration at the CSVs' rate
            // (every `csv_decimation`-th loop sample), bit for bit.
            let fs = &e.floor_spectra;
            let every = config.csv_decimation;
            assert_eq!(fs.sample_interval_s, config.dt_s * every as f64);
            let loop_rate = outcome.signals.get(Signal::AbsoluteAcceleration(p.roof));
            let roof: Vec<f64> = loop_rate.iter().step_by(every).copied().collect();
            let whole =
                rild_dsp::response_spectrum(&roof, fs.sample_interval_s, &fs.periods_s, fs.damping_ratio)
                    .unwrap();
            assert_eq!(fs.psa_m_per_s2[p.roof], whole.pseudo_acceleration_m_per_s2, "{}", c.name());
            // What the loop's rate would add (docs/theory.md §12 quotes it; informative only).
            let full =
                rild_dsp::response_spectrum(loop_rate, config.dt_s, &fs.periods_s, fs.damping_ratio).unwrap();
            let worst = full
                .pseudo_acceleration_m_per_s2
                .iter()
                .zip(&whole.pseudo_acceleration_m_per_s2)
                .map(|(f, d)| ((d - f) / f).abs())
                .fold(0.0, f64::max);
            eprintln!(
                "{}: roof PSA at the CSV rate against the loop rate: at most {worst:.2e} apart",
                c.name()
            );
            (c.name().to_owned(), e, factor)
        })
        .collect()
}

fn check_balance(runs: &[(String, Engineering, f64)]) {
    for (name, e, factor) in runs {
        let en = &e.energy;
        assert!(en.input_j > 0.0 && en.devices_j[0] > 0.0, "{name}: {en:?}");
        let bound = factor * en.inherent_damping_j / en.input_j + ROUNDING;
        assert!(
            en.balance_error.abs() <= bound,
            "{name}: balance error {:e} above its bound {bound:e}",
            en.balance_error
        );
        assert!(en.coupling_j.is_some_and(f64::is_finite), "{name}: an RTHS run reports its coupling");
    }
}

#[test]
fn base_isolated_balances_within_the_step_and_hold_bound() {
    let runs = run::<BaseIsolated>("kobe-jma-ns", 0.3, 10.0);
    check_balance(&runs);
    let s = Structure::load("base-isolated-5story").unwrap();
    for (name, e, _) in &runs {
        let v = &e.envelopes;
        assert_eq!(v.story_drift_m.len(), 6);
        for (d, r) in v.story_drift_m.iter().zip(&v.story_drift_ratio) {
            assert_eq!(*r, Some(d / 3.5), "{name}: the fixture's stated 3.5 m");
        }
        assert_eq!(e.base_shear.peak_n, v.story_shear_n[0]);
        assert!((e.base_shear.coefficient - e.base_shear.peak_n / s.weight_n()).abs() < 1e-15);
        // Shear grows downwards: every story carries the floors above it, and the base all.
        assert!(v.story_shear_n[0] >= v.story_shear_n[5], "{name}: {:?}", v.story_shear_n);
        let fs = &e.floor_spectra;
        assert!(fs.periods_s.len() >= 64 && fs.periods_s.windows(2).all(|w| w[0] < w[1]));
        assert!(QUOTED_PERIODS_S.iter().all(|p| fs.periods_s.contains(p)));
        assert_eq!((fs.psa_m_per_s2.len(), fs.floors[0].as_str(), fs.damping_ratio), (6, "0", 0.05));
    }
}

#[test]
fn inter_story_balances_within_the_step_and_hold_bound() {
    check_balance(&run::<InterStory>("hachinohe-ns", 0.5, 6.0));
}
