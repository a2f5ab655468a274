//! `rild._rild`: the compiled half of the `rild` Python package. Numpy arrays in and out;
//! every Rust error becomes a `rild.RildError` (a `ValueError`) carrying the Rust message.
//! The Python half (`python/rild/`) adds keyword defaults, pandas frames and the Dask sweep.

use pyo3::prelude::*;

/// mimalloc, as the command line (`xtask/src/main.rs`): with glibc's allocator a 40-record
/// base-isolated run from Python peaked at 184 MB, with mimalloc preloaded for the process at
/// 95 MB (Python, numpy and pandas alone: 72 MB). Here it serves the extension's allocations;
/// Python's own objects keep CPython's allocator.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

mod controllers;
mod filters;
mod structures;
mod studies;

pyo3::create_exception!(
    _rild,
    RildError,
    pyo3::exceptions::PyValueError,
    "An error reported by rild (bad parameter, unknown record, scenario field…); the message is the Rust one."
);

/// Any displayable error as a `RildError` with its message (and its sources').
pub(crate) fn err(e: impl std::fmt::Display) -> PyErr {
    RildError::new_err(e.to_string())
}

/// An error type with a source chain, all of it in the message.
pub(crate) fn err_chain(e: &(dyn std::error::Error + 'static)) -> PyErr {
    let mut text = e.to_string();
    let mut source = e.source();
    while let Some(s) = source {
        let more = s.to_string();
        if !text.contains(&more) {
            text.push_str(": ");
            text.push_str(&more);
        }
        source = s.source();
    }
    RildError::new_err(text)
}

#[pymodule]
fn _rild(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("RildError", m.py().get_type::<RildError>())?;
    filters::register(m)?;
    controllers::register(m)?;
    structures::register(m)?;
    studies::register(m)?;
    Ok(())
}
