//! The controller cases the QEMU firmware (`src/bin/qemu.rs`) and the host replay
//! (`src/bin/host.rs`) both run, so the target and the host execute the same source, built
//! from the same `Cargo.lock`.
//!
//! One case is one loop sample of one controller or tracking law in `f32` at 2 kHz: an
//! [`Input`] row (the recorded sensors) in, an [`Output`] row out. Each case's step is its own
//! `#[inline(never)]` function, so its code size can be read from the ELF's symbol table.

#![no_std]

use rild_control::{
    AdaptiveCfb, AdaptiveCfbConfig, CfbConfig, ClippedOptimalConfig, CommandUnit, ControlError,
    FrequencyEstimator, LagAwareTrackingConfig, McfbConfig, Measurement, MrDamperModel,
    MrVoltageInverseConfig, OverdrivenClippedConfig, QuarterCarConfig, QuarterCarKalmanConfig, TrackingInput,
    UpdateSchedule,
};
use rild_dsp::Process;

/// Loop period (s): 2 kHz.
pub const DT_S: f64 = 0.0005;
/// Adaptive window capacity: 250 Hz × 4 s + 1, the base-isolated study's window.
pub const WINDOW: usize = 1001;

/// Columns of one input row (all `f32`, SI units).
pub mod column {
    /// Device relative displacement `x` (m).
    pub const DISPLACEMENT: usize = 0;
    /// Device relative velocity `v` (m/s).
    pub const VELOCITY: usize = 1;
    /// Device relative acceleration `a` (m/s²).
    pub const ACCELERATION: usize = 2;
    /// Absolute acceleration of the moving mass (m/s²): the accelerometer the Kalman estimator reads.
    pub const ABSOLUTE_ACCELERATION: usize = 3;
    /// Desired force `f_d` (N) for the tracking laws.
    pub const DESIRED_FORCE: usize = 4;
    /// Measured device force `f_m` (N), resisting-force convention.
    pub const MEASURED_FORCE: usize = 5;
}

/// Values per input row.
pub const INPUT_FIELDS: usize = 6;
/// Values per output row: the case's command or force, and one internal quantity worth logging.
pub const OUTPUT_FIELDS: usize = 2;
/// One input row.
pub type Input = [f32; INPUT_FIELDS];
/// One output row.
pub type Output = [f32; OUTPUT_FIELDS];

/// Magic of an input file: header `magic, case: u32, samples: u32`, then `samples` rows of
/// [`INPUT_FIELDS`] little-endian `f32`.
pub const INPUT_MAGIC: [u8; 8] = *b"RILDFWI1";
/// Magic of an output file: header `magic, case: u32, samples: u32`, then `samples` rows of
/// [`OUTPUT_FIELDS`] little-endian `f32`.
pub const OUTPUT_MAGIC: [u8; 8] = *b"RILDFWO1";
/// Header length of both files (bytes).
pub const HEADER_BYTES: usize = 16;

/// What one run computes per sample.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Case {
    /// Nothing: the dispatch and timing overhead every other case is measured against.
    Null,
    /// Fixed CFB at 0.25 Hz, clipped to the dissipative quadrants; logs `x̃`.
    Cfb,
    /// Adaptive CFB, V-D estimator; logs `ω̂` (rad/s).
    AdaptiveVd,
    /// Adaptive CFB, A-D estimator; logs `ω̂`.
    AdaptiveAd,
    /// Adaptive CFB, tracking-resonator estimator; logs `ω̂`.
    AdaptiveResonator,
    /// Quarter-car Kalman estimator chained into MCFB (fed back its own last force); logs the
    /// estimated relative velocity.
    KalmanMcfb,
    /// Small MR damper's voltage inverse; logs 0.
    MrInverse,
    /// Clipped-optimal on/off current law; logs 0.
    ClippedOptimal,
    /// Over-/back-driven clipped law driving a simulated coil; logs the coil current (A).
    OverdrivenClipped,
    /// Lag-aware model-based law (the studies' tuning) driving a simulated coil; logs the coil current.
    LagAware,
    /// Lag-aware law with its integral force correction on; logs the coil current.
    LagAwareCorrected,
    /// Panics on the first sample: proves that the panic handler reports.
    PanicSelfTest,
}

impl Case {
    /// Every case, in index order.
    pub const ALL: [Self; 12] = [
        Self::Null,
        Self::Cfb,
        Self::AdaptiveVd,
        Self::AdaptiveAd,
        Self::AdaptiveResonator,
        Self::KalmanMcfb,
        Self::MrInverse,
        Self::ClippedOptimal,
        Self::OverdrivenClipped,
        Self::LagAware,
        Self::LagAwareCorrected,
        Self::PanicSelfTest,
    ];

    /// The case's command-line and file name.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Null => "null",
            Self::Cfb => "cfb",
            Self::AdaptiveVd => "adaptive-vd",
            Self::AdaptiveAd => "adaptive-ad",
            Self::AdaptiveResonator => "adaptive-res",
            Self::KalmanMcfb => "kalman-mcfb",
            Self::MrInverse => "mr-inverse",
            Self::ClippedOptimal => "clipped-optimal",
            Self::OverdrivenClipped => "overdriven-clipped",
            Self::LagAware => "lag-aware",
            Self::LagAwareCorrected => "lag-aware-corrected",
            Self::PanicSelfTest => "panic-self-test",
        }
    }

    /// The case's index in [`Case::ALL`] (the number in the file header).
    pub fn index(self) -> u32 {
        let i = Self::ALL.iter().position(|c| *c == self).unwrap_or(usize::MAX);
        u32::try_from(i).unwrap_or(u32::MAX)
    }

    /// The case with header number `index`.
    pub fn from_index(index: u32) -> Option<Self> {
        usize::try_from(index).ok().and_then(|i| Self::ALL.get(i).copied())
    }

    /// The case named `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.iter().copied().find(|c| c.name() == name)
    }
}

/// A coil `L di/dt = v − R i` under zero-order hold, closing the loop of the voltage laws.
#[derive(Clone, Copy, Debug)]
pub struct Coil {
    rho: f32,
    gain: f32,
    current_a: f32,
}

impl Coil {
    fn new(resistance_ohm: f64, inductance_h: f64) -> Self {
        let rho = libm::exp(-resistance_ohm * DT_S / inductance_h);
        Self { rho: rho as f32, gain: ((1.0 - rho) / resistance_ohm) as f32, current_a: 0.0 }
    }

    #[inline]
    fn step(&mut self, volts: f32) {
        self.current_a = self.rho * self.current_a + self.gain * volts;
    }
}

/// The built state of one case.
#[allow(clippy::large_enum_variant, reason = "one runner lives for the whole run")]
#[derive(Clone, Debug)]
pub enum Runner {
    /// [`Case::Null`].
    Null,
    /// [`Case::Cfb`].
    Cfb(rild_control::Cfb<f32>),
    /// [`Case::AdaptiveVd`], [`Case::AdaptiveAd`], [`Case::AdaptiveResonator`].
    Adaptive(AdaptiveCfb<f32, WINDOW>),
    /// [`Case::KalmanMcfb`]: estimator, controller and the last force.
    KalmanMcfb(rild_control::QuarterCarKalman<f32>, rild_control::Mcfb<f32>, f32),
    /// [`Case::MrInverse`].
    MrInverse(rild_control::MrVoltageInverse<f32>),
    /// [`Case::ClippedOptimal`].
    ClippedOptimal(rild_control::ClippedOptimal<f32>),
    /// [`Case::OverdrivenClipped`].
    Overdriven(rild_control::OverdrivenClipped<f32>, Coil),
    /// [`Case::LagAware`], [`Case::LagAwareCorrected`].
    LagAware(rild_control::LagAwareTracking<f32>, Coil),
    /// [`Case::PanicSelfTest`].
    PanicSelfTest,
}

fn adaptive(estimator: FrequencyEstimator) -> Result<Runner, ControlError> {
    let config = AdaptiveCfbConfig {
        loss_factor: 0.6,
        stiffness_n_per_m: 4.93e4,
        estimator,
        nominal_frequency_hz: 0.25,
        sampling_rate_hz: 250.0,
        sampling_range_s: 4.0,
        min_frequency_hz: 0.1,
        max_frequency_hz: 5.0,
        min_rms_displacement_m: 1e-4,
        clip_to_dissipative: true,
        warm_up: rild_control::WarmUp::HoldNominal,
    };
    Ok(Runner::Adaptive(config.build::<f32, WINDOW>(DT_S)?.with_schedule(UpdateSchedule::Spread)))
}

fn lag_aware(corrected: bool) -> Result<Runner, ControlError> {
    let model = MrDamperModel::default();
    let mut config = LagAwareTrackingConfig::for_model(model, 0.0);
    if corrected {
        // Half the largest gain the configuration accepts.
        config.force_correction_per_s =
            0.125 / (config.field_response_time_s + config.current_response_time_s + 2.0 * DT_S);
    }
    Ok(Runner::LagAware(
        config.build::<f32>(DT_S)?,
        Coil::new(model.coil_resistance_ohm, model.coil_inductance_h),
    ))
}

impl Runner {
    /// Builds `case` (validates its configuration once, as a board would at start-up).
    ///
    /// # Errors
    /// The controller's configuration error (none for the fixed configurations here).
    pub fn new(case: Case) -> Result<Self, ControlError> {
        let overdriven = OverdrivenClippedConfig {
            coil_resistance_ohm: 4.0,
            coil_inductance_h: 0.2,
            max_voltage_v: 48.0,
            max_current_a: 2.5,
            deadband_n: 2000.0,
        };
        Ok(match case {
            Case::Null => Self::Null,
            Case::Cfb => Self::Cfb(
                CfbConfig {
                    loss_factor: 0.6,
                    stiffness_n_per_m: 4.93e4,
                    frequency_hz: 0.25,
                    clip_to_dissipative: true,
                }
                .build(DT_S)?,
            ),
            Case::AdaptiveVd => adaptive(FrequencyEstimator::VelocityDisplacement)?,
            Case::AdaptiveAd => adaptive(FrequencyEstimator::AccelerationDisplacement)?,
            Case::AdaptiveResonator => adaptive(FrequencyEstimator::Resonator)?,
            Case::KalmanMcfb => {
                let quarter_car = QuarterCarConfig::STUDY;
                let kalman = QuarterCarKalmanConfig {
                    quarter_car,
                    road_velocity_density_m2_per_s: 1e-3,
                    accelerometer_noise_m_per_s2: 0.05,
                }
                .build(DT_S)?;
                let mcfb = McfbConfig {
                    quarter_car,
                    loss_factor: 0.6,
                    first_mode_weight: 1.0,
                    second_mode_weight: 1.0,
                    clip_to_dissipative: true,
                }
                .build(DT_S)?;
                Self::KalmanMcfb(kalman, mcfb, 0.0)
            }
            Case::MrInverse => Self::MrInverse(MrVoltageInverseConfig::default().build(DT_S)?),
            Case::ClippedOptimal => Self::ClippedOptimal(
                ClippedOptimalConfig { on_command: 2.5, unit: CommandUnit::Amperes }.build(DT_S)?,
            ),
            Case::OverdrivenClipped => Self::Overdriven(
                overdriven.build(DT_S)?,
                Coil::new(overdriven.coil_resistance_ohm, overdriven.coil_inductance_h),
            ),
            Case::LagAware => lag_aware(false)?,
            Case::LagAwareCorrected => lag_aware(true)?,
            Case::PanicSelfTest => Self::PanicSelfTest,
        })
    }

    /// Bytes of state the case keeps between samples (the controller objects).
    pub fn state_bytes(&self) -> usize {
        match self {
            Self::Null | Self::PanicSelfTest => 0,
            Self::Cfb(c) => size_of_val(c),
            Self::Adaptive(c) => size_of_val(c),
            Self::KalmanMcfb(k, m, f) => size_of_val(k) + size_of_val(m) + size_of_val(f),
            Self::MrInverse(l) => size_of_val(l),
            Self::ClippedOptimal(l) => size_of_val(l),
            Self::Overdriven(l, c) => size_of_val(l) + size_of_val(c),
            Self::LagAware(l, c) => size_of_val(l) + size_of_val(c),
        }
    }

    /// One loop sample.
    #[inline]
    pub fn step(&mut self, row: &Input) -> Output {
        match self {
            Self::Null => [0.0; OUTPUT_FIELDS],
            Self::Cfb(c) => step_cfb(c, row),
            Self::Adaptive(c) => step_adaptive(c, row),
            Self::KalmanMcfb(k, m, f) => step_kalman_mcfb(k, m, f, row),
            Self::MrInverse(l) => step_mr_inverse(l, row),
            Self::ClippedOptimal(l) => step_clipped_optimal(l, row),
            Self::Overdriven(l, c) => step_overdriven(l, c, row),
            Self::LagAware(l, c) => step_lag_aware(l, c, row),
            Self::PanicSelfTest => step_panic(row),
        }
    }
}

#[inline]
fn get(row: &Input, column: usize) -> f32 {
    row.get(column).copied().unwrap_or(f32::NAN)
}

#[inline]
fn device(row: &Input) -> Measurement<f32> {
    Measurement::device(
        get(row, column::DISPLACEMENT),
        get(row, column::VELOCITY),
        get(row, column::ACCELERATION),
        get(row, column::MEASURED_FORCE),
    )
}

#[inline]
fn tracking(row: &Input, scale: f32, coil_current_a: f32) -> TrackingInput<f32> {
    TrackingInput {
        desired_force_n: scale * get(row, column::DESIRED_FORCE),
        measured_force_n: scale * get(row, column::MEASURED_FORCE),
        velocity_m_per_s: get(row, column::VELOCITY),
        coil_current_a,
    }
}

#[inline(never)]
fn step_cfb(c: &mut rild_control::Cfb<f32>, row: &Input) -> Output {
    let force = c.process(device(row));
    [force, c.preceded_displacement_m()]
}

#[inline(never)]
fn step_adaptive(c: &mut AdaptiveCfb<f32, WINDOW>, row: &Input) -> Output {
    let force = c.process(device(row));
    [force, c.estimate_rad_s()]
}

#[inline(never)]
fn step_kalman_mcfb(
    kalman: &mut rild_control::QuarterCarKalman<f32>,
    mcfb: &mut rild_control::Mcfb<f32>,
    last_force_n: &mut f32,
    row: &Input,
) -> Output {
    let measured = Measurement {
        sprung_acceleration_m_per_s2: get(row, column::ABSOLUTE_ACCELERATION),
        force_n: *last_force_n,
        ..Measurement::default()
    };
    let estimate = kalman.process(measured);
    let force = mcfb.process(estimate);
    *last_force_n = force;
    [force, estimate.velocity_m_per_s]
}

/// The small damper's forces are about 1/200 of the recorded 200 kN-class ones.
const SMALL_DAMPER_SCALE: f32 = 5e-3;

#[inline(never)]
fn step_mr_inverse(law: &mut rild_control::MrVoltageInverse<f32>, row: &Input) -> Output {
    [law.process(tracking(row, SMALL_DAMPER_SCALE, 0.0)), 0.0]
}

#[inline(never)]
fn step_clipped_optimal(law: &mut rild_control::ClippedOptimal<f32>, row: &Input) -> Output {
    [law.process(tracking(row, 1.0, 0.0)), 0.0]
}

#[inline(never)]
fn step_overdriven(law: &mut rild_control::OverdrivenClipped<f32>, coil: &mut Coil, row: &Input) -> Output {
    let volts = law.process(tracking(row, 1.0, coil.current_a));
    coil.step(volts);
    [volts, coil.current_a]
}

#[inline(never)]
fn step_lag_aware(law: &mut rild_control::LagAwareTracking<f32>, coil: &mut Coil, row: &Input) -> Output {
    let volts = law.process(tracking(row, 1.0, coil.current_a));
    coil.step(volts);
    [volts, coil.current_a]
}

#[inline(never)]
fn step_panic(row: &Input) -> Output {
    // The input decides, so the compiler cannot prove the panic and drop the other cases' code.
    assert!(row.len() != INPUT_FIELDS, "deliberate panic: the panic handler's self-test");
    [0.0; OUTPUT_FIELDS]
}

/// Reads the little-endian `u32` at `offset` of `bytes`.
pub fn read_u32(bytes: &[u8], offset: usize) -> Option<u32> {
    let b = bytes.get(offset..offset.checked_add(4)?)?;
    Some(u32::from_le_bytes([*b.first()?, *b.get(1)?, *b.get(2)?, *b.get(3)?]))
}

/// Parses an input header: `(case, samples)`.
pub fn parse_input_header(header: &[u8]) -> Option<(Case, u32)> {
    if header.get(..8)? != INPUT_MAGIC {
        return None;
    }
    Some((Case::from_index(read_u32(header, 8)?)?, read_u32(header, 12)?))
}

/// The output header for `case` and `samples`.
pub fn output_header(case: Case, samples: u32) -> [u8; HEADER_BYTES] {
    let mut h = [0; HEADER_BYTES];
    let (magic, rest) = h.split_at_mut(8);
    magic.copy_from_slice(&OUTPUT_MAGIC);
    let (c, n) = rest.split_at_mut(4);
    c.copy_from_slice(&case.index().to_le_bytes());
    n.copy_from_slice(&samples.to_le_bytes());
    h
}

/// Decodes one input row from `INPUT_FIELDS × 4` little-endian bytes.
pub fn decode_row(bytes: &[u8]) -> Input {
    let mut row = [f32::NAN; INPUT_FIELDS];
    for (value, chunk) in row.iter_mut().zip(bytes.chunks_exact(4)) {
        if let [a, b, c, d] = *chunk {
            *value = f32::from_le_bytes([a, b, c, d]);
        }
    }
    row
}

/// Encodes one output row into `OUTPUT_FIELDS × 4` little-endian bytes.
pub fn encode_row(row: &Output, bytes: &mut [u8]) {
    for (value, chunk) in row.iter().zip(bytes.chunks_exact_mut(4)) {
        chunk.copy_from_slice(&value.to_le_bytes());
    }
}
