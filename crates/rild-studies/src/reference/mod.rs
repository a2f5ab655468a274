//! The noncausal reference of a structural study: the frequency-domain solution with ideal
//! RILD (`ηk·x̃`, `x̃ = −H{x}`) across the interface link in place of the device
//! (`rild_structures::FrequencyDomainModel`). Every output comes from one call of the solver:
//! the per-bin solve of the whole structure is its cost, and each output's history is the same
//! whichever others are asked with it, so one call gives what several gave, bit for bit.
//!
//! The reference is linear in the ground motion, so it is solved once at unit scale and scaled
//! ([`crate::signals::Signals::scaled`]); the unit solve is kept in a process-wide cache
//! (`cache`) that the runs sharing a structure, a record and a step reuse, whatever their
//! scale and controller. Every run goes through the scaling, cached or not, so a result does
//! not depend on what ran before it in the process.

mod cache;
#[cfg(test)]
mod tests;

use rild_structures::{Element, ElementKind, FrequencyDomainModel, Output, Padding, Structure};

use crate::StudyError;
use crate::signals::{Signal, Signals};

/// What the reference is of.
#[derive(Clone, Copy, Debug)]
pub struct ReferenceSpec<'a> {
    /// The whole structure.
    pub structure: &'a Structure,
    /// Link index of the interface (where ideal RILD acts).
    pub link: usize,
    /// Loss factor `η` of the ideal RILD, on the link's stiffness.
    pub loss_factor: f64,
    /// DOFs whose absolute acceleration is kept as a history.
    pub keep_floors: &'a [usize],
}

/// What the engineering outputs of a reference are computed with (`crate::engineering`): the
/// floor spectra's damping ratio and the decimation of the figures' time base and the spectra.
#[derive(Clone, Copy, Debug)]
pub struct EngineeringSpec {
    /// Damping ratio of the floor spectra (fraction of critical).
    pub damping_ratio: f64,
    /// Every this many samples the cumulative energy is kept and the floor spectra are fed.
    pub history_every: usize,
}

/// The reference response to `scale` times `unit_ground_m_per_s2` sampled at `dt_s`: the interface drift, its
/// velocity, the RILD force, the kept floors' absolute accelerations, and every floor's peaks;
/// with `engineering`, also the energy balance, envelopes, base shear and floor spectra
/// (every DOF's displacement, velocity and absolute acceleration and the ideal RILD force at the
/// sample instants, the work summed by the trapezoidal rule).
pub fn noncausal(
    spec: &ReferenceSpec<'_>,
    unit_ground_m_per_s2: &[f64],
    scale: f64,
    dt_s: f64,
    engineering: Option<EngineeringSpec>,
) -> Result<Signals, StudyError> {
    let rild = ElementKind::Rild { loss_factor: spec.loss_factor };
    scaled(
        spec,
        rild,
        ("noncausal reference", "ideal RILD across the isolation story"),
        (unit_ground_m_per_s2, scale, dt_s),
        engineering,
    )
}

/// The same structure with the causal filter (CFB, continuous all-pass at
/// `filter_frequency_hz`, loss factor `η`) producing its force exactly, with no damper and no
/// actuator: the part of a fixed-CFB run's gap to [`noncausal`] that is the filter's
/// causality alone (CFB is linear, so the frequency-domain solution is exact).
pub fn causal_filter(
    spec: &ReferenceSpec<'_>,
    filter_frequency_hz: f64,
    unit_ground_m_per_s2: &[f64],
    scale: f64,
    dt_s: f64,
) -> Result<Signals, StudyError> {
    let cfb = ElementKind::Cfb {
        loss_factor: spec.loss_factor,
        filter_frequency_rad_s: std::f64::consts::TAU * filter_frequency_hz,
    };
    scaled(
        spec,
        cfb,
        ("CFB with ideal force", "CFB across the isolation story"),
        (unit_ground_m_per_s2, scale, dt_s),
        None,
    )
}

/// [`linear`] at unit scale, from the cache or solved and kept there, times `scale` (> 0).
fn scaled(
    spec: &ReferenceSpec<'_>,
    kind: ElementKind,
    contexts: (&'static str, &'static str),
    (unit, scale, dt_s): (&[f64], f64, f64),
    engineering: Option<EngineeringSpec>,
) -> Result<Signals, StudyError> {
    if !(scale.is_finite() && scale > 0.0) {
        return Err(StudyError::parameter("scale", scale, "must be finite and positive"));
    }
    let key = cache::Key {
        structure: format!("{:?}", spec.structure),
        what: format!("{kind:?} on link {} keeping {:?} with {engineering:?}", spec.link, spec.keep_floors),
        dt_bits: dt_s.to_bits(),
        ground: unit.to_vec(),
    };
    let solved = cache::get_or_solve(key, || linear(spec, kind, contexts, (unit, dt_s), engineering))?;
    Ok(solved.scaled(scale))
}

/// The frequency-domain response with one linear `kind` across the interface link, in one call
/// of the solver.
fn linear(
    spec: &ReferenceSpec<'_>,
    kind: ElementKind,
    (context, element_context): (&'static str, &'static str),
    (ground_m_per_s2, dt_s): (&[f64], f64),
    engineering: Option<EngineeringSpec>,
) -> Result<Signals, StudyError> {
    let err = |source| StudyError::Analysis { context, source };
    let s = spec.structure;
    let link = &s.links()[spec.link];
    let element = Element::new(s, &link.label, kind)
        .map_err(|source| StudyError::Analysis { context: element_context, source })?;
    let model = FrequencyDomainModel::new(s, &[element]).map_err(err)?;
    let n = s.dof_count();
    // Displacements, absolute accelerations, the interface drift and force, then the velocities:
    // every DOF's with the engineering outputs, else the interface's two.
    let mut outputs: Vec<Output> = (0..n).map(Output::Displacement).collect();
    outputs.extend((0..n).map(Output::AbsoluteAcceleration));
    outputs.extend([Output::Drift(spec.link), Output::ElementForce(0)]);
    let velocity_dofs: Vec<usize> = if engineering.is_some() {
        (0..n).collect()
    } else {
        std::iter::once(link.upper).chain(link.lower).collect()
    };
    outputs.extend(velocity_dofs.iter().map(|&i| Output::Velocity(i)));
    let mut r =
        model.response(ground_m_per_s2, dt_s, &outputs, &Padding::default()).map_err(err)?.into_iter();
    let displacement: Vec<Vec<f64>> = r.by_ref().take(n).collect();
    let acceleration: Vec<Vec<f64>> = r.by_ref().take(n).collect();
    let (drift, force) = (r.next().unwrap_or_default(), r.next().unwrap_or_default());
    let solved_velocity: Vec<Vec<f64>> = r.collect();

    let d: Vec<&[f64]> = displacement.iter().map(Vec::as_slice).collect();
    let mut floors = s.floor_peaks(&d, &[]);
    for (floor, l) in floors.iter_mut().zip(s.links()) {
        floor.peak_abs_accel_m_per_s2 = rild_dsp::peak(&acceleration[l.upper]).unwrap_or(0.0);
    }
    let mut out = Signals::with_floors(floors);
    for &i in spec.keep_floors {
        out.insert(Signal::AbsoluteAcceleration(i), acceleration[i].clone());
    }
    let mut velocities: Vec<&[f64]> = vec![&[]; n];
    for (&i, v) in velocity_dofs.iter().zip(&solved_velocity) {
        velocities[i] = v;
    }
    out.insert(Signal::DriftVelocity(spec.link), s.across_link(spec.link, &velocities));
    if let Some(e) = engineering {
        use crate::engineering::{Accumulator, Block};
        let mut acc = Accumulator::new(
            s,
            &[spec.link],
            rild_structures::WorkRule::Trapezoid,
            dt_s,
            e.damping_ratio,
            e.history_every,
        )?;
        let a: Vec<&[f64]> = acceleration.iter().map(Vec::as_slice).collect();
        acc.push(&Block {
            ground: ground_m_per_s2,
            displacement: &d,
            velocity: &velocities,
            acceleration: &a,
            forces: &[&force],
            coupling: &[],
        });
        out.engineering = Some(acc.finish(None));
    }
    out.insert(Signal::Drift(spec.link), drift);
    out.insert(Signal::DeviceForce, force);
    Ok(out)
}
