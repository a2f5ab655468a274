//! Properties of sweep expansion (`SweepSpec::parse`, `expand`): any text is `Ok` or an error,
//! never a panic or an abort; a grid of any size is sized against the memory budget before it
//! is expanded (refused naming its run count, however large); an accepted sweep expands to
//! exactly its run count with one id per distinct run, the id following the run's content
//! (an override by its parsed value, not its spelling), not its position; a run given twice is
//! refused naming both. A proptest harness on the stable toolchain, quick enough for the
//! ordinary test run.

use std::collections::HashSet;
use std::path::Path;

use proptest::prelude::*;
use rild_studies::sweep::SweepSpec;
use rild_studies::sweep::spec::BYTES_PER_RUN;

/// A small budget, so that an accepted sweep expands quickly: 4096 runs.
const BUDGET_BYTES: u64 = 4096 * BYTES_PER_RUN as u64;

fn budget() {
    rild_structures::budget::set_limit_bytes(BUDGET_BYTES);
}

const RECORDS: [&str; 6] = ["kobe-jma-ns", "hachinohe-ns", "el-centro-ns", "a/b.at2", "x y", "ü"];
const SCALES: [f64; 6] = [0.1, 0.2, 0.30000000000000004, 0.3, 1.0, 1e-300];
const ETAS: [f64; 4] = [0.2, 0.4, 0.6, 1.5];
const CONTROLLERS: [&str; 4] = ["cfb", "passive-on", "adaptive-vd", "ideal-rild"];
/// Override sets; the last two spell the second and third differently (the same runs).
const SETS: [&[&str]; 6] = [
    &[],
    &["dt_s=0.001"],
    &["csv_decimation=10"],
    &["dt_s=0.001", "csv_decimation=10"],
    &[" dt_s = 1.0e-3"],
    &["csv_decimation=1e1"],
];
/// The set each of [`SETS`] is the same as.
const SAME_SET: [usize; 6] = [0, 1, 2, 3, 1, 2];

/// A grid given by indices into the pools above (an index may repeat: a duplicate value), and
/// runs listed after it.
#[derive(Clone, Debug)]
struct Sweep {
    records: Vec<usize>,
    scales: Vec<usize>,
    etas: Vec<usize>,
    controllers: Vec<usize>,
    sets: Vec<usize>,
    listed: Vec<(usize, usize, Option<usize>, usize)>,
}

fn axis(pool: usize, max: usize) -> impl Strategy<Value = Vec<usize>> {
    prop::collection::vec(0..pool, 0..=max)
}

fn sweep() -> impl Strategy<Value = Sweep> {
    (
        axis(RECORDS.len(), 7),
        axis(SCALES.len(), 7),
        axis(ETAS.len(), 4),
        axis(CONTROLLERS.len(), 5),
        axis(SETS.len(), 4),
        prop::collection::vec(
            (0..RECORDS.len(), 0..SCALES.len(), prop::option::of(0..ETAS.len()), 0..CONTROLLERS.len()),
            0..4,
        ),
    )
        .prop_map(|(records, scales, etas, controllers, sets, listed)| Sweep {
            records,
            scales,
            etas,
            controllers,
            sets,
            listed,
        })
}

fn list<T>(indices: &[usize], show: impl Fn(usize) -> T) -> String
where
    T: std::fmt::Display,
{
    indices.iter().map(|&i| show(i).to_string()).collect::<Vec<_>>().join(", ")
}

fn quoted(s: &str) -> String {
    format!("{s:?}")
}

fn sweep_text(s: &Sweep, with_grid: bool) -> String {
    let grid = if with_grid {
        format!(
            "grid: (records: [{}], scales: [{}], loss_factors: [{}], controllers: [{}], sets: [{}]),",
            list(&s.records, |i| quoted(RECORDS[i])),
            list(&s.scales, |i| format!("{:?}", SCALES[i])),
            list(&s.etas, |i| format!("{:?}", ETAS[i])),
            list(&s.controllers, |i| quoted(CONTROLLERS[i])),
            list(&s.sets, |i| format!(
                "[{}]",
                SETS[i].iter().map(|o| quoted(o)).collect::<Vec<_>>().join(", ")
            )),
        )
    } else {
        String::new()
    };
    let runs: Vec<String> = s
        .listed
        .iter()
        .map(|&(r, sc, eta, c)| {
            let eta = eta.map_or(String::new(), |e| format!("loss_factor: {:?}, ", ETAS[e]));
            format!(
                "(record: {}, scale: {:?}, {eta}controller: {})",
                quoted(RECORDS[r]),
                SCALES[sc],
                quoted(CONTROLLERS[c])
            )
        })
        .collect();
    format!("(study: \"base-isolated\", {grid} runs: [{}])", runs.join(", "))
}

/// The distinct runs the sweep describes, as tuples of pool indices (`None`: the scenario's η).
fn expected_runs(s: &Sweep) -> Vec<(usize, usize, Option<usize>, usize, usize)> {
    let etas: Vec<Option<usize>> =
        if s.etas.is_empty() { vec![None] } else { s.etas.iter().copied().map(Some).collect() };
    let sets = if s.sets.is_empty() { vec![0] } else { s.sets.clone() };
    let mut runs = Vec::new();
    for &r in &s.records {
        for &sc in &s.scales {
            for &e in &etas {
                for &c in &s.controllers {
                    for &set in &sets {
                        runs.push((r, sc, e, c, SAME_SET[set]));
                    }
                }
            }
        }
    }
    runs.extend(s.listed.iter().map(|&(r, sc, e, c)| (r, sc, e, c, 0)));
    runs
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn any_text_is_ok_or_an_error(text in r#"\(study: "(base-isolated|x)",( grid: \((records|scales|controllers|loss_factors|sets): \[[-0-9.e"a-z, \[\]]{0,30}\],?\){0,2},?)? runs: \[[-(a-z0-9.:" ,)]{0,60}\]\)"#) {
        budget();
        let _ = SweepSpec::parse(&text, Path::new("fuzz.ron"));
    }

    /// A grid of any shape: refused by the budget before expansion when too large, else
    /// refused naming a duplicate, else expanded to its run count with one id per run.
    #[test]
    fn a_grid_is_sized_before_expansion_and_each_distinct_run_has_its_own_id(s in sweep()) {
        budget();
        let text = sweep_text(&s, true);
        let runs = expected_runs(&s);
        let count = runs.len() as u128;
        let parsed = SweepSpec::parse(&text, Path::new("grid.ron"));
        if count * BYTES_PER_RUN > u128::from(BUDGET_BYTES) {
            let e = parsed.expect_err("a sweep over the budget was accepted").to_string();
            prop_assert!(e.contains(&format!("a sweep of {count} runs")) && e.contains("memory budget"), "{e}");
            return Ok(());
        }
        if count == 0 {
            let e = parsed.expect_err("an empty sweep was accepted").to_string();
            prop_assert!(e.contains("no runs"), "{e}");
            return Ok(());
        }
        let distinct: HashSet<_> = runs.iter().collect();
        if distinct.len() < runs.len() {
            let e = parsed.expect_err("a duplicated run was accepted").to_string();
            prop_assert!(e.contains("are the same run") && e.contains("list each run once"), "{e}");
            return Ok(());
        }
        let spec = parsed.map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert_eq!(spec.run_count(), count);
        let planned = spec.expand();
        prop_assert_eq!(planned.len(), runs.len());
        let ids: HashSet<&str> = planned.iter().map(|p| p.id.as_str()).collect();
        prop_assert_eq!(ids.len(), planned.len(), "two distinct runs share an id");
        for (i, p) in planned.iter().enumerate() {
            prop_assert_eq!(p.index, i);
            prop_assert_eq!(spec.run_id(&p.run), p.id.clone());
        }
        // The id follows the content: the listed runs alone, in reverse order, keep theirs.
        let mut alone = s.clone();
        alone.listed.reverse();
        if let Ok(listed) = SweepSpec::parse(&sweep_text(&alone, false), Path::new("listed.ron")) {
            for p in listed.expand() {
                prop_assert!(ids.contains(p.id.as_str()), "run {:?} changed its id", p.run);
            }
        }
    }

    /// Grids of up to 10¹⁵ runs from a few hundred values: refused naming the count, at once.
    #[test]
    fn a_huge_grid_is_refused_before_anything_is_expanded(axes in prop::collection::vec(1_usize..1000, 5)) {
        budget();
        let count: u128 = axes.iter().map(|&n| n as u128).product();
        prop_assume!(count * BYTES_PER_RUN > u128::from(BUDGET_BYTES));
        let values = |n: usize, v: &str| vec![v; n].join(", ");
        let text = format!(
            r#"(study: "base-isolated", grid: (records: [{}], scales: [{}], loss_factors: [{}], controllers: [{}], sets: [{}]))"#,
            values(axes[0], r#""kobe-jma-ns""#),
            values(axes[1], "0.3"),
            values(axes[2], "0.5"),
            values(axes[3], r#""cfb""#),
            values(axes[4], "[]"),
        );
        let e = SweepSpec::parse(&text, Path::new("huge.ron")).unwrap_err().to_string();
        prop_assert!(e.contains(&format!("a sweep of {count} runs")) && e.contains("memory budget"), "{e}");
    }
}
