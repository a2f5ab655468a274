//! Properties of output staging (`rild_study_kit::staging`) over every kind of path already at
//! `--out` and beside it: a destination (or its `.incomplete` sibling) that is not absent, an
//! empty folder or a folder this program wrote is refused before anything is touched, naming
//! the path and what it is; otherwise a committed run replaces exactly the destination, a
//! failed one leaves everything as it was, an interrupted one only its `.incomplete` sibling;
//! stale staging siblings of ended processes are removed (or an old one put back) only when
//! marked, and foreign ones left. A proptest harness on the stable toolchain over temp
//! folders, quick enough for the ordinary test run.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use proptest::prelude::*;
use rild_study_kit::staging::{MARKER, MARKER_TEXT, StagedDir, claim_folder};

/// A process id that cannot be running (above Linux's largest `pid_max`).
const ENDED_PID: u32 = 4_000_000_000;

/// What is at a path before the run.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Absent,
    File,
    EmptyFolder,
    /// A folder with a file, no marker.
    ForeignFolder,
    /// A folder this program wrote, with a file.
    Marked,
    LinkToMarked,
    LinkToFile,
    Dangling,
    Loop,
    Fifo,
}

impl Kind {
    /// Whether staging may take the path over.
    fn acceptable(self) -> bool {
        matches!(self, Self::Absent | Self::EmptyFolder | Self::Marked)
    }

    /// The words of its refusal.
    fn named(self) -> &'static str {
        match self {
            Self::File => "is a regular file",
            Self::ForeignFolder => "did not write",
            Self::LinkToMarked | Self::LinkToFile | Self::Dangling | Self::Loop => "is a symbolic link",
            Self::Fifo => "is a FIFO",
            Self::Absent | Self::EmptyFolder | Self::Marked => "",
        }
    }
}

fn kind() -> impl Strategy<Value = Kind> {
    prop_oneof![
        3 => Just(Kind::Absent),
        1 => Just(Kind::File),
        1 => Just(Kind::EmptyFolder),
        1 => Just(Kind::ForeignFolder),
        2 => Just(Kind::Marked),
        1 => Just(Kind::LinkToMarked),
        1 => Just(Kind::LinkToFile),
        1 => Just(Kind::Dangling),
        1 => Just(Kind::Loop),
        1 => Just(Kind::Fifo),
    ]
}

/// A staging sibling a killed process may have left.
#[derive(Clone, Copy, Debug)]
struct Stale {
    old: bool,
    marked: bool,
    /// Of a process still running (init) rather than an ended one.
    alive: bool,
}

fn stale() -> impl Strategy<Value = Stale> {
    (any::<bool>(), any::<bool>(), prop::bool::weighted(0.2)).prop_map(|(old, marked, alive)| Stale {
        old,
        marked,
        alive,
    })
}

#[derive(Clone, Copy, Debug)]
enum Ending {
    Commit,
    Fail,
    Interrupt,
}

fn ending() -> impl Strategy<Value = Ending> {
    prop_oneof![Just(Ending::Commit), Just(Ending::Fail), Just(Ending::Interrupt)]
}

fn make(path: &Path, kind: Kind, aside: &Path) {
    let marked = |p: &Path| {
        std::fs::create_dir_all(p).unwrap();
        std::fs::write(p.join(MARKER), MARKER_TEXT).unwrap();
        std::fs::write(p.join("earlier.csv"), "earlier run").unwrap();
    };
    let link = |to: &Path| std::os::unix::fs::symlink(to, path).unwrap();
    match kind {
        Kind::Absent => {}
        Kind::File => std::fs::write(path, "someone's file").unwrap(),
        Kind::EmptyFolder => std::fs::create_dir(path).unwrap(),
        Kind::ForeignFolder => {
            std::fs::create_dir(path).unwrap();
            std::fs::write(path.join("thesis.tex"), "precious").unwrap();
        }
        Kind::Marked => marked(path),
        Kind::LinkToMarked => {
            marked(aside);
            link(aside);
        }
        Kind::LinkToFile => {
            std::fs::write(aside, "linked file").unwrap();
            link(aside);
        }
        Kind::Dangling => link(&aside.join("nowhere")),
        Kind::Loop => link(path),
        Kind::Fifo => {
            assert!(std::process::Command::new("mkfifo").arg(path).status().unwrap().success());
        }
    }
}

/// Everything under `root`, links not followed: path → what it is (a file's content, a link's
/// target).
fn snapshot(root: &Path) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    let mut stack = vec![root.to_owned()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap().flatten() {
            let p = entry.path();
            let name = p.strip_prefix(root).unwrap().display().to_string();
            let m = std::fs::symlink_metadata(&p).unwrap();
            let what = if m.file_type().is_symlink() {
                format!("link → {}", std::fs::read_link(&p).unwrap().display())
            } else if m.is_dir() {
                stack.push(p.clone());
                "folder".to_owned()
            } else if m.is_file() {
                format!("file {}", std::fs::read_to_string(&p).unwrap_or_default())
            } else {
                "special".to_owned()
            };
            out.insert(name, what);
        }
    }
    out
}

fn stale_path(parent: &Path, s: Stale) -> PathBuf {
    // pid 1 (init) is always running and is not this process.
    let pid = if s.alive { 1 } else { ENDED_PID };
    parent.join(format!(".out.{}-{pid}", if s.old { "old" } else { "partial" }))
}

/// `map` without the entries `names` and everything under them.
fn without(map: &BTreeMap<String, String>, names: &[&str]) -> BTreeMap<String, String> {
    let under = |k: &str| names.iter().any(|n| k == *n || k.starts_with(&format!("{n}/")));
    map.iter().filter(|(k, _)| !under(k)).map(|(k, v)| (k.clone(), v.clone())).collect()
}

fn listing(p: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(p)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

struct Case {
    destination: Kind,
    incomplete: Kind,
    stale: Vec<Stale>,
    ending: Ending,
}

fn run_case(root: &Path, c: &Case) -> Result<(), TestCaseError> {
    let out = root.join("out");
    let incomplete = root.join("out.incomplete");
    make(&out, c.destination, &root.join("aside-out"));
    make(&incomplete, c.incomplete, &root.join("aside-incomplete"));
    let mut stale = Vec::new();
    for (i, s) in c.stale.iter().enumerate() {
        let p = stale_path(root, *s);
        if p.exists() {
            continue;
        }
        std::fs::create_dir(&p).unwrap();
        std::fs::write(p.join(format!("stale{i}.csv")), "stale").unwrap();
        if s.marked {
            std::fs::write(p.join(MARKER), MARKER_TEXT).unwrap();
        }
        stale.push((p.file_name().unwrap().to_string_lossy().into_owned(), *s));
    }
    let before = snapshot(root);
    let staged = StagedDir::create(&out);
    let refused =
        [(c.destination, &out), (c.incomplete, &incomplete)].into_iter().find(|(k, _)| !k.acceptable());
    if let Some((kind, path)) = refused {
        let e = staged.expect_err("a path this program did not write was taken").to_string();
        prop_assert!(
            e.contains(&path.display().to_string()) && e.contains(kind.named()),
            "{:?}: {}",
            kind,
            e
        );
        prop_assert_eq!(snapshot(root), before.clone(), "a refused run touched something");
        // The same rule when a folder is claimed whole (the sweep's, a run's folder).
        if path == &out {
            prop_assert!(claim_folder(&out).is_err());
            prop_assert_eq!(snapshot(root), before);
        }
        return Ok(());
    }
    let staged = staged.map_err(|e| TestCaseError::fail(e.to_string()))?;
    let staging = staged.path().file_name().unwrap().to_string_lossy().into_owned();
    std::fs::write(staged.path().join("new.csv"), "new run").unwrap();
    let after_create = snapshot(root);
    // Stale siblings: an ended process' marked one is removed, or put back as the destination
    // when that is absent and it is an old one; a live process' one, or one without the marker,
    // is left as it was.
    let mut expected = before.clone();
    for (name, s) in &stale {
        if s.marked && !s.alive {
            if s.old && c.destination == Kind::Absent {
                let moved: Vec<(String, String)> = expected
                    .iter()
                    .filter(|(k, _)| k.starts_with(&format!("{name}/")))
                    .map(|(k, v)| (k.replacen(name.as_str(), "out", 1), v.clone()))
                    .collect();
                expected.insert("out".into(), "folder".into());
                expected.extend(moved);
            }
            expected = without(&expected, &[name]);
        }
    }
    prop_assert_eq!(without(&after_create, &[&staging]), expected, "stale siblings handled wrongly");
    match c.ending {
        Ending::Commit => {
            let done = staged.commit().map_err(|e| TestCaseError::fail(e.to_string()))?;
            prop_assert_eq!(&done, &out);
            prop_assert_eq!(listing(&out), vec![MARKER.to_owned(), "new.csv".to_owned()]);
            prop_assert!(!incomplete.exists(), "the committed run left the earlier .incomplete");
            let rest = without(&after_create, &[&staging, "out", "out.incomplete"]);
            prop_assert_eq!(without(&snapshot(root), &["out"]), rest);
        }
        Ending::Fail => {
            drop(staged);
            prop_assert_eq!(snapshot(root), without(&after_create, &[&staging]));
        }
        Ending::Interrupt => {
            let kept = staged.keep_incomplete().map_err(|e| TestCaseError::fail(e.to_string()))?;
            prop_assert_eq!(&kept, &incomplete);
            prop_assert_eq!(listing(&incomplete), vec![MARKER.to_owned(), "new.csv".to_owned()]);
            let rest = without(&after_create, &[&staging, "out.incomplete"]);
            prop_assert_eq!(without(&snapshot(root), &["out.incomplete"]), rest);
        }
    }
    Ok(())
}

#[test]
fn staging_takes_over_only_what_it_wrote_and_commits_or_leaves_exactly_the_destination() {
    let root = std::env::temp_dir().join(format!("rild-staging-properties-{}", std::process::id()));
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig::with_cases(100));
    let strategy = (kind(), kind(), prop::collection::vec(stale(), 0..4), ending());
    let n = std::cell::Cell::new(0);
    runner
        .run(&strategy, |(destination, incomplete, stale, ending)| {
            n.set(n.get() + 1);
            let dir = root.join(n.get().to_string());
            std::fs::create_dir_all(&dir).unwrap();
            let result = run_case(&dir, &Case { destination, incomplete, stale, ending });
            std::fs::remove_dir_all(&dir).unwrap();
            result
        })
        .unwrap();
    let _ = std::fs::remove_dir_all(&root);
}
