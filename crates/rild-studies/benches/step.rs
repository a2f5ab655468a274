//! ns per step of the full base-isolated hybrid-simulation loop: 6-DOF building by ZOH,
//! 200 kN MR damper, servo actuator with delay, adaptive compensator, adaptive CFB (V-D),
//! over-driven tracking law, four sensors and the recorder; and two such loops interleaved.

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use rild_dsp::Process as _;
use rild_rths::fixed_step::FixedStepLoop as _;
use rild_studies::actuator::{self, ActuatorRthsConfig};
use rild_studies::base_isolated::BaseIsolated;
use rild_studies::config::{ControllerSpec, read_scenario};
use rild_studies::runner::{Study as _, load_ground_motion};

fn step(c: &mut Criterion) {
    let config: ActuatorRthsConfig = read_scenario(&BaseIsolated::default_scenario()).unwrap();
    let prepared = actuator::prepare(&config).unwrap();
    let ag = load_ground_motion("kobe-jma-ns", 0.3, config.dt_s).unwrap();
    // Time 4096 steps from the strong-motion part (8–10 s), after the controller has warmed up.
    let start = (8.0 / config.dt_s) as usize;
    let chunk = &ag[start..start + 4096];
    for name in [ControllerSpec::Cfb, ControllerSpec::AdaptiveVd, ControllerSpec::AdaptiveAd] {
        c.bench_function(&format!("base-isolated step, {}", name.name()), |b| {
            b.iter_batched_ref(
                || {
                    let mut sim =
                        actuator::build_loop(&config, &prepared, &name, start + chunk.len()).unwrap();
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
    // Two independent loops stepped alternately on one thread. Were a step bound by its chain
    // of dependent operations, the core would overlap the two and the pair would cost less
    // than twice one loop; about twice means the step is bound by the work it issues, and
    // fewer instructions is what makes it faster.
    let name = ControllerSpec::AdaptiveVd;
    c.bench_function("base-isolated step, adaptive-vd, two loops interleaved", |b| {
        b.iter_batched_ref(
            || {
                let mut pair = [(); 2]
                    .map(|()| actuator::build_loop(&config, &prepared, &name, start + chunk.len()).unwrap());
                for sim in &mut pair {
                    sim.run(&ag[..start], |_| {});
                }
                pair
            },
            |[first, second]| {
                for a in chunk {
                    std::hint::black_box(first.process(*a));
                    std::hint::black_box(second.process(*a));
                }
            },
            BatchSize::LargeInput,
        );
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = step
}
criterion_main!(benches);
