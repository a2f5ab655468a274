//! The engineering outputs (`crate::engineering`) of an actuator-RTHS run, read from its
//! recorder.

use rild_structures::WorkRule;

use crate::StudyError;
use crate::case::Prepared;
use crate::engineering::{Accumulator, Block, Engineering};

/// The engineering outputs of an actuator-RTHS run from its recorder: the numerical
/// substructure's histories (every DOF's displacement, velocity and absolute acceleration), the
/// ground acceleration and the fed-back force (`devices` times the measured specimen force,
/// held over each step), with `specimen_j` the energy the specimens dissipated on the
/// actuator's motion.
pub(super) fn of_actuator_run(
    r: &rild_rths::recorder::Recorder,
    p: &Prepared,
    devices: f64,
    specimen_j: f64,
    dt_s: f64,
    damping_ratio: f64,
    history_every: usize,
) -> Result<Engineering, StudyError> {
    let acc = Accumulator::new(&p.structure, &[p.link], WorkRule::Held, dt_s, damping_ratio, history_every)?;
    let force = rild_rths::channel::Channel::MeasuredForce;
    Ok(accumulate(r, p, acc, force, devices, Inputs::Lagging).finish(Some(vec![specimen_j])))
}

/// Streams the recorder's histories into `acc`: every DOF's displacement, velocity and
/// absolute acceleration, the ground acceleration and `scale` times channel `force_channel` as
/// the device link's force. With `inputs_lead`, row `k` holds the ground acceleration and force
/// applied over the step from `t_k` to `t_{k+1}` (the numerical loop's rows), while the
/// accumulator's held work pairs the inputs of the step that ends at a sample with that sample:
/// they are fed one sample late. A `continuous` force (a dashpot the integrator folds in, `c·v`
/// at the row's own state) is never shifted.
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
    let (mut force, mut ground) = (Vec::new(), Vec::new());
    // The previous block's last ground acceleration and force (at rest before the first).
    let (mut last_ground, mut last_force) = (0.0, 0.0);
    r.for_each_block(&wanted, |block| {
        let (head, dofs) = block.split_at(2);
        force.clear();
        ground.clear();
        if inputs == Inputs::Lead || inputs == Inputs::LeadContinuousForce {
            ground.push(last_ground);
            ground.extend_from_slice(&head[0][..head[0].len().saturating_sub(1)]);
            last_ground = head[0].last().copied().unwrap_or(last_ground);
        } else {
            ground.extend_from_slice(head[0]);
        }
        if inputs == Inputs::Lead {
            force.push(last_force);
            force.extend(head[1][..head[1].len().saturating_sub(1)].iter().map(|f| scale * f));
            last_force = head[1].last().map_or(last_force, |f| scale * f);
        } else {
            force.extend(head[1].iter().map(|f| scale * f));
        }
        let (x, rest) = dofs.split_at(n);
        let (v, a) = rest.split_at(n);
        acc.push(&Block {
            ground: &ground,
            displacement: x,
            velocity: v,
            acceleration: a,
            forces: &[&force],
            coupling: &[],
        });
    });
    acc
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
