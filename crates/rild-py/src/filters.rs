//! The all-pass and biquad filters of rild-dsp: one-shot functions over an array (fresh
//! state, like `scipy.signal.lfilter`/`sosfilt`) and stateful objects whose `process` carries
//! the state across calls.

use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use rild_dsp::{AllPassCoefficients, BiquadCoefficients, Process};

use crate::err;

fn omega(frequency_hz: f64) -> f64 {
    2.0 * std::f64::consts::PI * frequency_hz
}

/// Runs `filter` over `x` into a new array (any strides in, contiguous out).
fn over<P: Process<f64>>(py: Python<'_>, filter: &mut P, x: &PyReadonlyArray1<'_, f64>) -> Py<PyArray1<f64>> {
    let y: Vec<f64> = x.as_array().iter().map(|&v| filter.process(v)).collect();
    y.into_pyarray(py).unbind()
}

/// `(b, a)` of the pre-warped first-order all-pass with phase +π/2 at `frequency_hz`:
/// `H(z) = (α − z⁻¹)/(1 − α z⁻¹)`, so `b = [α, −1]`, `a = [1, −α]` (scipy's convention).
#[pyfunction]
fn allpass_coefficients(frequency_hz: f64, dt: f64) -> PyResult<(Vec<f64>, Vec<f64>)> {
    let alpha = AllPassCoefficients::new(omega(frequency_hz), dt).map_err(err)?.alpha();
    Ok((vec![alpha, -1.0], vec![1.0, -alpha]))
}

/// The all-pass with phase +π/2 at `frequency_hz` run over `x` from rest.
#[pyfunction]
fn allpass(
    py: Python<'_>,
    x: PyReadonlyArray1<'_, f64>,
    frequency_hz: f64,
    dt: f64,
) -> PyResult<Py<PyArray1<f64>>> {
    let mut filter = rild_dsp::AllPass::new(omega(frequency_hz), dt).map_err(err)?;
    Ok(over(py, &mut filter, &x))
}

/// Stateful pre-warped first-order all-pass (rild_dsp::AllPass).
#[pyclass(module = "rild._rild")]
struct AllPass {
    inner: rild_dsp::AllPass<f64>,
}

#[pymethods]
impl AllPass {
    #[new]
    fn new(frequency_hz: f64, dt: f64) -> PyResult<Self> {
        Ok(Self { inner: rild_dsp::AllPass::new(omega(frequency_hz), dt).map_err(err)? })
    }

    /// Filters `x`, continuing from the state the previous call left.
    fn process(&mut self, py: Python<'_>, x: PyReadonlyArray1<'_, f64>) -> Py<PyArray1<f64>> {
        over(py, &mut self.inner, &x)
    }

    /// Returns the filter to rest.
    fn reset(&mut self) {
        self.inner.reset();
    }

    /// Moves the tuning to `frequency_hz` keeping the state (bumpless).
    fn retune(&mut self, frequency_hz: f64) -> PyResult<()> {
        let c = AllPassCoefficients::new(omega(frequency_hz), self.inner.dt_s()).map_err(err)?;
        self.inner.set_coefficients(c);
        Ok(())
    }

    /// The coefficient α.
    #[getter]
    fn alpha(&self) -> f64 {
        self.inner.coefficients().alpha()
    }

    /// The frequency (Hz) where the phase is +π/2.
    #[getter]
    fn frequency_hz(&self) -> f64 {
        self.inner.tuned_frequency_rad_s() / (2.0 * std::f64::consts::PI)
    }

    /// Sample period (s).
    #[getter]
    fn dt(&self) -> f64 {
        self.inner.dt_s()
    }
}

fn section(b: &[f64], a: &[f64]) -> PyResult<BiquadCoefficients<f64>> {
    let pad = |v: &[f64], name: &str| -> PyResult<[f64; 3]> {
        if v.is_empty() || v.len() > 3 {
            return Err(err(format!("{name} must have 1 to 3 coefficients, got {}", v.len())));
        }
        let mut out = [0.0; 3];
        out[..v.len()].copy_from_slice(v);
        Ok(out)
    };
    BiquadCoefficients::new(pad(b, "b")?, pad(a, "a")?).map_err(err)
}

fn sections(sos: &PyReadonlyArray2<'_, f64>) -> PyResult<Vec<BiquadCoefficients<f64>>> {
    let sos = sos.as_array();
    if sos.ncols() != 6 {
        return Err(err(format!("sos must have shape (n_sections, 6), got {:?}", sos.shape())));
    }
    sos.rows()
        .into_iter()
        .map(|r| BiquadCoefficients::new([r[0], r[1], r[2]], [r[3], r[4], r[5]]).map_err(err))
        .collect()
}

/// A cascade of second-order sections (rild_dsp::Biquad each), from an `sos` array.
struct Chain(Vec<rild_dsp::Biquad<f64>>);

impl Process<f64> for Chain {
    fn process(&mut self, x: f64) -> f64 {
        self.0.iter_mut().fold(x, |v, s| s.process(v))
    }
}

/// `sosfilt`: second-order sections `sos` (rows `[b0, b1, b2, a0, a1, a2]`) over `x` from rest.
#[pyfunction]
fn sosfilt(
    py: Python<'_>,
    sos: PyReadonlyArray2<'_, f64>,
    x: PyReadonlyArray1<'_, f64>,
) -> PyResult<Py<PyArray1<f64>>> {
    let mut chain = Chain(sections(&sos)?.into_iter().map(rild_dsp::Biquad::new).collect());
    Ok(over(py, &mut chain, &x))
}

/// `lfilter` for a filter of order ≤ 2 (`b`, `a` of up to 3 coefficients each) from rest.
#[pyfunction]
fn biquad_filter(
    py: Python<'_>,
    b: Vec<f64>,
    a: Vec<f64>,
    x: PyReadonlyArray1<'_, f64>,
) -> PyResult<Py<PyArray1<f64>>> {
    let mut filter = rild_dsp::Biquad::new(section(&b, &a)?);
    Ok(over(py, &mut filter, &x))
}

/// rild-dsp's Butterworth design as second-order sections `(n, 6)`: `kind` is `"lowpass"` or
/// `"highpass"`, any `order ≥ 1`, cutoff in Hz, sample period `dt` (s).
#[pyfunction]
fn butterworth_sos(kind: &str, order: usize, cutoff_hz: f64, dt: f64) -> PyResult<Vec<[f64; 6]>> {
    let band = match kind {
        "lowpass" => rild_dsp::Band::LowPass,
        "highpass" => rild_dsp::Band::HighPass,
        other => return Err(err(format!("kind must be \"lowpass\" or \"highpass\", got {other:?}"))),
    };
    let design = rild_dsp::Butterworth::new(band, order, cutoff_hz, dt).map_err(err)?;
    Ok(design.sections().map(|c| [c.b[0], c.b[1], c.b[2], 1.0, c.a[0], c.a[1]]).collect())
}

/// Stateful second-order section (rild_dsp::Biquad), from `b`, `a` of up to 3 coefficients.
#[pyclass(module = "rild._rild")]
struct Biquad {
    inner: rild_dsp::Biquad<f64>,
}

#[pymethods]
impl Biquad {
    #[new]
    fn new(b: Vec<f64>, a: Vec<f64>) -> PyResult<Self> {
        Ok(Self { inner: rild_dsp::Biquad::new(section(&b, &a)?) })
    }

    /// Filters `x`, continuing from the previous call's state.
    fn process(&mut self, py: Python<'_>, x: PyReadonlyArray1<'_, f64>) -> Py<PyArray1<f64>> {
        over(py, &mut self.inner, &x)
    }

    /// Returns the section to rest.
    fn reset(&mut self) {
        self.inner.reset();
    }

    /// Normalised `(b, a)` with `a[0] = 1`.
    #[getter]
    fn coefficients(&self) -> (Vec<f64>, Vec<f64>) {
        let c = self.inner.coefficients();
        (c.b.to_vec(), vec![1.0, c.a[0], c.a[1]])
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(allpass_coefficients, m)?)?;
    m.add_function(wrap_pyfunction!(allpass, m)?)?;
    m.add_function(wrap_pyfunction!(sosfilt, m)?)?;
    m.add_function(wrap_pyfunction!(biquad_filter, m)?)?;
    m.add_function(wrap_pyfunction!(butterworth_sos, m)?)?;
    m.add_class::<AllPass>()?;
    m.add_class::<Biquad>()?;
    Ok(())
}
