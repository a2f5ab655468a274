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
    use rild_rths::channel::Channel;
    let s = &p.structure;
    let n = s.dof_count();
    let mut wanted = vec![Channel::GroundAcceleration, Channel::MeasuredForce];
    wanted.extend((0..n).map(Channel::Displacement));
    wanted.extend((0..n).map(Channel::Velocity));
    wanted.extend((0..n).map(Channel::AbsoluteAcceleration));
    let mut acc = Accumulator::new(s, &[p.link], WorkRule::Held, dt_s, damping_ratio, history_every)?;
    let mut force = Vec::new();
    r.for_each_block(&wanted, |block| {
        let (head, dofs) = block.split_at(2);
        force.clear();
        force.extend(head[1].iter().map(|f| devices * f));
        let (x, rest) = dofs.split_at(n);
        let (v, a) = rest.split_at(n);
        acc.push(&Block {
            ground: head[0],
            displacement: x,
            velocity: v,
            acceleration: a,
            forces: &[&force],
            coupling: &[],
        });
    });
    Ok(acc.finish(Some(vec![specimen_j])))
}
