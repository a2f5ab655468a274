//! The benchmark's RTHS loop, a member of the runtime's loop family
//! ([`rild_rths::fixed_step::FixedStepLoop`]): numerical substructure, A/D, controller, D/A,
//! plant with the specimen inside, noisy sensors.
//!
//! Order within one [`BenchmarkLoop::process`] call at `t_k = k·Δt` (Simulink's order for a
//! discrete loop around a continuous plant):
//! 1. sensors: `x_m(t_k)` and the load-cell force `f_e(t_k)` plus their band-limited noise;
//!    the displacement passes the A/D converter;
//! 2. target `y_k` = floor 1 of the substructure state `z_k` (velocity and acceleration from
//!    the state and its derivative);
//! 3. controller → command, through the D/A converter;
//! 4. the step's signals go into the preallocated [`Recorder`] under their
//!    [`recording::CHANNELS`], and the [`Limits`] are checked at `t_k`;
//! 5. the plant advances to `t_{k+1}` with the command held;
//! 6. the substructure advances `z_k → z_{k+1}` by RK4 with `[ẍ_g(t_k), f_e,meas(t_k)]` held:
//!    the measured force first reaches a target at `y_{k+1}`, one sample late.
//!
//! The specimen force is not an input of the controller, so it passes no converter model: the
//! code's converters act on the signal in its own unit, and a ±3.8 saturation applied to a force
//! in newtons would clip the specimen's kilonewton force (quantising it at 2⁻¹⁸ N would be
//! invisible under its 2.4 N noise).

use rild_devices::{BenchmarkPlant, BenchmarkPlantConfig, PlantInput};
use rild_dsp::Process;
use rild_rths::RthsError;
use rild_rths::compensator::{Compensator, CompensatorInput};
use rild_rths::fixed_step::{FixedStepLoop, Outcome};
use rild_rths::interlock::{CheckList as _, Checks, Limit, Limits, Trip};
use rild_rths::recorder::Recorder;

use super::problem::{DT_S, Problem};
use super::recording::{self, HEAD_CHANNELS, Recording};
use super::signals::{
    BandLimitedWhiteNoise, Converter, DISPLACEMENT_NOISE_POWER, FORCE_NOISE_POWER, NOISE_HOLD_S,
};
use super::substructure::Substructure;

/// Amplitude scale of El Centro in the benchmark.
pub const EL_CENTRO_SCALE: f64 = 0.4;

/// The interlocks of `cargo xtask rths benchmark`: the actuator's 8900 N force capacity on the
/// load-cell force, its ±7 mm stroke and 300 mm/s velocity limit on the specimen's motion (the
/// plant carries the specimen, so actuator and specimen move together, and the specimen's own
/// stroke limit is off), and 0.5 m on any substructure displacement as the divergence bound.
pub const BENCHMARK_LIMITS: Limits = Limits {
    actuator_stroke_m: 0.007,
    actuator_velocity_m_per_s: 0.3,
    actuator_force_n: 8900.0,
    specimen_stroke_m: f64::INFINITY,
    divergence_m: 0.5,
};

/// Settings of the loop's signal chain and safety limits; the default is the benchmark's.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LoopSettings {
    /// Seed of the displacement noise; the force noise uses `noise_seed + 1`.
    pub noise_seed: u64,
    /// Displacement noise power (m²·s); 0 turns it off.
    pub displacement_noise_power: f64,
    /// Force noise power (N²·s); 0 turns it off.
    pub force_noise_power: f64,
    /// Hold time of the noise (s).
    pub noise_hold_s: f64,
    /// Model the A/D on the measured displacement and the D/A on the command.
    pub converters: bool,
    /// The interlocks, checked every sample: actuator stroke, velocity and force on the
    /// specimen's displacement `x_m`, velocity and load-cell force, specimen stroke on `x_m`,
    /// divergence on the substructure's displacements; `f64::INFINITY` turns one off.
    pub limits: Limits,
}

impl Default for LoopSettings {
    fn default() -> Self {
        Self {
            noise_seed: 1,
            displacement_noise_power: DISPLACEMENT_NOISE_POWER,
            force_noise_power: FORCE_NOISE_POWER,
            noise_hold_s: NOISE_HOLD_S,
            converters: true,
            limits: BENCHMARK_LIMITS,
        }
    }
}

/// The benchmark loop around one plant and one controller; see the module docs for the order.
#[derive(Debug)]
pub struct BenchmarkLoop<C> {
    plant: BenchmarkPlant,
    controller: C,
    substructure: Substructure,
    noise_x: BandLimitedWhiteNoise,
    noise_f: BandLimitedWhiteNoise,
    ad: Option<Converter>,
    da: Option<Converter>,
    limits: Limits,
    k: usize,
    capacity: usize,
    trip: Option<Trip>,
    recorder: Recorder,
}

impl<C: Compensator> BenchmarkLoop<C> {
    /// Builds the loop for `problem`; every buffer is allocated here for the problem's full
    /// length, which is as many samples as the loop runs.
    ///
    /// ```
    /// use rild_devices::BenchmarkPlantConfig;
    /// use rild_rths::fixed_step::FixedStepLoop;
    /// use rild_studies::benchmark::cases::{BuildingCase, el_centro};
    /// use rild_studies::benchmark::problem::Problem;
    /// use rild_studies::benchmark::problem::DT_S;
    /// use rild_studies::benchmark::simulation::{BenchmarkLoop, LoopSettings};
    /// use rild_studies::benchmark::SampleController;
    /// let case = BuildingCase::standard().unwrap().remove(0);
    /// let p = Problem::new(case, &el_centro().unwrap(), 0.4, Some(6.0)).unwrap();
    /// let c = SampleController::new(DT_S).unwrap();
    /// let mut sim = BenchmarkLoop::new(&p, &BenchmarkPlantConfig::default(), c, LoopSettings::default()).unwrap();
    /// sim.run(&p.ground_m_per_s2, |_| {});
    /// let rec = sim.into_recording();
    /// assert!(rec.stable() && rec.len() == p.len());
    /// ```
    pub fn new(
        problem: &Problem,
        plant: &BenchmarkPlantConfig,
        controller: C,
        settings: LoopSettings,
    ) -> Result<Self, RthsError> {
        let plant = plant
            .build(DT_S)
            .map_err(|e| RthsError::Component { component: "benchmark plant", message: e.to_string() })?;
        let s = settings;
        s.limits.validate().map_err(|(field, value)| RthsError::Component {
            component: "benchmark loop settings",
            message: format!("limits.{field} = {value}: must be positive (inf turns the limit off)"),
        })?;
        let noise_x =
            BandLimitedWhiteNoise::new(s.displacement_noise_power, s.noise_hold_s, DT_S, s.noise_seed)?;
        let noise_f = BandLimitedWhiteNoise::new(
            s.force_noise_power,
            s.noise_hold_s,
            DT_S,
            s.noise_seed.wrapping_add(1),
        )?;
        let converter = s.converters.then(Converter::benchmark);
        let substructure = problem.substructure()?;
        let recorder = recording::recorder(substructure.dof_labels(), problem.len());
        Ok(Self {
            plant,
            controller,
            substructure,
            noise_x,
            noise_f,
            ad: converter,
            da: converter,
            limits: s.limits,
            k: 0,
            capacity: problem.len(),
            trip: None,
            recorder,
        })
    }

    /// The controller.
    pub fn controller(&self) -> &C {
        &self.controller
    }

    /// Samples run so far (a sample that tripped an interlock is recorded but not counted).
    pub fn steps(&self) -> usize {
        self.k
    }

    /// Ends the run: the recorder and how the run ended.
    pub fn into_recording(self) -> Recording {
        let outcome = self.trip.map_or(Outcome::Completed, Outcome::Stopped);
        Recording::new(self.recorder, outcome)
    }

    /// The interlocks at `t_s` on the plant's `(x_m, ẋ_m, f_e)`, the command `u` and the
    /// substructure's displacements ([`checks`]).
    fn check(&self, t_s: f64, plant: (f64, f64, f64), u: f64) -> Option<Trip> {
        // The largest displacement keeps its sign; a NaN anywhere wins, so it trips.
        let worst = self
            .substructure
            .displacement_m()
            .iter()
            .copied()
            .fold(0.0_f64, |m, v| if v.abs() > m.abs() || v.is_nan() { v } else { m });
        checks(&self.limits, plant, u, worst).first_trip(t_s)
    }
}

/// The loop's list, in the order a laboratory's controller checks it: the plant's `(x_m, ẋ_m,
/// f_e)` against the actuator's stroke, velocity and force and `x_m` against the specimen's
/// stroke, the command `u` non-finite, and the substructure's largest displacement `worst`
/// against the divergence bound.
fn checks(l: &Limits, (x, v, f): (f64, f64, f64), u: f64, worst: f64) -> Checks<6, 0> {
    Checks {
        values: [
            (Limit::ActuatorStroke, "specimen displacement x_m", x, l.actuator_stroke_m),
            (Limit::ActuatorVelocity, "specimen velocity", v, l.actuator_velocity_m_per_s),
            (Limit::ActuatorForce, "load-cell force", f, l.actuator_force_n),
            (Limit::SpecimenStroke, "specimen displacement x_m", x, l.specimen_stroke_m),
            (Limit::NonFinite, "actuator command", u, f64::INFINITY),
            (Limit::Divergence, "substructure displacement", worst, l.divergence_m),
        ],
        flags: [],
    }
}

impl<C: Compensator> Process<f64, Option<Trip>> for BenchmarkLoop<C> {
    /// One loop sample with ground acceleration `ẍ_g(t_k)` (m/s²); returns the trip that
    /// stopped the run at this sample, if any (the sample stays recorded). After a trip, or
    /// past the problem's length, it does nothing and returns the trip (or `None`).
    fn process(&mut self, ground_m_per_s2: f64) -> Option<Trip> {
        if self.trip.is_some() || self.k >= self.capacity {
            // A stopped run stays stopped, and the recorder was sized for the problem's length.
            return self.trip;
        }
        let t = self.k as f64 * DT_S;
        let out = self.plant_output();
        let x_meas = self.noise_x.process(out.0);
        let x_meas = self.ad.as_mut().map_or(x_meas, |c| c.process(x_meas));
        let f_meas = self.noise_f.process(out.2);
        let sub = &self.substructure;
        let y = sub.displacement_m()[0];
        let input = CompensatorInput {
            target_m: y,
            target_velocity_m_per_s: sub.velocity_m_per_s()[0],
            target_acceleration_m_per_s2: sub.relative_acceleration_m_per_s2(ground_m_per_s2, f_meas)[0],
            measured_m: x_meas,
        };
        let u = self.controller.process(input);
        let u = self.da.as_mut().map_or(u, |c| c.process(u));
        let head: [f64; HEAD_CHANNELS] = [y, x_meas, u, out.0, f_meas];
        self.recorder.record_parts(&[&head, self.substructure.displacement_m()]);
        let trip = self.check(t, out, u);
        if trip.is_some() {
            self.trip = trip;
            return trip;
        }
        self.plant.process(PlantInput { command_m: u, reaction_force_n: 0.0 });
        self.substructure.process([ground_m_per_s2, f_meas]);
        self.k += 1;
        None
    }
}

impl<C: Compensator> FixedStepLoop for BenchmarkLoop<C> {
    fn dt_s(&self) -> f64 {
        DT_S
    }

    fn recorder(&self) -> &Recorder {
        &self.recorder
    }
}

impl<C> BenchmarkLoop<C> {
    /// `(x_m, ẋ_m, f_e)` of the plant at the current sample.
    fn plant_output(&self) -> (f64, f64, f64) {
        let [_, _, _, x, v] = self.plant.state();
        let g = self.plant.output_gain();
        (g * x, g * v, self.plant.load_cell_force_n())
    }
}

/// Runs one controller on one plant over the whole problem (the loop family's shared run).
pub fn run<C: Compensator>(
    problem: &Problem,
    plant: &BenchmarkPlantConfig,
    controller: C,
    settings: LoopSettings,
) -> Result<Recording, RthsError> {
    let mut sim = BenchmarkLoop::new(problem, plant, controller, settings)?;
    sim.run(&problem.ground_m_per_s2, |_| {});
    Ok(sim.into_recording())
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;
    use rild_rths::interlock::CheckList;

    use super::*;

    /// The `or_else` chain this list replaced, kept as the reference for the order and the
    /// messages of its trips.
    fn chain(l: &Limits, (x, v, f): (f64, f64, f64), u: f64, worst: f64, t: f64) -> Option<Trip> {
        Limits::check(Limit::ActuatorStroke, "specimen displacement x_m", x, l.actuator_stroke_m, t)
            .or_else(|| {
                Limits::check(Limit::ActuatorVelocity, "specimen velocity", v, l.actuator_velocity_m_per_s, t)
            })
            .or_else(|| Limits::check(Limit::ActuatorForce, "load-cell force", f, l.actuator_force_n, t))
            .or_else(|| {
                Limits::check(Limit::SpecimenStroke, "specimen displacement x_m", x, l.specimen_stroke_m, t)
            })
            .or_else(|| Limits::check(Limit::NonFinite, "actuator command", u, f64::INFINITY, t))
            .or_else(|| {
                Limits::check(Limit::Divergence, "substructure displacement", worst, l.divergence_m, t)
            })
    }

    fn value() -> impl Strategy<Value = f64> {
        prop::sample::select(vec![
            0.0,
            -0.005,
            0.007,
            -0.0071,
            0.3,
            9000.0,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ])
    }

    fn limits() -> impl Strategy<Value = Limits> {
        let limit = || prop::sample::select(vec![0.007, 0.3, 8900.0, f64::INFINITY]);
        (limit(), limit(), limit(), limit(), limit()).prop_map(|(a, b, c, d, e)| Limits {
            actuator_stroke_m: a,
            actuator_velocity_m_per_s: b,
            actuator_force_n: c,
            specimen_stroke_m: d,
            divergence_m: e,
        })
    }

    /// A trip as comparable bits (a trip on a NaN value is not equal to itself).
    fn key(t: Option<Trip>) -> Option<(Limit, &'static str, u64, u64)> {
        t.map(|t| (t.limit, t.signal, t.value.to_bits(), t.threshold.to_bits()))
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(4096))]

        /// The comparison pass agrees with the naming one, and the list trips as the chain it
        /// replaced did.
        #[test]
        fn the_pass_the_list_and_the_chain_agree(
            (x, v, f, u, worst) in (value(), value(), value(), value(), value()),
            l in limits(),
        ) {
            let list = checks(&l, (x, v, f), u, worst);
            prop_assert_eq!(list.within(), list.named_trip(1.0).is_none());
            prop_assert_eq!(key(list.first_trip(1.0)), key(list.named_trip(1.0)));
            prop_assert_eq!(key(list.first_trip(1.0)), key(chain(&l, (x, v, f), u, worst, 1.0)));
        }
    }
}
