//! The rild-control controllers stepping over arrays: CFB, adaptive CFB (V-D, A-D, tracking
//! resonator) and MCFB. Each is built from its rild-control configuration, given as JSON by
//! the Python wrapper (so a missing or unknown field is refused by name), and keeps its state
//! across `step` calls like the real-time object it wraps.

use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use rild_control::{AdaptiveCfbConfig, CfbConfig, Controller as _, McfbConfig, Measurement};
use rild_dsp::Process as _;

use crate::err;

/// Window capacity of the adaptive controller, the runtime's (rild_rths::components).
const WINDOW_CAPACITY: usize = 2048;

fn parse<T: serde::de::DeserializeOwned>(what: &str, json: &str) -> PyResult<T> {
    serde_json::from_str(json).map_err(|e| err(format!("{what} configuration: {e}")))
}

/// The measurement arrays of one `step` call, checked to one length.
struct Inputs<'a> {
    columns: Vec<(&'static str, Option<numpy::ndarray::ArrayView1<'a, f64>>)>,
    len: usize,
}

impl<'a> Inputs<'a> {
    fn new(columns: Vec<(&'static str, Option<numpy::ndarray::ArrayView1<'a, f64>>)>) -> PyResult<Self> {
        let mut len = None;
        for (name, c) in &columns {
            if let Some(c) = c {
                match len {
                    None => len = Some(c.len()),
                    Some(l) if l != c.len() => {
                        return Err(err(format!("`{name}` has {} samples, the others {l}", c.len())));
                    }
                    Some(_) => {}
                }
            }
        }
        Ok(Self { columns, len: len.unwrap_or(0) })
    }

    /// Sample `i` of input `k` (0 when not given).
    fn at(&self, k: usize, i: usize) -> f64 {
        self.columns[k].1.as_ref().map_or(0.0, |c| c[i])
    }

    /// Refuses a missing input the controller reads.
    fn require(&self, k: usize, needed: bool) -> PyResult<()> {
        if needed && self.columns[k].1.is_none() {
            return Err(err(format!("this controller reads `{}`; pass it", self.columns[k].0)));
        }
        Ok(())
    }
}

type Opt<'py> = Option<PyReadonlyArray1<'py, f64>>;

/// The desired forces (N) and the frequency estimates (rad/s) of an adaptive `step`.
type ForcesAndEstimates = (Py<PyArray1<f64>>, Py<PyArray1<f64>>);

/// Device-measurement inputs `(displacement, velocity, acceleration, force)`.
fn device_inputs<'a>(
    d: &'a PyReadonlyArray1<'_, f64>,
    v: &'a Opt<'_>,
    a: &'a Opt<'_>,
    f: &'a Opt<'_>,
) -> PyResult<Inputs<'a>> {
    Inputs::new(vec![
        ("displacement", Some(d.as_array())),
        ("velocity", v.as_ref().map(PyReadonlyArray1::as_array)),
        ("acceleration", a.as_ref().map(PyReadonlyArray1::as_array)),
        ("force", f.as_ref().map(PyReadonlyArray1::as_array)),
    ])
}

fn check_needs(inputs: &Inputs<'_>, needs: rild_control::Needs) -> PyResult<()> {
    use rild_control::Needs;
    inputs.require(1, needs.contains(Needs::VELOCITY))?;
    inputs.require(2, needs.contains(Needs::ACCELERATION))?;
    inputs.require(3, needs.contains(Needs::FORCE))
}

fn device_measurement(inputs: &Inputs<'_>, i: usize) -> Measurement<f64> {
    Measurement::device(inputs.at(0, i), inputs.at(1, i), inputs.at(2, i), inputs.at(3, i))
}

/// Fixed-frequency CFB (rild_control::Cfb): `F = ηk·x̃`.
#[pyclass(module = "rild._rild")]
struct Cfb {
    inner: rild_control::Cfb<f64>,
}

#[pymethods]
impl Cfb {
    #[new]
    fn new(config_json: &str, dt: f64) -> PyResult<Self> {
        let config: CfbConfig = parse("CFB", config_json)?;
        Ok(Self { inner: config.build(dt).map_err(err)? })
    }

    /// Desired forces (N) for the measured displacements (and velocities when clipping).
    #[pyo3(signature = (displacement, velocity=None, acceleration=None, force=None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        displacement: PyReadonlyArray1<'py, f64>,
        velocity: Opt<'py>,
        acceleration: Opt<'py>,
        force: Opt<'py>,
    ) -> PyResult<Py<PyArray1<f64>>> {
        let inputs = device_inputs(&displacement, &velocity, &acceleration, &force)?;
        check_needs(&inputs, self.inner.needs())?;
        let out: Vec<f64> =
            (0..inputs.len).map(|i| self.inner.process(device_measurement(&inputs, i))).collect();
        Ok(out.into_pyarray(py).unbind())
    }

    /// Returns the controller to rest.
    fn reset(&mut self) {
        self.inner.reset();
    }

    /// The gain ηk (N/m).
    #[getter]
    fn gain_n_per_m(&self) -> f64 {
        self.inner.gain_n_per_m()
    }
}

/// Adaptive CFB (rild_control::AdaptiveCfb): the all-pass retuned to an on-line frequency estimate.
#[pyclass(module = "rild._rild")]
struct AdaptiveCfb {
    inner: Box<rild_control::AdaptiveCfb<f64, WINDOW_CAPACITY>>,
}

#[pymethods]
impl AdaptiveCfb {
    #[new]
    fn new(config_json: &str, dt: f64) -> PyResult<Self> {
        let config: AdaptiveCfbConfig = parse("adaptive CFB", config_json)?;
        Ok(Self { inner: Box::new(config.build(dt).map_err(err)?) })
    }

    /// Desired forces (N) and the frequency estimate (rad/s) after each sample.
    #[pyo3(signature = (displacement, velocity=None, acceleration=None, force=None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        displacement: PyReadonlyArray1<'py, f64>,
        velocity: Opt<'py>,
        acceleration: Opt<'py>,
        force: Opt<'py>,
    ) -> PyResult<ForcesAndEstimates> {
        let inputs = device_inputs(&displacement, &velocity, &acceleration, &force)?;
        check_needs(&inputs, self.inner.needs())?;
        let mut forces = Vec::with_capacity(inputs.len);
        let mut estimates = Vec::with_capacity(inputs.len);
        for i in 0..inputs.len {
            forces.push(self.inner.process(device_measurement(&inputs, i)));
            estimates.push(self.inner.estimate_rad_s());
        }
        Ok((forces.into_pyarray(py).unbind(), estimates.into_pyarray(py).unbind()))
    }

    /// Returns the controller to rest (empty window, nominal frequency).
    fn reset(&mut self) {
        self.inner.reset();
    }

    /// Samples in the estimator window.
    #[getter]
    fn window_samples(&self) -> usize {
        self.inner.window_samples()
    }

    /// Loop samples per estimator sample.
    #[getter]
    fn downsample_factor(&self) -> usize {
        self.inner.downsample_factor()
    }
}

/// Modal CFB of the quarter car (rild_control::Mcfb).
#[pyclass(module = "rild._rild")]
struct Mcfb {
    inner: rild_control::Mcfb<f64>,
}

#[pymethods]
impl Mcfb {
    #[new]
    fn new(config_json: &str, dt: f64) -> PyResult<Self> {
        let config: McfbConfig = parse("MCFB", config_json)?;
        Ok(Self { inner: config.build(dt).map_err(err)? })
    }

    /// Desired suspension forces (N) from the sprung and unsprung displacements relative to
    /// the road (and the suspension velocity when clipping).
    #[pyo3(signature = (sprung_displacement, unsprung_displacement, velocity=None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        sprung_displacement: PyReadonlyArray1<'py, f64>,
        unsprung_displacement: PyReadonlyArray1<'py, f64>,
        velocity: Opt<'py>,
    ) -> PyResult<Py<PyArray1<f64>>> {
        let inputs = Inputs::new(vec![
            ("sprung_displacement", Some(sprung_displacement.as_array())),
            ("unsprung_displacement", Some(unsprung_displacement.as_array())),
            ("velocity", velocity.as_ref().map(PyReadonlyArray1::as_array)),
        ])?;
        inputs.require(2, self.inner.needs().contains(rild_control::Needs::VELOCITY))?;
        let out: Vec<f64> = (0..inputs.len)
            .map(|i| {
                self.inner.process(Measurement {
                    sprung_displacement_m: inputs.at(0, i),
                    unsprung_displacement_m: inputs.at(1, i),
                    velocity_m_per_s: inputs.at(2, i),
                    ..Measurement::default()
                })
            })
            .collect();
        Ok(out.into_pyarray(py).unbind())
    }

    /// Returns the controller to rest.
    fn reset(&mut self) {
        self.inner.reset();
    }

    /// The two undamped modal frequencies (rad/s).
    #[getter]
    fn frequencies_rad_s(&self) -> [f64; 2] {
        self.inner.modes().frequencies_rad_s
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Cfb>()?;
    m.add_class::<AdaptiveCfb>()?;
    m.add_class::<Mcfb>()?;
    Ok(())
}
