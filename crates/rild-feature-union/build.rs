//! Empty: Cargo resolves build-dependencies only for a package with a build script, and this
//! crate's build-dependencies carry the features the proc macros' `syn` must share.
fn main() {}
