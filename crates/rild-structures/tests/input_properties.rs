//! Properties of file handling (`rild_structures::input`, and the record and structure readers
//! on top of it) over temp files of every kind: only a regular file (or a link to one) is read,
//! and only when its size fits the memory budget; a folder, a FIFO, a device, a dangling link
//! or a link loop is refused with a message naming the path's kind (a FIFO is never waited on),
//! and an oversize file before a byte is read (a sparse file of tens of GiB would otherwise
//! take minutes and exhaust memory). A proptest harness on the stable toolchain, quick enough
//! for the ordinary test run. One test function: the budget is process-wide.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use proptest::prelude::*;
use rild_structures::input::{read_bytes, read_text};
use rild_structures::{GroundMotion, Structure};

/// What the path handed to a reader is.
#[derive(Clone, Copy, Debug)]
enum Kind {
    /// A regular file of this many bytes (sparse when large).
    Regular(u64),
    Folder,
    Fifo,
    /// A link to a regular file of this many bytes.
    LinkToRegular(u64),
    LinkToFifo,
    LinkToFolder,
    Dangling,
    Loop,
    DevZero,
}

fn kind() -> impl Strategy<Value = Kind> {
    let size = prop_oneof![0_u64..4096, 4096_u64..(1 << 20), Just(40 << 30)];
    prop_oneof![
        size.clone().prop_map(Kind::Regular),
        Just(Kind::Folder),
        Just(Kind::Fifo),
        size.prop_map(Kind::LinkToRegular),
        Just(Kind::LinkToFifo),
        Just(Kind::LinkToFolder),
        Just(Kind::Dangling),
        Just(Kind::Loop),
        Just(Kind::DevZero),
    ]
}

/// The bytes of a small regular file: a pattern, so the content read can be checked.
fn pattern(len: u64) -> Vec<u8> {
    (0..len).map(|i| b'a' + (i % 26) as u8).collect()
}

fn regular(path: &Path, len: u64) {
    if len <= 1 << 20 {
        std::fs::write(path, pattern(len)).unwrap();
    } else {
        std::fs::File::create(path).unwrap().set_len(len).unwrap();
    }
}

fn mkfifo(path: &Path) {
    assert!(std::process::Command::new("mkfifo").arg(path).status().unwrap().success());
}

/// Makes `dir/input` of `kind`; returns the path given to the readers.
fn make(dir: &Path, kind: Kind) -> PathBuf {
    let path = dir.join("input.txt");
    let target = dir.join("target");
    let link = |to: &Path| std::os::unix::fs::symlink(to, &path).unwrap();
    match kind {
        Kind::Regular(len) => regular(&path, len),
        Kind::Folder => std::fs::create_dir(&path).unwrap(),
        Kind::Fifo => mkfifo(&path),
        Kind::LinkToRegular(len) => {
            regular(&target, len);
            link(&target);
        }
        Kind::LinkToFifo => {
            mkfifo(&target);
            link(&target);
        }
        Kind::LinkToFolder => {
            std::fs::create_dir(&target).unwrap();
            link(&target);
        }
        Kind::Dangling => link(&target),
        Kind::Loop => link(&path),
        Kind::DevZero => return PathBuf::from("/dev/zero"),
    }
    path
}

/// The words the refusal of `kind` must hold (`None`: a regular file, read when it fits).
fn refusal(kind: Kind) -> Option<&'static str> {
    match kind {
        Kind::Regular(_) | Kind::LinkToRegular(_) => None,
        Kind::Folder | Kind::LinkToFolder => Some("is a folder"),
        Kind::Fifo | Kind::LinkToFifo => Some("is a FIFO"),
        Kind::Dangling => Some("No such file"),
        Kind::Loop => Some("symbolic links"),
        Kind::DevZero => Some("is a character device"),
    }
}

fn check(kind: Kind, budget: u64, dir: &Path) -> Result<(), TestCaseError> {
    let path = make(dir, kind);
    rild_structures::budget::set_limit_bytes(budget);
    let start = Instant::now();
    let bytes = read_bytes(&path);
    let text = read_text(&path);
    let record = GroundMotion::load(path.to_str().unwrap());
    let structure = Structure::load(path.to_str().unwrap());
    // Nothing was read that should not have been: each refusal is immediate.
    prop_assert!(start.elapsed() < Duration::from_secs(2), "{kind:?} took {:?}", start.elapsed());
    let shown = path.display().to_string();
    match (refusal(kind), kind) {
        (None, Kind::Regular(len) | Kind::LinkToRegular(len)) => {
            if len > budget {
                for e in [bytes.unwrap_err().to_string(), text.unwrap_err().to_string()] {
                    prop_assert!(e.contains(&format!("{len} bytes")) && e.contains("memory budget"), "{e}");
                }
                for e in [record.unwrap_err().to_string(), structure.unwrap_err().to_string()] {
                    prop_assert!(e.contains(&shown) && e.contains("memory budget"), "{e}");
                }
            } else {
                prop_assert_eq!(bytes.unwrap(), pattern(len));
                prop_assert_eq!(text.unwrap().len() as u64, len);
                // Not a record or a structure, but read: refused for its content, naming the file.
                prop_assert!(record.unwrap_err().to_string().contains(&shown));
                prop_assert!(structure.unwrap_err().to_string().contains(&shown));
            }
        }
        (Some(words), _) => {
            for e in [bytes.unwrap_err().to_string(), text.unwrap_err().to_string()] {
                prop_assert!(e.contains(words), "{kind:?}: {e}");
            }
            for e in [record.unwrap_err().to_string(), structure.unwrap_err().to_string()] {
                let named = e.contains(words)
                    || (matches!(kind, Kind::Folder | Kind::LinkToFolder) && e.contains("directory"));
                prop_assert!(e.contains(&shown) && named, "{kind:?}: {e}");
            }
        }
        (None, _) => unreachable!(),
    }
    Ok(())
}

#[test]
fn every_path_kind_is_read_only_as_a_regular_file_within_the_budget() {
    let root = std::env::temp_dir().join(format!("rild-input-properties-{}", std::process::id()));
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig::with_cases(160));
    let budgets = prop_oneof![Just(0_u64), 1_u64..8192, Just(4 << 30)];
    let case = std::cell::Cell::new(0);
    runner
        .run(&(kind(), budgets), |(kind, budget)| {
            case.set(case.get() + 1);
            let dir = root.join(case.get().to_string());
            std::fs::create_dir_all(&dir).unwrap();
            let result = check(kind, budget, &dir);
            std::fs::remove_dir_all(&dir).unwrap();
            result
        })
        .unwrap();
    rild_structures::budget::set_limit_bytes(4 << 30);
    let _ = std::fs::remove_dir_all(&root);
}
