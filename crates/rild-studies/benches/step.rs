//! ns per step of the full base-isolated hybrid-simulation loop: 6-DOF building by ZOH,
//! 200 kN MR damper, servo actuator with delay, adaptive compensator, adaptive CFB (V-D),
//! over-driven tracking law, four sensors and the recorder.

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use rild_dsp::Process as _;
use rild_rths::fixed_step::FixedStepLoop as _;
use rild_structures::Structure;
use rild_studies::base_isolated::{self, ControllerName};

fn step(c: &mut Criterion) {
    let config = base_isolated::read_config(&base_isolated::default_config_path()).unwrap();
    let structure = Structure::load(&config.structure).unwrap();
    let ag = base_isolated::load_ground_motion("kobe-jma-ns", 0.3, config.dt_s).unwrap();
    // Time 4096 steps from the strong-motion part (8–10 s), after the controller has warmed up.
    let start = (8.0 / config.dt_s) as usize;
    let chunk = &ag[start..start + 4096];
    for name in [ControllerName::Cfb, ControllerName::AdaptiveVd, ControllerName::AdaptiveAd] {
        c.bench_function(&format!("base-isolated step, {}", name.as_str()), |b| {
            b.iter_batched_ref(
                || {
                    let mut sim =
                        base_isolated::build_loop(&config, &structure, name, start + chunk.len()).unwrap();
                    sim.run(&ag[..start], |_| {});
                    sim
                },
                |sim| {
                    for a in chunk {
                        std::hint::black_box(sim.process(*a));
                    }
                },
                BatchSize::LargeInput,
            );
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = step
}
criterion_main!(benches);
