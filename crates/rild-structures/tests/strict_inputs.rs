//! Inputs that used to be accepted silently or misreported: a misspelt field in a structure
//! file, a record file with a UTF-8 byte-order mark, and record paths that are a directory or
//! do not exist.

use rild_structures::{GroundMotion, Structure};

fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("rild-strict-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn a_misspelt_structure_field_is_refused_with_the_valid_ones() {
    let dir = temp_dir("structure");
    let good =
        std::fs::read_to_string(rild_structures::fixtures_dir().join("structures/base-isolated-5story.ron"))
            .unwrap();
    assert!(good.contains("damping_scale"), "the fixture sets damping_scale");
    let path = dir.join("typo.ron");
    std::fs::write(&path, good.replace("damping_scale", "damping_scal")).unwrap();
    let err = Structure::load(path.to_str().unwrap()).unwrap_err().to_string();
    assert!(
        err.contains("damping_scal") && err.contains("damping_scale") && err.contains("typo.ron"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_record_with_a_byte_order_mark_reads_like_one_without() {
    let dir = temp_dir("bom");
    let text =
        std::fs::read_to_string(rild_structures::fixtures_dir().join("ground-motions/hachinohe-ns.txt"))
            .unwrap();
    let path = dir.join("hachinohe-bom.txt");
    std::fs::write(&path, format!("\u{feff}{text}")).unwrap();
    let with_bom = GroundMotion::load(path.to_str().unwrap()).unwrap();
    let plain = GroundMotion::load("hachinohe-ns").unwrap();
    assert_eq!(with_bom.acceleration_m_per_s2, plain.acceleration_m_per_s2);
    assert_eq!(with_bom.dt_s, plain.dt_s);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn directories_missing_files_and_unknown_names_are_told_apart() {
    let dir = temp_dir("paths");
    let err = |name: &str| GroundMotion::load(name).unwrap_err().to_string();
    let directory = err(dir.to_str().unwrap());
    assert!(directory.contains("is a directory") && directory.contains(dir.to_str().unwrap()), "{directory}");
    let missing = dir.join("no-such.txt");
    let missing_text = err(missing.to_str().unwrap());
    assert!(
        missing_text.contains("no such record file") && missing_text.contains("no-such.txt"),
        "{missing_text}"
    );
    let unknown = err("no-such-record");
    assert!(unknown.contains("unknown record") && unknown.contains("hachinohe-ns"), "{unknown}");
    std::fs::remove_dir_all(&dir).unwrap();
}
