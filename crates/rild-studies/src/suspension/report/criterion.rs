//! The skyhook and groundhook gains by the source's criterion (§8.4.1): skyhook is tuned to
//! MCFB's maximum sprung-mass displacement, groundhook to MCFB's maximum unsprung-mass
//! displacement. We read "maximum" as the peak of the displacement transmissibility (the
//! quantity of the Fig. 8.7 discussion that states the equality): deterministic for a linear law
//! and dependent on `c`, unlike the peak of one white-noise history, which is set by the road's
//! content below body bounce (docs/studies.md §5).

use serde::Serialize;

use super::super::frequency::{LinearLaw, Transmissibility, exact_transmissibility};
use super::super::scenario::SuspensionScenario;
use super::super::simulate::Response;
use super::super::{Controller, Kind, Vehicle};
use crate::StudyError;
use crate::metrics::peak;

/// The gains and the metric they rest on.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Gains {
    /// Clipped skyhook (the study's law) whose H1 peak `|z_s/z_r|` equals MCFB's exact one
    /// (N·s/m); NaN if `[0, max]` does not bracket it.
    pub skyhook_n_s_per_m: f64,
    /// Clipped groundhook whose H1 peak `|z_u/z_r|` equals MCFB's exact one (N·s/m); NaN if not
    /// bracketed.
    pub groundhook_n_s_per_m: f64,
    /// Active (unclipped) skyhook whose exact peak `|z_s/z_r|` equals MCFB's (N·s/m).
    pub skyhook_active_n_s_per_m: f64,
    /// Active groundhook whose exact peak `|z_u/z_r|` equals MCFB's (N·s/m).
    pub groundhook_active_n_s_per_m: f64,
    /// MCFB's exact peak `|z_s/z_r|`, the skyhook target.
    pub mcfb_peak_z_s: f64,
    /// MCFB's exact peak `|z_u/z_r|`, the groundhook target.
    pub mcfb_peak_z_u: f64,
    /// Clipped skyhook's H1 peak `|z_s/z_r|` at its gain.
    pub skyhook_peak_z_s: f64,
    /// Clipped groundhook's H1 peak `|z_u/z_r|` at its gain.
    pub groundhook_peak_z_u: f64,
    /// The source's skyhook design (N·s/m).
    pub source_skyhook_n_s_per_m: f64,
    /// The source's groundhook design (N·s/m).
    pub source_groundhook_n_s_per_m: f64,
    /// The metric at multiples of the source's gains.
    pub sensitivity: Vec<Sensitivity>,
}

/// The criterion's metric and the former one (peak of one history) at one gain.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Sensitivity {
    /// `skyhook` or `groundhook`.
    pub law: String,
    /// Gain over the source's.
    pub factor: f64,
    /// The gain (N·s/m).
    pub damping_n_s_per_m: f64,
    /// Peak of the H1 displacement transmissibility of the clipped law (`z_s` for skyhook,
    /// `z_u` for groundhook).
    pub peak_transmissibility_h1: f64,
    /// Peak of the exact displacement transmissibility of the active law.
    pub peak_transmissibility_active: f64,
    /// Peak of the displacement history under the white-noise road (m): the former metric.
    pub peak_history_m: f64,
}

/// Gain multiples at which the metric is shown.
pub const SENSITIVITY_FACTORS: [f64; 3] = [0.5, 1.0, 2.0];

/// Doublings of the bracket search: from `max / 2¹⁰` up to `max`.
const BRACKET_DOUBLINGS: u32 = 10;

/// The smallest gain at which `metric(gain)` crosses `target`: `metric(0)`, then gains doubling
/// from `max / 2¹⁰` to `max` until the sign of `metric − target` changes, then bisection inside
/// that octave for `iterations` steps (validated: at most `MAX_BISECTION_STEPS`). The first
/// crossing matters because a displacement peak need not be monotone in the gain (groundhook's
/// `|z_u/z_r|` falls at wheel hop, then rises at body bounce). NaN when no gain up to `max`
/// crosses. At most `iterations + 13` metric calls.
pub(super) fn solve_gain(
    target: f64,
    max: f64,
    iterations: usize,
    mut metric: impl FnMut(f64) -> Result<f64, StudyError>,
) -> Result<(f64, f64), StudyError> {
    let above_at_zero = metric(0.0)? > target;
    let mut lo = 0.0;
    let mut hi = f64::NAN;
    for k in (0..=BRACKET_DOUBLINGS).rev() {
        let c = max / f64::from(1_u32 << k);
        if (metric(c)? > target) != above_at_zero {
            hi = c;
            break;
        }
        lo = c;
    }
    if hi.is_nan() {
        return Ok((f64::NAN, f64::NAN));
    }
    for _ in 0..iterations {
        let mid = 0.5 * (lo + hi);
        if (metric(mid)? > target) == above_at_zero {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let gain = 0.5 * (lo + hi);
    Ok((gain, metric(gain)?))
}

/// The exact transmissibility of `law` on the vehicle at `grid` (Hz).
pub(super) fn exact_on(
    vehicle: &Vehicle,
    law: LinearLaw,
    eta: f64,
    grid: &[f64],
) -> Result<Transmissibility, StudyError> {
    exact_transmissibility(&vehicle.structure, &vehicle.car, vehicle.tire_damping_n_s_per_m, law, eta, grid)
}

/// Maximum of an exact displacement transmissibility on `grid`: `[|z_s/z_r|, |z_u/z_r|]`.
fn exact_max(vehicle: &Vehicle, law: LinearLaw, eta: f64, grid: &[f64]) -> Result<[f64; 2], StudyError> {
    let t = exact_on(vehicle, law, eta, grid)?;
    let max = |y: &[f64]| y.iter().copied().fold(f64::NAN, f64::max);
    Ok([max(&t.z_s), max(&t.z_u)])
}

/// Maximum over the reported band of the H1 estimate of a response signal against the road.
type H1Max<'a> = &'a dyn Fn(&Response, &[f64]) -> Result<f64, StudyError>;

/// What the criterion needs from the study's run.
pub(super) struct Inputs<'a> {
    /// The scenario.
    pub scenario: &'a SuspensionScenario,
    /// The nominal vehicle.
    pub vehicle: &'a Vehicle,
    /// The exact curves' grid (Hz).
    pub exact_grid: &'a [f64],
    /// One white-noise run of a controller.
    pub simulate: &'a dyn Fn(&Controller) -> Result<Response, StudyError>,
    /// Maximum over the reported band of the H1 estimate of `y` against the road.
    pub h1_max: H1Max<'a>,
}

/// The gains by the criterion, the active laws' gains, and the metric at the multiples of the
/// source's gains; `tick` is called once per simulation.
pub(super) fn gains(x: &Inputs<'_>, tick: &mut dyn FnMut(&str)) -> Result<Gains, StudyError> {
    let s = x.scenario;
    let eta = s.loss_factor;
    let mcfb = LinearLaw::Mcfb { first_mode_weight: 1.0, second_mode_weight: 1.0 };
    let [target_s, target_u] = exact_max(x.vehicle, mcfb, eta, x.exact_grid)?;
    let (max_c, steps) = (s.criterion.max_damping_n_s_per_m, s.criterion.iterations);
    // Each metric call is one white-noise run of the clipped law and its H1 peak.
    let clipped = |kind: Kind, sprung: bool, tick: &mut dyn FnMut(&str)| -> Result<(f64, f64), StudyError> {
        let r = (x.simulate)(&Controller::new("criterion", kind, false))?;
        tick("criterion: white-noise run");
        let y = if sprung { &r.sprung_m } else { &r.unsprung_m };
        Ok(((x.h1_max)(&r, y)?, peak(y)))
    };
    let (sky, sky_peak) =
        solve_gain(target_s, max_c, steps, |c| Ok(clipped(Kind::Skyhook(c), true, tick)?.0))?;
    let (gnd, gnd_peak) =
        solve_gain(target_u, max_c, steps, |c| Ok(clipped(Kind::Groundhook(c), false, tick)?.0))?;
    let active = |c: f64, sprung: bool| -> Result<f64, StudyError> {
        let law = if sprung {
            LinearLaw::Skyhook { damping_n_s_per_m: c }
        } else {
            LinearLaw::Groundhook { damping_n_s_per_m: c }
        };
        Ok(exact_max(x.vehicle, law, eta, x.exact_grid)?[usize::from(!sprung)])
    };
    let (sky_active, _) = solve_gain(target_s, max_c, steps, |c| active(c, true))?;
    let (gnd_active, _) = solve_gain(target_u, max_c, steps, |c| active(c, false))?;
    let mut sensitivity = Vec::new();
    for (law, source, sprung) in [
        ("skyhook", s.skyhook_damping_n_s_per_m, true),
        ("groundhook", s.groundhook_damping_n_s_per_m, false),
    ] {
        for factor in SENSITIVITY_FACTORS {
            let c = factor * source;
            let kind = if sprung { Kind::Skyhook(c) } else { Kind::Groundhook(c) };
            let (h1, history) = clipped(kind, sprung, tick)?;
            sensitivity.push(Sensitivity {
                law: law.into(),
                factor,
                damping_n_s_per_m: c,
                peak_transmissibility_h1: h1,
                peak_transmissibility_active: active(c, sprung)?,
                peak_history_m: history,
            });
        }
    }
    Ok(Gains {
        skyhook_n_s_per_m: sky,
        groundhook_n_s_per_m: gnd,
        skyhook_active_n_s_per_m: sky_active,
        groundhook_active_n_s_per_m: gnd_active,
        mcfb_peak_z_s: target_s,
        mcfb_peak_z_u: target_u,
        skyhook_peak_z_s: sky_peak,
        groundhook_peak_z_u: gnd_peak,
        source_skyhook_n_s_per_m: s.skyhook_damping_n_s_per_m,
        source_groundhook_n_s_per_m: s.groundhook_damping_n_s_per_m,
        sensitivity,
    })
}
