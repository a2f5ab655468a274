//! The benchmark's RTHS loop: numerical substructure, A/D, controller, D/A, plant with the
//! specimen inside, noisy sensors; and the purely numerical reference response.
//!
//! Order within one [`BenchmarkLoop::process`] call at `t_k = k·Δt` (Simulink's order for a
//! discrete loop around a continuous plant):
//! 1. sensors: `x_m(t_k)` and the load-cell force `f_e(t_k)` plus their band-limited noise;
//!    the displacement passes the A/D converter;
//! 2. target `y_k` = floor 1 of the substructure state `z_k` (velocity and acceleration from
//!    the state and its derivative);
//! 3. controller → command, through the D/A converter;
//! 4. the step's signals are recorded and the interlocks checked at `t_k`;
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

use rild_structures::{GroundMotion, IntegratorConfig, Scheme, StepInput};

use super::cases::{BuildingCase, Partition};
use super::criteria::{Criteria, EvaluationSignals, evaluate};
use super::signals::{
    BandLimitedWhiteNoise, Converter, DISPLACEMENT_NOISE_POWER, FORCE_NOISE_POWER, NOISE_HOLD_S,
};
use super::substructure::Substructure;
use rild_rths::RthsError;
use rild_rths::compensator::{Compensator, CompensatorInput};
use rild_rths::interlock::{Limit, Limits, Trip};

/// Loop rate of the benchmark (Hz).
pub const SAMPLE_RATE_HZ: f64 = 4096.0;
/// Loop step (s).
pub const DT_S: f64 = 1.0 / SAMPLE_RATE_HZ;
/// Amplitude scale of El Centro in the benchmark.
pub const EL_CENTRO_SCALE: f64 = 0.4;

/// One benchmark problem: a case, its partition, the scaled ground motion at the loop rate, and
/// the reference response of the full structure (RK4 at the same rate, no plant).
#[derive(Clone, Debug)]
pub struct Problem {
    /// The reference structure.
    pub case: BuildingCase,
    /// Its partition.
    pub partition: Partition,
    /// Ground acceleration at `t_k = k·Δt` (m/s²).
    pub ground_m_per_s2: Vec<f64>,
    /// Reference displacements of floors 1–3 at `t_k` (m).
    pub reference_floors_m: [Vec<f64>; 3],
}

impl Problem {
    /// `record` resampled to 4096 Hz, scaled by `scale`, optionally cut to `duration_s`.
    ///
    /// ```
    /// use rild_studies::benchmark::cases::{BuildingCase, el_centro};
    /// use rild_studies::benchmark::simulation::{Problem, EL_CENTRO_SCALE};
    /// let case = BuildingCase::standard().unwrap().remove(0);
    /// let p = Problem::new(case, &el_centro().unwrap(), EL_CENTRO_SCALE, Some(3.0)).unwrap();
    /// assert_eq!(p.len(), 12_289);
    /// ```
    pub fn new(
        case: BuildingCase,
        record: &GroundMotion,
        scale: f64,
        duration_s: Option<f64>,
    ) -> Result<Self, RthsError> {
        if !scale.is_finite() {
            return Err(RthsError::Parameter { parameter: "scale", value: scale, reason: "must be finite" });
        }
        // Scaling after interpolating makes each sample `scale × interpolated value`, the
        // product the benchmark's lookup table and gain form (scaling first rounds differently).
        let mut ground = record
            .resampled(DT_S)
            .map_err(|e| RthsError::Component { component: "ground motion", message: e.to_string() })?
            .scaled(scale)
            .acceleration_m_per_s2;
        if let Some(d) = duration_s {
            if !(d.is_finite() && d > 0.0) {
                return Err(RthsError::Parameter {
                    parameter: "duration_s",
                    value: d,
                    reason: "must be positive",
                });
            }
            ground.truncate((d / DT_S).round() as usize + 1);
        }
        let partition = case.partition()?;
        let mut rk = IntegratorConfig { scheme: Scheme::Rk4, dt_s: DT_S, forces: vec![], elements: vec![] }
            .build(&case.structure()?)
            .map_err(|e| RthsError::Component { component: "reference structure", message: e.to_string() })?;
        let mut reference = [
            Vec::with_capacity(ground.len()),
            Vec::with_capacity(ground.len()),
            Vec::with_capacity(ground.len()),
        ];
        for &ag in &ground {
            for (r, x) in reference.iter_mut().zip(rk.displacement_m()) {
                r.push(*x);
            }
            rk.process(StepInput { ground_acceleration_m_per_s2: ag, forces_n: &[] });
        }
        Ok(Self { case, partition, ground_m_per_s2: ground, reference_floors_m: reference })
    }

    /// Number of loop samples.
    pub fn len(&self) -> usize {
        self.ground_m_per_s2.len()
    }

    /// True when the record is empty.
    pub fn is_empty(&self) -> bool {
        self.ground_m_per_s2.is_empty()
    }

    /// The numerical substructure of this problem's partition, at rest.
    pub fn substructure(&self) -> Result<Substructure, RthsError> {
        Substructure::new(&self.partition, DT_S)
    }

    /// The partitioned loop with a perfect transfer system: the specimen follows the target
    /// exactly and its exact, noise-free force `m_e ẍ₁ + c_e ẋ₁ + k_e x₁` at `t_k` enters the
    /// substructure's step `k → k+1` as in the real loop. What is left against the reference is
    /// the partitioning and the held force over each step.
    pub fn perfect_tracking(&self) -> Result<Recording, RthsError> {
        let p = &self.partition;
        self.perfect_tracking_with_specimen(p.specimen_stiffness_n_per_m, p.specimen_damping_n_s_per_m)
    }

    /// [`Problem::perfect_tracking`] with a specimen whose stiffness and damping differ from
    /// the partition's nominal ones (a perturbed plant's specimen): the floor under J4–J9 that
    /// no tracking controller can remove, since the reference assumes the nominal specimen.
    pub fn perfect_tracking_with_specimen(
        &self,
        stiffness_n_per_m: f64,
        damping_n_s_per_m: f64,
    ) -> Result<Recording, RthsError> {
        let m_e = self.partition.specimen_mass_kg;
        let mut sub = self.substructure()?;
        let mut rec = Recording::with_capacity(self.len());
        // ẍ₁ is affine in the specimen force; at rest and without ground motion a unit force
        // gives its coefficient alone.
        let b_f = sub.relative_acceleration_m_per_s2(0.0, 1.0)[0];
        for &ag in &self.ground_m_per_s2 {
            let (x, v) = (sub.displacement_m(), sub.velocity_m_per_s());
            let (x1, x2, x3, v1) = (x[0], x[1], x[2], v[0]);
            // ẍ₁ = a₀ + b_f f and f = m_e ẍ₁ + c_e ẋ₁ + k_e x₁, solved together.
            let a0 = sub.relative_acceleration_m_per_s2(ag, 0.0)[0];
            let f = (m_e * a0 + damping_n_s_per_m * v1 + stiffness_n_per_m * x1) / (1.0 - m_e * b_f);
            rec.push(x1, x1, x1, x1, f, x2, x3);
            sub.process([ag, f]);
        }
        Ok(rec)
    }

    /// J1–J9 of a recording against this problem's reference.
    pub fn criteria(&self, rec: &Recording) -> Criteria {
        let n = rec.len();
        let r = &self.reference_floors_m;
        evaluate(&EvaluationSignals {
            target_m: &rec.target_m,
            measured_m: &rec.measured_m,
            substructure_floors_m: [&rec.floor2_m, &rec.floor3_m],
            reference_floors_m: [&r[0][..n], &r[1][..n], &r[2][..n]],
            dt_s: DT_S,
        })
    }
}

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
    /// Actuator force limit on the load-cell force (N).
    pub force_limit_n: f64,
    /// Actuator stroke on the specimen displacement (m).
    pub stroke_m: f64,
    /// Actuator velocity limit (m/s).
    pub velocity_limit_m_per_s: f64,
    /// Bound on any substructure displacement beyond which the loop counts as divergent (m).
    pub divergence_m: f64,
}

impl Default for LoopSettings {
    fn default() -> Self {
        Self {
            noise_seed: 1,
            displacement_noise_power: DISPLACEMENT_NOISE_POWER,
            force_noise_power: FORCE_NOISE_POWER,
            noise_hold_s: NOISE_HOLD_S,
            converters: true,
            force_limit_n: 8900.0,
            stroke_m: 0.007,
            velocity_limit_m_per_s: 0.3,
            divergence_m: 0.5,
        }
    }
}

/// Recorded signals of one run at `t_k`, up to the end or the interlock trip (inclusive).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Recording {
    /// Target `y` from the substructure (m).
    pub target_m: Vec<f64>,
    /// Measured specimen displacement after noise and A/D (m).
    pub measured_m: Vec<f64>,
    /// Actuator command after the D/A (m).
    pub command_m: Vec<f64>,
    /// True specimen displacement `x_m` (m).
    pub true_displacement_m: Vec<f64>,
    /// Measured load-cell force entering the substructure (N).
    pub force_n: Vec<f64>,
    /// Substructure floor 2 displacement (m).
    pub floor2_m: Vec<f64>,
    /// Substructure floor 3 displacement (m).
    pub floor3_m: Vec<f64>,
    /// The interlock that stopped the run, if any.
    pub trip: Option<Trip>,
}

impl Recording {
    fn with_capacity(n: usize) -> Self {
        let v = || Vec::with_capacity(n);
        Self {
            target_m: v(),
            measured_m: v(),
            command_m: v(),
            true_displacement_m: v(),
            force_n: v(),
            floor2_m: v(),
            floor3_m: v(),
            trip: None,
        }
    }

    #[allow(clippy::too_many_arguments, reason = "one value per recorded channel, in column order")]
    fn push(&mut self, y: f64, x_meas: f64, u: f64, x_true: f64, f: f64, x2: f64, x3: f64) {
        // Every vector was allocated with the run's length, so these pushes never reallocate.
        self.target_m.push(y);
        self.measured_m.push(x_meas);
        self.command_m.push(u);
        self.true_displacement_m.push(x_true);
        self.force_n.push(f);
        self.floor2_m.push(x2);
        self.floor3_m.push(x3);
    }

    /// Number of recorded samples.
    pub fn len(&self) -> usize {
        self.target_m.len()
    }

    /// True when nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.target_m.is_empty()
    }

    /// True when no interlock tripped.
    pub fn stable(&self) -> bool {
        self.trip.is_none()
    }
}

/// The benchmark loop around one plant and one controller; see the module docs for the order.
#[derive(Debug)]
pub struct BenchmarkLoop<'p, C> {
    problem: &'p Problem,
    plant: BenchmarkPlant,
    controller: C,
    substructure: Substructure,
    noise_x: BandLimitedWhiteNoise,
    noise_f: BandLimitedWhiteNoise,
    ad: Option<Converter>,
    da: Option<Converter>,
    settings: LoopSettings,
    k: usize,
    recording: Recording,
}

impl<'p, C: Compensator> BenchmarkLoop<'p, C> {
    /// Builds the loop; every buffer is allocated here for the problem's full length.
    ///
    /// ```
    /// use rild_devices::BenchmarkPlantConfig;
    /// use rild_studies::benchmark::cases::{BuildingCase, el_centro};
    /// use rild_studies::benchmark::simulation::{BenchmarkLoop, LoopSettings, Problem, DT_S};
    /// use rild_studies::benchmark::SampleController;
    /// let case = BuildingCase::standard().unwrap().remove(0);
    /// let p = Problem::new(case, &el_centro().unwrap(), 0.4, Some(6.0)).unwrap();
    /// let c = SampleController::new(DT_S).unwrap();
    /// let rec = BenchmarkLoop::new(&p, &BenchmarkPlantConfig::default(), c, LoopSettings::default()).unwrap().run();
    /// assert!(rec.stable() && rec.len() == p.len());
    /// ```
    pub fn new(
        problem: &'p Problem,
        plant: &BenchmarkPlantConfig,
        controller: C,
        settings: LoopSettings,
    ) -> Result<Self, RthsError> {
        let plant = plant
            .build(DT_S)
            .map_err(|e| RthsError::Component { component: "benchmark plant", message: e.to_string() })?;
        let s = settings;
        for (parameter, value) in [
            ("force_limit_n", s.force_limit_n),
            ("stroke_m", s.stroke_m),
            ("velocity_limit_m_per_s", s.velocity_limit_m_per_s),
            ("divergence_m", s.divergence_m),
        ] {
            if !(value > 0.0) {
                return Err(RthsError::Parameter { parameter, value, reason: "must be positive" });
            }
        }
        let noise_x =
            BandLimitedWhiteNoise::new(s.displacement_noise_power, s.noise_hold_s, DT_S, s.noise_seed)?;
        let noise_f = BandLimitedWhiteNoise::new(
            s.force_noise_power,
            s.noise_hold_s,
            DT_S,
            s.noise_seed.wrapping_add(1),
        )?;
        let converter = s.converters.then(Converter::benchmark);
        Ok(Self {
            problem,
            plant,
            controller,
            substructure: problem.substructure()?,
            noise_x,
            noise_f,
            ad: converter,
            da: converter,
            settings,
            k: 0,
            recording: Recording::with_capacity(problem.len()),
        })
    }

    /// The controller.
    pub fn controller(&self) -> &C {
        &self.controller
    }

    /// Samples run so far.
    pub fn steps(&self) -> usize {
        self.k
    }

    /// Runs every remaining sample (or up to a trip) and returns the recording.
    pub fn run(mut self) -> Recording {
        let problem = self.problem;
        for &ag in &problem.ground_m_per_s2[self.k..] {
            if self.process(ag).is_some() {
                break;
            }
        }
        self.recording
    }
}

impl<C: Compensator> Process<f64, Option<Trip>> for BenchmarkLoop<'_, C> {
    /// One loop sample with ground acceleration `ẍ_g(t_k)` (m/s²); returns the trip that
    /// stopped the run at this sample, if any (the sample stays recorded). After a trip, or
    /// past the problem's length, it does nothing and returns the trip (or `None`).
    fn process(&mut self, ground_m_per_s2: f64) -> Option<Trip> {
        if self.recording.trip.is_some() || self.k >= self.problem.len() {
            // A stopped run stays stopped, and the buffers were sized for the problem's length.
            return self.recording.trip;
        }
        let t = self.k as f64 * DT_S;
        let out = self.plant_output();
        let x_meas = self.noise_x.process(out.0);
        let x_meas = self.ad.as_mut().map_or(x_meas, |c| c.process(x_meas));
        let f_meas = self.noise_f.process(out.2);
        let (x, v) = (self.substructure.displacement_m(), self.substructure.velocity_m_per_s());
        let z = [x[0], x[1], x[2]];
        let input = CompensatorInput {
            target_m: z[0],
            target_velocity_m_per_s: v[0],
            target_acceleration_m_per_s2: self
                .substructure
                .relative_acceleration_m_per_s2(ground_m_per_s2, f_meas)[0],
            measured_m: x_meas,
        };
        let u = self.controller.process(input);
        let u = self.da.as_mut().map_or(u, |c| c.process(u));
        self.recording.push(z[0], x_meas, u, out.0, f_meas, z[1], z[2]);
        let s = &self.settings;
        let trip = Limits::check(Limit::ActuatorStroke, "specimen displacement x_m", out.0, s.stroke_m, t)
            .or_else(|| {
                Limits::check(
                    Limit::ActuatorVelocity,
                    "specimen velocity",
                    out.1,
                    s.velocity_limit_m_per_s,
                    t,
                )
            })
            .or_else(|| Limits::check(Limit::ActuatorForce, "load-cell force", out.2, s.force_limit_n, t))
            .or_else(|| Limits::check(Limit::NonFinite, "actuator command", u, f64::INFINITY, t))
            .or_else(|| {
                let worst = z
                    .iter()
                    .copied()
                    .fold(0.0_f64, |m, v| if v.abs() > m.abs() || v.is_nan() { v } else { m });
                Limits::check(Limit::Divergence, "substructure displacement", worst, s.divergence_m, t)
            });
        if trip.is_some() {
            self.recording.trip = trip;
            return trip;
        }
        self.plant.process(PlantInput { command_m: u, reaction_force_n: 0.0 });
        self.substructure.process([ground_m_per_s2, f_meas]);
        self.k += 1;
        None
    }
}

impl<C> BenchmarkLoop<'_, C> {
    /// `(x_m, ẋ_m, f_e)` of the plant at the current sample.
    fn plant_output(&self) -> (f64, f64, f64) {
        let [_, _, _, x, v] = self.plant.state();
        let g = self.plant.output_gain();
        (g * x, g * v, self.plant.load_cell_force_n())
    }
}

/// Runs one controller on one plant over the whole problem.
pub fn run<C: Compensator>(
    problem: &Problem,
    plant: &BenchmarkPlantConfig,
    controller: C,
    settings: LoopSettings,
) -> Result<Recording, RthsError> {
    Ok(BenchmarkLoop::new(problem, plant, controller, settings)?.run())
}
