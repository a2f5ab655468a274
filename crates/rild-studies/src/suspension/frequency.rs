//! The quarter car in the frequency domain: exact transmissibilities of the linear laws and the
//! noncausal ideal-RILD response to a road record.
//!
//! Road-relative coordinates make the road acceleration a ground acceleration, so the absolute
//! acceleration per unit road acceleration that `FrequencyDomainModel::transfer` returns is also
//! the absolute displacement per unit road displacement: `|z_s/z_r| = |T_s|`,
//! `|A_s/z_r| = ω²|T_s|`.

use num_complex::Complex;
use rild_control::{QuarterCarConfig, QuarterCarModes};
use rild_structures::{Element, ElementKind, FrequencyDomainModel, Output, Padding, Structure};

use super::simulate::{GRAVITY_M_PER_S2, Response, RoadRecord};
use crate::StudyError;

type C64 = Complex<f64>;

/// Magnitudes of the four transmissibilities against road displacement on a frequency grid.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct Transmissibility {
    /// `|z_s/z_r|` (dimensionless).
    pub z_s: Vec<f64>,
    /// `|z_u/z_r|` (dimensionless).
    pub z_u: Vec<f64>,
    /// `|A_s/z_r|` (1/s², i.e. m/s² per m).
    pub a_s: Vec<f64>,
    /// `|A_u/z_r|` (1/s²).
    pub a_u: Vec<f64>,
}

impl Transmissibility {
    fn from_complex(frequency_hz: &[f64], zs: &[C64], zu: &[C64]) -> Self {
        let w2 = |f: f64| (std::f64::consts::TAU * f).powi(2);
        Self {
            z_s: zs.iter().map(|z| z.norm()).collect(),
            z_u: zu.iter().map(|z| z.norm()).collect(),
            a_s: zs.iter().zip(frequency_hz).map(|(z, f)| z.norm() * w2(*f)).collect(),
            a_u: zu.iter().zip(frequency_hz).map(|(z, f)| z.norm() * w2(*f)).collect(),
        }
    }
}

/// Points per decade of the grid the exact curves are evaluated on: the spacing is 0.23 % of
/// the frequency, so a resonance of half-power width `B` at `f` reads at most
/// `½(0.0023 f / B)²` low (7·10⁻⁵ for the passive car's body bounce, `B` = 0.23 Hz at 1.2 Hz).
pub const EXACT_POINTS_PER_DECADE: f64 = 1000.0;

/// The log-spaced grid of the exact curves over `band_hz` (both ends included).
pub fn exact_grid((lo, hi): (f64, f64)) -> Vec<f64> {
    let n = ((hi / lo).log10() * EXACT_POINTS_PER_DECADE).ceil().max(1.0) as usize;
    (0..=n).map(|k| lo * (hi / lo).powf(k as f64 / n as f64)).collect()
}

/// The linear laws with an exact transmissibility.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LinearLaw {
    /// The car's own `c_s` only.
    Passive,
    /// Ideal RILD `η k_s x̃` across the suspension (noncausal).
    IdealRild,
    /// CFB on the deflection, all-pass at `ω_f` (continuous design).
    Cfb {
        /// `ω_f` (rad/s).
        filter_frequency_rad_s: f64,
    },
    /// MCFB with mode weights `α`, `β` (continuous all-passes at the modal frequencies).
    Mcfb {
        /// `α`.
        first_mode_weight: f64,
        /// `β`.
        second_mode_weight: f64,
    },
    /// Active (unclipped) skyhook `F = c_sky ż_s`, `ż_s` the absolute sprung velocity, as
    /// rild-control's `Skyhook` without its dissipative clip.
    Skyhook {
        /// `c_sky` (N·s/m).
        damping_n_s_per_m: f64,
    },
    /// Active (unclipped) groundhook `F = −c_gnd ż_u`, `ż_u` the absolute unsprung velocity.
    Groundhook {
        /// `c_gnd` (N·s/m).
        damping_n_s_per_m: f64,
    },
}

/// The structure's elements for a link law, `None` for MCFB, skyhook and groundhook (not link
/// elements: their forces read the masses' own motion).
fn link_elements(
    structure: &Structure,
    law: LinearLaw,
    eta: f64,
) -> Result<Option<Vec<Element>>, StudyError> {
    let kind = match law {
        LinearLaw::Passive => return Ok(Some(vec![])),
        LinearLaw::IdealRild => ElementKind::Rild { loss_factor: eta },
        LinearLaw::Cfb { filter_frequency_rad_s } => {
            ElementKind::Cfb { loss_factor: eta, filter_frequency_rad_s }
        }
        LinearLaw::Mcfb { .. } | LinearLaw::Skyhook { .. } | LinearLaw::Groundhook { .. } => return Ok(None),
    };
    let label = structure.links()[0].label.clone();
    Element::new(structure, &label, kind)
        .map(|e| Some(vec![e]))
        .map_err(|source| StudyError::Analysis { context: "suspension element", source })
}

/// Exact transmissibility of `law` at `frequency_hz`: the frequency-domain solver of
/// rild-structures for the link laws, [`two_mass_transfer`] for the others.
pub fn exact_transmissibility(
    structure: &Structure,
    car: &QuarterCarConfig,
    tire_damping_n_s_per_m: f64,
    law: LinearLaw,
    eta: f64,
    frequency_hz: &[f64],
) -> Result<Transmissibility, StudyError> {
    let omegas: Vec<f64> = frequency_hz.iter().map(|f| std::f64::consts::TAU * f).collect();
    let (zs, zu) = if let Some(elements) = link_elements(structure, law, eta)? {
        let err = |source| StudyError::Analysis { context: "suspension transmissibility", source };
        let model = FrequencyDomainModel::new(structure, &elements).map_err(err)?;
        (
            model.transfer(Output::AbsoluteAcceleration(0), &omegas).map_err(err)?,
            model.transfer(Output::AbsoluteAcceleration(1), &omegas).map_err(err)?,
        )
    } else {
        let modes =
            car.modes().map_err(|source| StudyError::Control { component: "quarter car".into(), source })?;
        omegas
            .iter()
            .map(|&w| {
                two_mass_transfer(car, tire_damping_n_s_per_m, w, force_gains(car, &modes, law, eta, w))
            })
            .unzip()
    };
    Ok(Transmissibility::from_complex(frequency_hz, &zs, &zu))
}

/// The force of a linear law as `F = f_s (Z_s − Z_r) + f_u (Z_u − Z_r) + f_r Z_r` at `omega`
/// (N/m), returned as `[f_s, f_u, f_r]`; `f_r` is nonzero only for the laws that read absolute
/// velocities (skyhook `F = iω c Z_s`, groundhook `F = −iω c Z_u`).
pub fn force_gains(
    car: &QuarterCarConfig,
    modes: &QuarterCarModes,
    law: LinearLaw,
    eta: f64,
    omega: f64,
) -> [C64; 3] {
    let ks = car.suspension_stiffness_n_per_m;
    let zero = C64::new(0.0, 0.0);
    match law {
        LinearLaw::Passive => [zero; 3],
        LinearLaw::IdealRild => {
            let f = C64::new(0.0, eta * ks * omega.signum());
            [f, -f, zero]
        }
        LinearLaw::Cfb { filter_frequency_rad_s } => {
            let f = rild_dsp::allpass_continuous_response(filter_frequency_rad_s, omega) * (eta * ks);
            [f, -f, zero]
        }
        LinearLaw::Skyhook { damping_n_s_per_m } => {
            let f = C64::new(0.0, omega * damping_n_s_per_m);
            [f, zero, f]
        }
        LinearLaw::Groundhook { damping_n_s_per_m } => {
            let f = C64::new(0.0, -omega * damping_n_s_per_m);
            [zero, f, f]
        }
        LinearLaw::Mcfb { first_mode_weight, second_mode_weight } => {
            let (ms, mu) = (modes.sprung_mass_kg, modes.unsprung_mass_kg);
            let weights = [first_mode_weight, second_mode_weight];
            let mut gains = [zero; 3];
            for ((&[ps, pu], &wj), &weight) in
                modes.mode_shapes.iter().zip(&modes.frequencies_rad_s).zip(&weights)
            {
                let g = rild_dsp::allpass_continuous_response(wj, omega) * (eta * ks * weight * (ps - pu));
                gains[0] += g * ps * ms;
                gains[1] += g * pu * mu;
            }
            gains
        }
    }
}

/// `(Z_s, Z_u)` per unit road displacement for a device force
/// `F = f_s (Z_s − 1) + f_u (Z_u − 1) + f_r` (`gains = [f_s, f_u, f_r]`), by Cramer's rule on
/// the two equations of motion (docs/theory.md §8).
pub fn two_mass_transfer(
    car: &QuarterCarConfig,
    tire_damping: f64,
    omega: f64,
    gains: [C64; 3],
) -> (C64, C64) {
    let (ms, mu) = (car.sprung_mass_kg, car.unsprung_mass_kg);
    let d = C64::new(car.suspension_stiffness_n_per_m, omega * car.suspension_damping_n_s_per_m);
    let tire = C64::new(car.tire_stiffness_n_per_m, omega * tire_damping);
    let [fs, fu, fr] = gains;
    let w2 = omega * omega;
    let a11 = d + fs - w2 * ms;
    let a12 = fu - d;
    let a21 = -d - fs;
    let a22 = d + tire - fu - w2 * mu;
    let (b1, b2) = (fs + fu - fr, tire - fs - fu + fr);
    let det = a11 * a22 - a12 * a21;
    ((b1 * a22 - a12 * b2) / det, (a11 * b2 - a21 * b1) / det)
}

/// The noncausal ideal-RILD response to `road` (frequency-domain solver, road acceleration at
/// the samples as ground acceleration), in the same form as a time-domain run.
pub fn noncausal_response(
    structure: &Structure,
    tire: (f64, f64),
    eta: f64,
    road: &RoadRecord,
) -> Result<Response, StudyError> {
    let err = |source| StudyError::Analysis { context: "noncausal ideal RILD", source };
    let elements = link_elements(structure, LinearLaw::IdealRild, eta)?.unwrap_or_default();
    let model = FrequencyDomainModel::new(structure, &elements).map_err(err)?;
    let ground = road.central_acceleration_m_per_s2();
    let outputs = [
        Output::Displacement(0),
        Output::Displacement(1),
        Output::Velocity(0),
        Output::Velocity(1),
        Output::AbsoluteAcceleration(0),
        Output::AbsoluteAcceleration(1),
        Output::ElementForce(0),
    ];
    let mut r = model.response(&ground, road.dt_s, &outputs, &Padding::default()).map_err(err)?.into_iter();
    let mut next = || r.next().unwrap_or_default();
    let (qs, qu, vs, vu, a_s, a_u, force) = (next(), next(), next(), next(), next(), next(), next());
    let (kt, ct) = tire;
    let mass: f64 = (0..2).map(|i| structure.mass()[(i, i)]).sum();
    let add = |q: &[f64]| q.iter().zip(&road.displacement_m).map(|(a, b)| a + b).collect::<Vec<_>>();
    let sub = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x - y).collect::<Vec<_>>();
    Ok(Response {
        dt_s: road.dt_s,
        road_m: road.displacement_m.clone(),
        sprung_m: add(&qs),
        unsprung_m: add(&qu),
        sprung_accel_m_per_s2: a_s,
        unsprung_accel_m_per_s2: a_u,
        deflection_m: sub(&qs, &qu),
        deflection_velocity_m_per_s: sub(&vs, &vu),
        desired_force_n: force.clone(),
        force_n: force,
        tire_force_n: qu.iter().zip(&vu).map(|(q, v)| kt * q + ct * v).collect(),
        static_load_n: mass * GRAVITY_M_PER_S2,
        estimates_hz: Vec::new(),
    })
}
