//! The benchmark's signal-chain blocks: A/D and D/A converters and band-limited white noise.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use rild_dsp::Process;

use rild_rths::RthsError;

/// Quantisation step of the benchmark's converters, `2⁻¹⁸` (in the signal's own unit).
pub const CONVERTER_STEP: f64 = 1.0 / 262_144.0;
/// Saturation level of the benchmark's converters, `±3.8` (in the signal's own unit).
pub const CONVERTER_FULL_SCALE: f64 = 3.8;
/// Hold time of the benchmark's band-limited white noise (s).
pub const NOISE_HOLD_S: f64 = 2e-4;
/// Noise power on the measured displacement (m²·s).
pub const DISPLACEMENT_NOISE_POWER: f64 = 6.25e-14;
/// Noise power on the measured force (N²·s).
pub const FORCE_NOISE_POWER: f64 = 1.16e-3;

/// An A/D or D/A converter as the benchmark's code models it: a quantiser of step `q`
/// (`y = q·round(x/q)`, halves away from zero as MATLAB's `round`) followed by saturation at
/// `±full_scale`, both applied directly to the signal in its physical unit (the code does not
/// apply the paper's 7.89 mm/V and 1096 N/V conversion factors).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Converter {
    step: f64,
    inv_step: f64,
    full_scale: f64,
}

impl Converter {
    /// A converter with quantisation step `step > 0` and saturation `full_scale > 0`.
    ///
    /// ```
    /// use rild_dsp::Process;
    /// use rild_studies::benchmark::signals::Converter;
    /// let mut c = Converter::new(0.5, 2.0).unwrap();
    /// assert_eq!(c.process(0.74), 0.5);
    /// assert_eq!(c.process(-9.0), -2.0);
    /// ```
    pub fn new(step: f64, full_scale: f64) -> Result<Self, RthsError> {
        if !(step.is_finite() && step > 0.0) {
            return Err(RthsError::Parameter {
                parameter: "converter.step",
                value: step,
                reason: "must be positive",
            });
        }
        if !(full_scale.is_finite() && full_scale > 0.0) {
            return Err(RthsError::Parameter {
                parameter: "converter.full_scale",
                value: full_scale,
                reason: "must be positive",
            });
        }
        Ok(Self { step, inv_step: 1.0 / step, full_scale })
    }

    /// The benchmark's converter: step `2⁻¹⁸`, saturation `±3.8`.
    pub fn benchmark() -> Self {
        Self { step: CONVERTER_STEP, inv_step: 1.0 / CONVERTER_STEP, full_scale: CONVERTER_FULL_SCALE }
    }
}

impl Process<f64> for Converter {
    #[inline]
    fn process(&mut self, x: f64) -> f64 {
        (self.step * (x * self.inv_step).round()).clamp(-self.full_scale, self.full_scale)
    }
}

/// Band-limited white noise in Simulink's sense, added to a signal sampled at the loop rate:
/// a new Gaussian sample of variance `power / hold_s` every `hold_s` seconds, held in between.
///
/// `process(x)` returns `x + n(t_k)` at loop sample `k` (`t_k = k·dt_s`), where `n(t)` is the
/// held sample `j = ⌊t/hold_s⌋`; samples falling between two loop instants are drawn and
/// discarded, so the stream of held values does not depend on the loop rate. A ChaCha8 stream
/// seeded with `seed` makes it reproducible.
#[derive(Clone, Debug, PartialEq)]
pub struct BandLimitedWhiteNoise {
    std_dev: f64,
    ratio: f64,
    rng: ChaCha8Rng,
    value: f64,
    drawn: u64,
    step: u64,
}

impl BandLimitedWhiteNoise {
    /// Noise of power `power` (signal unit² · s), held `hold_s`, read every `dt_s`.
    ///
    /// ```
    /// use rild_dsp::Process;
    /// use rild_studies::benchmark::signals::BandLimitedWhiteNoise;
    /// let mut n = BandLimitedWhiteNoise::new(1e-3, 2e-4, 1e-4, 7).unwrap();
    /// let (a, b) = (n.process(0.0), n.process(0.0));
    /// assert_eq!(a, b); // two loop samples inside one 0.2 ms hold
    /// ```
    pub fn new(power: f64, hold_s: f64, dt_s: f64, seed: u64) -> Result<Self, RthsError> {
        if !(power.is_finite() && power >= 0.0) {
            return Err(RthsError::Parameter {
                parameter: "noise.power",
                value: power,
                reason: "must be finite and non-negative",
            });
        }
        for (parameter, value) in [("noise.hold_s", hold_s), ("dt_s", dt_s)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(RthsError::Parameter { parameter, value, reason: "must be positive" });
            }
        }
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let std_dev = (power / hold_s).sqrt();
        let first: f64 = rng.sample(StandardNormal);
        Ok(Self { std_dev, ratio: dt_s / hold_s, rng, value: std_dev * first, drawn: 0, step: 0 })
    }

    /// Standard deviation of the held samples, `sqrt(power/hold_s)`.
    pub fn std_dev(&self) -> f64 {
        self.std_dev
    }
}

impl Process<f64> for BandLimitedWhiteNoise {
    #[inline]
    fn process(&mut self, x: f64) -> f64 {
        // Index of the hold interval containing t_k; the tiny offset keeps instants that fall
        // exactly on a boundary (k·dt = j·hold in exact arithmetic) in the later interval.
        let j = (self.step as f64 * self.ratio + 1e-9).floor() as u64;
        while self.drawn < j {
            let n: f64 = self.rng.sample(StandardNormal);
            self.value = self.std_dev * n;
            self.drawn += 1;
        }
        self.step += 1;
        x + self.value
    }
}
