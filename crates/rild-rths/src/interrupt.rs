//! A process-wide stop request (set from a SIGINT/SIGTERM handler, which must not do more than
//! store a flag): [`crate::fixed_step::FixedStepLoop::run`] reads it at every step boundary and
//! ends the run as an interlock would, every sample up to there kept, with a
//! [`crate::interlock::Limit::Interrupted`] trip.

use std::sync::atomic::{AtomicBool, Ordering};

static REQUESTED: AtomicBool = AtomicBool::new(false);

/// Asks every running loop to stop at its next step boundary.
pub fn request() {
    REQUESTED.store(true, Ordering::Relaxed);
}

/// Whether a stop was requested.
#[inline]
pub fn requested() -> bool {
    REQUESTED.load(Ordering::Relaxed)
}

/// Withdraws the request (tests, or a front end that resumes).
pub fn clear() {
    REQUESTED.store(false, Ordering::Relaxed);
}
