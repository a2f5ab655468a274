//! The frequency-domain study: damping ratios of the first modes against the device parameter
//! from the complex eigenvalues of [`SeriesDeviceModel`] (viscous: the state space with the
//! massless junction, `ζ = −Re λ/|λ|`; ideal RILD: the complex-stiffness eigenproblem,
//! `ζ = Im ω²/(2 Re ω²)`; docs/models.md H), the optima, and the sweep of the outrigger's height.

use rayon::prelude::*;
use rild_structures::outrigger::{OutriggerBuilding, SeriesDeviceModel, maximise_over_log};

use super::config::{HeightRow, ModeOptimum, Optima, OutriggerConfig, RildOptimum, ViscousOptimum};
use crate::StudyError;

/// Log-spaced points of the optimum search before its golden-section refinement (to 1e-6 in
/// the log of the parameter): ζ of each mode against the parameter has one peak, and 41 points
/// over the ranges' six decades put three per factor of two.
pub const SEARCH_GRID: usize = 41;

/// The two devices of the eigen-study.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Device {
    /// A dashpot `c` per arm (N·s/m).
    Viscous,
    /// Ideal RILD `i·g` per arm (N/m).
    Rild,
}

impl Device {
    /// The scenario field of the device's range.
    pub fn field(self) -> &'static str {
        match self {
            Self::Viscous => "viscous_c_n_s_per_m",
            Self::Rild => "rild_g_n_per_m",
        }
    }

    /// Its range in the scenario.
    pub fn range(self, config: &OutriggerConfig) -> (f64, f64) {
        match self {
            Self::Viscous => config.viscous_c_n_s_per_m,
            Self::Rild => config.rild_g_n_per_m,
        }
    }
}

/// The damping ratios of the first `modes` modes with the device at `parameter`.
pub fn zetas(
    model: &SeriesDeviceModel,
    device: Device,
    parameter: f64,
    modes: usize,
) -> Result<Vec<f64>, StudyError> {
    let found = match device {
        Device::Viscous => model.viscous_modes(parameter, modes),
        Device::Rild => model.rild_modes(parameter, modes),
    }
    .map_err(|source| StudyError::Structure {
        context: format!("{} = {parameter:e}", device.field()),
        source,
    })?;
    if found.len() < modes {
        return Err(StudyError::parameter(
            device.field(),
            parameter,
            format!("only {} oscillating modes found, {modes} asked", found.len()),
        ));
    }
    Ok(found.iter().map(|m| m.damping_ratio).collect())
}

/// `zeta[mode][point]` over `grid`, the points in parallel.
pub fn curve(
    model: &SeriesDeviceModel,
    device: Device,
    grid: &[f64],
    modes: usize,
) -> Result<Vec<Vec<f64>>, StudyError> {
    let per_point: Vec<Vec<f64>> =
        grid.par_iter().map(|&p| zetas(model, device, p, modes)).collect::<Result<_, _>>()?;
    Ok((0..modes).map(|m| per_point.iter().map(|z| z[m]).collect()).collect())
}

/// The parameter in `range` maximising mode `mode`'s (0-based) damping ratio. An optimum at an
/// end of the range is refused: the range is too narrow to hold it.
pub fn mode_optimum(
    model: &SeriesDeviceModel,
    device: Device,
    range: (f64, f64),
    mode: usize,
) -> Result<ModeOptimum, StudyError> {
    let (parameter, zeta) = maximise_over_log(range.0, range.1, SEARCH_GRID, |p| {
        zetas(model, device, p, mode + 1).map(|z| z[mode])
    })?;
    // The search stops at 1e-6 in ln p: an argument within 1e-4 of an end is that end.
    if (parameter / range.0).ln() < 1e-4 || (range.1 / parameter).ln() < 1e-4 {
        return Err(StudyError::parameter(
            device.field(),
            parameter,
            format!("mode {}'s damping peaks at the end of the range: widen it", mode + 1),
        ));
    }
    Ok(ModeOptimum { parameter, zeta })
}

/// Both devices at the first mode's optimum, with every mode's ζ there.
pub fn optima(model: &SeriesDeviceModel, config: &OutriggerConfig) -> Result<Optima, StudyError> {
    let v = mode_optimum(model, Device::Viscous, config.viscous_c_n_s_per_m, 0)?;
    let r = mode_optimum(model, Device::Rild, config.rild_g_n_per_m, 0)?;
    optima_at(model, v.parameter, r.parameter, config.modes)
}

/// Every mode's ζ with the viscous device at `c` and RILD at `g`.
fn optima_at(model: &SeriesDeviceModel, c: f64, g: f64, modes: usize) -> Result<Optima, StudyError> {
    Ok(Optima {
        viscous: ViscousOptimum { c_n_s_per_m: c, zeta: zetas(model, Device::Viscous, c, modes)? },
        rild: RildOptimum { g_n_per_m: g, zeta: zetas(model, Device::Rild, g, modes)? },
    })
}

/// Bare and locked first frequencies (Hz).
pub fn bare_and_locked_hz(model: &SeriesDeviceModel) -> Result<(f64, f64), StudyError> {
    let f = |locked| {
        model
            .undamped_frequencies_hz(locked)
            .map_err(|source| StudyError::Structure { context: "undamped frequencies".into(), source })
    };
    Ok((f(false)?[0], f(true)?[0]))
}

/// The series model of `building`, naming it on error.
pub fn series_model(building: &OutriggerBuilding) -> Result<SeriesDeviceModel, StudyError> {
    building.series_model().map_err(|source| StudyError::Structure {
        context: format!("outrigger at {} m", building.file.outrigger_height_m),
        source,
    })
}

/// The optima at each of the scenario's heights, the heights in parallel.
pub fn by_height(
    building: &OutriggerBuilding,
    config: &OutriggerConfig,
) -> Result<Vec<HeightRow>, StudyError> {
    config
        .heights_m
        .par_iter()
        .enumerate()
        .map(|(i, &h)| {
            let at = building.with_outrigger_at(h, &format!("heights_m[{i}]")).map_err(|source| {
                StudyError::Structure { context: format!("building {}", config.building), source }
            })?;
            let model = series_model(&at)?;
            let (f_bare_hz, f_locked_hz) = bare_and_locked_hz(&model)?;
            let per_mode = |device: Device| {
                (0..config.modes)
                    .map(|m| mode_optimum(&model, device, device.range(config), m))
                    .collect::<Result<Vec<_>, _>>()
            };
            let (viscous_per_mode, rild_per_mode) = (per_mode(Device::Viscous)?, per_mode(Device::Rild)?);
            Ok(HeightRow {
                height_m: h,
                height_fraction: h / building.core.height_m,
                f_bare_hz,
                f_locked_hz,
                optimum: optima_at(
                    &model,
                    viscous_per_mode[0].parameter,
                    rild_per_mode[0].parameter,
                    config.modes,
                )?,
                viscous_per_mode,
                rild_per_mode,
            })
        })
        .collect()
}
