//! Tracking controllers on the benchmark: its sample controller, and the project's
//! compensators tuned once, from the nominal plant only, for all four cases.

use rild_devices::BenchmarkPlantConfig;
use rild_dsp::{Complex, ContinuousFirstOrder, FirstOrder, Pi, PiCoefficients, Process};

use rild_rths::RthsError;
use rild_rths::compensator::{
    AdaptiveFeedForward, AdaptiveFeedForwardConfig, AdaptiveModelBased, AdaptiveModelBasedConfig,
    Compensator, CompensatorInput, ModelBasedFeedForward, PolynomialExtrapolation,
};

/// Proportional gain of the sample controller, `G_C(s) = 2 + 95/s`.
pub const SAMPLE_KP: f64 = 2.0;
/// Integral gain of the sample controller (1/s).
pub const SAMPLE_KI_PER_S: f64 = 95.0;
/// Numerator `[b₁ (s), b₀]` of the sample pre-filter `G_T(s) = (50.8316 s + 8570.397)/(s + 8570.397)`.
pub const SAMPLE_LEAD_NUMERATOR: [f64; 2] = [50.8316, 8570.397];
/// Denominator `[a₁ (s), a₀]` of the sample pre-filter.
pub const SAMPLE_LEAD_DENOMINATOR: [f64; 2] = [1.0, 8570.397];

fn dsp_error(parameter: &'static str, e: rild_dsp::ConfigError) -> RthsError {
    RthsError::Component { component: parameter, message: e.to_string() }
}

/// The benchmark's sample tracking controller: `u = G_C(s)·(G_T(s)·y − x_m)`, a PI on the
/// error between the phase-lead pre-filtered target `y` and the measured displacement `x_m`,
/// both Tustin-discretised at the loop rate.
#[derive(Clone, Copy, Debug)]
pub struct SampleController {
    lead: FirstOrder<f64>,
    pi: Pi<f64>,
}

impl SampleController {
    /// The published controller at step `dt_s` (1/4096 s).
    ///
    /// ```
    /// use rild_studies::benchmark::controller::SampleController;
    /// use rild_rths::compensator::{CompensatorInput, Compensator};
    /// use rild_dsp::Process;
    /// let mut c = SampleController::new(1.0 / 4096.0).unwrap();
    /// // First sample: Tustin lead b₀·y, then PI (K_p + K_iΔt/2)·e.
    /// let u = c.process(CompensatorInput { target_m: 1e-3, ..Default::default() });
    /// assert!(u > 0.05);
    /// ```
    pub fn new(dt_s: f64) -> Result<Self, RthsError> {
        Self::with_gains(SAMPLE_KP, SAMPLE_KI_PER_S, SAMPLE_LEAD_NUMERATOR, SAMPLE_LEAD_DENOMINATOR, dt_s)
    }

    /// Any PI gains and first-order pre-filter `(b₁ s + b₀)/(a₁ s + a₀)`.
    pub fn with_gains(
        kp: f64,
        ki_per_s: f64,
        numerator: [f64; 2],
        denominator: [f64; 2],
        dt_s: f64,
    ) -> Result<Self, RthsError> {
        let lead = ContinuousFirstOrder::new(numerator, denominator)
            .and_then(|g| g.tustin(dt_s))
            .map_err(|e| dsp_error("sample controller pre-filter", e))?;
        let pi = PiCoefficients::new(kp, ki_per_s, dt_s).map_err(|e| dsp_error("sample controller PI", e))?;
        Ok(Self { lead: FirstOrder::new(lead), pi: Pi::new(pi) })
    }
}

impl Process<CompensatorInput, f64> for SampleController {
    #[inline]
    fn process(&mut self, x: CompensatorInput) -> f64 {
        let r = self.lead.process(x.target_m);
        self.pi.process(r - x.measured_m)
    }
}

impl Compensator for SampleController {
    fn describe(&self) -> String {
        let pi = self.pi.coefficients();
        format!("sample(PI {}+{}/s, lead (50.8316s+8570.397)/(s+8570.397), Tustin)", pi.kp(), pi.ki_per_s())
    }
}

/// Discrete frequency response `G_d(e^{iωΔt})` of a benchmark plant from the held command to
/// the measured displacement `x_m` sampled one step later: the exact zero-order-hold model
/// the loop runs, `g·c_x (zI − A_d)⁻¹ b_d` with `c_x` picking the specimen displacement.
pub fn plant_response(
    plant: &BenchmarkPlantConfig,
    dt_s: f64,
    frequency_hz: f64,
) -> Result<Complex<f64>, RthsError> {
    let built = plant
        .build(dt_s)
        .map_err(|e| RthsError::Component { component: "benchmark plant", message: e.to_string() })?;
    let (ad, bd) = built.discrete_matrices();
    let z = Complex::from_polar(1.0, 2.0 * core::f64::consts::PI * frequency_hz * dt_s);
    let mut m = [[Complex::new(0.0, 0.0); 6]; 5];
    for i in 0..5 {
        for j in 0..5 {
            m[i][j] = Complex::from(-ad[i][j]) + if i == j { z } else { Complex::new(0.0, 0.0) };
        }
        m[i][5] = Complex::from(bd[i]);
    }
    // Gaussian elimination with partial pivoting on the augmented 5×6 system.
    for col in 0..5 {
        let pivot = (col..5).max_by(|&a, &b| m[a][col].norm().total_cmp(&m[b][col].norm())).unwrap_or(col);
        m.swap(col, pivot);
        let p = m[col][col];
        if p.norm() == 0.0 {
            return Err(RthsError::Parameter {
                parameter: "frequency_hz",
                value: frequency_hz,
                reason: "plant has a pole on the unit circle there",
            });
        }
        for r in col + 1..5 {
            let f = m[r][col] / p;
            for c in col..6 {
                let v = m[col][c];
                m[r][c] -= f * v;
            }
        }
    }
    let mut x = [Complex::new(0.0, 0.0); 5];
    for r in (0..5).rev() {
        let s = (r + 1..5).fold(m[r][5], |s, c| s - m[r][c] * x[c]);
        x[r] = s / m[r][r];
    }
    Ok(x[3] * built.output_gain())
}

/// Fits the inverse-model coefficients `c` of `u = c₀y + c₁ẏ + c₂ÿ + c₃·∇ÿ/Δt` (the last term
/// the backward difference of the target acceleration, as [`ModelBasedFeedForward`] forms it)
/// so that the loop from target to measured displacement has unit response over
/// `0 < f ≤ band_hz`: weighted least squares on `G_d(e^{iωΔt})·F(iω) − 1` at 200 frequencies,
/// with `c₀ = 1/G_d(1)` pinned so the static gain is exact. `terms` is 3 (no jerk term) or 4.
///
/// ```
/// use rild_devices::BenchmarkPlantConfig;
/// use rild_studies::benchmark::controller::fit_inverse;
/// let c = fit_inverse(&BenchmarkPlantConfig::default(), 1.0 / 4096.0, 20.0, 4).unwrap();
/// assert!((c[0] - 1.0 / 1.007514).abs() < 1e-6);
/// ```
pub fn fit_inverse(
    plant: &BenchmarkPlantConfig,
    dt_s: f64,
    band_hz: f64,
    terms: usize,
) -> Result<[f64; 4], RthsError> {
    if !(3..=4).contains(&terms) {
        return Err(RthsError::Parameter {
            parameter: "fit.terms",
            value: terms as f64,
            reason: "must be 3 or 4",
        });
    }
    if !(band_hz.is_finite() && band_hz > 0.0 && band_hz < 0.5 / dt_s) {
        return Err(RthsError::Parameter {
            parameter: "fit.band_hz",
            value: band_hz,
            reason: "must lie in (0, Nyquist)",
        });
    }
    let c0 = 1.0 / plant_response(plant, dt_s, 0.0)?.re;
    let free = terms - 1;
    // Normal equations of the real least-squares problem in c₁…c₃ (real and imaginary parts).
    let mut ata = [[0.0; 3]; 3];
    let mut atb = [0.0; 3];
    let points = 200_u32;
    for p in 1..=points {
        let f = band_hz * f64::from(p) / f64::from(points);
        let g = plant_response(plant, dt_s, f)?;
        let s = Complex::new(0.0, 2.0 * core::f64::consts::PI * f);
        let backward = (Complex::from(1.0) - (-s * dt_s).exp()) / dt_s;
        let basis = [g * s, g * s * s, g * backward * s * s];
        let residual = Complex::from(1.0) - g * c0;
        for i in 0..free {
            for j in 0..free {
                ata[i][j] += basis[i].re * basis[j].re + basis[i].im * basis[j].im;
            }
            atb[i] += basis[i].re * residual.re + basis[i].im * residual.im;
        }
    }
    let solution = solve_small(&ata, &atb, free).ok_or(RthsError::Parameter {
        parameter: "fit.band_hz",
        value: band_hz,
        reason: "inverse fit is singular",
    })?;
    let mut c = [c0, 0.0, 0.0, 0.0];
    c[1..=free].copy_from_slice(&solution[..free]);
    Ok(c)
}

fn solve_small(a: &[[f64; 3]; 3], b: &[f64; 3], n: usize) -> Option<[f64; 3]> {
    let mut m = [[0.0; 4]; 3];
    for i in 0..n {
        m[i][..n].copy_from_slice(&a[i][..n]);
        m[i][3] = b[i];
    }
    for col in 0..n {
        let pivot = (col..n).max_by(|&x, &y| m[x][col].abs().total_cmp(&m[y][col].abs()))?;
        m.swap(col, pivot);
        if m[col][col] == 0.0 {
            return None;
        }
        for r in col + 1..n {
            let f = m[r][col] / m[col][col];
            for c in col..4 {
                m[r][c] -= f * m[col][c];
            }
        }
    }
    let mut x = [0.0; 3];
    for r in (0..n).rev() {
        let s = (r + 1..n).fold(m[r][3], |s, c| s - m[r][c] * x[c]);
        x[r] = s / m[r][r];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Model-based feed-forward (the inverse of the identified nominal plant, [`fit_inverse`])
/// plus PI feedback on the tracking error `y − x_m`:
/// `u = c₀y + c₁ẏ + c₂ÿ + c₃∇ÿ/Δt + K_p e + K_i ∫e`.
///
/// The feed-forward does the tracking; the integral removes what the model misses on a
/// perturbed plant (its static gain varies by ±0.7 % over the benchmark's uncertainty) and the
/// small proportional term damps the remaining low-frequency error without amplifying the
/// 0.018 mm measurement noise much.
#[derive(Clone, Copy, Debug)]
pub struct FeedForwardPi {
    feed_forward: ModelBasedFeedForward,
    pi: Pi<f64>,
}

impl FeedForwardPi {
    /// From inverse-model coefficients and PI gains, at step `dt_s`.
    ///
    /// ```
    /// use rild_studies::benchmark::controller::FeedForwardPi;
    /// let c = FeedForwardPi::new([1.0, 0.02, 1e-4, 0.0], 0.2, 20.0, 1.0 / 4096.0).unwrap();
    /// assert_eq!(c.coefficients()[1], 0.02);
    /// ```
    pub fn new(coefficients: [f64; 4], kp: f64, ki_per_s: f64, dt_s: f64) -> Result<Self, RthsError> {
        let feed_forward = ModelBasedFeedForward::from_coefficients(coefficients, 0.0, dt_s)?;
        let pi = PiCoefficients::new(kp, ki_per_s, dt_s).map_err(|e| dsp_error("feed-forward PI", e))?;
        Ok(Self { feed_forward, pi: Pi::new(pi) })
    }

    /// Inverse-model coefficients `[c₀, c₁ (s), c₂ (s²), c₃ (s³)]`.
    pub fn coefficients(&self) -> [f64; 4] {
        self.feed_forward.coefficients()
    }
}

impl Process<CompensatorInput, f64> for FeedForwardPi {
    #[inline]
    fn process(&mut self, x: CompensatorInput) -> f64 {
        self.feed_forward.process(x) + self.pi.process(x.target_m - x.measured_m)
    }
}

impl Compensator for FeedForwardPi {
    fn describe(&self) -> String {
        let [c0, c1, c2, c3] = self.coefficients();
        let pi = self.pi.coefficients();
        format!("ff-pi(c=[{c0:.6}, {c1:.5e}, {c2:.5e}, {c3:.5e}], PI {}+{}/s)", pi.kp(), pi.ki_per_s())
    }
}

/// The controllers the benchmark command compares.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ControllerKind {
    /// The benchmark's sample controller (PI + phase lead).
    Sample,
    /// Feed-forward inverse of the nominal plant + PI feedback ([`FeedForwardPi`]).
    FeedForwardPi,
    /// [`ModelBasedFeedForward`] with the same inverse and proportional feedback only.
    ModelBased,
    /// [`AdaptiveModelBased`] started from the 3-term inverse of the nominal plant.
    Adaptive,
    /// [`AdaptiveFeedForward`]: `model-based` plus the bounded error-driven correction.
    AdaptiveFeedForward,
    /// Third-order [`PolynomialExtrapolation`] over the nominal plant's delay at 3.4 Hz.
    Polynomial,
}

/// Band over which the project's controllers invert the nominal plant (Hz): it holds the
/// first two modes of every case (3.2–3.6 Hz and 14–16 Hz) and most of El Centro's energy.
pub const FIT_BAND_HZ: f64 = 20.0;
/// Frequency at which the polynomial extrapolator's delay is read off the nominal plant (Hz):
/// between the four cases' fundamental frequencies, 3.17–3.61 Hz.
pub const POLYNOMIAL_DELAY_FREQUENCY_HZ: f64 = 3.4;
/// PI feedback of [`ControllerKind::FeedForwardPi`]: `K_p`.
pub const FF_PI_KP: f64 = 0.2;
/// PI feedback of [`ControllerKind::FeedForwardPi`]: `K_i` (1/s).
pub const FF_PI_KI_PER_S: f64 = 20.0;
/// Proportional feedback of [`ControllerKind::ModelBased`].
pub const MODEL_BASED_KP: f64 = 0.2;
/// Adaptation of [`ControllerKind::AdaptiveFeedForward`]: NLMS step per sample (weights
/// settle in about 3/μ samples, 3.7 s at 4096 Hz), the running power's time constant (s), the
/// dead zone (m, about the 0.018 mm rms displacement noise), the excitation below which steps
/// shrink (m: the strong motion moves the specimen by millimetres) and the relative bounds
/// of the corrections of `c₀` (the static gain varies ±0.7 % over the uncertainty), `c₁`, `c₂`.
pub const ADAPTIVE_FF: (f64, f64, f64, f64, [f64; 3]) = (2e-4, 1.0, 2e-5, 1e-3, [0.02, 0.3, 0.5]);

/// What a benchmark controller stands for in the comparison: the stability count of our
/// compensators leaves the other two out and names them apart.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ControllerRole {
    /// The benchmark's own sample controller (the yardstick, not ours).
    Sample,
    /// The legacy RLS compensator of docs/rths.md §4 (`adaptive`), kept for comparison.
    Legacy,
    /// The project's compensators.
    Ours,
}

impl ControllerKind {
    /// Which group of the comparison the controller belongs to.
    pub fn role(self) -> ControllerRole {
        match self {
            Self::Sample => ControllerRole::Sample,
            Self::Adaptive => ControllerRole::Legacy,
            Self::FeedForwardPi | Self::ModelBased | Self::AdaptiveFeedForward | Self::Polynomial => {
                ControllerRole::Ours
            }
        }
    }

    /// Every controller, the sample first.
    pub const ALL: [Self; 6] = [
        Self::Sample,
        Self::FeedForwardPi,
        Self::ModelBased,
        Self::Adaptive,
        Self::AdaptiveFeedForward,
        Self::Polynomial,
    ];

    /// Command-line and JSON name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Sample => "sample",
            Self::FeedForwardPi => "ff-pi",
            Self::ModelBased => "model-based",
            Self::Adaptive => "adaptive",
            Self::AdaptiveFeedForward => "adaptive-ff",
            Self::Polynomial => "poly3",
        }
    }

    /// Parses a name of [`ControllerKind::name`].
    pub fn from_name(name: &str) -> Result<Self, RthsError> {
        Self::ALL.into_iter().find(|k| k.name() == name).ok_or_else(|| RthsError::Component {
            component: "controller",
            message: format!(
                "unknown controller {name:?}; expected one of {}",
                Self::ALL.map(Self::name).join(", ")
            ),
        })
    }

    /// Builds the controller at step `dt_s`; every project controller is derived from the
    /// nominal plant only, the same for all cases.
    pub fn build(self, dt_s: f64) -> Result<BenchmarkController, RthsError> {
        let nominal = BenchmarkPlantConfig::default();
        Ok(match self {
            Self::Sample => BenchmarkController::Sample(SampleController::new(dt_s)?),
            Self::FeedForwardPi => {
                let c = fit_inverse(&nominal, dt_s, FIT_BAND_HZ, 4)?;
                BenchmarkController::FeedForwardPi(FeedForwardPi::new(c, FF_PI_KP, FF_PI_KI_PER_S, dt_s)?)
            }
            Self::ModelBased => {
                let c = fit_inverse(&nominal, dt_s, FIT_BAND_HZ, 4)?;
                BenchmarkController::ModelBased(ModelBasedFeedForward::from_coefficients(
                    c,
                    MODEL_BASED_KP,
                    dt_s,
                )?)
            }
            Self::Adaptive => {
                let [c0, c1, c2, _] = fit_inverse(&nominal, dt_s, FIT_BAND_HZ, 3)?;
                let config = AdaptiveModelBasedConfig {
                    initial: [c0, c1, c2],
                    lower: [0.9 * c0, 0.5 * c1, 0.0],
                    upper: [1.1 * c0, 1.5 * c1, 3.0 * c2],
                    forgetting: 0.9995,
                    min_velocity_m_per_s: 1e-3,
                };
                BenchmarkController::Adaptive(config.build(dt_s)?)
            }
            Self::AdaptiveFeedForward => {
                let (step_size, power_time_constant_s, dead_zone_m, min_excitation_m, max_correction) =
                    ADAPTIVE_FF;
                let config = AdaptiveFeedForwardConfig {
                    coefficients: fit_inverse(&nominal, dt_s, FIT_BAND_HZ, 4)?,
                    feedback_gain: MODEL_BASED_KP,
                    step_size,
                    power_time_constant_s,
                    dead_zone_m,
                    min_excitation_m,
                    max_correction,
                };
                BenchmarkController::AdaptiveFeedForward(config.build(dt_s)?)
            }
            Self::Polynomial => {
                let f = POLYNOMIAL_DELAY_FREQUENCY_HZ;
                let g = plant_response(&nominal, dt_s, f)?;
                // Phase delay of the held-command plant, which includes the loop's own sample.
                let delay_ms = -g.arg() / (2.0 * core::f64::consts::PI * f) * 1e3;
                BenchmarkController::Polynomial(PolynomialExtrapolation::new(3, delay_ms, dt_s)?)
            }
        })
    }
}

/// Any of the compared controllers, so the loop is monomorphic and allocation-free.
#[derive(Clone, Copy, Debug)]
pub enum BenchmarkController {
    /// See [`ControllerKind::Sample`].
    Sample(SampleController),
    /// See [`ControllerKind::FeedForwardPi`].
    FeedForwardPi(FeedForwardPi),
    /// See [`ControllerKind::ModelBased`].
    ModelBased(ModelBasedFeedForward),
    /// See [`ControllerKind::Adaptive`].
    Adaptive(AdaptiveModelBased),
    /// See [`ControllerKind::AdaptiveFeedForward`].
    AdaptiveFeedForward(AdaptiveFeedForward),
    /// See [`ControllerKind::Polynomial`].
    Polynomial(PolynomialExtrapolation),
}

impl Process<CompensatorInput, f64> for BenchmarkController {
    #[inline]
    fn process(&mut self, x: CompensatorInput) -> f64 {
        match self {
            Self::Sample(c) => c.process(x),
            Self::FeedForwardPi(c) => c.process(x),
            Self::ModelBased(c) => c.process(x),
            Self::Adaptive(c) => c.process(x),
            Self::AdaptiveFeedForward(c) => c.process(x),
            Self::Polynomial(c) => c.process(x),
        }
    }
}

impl Compensator for BenchmarkController {
    fn describe(&self) -> String {
        match self {
            Self::Sample(c) => c.describe(),
            Self::FeedForwardPi(c) => c.describe(),
            Self::ModelBased(c) => c.describe(),
            Self::Adaptive(c) => c.describe(),
            Self::AdaptiveFeedForward(c) => c.describe(),
            Self::Polynomial(c) => c.describe(),
        }
    }
}
