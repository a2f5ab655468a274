//! A sensor followed by an optional analogue-style anti-aliasing low-pass, as a laboratory
//! conditions velocity and acceleration signals before a controller down-samples them.

use rild_devices::Sensor;
use rild_dsp::{Biquad, BiquadCoefficients, Process};

use crate::RthsError;

/// `inner` then, if configured, a 2-pole Butterworth low-pass (bilinear, pre-warped).
#[derive(Clone, Debug)]
pub struct ConditionedSensor<S> {
    inner: S,
    filter: Option<Biquad<f64>>,
}

impl<S: Sensor> ConditionedSensor<S> {
    /// Wraps `inner`; `lowpass_hz` of 0 means no filter.
    ///
    /// ```
    /// use rild_devices::PerfectSensor;
    /// use rild_dsp::Process;
    /// let mut s = rild_rths::sensor::ConditionedSensor::new(PerfectSensor, 0.0, 0.0005).unwrap();
    /// assert_eq!(s.process(1.5), 1.5);
    /// ```
    pub fn new(inner: S, lowpass_hz: f64, dt_s: f64) -> Result<Self, RthsError> {
        let filter = if lowpass_hz == 0.0 {
            None
        } else {
            let c = BiquadCoefficients::butterworth_lowpass(lowpass_hz, dt_s)
                .map_err(|source| RthsError::Filter { context: "sensor conditioning low-pass", source })?;
            Some(Biquad::new(c))
        };
        Ok(Self { inner, filter })
    }
}

impl<S: Sensor> Process<f64> for ConditionedSensor<S> {
    #[inline]
    fn process(&mut self, x: f64) -> f64 {
        let y = self.inner.process(x);
        match &mut self.filter {
            Some(f) => f.process(y),
            None => y,
        }
    }
}

impl<S: Sensor> Sensor for ConditionedSensor<S> {
    fn latency_samples(&self) -> usize {
        self.inner.latency_samples()
    }

    fn reset(&mut self) {
        self.inner.reset();
        if let Some(f) = &mut self.filter {
            f.reset();
        }
    }
}
