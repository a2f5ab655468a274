//! The engineering outputs (`crate::engineering`) of an actuator-RTHS run, read from its
//! recorder.

use rild_structures::WorkRule;

use crate::StudyError;
use crate::case::Prepared;
use crate::engineering::{Accumulator, DofPositions};

/// The engineering outputs of an actuator-RTHS run from its recorder, to be finished with the
/// energy the specimens dissipated on the actuator's motion (`Accumulator::finish`): the
/// numerical substructure's histories (every DOF's displacement, velocity and absolute
/// acceleration), the ground acceleration and the fed-back force (`devices` times the measured
/// specimen force, held over each step).
pub(super) fn of_actuator_run<'s>(
    r: &rild_rths::recorder::Recorder,
    p: &'s Prepared,
    devices: f64,
    dt_s: f64,
    damping_ratio: f64,
    history_every: usize,
) -> Result<Accumulator<'s>, StudyError> {
    let acc = Accumulator::new(&p.structure, &[p.link], WorkRule::Held, dt_s, damping_ratio, history_every)?;
    let force = rild_rths::channel::Channel::MeasuredForce;
    Ok(accumulate(r, p, acc, force, devices, Inputs::Lagging))
}

/// Streams the recorder's histories into `acc`, reading its rows in place: every DOF's
/// displacement, velocity and absolute acceleration, the ground acceleration and `scale` times
/// channel `force_channel` as the device link's force (a channel the recorder lacks reads
/// zero). The floor spectra are fed on a second thread (rayon), from their own pass over the
/// rows. With [`Inputs::Lead`], row `k` holds the ground acceleration and force applied over the
/// step from `t_k` to `t_{k+1}` (the numerical loop's rows), while the accumulator's held work
/// pairs the inputs of the step that ends at a sample with that sample: they are fed one sample
/// late. A continuous force ([`Inputs::LeadContinuousForce`], a dashpot the integrator folds
/// in, `c·v` at the row's own state) is never shifted.
pub(super) fn accumulate<'s>(
    r: &rild_rths::recorder::Recorder,
    p: &'s Prepared,
    mut acc: Accumulator<'s>,
    force_channel: rild_rths::channel::Channel,
    scale: f64,
    inputs: Inputs,
) -> Accumulator<'s> {
    use rild_rths::channel::Channel;
    let n = p.structure.dof_count();
    let of = |channel: fn(usize) -> Channel| (0..n).map(|i| r.position(channel(i))).collect();
    let dofs = DofPositions {
        displacement: of(Channel::Displacement),
        velocity: of(Channel::Velocity),
        acceleration: of(Channel::AbsoluteAcceleration),
    };
    let (g, f) = (r.position(Channel::GroundAcceleration), r.position(force_channel));
    let mut ground = OneLate::new(inputs == Inputs::Lead || inputs == Inputs::LeadContinuousForce);
    let mut force = OneLate::new(inputs == Inputs::Lead);
    let (rows, width) = r.rows();
    let mut spectra = acc.split_spectra();
    // The longer part first: this thread runs it while the spectra wait to be stolen, so a
    // thread done with the run's signals takes the spectra, not the other way round.
    rayon::join(
        || {
            // `max(1)`: a recorder of no channels has no rows either.
            for row in rows.chunks_exact(width.max(1)) {
                let ground = ground.next(g.map_or(0.0, |i| row[i]));
                let force = force.next(f.map_or(0.0, |i| scale * row[i]));
                acc.push_row(ground, row, &dofs, &[force]);
            }
        },
        || spectra.push_rows(rows, width, &dofs.acceleration),
    );
    acc.rejoin_spectra(spectra);
    acc
}

/// A series fed one sample late where `late` (the sample before the first at rest, zero), as
/// it comes otherwise.
struct OneLate {
    late: bool,
    previous: f64,
}

impl OneLate {
    fn new(late: bool) -> Self {
        Self { late, previous: 0.0 }
    }

    fn next(&mut self, value: f64) -> f64 {
        if self.late { std::mem::replace(&mut self.previous, value) } else { value }
    }
}

/// Which sample of a recorder row the inputs belong to (see [`accumulate`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Inputs {
    /// Applied over the step that ends at the row (the RTHS loops' rows).
    Lagging,
    /// Applied over the step that starts at the row (the numerical loop's), the force held.
    Lead,
    /// As [`Inputs::Lead`], the force a folded dashpot's `c·v` at the row's own state.
    LeadContinuousForce,
}
