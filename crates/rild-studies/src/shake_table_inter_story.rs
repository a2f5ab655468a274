//! `rths shake-table-inter-story` (docs/studies.md §4): the 10-DOF inter-story isolated
//! prototype with floors 1–9 numerical and floor 10 (the isolated superstructure, the SDOF
//! specimen with the small MR damper) physical on the simulated shake table. Each step the
//! substructure is integrated under the record and the specimen's measured base shear, and the
//! table is asked for floor 9's absolute acceleration. η = 0.6; CFB at the substructure's and at
//! the superstructure's frequency, the adaptive laws, passive-on/off, and a viscous damper whose
//! coefficient gives CFB's peak story-10 drift (found by bisection on the same loop). Everything
//! is in `fixtures/scenarios/shake-table-inter-story.ron`.

use crate::StudyError;
use crate::experiment::Prepared;
use crate::runner::Study;
use crate::shake_table::ShakeTableRthsConfig;

/// The study.
#[derive(Clone, Copy, Debug)]
pub struct ShakeTableInterStory;

impl Study for ShakeTableInterStory {
    const NAME: &'static str = "shake-table-inter-story";

    type Config = ShakeTableRthsConfig;

    fn describe(config: &ShakeTableRthsConfig, p: &Prepared) -> Result<Vec<String>, StudyError> {
        crate::inter_story::describe_parts(config, &config.structure, p)
    }
}
