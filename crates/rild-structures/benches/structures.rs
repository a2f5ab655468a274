//! Criterion benches: the 15-DOF noncausal solve and ns per step of each integrator.
//!
//! Run: `cargo bench -p rild-structures --bench structures -- --warm-up-time 1 --measurement-time 2`

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use rild_dsp::Process;
use rild_structures::{
    Element, ElementKind, ForceInput, FrequencyDomainModel, IntegratorConfig, Output, Padding, Scheme,
    StepInput, Structure,
};

/// 300 s at 2000 Hz of a deterministic broadband signal (sum of incommensurate sines under
/// an envelope); the solve time does not depend on the values.
fn record(len: usize, dt: f64) -> Vec<f64> {
    (0..len)
        .map(|i| {
            let t = i as f64 * dt;
            let env = (t / 20.0).min(1.0) * (-(t - 150.0).max(0.0) / 40.0).exp();
            env * ((1.3 * t).sin() + 0.7 * (5.1 * t).sin() + 0.4 * (17.9 * t).sin())
        })
        .collect()
}

fn noncausal_15dof(c: &mut Criterion) {
    let s = Structure::load("inter-story-isolated-14story").unwrap();
    let rild = Element::new(&s, "10", ElementKind::Rild { loss_factor: 0.6 }).unwrap();
    let dt = 0.0005;
    let ag = record(600_000, dt);
    let n = s.dof_count();
    let outputs: Vec<Output> =
        (0..n).map(Output::Displacement).chain((0..n).map(Output::AbsoluteAcceleration)).collect();
    let mut group = c.benchmark_group("noncausal");
    group.sample_size(10);
    group.bench_function("15dof_300s_2khz_disp_and_abs_accel", |b| {
        b.iter(|| {
            let model = FrequencyDomainModel::new(&s, &[rild]).unwrap();
            model.response(&ag, dt, &outputs, &Padding::default()).unwrap()
        });
    });
    group.finish();
}

/// Steps of precomputed input the step benches cycle through (a power of two: see the mask).
const INPUT_CYCLE: usize = 4096;

/// ns per `process` call: one ground acceleration and one device force across the isolation
/// story, at 2 kHz.
fn integrator_steps(c: &mut Criterion) {
    let mut group = c.benchmark_group("step");
    for (name, story, schemes) in [
        ("base-isolated-5story", "0", &[Scheme::Zoh][..]),
        ("inter-story-isolated-14story", "10", &[Scheme::Zoh, Scheme::Cr, Scheme::Rk4, Scheme::Newmark][..]),
    ] {
        let s = Structure::load(name).unwrap();
        let link = s.link_index(story).unwrap();
        for &scheme in schemes {
            let cfg = IntegratorConfig {
                scheme,
                dt_s: 0.0005,
                forces: vec![ForceInput::Link(link)],
                elements: vec![],
            };
            let mut integ = cfg.build(&s).unwrap();
            // The inputs of one 2 s cycle, computed before timing, so that the bench times the
            // step and not libm's `sin` and `cos`.
            let inputs: Vec<(f64, [f64; 1])> = (1..=INPUT_CYCLE as u32)
                .map(|k| {
                    let t = f64::from(k) * 0.0005;
                    (t.sin(), [1e3 * t.cos()])
                })
                .collect();
            let mut k = 0;
            group.bench_function(format!("{scheme:?}_{}dof", s.dof_count()), |b| {
                b.iter(|| {
                    // A mask, not `%`, so that no division is timed with the step.
                    let (ag, force) = &inputs[k & (INPUT_CYCLE - 1)];
                    k += 1;
                    integ.process(StepInput {
                        ground_acceleration_m_per_s2: black_box(*ag),
                        forces_n: black_box(force),
                    });
                    black_box(integ.displacement_m()[0])
                });
            });
        }
    }
    group.finish();
}

criterion_group!(benches, noncausal_15dof, integrator_steps);
criterion_main!(benches);
