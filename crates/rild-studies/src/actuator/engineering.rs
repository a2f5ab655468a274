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
        rayon::join(
            || spectra.push_rows(rows, width, da),
            || {
                // The previous row's ground acceleration and force (at rest before the first).
                let (mut last_ground, mut last_force) = (0.0, 0.0);
                for row in rows.chunks_exact(width) {
                    let (ground, force) = (row[g], scale * row[f]);
                    let ground =
                        if shift_ground { std::mem::replace(&mut last_ground, ground) } else { ground };
                    let force = if shift_force { std::mem::replace(&mut last_force, force) } else { force };
                    acc.push_sample(ground, &row[dx..dx + n], &row[dv..dv + n], &row[da..da + n], &[force]);
                }
            },
        );
        acc.rejoin_spectra(spectra);
        return acc;
    }
    let floors: Vec<Channel> = (0..n).map(Channel::AbsoluteAcceleration).collect();
    let (mut force, mut ground) = (Vec::new(), Vec::new());
    // The previous block's last ground acceleration and force (at rest before the first).
    let (mut last_ground, mut last_force) = (0.0, 0.0);
    rayon::join(
        || r.for_each_block(&floors, |a| spectra.push(a, a.first().map_or(0, |a| a.len()))),
        || {
            r.for_each_block(&wanted, |block| {
                let (head, dofs) = block.split_at(2);
                fill(&mut ground, head[0], 1.0, shift_ground.then_some(&mut last_ground));
                fill(&mut force, head[1], scale, shift_force.then_some(&mut last_force));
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

/// `out` = `scale` times `block`; with `last` (the sample before the block), one sample late:
/// `last` first, and `last` becomes the block's final sample.
fn fill(out: &mut Vec<f64>, block: &[f64], scale: f64, last: Option<&mut f64>) {
    out.clear();
    match last {
        Some(last) => {
            out.push(*last);
            out.extend(block[..block.len().saturating_sub(1)].iter().map(|x| scale * x));
            *last = block.last().map_or(*last, |x| scale * x);
        }
        None => out.extend(block.iter().map(|x| scale * x)),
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
