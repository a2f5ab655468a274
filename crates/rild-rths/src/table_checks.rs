//! The shake-table loop's own limits and the interlocks of its signals ([`crate::shake_table`]), checked after
//! every step before those of its structures ([`crate::controlled`]): one block of the loop's
//! [`CheckList`](crate::interlock::CheckList).

use rild_devices::{PlantOutput, Status};

use crate::interlock::{Checks, Limit};

/// Table limits (magnitudes; `f64::INFINITY` is off).
#[derive(Clone, Copy, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct TableLimits {
    /// Table stroke (m).
    pub stroke_m: f64,
    /// Table velocity (m/s).
    pub velocity_m_per_s: f64,
    /// Table acceleration (m/s²).
    pub acceleration_m_per_s2: f64,
}

impl TableLimits {
    /// Every limit off.
    pub const OFF: Self = Self {
        stroke_m: f64::INFINITY,
        velocity_m_per_s: f64::INFINITY,
        acceleration_m_per_s2: f64::INFINITY,
    };
}

/// What the shake-table loop checks of the table after one step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct TableSignals {
    /// Ground acceleration of the record (m/s²).
    pub ground_m_per_s2: f64,
    /// The table's target acceleration (m/s²).
    pub target_m_per_s2: f64,
    /// The table's transfer command.
    pub command: f64,
    /// The specimen's base shear (N).
    pub base_shear_n: f64,
    /// The table's motion.
    pub table: PlantOutput,
    /// The table model's range flags.
    pub status: Status,
}

impl TableSignals {
    /// The values (non-finite signals, then the table's stroke, velocity and acceleration),
    /// then the table model's flags, in the loop's order.
    #[inline]
    pub(crate) fn checks(&self, l: &TableLimits) -> Checks<7, 4> {
        let (table, status, finite) = (&self.table, &self.status, f64::INFINITY);
        Checks {
            values: [
                (Limit::NonFinite, "ground acceleration", self.ground_m_per_s2, finite),
                (Limit::NonFinite, "table target acceleration", self.target_m_per_s2, finite),
                (Limit::NonFinite, "table command", self.command, finite),
                (Limit::NonFinite, "base shear", self.base_shear_n, finite),
                (Limit::TableStroke, "table displacement", table.displacement_m, l.stroke_m),
                (Limit::TableVelocity, "table velocity", table.velocity_m_per_s, l.velocity_m_per_s),
                (
                    Limit::TableAcceleration,
                    "table acceleration",
                    table.acceleration_m_per_s2,
                    l.acceleration_m_per_s2,
                ),
            ],
            flags: [
                (status.non_finite_input, Limit::NonFinite, "table model input flag", f64::NAN),
                (status.stroke_exceeded, Limit::TableStroke, "table model stroke flag", table.displacement_m),
                (
                    status.velocity_exceeded,
                    Limit::TableVelocity,
                    "table model velocity flag",
                    table.velocity_m_per_s,
                ),
                (status.force_exceeded, Limit::ActuatorForce, "table model force flag", self.base_shear_n),
            ],
        }
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;
    use crate::interlock::{CheckList, Limits, Trip};
    use crate::test_values::{key, limit, status, value};

    /// The `or_else` chain this list replaced, kept as the reference for the order and the
    /// messages of its trips.
    fn chain(s: &TableSignals, l: &TableLimits, t: f64) -> Option<Trip> {
        let flag = |raised: bool, limit: Limit, signal: &'static str, value: f64| {
            raised.then_some(Trip { limit, signal, value, threshold: f64::NAN, time_s: t })
        };
        let finite = |signal: &'static str, value: f64| {
            Limits::check(Limit::NonFinite, signal, value, f64::INFINITY, t)
        };
        let (table, status) = (&s.table, &s.status);
        finite("ground acceleration", s.ground_m_per_s2)
            .or_else(|| finite("table target acceleration", s.target_m_per_s2))
            .or_else(|| finite("table command", s.command))
            .or_else(|| finite("base shear", s.base_shear_n))
            .or_else(|| {
                Limits::check(Limit::TableStroke, "table displacement", table.displacement_m, l.stroke_m, t)
            })
            .or_else(|| {
                Limits::check(
                    Limit::TableVelocity,
                    "table velocity",
                    table.velocity_m_per_s,
                    l.velocity_m_per_s,
                    t,
                )
            })
            .or_else(|| {
                let a = table.acceleration_m_per_s2;
                Limits::check(Limit::TableAcceleration, "table acceleration", a, l.acceleration_m_per_s2, t)
            })
            .or_else(|| flag(status.non_finite_input, Limit::NonFinite, "table model input flag", f64::NAN))
            .or_else(|| {
                flag(
                    status.stroke_exceeded,
                    Limit::TableStroke,
                    "table model stroke flag",
                    table.displacement_m,
                )
            })
            .or_else(|| {
                flag(
                    status.velocity_exceeded,
                    Limit::TableVelocity,
                    "table model velocity flag",
                    table.velocity_m_per_s,
                )
            })
            .or_else(|| {
                flag(status.force_exceeded, Limit::ActuatorForce, "table model force flag", s.base_shear_n)
            })
    }

    fn signals() -> impl Strategy<Value = TableSignals> {
        (prop::array::uniform7(value()), status()).prop_map(|(v, status)| TableSignals {
            ground_m_per_s2: v[0],
            target_m_per_s2: v[1],
            command: v[2],
            base_shear_n: v[3],
            table: PlantOutput { displacement_m: v[4], velocity_m_per_s: v[5], acceleration_m_per_s2: v[6] },
            status,
        })
    }

    fn limits() -> impl Strategy<Value = TableLimits> {
        prop::array::uniform3(limit()).prop_map(|l| TableLimits {
            stroke_m: l[0],
            velocity_m_per_s: l[1],
            acceleration_m_per_s2: l[2],
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(4096))]

        /// The comparison pass agrees with the naming one, and the list trips as the chain it
        /// replaced did: same limit, signal, value and threshold.
        #[test]
        fn the_pass_the_list_and_the_chain_agree(s in signals(), l in limits()) {
            let list = s.checks(&l);
            prop_assert_eq!(list.within(), list.named_trip(1.0).is_none());
            prop_assert_eq!(key(list.first_trip(1.0)), key(list.named_trip(1.0)));
            prop_assert_eq!(key(list.first_trip(1.0)), key(chain(&s, &l, 1.0)));
        }
    }
}
