//! Acceleration tracking for shake tables: turns a table acceleration target into the
//! displacement command a displacement-controlled table accepts.

use rild_dsp::Process;
use serde::{Deserialize, Serialize};

use crate::error::{Check, Error};
use crate::linear::Zoh;

/// One sample of acceleration-tracking input.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TrackingInput {
    /// Acceleration the table should reproduce (m/s²), e.g. floor 9's absolute acceleration.
    pub target_acceleration_m_per_s2: f64,
    /// Table acceleration measured at the last sample (m/s²).
    pub measured_acceleration_m_per_s2: f64,
}

/// A shake-table acceleration-tracking controller: acceleration target and measurement in,
/// displacement command (m) out. The shake-table hybrid loop is generic over it.
pub trait AccelerationTracker: Process<TrackingInput, f64> {
    /// Returns the controller to rest.
    fn reset(&mut self);
}

/// Drift-free double integration of the acceleration target, with optional acceleration
/// feedback: the command is `x_c = H(s)·[a_t + k_a (a_t − a_m)]` with
/// `H(s) = 1/(s² + 2ζ ω_c s + ω_c²)`, which is `1/s²` well above the corner `ω_c` and rolls
/// off below it, so an accelerogram with a little offset does not drive the table off its
/// stroke. Integrated exactly (ZOH of the 2-state filter). `k_a = 0` is pure feed-forward.
/// Compensation of the table's own lag is the RTHS compensator's job.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DoubleIntegratorTrackerConfig {
    /// Corner frequency `ω_c/2π` (Hz, > 0). Default 0.05 Hz (below the 0.25 Hz record pre-filter).
    pub corner_frequency_hz: f64,
    /// Damping ratio `ζ` of the corner (> 0). Default 1/√2.
    pub damping_ratio: f64,
    /// Acceleration feedback gain `k_a` (≥ 0, dimensionless). Default 0.
    pub feedback_gain: f64,
}

impl Default for DoubleIntegratorTrackerConfig {
    fn default() -> Self {
        Self {
            corner_frequency_hz: 0.05,
            damping_ratio: core::f64::consts::FRAC_1_SQRT_2,
            feedback_gain: 0.0,
        }
    }
}

impl DoubleIntegratorTrackerConfig {
    /// Validates and discretises for sample period `dt_s`.
    ///
    /// ```
    /// use rild_devices::{DoubleIntegratorTrackerConfig, TrackingInput};
    /// use rild_dsp::Process;
    /// let mut t = DoubleIntegratorTrackerConfig::default().build(0.001).unwrap();
    /// // 1 m/s² for 0.1 s: x ≈ t²/2 = 5 mm.
    /// let mut x = 0.0;
    /// for _ in 0..100 {
    ///     x = t.process(TrackingInput { target_acceleration_m_per_s2: 1.0, measured_acceleration_m_per_s2: 0.0 });
    /// }
    /// assert!((x - 0.005).abs() < 1e-4);
    /// ```
    pub fn build(&self, dt_s: f64) -> Result<DoubleIntegratorTracker, Error> {
        let c = Check("double_integrator_tracker");
        let dt = c.positive("dt_s", dt_s)?;
        let w = 2.0 * core::f64::consts::PI * c.positive("corner_frequency_hz", self.corner_frequency_hz)?;
        let z = c.positive("damping_ratio", self.damping_ratio)?;
        let zoh = Zoh::new(&[[0.0, 1.0], [-w * w, -2.0 * z * w]], &[[0.0], [1.0]], dt)
            .ok_or_else(|| c.inconsistent("dt_s", dt, "tracker discretisation is not finite"))?;
        Ok(DoubleIntegratorTracker {
            zoh,
            gain: c.non_negative("feedback_gain", self.feedback_gain)?,
            omega: w,
            zeta: z,
            input: 0.0,
            state: [0.0; 2],
        })
    }
}

/// Built double-integrator tracker; see [`DoubleIntegratorTrackerConfig`]. State: command
/// displacement and velocity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DoubleIntegratorTracker {
    zoh: Zoh<2, 1>,
    gain: f64,
    omega: f64,
    zeta: f64,
    /// The filter's input of the last sample (target plus feedback), held over it.
    input: f64,
    state: [f64; 2],
}

impl DoubleIntegratorTracker {
    /// The command's displacement (m), velocity (m/s) and acceleration (m/s²) after the last
    /// sample: the filter's state and its derivative, for a compensator that needs the
    /// command's exact derivatives rather than differences of it.
    ///
    /// ```
    /// use rild_devices::{DoubleIntegratorTrackerConfig, TrackingInput};
    /// use rild_dsp::Process;
    /// let mut t = DoubleIntegratorTrackerConfig::default().build(0.001).unwrap();
    /// for _ in 0..100 {
    ///     t.process(TrackingInput { target_acceleration_m_per_s2: 1.0, measured_acceleration_m_per_s2: 0.0 });
    /// }
    /// let [x, v, a] = t.command_motion();
    /// // Over 0.1 s, short against 1/ω_c (3.2 s), the filter is nearly 1/s²: v ≈ t, a ≈ the target.
    /// assert!((v - 0.1).abs() < 5e-3 && (a - 1.0).abs() < 0.05 && x > 0.0);
    /// ```
    pub fn command_motion(&self) -> [f64; 3] {
        let [x, v] = self.state;
        [x, v, self.input - 2.0 * self.zeta * self.omega * v - self.omega * self.omega * x]
    }
}

impl Process<TrackingInput, f64> for DoubleIntegratorTracker {
    fn process(&mut self, x: TrackingInput) -> f64 {
        let a = x.target_acceleration_m_per_s2
            + self.gain * (x.target_acceleration_m_per_s2 - x.measured_acceleration_m_per_s2);
        if a.is_finite() {
            self.state = self.zoh.step(&self.state, &[a]);
            self.input = a;
        }
        self.state[0]
    }
}

impl AccelerationTracker for DoubleIntegratorTracker {
    fn reset(&mut self) {
        self.state = [0.0; 2];
        self.input = 0.0;
    }
}
