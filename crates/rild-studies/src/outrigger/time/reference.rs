//! The noncausal references: ideal RILD (`i·sgn(ω)·g` per arm) on the same stepped model.
//!
//! - Wind: the toolkit's frequency-domain solver takes ground motion only, so the loaded model
//!   is solved here, bin by bin at the record's harmonics `ω_l = 2πl/T`:
//!   `(K − ω²M + iωC + 2D(ω) bbᵀ) X = Q`, `b = e_tip − e_junction`, `D = i·sgn(ω)·g` (RILD) or
//!   `iωc` (viscous), `Q` the consistent DOF loads' spectra. The record is periodic, so this is
//!   its exact periodic steady state (the time runs' window follows a run-in).
//! - Earthquakes: the toolkit's solver ([`FrequencyDomainModel`], modal method, zero padding).

use num_complex::Complex;
use rild_dsp::FftPlans;
use rild_structures::outrigger::OutriggerTimeModel;
use rild_structures::{Element, ElementKind, FrequencyDomainModel, Output, Padding};

use super::loads::{WindLoads, synthesize};
use super::run::{Outputs, Response, Stats};
use crate::StudyError;

type C64 = Complex<f64>;

/// The device of a frequency-domain solution, per arm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Linear {
    /// Ideal RILD `i·sgn(ω)·g` (N/m).
    Rild(f64),
    /// A dashpot `c` (N·s/m).
    Viscous(f64),
}

impl Linear {
    /// The device's dynamic stiffness per arm at `ω ≥ 0` (N/m).
    pub fn stiffness(self, w: f64) -> C64 {
        match self {
            Self::Rild(g) => C64::new(0.0, if w > 0.0 { g } else { 0.0 }),
            Self::Viscous(c) => C64::new(0.0, w * c),
        }
    }
}

fn row_major(m: &impl std::ops::Index<(usize, usize), Output = f64>, n: usize) -> Vec<f64> {
    (0..n * n).map(|i| m[(i / n, i % n)]).collect()
}

/// DOF displacement spectra of the loaded model with `device` on both arms, one per harmonic
/// `l = 0..=M/2` of the record: `x[l][dof]`.
pub fn wind_spectra(
    model: &OutriggerTimeModel,
    loads: &WindLoads,
    dt_s: f64,
    device: Linear,
) -> Result<Vec<Vec<C64>>, StudyError> {
    let s = &model.structure;
    let n = s.dof_count();
    let (m, c, k) = (row_major(s.mass(), n), row_major(s.damping(), n), row_major(s.stiffness(), n));
    let period_s = loads.steps as f64 * dt_s;
    let (tip, junction) = (model.tip_dof, model.junction_dof);
    let core = model.junction_dof;
    let bins = loads.spectra[0].len();
    let mut out = Vec::with_capacity(bins);
    let mut a = vec![C64::new(0.0, 0.0); n * n];
    for l in 0..bins {
        let w = std::f64::consts::TAU * l as f64 / period_s;
        for i in 0..n * n {
            a[i] = C64::new(k[i] - w * w * m[i], w * c[i]);
        }
        let d = device.stiffness(w) * 2.0;
        a[tip * n + tip] += d;
        a[junction * n + junction] += d;
        a[tip * n + junction] -= d;
        a[junction * n + tip] -= d;
        let mut x: Vec<C64> =
            (0..n).map(|i| if i < core { loads.spectra[i][l] } else { C64::new(0.0, 0.0) }).collect();
        if rild_structures::solve_complex_in_place(&mut a, &mut x).is_err() {
            return Err(StudyError::parameter(
                "wind reference",
                w,
                "singular dynamic stiffness at this ω (rad/s)",
            ));
        }
        out.push(x);
    }
    Ok(out)
}

/// The window row of `device`'s periodic steady state under `loads`, at the loop step.
pub fn wind_response(
    outputs: &Outputs<'_>,
    loads: &WindLoads,
    dt_s: f64,
    device: Linear,
    name: &str,
) -> Result<Response, StudyError> {
    let model = outputs.model;
    let x = wind_spectra(model, loads, dt_s, device)?;
    let n = model.structure.dof_count();
    let period_s = loads.steps as f64 * dt_s;
    let mut planner = FftPlans::new();
    let inverse = planner.inverse(loads.steps);
    let m = loads.field_samples;
    let w = |l: usize| std::f64::consts::TAU * l as f64 / period_s;
    let series = |f: &dyn Fn(usize, &[C64]) -> C64| -> Vec<f64> {
        let half: Vec<C64> = x.iter().enumerate().map(|(l, xl)| f(l, xl)).collect();
        synthesize(&half, m, loads.steps, &inverse)
    };
    let disp: Vec<Vec<f64>> = (0..n).map(|d| series(&|_, xl| xl[d])).collect();
    let accel = |d: usize| series(&|l, xl| xl[d] * -(w(l) * w(l)));
    let velocity = |d: usize| series(&|l, xl| xl[d] * C64::new(0.0, w(l)));
    let (tip, junction, roof) = (model.tip_dof, model.junction_dof, model.roof_dof);
    let a_dofs = [0, 1, roof];
    let a: Vec<Vec<f64>> = a_dofs.iter().map(|&d| accel(d)).collect();
    let (v_tip, v_junction) = (velocity(tip), velocity(junction));
    let force = series(&|l, xl| device.stiffness(w(l)) * (xl[tip] - xl[junction]));
    let fixed = synthesize(&loads.spectra[model.junction_dof], m, loads.steps, &inverse);
    let mut stats = Stats::default();
    let (mut xs, mut vs, mut as_) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut floors = vec![0.0; model.floor_rows.len()];
    for k in 0..loads.steps {
        for (d, s) in disp.iter().enumerate() {
            xs[d] = s[k];
        }
        vs[tip] = v_tip[k];
        vs[junction] = v_junction[k];
        for (&d, s) in a_dofs.iter().zip(&a) {
            as_[d] = s[k];
        }
        let sample = outputs.sample(&xs, &vs, &as_, fixed[k], force[k], &mut floors);
        stats.push(&sample, dt_s);
    }
    Ok(stats.response(name, None))
}

/// Ideal RILD `g` per arm under the ground acceleration `ag` (m/s², at `dt_s`), by the toolkit's
/// frequency-domain solver, over the record.
pub fn ground_response(
    outputs: &Outputs<'_>,
    ag: &[f64],
    dt_s: f64,
    g_n_per_m: f64,
    column_n_per_m: f64,
    name: &str,
) -> Result<Response, StudyError> {
    let model = outputs.model;
    let s = &model.structure;
    let analysis = |source| StudyError::Analysis { context: "outrigger noncausal reference", source };
    let label = s.links()[model.link].label.clone();
    let rild = ElementKind::Rild { loss_factor: g_n_per_m / column_n_per_m };
    let element = Element::new(s, &label, rild).map_err(analysis)?;
    let solver = FrequencyDomainModel::new(s, &[element, element]).map_err(analysis)?;
    let n = s.dof_count();
    let (tip, junction, roof) = (model.tip_dof, model.junction_dof, model.roof_dof);
    let a_dofs = [0, 1, roof];
    let mut wanted: Vec<Output> = (0..n).map(Output::Displacement).collect();
    wanted.extend([Output::Velocity(tip), Output::Velocity(junction)]);
    wanted.extend(a_dofs.iter().map(|&d| Output::AbsoluteAcceleration(d)));
    wanted.push(Output::ElementForce(0));
    let r = solver.response(ag, dt_s, &wanted, &Padding::default()).map_err(analysis)?;
    let mut stats = Stats::default();
    let (mut xs, mut vs, mut as_) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut floors = vec![0.0; model.floor_rows.len()];
    for k in 0..ag.len() {
        for (d, x) in xs.iter_mut().enumerate() {
            *x = r[d][k];
        }
        vs[tip] = r[n][k];
        vs[junction] = r[n + 1][k];
        for (i, &d) in a_dofs.iter().enumerate() {
            as_[d] = r[n + 2 + i][k];
        }
        let sample = outputs.sample(&xs, &vs, &as_, 0.0, r[n + 5][k], &mut floors);
        stats.push(&sample, dt_s);
    }
    Ok(stats.response(name, None))
}
