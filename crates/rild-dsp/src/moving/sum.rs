//! The moving sum.

use super::window::{RunningSum, window_accessors};
use crate::{ConfigError, Process, Real};

/// Moving sum of the last `length` samples, drift-free (see the [module docs](crate::moving)).
#[derive(Clone, Copy, Debug)]
pub struct WindowedSum<T, B> {
    window: RunningSum<T, T, B>,
}
impl<T: Real, const CAP: usize> WindowedSum<T, [T; CAP]> {
    /// Builds an empty moving sum over the last `length` samples, `1 ≤ length ≤ CAP`.
    ///
    /// ```
    /// use rild_dsp::{MovingSum, Process};
    /// let mut s = MovingSum::<f64, 8>::new(3).unwrap();
    /// let out: Vec<f64> = [1.0, 2.0, 3.0, 4.0].iter().map(|&x| s.process(x)).collect();
    /// assert_eq!(out, [1.0, 3.0, 6.0, 9.0]);
    /// assert!(MovingSum::<f64, 8>::new(9).is_err());
    /// ```
    pub fn new(length: usize) -> Result<Self, ConfigError> {
        Self::with_buffer([T::zero(); CAP], length)
    }
}

impl<T: Real, B: AsRef<[T]> + AsMut<[T]>> WindowedSum<T, B> {
    /// Builds an empty moving sum over the last `length` samples using the caller's
    /// `buffer` (`1 ≤ length ≤ buffer.len()`); the buffer is cleared.
    ///
    /// ```
    /// use rild_dsp::{Process, WindowedSum};
    /// let mut storage = [0.0_f32; 16];
    /// let mut s = WindowedSum::with_buffer(&mut storage[..], 2).unwrap();
    /// s.process(1.0);
    /// assert_eq!(s.process(2.0), 3.0);
    /// ```
    pub fn with_buffer(buffer: B, length: usize) -> Result<Self, ConfigError> {
        Ok(Self { window: RunningSum::with_buffer(buffer, length)? })
    }

    /// The current sum (of the samples seen so far, until the window has filled).
    pub fn sum(&self) -> T {
        self.window.sum
    }

    window_accessors!("sample");

    /// Empties the window.
    pub fn reset(&mut self) {
        self.window.reset();
    }
}

impl<T: Real, B: AsRef<[T]> + AsMut<[T]>> Process<T> for WindowedSum<T, B> {
    /// Pushes `x` and returns the sum over the window.
    #[inline]
    fn process(&mut self, x: T) -> T {
        self.window.push_value(x);
        self.window.sum
    }
}
