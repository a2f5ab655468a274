//! The counting allocator of the zero-allocation test binaries. Each binary runs without
//! libtest (`harness = false`), because the count is process-wide and libtest's own threads
//! allocate while a test runs; `stats_alloc` wraps the system allocator and counts every call,
//! without `unsafe` here.

use std::alloc::System;

use stats_alloc::{INSTRUMENTED_SYSTEM, Region, StatsAlloc};

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

/// The binary's `main`: runs `test` and prints a libtest-style line. faer's factorisations
/// start rayon's global pool while integrators are built, and its workers' start-up would be
/// counted from their own threads; the loops never use them, so faer is kept sequential.
pub fn run_test(name: &str, test: fn()) {
    faer::set_global_parallelism(faer::Par::Seq);
    test();
    println!("test {name} ... ok");
}

/// Runs `f` and asserts that it allocated, reallocated and freed nothing; returns its result.
pub fn assert_allocation_free<R>(label: &str, f: impl FnOnce() -> R) -> R {
    let region = Region::new(GLOBAL);
    let result = f();
    let stats = region.change();
    assert_eq!(
        (stats.allocations, stats.reallocations, stats.deallocations),
        (0, 0, 0),
        "{label}: the loop touched the heap: {stats:?}"
    );
    result
}
