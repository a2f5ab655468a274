//! The resource budget: every command computes the memory its inputs imply (samples, FFT
//! length, DOFs, runs) *before* allocating, and refuses what exceeds the budget with the
//! numbers and the limit in the message. The budget is process-wide (one value a command line
//! sets once, `--memory-budget-gib`), 4 GiB unless changed.

use std::sync::atomic::{AtomicU64, Ordering};

/// The default budget: 4 GiB, a quarter of a 16 GB workstation.
pub const DEFAULT_BYTES: u64 = 4 << 30;

/// The default work budget of one analysis step (modal self-check, per-bin solves): 10¹²
/// floating-point operations, 5–20 minutes on one core; a structure of 2000 stories asks
/// 10¹⁴ for the modal self-check alone.
pub const DEFAULT_FLOPS: u64 = 1_000_000_000_000;

static LIMIT_BYTES: AtomicU64 = AtomicU64::new(DEFAULT_BYTES);
static LIMIT_FLOPS: AtomicU64 = AtomicU64::new(DEFAULT_FLOPS);

/// Sets the process-wide work budget (floating-point operations per analysis step).
pub fn set_limit_flops(flops: u64) {
    LIMIT_FLOPS.store(flops, Ordering::Relaxed);
}

/// Refuses an analysis step estimated at more than the work budget.
#[allow(
    clippy::cast_precision_loss,
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    reason = "estimates"
)]
pub fn check_work(flops: f64, what: impl FnOnce() -> String) -> Result<(), WorkExceeded> {
    let limit_flops = LIMIT_FLOPS.load(Ordering::Relaxed);
    if !(flops <= limit_flops as f64) {
        return Err(WorkExceeded { what: what(), flops, limit_flops });
    }
    Ok(())
}

/// An input would need more computation than the work budget allows.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error(
    "{what} takes about {flops:.2e} floating-point operations, above the work budget of {limit_flops:.1e} (raise it with --work-budget-gflop, or change the input)"
)]
pub struct WorkExceeded {
    /// What would be computed, with the numbers that size it.
    pub what: String,
    /// The estimate.
    pub flops: f64,
    /// The budget in force.
    pub limit_flops: u64,
}

/// Sets the process-wide budget (bytes).
pub fn set_limit_bytes(bytes: u64) {
    LIMIT_BYTES.store(bytes, Ordering::Relaxed);
}

/// The process-wide budget (bytes).
pub fn limit_bytes() -> u64 {
    LIMIT_BYTES.load(Ordering::Relaxed)
}

/// An input would need more memory than the budget allows.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error(
    "{what} needs {} GiB, above the memory budget of {} GiB (raise it with --memory-budget-gib, or change the input)",
    gib(*.bytes),
    gib(u128::from(*.limit_bytes))
)]
pub struct BudgetExceeded {
    /// What would be allocated, with the numbers that size it.
    pub what: String,
    /// Bytes it would take (saturated, so an overflowing product still reports).
    pub bytes: u128,
    /// The budget in force.
    pub limit_bytes: u64,
}

#[allow(clippy::cast_precision_loss, reason = "a size printed to 3 significant digits")]
fn gib(bytes: u128) -> String {
    let g = bytes as f64 / f64::from(1u32 << 30);
    if g >= 1e4 { format!("{g:.3e}") } else { format!("{g:.3}") }
}

/// Refuses `bytes` above the budget; `what` says what it is and what sized it.
pub fn check(bytes: u128, what: impl FnOnce() -> String) -> Result<(), BudgetExceeded> {
    let limit_bytes = limit_bytes();
    if bytes > u128::from(limit_bytes) {
        return Err(BudgetExceeded { what: what(), bytes, limit_bytes });
    }
    Ok(())
}

/// Bytes of `count` values of `T` (saturating).
pub fn bytes_of<T>(count: u128) -> u128 {
    count.saturating_mul(std::mem::size_of::<T>() as u128)
}

/// The sample count `span_s / dt_s + 1`, saturated to `u128::MAX` when not finite, for sizing
/// before the `as usize` conversion that would otherwise wrap or saturate silently.
#[allow(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    reason = "checked finite and in range first"
)]
pub fn samples_for(span_s: f64, dt_s: f64) -> u128 {
    let n = span_s / dt_s;
    if n.is_finite() && (0.0..3.4e38).contains(&n) { (n + 1e-9).floor() as u128 + 1 } else { u128::MAX }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_above_the_limit_and_names_the_numbers() {
        assert!(check(u128::from(DEFAULT_BYTES), || "x".into()).is_ok());
        let err =
            check(u128::from(DEFAULT_BYTES) + 1, || "a record of 536870913 samples".into()).unwrap_err();
        assert_eq!(err.limit_bytes, DEFAULT_BYTES);
        let text = err.to_string();
        assert!(text.contains("536870913 samples") && text.contains("4.000 GiB"), "{text}");
        assert_eq!(samples_for(1.0, 1e-300), u128::MAX);
        assert_eq!(samples_for(40.0, 0.01), 4001);
        assert_eq!(bytes_of::<f64>(u128::MAX), u128::MAX);
    }
}
