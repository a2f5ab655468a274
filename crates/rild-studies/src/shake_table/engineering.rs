//! The engineering outputs (`crate::engineering`) of a shake-table run, read from its recorder
//! (docs/theory.md §12, "A shake-table run").
//!
//! The balance is the whole structure's, in coordinates relative to the ground, as the
//! reference has it: the substructure's DOFs as recorded, the specimen's recorded motion
//! relative to the table plus the interface floor's (none without substructuring). In those
//! coordinates the test differs from the whole structure by two error forces, whose work is
//! `coupling_j`:
//! - on the specimen, `M_s ι (a_target − a_table)`: the table's tracking error (the target is
//!   the record, or the interface floor's absolute acceleration);
//! - on the interface floor, the specimen's base shear as the substructure received it (one
//!   step late, held over the next) minus the isolation story's force as it acts.
//!
//! Both vanish for a perfect table without substructuring; the second is the price of the
//! one-step coupling. The loop records the state at `t_k` and then holds that sample's inputs
//! up to `t_{k+1}`, so the held inputs are paired with the next sample's motion.

use rild_rths::channel::Channel;
use rild_rths::recorder::Recorder;
use rild_structures::WorkRule;

use crate::StudyError;
use crate::case::Prepared;
use crate::engineering::{Accumulator, Block, Engineering};

/// How the isolation story's device force evolves inside a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum DeviceForce {
    /// Held from one sample to the next (an MR damper, a controlled device).
    Held,
    /// A function of the state (a linear dashpot folded into the integrator).
    Continuous,
}

/// The previous sample of the quantities the coupling's work needs.
#[derive(Clone, Copy, Debug, Default)]
struct Previous {
    /// `ιᵀM_s x_s` and `ιᵀM_s v_s` over the specimen's DOFs (ground-relative).
    m_x: f64,
    m_v: f64,
    /// Interface floor's displacement and velocity.
    x_int: f64,
    v_int: f64,
    /// Isolation story's drift and drift velocity (the specimen's first DOF on the table).
    drift: f64,
    drift_v: f64,
    /// Ground and table accelerations, device force and base shear of the sample.
    ground: f64,
    table: f64,
    force: f64,
    base_shear: f64,
    /// The base shear the substructure holds over the step from this sample.
    applied: f64,
}

/// The engineering outputs of a shake-table run from its recorder.
pub(super) fn of_table_run(
    r: &Recorder,
    p: &Prepared,
    device: DeviceForce,
    dt_s: f64,
    damping_ratio: f64,
    history_every: usize,
) -> Result<Engineering, StudyError> {
    let s = &p.structure;
    let n = s.dof_count();
    let below = p.link;
    let isolation = &s.links()[p.link];
    let (k_iso, c_iso) = (isolation.stiffness_n_per_m, isolation.damping_n_s_per_m);
    // `M ι` over the specimen's block (its DOFs from `below` up).
    let m_iota: Vec<f64> = (below..n).map(|i| (below..n).map(|j| s.mass()[(i, j)]).sum()).collect();
    let mut wanted = vec![
        Channel::GroundAcceleration,
        Channel::TableAcceleration,
        Channel::BaseShear,
        Channel::ElementForce(0),
    ];
    wanted.extend((0..n).map(Channel::Displacement));
    wanted.extend((0..n).map(Channel::Velocity));
    wanted.extend((0..n).map(Channel::AbsoluteAcceleration));
    let mut acc = Accumulator::new(s, &[p.link], WorkRule::Held, dt_s, damping_ratio, history_every)?;
    if device == DeviceForce::Continuous {
        acc = acc.with_continuous_device(0);
    }
    let mut prev = Previous::default();
    let mut started = false;
    let mut coupling = 0.0;
    let half = 0.5 * dt_s;
    let (mut x, mut v) = (vec![Vec::new(); n], vec![Vec::new(); n]);
    let (mut ground, mut force, mut cumulative) = (Vec::new(), Vec::new(), Vec::new());
    r.for_each_block(&wanted, |block| {
        let (head, dofs) = block.split_at(4);
        let (xs, rest) = dofs.split_at(n);
        let (vs, accel) = rest.split_at(n);
        let rows = head[0].len();
        // Ground-relative motion: the specimen's rides on the interface floor.
        for (d, (xd, vd)) in x.iter_mut().zip(v.iter_mut()).enumerate() {
            xd.clear();
            vd.clear();
            let base = if d >= below && below > 0 { Some(below - 1) } else { None };
            for k in 0..rows {
                let (bx, bv) = base.map_or((0.0, 0.0), |b| (xs[b][k], vs[b][k]));
                xd.push(xs[d][k] + bx);
                vd.push(vs[d][k] + bv);
            }
        }
        ground.clear();
        force.clear();
        cumulative.clear();
        for k in 0..rows {
            let x_int = if below > 0 { x[below - 1][k] } else { 0.0 };
            let v_int = if below > 0 { v[below - 1][k] } else { 0.0 };
            let now = Previous {
                m_x: m_iota.iter().enumerate().map(|(i, m)| m * x[below + i][k]).sum(),
                m_v: m_iota.iter().enumerate().map(|(i, m)| m * v[below + i][k]).sum(),
                x_int,
                v_int,
                drift: xs[p.floor][k],
                drift_v: vs[p.floor][k],
                ground: head[0][k],
                table: head[1][k],
                force: head[3][k],
                base_shear: head[2][k],
                applied: prev.base_shear,
            };
            if started {
                coupling += step_coupling(&prev, &now, below > 0, device, (k_iso, c_iso), half);
            }
            // The accumulator pairs a sample's state with the inputs held up to it.
            ground.push(if started { prev.ground } else { 0.0 });
            force.push(match (device, started) {
                (DeviceForce::Continuous, _) => now.force,
                (DeviceForce::Held, true) => prev.force,
                (DeviceForce::Held, false) => 0.0,
            });
            cumulative.push(coupling);
            prev = now;
            started = true;
        }
        let xr: Vec<&[f64]> = x.iter().map(Vec::as_slice).collect();
        let vr: Vec<&[f64]> = v.iter().map(Vec::as_slice).collect();
        acc.push(&Block {
            ground: &ground,
            displacement: &xr,
            velocity: &vr,
            acceleration: accel,
            forces: &[&force],
            coupling: &cumulative,
        });
    });
    Ok(acc.finish_with_coupling(coupling))
}

/// The work of the two error forces (module docs) over the step from `a` to `b`: the table's
/// error on the specimen, then the interface's. Held inputs are exact (`F·Δx`); the products
/// of two continuous motions are summed by the trapezoidal rule, the interface floor's
/// acceleration through its velocity increment.
fn step_coupling(
    a: &Previous,
    b: &Previous,
    substructured: bool,
    device: DeviceForce,
    (k_iso, c_iso): (f64, f64),
    half: f64,
) -> f64 {
    let mut w = (a.ground - a.table) * (b.m_x - a.m_x);
    if !substructured {
        return w;
    }
    // The target is the interface floor's absolute acceleration ẍ_int + ẍ_g: the ground's part
    // is held (above), ẍ_int's work on the specimen's momentum is `∫ ιᵀM_s v_s dv_int`.
    w += 0.5 * (a.m_v + b.m_v) * (b.v_int - a.v_int);
    let dx_int = b.x_int - a.x_int;
    let trapezoid = |fa: f64, fb: f64| half * (fa * a.v_int + fb * b.v_int);
    let device_work = match device {
        DeviceForce::Held => a.force * dx_int,
        DeviceForce::Continuous => trapezoid(a.force, b.force),
    };
    let story = k_iso * trapezoid(a.drift, b.drift) + c_iso * trapezoid(a.drift_v, b.drift_v) + device_work;
    // The substructure held minus the base shear of the sample before `a` over the step; the
    // whole structure would feel the isolation story's force as it acts.
    w + (-a.applied * dx_int - story)
}
