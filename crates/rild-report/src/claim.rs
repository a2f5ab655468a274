//! The row type of the report: a statement, where the source makes it, and how our number is
//! read under one band of the table ([`Grade`], [`Claim::verdict`]).

use std::borrow::Cow;

use super::Verdict;
use super::bands::{Band, Test, grade};

/// Which part of a study's section a row belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Part {
    /// A statement of the source about a result.
    Source,
    /// A design or calibration the source fixes; the row checks that ours follows it.
    Setting,
    /// A statement of an external reference (the RTHS benchmark's paper), not of the source.
    External,
    /// Our own finding: computed and shown, with no verdict against the source.
    Own,
}

/// How a row's number is judged.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Grade {
    /// Read by `Test` under `Band` of the table.
    Band(Band, Test),
    /// The statement needs what this program does not have; our nearest number is shown.
    Unsupported,
    /// Shown without a verdict (our own findings).
    Shown,
}

/// One row of the report.
#[derive(Clone, Debug, PartialEq)]
pub struct Claim {
    /// Id of our number (see `Measured::numbers`).
    pub id: String,
    /// The statement, in our words.
    pub statement: String,
    /// Where the source says it: chapter or section, figure, table or equation, page, lines.
    pub citation: &'static str,
    /// How our number is judged.
    pub grade: Grade,
    /// What the row means, and for a row not reproduced, why.
    pub note: Cow<'static, str>,
    /// Where the row goes.
    pub part: Part,
}

impl Claim {
    /// The study (first segment of the id).
    pub fn study(&self) -> &str {
        self.id.split('/').next().unwrap_or(&self.id)
    }

    /// The verdict for our number `ours` (NaN when the study did not compute it).
    pub fn verdict(&self, ours: f64) -> Verdict {
        match self.grade {
            Grade::Unsupported => Verdict::Unsupported,
            Grade::Shown => Verdict::Reported,
            Grade::Band(band, test) => grade(band, test, ours),
        }
    }

    /// The band and test, when the row is graded.
    pub fn band(&self) -> Option<(Band, Test)> {
        match self.grade {
            Grade::Band(b, t) => Some((b, t)),
            Grade::Unsupported | Grade::Shown => None,
        }
    }
}

/// A statement of the source, graded by `band` reading `test`.
pub(super) fn src(
    id: impl Into<String>,
    statement: impl Into<String>,
    citation: &'static str,
    (band, test): (Band, Test),
    note: impl Into<Cow<'static, str>>,
) -> Claim {
    Claim {
        id: id.into(),
        statement: statement.into(),
        citation,
        grade: Grade::Band(band, test),
        note: note.into(),
        part: Part::Source,
    }
}

/// A design or calibration the source fixes.
pub(super) fn setting(
    id: impl Into<String>,
    statement: impl Into<String>,
    citation: &'static str,
    bt: (Band, Test),
    note: impl Into<Cow<'static, str>>,
) -> Claim {
    Claim { part: Part::Setting, ..src(id, statement, citation, bt, note) }
}

/// A statement of the external reference of the RTHS benchmark.
pub(super) fn external(
    id: impl Into<String>,
    statement: impl Into<String>,
    citation: &'static str,
    grade: Grade,
    note: impl Into<Cow<'static, str>>,
) -> Claim {
    Claim {
        id: id.into(),
        statement: statement.into(),
        citation,
        grade,
        note: note.into(),
        part: Part::External,
    }
}

/// A statement the source makes that needs what this program does not have.
pub(super) fn unsupported(
    id: impl Into<String>,
    statement: impl Into<String>,
    citation: &'static str,
    note: impl Into<Cow<'static, str>>,
) -> Claim {
    Claim {
        id: id.into(),
        statement: statement.into(),
        citation,
        grade: Grade::Unsupported,
        note: note.into(),
        part: Part::Source,
    }
}

/// Our own finding: what we computed, with why the source does not state it.
pub(super) fn own(
    id: impl Into<String>,
    what: impl Into<String>,
    note: impl Into<Cow<'static, str>>,
) -> Claim {
    Claim {
        id: id.into(),
        statement: what.into(),
        citation: "",
        grade: Grade::Shown,
        note: note.into(),
        part: Part::Own,
    }
}

/// A note cut into plain text and cited ids.
enum Piece<'a> {
    Text(&'a str),
    Reference(&'a str),
}

/// `note` as pieces: a cited id is a brace pair whose content has a `/` and only the
/// characters of an id (`a-z`, `0-9`, `-`, `_`, `.`, `/`); other braces are text.
fn pieces(note: &str) -> Vec<Piece<'_>> {
    let mut out = Vec::new();
    let mut rest = note;
    let mut scanned = 0;
    while let Some(open) = rest[scanned..].find('{').map(|o| o + scanned) {
        let after = &rest[open + 1..];
        let Some(close) = after.find('}') else { break };
        let inner = &after[..close];
        if is_reference(inner) {
            if open > 0 {
                out.push(Piece::Text(&rest[..open]));
            }
            out.push(Piece::Reference(inner));
            rest = &after[close + 1..];
            scanned = 0;
        } else {
            scanned = open + 1;
        }
    }
    if !rest.is_empty() {
        out.push(Piece::Text(rest));
    }
    out
}

/// The ids a note cites as `{study/…}`.
pub(crate) fn references(note: &str) -> Vec<&str> {
    pieces(note)
        .into_iter()
        .filter_map(|p| match p {
            Piece::Reference(id) => Some(id),
            Piece::Text(_) => None,
        })
        .collect()
}

fn is_reference(inner: &str) -> bool {
    inner.contains('/')
        && inner.bytes().all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b"-_./".contains(&b))
}

/// `note` with each cited id replaced by `number(id)`; `None` as soon as one id has none.
pub(crate) fn fill(note: &str, number: impl Fn(&str) -> Option<String>) -> Option<String> {
    let mut out = String::with_capacity(note.len());
    for piece in pieces(note) {
        match piece {
            Piece::Text(text) => out.push_str(text),
            Piece::Reference(id) => out.push_str(&number(id)?),
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::{fill, references};

    #[test]
    fn a_note_cites_numbers_by_id_and_keeps_other_braces() {
        let note = "ideal {a/x} over {b/y-z_1.2}; {not an id} and {plain} stay, {";
        assert_eq!(references(note), ["a/x", "b/y-z_1.2"]);
        let filled = fill(note, |id| Some(format!("<{id}>"))).unwrap();
        assert_eq!(filled, "ideal <a/x> over <b/y-z_1.2>; {not an id} and {plain} stay, {");
        assert_eq!(fill("no braces", |_| None).as_deref(), Some("no braces"));
    }

    #[test]
    fn a_cited_id_without_a_number_is_an_error() {
        assert_eq!(fill("x {a/missing} y", |_| None), None);
        assert_eq!(fill("x {a/b} {a/missing}", |id| (id == "a/b").then(|| "1".to_owned())), None);
    }
}
