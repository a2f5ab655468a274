//! The loop family: every fixed-step loop of the runtime (the actuator loop of
//! [`crate::hybrid`], the shake-table loop, the purely numerical loop, the RTHS benchmark's loop)
//! has the same step verb, `process(ẍ_g) -> Option<Trip>`, records into a preallocated
//! [`Recorder`] and stops on an interlock [`Trip`]. Running a whole record, with or without
//! pacing against the wall clock, is written once here for all of them.

use rild_dsp::Process;

use crate::interlock::Trip;
use crate::latency::LatencyReport;
use crate::recorder::Recorder;

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Outcome {
    /// Every sample of the excitation was run.
    Completed,
    /// An interlock stopped the run; everything before it is recorded.
    Stopped(Trip),
}

/// How a paced run waits for each step's release time.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Pacing {
    /// Busy-wait on the clock (one core fully used): what a soft real-time loop on a
    /// general-purpose OS does when it owns a core. It misses far fewer deadlines than
    /// `Sleep`, whose wake-up latency is the scheduler's (crate README, "Paced mode").
    #[default]
    Spin,
    /// Sleep until 100 µs before the release time, then spin.
    Sleep,
}

/// Steps between two progress reports of [`FixedStepLoop::run`].
pub const PROGRESS_INTERVAL: usize = 65_536;

/// A fixed-step loop. `process(ẍ_g)` runs one sample under ground acceleration `ẍ_g` (m/s²)
/// and returns the trip when an interlock fired (the sample stays recorded). It never
/// allocates after construction.
pub trait FixedStepLoop: Process<f64, Option<Trip>> {
    /// Loop step (s).
    fn dt_s(&self) -> f64;

    /// Everything recorded so far.
    fn recorder(&self) -> &Recorder;

    /// Runs the whole excitation, or until an interlock trips or a stop is requested
    /// ([`crate::interrupt`], checked before every step); `on_progress(k)` is called every
    /// [`PROGRESS_INTERVAL`] samples. Allocation-free.
    fn run(&mut self, ground_acceleration_m_per_s2: &[f64], mut on_progress: impl FnMut(usize)) -> Outcome
    where
        Self: Sized,
    {
        for (k, ag) in ground_acceleration_m_per_s2.iter().enumerate() {
            if crate::interrupt::requested() {
                return Outcome::Stopped(Trip::interrupted(k as f64 * self.dt_s()));
            }
            if let Some(trip) = self.process(*ag) {
                return Outcome::Stopped(trip);
            }
            if k % PROGRESS_INTERVAL == 0 {
                on_progress(k);
            }
        }
        Outcome::Completed
    }

    /// Runs against the wall clock: step `k` may start no earlier than `k·Δt` after the start,
    /// waiting as `pacing` says. A step that finishes after its successor's start time is a
    /// deadline miss. `latencies_ns` must hold one slot per step (allocated by the caller
    /// beforehand, so the loop itself allocates nothing).
    fn run_paced(
        &mut self,
        ground_acceleration_m_per_s2: &[f64],
        latencies_ns: &mut [u64],
        pacing: Pacing,
    ) -> (Outcome, LatencyReport)
    where
        Self: Sized,
    {
        use std::time::{Duration, Instant};
        let period = Duration::from_secs_f64(self.dt_s());
        let sleep_until_last = match pacing {
            Pacing::Spin => None,
            Pacing::Sleep => Some(Duration::from_micros(100)),
        };
        let start = Instant::now();
        let mut misses = 0;
        let mut outcome = Outcome::Completed;
        let mut done = 0;
        for (k, (ag, slot)) in ground_acceleration_m_per_s2.iter().zip(latencies_ns.iter_mut()).enumerate() {
            let release = start + period * k as u32;
            loop {
                let now = Instant::now();
                if now >= release {
                    break;
                }
                let left = release - now;
                match sleep_until_last {
                    Some(margin) if left > margin => std::thread::sleep(left.saturating_sub(margin)),
                    _ => std::hint::spin_loop(),
                }
            }
            if crate::interrupt::requested() {
                outcome = Outcome::Stopped(Trip::interrupted(k as f64 * self.dt_s()));
                break;
            }
            let began = Instant::now();
            let trip = self.process(*ag);
            let finished = Instant::now();
            *slot = u64::try_from((finished - began).as_nanos()).unwrap_or(u64::MAX);
            if finished > release + period {
                misses += 1;
            }
            done = k + 1;
            if let Some(trip) = trip {
                outcome = Outcome::Stopped(trip);
                break;
            }
        }
        let report = LatencyReport::from_latencies(&mut latencies_ns[..done], misses);
        (outcome, report)
    }
}
