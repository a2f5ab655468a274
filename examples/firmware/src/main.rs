//! Adaptive CFB on a Cortex-M4F: SysTick fires at the loop rate, the handler reads the device
//! displacement from the ADC, differentiates it for the V-D estimator, runs the controller in
//! `f32`, and writes the desired force (N, resisting-force convention) to the DAC.
//!
//! The ADC and DAC registers are simulated by atomics (a debugger, a DMA stream or a test
//! harness writes and reads them); everything else is what a real board would run.

#![no_std]
#![no_main]

use core::cell::RefCell;
use core::sync::atomic::{AtomicI32, AtomicU32, Ordering};

use cortex_m::interrupt::Mutex;
use cortex_m::peripheral::syst::SystClkSource;
use cortex_m_rt::{entry, exception};
use panic_halt as _;
use rild_control::{AdaptiveCfb, AdaptiveCfbConfig, FrequencyEstimator, Measurement, UpdateSchedule};
use rild_dsp::{BackwardDifference, Process};

/// Core clock (Hz) and loop rate (Hz): SysTick reloads every `CLOCK_HZ / LOOP_HZ` cycles.
const CLOCK_HZ: u32 = 168_000_000;
const LOOP_HZ: u32 = 2000;
const DT_S: f32 = 1.0 / LOOP_HZ as f32;
/// 250 Hz × 4 s + 1 samples: the base-isolated study's window.
const WINDOW: usize = 1001;
/// ADC: signed 16-bit counts over ±0.4 m (the damper's stroke).
const METRES_PER_COUNT: f32 = 0.4 / 32768.0;
/// DAC: 1 count = 1 N.
const NEWTONS_PER_COUNT: f32 = 1.0;

/// Simulated ADC data register (displacement counts).
static ADC_DISPLACEMENT: AtomicI32 = AtomicI32::new(0);
/// Simulated DAC data register (desired force counts).
static DAC_FORCE: AtomicI32 = AtomicI32::new(0);
/// Frequency estimate (f32 bits, rad/s), for a debugger to log.
static ESTIMATE_RAD_S: AtomicU32 = AtomicU32::new(0);

struct Loop {
    controller: AdaptiveCfb<f32, WINDOW>,
    velocity: BackwardDifference<f32>,
}

static LOOP: Mutex<RefCell<Option<Loop>>> = Mutex::new(RefCell::new(None));

#[entry]
fn main() -> ! {
    let config = AdaptiveCfbConfig {
        loss_factor: 0.6,
        stiffness_n_per_m: 4.93e4,
        estimator: FrequencyEstimator::VelocityDisplacement,
        nominal_frequency_hz: 0.25,
        sampling_rate_hz: 250.0,
        sampling_range_s: 4.0,
        min_frequency_hz: 0.1,
        max_frequency_hz: 5.0,
        min_rms_displacement_m: 1e-4,
        clip_to_dissipative: true,
        warm_up: rild_control::WarmUp::HoldNominal,
    };
    // Configuration is checked once here; on a bad configuration the board stays passive. The
    // estimator's work is spread over the loop steps between its samples (bounded worst step).
    let built = config
        .build::<f32, WINDOW>(f64::from(DT_S))
        .ok()
        .map(|c| c.with_schedule(UpdateSchedule::Spread))
        .zip(BackwardDifference::new(1, 1, DT_S).ok());
    if let Some((controller, velocity)) = built {
        cortex_m::interrupt::free(|cs| LOOP.borrow(cs).replace(Some(Loop { controller, velocity })));
    }
    if let Some(mut peripherals) = cortex_m::Peripherals::take() {
        peripherals.SYST.set_clock_source(SystClkSource::Core);
        peripherals.SYST.set_reload(CLOCK_HZ / LOOP_HZ - 1);
        peripherals.SYST.clear_current();
        peripherals.SYST.enable_counter();
        peripherals.SYST.enable_interrupt();
    }
    loop {
        cortex_m::asm::wfi();
    }
}

#[exception]
fn SysTick() {
    cortex_m::interrupt::free(|cs| {
        if let Some(state) = LOOP.borrow(cs).borrow_mut().as_mut() {
            let x = ADC_DISPLACEMENT.load(Ordering::Relaxed) as f32 * METRES_PER_COUNT;
            let v = state.velocity.process(x);
            let force = state.controller.process(Measurement::device(x, v, 0.0, 0.0));
            DAC_FORCE.store((force / NEWTONS_PER_COUNT) as i32, Ordering::Relaxed);
            ESTIMATE_RAD_S.store(state.controller.estimate_rad_s().to_bits(), Ordering::Relaxed);
        }
    });
}
