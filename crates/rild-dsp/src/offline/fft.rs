//! FFT plans in `f64` behind non-generic functions, for the workspace's other crates.
//!
//! rustfft's planner is generic code, so in an optimised build every crate that calls it
//! compiles its own copy of every algorithm (about 1 200 functions, some 30 s of CPU on the
//! 2-core CI host): rild-dsp, rild-structures (through realfft's planner) and rild-studies each
//! did, two of them on the release build's critical path. Planned here, callers get trait
//! objects and compile none of it. These are the same planners, so the plans, and every
//! transform's bits, are what the callers' own planners made.

use std::sync::Arc;

use realfft::RealFftPlanner;
pub use realfft::{ComplexToReal, RealToComplex};
pub use rustfft::Fft;
use rustfft::FftPlanner;

/// Complex FFT plans: rustfft's planner, which reuses what it has already planned.
pub struct FftPlans(FftPlanner<f64>);

impl FftPlans {
    /// An empty planner.
    pub fn new() -> Self {
        Self(FftPlanner::new())
    }

    /// The forward (unnormalised) transform of `len` points.
    pub fn forward(&mut self, len: usize) -> Arc<dyn Fft<f64>> {
        self.0.plan_fft_forward(len)
    }

    /// The inverse (unnormalised) transform of `len` points.
    pub fn inverse(&mut self, len: usize) -> Arc<dyn Fft<f64>> {
        self.0.plan_fft_inverse(len)
    }
}

impl Default for FftPlans {
    fn default() -> Self {
        Self::new()
    }
}

/// Real-input FFT plans: realfft's planner (`len / 2 + 1` complex bins).
pub struct RealFftPlans(RealFftPlanner<f64>);

impl RealFftPlans {
    /// An empty planner.
    pub fn new() -> Self {
        Self(RealFftPlanner::new())
    }

    /// Real samples to their `len / 2 + 1` bins, unnormalised.
    pub fn forward(&mut self, len: usize) -> Arc<dyn RealToComplex<f64>> {
        self.0.plan_fft_forward(len)
    }

    /// `len / 2 + 1` bins to `len` real samples, unnormalised.
    pub fn inverse(&mut self, len: usize) -> Arc<dyn ComplexToReal<f64>> {
        self.0.plan_fft_inverse(len)
    }
}

impl Default for RealFftPlans {
    fn default() -> Self {
        Self::new()
    }
}
