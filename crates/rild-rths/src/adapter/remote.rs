//! The OpenSees model as the numerical substructure of the actuator loop.

use std::io::{Read, Write};
use std::time::Instant;

use rild_dsp::Process;

use super::{AdapterClient, AdapterError, InterfaceRates};
use crate::hybrid::{InterfaceTarget, NumericalSubstructure, SubstructureInput};

/// The target after a failed exchange or past the last step: NaN, which the loop's interlock
/// turns into a clean stop.
const NO_TARGET: InterfaceTarget =
    InterfaceTarget { displacement_m: f64::NAN, velocity_m_per_s: f64::NAN, acceleration_m_per_s2: f64::NAN };

/// A [`NumericalSubstructure`] whose step is one exchange with OpenSees' adapter element: the
/// measured specimen force goes out, the link's deformation at the end of OpenSees' step comes
/// back. Its one DOF is the link; its velocity and acceleration are derived from the reported
/// deformations as [`InterfaceRates`] says (the adapter reports displacements and forces only).
///
/// `process` cannot fail: when the exchange does, the error is kept ([`Self::error`]), the
/// termination message goes to OpenSees (also when the run is dropped before its last
/// step), and every later step returns a NaN target, which the
/// loop's interlock turns into a clean stop with every sample before it recorded.
///
/// OpenSees reports a step's deformation only when its next step starts, so the last of the
/// `steps` exchanges sends the force without a request ([`AdapterClient::finish`]) and repeats
/// the previous target.
#[derive(Debug)]
pub struct RemoteSubstructure<S: Read + Write> {
    client: AdapterClient<S>,
    dt_s: f64,
    steps: usize,
    step: usize,
    displacement_m: [f64; 1],
    velocity_m_per_s: [f64; 1],
    absolute_acceleration_m_per_s2: [f64; 1],
    last: InterfaceTarget,
    round_trip_ns: Vec<u64>,
    applied_force_n: Vec<f64>,
    force_scale: f64,
    rates: InterfaceRates,
    error: Option<AdapterError>,
}

impl<S: Read + Write> RemoteSubstructure<S> {
    /// Wraps a connected client for a run of `steps` steps of `dt_s`.
    #[must_use]
    pub fn new(client: AdapterClient<S>, dt_s: f64, steps: usize) -> Self {
        Self {
            client,
            dt_s,
            steps,
            step: 0,
            displacement_m: [0.0],
            absolute_acceleration_m_per_s2: [0.0],
            velocity_m_per_s: [0.0],
            last: InterfaceTarget::default(),
            round_trip_ns: vec![0; steps],
            applied_force_n: vec![0.0; steps],
            force_scale: 1.0,
            rates: InterfaceRates::BackwardDifference,
            error: None,
        }
    }

    /// Sends `scale` times the measured specimen force: `n` identical devices across the
    /// link, one of them the specimen (as [`crate::substructure::LinearSubstructure::with_force_scale`]).
    #[must_use]
    pub fn with_force_scale(mut self, scale: f64) -> Self {
        self.force_scale = scale;
        self
    }

    /// Derives the link's rates as `rates` says (default: backward differences).
    #[must_use]
    pub fn with_rates(mut self, rates: InterfaceRates) -> Self {
        self.rates = rates;
        self
    }

    /// The exchange error that stopped the run, if any.
    #[must_use]
    pub fn error(&self) -> Option<&AdapterError> {
        self.error.as_ref()
    }

    /// Wall time of each step's exchange (ns): trial response sent to reply read; zero for
    /// steps not run and for the last step, which waits for no reply.
    #[must_use]
    pub fn round_trip_ns(&self) -> &[u64] {
        &self.round_trip_ns[..self.step]
    }

    /// The force OpenSees reported its adapter applied over each step (N).
    #[must_use]
    pub fn applied_force_n(&self) -> &[f64] {
        &self.applied_force_n[..self.step]
    }

    /// Steps exchanged.
    #[must_use]
    pub fn steps_done(&self) -> usize {
        self.step
    }

    /// The client (to close it).
    #[must_use]
    pub fn client(&self) -> &AdapterClient<S> {
        &self.client
    }

    fn failed(&mut self, e: AdapterError) -> InterfaceTarget {
        self.error = Some(e);
        self.client.die();
        self.displacement_m = [f64::NAN];
        self.absolute_acceleration_m_per_s2 = [f64::NAN];
        NO_TARGET
    }
}

impl<S: Read + Write> Process<SubstructureInput, InterfaceTarget> for RemoteSubstructure<S> {
    fn process(&mut self, input: SubstructureInput) -> InterfaceTarget {
        if self.error.is_some() || self.step >= self.steps {
            return NO_TARGET;
        }
        let k = self.step;
        let force = self.force_scale * input.specimen_force_n;
        let began = Instant::now();
        // OpenSees' last step carries no reply: the force goes out and the target repeats.
        let reply = if k + 1 == self.steps {
            self.client.finish(force).map(|()| None)
        } else {
            self.client.exchange(force).map(Some)
        };
        let deformation = match reply {
            Ok(d) => d,
            Err(e) => return self.failed(e),
        };
        self.applied_force_n[k] = self.client.applied_force_n();
        self.step = k + 1;
        let Some(deformation) = deformation else { return self.last };
        self.round_trip_ns[k] = u64::try_from(began.elapsed().as_nanos()).unwrap_or(u64::MAX);
        let (dt, last) = (self.dt_s, self.last);
        let (velocity, acceleration) = match self.rates {
            InterfaceRates::BackwardDifference => {
                let v = (deformation - last.displacement_m) / dt;
                (v, (v - last.velocity_m_per_s) / dt)
            }
            InterfaceRates::NewmarkAverageAcceleration => {
                let v = 2.0 * (deformation - last.displacement_m) / dt - last.velocity_m_per_s;
                (v, 2.0 * (v - last.velocity_m_per_s) / dt - last.acceleration_m_per_s2)
            }
        };
        self.last = InterfaceTarget {
            displacement_m: deformation,
            velocity_m_per_s: velocity,
            acceleration_m_per_s2: acceleration,
        };
        self.displacement_m = [deformation];
        self.velocity_m_per_s = [velocity];
        self.absolute_acceleration_m_per_s2 = [acceleration + input.ground_acceleration_m_per_s2];
        self.last
    }
}

impl<S: Read + Write> Drop for RemoteSubstructure<S> {
    /// A run that ends before its last step (an interlock, a panic upstream) tells OpenSees to
    /// stop: its socket reads would otherwise retry forever on the closed connection.
    fn drop(&mut self) {
        if self.error.is_none() && self.step < self.steps {
            self.client.die();
        }
    }
}

impl<S: Read + Write> NumericalSubstructure for RemoteSubstructure<S> {
    fn dof_count(&self) -> usize {
        1
    }

    fn displacements_m(&self) -> &[f64] {
        &self.displacement_m
    }

    fn absolute_accelerations_m_per_s2(&self) -> &[f64] {
        &self.absolute_acceleration_m_per_s2
    }

    fn velocities_m_per_s(&self) -> &[f64] {
        &self.velocity_m_per_s
    }
}
