//! ns per step of the full base-isolated hybrid-simulation loop: 6-DOF building by ZOH,
//! 200 kN MR damper, servo actuator with delay, adaptive compensator, adaptive CFB (V-D),
//! over-driven tracking law, four sensors and the recorder; two such loops interleaved; and the
//! loop with the building replayed from a recording of its targets.

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use rild_dsp::Process;
use rild_rths::fixed_step::FixedStepLoop as _;
use rild_rths::hybrid::{InterfaceTarget, NumericalSubstructure, SubstructureInput};
use rild_rths::substructure::LinearSubstructure;
use rild_studies::actuator::{self, ActuatorRthsConfig};
use rild_studies::base_isolated::BaseIsolated;
use rild_studies::case::Prepared;
use rild_studies::config::ControllerSpec;
use rild_study_kit::records::load_ground_motion;
use rild_study_kit::{Study as _, read_scenario};

fn step(c: &mut Criterion) {
    let config: ActuatorRthsConfig = read_scenario(&BaseIsolated::default_scenario()).unwrap();
    let prepared = actuator::prepare(&config).unwrap();
    let ag = load_ground_motion("kobe-jma-ns", 0.3, config.dt_s).unwrap();
    // Time 4096 steps from the strong-motion part (8–10 s), after the controller has warmed up.
    let start = (8.0 / config.dt_s) as usize;
    let chunk = &ag[start..start + 4096];
    for name in [ControllerSpec::Cfb, ControllerSpec::AdaptiveVd, ControllerSpec::AdaptiveAd] {
        time_steps(
            c,
            &format!("base-isolated step, {}", name.name()),
            || actuator::build_loop(&config, &prepared, &name, start + chunk.len()).unwrap(),
            &ag[..start],
            chunk,
        );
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
    // The same loop with the building replaced by a recording of its interface targets: what
    // the step costs outside the substructure, the floor that no faster substructure can
    // go below.
    let tape = captured_targets(&config, &prepared, &name, &ag[..start + chunk.len()]);
    time_steps(
        c,
        "base-isolated step, adaptive-vd, building replayed from a recording",
        || replayed_loop(&config, &prepared, &name, &tape),
        &ag[..start],
        chunk,
    );
}

/// Times the steps of `chunk` on a loop from `build`, warmed up over `warm_up` outside the
/// timing.
fn time_steps<N: NumericalSubstructure>(
    c: &mut Criterion,
    label: &str,
    build: impl Fn() -> actuator::SpecimenLoop<N>,
    warm_up: &[f64],
    chunk: &[f64],
) {
    c.bench_function(label, |b| {
        b.iter_batched_ref(
            || {
                let mut sim = build();
                sim.run(warm_up, |_| {});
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

/// The building's loop, keeping every interface target it computes.
struct Capturing {
    inner: LinearSubstructure,
    targets: Vec<InterfaceTarget>,
}

impl Process<SubstructureInput, InterfaceTarget> for Capturing {
    fn process(&mut self, input: SubstructureInput) -> InterfaceTarget {
        let target = self.inner.process(input);
        self.targets.push(target);
        target
    }
}

impl NumericalSubstructure for Capturing {
    fn dof_count(&self) -> usize {
        self.inner.dof_count()
    }
    fn displacements_m(&self) -> &[f64] {
        self.inner.displacements_m()
    }
    fn absolute_accelerations_m_per_s2(&self) -> &[f64] {
        self.inner.absolute_accelerations_m_per_s2()
    }
    fn velocities_m_per_s(&self) -> &[f64] {
        self.inner.velocities_m_per_s()
    }
}

/// A substructure that returns recorded targets in order and computes nothing; its DOFs
/// read zero.
struct Replayed<'a> {
    targets: &'a [InterfaceTarget],
    next: usize,
    zeros: Vec<f64>,
}

impl Process<SubstructureInput, InterfaceTarget> for Replayed<'_> {
    fn process(&mut self, _input: SubstructureInput) -> InterfaceTarget {
        let target = self.targets.get(self.next).copied().unwrap_or_default();
        self.next += 1;
        target
    }
}

impl NumericalSubstructure for Replayed<'_> {
    fn dof_count(&self) -> usize {
        self.zeros.len()
    }
    fn displacements_m(&self) -> &[f64] {
        &self.zeros
    }
    fn absolute_accelerations_m_per_s2(&self) -> &[f64] {
        &self.zeros
    }
    fn velocities_m_per_s(&self) -> &[f64] {
        &self.zeros
    }
}

fn replayed_loop<'a>(
    config: &ActuatorRthsConfig,
    prepared: &Prepared,
    name: &ControllerSpec,
    tape: &'a [InterfaceTarget],
) -> actuator::SpecimenLoop<Replayed<'a>> {
    let s = &prepared.structure;
    let replayed = Replayed { targets: tape, next: 0, zeros: vec![0.0; s.dof_count()] };
    actuator::build_specimen_loop(config, prepared, name, replayed, s.dof_labels(), tape.len()).unwrap()
}

/// The targets of a normal run over `ag`; panics unless a replay of them gives the specimen
/// side bit-identical signals (the timing would otherwise be of a different run).
fn captured_targets(
    config: &ActuatorRthsConfig,
    prepared: &Prepared,
    name: &ControllerSpec,
    ag: &[f64],
) -> Vec<InterfaceTarget> {
    let s = &prepared.structure;
    let inner = actuator::build_substructure(config, prepared).unwrap();
    let capturing = Capturing { inner, targets: Vec::with_capacity(ag.len()) };
    let mut sim =
        actuator::build_specimen_loop(config, prepared, name, capturing, s.dof_labels(), ag.len()).unwrap();
    sim.run(ag, |_| {});
    // The loop's own signals (time, ground motion, target, commands, forces, current, probe).
    let signals = |r: &rild_rths::recorder::Recorder| -> Vec<u64> {
        r.columns().take(12).flatten().map(f64::to_bits).collect()
    };
    let reference = signals(sim.recorder());
    let tape = sim.components().substructure.targets.clone();
    let mut replay = replayed_loop(config, prepared, name, &tape);
    replay.run(ag, |_| {});
    assert!(signals(replay.recorder()) == reference, "the replayed run departs from the normal one");
    tape
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = step
}
criterion_main!(benches);
