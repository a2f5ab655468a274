//! The wind loads of the time-domain runs (docs/studies.md §11): the turbulence field at the
//! floors (rild-structures' `wind`: Kaimal, Davenport, spectral representation), quasi-steady
//! drag per floor, the consistent DOF loads, and their band-limited interpolation to the loop
//! rate. The record is periodic (harmonics of `1/T`), so the same spectra give the
//! frequency-domain reference its exact periodic response.

use std::sync::Arc;

use num_complex::Complex;
use rild_dsp::{Fft, FftPlans};
use rild_structures::outrigger::{OutriggerBuilding, OutriggerTimeModel};
use rild_structures::wind::{drag_n, turbulence};

use super::config::{WindRecord, WindSettings};
use crate::StudyError;

type C64 = Complex<f64>;

/// One wind record as the loop and the reference see it.
#[derive(Clone, Debug)]
pub struct WindLoads {
    /// Loop steps in one period `T`.
    pub steps: usize,
    /// Loads per loop step, row-major: the core's DOFs (consistent loads of the floor forces),
    /// then the base element's fixed-end moment `f_b` (N·m) of the same forces.
    pub loads: Vec<f64>,
    /// Values per row of [`Self::loads`].
    pub width: usize,
    /// Spectra of the same rows at the field's harmonics `l/T`, `l = 0..=M/2`, as DFT bins of the
    /// field's `M` samples (unnormalised): `spectra[row][l]`.
    pub spectra: Vec<Vec<C64>>,
    /// Samples of the field in one period.
    pub field_samples: usize,
    /// Mean speed at the roof (m/s).
    pub roof_mean_speed_m_per_s: f64,
    /// Standard deviation of the turbulence at the roof (m/s).
    pub roof_turbulence_m_per_s: f64,
    /// Mean of the total along-wind force (N).
    pub mean_total_force_n: f64,
}

/// The base element's fixed-end moment row: floor force `F` at height `z` in the first element
/// loads the (removed) base rotation with `F·l(ξ − 2ξ² + ξ³)`, which the base reaction
/// subtracts.
pub fn fixed_end_weights(building: &OutriggerBuilding) -> Vec<f64> {
    let l = building.core.element_length_m();
    building
        .floor_heights_m()
        .iter()
        .map(|&z| {
            if z < l {
                let xi = z / l;
                l * (xi - 2.0 * xi * xi + xi.powi(3))
            } else {
                0.0
            }
        })
        .collect()
}

/// Floor forces (N) at the field's samples, first floor to roof, and each floor's turbulence
/// standard deviation over the record (m/s).
pub fn floor_forces(
    building: &OutriggerBuilding,
    settings: &WindSettings,
    record: &WindRecord,
) -> Result<(Vec<Vec<f64>>, Vec<f64>), StudyError> {
    let field = record.field(settings);
    let heights = building.floor_heights_m();
    let u = turbulence(&field, &heights)
        .map_err(|source| StudyError::Record { record: format!("wind {}", record.name), source })?;
    let b = &building.file;
    let top = heights.len() - 1;
    let forces = heights
        .iter()
        .enumerate()
        .map(|(j, &z)| {
            // Tributary height: a floor spacing, half of it at the roof.
            let h = if j == top { 0.5 * b.floor_spacing_m } else { b.floor_spacing_m };
            let mean = field.mean_speed_m_per_s(z);
            u[j].iter().map(|&g| drag_n(&field, b.drag_coefficient, b.breadth_m * h, mean, g)).collect()
        })
        .collect();
    let sd = u.iter().map(|s| (s.iter().map(|x| x * x).sum::<f64>() / s.len() as f64).sqrt()).collect();
    Ok((forces, sd))
}

/// The loads of `record` at loop step `dt_s` for the stepped model.
pub fn wind_loads(
    building: &OutriggerBuilding,
    model: &OutriggerTimeModel,
    settings: &WindSettings,
    record: &WindRecord,
    dt_s: f64,
) -> Result<WindLoads, StudyError> {
    let (forces, sd) = floor_forces(building, settings, record)?;
    let ratio = (settings.sample_period_s / dt_s).round() as usize;
    let mut loads = loads_from_forces(building, model, &forces, ratio);
    loads.roof_mean_speed_m_per_s = record.field(settings).mean_speed_m_per_s(building.file.height_m);
    loads.roof_turbulence_m_per_s = sd.last().copied().unwrap_or(0.0);
    Ok(loads)
}

/// The loads of periodic floor forces (`forces[floor][sample]`, N, one period), at `ratio`
/// loop steps per sample (the speeds are left zero).
pub fn loads_from_forces(
    building: &OutriggerBuilding,
    model: &OutriggerTimeModel,
    forces: &[Vec<f64>],
    ratio: usize,
) -> WindLoads {
    let m = forces[0].len();
    let steps = m * ratio;
    let core = building.core.dof_count();
    let fixed = fixed_end_weights(building);
    let mut planner = FftPlans::new();
    let forward = planner.forward(m);
    let bins = m / 2 + 1;
    // Each row's spectrum is the same combination of the floors' spectra.
    let mut spectra = vec![vec![C64::new(0.0, 0.0); bins]; core + 1];
    let mut buffer = vec![C64::new(0.0, 0.0); m];
    let mut mean_total_force_n = 0.0;
    for (f, series) in forces.iter().enumerate() {
        mean_total_force_n += series.iter().sum::<f64>() / m as f64;
        for (b, &x) in buffer.iter_mut().zip(series) {
            *b = C64::new(x, 0.0);
        }
        forward.process(&mut buffer);
        let row = &model.floor_rows[f];
        for (d, spectrum) in spectra.iter_mut().enumerate() {
            let w = if d < core { row[d] } else { fixed[f] };
            if w != 0.0 {
                for (s, b) in spectrum.iter_mut().zip(&buffer) {
                    *s += b * w;
                }
            }
        }
    }
    let width = core + 1;
    let mut loads = vec![0.0; steps * width];
    let inverse = planner.inverse(steps);
    for (d, spectrum) in spectra.iter().enumerate() {
        let series = synthesize(spectrum, m, steps, &inverse);
        for (k, v) in series.into_iter().enumerate() {
            loads[k * width + d] = v;
        }
    }
    WindLoads {
        steps,
        loads,
        width,
        spectra,
        field_samples: m,
        roof_mean_speed_m_per_s: 0.0,
        roof_turbulence_m_per_s: 0.0,
        mean_total_force_n,
    }
}

/// The real signal of `steps` samples whose DFT is the length-`m` DFT `half` (bins `0..=m/2`,
/// unnormalised) zero-padded: the band-limited interpolation of the `m` samples, scaled so that
/// the `m` original samples are reproduced (`steps` a multiple of `m`).
pub fn synthesize(half: &[C64], m: usize, steps: usize, inverse: &Arc<dyn Fft<f64>>) -> Vec<f64> {
    let mut full = vec![C64::new(0.0, 0.0); steps];
    let top = m / 2;
    for l in 0..=top.min(half.len() - 1) {
        // An even record's Nyquist bin is split between ±top so that the result stays real.
        let v = if m.is_multiple_of(2) && l == top && l > 0 { half[l] * 0.5 } else { half[l] };
        full[l] += v;
        if l > 0 {
            full[steps - l] += v.conj();
        }
    }
    inverse.process(&mut full);
    let scale = 1.0 / m as f64;
    full.iter().map(|c| c.re * scale).collect()
}

/// The half-cosine ramp of the run-in: 0 at `t = 0`, 1 from `ramp_s` on.
pub fn ramp(t_s: f64, ramp_s: f64) -> f64 {
    if t_s >= ramp_s { 1.0 } else { 0.5 * (1.0 - (std::f64::consts::PI * t_s / ramp_s).cos()) }
}
