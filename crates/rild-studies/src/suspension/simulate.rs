//! The quarter car in the time domain: road inputs, the force laws, and the fixed-step loop.
//!
//! The loop is the numerical loop's coupling (`rild_rths::numerical`) specialised to the
//! quarter car: the structure is integrated in road-relative coordinates `q = [z_s − z_r,
//! z_u − z_r]` by the exact ZOH integrator of rild-structures with the passive `c_s`, `k_s`,
//! `k_t` folded in; at each `t_k` the law reads the state and returns the force `F_k`, which is
//! held over the step with the road acceleration. It is its own loop rather than a
//! `NumericalLoop` because the quarter-car laws read both masses and the road velocity
//! (skyhook's `ż_s`, MCFB's `z_s − z_r` and `z_u − z_r`, the accelerometer's `z̈_s`), while a
//! `LinkElement` sees only the motion across its own link; for a law that reads only the
//! deflection the two loops agree to rounding (tested).

use rild_control::{
    Measurement, MrVoltageInverse, QuarterCarKalman, TrackingInput, TrackingLaw, clip_to_dissipative,
};
use rild_devices::{Device, DeviceInput, LabSensor, SmallMrDamper};
use rild_dsp::Process;
use rild_structures::{ForceInput, IntegratorConfig, Scheme, StepInput, Structure};

use super::laws::Law;
use crate::StudyError;

/// Standard gravity (m/s²), for the static tire load.
pub const GRAVITY_M_PER_S2: f64 = 9.806_65;

/// A road input sampled every `dt_s`: displacement and velocity of the road under the wheel,
/// and the acceleration held over each step, `(ż_r[k+1] − ż_r[k])/Δt`, so that the road
/// velocity the integrator sees is exact at every sample.
#[derive(Clone, Debug, PartialEq)]
pub struct RoadRecord {
    /// Sample period (s).
    pub dt_s: f64,
    /// `z_r` (m).
    pub displacement_m: Vec<f64>,
    /// `ż_r` (m/s).
    pub velocity_m_per_s: Vec<f64>,
    /// Held `z̈_r` over `[t_k, t_{k+1})` (m/s²).
    pub held_acceleration_m_per_s2: Vec<f64>,
}

impl RoadRecord {
    /// From displacement and velocity; `periodic` closes the last step on the first sample.
    pub fn new(dt_s: f64, displacement_m: Vec<f64>, velocity_m_per_s: Vec<f64>, periodic: bool) -> Self {
        let n = velocity_m_per_s.len();
        let held = (0..n)
            .map(|k| {
                let next = if k + 1 < n {
                    velocity_m_per_s[k + 1]
                } else if periodic {
                    velocity_m_per_s[0]
                } else {
                    velocity_m_per_s[k]
                };
                (next - velocity_m_per_s[k]) / dt_s
            })
            .collect();
        Self { dt_s, displacement_m, velocity_m_per_s, held_acceleration_m_per_s2: held }
    }

    /// A periodic record from displacement only, the velocity by the spectrally exact
    /// derivative of the periodic band-limited samples (for the white-noise input).
    pub fn periodic_from_displacement(dt_s: f64, displacement_m: Vec<f64>) -> Self {
        let velocity = spectral_derivative(&displacement_m, dt_s);
        Self::new(dt_s, displacement_m, velocity, true)
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.displacement_m.len()
    }

    /// Whether the record is empty.
    pub fn is_empty(&self) -> bool {
        self.displacement_m.is_empty()
    }

    /// Acceleration at the samples by central differences of the velocity (for the
    /// frequency-domain reference, which reads samples at `t_k`).
    pub fn central_acceleration_m_per_s2(&self) -> Vec<f64> {
        let v = &self.velocity_m_per_s;
        let n = v.len();
        (0..n)
            .map(|k| {
                let (a, b) = (v[k.saturating_sub(1)], v[(k + 1).min(n - 1)]);
                let span = ((k + 1).min(n - 1) - k.saturating_sub(1)) as f64;
                if span > 0.0 { (b - a) / (span * self.dt_s) } else { 0.0 }
            })
            .collect()
    }
}

/// Derivative of a periodic record by FFT (`iω` per bin; the Nyquist bin of an even length
/// is dropped, as its derivative is not real).
fn spectral_derivative(x: &[f64], dt_s: f64) -> Vec<f64> {
    use rild_dsp::{Complex, FftPlans};
    let n = x.len();
    let mut buffer: Vec<Complex<f64>> = x.iter().map(|v| Complex::new(*v, 0.0)).collect();
    let mut planner = FftPlans::new();
    planner.forward(n).process(&mut buffer);
    for (k, b) in buffer.iter_mut().enumerate() {
        let signed = if k <= n / 2 { k as f64 } else { k as f64 - n as f64 };
        let w = std::f64::consts::TAU * signed / (n as f64 * dt_s);
        *b = if 2 * k == n { Complex::new(0.0, 0.0) } else { *b * Complex::new(0.0, w) };
    }
    planner.inverse(n).process(&mut buffer);
    buffer.iter().map(|c| c.re / n as f64).collect()
}

/// How the desired force becomes the force between the masses.
pub enum Realisation {
    /// An ideal actuator: exactly the desired force.
    Ideal,
    /// A semi-active MR damper: the desired force clipped to the dissipative quadrants, the
    /// voltage from the damper's inverse model (with sign check), the force from the model.
    MrDamper {
        /// The damper.
        damper: SmallMrDamper,
        /// The voltage law.
        tracking: MrVoltageInverse<f64>,
    },
}

/// Where the controller's measurement comes from.
pub enum Sensing {
    /// The true states.
    TrueStates,
    /// The Kalman estimator on the noisy sprung-mass accelerometer and the applied force.
    Kalman {
        /// The estimator.
        estimator: Box<QuarterCarKalman<f64>>,
        /// The accelerometer.
        accelerometer: Box<LabSensor>,
    },
}

/// A force law for the quarter car: `None` is the passive car (no device force).
pub struct ForceLaw {
    /// The controller (`None`: passive).
    pub controller: Option<Law>,
    /// How its force is realised.
    pub realisation: Realisation,
    /// What it measures.
    pub sensing: Sensing,
}

impl ForceLaw {
    /// The passive car.
    pub fn passive() -> Self {
        Self { controller: None, realisation: Realisation::Ideal, sensing: Sensing::TrueStates }
    }

    /// A controller on true states through an ideal actuator.
    pub fn ideal(controller: Law) -> Self {
        Self { controller: Some(controller), realisation: Realisation::Ideal, sensing: Sensing::TrueStates }
    }

    /// Desired force and realised force for one step.
    fn step(&mut self, truth: Measurement<f64>, previous_force_n: f64) -> (f64, f64) {
        let Some(controller) = self.controller.as_mut() else { return (0.0, 0.0) };
        let measured = match &mut self.sensing {
            Sensing::TrueStates => truth,
            Sensing::Kalman { estimator, accelerometer } => {
                let reading = accelerometer.process(truth.sprung_acceleration_m_per_s2);
                estimator.process(Measurement {
                    sprung_acceleration_m_per_s2: reading,
                    force_n: previous_force_n,
                    ..Measurement::default()
                })
            }
        };
        let desired = controller.process(Measurement { force_n: previous_force_n, ..measured });
        let force = match &mut self.realisation {
            Realisation::Ideal => desired,
            Realisation::MrDamper { damper, tracking } => {
                let v = truth.velocity_m_per_s;
                let target = clip_to_dissipative(desired, v);
                let command = tracking.process(TrackingInput {
                    desired_force_n: target,
                    measured_force_n: previous_force_n,
                    velocity_m_per_s: v,
                    coil_current_a: 0.0,
                });
                damper.process(DeviceInput {
                    displacement_m: truth.displacement_m,
                    velocity_m_per_s: v,
                    command,
                })
            }
        };
        (desired, force)
    }
}

/// Everything a run records at the loop rate.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Response {
    /// Sample period (s).
    pub dt_s: f64,
    /// Road displacement `z_r` (m).
    pub road_m: Vec<f64>,
    /// Sprung-mass displacement `z_s` (m, absolute).
    pub sprung_m: Vec<f64>,
    /// Unsprung-mass displacement `z_u` (m, absolute).
    pub unsprung_m: Vec<f64>,
    /// Sprung-mass acceleration `A_s` (m/s², absolute).
    pub sprung_accel_m_per_s2: Vec<f64>,
    /// Unsprung-mass acceleration `A_u` (m/s², absolute).
    pub unsprung_accel_m_per_s2: Vec<f64>,
    /// Suspension deflection `z_s − z_u` (m).
    pub deflection_m: Vec<f64>,
    /// Suspension deflection velocity `ż_s − ż_u` (m/s).
    pub deflection_velocity_m_per_s: Vec<f64>,
    /// Device force `F` (N, resisting).
    pub force_n: Vec<f64>,
    /// Desired force (N); the device force for the passive car and the ideal reference.
    pub desired_force_n: Vec<f64>,
    /// Dynamic tire force `k_t (z_u − z_r) + c_t (ż_u − ż_r)` (N).
    pub tire_force_n: Vec<f64>,
    /// Static tire load `(m_s + m_u) g` (N).
    pub static_load_n: f64,
    /// The adaptive laws' frequency estimates per sample (Hz); empty for fixed laws.
    pub estimates_hz: Vec<[f64; 2]>,
}

impl Response {
    fn with_capacity(n: usize, dt_s: f64, static_load_n: f64) -> Self {
        let v = || Vec::with_capacity(n);
        Self {
            dt_s,
            road_m: v(),
            sprung_m: v(),
            unsprung_m: v(),
            sprung_accel_m_per_s2: v(),
            unsprung_accel_m_per_s2: v(),
            deflection_m: v(),
            deflection_velocity_m_per_s: v(),
            force_n: v(),
            desired_force_n: v(),
            tire_force_n: v(),
            static_load_n,
            estimates_hz: Vec::new(),
        }
    }
}

/// The parameters of the quarter-car structure the loop needs besides its integrator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CarParameters {
    /// `m_s` (kg).
    pub sprung_mass_kg: f64,
    /// `m_u` (kg).
    pub unsprung_mass_kg: f64,
    /// `k_t` (N/m).
    pub tire_stiffness_n_per_m: f64,
    /// `c_t` (N·s/m).
    pub tire_damping_n_s_per_m: f64,
}

/// Runs `law` on `structure` (a quarter car: DOF 0 sprung, DOF 1 unsprung, link 0 the
/// suspension) under `road`, ZOH at the record's step: [`QuarterCarLoop::new`], `run`, and its
/// response.
pub fn simulate(
    structure: &Structure,
    car: &CarParameters,
    road: &RoadRecord,
    law: &mut ForceLaw,
) -> Result<Response, StudyError> {
    let mut run = QuarterCarLoop::new(structure, *car, road, law)?;
    run.run()?;
    Ok(run.into_response())
}

/// The quarter-car loop, built: the integrator and every output series at the road's
/// length, so that [`QuarterCarLoop::run`] allocates nothing.
pub struct QuarterCarLoop<'a> {
    integrator: rild_structures::Integrator,
    car: CarParameters,
    road: &'a RoadRecord,
    law: &'a mut ForceLaw,
    out: Response,
}

impl<'a> QuarterCarLoop<'a> {
    /// Builds the integrator of `structure` and reserves the response of `road`, with room
    /// for the estimates when `law` is adaptive.
    pub fn new(
        structure: &Structure,
        car: CarParameters,
        road: &'a RoadRecord,
        law: &'a mut ForceLaw,
    ) -> Result<Self, StudyError> {
        let integrator = IntegratorConfig {
            scheme: Scheme::Zoh,
            dt_s: road.dt_s,
            forces: vec![ForceInput::Link(0)],
            elements: vec![],
        }
        .build(structure)
        .map_err(|source| StudyError::Analysis { context: "quarter-car integrator", source })?;
        let static_load = (car.sprung_mass_kg + car.unsprung_mass_kg) * GRAVITY_M_PER_S2;
        let mut out = Response::with_capacity(road.len(), road.dt_s, static_load);
        if law.controller.as_ref().is_some_and(Law::is_adaptive) {
            out.estimates_hz.reserve_exact(road.len());
        }
        Ok(Self { integrator, car, road, law, out })
    }

    /// Steps the car over the whole road, appending each sample to the response; a response
    /// that becomes non-finite is an error naming the time.
    pub fn run(&mut self) -> Result<(), StudyError> {
        let Self { integrator, car, road, law, out } = self;
        let dt = road.dt_s;
        let mut held_relative = [0.0; 2];
        let mut absolute_now = [0.0; 2];
        let mut absolute_before = [0.0; 2];
        let mut previous_force = 0.0;
        for k in 0..road.len() {
            let (zr, vr, ar) =
                (road.displacement_m[k], road.velocity_m_per_s[k], road.held_acceleration_m_per_s2[k]);
            let q = integrator.displacement_m();
            let qd = integrator.velocity_m_per_s();
            let (qs, qu, vs, vu) = (q[0], q[1], qd[0], qd[1]);
            // What an accelerometer reads at t_k: the previous step's force and road
            // acceleration are still acting.
            integrator.absolute_acceleration_into(&mut absolute_before);
            let truth = Measurement {
                displacement_m: qs - qu,
                velocity_m_per_s: vs - vu,
                acceleration_m_per_s2: held_relative[0] - held_relative[1],
                force_n: previous_force,
                sprung_displacement_m: qs,
                unsprung_displacement_m: qu,
                sprung_velocity_m_per_s: vs + vr,
                unsprung_velocity_m_per_s: vu + vr,
                sprung_acceleration_m_per_s2: absolute_before[0],
            };
            let (desired, force) = law.step(truth, previous_force);
            integrator.absolute_acceleration_with_input_into(ar, &[force], &mut absolute_now);
            out.road_m.push(zr);
            out.sprung_m.push(qs + zr);
            out.unsprung_m.push(qu + zr);
            out.sprung_accel_m_per_s2.push(absolute_now[0]);
            out.unsprung_accel_m_per_s2.push(absolute_now[1]);
            out.deflection_m.push(qs - qu);
            out.deflection_velocity_m_per_s.push(vs - vu);
            out.force_n.push(force);
            out.desired_force_n.push(desired);
            out.tire_force_n.push(car.tire_stiffness_n_per_m * qu + car.tire_damping_n_s_per_m * vu);
            if let Some(c) = law.controller.as_ref().filter(|c| c.is_adaptive()) {
                out.estimates_hz.push(c.estimates_hz());
            }
            if !(force.is_finite() && qs.is_finite()) {
                return Err(StudyError::parameter(
                    "quarter-car run",
                    k as f64 * dt,
                    "the response became non-finite at this time (s)",
                ));
            }
            integrator.process_with_acceleration(
                StepInput { ground_acceleration_m_per_s2: ar, forces_n: &[force] },
                &mut held_relative,
            );
            previous_force = force;
        }
        Ok(())
    }

    /// The response so far.
    pub fn response(&self) -> &Response {
        &self.out
    }

    /// The response, the loop given up.
    pub fn into_response(self) -> Response {
        self.out
    }
}

/// Builds a [`Realisation::MrDamper`].
pub fn mr_realisation(
    damper: SmallMrDamper,
    tracking: MrVoltageInverse<f64>,
) -> Result<Realisation, StudyError> {
    if tracking.command_unit() != rild_control::CommandUnit::Volts
        || damper.command_unit() != rild_devices::CommandUnit::Volt
    {
        return Err(StudyError::parameter("semi_active", f64::NAN, "the MR tracking law must command volts"));
    }
    Ok(Realisation::MrDamper { damper, tracking })
}
