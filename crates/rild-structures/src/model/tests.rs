use std::path::Path;

use super::*;
use crate::StructureError;

fn parse(text: &str) -> Result<Structure, StructureError> {
    let p = Path::new("test.ron");
    StructureFile::from_ron(text, p)?.build(p)
}

const BUILDING: &str = r#"(name: "t", description: "d", model: ShearBuilding((
    first_floor: 0,
    units: (mass: "1e3 kg", stiffness: "kN/m", damping: "kN*s/m"),
    stories: [(mass: 2, stiffness: 3, damping: 0.5), (mass: 1, stiffness: 4, damping: 1)],
)))"#;

#[test]
fn shear_building_assembles_in_si_units() {
    let s = parse(BUILDING).unwrap();
    assert_eq!(s.dof_labels(), ["0", "1"]);
    assert_eq!(s.mass()[(0, 0)], 2000.0);
    assert_eq!(s.stiffness()[(0, 0)], 7000.0);
    assert_eq!(s.stiffness()[(0, 1)], -4000.0);
    assert_eq!(s.stiffness()[(1, 1)], 4000.0);
    assert_eq!(s.damping()[(0, 0)], 1500.0);
    let e = s.rild_matrix(s.link_index("1").unwrap(), 0.5);
    assert_eq!((e[(0, 0)], e[(0, 1)], e[(1, 0)], e[(1, 1)]), (2000.0, -2000.0, -2000.0, 2000.0));
    let e0 = s.rild_matrix(0, 0.5);
    assert_eq!((e0[(0, 0)], e0[(1, 1)]), (1500.0, 0.0));
}

fn check_invalid(text: &str, field: &str, value: &str) {
    match parse(text) {
        Err(StructureError::Invalid { file, field: f, value: v, .. }) => {
            assert_eq!(file, Path::new("test.ron"));
            assert_eq!(f, field);
            assert_eq!(v, value);
        }
        other => panic!("expected Invalid for {field}, got {other:?}"),
    }
}

#[test]
fn errors_name_file_field_and_value() {
    check_invalid(&BUILDING.replace("stiffness: 4,", "stiffness: -4,"), "model.stories[1].stiffness", "-4");
    check_invalid(&BUILDING.replace("mass: 2,", "mass: 0,"), "model.stories[0].mass", "0");
    check_invalid(&BUILDING.replace("damping: 0.5", "damping: -0.5"), "model.stories[0].damping", "-0.5");
    check_invalid(&BUILDING.replace("\"kN/m\"", "\"kN/mm\""), "model.units.stiffness", "\"kN/mm\"");
    check_invalid(
        &BUILDING.replace("first_floor: 0,", "damping_scale: [1],"),
        "model.damping_scale",
        "1 entries",
    );
    check_invalid(&BUILDING.replace("mass: 2,", "mass: inf,"), "model.stories[0].mass", "inf");
    // Units or values whose SI magnitude the modal analysis cannot carry: named where they
    // are read, in exponent form, not as a Cholesky pivot later.
    check_invalid(&BUILDING.replace("\"1e3 kg\"", "\"1e300 kg\""), "model.stories[0].mass", "2e300");
    check_invalid(
        &BUILDING.replace("stiffness: 3,", "stiffness: 1e-40,"),
        "model.stories[0].stiffness",
        "1e-40",
    );
    check_invalid(&BUILDING.replace("\"kN/m\"", "\"1e200 MN/m\""), "model.stories[0].stiffness", "3e206");
}

#[test]
fn matrices_are_checked_for_shape_symmetry_and_definiteness() {
    let ok = r#"(name: "m", description: "d", model: Matrices((
        mass_kg: [[1, 0], [0, 1]], damping_n_s_per_m: [[0, 0], [0, 0]],
        stiffness_n_per_m: [[2, -1], [-1, 1]],
        links: [(label: "a", lower: None, upper: 0, stiffness_n_per_m: 1)],
    )))"#;
    assert_eq!(parse(ok).unwrap().dof_count(), 2);
    check_invalid(
        &ok.replace("[[2, -1], [-1, 1]]", "[[2, -1], [-1.5, 1]]"),
        "model.stiffness_n_per_m[1][0]",
        "-1.5",
    );
    check_invalid(
        &ok.replace("[[2, -1], [-1, 1]]", "[[2, -1], [-1]]"),
        "model.stiffness_n_per_m[1]",
        "1 entries",
    );
    check_invalid(&ok.replace("[[1, 0], [0, 1]]", "[[1, 0], [0, -1]]"), "model.mass_kg", "matrix");
    check_invalid(
        &ok.replace("[[2, -1], [-1, 1]]", "[[-2, 0], [0, 1]]"),
        "model.stiffness_n_per_m",
        "eigenvalue -2e0",
    );
    check_invalid(&ok.replace("upper: 0", "upper: 2"), "model.links[0].upper", "2");
}

#[test]
fn parse_errors_and_unknown_names_are_reported() {
    assert!(matches!(parse("(name: 1)"), Err(StructureError::Parse { .. })));
    let e = Structure::load("no-such-building").unwrap_err().to_string();
    assert!(e.contains("no-such-building") && e.contains("base-isolated-5story"), "{e}");
}

#[test]
fn every_shipped_fixture_loads() {
    let names = structure_names();
    assert!(names.len() >= 7, "{names:?}");
    for name in names {
        let s = Structure::load(&name).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(s.name(), name, "fixture name field must match the file name");
    }
}

#[test]
fn model_e_units_are_converted_on_load() {
    let s = Structure::load("inter-story-isolated-14story").unwrap();
    assert_eq!(s.dof_count(), 15);
    assert!((s.mass()[(0, 0)] - 5435e3).abs() < 1e-6);
    assert!((s.links()[9].stiffness_n_per_m - 0.530e8).abs() < 1e-3);
    assert!((s.links()[9].damping_n_s_per_m - 30.4e5).abs() < 1e-6);
}

/// Issue 33: `first_floor` near i64::MAX labelled every floor above the limit alike (the label
/// add saturated). A first floor whose top label overflows is refused naming the field and
/// value; the largest that fits labels every floor distinctly; user labels must be distinct.
#[test]
fn floor_and_dof_labels_never_repeat() {
    let at = |first: i64| BUILDING.replace("first_floor: 0,", &format!("first_floor: {first},"));
    check_invalid(&at(i64::MAX), "model.first_floor", &i64::MAX.to_string());
    let e = parse(&at(i64::MAX)).unwrap_err().to_string();
    assert!(e.contains("first_floor + 1") && e.contains("share labels"), "{e}");
    let top = parse(&at(i64::MAX - 1)).unwrap();
    assert_eq!(top.dof_labels(), [(i64::MAX - 1).to_string(), i64::MAX.to_string()]);
    let low = parse(&at(i64::MIN)).unwrap();
    assert_eq!(low.dof_labels(), [i64::MIN.to_string(), (i64::MIN + 1).to_string()]);
    // One story at i64::MAX has no floor above it: its label fits.
    let one = BUILDING
        .replace("first_floor: 0,", &format!("first_floor: {},", i64::MAX))
        .replace(", (mass: 1, stiffness: 4, damping: 1)", "");
    assert_eq!(parse(&one).unwrap().dof_labels(), [i64::MAX.to_string()]);

    let matrices = r#"(name: "m", description: "d", model: Matrices((
        mass_kg: [[1, 0], [0, 1]], damping_n_s_per_m: [[0, 0], [0, 0]],
        stiffness_n_per_m: [[2, -1], [-1, 1]], dof_labels: ["roof", "top"],
        links: [(label: "a", lower: None, upper: 0, stiffness_n_per_m: 1),
                (label: "b", lower: Some(0), upper: 1, stiffness_n_per_m: 1)],
    )))"#;
    assert_eq!(parse(matrices).unwrap().dof_labels(), ["roof", "top"]);
    check_invalid(&matrices.replace("\"top\"", "\"roof\""), "model.dof_labels[1]", "`roof`");
    let e = parse(&matrices.replace("label: \"b\"", "label: \"a\"")).unwrap_err().to_string();
    assert!(e.contains("model.links[1].label") && e.contains("repeats model.links[0].label"), "{e}");
}
