//! Structure fixtures: the RON schema, its validation, and the assembled model.
//!
//! A fixture file holds one [`StructureFile`]. Loading parses it, validates every number
//! (errors name the file, the field path and the value), converts table units to SI and
//! assembles `M`, `C`, `K`, the influence vector and the list of [`Link`]s (stories, or the
//! suspension and tire of the quarter car) across which devices can be placed.

mod assemble;
mod fixtures;
mod schema;
mod structure;
#[cfg(test)]
mod tests;
mod validate;

pub use fixtures::{fixtures_dir, structure_names};
pub(crate) use fixtures::{list_names, resolve_fixture_in};
pub use schema::{
    LinkConfig, MatricesConfig, ModelConfig, QuarterCarConfig, SdofConfig, SdofDamping, SdofStiffness,
    ShearBuildingConfig, StoryRow, StoryUnits, StructureFile,
};
pub(crate) use structure::add_link;
pub use structure::{Link, Structure};
pub(crate) use validate::Validator;
