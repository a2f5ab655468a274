//! The interlocks of the actuator loop ([`crate::hybrid`]), checked after every step: one
//! ordered [`CheckList`](crate::interlock::CheckList), whose first pass only compares (nearly
//! every step trips nothing) and whose second names the first trip when the first pass fails.

use rild_devices::Status;

use crate::interlock::{CheckList as _, Checks, FlagCheck, Lazy, Limit, Limits, Trip, ValueCheck};

/// What the actuator loop checks after one step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct StepSignals {
    /// Displacement, velocity, acceleration and force sensor readings.
    pub readings: [f64; 4],
    /// The compensator's actuator command (m).
    pub actuator_command_m: f64,
    /// The tracking law's device command.
    pub device_command: f64,
    /// Specimen force (N).
    pub specimen_force_n: f64,
    /// Largest `|x|` over the substructure's DOFs (NaN if any of them is NaN).
    pub substructure_displacement_m: f64,
    /// Target interface displacement (m).
    pub target_displacement_m: f64,
    /// Actuator (and specimen) displacement (m).
    pub actuator_displacement_m: f64,
    /// Actuator velocity (m/s).
    pub actuator_velocity_m_per_s: f64,
    /// The plant's range flags.
    pub plant: Status,
    /// The specimen's range flags.
    pub specimen: Status,
}

impl StepSignals {
    /// The first trip in the loop's order, or `None`.
    #[inline]
    pub(crate) fn first_trip(&self, l: &Limits, t: f64) -> Option<Trip> {
        Lazy(|| self.checks(l)).first_trip(t)
    }

    /// The loop's list: the values, then the plant's and specimen's flags.
    #[inline]
    fn checks(&self, l: &Limits) -> Checks<13, 4> {
        Checks { values: self.value_checks(l), flags: self.flag_checks() }
    }

    /// The values and their limits, in the loop's order (`∞`: only non-finite trips).
    #[inline]
    fn value_checks(&self, l: &Limits) -> [ValueCheck; 13] {
        let [x, v, a, f] = self.readings;
        let finite = f64::INFINITY;
        // A non-finite reading stops the run at the step it is read, naming the sensor: the
        // controller and the tracking law clip their inputs, and `max`/`clamp` would turn a
        // NaN velocity into a plausible current instead of an error.
        [
            (Limit::NonFinite, "displacement sensor reading", x, finite),
            (Limit::NonFinite, "velocity sensor reading", v, finite),
            (Limit::NonFinite, "acceleration sensor reading", a, finite),
            (Limit::NonFinite, "force sensor reading", f, finite),
            (Limit::NonFinite, "actuator command", self.actuator_command_m, finite),
            (Limit::NonFinite, "device command", self.device_command, finite),
            (Limit::NonFinite, "specimen force", self.specimen_force_n, finite),
            (
                Limit::Divergence,
                "numerical substructure displacement",
                self.substructure_displacement_m,
                l.divergence_m,
            ),
            (Limit::Divergence, "target displacement", self.target_displacement_m, l.divergence_m),
            (
                Limit::ActuatorStroke,
                "actuator displacement",
                self.actuator_displacement_m,
                l.actuator_stroke_m,
            ),
            (
                Limit::ActuatorVelocity,
                "actuator velocity",
                self.actuator_velocity_m_per_s,
                l.actuator_velocity_m_per_s,
            ),
            (Limit::ActuatorForce, "specimen force on actuator", self.specimen_force_n, l.actuator_force_n),
            (
                Limit::SpecimenStroke,
                "specimen displacement",
                self.actuator_displacement_m,
                l.specimen_stroke_m,
            ),
        ]
    }

    /// The plant's and specimen's flags, in the loop's order, after the values.
    #[inline]
    fn flag_checks(&self) -> [FlagCheck; 4] {
        let (p, s) = (&self.plant, &self.specimen);
        [
            (
                p.stroke_exceeded,
                Limit::ActuatorStroke,
                "actuator model stroke flag",
                self.actuator_displacement_m,
            ),
            (
                p.velocity_exceeded,
                Limit::ActuatorVelocity,
                "actuator model velocity flag",
                self.actuator_velocity_m_per_s,
            ),
            (
                p.force_exceeded,
                Limit::ActuatorForce,
                // The flag is the piston force reaching the model's capacity; that force
                // is internal to the plant, so the value shown is what the actuator carries.
                "actuator model: piston force at its capacity; value is the specimen force on the actuator",
                self.specimen_force_n,
            ),
            (
                s.stroke_exceeded,
                Limit::SpecimenStroke,
                "specimen model stroke flag",
                self.actuator_displacement_m,
            ),
        ]
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;
    use crate::interlock::CheckList;
    use crate::test_values::{key, limits, status, value};

    fn signals() -> impl Strategy<Value = StepSignals> {
        (prop::array::uniform11(value()), status(), status()).prop_map(|(v, plant, specimen)| StepSignals {
            readings: [v[0], v[1], v[2], v[3]],
            actuator_command_m: v[4],
            device_command: v[5],
            specimen_force_n: v[6],
            substructure_displacement_m: v[7],
            target_displacement_m: v[8],
            actuator_displacement_m: v[9],
            actuator_velocity_m_per_s: v[10],
            plant,
            specimen,
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(4096))]

        /// The comparison-only pass agrees with the naming one on every step: the naming pass
        /// finds a trip exactly when the comparison fails (`Limits::passes` against
        /// `Limits::check`, and the flags), so `first_trip` is the naming pass's answer.
        #[test]
        fn the_pass_and_the_chain_agree(s in signals(), l in limits()) {
            let list = s.checks(&l);
            prop_assert_eq!(list.within(), list.named_trip(1.0).is_none());
            prop_assert_eq!(key(s.first_trip(&l, 1.0)), key(list.named_trip(1.0)));
        }
    }

    #[test]
    fn an_infinite_value_trips_with_the_limits_off() {
        let s = StepSignals { actuator_velocity_m_per_s: f64::INFINITY, ..StepSignals::default() };
        let trip = s.first_trip(&Limits::OFF, 2.0).unwrap();
        assert_eq!((trip.limit, trip.signal), (Limit::NonFinite, "actuator velocity"));
        assert!(StepSignals::default().first_trip(&Limits::OFF, 2.0).is_none());
    }
}
