//! The engineering outputs (`crate::engineering`) of an actuator-RTHS run, read from its
//! recorder.

use rild_structures::WorkRule;

use crate::StudyError;
use crate::case::Prepared;
use crate::engineering::{Accumulator, Block};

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

/// Streams the recorder's histories into `acc`: every DOF's displacement, velocity and
/// absolute acceleration, the ground acceleration and `scale` times channel `force_channel` as
/// the device link's force. The floor spectra are fed on a second thread (rayon), from their
/// own pass over the accelerations. Where each DOF group's channels sit side by side in a row
/// (the loops' recorders), the rows are read in place; else column blocks are gathered. With [`Inputs::Lead`], row `k` holds the ground
/// acceleration and force applied over the step from `t_k` to `t_{k+1}` (the numerical loop's
/// rows), while the accumulator's held work pairs the inputs of the step that ends at a sample
/// with that sample: they are fed one sample late. A continuous force
/// ([`Inputs::LeadContinuousForce`], a dashpot the integrator folds in, `c·v` at the row's own
/// state) is never shifted.
pub(super) fn accumulate<'s>(
    r: &rild_rths::recorder::Recorder,
    p: &'s Prepared,
    mut acc: Accumulator<'s>,
    force_channel: rild_rths::channel::Channel,
    scale: f64,
    inputs: Inputs,
) -> Accumulator<'s> {
    use rild_rths::channel::Channel;
    let s = &p.structure;
    let n = s.dof_count();
    let mut wanted = vec![Channel::GroundAcceleration, force_channel];
    wanted.extend((0..n).map(Channel::Displacement));
    wanted.extend((0..n).map(Channel::Velocity));
    wanted.extend((0..n).map(Channel::AbsoluteAcceleration));
    let mut spectra = acc.split_spectra();
    let shift_ground = inputs == Inputs::Lead || inputs == Inputs::LeadContinuousForce;
    let shift_force = inputs == Inputs::Lead;
    // Where each DOF channel group starts in a row, if its n channels sit side by side there
    // (the loops record them so): then the rows are read as they are, not gathered.
    let run_of = |channel: fn(usize) -> Channel| {
        let first = r.position(channel(0))?;
        (0..n).all(|i| r.position(channel(i)) == Some(first + i)).then_some(first)
    };
    let positions = (
        r.position(Channel::GroundAcceleration),
        r.position(force_channel),
        run_of(Channel::Displacement),
        run_of(Channel::Velocity),
        run_of(Channel::AbsoluteAcceleration),
    );
    if let (Some(g), Some(f), Some(dx), Some(dv), Some(da)) = positions {
        let (rows, width) = r.rows();
        // The longer part first: this thread runs it while the spectra wait to be stolen, so a
        // thread done with the run's signals takes the spectra, not the other way round.
        rayon::join(
            || {
                let (mut ground, mut force) = (OneLate::new(shift_ground), OneLate::new(shift_force));
                for row in rows.chunks_exact(width) {
                    let (ground, force) = (ground.next(row[g]), force.next(scale * row[f]));
                    acc.push_sample(ground, &row[dx..dx + n], &row[dv..dv + n], &row[da..da + n], &[force]);
                }
            },
            || spectra.push_rows(rows, width, da),
        );
        acc.rejoin_spectra(spectra);
        return acc;
    }
    let floors: Vec<Channel> = (0..n).map(Channel::AbsoluteAcceleration).collect();
    let (mut force, mut ground) = (Vec::new(), Vec::new());
    let (mut ground_late, mut force_late) = (OneLate::new(shift_ground), OneLate::new(shift_force));
    rayon::join(
        || r.for_each_block(&floors, |a| spectra.push(a, a.first().map_or(0, |a| a.len()))),
        || {
            r.for_each_block(&wanted, |block| {
                let (head, dofs) = block.split_at(2);
                ground.clear();
                ground.extend(head[0].iter().map(|&a| ground_late.next(a)));
                force.clear();
                force.extend(head[1].iter().map(|&f| force_late.next(scale * f)));
                let (x, rest) = dofs.split_at(n);
                let (v, a) = rest.split_at(n);
                acc.push_without_spectra(&Block {
                    ground: &ground,
                    displacement: x,
                    velocity: v,
                    acceleration: a,
                    forces: &[&force],
                    coupling: &[],
                });
            });
        },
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
