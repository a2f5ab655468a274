//! The interlocks of the actuator loop ([`crate::hybrid`]), checked after every step. One
//! ordered list of checks serves two passes: one that only compares (nearly every step trips
//! nothing), and one that names the first trip when the first pass fails.

use rild_devices::Status;

use crate::interlock::{Limit, Limits, Trip};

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

/// One value checked against its limit, as [`Limits::check`] takes it.
type ValueCheck = (Limit, &'static str, f64, f64);

/// A model's own range flag: raised, the limit it stands for, the signal, the value shown.
type FlagCheck = (bool, Limit, &'static str, f64);

impl StepSignals {
    /// The first trip in the loop's order, or `None`.
    #[inline]
    pub(crate) fn first_trip(&self, l: &Limits, t: f64) -> Option<Trip> {
        if self.within(l) { None } else { self.named_trip(l, t) }
    }

    /// Whether [`Self::named_trip`] finds nothing: every value passes ([`Limits::passes`]) and
    /// no flag is raised. One comparison per value and no early exit, for the step that trips
    /// nothing (nearly all of them).
    #[inline]
    fn within(&self, l: &Limits) -> bool {
        let values = self
            .value_checks(l)
            .iter()
            .fold(true, |ok, &(_, _, value, limit)| ok & Limits::passes(value, limit));
        values && !self.flag_checks().iter().any(|&(raised, ..)| raised)
    }

    /// The checks one by one, in the order that decides which trip is reported.
    fn named_trip(&self, l: &Limits, t: f64) -> Option<Trip> {
        self.value_checks(l)
            .into_iter()
            .find_map(|(limit, signal, value, threshold)| Limits::check(limit, signal, value, threshold, t))
            .or_else(|| {
                self.flag_checks().into_iter().find_map(|(raised, limit, signal, value)| {
                    raised.then_some(Trip { limit, signal, value, threshold: f64::NAN, time_s: t })
                })
            })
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

    /// Values around the limits below, and the non-finite ones.
    fn value() -> impl Strategy<Value = f64> {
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

    fn limit() -> impl Strategy<Value = f64> {
        prop::sample::select(vec![0.1, 2.5, 1e6, f64::MAX, f64::INFINITY])
    }

    fn status() -> impl Strategy<Value = Status> {
        (any::<bool>(), any::<bool>(), any::<bool>(), any::<bool>()).prop_map(|(a, b, c, d)| Status {
            stroke_exceeded: a,
            velocity_exceeded: b,
            force_exceeded: c,
            command_out_of_range: d,
            non_finite_input: false,
        })
    }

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

    fn limits() -> impl Strategy<Value = Limits> {
        prop::array::uniform5(limit()).prop_map(|l| Limits {
            actuator_stroke_m: l[0],
            actuator_velocity_m_per_s: l[1],
            actuator_force_n: l[2],
            specimen_stroke_m: l[3],
            divergence_m: l[4],
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(4096))]

        /// The comparison-only pass agrees with the naming one on every step: the naming pass
        /// finds a trip exactly when the comparison fails (`Limits::passes` against
        /// `Limits::check`, and the flags), so `first_trip` is the naming pass's answer.
        #[test]
        fn the_pass_and_the_chain_agree(s in signals(), l in limits()) {
            prop_assert_eq!(s.within(&l), s.named_trip(&l, 1.0).is_none());
            // Bits, since a trip on a NaN value is not equal to itself.
            let key = |t: Option<Trip>| t.map(|t| (t.limit, t.signal, t.value.to_bits(), t.threshold.to_bits()));
            prop_assert_eq!(key(s.first_trip(&l, 1.0)), key(s.named_trip(&l, 1.0)));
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
