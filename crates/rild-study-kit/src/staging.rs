//! Output folders written atomically: a run writes into a temporary sibling
//! (`.<name>.partial-<pid>`) and only a complete run renames it into place, so an earlier
//! complete folder survives any failure or interruption untouched. An interrupted run keeps what
//! it computed in `<name>.incomplete` instead (its `summary.json` says `"complete": false`).
//!
//! Replacing a complete folder takes two renames (old aside to `.<name>.old-<pid>`, new into
//! place) and then removes the old one: at no moment does the destination hold a mix of two
//! runs; between the renames it briefly does not exist.
//!
//! Only what this program wrote is ever moved, replaced or removed: every folder it stages
//! holds a marker file ([`MARKER`]) from its creation, and a destination must be absent, a
//! real folder holding one or an empty folder ([`check_destination`]); a regular file, a device, a symbolic link
//! or a foreign folder is refused before anything runs. Staging folders that a killed process
//! left beside a destination (`.partial-<pid>`, `.old-<pid>` of a pid no longer running, with
//! the marker) are cleaned up by the next run there: a partial one removed, an old one put
//! back when its destination is missing (the kill came between the renames) and removed
//! otherwise; one without the marker is reported and left.

use std::path::{Path, PathBuf};

use crate::StudyError;

/// The marker file every output folder this program writes holds; its one line says what
/// wrote it.
pub const MARKER: &str = ".rild-output";

/// The marker's content.
pub const MARKER_TEXT: &str = concat!(
    "written by rild ",
    env!("CARGO_PKG_VERSION"),
    " (an output folder: a later rild run with the same output path may replace it)\n"
);

fn io(path: &Path) -> impl Fn(std::io::Error) -> StudyError + '_ {
    move |source| StudyError::Io { path: path.to_owned(), source }
}

fn sibling(path: &Path, prefix: &str, suffix: &str) -> PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    path.with_file_name(format!("{prefix}{name}{suffix}"))
}

/// Whether `path` is a real folder (not a symbolic link to one) holding the marker.
#[must_use]
pub fn is_marked(path: &Path) -> bool {
    std::fs::symlink_metadata(path).is_ok_and(|m| m.is_dir())
        && std::fs::symlink_metadata(path.join(MARKER)).is_ok_and(|m| m.is_file())
}

/// Whether `path` is a folder with nothing in it (a fresh temporary folder): taking it over
/// loses nothing.
fn is_empty_folder(path: &Path) -> bool {
    std::fs::read_dir(path).is_ok_and(|mut entries| entries.next().is_none())
}

/// Refuses `path` as an output unless it does not exist, is a folder this program wrote or is
/// an empty folder (which it then takes over), naming what it is; nothing is touched.
pub fn check_destination(path: &Path) -> Result<(), StudyError> {
    let metadata = match std::fs::symlink_metadata(path) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(io(path)(e)),
    };
    if is_marked(path) || (metadata.is_dir() && is_empty_folder(path)) {
        return Ok(());
    }
    let what = if metadata.is_dir() {
        format!(
            "is a folder this program did not write (it holds no {MARKER} marker); choose a new path or remove it yourself"
        )
    } else {
        format!(
            "is {}; an output must be a new path or a folder this program wrote",
            rild_structures::input::kind_of(&metadata)
        )
    };
    Err(StudyError::Output { path: path.to_owned(), message: what })
}

/// What [`claim_folder`] did to the path, so that a run failing before it writes anything can
/// undo exactly that ([`Claimed::undo_if_unused`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Claimed {
    /// A folder this program wrote earlier, left as it was.
    Existing,
    /// A new folder, with the marker.
    Created,
    /// An empty folder that got the marker.
    Marked,
}

impl Claimed {
    /// Removes what the claim added to `path` (the marker, and the folder when the claim
    /// created it) when nothing else was written there since: a run refused after the claim
    /// leaves the path as it found it.
    pub fn undo_if_unused(self, path: &Path) {
        if self == Self::Existing || !is_marked(path) {
            return;
        }
        let only_marker = std::fs::read_dir(path)
            .is_ok_and(|entries| entries.filter_map(Result::ok).all(|e| e.file_name() == MARKER));
        if only_marker && std::fs::remove_file(path.join(MARKER)).is_ok() && self == Self::Created {
            let _ = std::fs::remove_dir(path);
        }
    }
}

/// Creates the folder `path` for outputs, with the marker, unless it already is one this
/// program wrote (then it is left as it is); an empty folder gets the marker; refuses anything
/// else there ([`check_destination`]).
pub fn claim_folder(path: &Path) -> Result<Claimed, StudyError> {
    check_destination(path)?;
    if is_marked(path) {
        return Ok(Claimed::Existing);
    }
    let claimed = if std::fs::symlink_metadata(path).is_ok() { Claimed::Marked } else { Claimed::Created };
    std::fs::create_dir_all(path).map_err(io(path))?;
    let marker = path.join(MARKER);
    std::fs::write(&marker, MARKER_TEXT).map_err(io(&marker))?;
    Ok(claimed)
}

/// The process id and the destination's name of a staging sibling `.<name>.partial-<pid>`
/// or `.<name>.old-<pid>`, and whether it is an old one.
fn staging_name(file_name: &str) -> Option<(&str, u32, bool)> {
    let rest = file_name.strip_prefix('.')?;
    for (tag, old) in [(".partial-", false), (".old-", true)] {
        if let Some(at) = rest.rfind(tag) {
            let pid = &rest[at + tag.len()..];
            if !pid.is_empty() && pid.bytes().all(|b| b.is_ascii_digit()) {
                return Some((&rest[..at], pid.parse().ok()?, old));
            }
        }
    }
    None
}

/// Whether process `pid` is known to have ended (Linux's `/proc`; elsewhere nothing is known).
fn process_ended(pid: u32) -> bool {
    pid != std::process::id()
        && Path::new("/proc/self").exists()
        && !Path::new(&format!("/proc/{pid}")).exists()
}

/// Cleans up the staging siblings that ended processes left in `parent` (see the module docs);
/// returns what it did or left, one line each.
pub fn clean_stale(parent: &Path) -> Vec<String> {
    let Ok(entries) = std::fs::read_dir(parent) else { return Vec::new() };
    let mut done = Vec::new();
    for entry in entries.flatten() {
        let file_name = entry.file_name();
        let Some((name, pid, old)) = file_name.to_str().and_then(staging_name) else { continue };
        if !process_ended(pid) {
            continue;
        }
        let path = entry.path();
        if !is_marked(&path) {
            done.push(format!(
                "left {}: named like a staging folder of ended process {pid} but holds no {MARKER} marker",
                path.display()
            ));
            continue;
        }
        let destination = parent.join(name);
        let result = if old && std::fs::symlink_metadata(&destination).is_err() {
            std::fs::rename(&path, &destination).map(|()| format!("restored {}", destination.display()))
        } else {
            std::fs::remove_dir_all(&path).map(|()| format!("removed {}", path.display()))
        };
        done.push(result.unwrap_or_else(|e| format!("could not clean up {}: {e}", path.display())));
    }
    done.sort();
    done
}

/// Removes the marked folder `path` if it exists; refuses (without touching it) one that is
/// not marked.
fn remove_marked(path: &Path) -> Result<(), StudyError> {
    if std::fs::symlink_metadata(path).is_err() {
        return Ok(());
    }
    check_destination(path)?;
    std::fs::remove_dir_all(path).map_err(io(path))
}

/// An output folder being written; [`StagedDir::commit`] puts it in place.
#[derive(Debug)]
pub struct StagedDir {
    destination: PathBuf,
    staging: PathBuf,
    finished: bool,
}

impl StagedDir {
    /// Refuses a destination (or its `.incomplete` sibling) this program did not write, cleans
    /// up stale staging siblings, then creates the temporary sibling of `destination` (and its
    /// parents) with the marker, which proves the destination writable before anything is
    /// computed. A stale sibling of this process id is replaced.
    pub fn create(destination: &Path) -> Result<Self, StudyError> {
        // Kept as given (relative or not): callers compare the returned folder with their own
        // paths.
        let destination = destination.to_owned();
        check_destination(&destination)?;
        check_destination(&sibling(&destination, "", ".incomplete"))?;
        let staging = sibling(&destination, ".", &format!(".partial-{}", std::process::id()));
        if let Some(parent) = destination.parent() {
            std::fs::create_dir_all(parent).map_err(io(parent))?;
            let parent = if parent.as_os_str().is_empty() { Path::new(".") } else { parent };
            for line in clean_stale(parent) {
                eprintln!("note: {line}");
            }
        }
        remove_marked(&staging)?;
        std::fs::create_dir(&staging).map_err(io(&staging))?;
        // Also proves the files creatable, not only the folder (quota, a read-only bind mount).
        let marker = staging.join(MARKER);
        if let Err(e) = std::fs::write(&marker, MARKER_TEXT) {
            let _ = std::fs::remove_dir_all(&staging);
            return Err(io(&marker)(e));
        }
        Ok(Self { destination, staging, finished: false })
    }

    /// Where the files go while the run lasts.
    pub fn path(&self) -> &Path {
        &self.staging
    }

    /// The folder a complete run ends up in.
    pub fn destination(&self) -> &Path {
        &self.destination
    }

    /// The folder an interrupted run ends up in: `<destination>.incomplete`.
    pub fn incomplete_destination(&self) -> PathBuf {
        sibling(&self.destination, "", ".incomplete")
    }

    /// Puts the complete folder in place of any earlier one, and removes an `.incomplete`
    /// sibling a previous interrupted run left.
    pub fn commit(mut self) -> Result<PathBuf, StudyError> {
        // Checked again: the path may have changed while the run lasted.
        check_destination(&self.destination)?;
        let old = sibling(&self.destination, ".", &format!(".old-{}", std::process::id()));
        let had_old = std::fs::symlink_metadata(&self.destination).is_ok();
        if had_old {
            remove_marked(&old)?;
            std::fs::rename(&self.destination, &old).map_err(io(&self.destination))?;
        }
        if let Err(e) = std::fs::rename(&self.staging, &self.destination) {
            if had_old {
                let _ = std::fs::rename(&old, &self.destination);
            }
            return Err(io(&self.destination)(e));
        }
        self.finished = true;
        if had_old {
            std::fs::remove_dir_all(&old).map_err(io(&old))?;
        }
        remove_marked(&self.incomplete_destination())?;
        Ok(self.destination.clone())
    }

    /// Keeps what was written as `<destination>.incomplete` (replacing an earlier incomplete
    /// folder), leaving the destination untouched.
    pub fn keep_incomplete(mut self) -> Result<PathBuf, StudyError> {
        let incomplete = self.incomplete_destination();
        remove_marked(&incomplete)?;
        std::fs::rename(&self.staging, &incomplete).map_err(io(&incomplete))?;
        self.finished = true;
        Ok(incomplete)
    }
}

impl Drop for StagedDir {
    /// A run that failed leaves nothing behind but the earlier folder.
    fn drop(&mut self) {
        if !self.finished {
            let _ = std::fs::remove_dir_all(&self.staging);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("rild-staging-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn listing(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn a_commit_replaces_the_whole_folder_and_a_failure_or_interruption_leaves_it() {
        let root = scratch("commit");
        let out = root.join("kobe-30pct");
        claim_folder(&out).unwrap();
        std::fs::write(out.join("summary.json"), "old").unwrap();
        std::fs::write(out.join("figure.svg"), "old figure").unwrap();

        // A run that fails midway: the earlier folder is as it was, no staging left.
        {
            let staged = StagedDir::create(&out).unwrap();
            std::fs::write(staged.path().join("summary.json"), "half").unwrap();
        }
        assert_eq!(listing(&root), ["kobe-30pct"]);
        assert_eq!(std::fs::read_to_string(out.join("summary.json")).unwrap(), "old");

        // An interrupted run: kept beside, the earlier folder untouched.
        let staged = StagedDir::create(&out).unwrap();
        std::fs::write(staged.path().join("summary.json"), "partial").unwrap();
        let kept = staged.keep_incomplete().unwrap();
        assert_eq!(listing(&root), ["kobe-30pct", "kobe-30pct.incomplete"]);
        assert_eq!(std::fs::read_to_string(kept.join("summary.json")).unwrap(), "partial");
        assert_eq!(std::fs::read_to_string(out.join("summary.json")).unwrap(), "old");

        // A complete run: the new folder alone (the old figure does not survive beside it),
        // and the stale incomplete folder is gone.
        let staged = StagedDir::create(&out).unwrap();
        std::fs::write(staged.path().join("summary.json"), "new").unwrap();
        assert_eq!(staged.commit().unwrap(), out);
        assert_eq!(listing(&root), ["kobe-30pct"]);
        assert_eq!(listing(&out), [MARKER, "summary.json"]);
        assert_eq!(std::fs::read_to_string(out.join("summary.json")).unwrap(), "new");
        std::fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn an_unwritable_destination_fails_before_anything_runs_and_names_the_path() {
        let root = scratch("unwritable");
        // A file where the parent folder should be.
        std::fs::write(root.join("blocker"), "").unwrap();
        let err = StagedDir::create(&root.join("blocker").join("out")).unwrap_err();
        assert!(err.to_string().contains("blocker"), "{err}");
        std::fs::remove_dir_all(&root).unwrap();
    }

    /// The file type and content (or listing) of `path`, not following a link.
    fn snapshot(path: &Path) -> (String, Vec<u8>) {
        let m = std::fs::symlink_metadata(path).unwrap();
        let kind = format!("{:?}", m.file_type());
        let content = if m.file_type().is_symlink() {
            std::fs::read_link(path).unwrap().into_os_string().into_encoded_bytes()
        } else if m.is_dir() {
            listing(path).join("\n").into_bytes()
        } else if m.is_file() {
            std::fs::read(path).unwrap()
        } else {
            Vec::new()
        };
        (kind, content)
    }

    #[test]
    fn anything_but_a_new_path_or_a_marked_folder_is_refused_and_left_untouched() {
        let root = scratch("refuse");
        let file = root.join("notes.txt");
        std::fs::write(&file, "precious\n").unwrap();
        let foreign = root.join("thesis");
        std::fs::create_dir(&foreign).unwrap();
        std::fs::write(foreign.join("chapter1.tex"), "text").unwrap();
        let link = root.join("link");
        std::os::unix::fs::symlink(&foreign, &link).unwrap();
        let fifo = root.join("fifo");
        assert!(std::process::Command::new("mkfifo").arg(&fifo).status().unwrap().success());
        for (path, kind) in [
            (&file, "a regular file"),
            (&foreign, "did not write"),
            (&link, "a symbolic link"),
            (&fifo, "FIFO"),
        ] {
            let before = snapshot(path);
            let err = StagedDir::create(path).unwrap_err().to_string();
            assert!(err.contains(&path.display().to_string()) && err.contains(kind), "{err}");
            let err = claim_folder(path).unwrap_err().to_string();
            assert!(err.contains(kind), "{err}");
            assert_eq!(snapshot(path), before, "{}", path.display());
        }
        // Nothing was staged or moved aside beside them.
        assert_eq!(listing(&root), ["fifo", "link", "notes.txt", "thesis"]);
        assert_eq!(listing(&foreign), ["chapter1.tex"]);
        // A character device (what `--out /dev/null` names) is refused the same way.
        let err = check_destination(Path::new("/dev/null")).unwrap_err().to_string();
        assert!(err.contains("/dev/null") && err.contains("character device"), "{err}");
        // A claim undone before anything was written leaves the path as it found it.
        let fresh = root.join("fresh");
        claim_folder(&fresh).unwrap().undo_if_unused(&fresh);
        assert!(!fresh.exists());
        let user_empty = root.join("user-empty");
        std::fs::create_dir(&user_empty).unwrap();
        claim_folder(&user_empty).unwrap().undo_if_unused(&user_empty);
        assert!(user_empty.is_dir() && listing(&user_empty).is_empty());
        let used = root.join("used");
        let claimed = claim_folder(&used).unwrap();
        std::fs::write(used.join("summary.json"), "{}").unwrap();
        claimed.undo_if_unused(&used);
        assert_eq!(listing(&used), [MARKER, "summary.json"]);
        // An empty folder (a fresh temporary one) is taken over; a folder this program wrote
        // is replaced.
        let empty = root.join("empty");
        std::fs::create_dir(&empty).unwrap();
        claim_folder(&empty).unwrap();
        assert!(is_marked(&empty));
        let out = root.join("out");
        claim_folder(&out).unwrap();
        assert_eq!(std::fs::read_to_string(out.join(MARKER)).unwrap(), MARKER_TEXT);
        assert!(MARKER_TEXT.starts_with("written by rild "));
        StagedDir::create(&out).unwrap().commit().unwrap();
        std::fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn staging_folders_of_ended_processes_are_cleaned_up_and_foreign_ones_left() {
        let root = scratch("stale");
        // A pid above Linux's maximum (2²²) never runs.
        let dead = 4_194_304 + 7;
        let mark = |p: &Path| {
            std::fs::create_dir_all(p).unwrap();
            std::fs::write(p.join(MARKER), MARKER_TEXT).unwrap();
        };
        // Killed mid-run: its partial folder. Killed between the renames: the earlier
        // complete folder aside, its destination missing. Killed after them: an old one beside
        // the new destination.
        mark(&root.join(format!(".a.partial-{dead}")));
        mark(&root.join(format!(".b.old-{dead}")));
        std::fs::write(root.join(format!(".b.old-{dead}")).join("summary.json"), "earlier").unwrap();
        mark(&root.join("c"));
        mark(&root.join(format!(".c.old-{dead}")));
        // Named like one but not ours: left, and reported.
        std::fs::create_dir(root.join(format!(".d.partial-{dead}"))).unwrap();
        let staged = StagedDir::create(&root.join("e")).unwrap();
        assert_eq!(
            listing(&root),
            [
                format!(".d.partial-{dead}"),
                format!(".e.partial-{}", std::process::id()),
                "b".into(),
                "c".into()
            ]
        );
        assert_eq!(std::fs::read_to_string(root.join("b").join("summary.json")).unwrap(), "earlier");
        drop(staged);
        let lines = clean_stale(&root);
        assert!(lines.len() == 1 && lines[0].contains("no .rild-output marker"), "{lines:?}");
        assert_eq!(staging_name(".kobe-30pct.old-12"), Some(("kobe-30pct", 12, true)));
        assert_eq!(staging_name(".x.partial-"), None);
        assert_eq!(staging_name("x.partial-12"), None);
        std::fs::remove_dir_all(&root).unwrap();
    }
}
