//! rild-structures for Python: the noncausal frequency-domain solver, modal analysis, the
//! record readers and the structure fixtures.

use numpy::{IntoPyArray, PyArray2, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rild_structures::{Element, FrequencyDomainModel, GroundMotion, Padding, Structure};

use crate::{err, err_chain};

fn load_structure(name_or_path: &str) -> PyResult<Structure> {
    Structure::load(name_or_path).map_err(|e| err_chain(&e))
}

/// Rows of equal length as a 2-D array (`rows × samples`).
fn matrix<'py>(py: Python<'py>, rows: &[Vec<f64>]) -> PyResult<Bound<'py, PyArray2<f64>>> {
    if rows.is_empty() {
        return Ok(PyArray2::zeros(py, [0, 0], false));
    }
    PyArray2::from_vec2(py, rows).map_err(err)
}

/// The noncausal response of `structure` (fixture name or path) to ground acceleration `ag`
/// (m/s²) at step `dt` (s) with `devices` (`rild:story=0:eta=0.6`, `viscous:story=I:c=…`,
/// `cfb:…`, `biot:…`, `makris:…`): per-DOF displacement, velocity and absolute acceleration,
/// per-link drift and per-device force, each `(rows, len(ag))`.
#[pyfunction]
#[pyo3(signature = (structure, ag, dt, devices=Vec::new(), padding_factor=2.0, decay_time_s=None))]
fn noncausal<'py>(
    py: Python<'py>,
    structure: &str,
    ag: PyReadonlyArray1<'py, f64>,
    dt: f64,
    devices: Vec<String>,
    padding_factor: f64,
    decay_time_s: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let s = load_structure(structure)?;
    let elements = devices
        .iter()
        .map(|d| Element::parse(&s, d))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| err_chain(&e))?;
    let ground: Vec<f64> = ag.as_array().to_vec();
    let padding = Padding { factor: padding_factor, decay_time_s };
    let out = py
        .detach(|| {
            let model = FrequencyDomainModel::new(&s, &elements)?;
            model.response_all(&ground, dt, &padding)
        })
        .map_err(|e| err_chain(&e))?;
    let d = PyDict::new(py);
    d.set_item("displacement", matrix(py, &out.displacement_m)?)?;
    d.set_item("velocity", matrix(py, &out.velocity_m_per_s)?)?;
    d.set_item("absolute_acceleration", matrix(py, &out.absolute_acceleration_m_per_s2)?)?;
    d.set_item("drift", matrix(py, &out.drift_m)?)?;
    d.set_item("device_force", matrix(py, &out.element_force_n)?)?;
    d.set_item("time", (0..ground.len()).map(|i| i as f64 * dt).collect::<Vec<_>>().into_pyarray(py))?;
    d.set_item("dof_labels", s.dof_labels().to_vec())?;
    d.set_item("link_labels", s.links().iter().map(|l| l.label.clone()).collect::<Vec<_>>())?;
    Ok(d)
}

/// Modal analysis of `structure`: undamped frequencies (Hz), modal damping ratios, mass-
/// normalised mode shapes `(modes, dofs)`, and the damped modes' frequencies and ratios.
#[pyfunction]
fn modal<'py>(py: Python<'py>, structure: &str) -> PyResult<Bound<'py, PyDict>> {
    let s = load_structure(structure)?;
    let m = s.modal().map_err(|e| err_chain(&e))?;
    let d = PyDict::new(py);
    d.set_item("frequencies_hz", m.frequencies_hz.clone().into_pyarray(py))?;
    d.set_item("damping_ratios", m.damping_ratios.clone().into_pyarray(py))?;
    d.set_item("mode_shapes", matrix(py, &m.mode_shapes)?)?;
    d.set_item(
        "damped_frequencies_hz",
        m.damped.iter().map(|x| x.natural_frequency_hz).collect::<Vec<_>>().into_pyarray(py),
    )?;
    d.set_item(
        "damped_ratios",
        m.damped.iter().map(|x| x.damping_ratio).collect::<Vec<_>>().into_pyarray(py),
    )?;
    d.set_item("dof_labels", s.dof_labels().to_vec())?;
    Ok(d)
}

/// Facts of `structure`: name, DOF labels, links with their stiffness and damping.
#[pyfunction]
fn structure_info<'py>(py: Python<'py>, structure: &str) -> PyResult<Bound<'py, PyDict>> {
    let s = load_structure(structure)?;
    let d = PyDict::new(py);
    d.set_item("name", s.name())?;
    d.set_item("dof_labels", s.dof_labels().to_vec())?;
    let links: Vec<(String, f64, f64)> =
        s.links().iter().map(|l| (l.label.clone(), l.stiffness_n_per_m, l.damping_n_s_per_m)).collect();
    d.set_item("links", links)?;
    Ok(d)
}

fn record_dict(py: Python<'_>, g: GroundMotion) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("name", g.name.clone())?;
    d.set_item("dt", g.dt_s)?;
    d.set_item("pga", g.pga_m_per_s2())?;
    d.set_item("acceleration", g.acceleration_m_per_s2.into_pyarray(py))?;
    Ok(d)
}

/// Reads a ground motion by fixture name or path (shared text, PEER `.AT2`, K-NET), scaled
/// by `scale` and, given `dt`, resampled to it: `{name, dt, pga, acceleration}` in m/s².
#[pyfunction]
#[pyo3(signature = (name_or_path, scale=1.0, dt=None))]
fn load_record<'py>(
    py: Python<'py>,
    name_or_path: &str,
    scale: f64,
    dt: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    if !scale.is_finite() {
        return Err(err(format!("scale must be finite, got {scale}")));
    }
    let mut g = GroundMotion::load(name_or_path)
        .and_then(|g| g.scaled_within_bound(scale, "scale"))
        .map_err(|e| err_chain(&e))?;
    if let Some(dt) = dt {
        g = g.resampled(dt).map_err(|e| err_chain(&e))?;
    }
    record_dict(py, g)
}

/// Parses record text in a given `format` (`"shared"`, `"at2"`, `"knet"`); `file` names it in errors.
#[pyfunction]
#[pyo3(signature = (text, format, file="<text>"))]
fn parse_record<'py>(py: Python<'py>, text: &str, format: &str, file: &str) -> PyResult<Bound<'py, PyDict>> {
    let path = std::path::Path::new(file);
    let g = match format {
        "shared" => GroundMotion::parse_shared(text, path),
        "at2" => GroundMotion::parse_at2(text, path),
        "knet" => GroundMotion::parse_knet(text, path),
        other => return Err(err(format!("format must be \"shared\", \"at2\" or \"knet\", got {other:?}"))),
    }
    .map_err(|e| err_chain(&e))?;
    record_dict(py, g)
}

/// The shipped ground-motion fixtures' names.
#[pyfunction]
fn record_names() -> Vec<String> {
    rild_structures::record_names()
}

/// The shipped structure fixtures' names.
#[pyfunction]
fn structure_names() -> Vec<String> {
    rild_structures::structure_names()
}

/// The fixtures folder the package reads (`RILD_FIXTURES` overrides it).
#[pyfunction]
fn fixtures_dir() -> String {
    rild_structures::fixtures_dir().display().to_string()
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(noncausal, m)?)?;
    m.add_function(wrap_pyfunction!(modal, m)?)?;
    m.add_function(wrap_pyfunction!(structure_info, m)?)?;
    m.add_function(wrap_pyfunction!(load_record, m)?)?;
    m.add_function(wrap_pyfunction!(parse_record, m)?)?;
    m.add_function(wrap_pyfunction!(record_names, m)?)?;
    m.add_function(wrap_pyfunction!(structure_names, m)?)?;
    m.add_function(wrap_pyfunction!(fixtures_dir, m)?)?;
    Ok(())
}
