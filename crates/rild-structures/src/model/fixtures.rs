//! Where the shipped fixtures live and how a name is resolved to a file.

use std::path::{Path, PathBuf};

use crate::StructureError;

/// Directory holding the shipped fixtures (`fixtures/` at the workspace root), overridable
/// with the environment variable `RILD_FIXTURES`.
pub fn fixtures_dir() -> PathBuf {
    std::env::var_os("RILD_FIXTURES")
        .map_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures"), PathBuf::from)
}

/// Names of the structure fixtures shipped in [`fixtures_dir`]`/structures`, sorted.
pub fn structure_names() -> Vec<String> {
    list_names(&fixtures_dir().join("structures"), "ron")
}

pub(crate) fn list_names(dir: &Path, ext: &str) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(Result::ok)
                .map(|e| e.path())
                .filter(|p| p.extension().is_some_and(|e| e.eq_ignore_ascii_case(ext)))
                .filter_map(|p| p.file_stem().map(|s| s.to_string_lossy().into_owned()))
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    names
}

pub(super) fn resolve_fixture(name_or_path: &str) -> Result<PathBuf, StructureError> {
    resolve_fixture_in("structures", name_or_path)
}

/// A path as given (it has a separator or a `.ron` extension), or the fixture `NAME.ron` in
/// [`fixtures_dir`]`/folder`; an unknown name lists the ones there.
pub(crate) fn resolve_fixture_in(folder: &str, name_or_path: &str) -> Result<PathBuf, StructureError> {
    if name_or_path.contains(std::path::MAIN_SEPARATOR)
        || name_or_path.contains('/')
        || Path::new(name_or_path).extension().is_some_and(|e| e.eq_ignore_ascii_case("ron"))
    {
        return Ok(PathBuf::from(name_or_path));
    }
    let dir = fixtures_dir().join(folder);
    let path = dir.join(format!("{name_or_path}.ron"));
    if path.is_file() {
        Ok(path)
    } else {
        Err(StructureError::UnknownName {
            name: name_or_path.to_string(),
            available: list_names(&dir, "ron").join(", "),
        })
    }
}
