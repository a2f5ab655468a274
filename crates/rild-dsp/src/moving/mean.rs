//! The moving arithmetic mean.

use super::window::{RunningSum, window_accessors};
use crate::{ConfigError, Process, Real};

/// Moving arithmetic mean of the last `length` samples.
#[derive(Clone, Copy, Debug)]
pub struct WindowedMean<T, B> {
    window: RunningSum<T, T, B>,
}

impl<T: Real, const CAP: usize> WindowedMean<T, [T; CAP]> {
    /// Builds an empty moving mean over the last `length` samples, `1 ≤ length ≤ CAP`.
    ///
    /// ```
    /// use rild_dsp::{MovingMean, Process};
    /// let mut m = MovingMean::<f64, 4>::new(2).unwrap();
    /// assert_eq!(m.process(1.0), 1.0);
    /// assert_eq!(m.process(3.0), 2.0);
    /// assert_eq!(m.process(5.0), 4.0);
    /// ```
    pub fn new(length: usize) -> Result<Self, ConfigError> {
        Self::with_buffer([T::zero(); CAP], length)
    }
}

impl<T: Real, B: AsRef<[T]> + AsMut<[T]>> WindowedMean<T, B> {
    /// Builds an empty moving mean using the caller's `buffer` (`1 ≤ length ≤ buffer.len()`).
    ///
    /// ```
    /// use rild_dsp::{Process, WindowedMean};
    /// let mut storage = vec![0.0_f64; 100];
    /// let mut m = WindowedMean::with_buffer(storage.as_mut_slice(), 100).unwrap();
    /// assert_eq!(m.process(2.0), 2.0);
    /// ```
    pub fn with_buffer(buffer: B, length: usize) -> Result<Self, ConfigError> {
        Ok(Self { window: RunningSum::with_buffer(buffer, length)? })
    }

    /// The current mean (0 before the first sample).
    pub fn mean(&self) -> T {
        if self.window.count == 0 { T::zero() } else { self.window.sum / self.window.count_t }
    }

    window_accessors!("sample");

    /// Empties the window.
    pub fn reset(&mut self) {
        self.window.reset();
    }
}

impl<T: Real, B: AsRef<[T]> + AsMut<[T]>> Process<T> for WindowedMean<T, B> {
    /// Pushes `x` and returns the mean over the window.
    #[inline]
    fn process(&mut self, x: T) -> T {
        self.window.push_value(x);
        self.mean()
    }
}
