//! What the source states, row by row, in this project's words, with where it says it (chapter
//! or section, figure, table or equation, page where the list of figures gives it, and the
//! lines of the plain-text source as `l.`), and the band of [`crate::bands`] each number is
//! read by. Rows the source does not state are our own findings ([`Part::Own`]): computed and
//! shown, with no verdict. Nothing here is a result.
//!
//! "The source" is the 2018 dissertation this toolkit reproduces; the RTHS benchmark's rows
//! grade Silva et al. (2020) instead ([`Part::External`]).

mod adaptive;
mod buildings;
mod car;
mod decomposition;
mod engineering;
pub(crate) mod external;
mod sdof;

pub use super::claim::{Claim, Grade, Part};
pub(crate) use car::SPEEDS;
pub(crate) use engineering::ENGINEERING_CONTROLLERS;
pub(crate) use external::SILVA;

/// Every row, study by study.
pub fn claims() -> Vec<Claim> {
    let mut c = Vec::new();
    buildings::modal(&mut c);
    adaptive::base_isolated(&mut c);
    engineering::base_isolated(&mut c);
    adaptive::inter_story(&mut c);
    buildings::specimen(&mut c);
    buildings::shake_table_inter_story(&mut c);
    buildings::calibration(&mut c);
    car::suspension(&mut c);
    sdof::passive(&mut c);
    sdof::damping_types(&mut c);
    sdof::causal_models(&mut c);
    adaptive::estimators(&mut c);
    external::benchmark(&mut c);
    external::beyond(&mut c);
    c
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bands::accepts;

    #[test]
    fn ids_are_unique() {
        let all = claims();
        let mut ids: Vec<&str> = all.iter().map(|c| c.id.as_str()).collect();
        ids.sort_unstable();
        let before = ids.len();
        ids.dedup();
        assert_eq!(before, ids.len());
    }

    #[test]
    fn every_graded_row_pairs_a_band_with_a_test_it_reads() {
        for c in claims() {
            if let Some((band, test)) = c.band() {
                assert!(accepts(band, test), "{}: {band:?} cannot read {test:?}", c.id);
            }
        }
    }

    #[test]
    fn rows_of_the_source_cite_it_and_own_findings_have_no_verdict() {
        for c in claims() {
            match c.part {
                Part::Own => assert_eq!(c.grade, Grade::Shown, "{}", c.id),
                Part::Source | Part::Setting => {
                    assert!(c.citation.starts_with('§') || c.citation.starts_with("ch."), "{}", c.id);
                    assert!(c.citation.contains("l."), "{}: no line of the source", c.id);
                }
                Part::External => assert!(c.citation.contains("Silva"), "{}", c.id),
            }
        }
    }
}
