//! Properties of the `--device` parser (`Element::parse`): any text is `Ok` or an error, never a
//! panic; a well-formed spec, its fields in any order, carries its numbers exactly; a key given
//! twice, an unknown key or a missing one is refused naming it. A proptest harness on the
//! stable toolchain, quick enough for the ordinary test run.

use std::f64::consts::PI;

use proptest::prelude::*;
use rild_structures::{Element, ElementKind, Structure};

fn structure() -> Structure {
    Structure::load("base-isolated-5story").unwrap()
}

/// A device of each kind with its fields (the story first), values in their valid ranges.
fn spec() -> impl Strategy<Value = (String, Vec<(String, f64)>)> {
    let eta = 0.0..100.0_f64;
    let positive = 1e-3..1e3_f64;
    prop_oneof![
        (0.0..1e7_f64).prop_map(|c| ("viscous".to_owned(), vec![("c".to_owned(), c)])),
        eta.clone().prop_map(|e| ("rild".to_owned(), vec![("eta".to_owned(), e)])),
        (eta.clone(), positive.clone())
            .prop_map(|(e, f)| ("cfb".to_owned(), vec![("eta".to_owned(), e), ("freq_hz".to_owned(), f)])),
        (eta, positive, prop::bool::ANY).prop_map(|(e, eps, biot)| {
            let kind = if biot { "biot" } else { "makris" };
            (kind.to_owned(), vec![("eta".to_owned(), e), ("eps".to_owned(), eps)])
        }),
    ]
}

fn text(kind: &str, story: &str, fields: &[(String, f64)], order: &[usize]) -> String {
    let mut parts: Vec<String> = vec![format!("story={story}")];
    parts.extend(fields.iter().map(|(k, v)| format!("{k}={v:e}")));
    let ordered: Vec<&String> = order.iter().map(|&i| &parts[i % parts.len()]).collect();
    let mut seen = Vec::new();
    for p in ordered.into_iter().chain(&parts) {
        if !seen.contains(&p) {
            seen.push(p);
        }
    }
    let joined: Vec<&str> = seen.iter().map(|s| s.as_str()).collect();
    format!("{kind}:{}", joined.join(":"))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn any_text_is_ok_or_an_error(spec in "[a-z]{0,8}(:[a-z_]{0,8}=?[-0-9e.a-z]{0,12}){0,5}") {
        let s = structure();
        let _ = Element::parse(&s, &spec);
    }

    #[test]
    fn a_well_formed_spec_carries_its_numbers_in_any_field_order(
        (kind, fields) in spec(),
        order in prop::collection::vec(0_usize..4, 0..4),
        story in 0_usize..6,
    ) {
        let s = structure();
        let line = text(&kind, &story.to_string(), &fields, &order);
        let e = Element::parse(&s, &line).map_err(|e| TestCaseError::fail(format!("{line}: {e}")))?;
        // The printed value reads back to the same number ({:e} is exact for f64).
        let v = |name: &str| fields.iter().find(|(k, _)| k == name).unwrap().1;
        let expected = match kind.as_str() {
            "viscous" => ElementKind::Viscous { damping_n_s_per_m: v("c") },
            "rild" => ElementKind::Rild { loss_factor: v("eta") },
            "cfb" => ElementKind::Cfb { loss_factor: v("eta"), filter_frequency_rad_s: 2.0 * PI * v("freq_hz") },
            "biot" => ElementKind::Biot { loss_factor: v("eta"), epsilon_rad_s: v("eps") },
            _ => ElementKind::Makris { loss_factor: v("eta"), epsilon_rad_s: v("eps") },
        };
        prop_assert_eq!(e.kind, expected, "{}", line);
    }

    #[test]
    fn a_repeated_unknown_or_missing_key_is_refused_naming_it(
        (kind, fields) in spec(),
        which in 0_usize..3,
    ) {
        let s = structure();
        let line = text(&kind, "0", &fields, &[]);
        let (broken, named) = match which {
            0 => (format!("{line}:story=1"), "`story` is given twice".to_owned()),
            1 => (format!("{line}:speed=3"), "unexpected field `speed`".to_owned()),
            _ => {
                let key = &fields[0].0;
                let without: Vec<&str> = line.split(':').filter(|p| !p.starts_with(&format!("{key}="))).collect();
                (without.join(":"), format!("missing field `{key}`"))
            }
        };
        let e = Element::parse(&s, &broken).err().map(|e| e.to_string()).unwrap_or_default();
        prop_assert!(e.contains(&named), "{}: {}", broken, e);
    }
}
