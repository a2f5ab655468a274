//! Response metrics of docs/theory.md §11 over whole records (no allocation).

use crate::{ConfigError, Real};

fn non_empty<T>(name: &'static str, y: &[T]) -> Result<usize, ConfigError> {
    ConfigError::count(name, y.len(), 1, usize::MAX)
}

fn same_length<T>(name: &'static str, y: &[T], len: usize) -> Result<(), ConfigError> {
    ConfigError::count(name, y.len(), len, len).map(|_| ())
}

/// `max(peak, x)` for a running peak that starts at zero, as a plain comparison: it compiles to
/// one (vector) `max` instruction, where `f64::max` adds a NaN fix-up the compiler cannot drop.
/// It gives `f64::max`'s value whenever `peak` is not NaN, which a peak started at zero never
/// is: a NaN `x` leaves `peak` as it was.
///
/// ```
/// use rild_dsp::metrics::running_peak;
/// assert_eq!(running_peak(running_peak(0.0, 2.0), f64::NAN), 2.0);
/// ```
#[inline]
pub fn running_peak<T: PartialOrd>(peak: T, x: T) -> T {
    if x > peak { x } else { peak }
}

/// Peak `max|y|`.
///
/// ```
/// assert_eq!(rild_dsp::peak(&[1.0, -3.0, 2.0]).unwrap(), 3.0);
/// ```
pub fn peak<T: Real>(y: &[T]) -> Result<T, ConfigError> {
    non_empty("signal length", y)?;
    // Eight running maxima, so the compiler can keep them in vector registers; a NaN sample is
    // passed over, as `max` would. The maximum does not depend on the order, so the result is
    // the same as one running `max`.
    let larger = running_peak::<T>;
    let mut lanes = [T::zero(); 8];
    let mut blocks = y.chunks_exact(lanes.len());
    for block in blocks.by_ref() {
        for (m, v) in lanes.iter_mut().zip(block) {
            *m = larger(*m, v.abs());
        }
    }
    let tail = blocks.remainder().iter().fold(T::zero(), |m, v| larger(m, v.abs()));
    Ok(lanes.into_iter().fold(tail, larger))
}

/// Root mean square `sqrt(mean y²)`.
///
/// ```
/// assert_eq!(rild_dsp::rms(&[3.0, -3.0]).unwrap(), 3.0);
/// ```
pub fn rms<T: Real>(y: &[T]) -> Result<T, ConfigError> {
    let n = non_empty("signal length", y)?;
    Ok((y.iter().fold(T::zero(), |s, v| s + *v * *v) / T::from_usize(n)).sqrt())
}

/// Normalised RMS error `RMS(y − y_ref)/RMS(y_ref)` (a fraction; ×100 for %).
///
/// ```
/// let e: f64 = rild_dsp::nrmse(&[1.1, -1.1], &[1.0, -1.0]).unwrap();
/// assert!((e - 0.1).abs() < 1e-12);
/// ```
pub fn nrmse<T: Real>(y: &[T], y_ref: &[T]) -> Result<T, ConfigError> {
    let n = non_empty("reference length", y_ref)?;
    same_length("signal length", y, n)?;
    let err = y.iter().zip(y_ref).fold(T::zero(), |s, (a, b)| s + (*a - *b) * (*a - *b));
    let reference = y_ref.iter().fold(T::zero(), |s, v| s + *v * *v);
    if reference > T::zero() {
        Ok((err / reference).sqrt())
    } else {
        Err(ConfigError::NotPositive { parameter: "reference RMS", value: reference.to_f64() })
    }
}

/// Peak error `(max|y| − max|y_ref|)/max|y_ref|` (signed fraction).
///
/// ```
/// assert_eq!(rild_dsp::peak_error(&[0.0, 1.5], &[-2.0, 1.0]).unwrap(), -0.25);
/// ```
pub fn peak_error<T: Real>(y: &[T], y_ref: &[T]) -> Result<T, ConfigError> {
    let p_ref = peak(y_ref)?;
    same_length("signal length", y, y_ref.len())?;
    if p_ref > T::zero() {
        Ok((peak(y)? - p_ref) / p_ref)
    } else {
        Err(ConfigError::NotPositive { parameter: "reference peak", value: p_ref.to_f64() })
    }
}

/// Energy dissipated by a device, `∫ f ẋ dt` (J for N and m/s), by the trapezoidal rule over
/// samples `dt_s` apart. Positive when the device absorbs energy (force along its velocity).
///
/// ```
/// // Viscous c = 2 N·s/m at constant 3 m/s for 1 s dissipates c·v²·t = 18 J.
/// let v = [3.0_f64; 11];
/// let f = v.map(|v| 2.0 * v);
/// assert!((rild_dsp::dissipated_energy(&f, &v, 0.1).unwrap() - 18.0).abs() < 1e-12);
/// ```
pub fn dissipated_energy<T: Real>(force: &[T], velocity: &[T], dt_s: T) -> Result<T, ConfigError> {
    ConfigError::positive("dt_s", dt_s.to_f64())?;
    let n = non_empty("force length", force)?;
    same_length("velocity length", velocity, n)?;
    let half = dt_s / (T::one() + T::one());
    let power = force.iter().zip(velocity).map(|(f, v)| *f * *v);
    let total = power.clone().zip(power.skip(1)).fold(T::zero(), |s, (p0, p1)| s + half * (p0 + p1));
    Ok(total)
}

/// Least-squares slope of `y` against `x`, `Σ(x−x̄)(y−ȳ) / Σ(x−x̄)²`; zero when `x` is
/// constant. The loop-skew measure of a force–displacement loop: ideal RILD is in quadrature
/// with the displacement, so its slope is zero (docs/theory.md §5).
///
/// ```
/// let x = [0.0_f64, 1.0, 2.0, 3.0];
/// let y = x.map(|v| 2.5 * v + 1.0);
/// assert!((rild_dsp::least_squares_slope(&x, &y).unwrap() - 2.5).abs() < 1e-12);
/// ```
pub fn least_squares_slope<T: Real>(x: &[T], y: &[T]) -> Result<T, ConfigError> {
    let n = non_empty("x length", x)?;
    same_length("y length", y, n)?;
    let count = T::from(n).unwrap_or_else(T::one);
    let mean = |v: &[T]| v.iter().fold(T::zero(), |s, a| s + *a) / count;
    let (mx, my) = (mean(x), mean(y));
    let sxy = x.iter().zip(y).fold(T::zero(), |s, (a, b)| s + (*a - mx) * (*b - my));
    let sxx = x.iter().fold(T::zero(), |s, a| s + (*a - mx) * (*a - mx));
    Ok(if sxx > T::zero() { sxy / sxx } else { T::zero() })
}

/// How well a measured force follows a desired one where a semi-active device can follow it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DissipativeTracking<T> {
    /// NRMSE of `measured` against `desired` over the samples where `desired·velocity ≥ 0`;
    /// `None` when the desired force is zero there.
    pub nrmse: Option<T>,
    /// Share of `Σ desired²` in the samples where `desired·velocity < 0` (no semi-active device
    /// can produce a force that feeds energy in); `None` when the desired force is zero.
    pub non_dissipative_share: Option<T>,
}

/// Force tracking over the dissipative samples (see [`DissipativeTracking`]).
///
/// ```
/// let v = [1.0, 1.0, -1.0, -1.0];
/// let desired = [2.0, 2.0, 2.0, -2.0]; // the third sample asks for energy input
/// let measured = [1.0, 2.0, 0.0, -2.0];
/// let t = rild_dsp::dissipative_tracking(&desired, &measured, &v).unwrap();
/// assert!((t.nrmse.unwrap() - (1.0_f64 / 12.0).sqrt()).abs() < 1e-12);
/// assert!((t.non_dissipative_share.unwrap() - 0.25).abs() < 1e-12);
/// ```
pub fn dissipative_tracking<T: Real>(
    desired: &[T],
    measured: &[T],
    velocity: &[T],
) -> Result<DissipativeTracking<T>, ConfigError> {
    let n = non_empty("desired length", desired)?;
    same_length("measured length", measured, n)?;
    same_length("velocity length", velocity, n)?;
    let zero = T::zero();
    let (mut error, mut wanted, mut total, mut outside) = (zero, zero, zero, zero);
    for ((fd, f), v) in desired.iter().zip(measured).zip(velocity) {
        let (fd, f) = (*fd, *f);
        total += fd * fd;
        if fd * *v >= zero {
            error += (f - fd) * (f - fd);
            wanted += fd * fd;
        } else {
            outside += fd * fd;
        }
    }
    let ratio = |a: T, b: T| (b > zero).then(|| a / b);
    Ok(DissipativeTracking {
        nrmse: ratio(error, wanted).map(num_traits::Float::sqrt),
        non_dissipative_share: ratio(outside, total),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One cycle of a RILD loop: `f = ηk x̃` with `x = u₀ sin ωt`, `x̃ = −H{x} = u₀ cos ωt`, dissipates
    /// `π η k u₀²` (docs/theory.md §2); 1e-6 relative with 2000 trapezoid steps per cycle.
    #[test]
    fn rild_energy_per_cycle() {
        let (eta_k, u0, w) = (4910.0, 0.25, 2.0 * core::f64::consts::PI * 0.25);
        let n = 2000_u32;
        let dt = 2.0 * core::f64::consts::PI / w / f64::from(n);
        let t: Vec<f64> = (0..=n).map(|i| f64::from(i) * dt).collect();
        let f: Vec<f64> = t.iter().map(|t| eta_k * u0 * (w * t).cos()).collect();
        let v: Vec<f64> = t.iter().map(|t| u0 * w * (w * t).cos()).collect();
        let e = dissipated_energy(&f, &v, dt).unwrap();
        let expect = core::f64::consts::PI * eta_k * u0 * u0;
        assert!((e - expect).abs() < 1e-6 * expect.abs(), "{e} vs {expect}");
    }

    /// The slope of a sine against itself shifted by a quarter period is zero to rounding: a
    /// quadrature loop has no skew.
    #[test]
    fn quadrature_loop_has_no_skew() {
        let n = 4000;
        let x: Vec<f64> = (0..n).map(|i| (f64::from(i) * core::f64::consts::TAU / 1000.0).sin()).collect();
        let y: Vec<f64> = (0..n).map(|i| (f64::from(i) * core::f64::consts::TAU / 1000.0).cos()).collect();
        assert!(least_squares_slope(&x, &y).unwrap().abs() < 1e-12);
        assert_eq!(least_squares_slope(&[1.0, 1.0], &[0.0, 5.0]).unwrap(), 0.0);
    }

    proptest::proptest! {
        /// The blocked peak is the one running `max`, bit for bit, NaNs included (passed over).
        #[test]
        fn peak_is_the_running_maximum(
            y in proptest::collection::vec(
                proptest::prop_oneof![proptest::num::f64::ANY, -1e3_f64..1e3], 1..70),
        ) {
            let running = y.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            proptest::prop_assert_eq!(peak(&y).unwrap().to_bits(), running.to_bits());
        }
    }

    #[test]
    fn rejects_empty_and_mismatched() {
        assert!(least_squares_slope::<f64>(&[], &[]).is_err());
        assert!(dissipative_tracking(&[1.0], &[1.0], &[1.0, 2.0]).is_err());
        assert!(rms::<f64>(&[]).is_err());
        assert!(nrmse(&[1.0], &[1.0, 2.0]).is_err());
        assert!(nrmse(&[1.0], &[0.0]).is_err());
    }
}
