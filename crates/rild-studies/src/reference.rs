//! The noncausal reference of a structural study: the frequency-domain solution with ideal
//! RILD (`ηk·x̃`, `x̃ = −H{x}`) across the interface link in place of the device
//! (`rild_structures::FrequencyDomainModel`). Outputs are solved in groups and reduced to floor
//! peaks as they come, so a long record on a tall building never holds every per-DOF history
//! at once.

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

/// The reference response to `ground_m_per_s2` sampled at `dt_s`: the interface drift, its
/// velocity, the RILD force, the kept floors' absolute accelerations, and every floor's peaks.
pub fn noncausal(
    spec: &ReferenceSpec<'_>,
    ground_m_per_s2: &[f64],
    dt_s: f64,
) -> Result<Signals, StudyError> {
    let rild = ElementKind::Rild { loss_factor: spec.loss_factor };
    linear(
        spec,
        rild,
        ("noncausal reference", "ideal RILD across the isolation story"),
        ground_m_per_s2,
        dt_s,
    )
}

/// The same structure with the causal filter (CFB, continuous all-pass at
/// `filter_frequency_hz`, loss factor `η`) producing its force exactly, with no damper and no
/// actuator: the part of a fixed-CFB run's gap to [`noncausal`] that is the filter's
/// causality alone (CFB is linear, so the frequency-domain solution is exact).
pub fn causal_filter(
    spec: &ReferenceSpec<'_>,
    filter_frequency_hz: f64,
    ground_m_per_s2: &[f64],
    dt_s: f64,
) -> Result<Signals, StudyError> {
    let cfb = ElementKind::Cfb {
        loss_factor: spec.loss_factor,
        filter_frequency_rad_s: std::f64::consts::TAU * filter_frequency_hz,
    };
    linear(spec, cfb, ("CFB with ideal force", "CFB across the isolation story"), ground_m_per_s2, dt_s)
}

/// The frequency-domain response with one linear `kind` across the interface link.
fn linear(
    spec: &ReferenceSpec<'_>,
    kind: ElementKind,
    (context, element_context): (&'static str, &'static str),
    ground_m_per_s2: &[f64],
    dt_s: f64,
) -> Result<Signals, StudyError> {
    let err = |source| StudyError::Analysis { context, source };
    let s = spec.structure;
    let label = &s.links()[spec.link].label;
    let element = Element::new(s, label, kind)
        .map_err(|source| StudyError::Analysis { context: element_context, source })?;
    let model = FrequencyDomainModel::new(s, &[element]).map_err(err)?;
    let padding = Padding::default();
    let solve = |outputs: &[Output]| model.response(ground_m_per_s2, dt_s, outputs, &padding).map_err(err);
    let n = s.dof_count();
    let displacement = solve(&(0..n).map(Output::Displacement).collect::<Vec<_>>())?;
    let d: Vec<&[f64]> = displacement.iter().map(Vec::as_slice).collect();
    let mut floors = s.floor_peaks(&d, &[]);
    drop(displacement);
    let acceleration = solve(&(0..n).map(Output::AbsoluteAcceleration).collect::<Vec<_>>())?;
    for (floor, link) in floors.iter_mut().zip(s.links()) {
        floor.peak_abs_accel_m_per_s2 = rild_dsp::peak(&acceleration[link.upper]).unwrap_or(0.0);
    }
    let mut out = Signals::with_floors(floors);
    for &i in spec.keep_floors {
        out.insert(Signal::AbsoluteAcceleration(i), acceleration[i].clone());
    }
    drop(acceleration);
    let link = &s.links()[spec.link];
    let mut outputs = vec![Output::Drift(spec.link), Output::ElementForce(0), Output::Velocity(link.upper)];
    outputs.extend(link.lower.map(Output::Velocity));
    let mut r = solve(&outputs)?.into_iter();
    let (drift, force) = (r.next(), r.next());
    let mut velocities: Vec<&[f64]> = vec![&[]; n];
    let (upper, lower) = (r.next().unwrap_or_default(), r.next().unwrap_or_default());
    velocities[link.upper] = &upper;
    if let Some(l) = link.lower {
        velocities[l] = &lower;
    }
    let velocity = s.across_link(spec.link, &velocities);
    out.insert(Signal::Drift(spec.link), drift.unwrap_or_default());
    out.insert(Signal::DeviceForce, force.unwrap_or_default());
    out.insert(Signal::DriftVelocity(spec.link), velocity);
    Ok(out)
}

/// The engineering outputs of the reference (`crate::engineering`): every DOF's displacement,
/// velocity and absolute acceleration and the ideal RILD force, all solved in the frequency
/// domain at the sample instants, the work summed by the trapezoidal rule.
pub fn noncausal_engineering(
    spec: &ReferenceSpec<'_>,
    ground_m_per_s2: &[f64],
    dt_s: f64,
    damping_ratio: f64,
    history_every: usize,
) -> Result<crate::engineering::Engineering, StudyError> {
    use crate::engineering::{Accumulator, Block};
    let err = |source| StudyError::Analysis { context: "noncausal reference", source };
    let s = spec.structure;
    let label = &s.links()[spec.link].label;
    let element =
        Element::new(s, label, ElementKind::Rild { loss_factor: spec.loss_factor }).map_err(|source| {
            StudyError::Analysis { context: "ideal RILD across the isolation story", source }
        })?;
    let model = FrequencyDomainModel::new(s, &[element]).map_err(err)?;
    let n = s.dof_count();
    let mut outputs: Vec<Output> = (0..n).map(Output::Displacement).collect();
    outputs.extend((0..n).map(Output::Velocity));
    outputs.extend((0..n).map(Output::AbsoluteAcceleration));
    outputs.push(Output::ElementForce(0));
    let r = model.response(ground_m_per_s2, dt_s, &outputs, &Padding::default()).map_err(err)?;
    let series: Vec<&[f64]> = r.iter().map(Vec::as_slice).collect();
    let mut acc = Accumulator::new(
        s,
        &[spec.link],
        rild_structures::WorkRule::Trapezoid,
        dt_s,
        damping_ratio,
        history_every,
    )?;
    acc.push(&Block {
        ground: ground_m_per_s2,
        displacement: &series[..n],
        velocity: &series[n..2 * n],
        acceleration: &series[2 * n..3 * n],
        forces: &series[3 * n..],
    });
    Ok(acc.finish(None))
}
