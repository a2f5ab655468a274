//! Properties of the command-line conversions: any string given to a duration
//! (`--connect-timeout`, `--step-timeout`), a count (`--repetitions`), a budget
//! (`--memory-budget-gib`, `--work-budget-gflop`) or the adapter's stiffness ends in a value
//! that converts without a panic (a `Duration`, an allocation size) or in an error naming the
//! flag or field, never a panic; a valid value round-trips exactly from its printed form. A
//! proptest harness on the stable toolchain, quick enough for the ordinary test run.

use std::time::Duration;

use clap::Parser as _;
use proptest::prelude::*;

use crate::{Cli, Command};

/// Text a user might type for a number: ordinary, huge, tiny, signed, `inf`, `nan`, hex,
/// empty, with spaces or units.
fn number_text() -> impl Strategy<Value = String> {
    prop_oneof![
        r"[-+]?[0-9]{0,4}(\.[0-9]{0,4})?([eE][-+]?[0-9]{1,4})?",
        r"[-+]?(inf|infinity|INF|NaN|nan)",
        r"(0x[0-9a-f]{1,4}|[0-9]{1,25}|1e-3[0-9]{2}| 1|1 |1s|\.|-|)",
        any::<f64>().prop_map(|v| v.to_string()),
        any::<u64>().prop_map(|v| v.to_string()),
    ]
}

fn parse(args: &[&str]) -> Result<Cli, clap::Error> {
    Cli::try_parse_from(std::iter::once("cargo xtask").chain(args.iter().copied()))
}

/// The adapter settings `opensees-site` builds from these flags, or the error (clap's or the
/// settings').
fn site(flag: &str, value: &str) -> Result<rild_rths::adapter::AdapterSettings, String> {
    let cli = parse(&["opensees-site", &format!("--{flag}={value}")]).map_err(|e| e.to_string())?;
    let Command::OpenseesSite(args) = cli.command else { unreachable!() };
    crate::opensees_site::adapter_settings(&args).map_err(|e| e.to_string())
}

/// The field of [`rild_rths::adapter::AdapterSettings`] a flag sets.
fn field(flag: &str) -> &'static str {
    match flag {
        "connect-timeout" => "connect_timeout_s",
        "step-timeout" => "step_timeout_s",
        _ => "stiffness_n_per_m",
    }
}

fn value_of(s: &rild_rths::adapter::AdapterSettings, flag: &str) -> f64 {
    match flag {
        "connect-timeout" => s.connect_timeout_s,
        "step-timeout" => s.step_timeout_s,
        _ => s.stiffness_n_per_m,
    }
}

fn site_flag() -> impl Strategy<Value = &'static str> {
    prop_oneof![Just("connect-timeout"), Just("step-timeout"), Just("adapter-stiffness")]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// Any string: a clap error naming the flag, a settings error naming the field, or
    /// settings whose timeouts convert to a `Duration` (and a deadline) and whose stiffness
    /// divides a force into a finite displacement.
    #[test]
    fn any_text_for_a_site_flag_is_a_usable_value_or_an_error_naming_it(flag in site_flag(), text in number_text()) {
        match site(flag, &text) {
            Ok(s) => {
                for t in [s.connect_timeout_s, s.step_timeout_s] {
                    let d = Duration::try_from_secs_f64(t);
                    prop_assert!(d.is_ok(), "{flag}={text}: {t} s is no Duration");
                    prop_assert!(std::time::Instant::now().checked_add(d.unwrap()).is_some());
                }
                // The largest force a damper commands here, divided by k, is a finite
                // control displacement.
                prop_assert!((1e9 / s.stiffness_n_per_m).is_finite(), "{flag}={text}: k = {}", s.stiffness_n_per_m);
            }
            Err(e) => prop_assert!(e.contains(&format!("--{flag}")) || e.contains(field(flag)), "{flag}={text}: {e}"),
        }
    }

    /// A valid value, printed as Rust prints it, is read back exactly.
    #[test]
    fn a_valid_site_value_round_trips(flag in site_flag(), v in prop_oneof![1e-3..1e6_f64, Just(1e6), Just(0.001)]) {
        let s = site(flag, &v.to_string()).map_err(TestCaseError::fail)?;
        prop_assert_eq!(value_of(&s, flag), v);
        let s = site(flag, &format!("{v:e}")).map_err(TestCaseError::fail)?;
        prop_assert_eq!(value_of(&s, flag), v);
    }

    /// `bench --repetitions`: any string is a clap error naming the flag, a refusal naming the
    /// count and its limit, or a count of 1 to the limit (each allocates one slot).
    #[test]
    fn any_text_for_repetitions_is_a_bounded_count_or_an_error_naming_it(text in number_text()) {
        match parse(&["bench", &format!("--repetitions={text}")]) {
            Err(e) => prop_assert!(e.to_string().contains("--repetitions"), "{e}"),
            Ok(cli) => {
                let Command::Bench(args) = cli.command else { unreachable!() };
                match crate::bench::repetitions(args.repetitions) {
                    Ok(n) => prop_assert!((1..=crate::bench::MAX_REPETITIONS).contains(&n)),
                    Err(e) => {
                        let e = e.to_string();
                        prop_assert!(e.contains(&format!("--repetitions {}", args.repetitions)) && e.contains("at most"), "{e}");
                    }
                }
            }
        }
    }

    /// `--memory-budget-gib`, `--work-budget-gflop`: any string is an error naming the flag or
    /// a budget of at least one byte (flop) that fits a `u64`; a valid one round-trips.
    #[test]
    fn any_text_for_a_budget_is_in_range_or_an_error_naming_it(
        memory in prop::bool::ANY,
        text in number_text(),
        valid in 1e-6..1e6_f64,
    ) {
        let flag = if memory { "--memory-budget-gib" } else { "--work-budget-gflop" };
        let result = parse(&[&format!("{flag}={text}"), "fuzz", "--seconds=1"])
            .map_err(|e| e.to_string())
            .and_then(|cli| crate::budgets(&cli).map(|b| (cli, b)).map_err(|e| e.to_string()));
        match result {
            Ok((cli, (bytes, flops))) => {
                // The budget asked for, not a saturated conversion of it.
                let (asked, got) = if memory {
                    (cli.memory_budget_gib * f64::from(1u32 << 30), bytes)
                } else {
                    (cli.work_budget_gflop * 1e9, flops)
                };
                #[allow(clippy::cast_precision_loss, reason = "compared within one unit")]
                let got = got as f64;
                prop_assert!(got >= 1.0 && (got - asked).abs() < 1.0 + asked * 1e-15, "{flag}={text}: {got} for {asked}");
            }
            Err(e) => prop_assert!(e.contains(flag), "{flag}={text}: {e}"),
        }
        let cli = parse(&[&format!("{flag}={valid}"), "fuzz"]).unwrap();
        let given = if memory { cli.memory_budget_gib } else { cli.work_budget_gflop };
        prop_assert_eq!(given, valid);
    }
}
