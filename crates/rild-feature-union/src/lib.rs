//! Build-time only, no code: see this crate's `Cargo.toml`. Its dependencies give each
//! third-party crate one feature set across the workspace's builds and the Python extension's,
//! so that Cargo compiles each of them once.
#![no_std]
