//! Moving-window statistics over a fixed-capacity ring buffer (theory.md §7).
//!
//! Every statistic costs O(1) per sample and cannot drift. A running sum updated by
//! "add the new sample, subtract the one leaving" accumulates rounding error forever (and
//! never recovers from one huge or non-finite sample). Here a second, *fresh* accumulator
//! sums the incoming samples from scratch; after exactly `length` samples it holds the sum of
//! the current window, and it replaces the running value. The running value therefore carries
//! the rounding of at most `2·length` updates, whatever the run length, and anything that
//! has left the window (a burst, a NaN) is forgotten within `2·length` samples (one more
//! window for [`WindowedSlope`], whose shift may follow a burst for one refresh). The refresh is
//! spread over the samples, so the worst-case cost per sample is still O(1).
//!
//! Before the window has filled, each statistic is taken over the samples seen so far.
//!
//! Storage is generic: the `Moving*` aliases own a `[T; CAP]` array (window length chosen at
//! run time, `1 ≤ length ≤ CAP`); the `Windowed*` types also accept a caller-supplied buffer
//! such as `&mut [T]` through [`WindowedSum::with_buffer`] and friends.

use crate::{ConfigError, Process, Real};

/// Moving sum over an owned array of capacity `CAP`.
pub type MovingSum<T, const CAP: usize> = WindowedSum<T, [T; CAP]>;
/// Moving mean over an owned array of capacity `CAP`.
pub type MovingMean<T, const CAP: usize> = WindowedMean<T, [T; CAP]>;
/// Moving root-mean-square over an owned array of capacity `CAP`.
pub type MovingRms<T, const CAP: usize> = WindowedRms<T, [T; CAP]>;
/// Moving least-squares slope over an owned array of `(x, y)` pairs of capacity `CAP`.
pub type MovingSlope<T, const CAP: usize> = WindowedSlope<T, [(T, T); CAP]>;

/// Validates a window length against a buffer capacity.
fn check_length(length: usize, capacity: usize) -> Result<usize, ConfigError> {
    ConfigError::count("window_length", length, 1, capacity)
}

/// Moving sum of the last `length` samples, drift-free (see the [module docs](self)).
#[derive(Clone, Copy, Debug)]
pub struct WindowedSum<T, B> {
    buffer: B,
    length: usize,
    position: usize,
    count: usize,
    /// `count` as a float, kept so the per-sample path needs no integer conversion.
    count_t: T,
    sum: T,
    fresh_sum: T,
    fresh_count: usize,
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
    pub fn with_buffer(mut buffer: B, length: usize) -> Result<Self, ConfigError> {
        check_length(length, buffer.as_ref().len())?;
        buffer.as_mut().fill(T::zero());
        Ok(Self {
            buffer,
            length,
            position: 0,
            count: 0,
            count_t: T::zero(),
            sum: T::zero(),
            fresh_sum: T::zero(),
            fresh_count: 0,
        })
    }

    /// The current sum (of the samples seen so far, until the window has filled).
    pub fn sum(&self) -> T {
        self.sum
    }

    /// Window length (samples).
    pub fn len(&self) -> usize {
        self.length
    }

    /// Number of samples currently in the window (`≤ len()`).
    pub fn count(&self) -> usize {
        self.count
    }

    /// True before the first sample.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// True once `len()` samples have been seen.
    pub fn is_full(&self) -> bool {
        self.count == self.length
    }

    /// Empties the window.
    pub fn reset(&mut self) {
        self.buffer.as_mut().fill(T::zero());
        self.position = 0;
        self.count = 0;
        self.count_t = T::zero();
        self.sum = T::zero();
        self.fresh_sum = T::zero();
        self.fresh_count = 0;
    }

    /// Pushes `x`, dropping the oldest sample once full. Empty slots hold zero, so the
    /// update needs no branch on "full".
    #[inline]
    fn push(&mut self, x: T) {
        if let Some(slot) = self.buffer.as_mut().get_mut(self.position) {
            let old = core::mem::replace(slot, x);
            // One add on the running value per sample (the difference is formed first).
            self.sum += x - old;
        }
        self.position += 1;
        if self.position >= self.length {
            self.position = 0;
        }
        if self.count < self.length {
            self.count += 1;
            self.count_t = T::from_usize(self.count);
        }
        self.fresh_sum += x;
        self.fresh_count += 1;
        if self.fresh_count >= self.length {
            self.sum = self.fresh_sum;
            self.fresh_sum = T::zero();
            self.fresh_count = 0;
        }
    }
}

impl<T: Real, B: AsRef<[T]> + AsMut<[T]>> Process<T> for WindowedSum<T, B> {
    /// Pushes `x` and returns the sum over the window.
    #[inline]
    fn process(&mut self, x: T) -> T {
        self.push(x);
        self.sum
    }
}

/// Moving arithmetic mean of the last `length` samples.
#[derive(Clone, Copy, Debug)]
pub struct WindowedMean<T, B> {
    sum: WindowedSum<T, B>,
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
        Ok(Self { sum: WindowedSum::new(length)? })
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
        Ok(Self { sum: WindowedSum::with_buffer(buffer, length)? })
    }

    /// The current mean (0 before the first sample).
    pub fn mean(&self) -> T {
        if self.sum.count == 0 { T::zero() } else { self.sum.sum / self.sum.count_t }
    }

    /// Window length (samples).
    pub fn len(&self) -> usize {
        self.sum.len()
    }

    /// Number of samples currently in the window.
    pub fn count(&self) -> usize {
        self.sum.count()
    }

    /// True before the first sample.
    pub fn is_empty(&self) -> bool {
        self.sum.is_empty()
    }

    /// True once `len()` samples have been seen.
    pub fn is_full(&self) -> bool {
        self.sum.is_full()
    }

    /// Empties the window.
    pub fn reset(&mut self) {
        self.sum.reset();
    }
}

impl<T: Real, B: AsRef<[T]> + AsMut<[T]>> Process<T> for WindowedMean<T, B> {
    /// Pushes `x` and returns the mean over the window.
    #[inline]
    fn process(&mut self, x: T) -> T {
        self.sum.push(x);
        self.mean()
    }
}

/// Moving root-mean-square `sqrt(Σx²/n)` of the last `length` samples.
#[derive(Clone, Copy, Debug)]
pub struct WindowedRms<T, B> {
    squares: WindowedSum<T, B>,
}

impl<T: Real, const CAP: usize> WindowedRms<T, [T; CAP]> {
    /// Builds an empty moving RMS over the last `length` samples, `1 ≤ length ≤ CAP`.
    ///
    /// ```
    /// use rild_dsp::{MovingRms, Process};
    /// let mut r = MovingRms::<f64, 4>::new(2).unwrap();
    /// r.process(3.0);
    /// assert_eq!(r.process(-4.0), 12.5_f64.sqrt());
    /// assert_eq!(r.mean_square(), 12.5);
    /// ```
    pub fn new(length: usize) -> Result<Self, ConfigError> {
        Ok(Self { squares: WindowedSum::new(length)? })
    }
}

impl<T: Real, B: AsRef<[T]> + AsMut<[T]>> WindowedRms<T, B> {
    /// Builds an empty moving RMS using the caller's `buffer` (which holds squared samples).
    ///
    /// ```
    /// use rild_dsp::{Process, WindowedRms};
    /// let mut storage = [0.0_f32; 8];
    /// let mut r = WindowedRms::with_buffer(&mut storage, 8).unwrap();
    /// assert_eq!(r.process(-2.0), 2.0);
    /// ```
    pub fn with_buffer(buffer: B, length: usize) -> Result<Self, ConfigError> {
        Ok(Self { squares: WindowedSum::with_buffer(buffer, length)? })
    }

    /// Mean of the squared samples in the window (0 before the first sample). Never negative:
    /// the running sum of squares is clamped at zero against rounding.
    pub fn mean_square(&self) -> T {
        if self.squares.count == 0 {
            T::zero()
        } else {
            self.squares.sum.max(T::zero()) / self.squares.count_t
        }
    }

    /// Sum of the squared samples in the window, clamped at zero.
    pub fn sum_of_squares(&self) -> T {
        self.squares.sum.max(T::zero())
    }

    /// The current RMS.
    pub fn rms(&self) -> T {
        self.mean_square().sqrt()
    }

    /// Window length (samples).
    pub fn len(&self) -> usize {
        self.squares.len()
    }

    /// Number of samples currently in the window.
    pub fn count(&self) -> usize {
        self.squares.count()
    }

    /// True before the first sample.
    pub fn is_empty(&self) -> bool {
        self.squares.is_empty()
    }

    /// True once `len()` samples have been seen.
    pub fn is_full(&self) -> bool {
        self.squares.is_full()
    }

    /// Empties the window.
    pub fn reset(&mut self) {
        self.squares.reset();
    }
}

impl<T: Real, B: AsRef<[T]> + AsMut<[T]>> Process<T> for WindowedRms<T, B> {
    /// Pushes `x` and returns the RMS over the window.
    #[inline]
    fn process(&mut self, x: T) -> T {
        self.squares.push(x * x);
        self.rms()
    }
}

/// First and second moments of a window of `(dx, dy)` deviations from a shift.
#[derive(Clone, Copy, Debug, Default)]
struct Moments<T> {
    sx: T,
    sy: T,
    sxx: T,
    syy: T,
    sxy: T,
}

impl<T: Real> Moments<T> {
    fn of(dx: T, dy: T) -> Self {
        Self { sx: dx, sy: dy, sxx: dx * dx, syy: dy * dy, sxy: dx * dy }
    }

    fn add(&mut self, p: &Self) {
        self.sx += p.sx;
        self.sy += p.sy;
        self.sxx += p.sxx;
        self.syy += p.syy;
        self.sxy += p.sxy;
    }

    /// Adds `p` and removes `o` with one update of each running sum.
    fn replace(&mut self, p: &Self, o: &Self) {
        self.sx += p.sx - o.sx;
        self.sy += p.sy - o.sy;
        self.sxx += p.sxx - o.sxx;
        self.syy += p.syy - o.syy;
        self.sxy += p.sxy - o.sxy;
    }
}

/// Moving least-squares slope of `y` against `x` over the last `length` pairs:
/// `b = Σ(x−x̄)(y−ȳ) / Σ(x−x̄)²` (theory.md §7, adaptive A-D estimator with `y = a`).
///
/// The sums are kept about a shift `(kx, ky)`, so `Σ(x−x̄)² = Σdx² − (Σdx)²/n` does not
/// cancel catastrophically when the signal carries a large offset. The shift starts at the
/// first pair and moves to the window mean at every refresh (the refreshed sums are
/// re-centred exactly there), so it follows a drifting offset; running and fresh sums share
/// it, so each sample's deviations and products are formed once.
#[derive(Clone, Copy, Debug)]
pub struct WindowedSlope<T, B> {
    buffer: B,
    length: usize,
    position: usize,
    count: usize,
    /// `count` as a float, kept so the per-sample path needs no integer conversion.
    count_t: T,
    kx: T,
    ky: T,
    sums: Moments<T>,
    fresh: Moments<T>,
    fresh_count: usize,
}

impl<T: Real, const CAP: usize> WindowedSlope<T, [(T, T); CAP]> {
    /// Builds an empty moving slope over the last `length` pairs, `1 ≤ length ≤ CAP`.
    ///
    /// ```
    /// use rild_dsp::{MovingSlope, Process};
    /// let mut s = MovingSlope::<f64, 16>::new(10).unwrap();
    /// for i in 0..20 {
    ///     let x = f64::from(i).sin();
    ///     s.process((x, -4.0 * x + 1.0));
    /// }
    /// assert!((s.slope() + 4.0).abs() < 1e-12);
    /// assert!((s.mean_y() - (1.0 - 4.0 * s.mean_x())).abs() < 1e-12);
    /// ```
    pub fn new(length: usize) -> Result<Self, ConfigError> {
        Self::with_buffer([(T::zero(), T::zero()); CAP], length)
    }
}

impl<T: Real, B: AsRef<[(T, T)]> + AsMut<[(T, T)]>> WindowedSlope<T, B> {
    /// Builds an empty moving slope using the caller's `buffer` of pairs
    /// (`1 ≤ length ≤ buffer.len()`).
    ///
    /// ```
    /// use rild_dsp::{Process, WindowedSlope};
    /// let mut storage = vec![(0.0_f64, 0.0_f64); 64];
    /// let mut s = WindowedSlope::with_buffer(storage.as_mut_slice(), 64).unwrap();
    /// s.process((0.0, 1.0));
    /// assert_eq!(s.process((1.0, 3.0)), 2.0);
    /// ```
    pub fn with_buffer(mut buffer: B, length: usize) -> Result<Self, ConfigError> {
        check_length(length, buffer.as_ref().len())?;
        buffer.as_mut().fill((T::zero(), T::zero()));
        Ok(Self {
            buffer,
            length,
            position: 0,
            count: 0,
            count_t: T::zero(),
            kx: T::zero(),
            ky: T::zero(),
            sums: Moments::default(),
            fresh: Moments::default(),
            fresh_count: 0,
        })
    }

    /// Least-squares slope `Σ(x−x̄)(y−ȳ)/Σ(x−x̄)²` of the window; 0 while `Σ(x−x̄)²` is 0
    /// (fewer than two distinct `x`).
    pub fn slope(&self) -> T {
        let n = self.count_t;
        let s = &self.sums;
        let den = n * s.sxx - s.sx * s.sx;
        if den > T::zero() { (n * s.sxy - s.sx * s.sy) / den } else { T::zero() }
    }

    /// Centred sum of squares `Σ(x−x̄)²` over the window (≥ 0).
    pub fn centered_sum_xx(&self) -> T {
        self.centered(self.sums.sxx, self.sums.sx, self.sums.sx).max(T::zero())
    }

    /// Centred sum of squares `Σ(y−ȳ)²` over the window (≥ 0).
    pub fn centered_sum_yy(&self) -> T {
        self.centered(self.sums.syy, self.sums.sy, self.sums.sy).max(T::zero())
    }

    /// Centred cross sum `Σ(x−x̄)(y−ȳ)` over the window.
    pub fn centered_sum_xy(&self) -> T {
        self.centered(self.sums.sxy, self.sums.sx, self.sums.sy)
    }

    fn centered(&self, s_ab: T, s_a: T, s_b: T) -> T {
        if self.count == 0 { T::zero() } else { s_ab - s_a * s_b / self.count_t }
    }

    /// Mean of `x` over the window (0 before the first pair).
    pub fn mean_x(&self) -> T {
        if self.count == 0 { T::zero() } else { self.kx + self.sums.sx / self.count_t }
    }

    /// Mean of `y` over the window (0 before the first pair).
    pub fn mean_y(&self) -> T {
        if self.count == 0 { T::zero() } else { self.ky + self.sums.sy / self.count_t }
    }

    /// Window length (pairs).
    pub fn len(&self) -> usize {
        self.length
    }

    /// Number of pairs currently in the window.
    pub fn count(&self) -> usize {
        self.count
    }

    /// True before the first pair.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// True once `len()` pairs have been seen.
    pub fn is_full(&self) -> bool {
        self.count == self.length
    }

    /// Empties the window.
    pub fn reset(&mut self) {
        self.buffer.as_mut().fill((T::zero(), T::zero()));
        self.position = 0;
        self.count = 0;
        self.count_t = T::zero();
        self.kx = T::zero();
        self.ky = T::zero();
        self.sums = Moments::default();
        self.fresh = Moments::default();
        self.fresh_count = 0;
    }

    #[inline]
    fn push(&mut self, x: T, y: T) {
        if self.count == 0 {
            self.kx = x;
            self.ky = y;
        }
        let p = Moments::of(x - self.kx, y - self.ky);
        if let Some(slot) = self.buffer.as_mut().get_mut(self.position) {
            let (old_x, old_y) = core::mem::replace(slot, (x, y));
            if self.count == self.length {
                self.sums.replace(&p, &Moments::of(old_x - self.kx, old_y - self.ky));
            } else {
                self.sums.add(&p);
                self.count += 1;
                self.count_t = T::from_usize(self.count);
            }
        }
        self.position += 1;
        if self.position >= self.length {
            self.position = 0;
        }
        self.fresh.add(&p);
        self.fresh_count += 1;
        if self.fresh_count >= self.length {
            self.sums = self.fresh;
            self.fresh = Moments::default();
            self.fresh_count = 0;
            self.recentre();
        }
    }

    /// Moves the shift to the window mean: `Σ(x−k')² = Σ(x−k)² − (Σ(x−k))²/n` and the like,
    /// exact up to rounding of sums that were already taken about a recent mean. A window
    /// holding a non-finite sample has poisoned sums anyway; the shift then restarts at 0 so
    /// the next refresh, once that sample has left, is clean.
    fn recentre(&mut self) {
        let s = &mut self.sums;
        let (dx, dy) = (s.sx / self.count_t, s.sy / self.count_t);
        let (kx, ky) = (self.kx + dx, self.ky + dy);
        if kx.is_finite() && ky.is_finite() {
            s.sxx -= s.sx * dx;
            s.syy -= s.sy * dy;
            s.sxy -= s.sx * dy;
            s.sx = T::zero();
            s.sy = T::zero();
            self.kx = kx;
            self.ky = ky;
        } else {
            self.kx = T::zero();
            self.ky = T::zero();
        }
    }
}

impl<T: Real, B: AsRef<[(T, T)]> + AsMut<[(T, T)]>> Process<(T, T), T> for WindowedSlope<T, B> {
    /// Pushes the pair `(x, y)` and returns the slope of `y` against `x` over the window.
    #[inline]
    fn process(&mut self, (x, y): (T, T)) -> T {
        self.push(x, y);
        self.slope()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Deterministic pseudo-random sequence in [-1, 1) (64-bit LCG, top bits).
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((self.0 >> 11) as f64) / ((1_u64 << 53) as f64) * 2.0 - 1.0
        }
    }

    fn direct_sum(window: &[f64]) -> f64 {
        window.iter().sum()
    }

    fn direct_slope(window: &[(f64, f64)]) -> (f64, f64, f64) {
        let n = window.len() as f64;
        let mx = window.iter().map(|p| p.0).sum::<f64>() / n;
        let my = window.iter().map(|p| p.1).sum::<f64>() / n;
        let sxx: f64 = window.iter().map(|p| (p.0 - mx).powi(2)).sum();
        let syy: f64 = window.iter().map(|p| (p.1 - my).powi(2)).sum();
        let sxy: f64 = window.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
        (sxy / sxx, sxx, syy)
    }

    /// 10⁷ samples through sum, RMS and slope, checked against direct recomputation at
    /// checkpoints. The tolerance 1e-9 relative is the requirement of theory.md §7; the signal
    /// carries an offset (so the running sums are large) and noise (so every update rounds).
    #[test]
    fn ten_million_samples_do_not_drift() {
        const LEN: usize = 500;
        let mut sum = MovingSum::<f64, LEN>::new(LEN).unwrap();
        let mut rms = MovingRms::<f64, LEN>::new(LEN).unwrap();
        let mut slope = MovingSlope::<f64, LEN>::new(LEN).unwrap();
        let mut history = [(0.0, 0.0); LEN];
        let mut rng = Lcg(7);
        let w = 2.0 * core::f64::consts::PI * 0.37;
        for i in 0..10_000_000_usize {
            let t = i as f64 * 0.004;
            let x = 3.0 + (w * t).sin() + 0.1 * rng.next();
            let y = -w * w * x + 0.2 * rng.next();
            history[i % LEN] = (x, y);
            let s = sum.process(x);
            let r = rms.process(x);
            let b = slope.process((x, y));
            if i % 999_983 == 0 && i >= LEN {
                let xs: Vec<f64> = history.iter().map(|p| p.0).collect();
                let exact_sum = direct_sum(&xs);
                let exact_rms = (xs.iter().map(|v| v * v).sum::<f64>() / LEN as f64).sqrt();
                let (exact_slope, sxx, syy) = direct_slope(&history);
                assert!((s - exact_sum).abs() <= 1e-9 * exact_sum.abs(), "sum {s} vs {exact_sum}");
                assert!((r - exact_rms).abs() <= 1e-9 * exact_rms, "rms {r} vs {exact_rms}");
                assert!((b - exact_slope).abs() <= 1e-9 * exact_slope.abs(), "slope {b} vs {exact_slope}");
                assert!((slope.centered_sum_xx() - sxx).abs() <= 1e-9 * sxx);
                assert!((slope.centered_sum_yy() - syy).abs() <= 1e-9 * syy);
            }
        }
    }

    /// A naive running sum keeps the rounding error of a 1e12 burst forever (checked below, so
    /// the test can fail); the refreshed sum is exact again `3·len` samples after the burst
    /// entered the window, and the slope, whose shift may have been dragged to the burst's
    /// mean by one refresh, `4·len` after. From then on, every sample is checked at the level
    /// of unit-size rounding (1e-12 absolute for the sum of 64 terms, 1e-10 relative for a
    /// well-conditioned slope). Same for a NaN.
    #[test]
    fn recovers_from_burst_and_non_finite_input() {
        const LEN: usize = 64;
        for (event, value) in [(100, 1e12), (130, f64::NAN), (77, f64::INFINITY)] {
            let mut sum = MovingSum::<f64, LEN>::new(LEN).unwrap();
            let mut slope = MovingSlope::<f64, LEN>::new(LEN).unwrap();
            let mut naive = 0.0;
            let mut rng = Lcg(3);
            let mut history = [(0.0, 0.0); LEN];
            for i in 0..event + 8 * LEN {
                let x = if i == event { value } else { rng.next() };
                let y = 2.5 * x + 0.01 * rng.next();
                naive += x - history[i % LEN].0;
                history[i % LEN] = (x, y);
                sum.process(x);
                slope.process((x, y));
                let xs: Vec<f64> = history.iter().map(|p| p.0).collect();
                if i >= event + 3 * LEN {
                    assert!((sum.sum() - direct_sum(&xs)).abs() < 1e-12, "{value} at {i}: {}", sum.sum());
                }
                if i >= event + 4 * LEN {
                    let (b, _, _) = direct_slope(&history);
                    assert!(
                        (slope.slope() - b).abs() < 1e-10 * b.abs(),
                        "{value} at {i}: {} vs {b}",
                        slope.slope()
                    );
                }
            }
            let xs: Vec<f64> = history.iter().map(|p| p.0).collect();
            let naive_error = (naive - direct_sum(&xs)).abs();
            assert!(naive_error.is_nan() || naive_error > 1e-6, "naive running sum should not recover");
        }
    }

    /// Firmware precision: f32 RMS and slope after 10⁶ samples agree with the f64 direct
    /// values to 2e-6 relative (~16·ε₃₂, the rounding of at most two windows of updates); a
    /// naive f32 running sum would have drifted by ~√10⁶·ε₃₂ ≈ 1e-4 by then.
    #[test]
    fn f32_statistics_stay_at_window_rounding() {
        const LEN: usize = 250;
        let mut rms = MovingRms::<f32, LEN>::new(LEN).unwrap();
        let mut slope = MovingSlope::<f32, LEN>::new(LEN).unwrap();
        let mut history = [(0.0_f64, 0.0_f64); LEN];
        let mut rng = Lcg(11);
        for i in 0..1_000_000_usize {
            let x = (1.0 + (i as f64 * 0.01).sin() + 0.05 * rng.next()) as f32;
            let y = (-30.0 * f64::from(x) + 0.5 * rng.next()) as f32;
            history[i % LEN] = (f64::from(x), f64::from(y));
            rms.process(x);
            slope.process((x, y));
        }
        let exact_rms = (history.iter().map(|p| p.0 * p.0).sum::<f64>() / LEN as f64).sqrt();
        let (exact_slope, _, _) = direct_slope(&history);
        assert!((f64::from(rms.rms()) - exact_rms).abs() < 2e-6 * exact_rms, "{} vs {exact_rms}", rms.rms());
        assert!(
            (f64::from(slope.slope()) - exact_slope).abs() < 2e-6 * exact_slope.abs(),
            "{} vs {exact_slope}",
            slope.slope()
        );
    }

    #[test]
    fn statistics_before_the_window_fills_use_the_samples_seen() {
        let mut m = MovingMean::<f64, 10>::new(10).unwrap();
        let mut r = MovingRms::<f64, 10>::new(10).unwrap();
        assert_eq!(m.mean(), 0.0);
        assert_eq!(r.rms(), 0.0);
        m.process(2.0);
        m.process(4.0);
        r.process(3.0);
        r.process(4.0);
        assert_eq!(m.mean(), 3.0);
        assert_eq!(r.mean_square(), 12.5);
        assert!(!m.is_full() && m.count() == 2 && m.len() == 10);
    }

    #[test]
    fn slope_is_zero_for_constant_x_and_recovers_after_reset() {
        let mut s = MovingSlope::<f64, 4>::new(4).unwrap();
        for _ in 0..9 {
            assert_eq!(s.process((1.5, 7.0)), 0.0);
        }
        assert_eq!(s.centered_sum_xx(), 0.0);
        s.reset();
        assert!(s.is_empty());
        s.process((0.0, 0.0));
        assert_eq!(s.process((2.0, 1.0)), 0.5);
    }

    #[test]
    fn rejects_bad_lengths_with_names() {
        assert_eq!(
            MovingSum::<f64, 4>::new(0).unwrap_err(),
            ConfigError::BadCount { parameter: "window_length", value: 0, min: 1, max: 4 }
        );
        assert!(MovingSlope::<f32, 4>::new(5).is_err());
        let mut empty: [f64; 0] = [];
        assert!(WindowedRms::with_buffer(&mut empty[..], 1).is_err());
    }
}
