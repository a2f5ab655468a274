//! The RTHS benchmark's loop allocates nothing after construction either: every controller
//! of `cargo xtask rths benchmark`, noise and converters on, on the benchmark's plant. (A
//! separate test binary from `zero_allocation.rs`: the counting allocator is process-wide,
//! so a test running in parallel would spoil the counts.)

use std::alloc::System;

use stats_alloc::{INSTRUMENTED_SYSTEM, Region, StatsAlloc};

use rild_devices::BenchmarkPlantConfig;
use rild_rths::fixed_step::{FixedStepLoop, Outcome};
use rild_studies::benchmark::ControllerKind;
use rild_studies::benchmark::cases::{BuildingCase, el_centro};
use rild_studies::benchmark::problem::Problem;
use rild_studies::benchmark::simulation::{BenchmarkLoop, DT_S, EL_CENTRO_SCALE, LoopSettings};

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

/// Runs without libtest (`harness = false` in Cargo.toml), so no other thread of the test
/// runner allocates while the loop runs.
fn main() {
    the_benchmark_loop_allocates_nothing_after_construction();
    println!("test the_benchmark_loop_allocates_nothing_after_construction ... ok");
}

fn the_benchmark_loop_allocates_nothing_after_construction() {
    // faer's factorisations start rayon's global pool while the integrators are built; its
    // workers allocate on their own threads and would be counted. Keep faer sequential.
    faer::set_global_parallelism(faer::Par::Seq);
    let case = BuildingCase::standard().unwrap().remove(0);
    let problem = Problem::new(case, &el_centro().unwrap(), EL_CENTRO_SCALE, Some(8.0)).unwrap();
    for kind in ControllerKind::ALL {
        let controller = kind.build(DT_S).unwrap();
        let mut sim = BenchmarkLoop::new(
            &problem,
            &BenchmarkPlantConfig::default(),
            controller,
            LoopSettings::default(),
        )
        .unwrap();
        let region = Region::new(GLOBAL);
        let outcome = sim.run(&problem.ground_m_per_s2, |_| {});
        let stats = region.change();
        assert_eq!(
            (stats.allocations, stats.reallocations, stats.deallocations),
            (0, 0, 0),
            "{}: the loop touched the heap: {stats:?}",
            kind.name()
        );
        // The loop ran: all samples, or (for a controller the noisy plant destabilises) up to
        // a clean interlock stop.
        let tripped = matches!(outcome, Outcome::Stopped(_));
        assert!(tripped || sim.steps() == problem.len(), "{}: {} steps", kind.name(), sim.steps());
        assert_eq!(sim.recorder().len(), sim.steps() + usize::from(tripped), "{}", kind.name());
    }
}
