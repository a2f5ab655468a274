//! Strategies the interlock lists' property tests share: values around the limits they draw,
//! the non-finite ones, and models' flags.

use proptest::prelude::*;
use rild_devices::Status;

use crate::interlock::{Limit, Limits, Trip};

/// Values around the limits of [`limit`], and the non-finite ones.
pub(crate) fn value() -> impl Strategy<Value = f64> {
    prop::sample::select(vec![
        0.0,
        -0.05,
        0.099,
        -0.1,
        0.1,
        0.1000001,
        -2.5,
        3.0,
        1e6,
        -1e300,
        f64::MAX,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ])
}

/// Limits, `∞` (off) among them.
pub(crate) fn limit() -> impl Strategy<Value = f64> {
    prop::sample::select(vec![0.1, 2.5, 1e6, f64::MAX, f64::INFINITY])
}

/// The loops' limits, each drawn from [`limit`].
pub(crate) fn limits() -> impl Strategy<Value = Limits> {
    prop::array::uniform5(limit()).prop_map(|l| Limits {
        actuator_stroke_m: l[0],
        actuator_velocity_m_per_s: l[1],
        actuator_force_n: l[2],
        specimen_stroke_m: l[3],
        divergence_m: l[4],
    })
}

/// Any combination of a model's flags.
pub(crate) fn status() -> impl Strategy<Value = Status> {
    prop::array::uniform5(any::<bool>()).prop_map(|[a, b, c, d, e]| Status {
        stroke_exceeded: a,
        velocity_exceeded: b,
        force_exceeded: c,
        command_out_of_range: d,
        non_finite_input: e,
    })
}

/// A trip as comparable bits (a trip on a NaN value is not equal to itself).
pub(crate) fn key(t: Option<Trip>) -> Option<(Limit, &'static str, u64, u64, u64)> {
    t.map(|t| (t.limit, t.signal, t.value.to_bits(), t.threshold.to_bits(), t.time_s.to_bits()))
}
