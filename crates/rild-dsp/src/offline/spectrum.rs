//! Elastic SDOF response and response spectra of a ground acceleration record by the exact
//! piecewise-linear recurrence (Nigam & Jennings 1969).
//!
//! `ü + 2ζω u̇ + ω² u = −a_g(t)` with `a_g` linear between samples. Over one step
//! `τ ∈ [0, Δt]`, with `p = a_i`, `q = (a_{i+1} − a_i)/Δt`, the particular solution is
//! `u_p(τ) = −p/ω² + 2ζq/ω³ − qτ/ω²` and the rest is the free damped oscillation that matches
//! `(u_i, v_i)`, evaluated in closed form at `τ = Δt`. The recurrence is therefore exact for
//! piecewise-linear input, whatever `Δt/T` (no stability or accuracy limit on the period).

use crate::ConfigError;
use crate::metrics::running_peak;

/// Time histories of an SDOF oscillator under ground acceleration, starting at rest.
#[derive(Clone, Debug, PartialEq)]
pub struct SdofResponse {
    /// Relative displacement `u` (m, for input in m/s²).
    pub displacement: Vec<f64>,
    /// Relative velocity `u̇` (m/s).
    pub velocity: Vec<f64>,
    /// Absolute acceleration `ü + a_g = −2ζω u̇ − ω² u` (m/s²).
    pub absolute_acceleration: Vec<f64>,
}

/// Response spectra of one record at one damping ratio.
#[derive(Clone, Debug, PartialEq)]
pub struct ResponseSpectrum {
    /// Oscillator periods (s).
    pub period_s: Vec<f64>,
    /// Spectral displacement `S_d = max|u|` (m).
    pub displacement_m: Vec<f64>,
    /// Pseudo-velocity `ω·S_d` (m/s).
    pub pseudo_velocity_m_per_s: Vec<f64>,
    /// Pseudo-acceleration `ω²·S_d` (m/s²).
    pub pseudo_acceleration_m_per_s2: Vec<f64>,
    /// Peak absolute acceleration `max|ü + a_g|` (m/s²).
    pub absolute_acceleration_m_per_s2: Vec<f64>,
}

mod step;
use step::Step;

fn check(dt_s: f64, period_s: f64, damping_ratio: f64) -> Result<(), ConfigError> {
    ConfigError::positive("dt_s", dt_s)?;
    ConfigError::positive("period_s", period_s)?;
    ConfigError::in_range("damping_ratio", damping_ratio, 0.0, 0.999)?;
    Ok(())
}

/// Response of an oscillator of period `period_s` and damping ratio `damping_ratio`
/// (`0 ≤ ζ ≤ 0.999`) to `ground_acceleration` sampled every `dt_s`, at rest at the first
/// sample.
///
/// ```
/// // A constant 1 m/s² settles at u = −1/ω².
/// let r = rild_dsp::sdof_response(&vec![1.0; 20_000], 0.001, 1.0, 0.2).unwrap();
/// let w = 2.0 * std::f64::consts::PI;
/// assert!((r.displacement[19_999] + 1.0 / (w * w)).abs() < 1e-9);
/// ```
pub fn sdof_response(
    ground_acceleration: &[f64],
    dt_s: f64,
    period_s: f64,
    damping_ratio: f64,
) -> Result<SdofResponse, ConfigError> {
    check(dt_s, period_s, damping_ratio)?;
    let osc = Step::new(period_s, damping_ratio, dt_s);
    let n = ground_acceleration.len();
    let mut out = SdofResponse {
        displacement: Vec::with_capacity(n),
        velocity: Vec::with_capacity(n),
        absolute_acceleration: Vec::with_capacity(n),
    };
    let mut state = (0.0, 0.0);
    let mut previous = ground_acceleration.first().copied().unwrap_or(0.0);
    for &a in ground_acceleration {
        state = if out.displacement.is_empty() { state } else { osc.advance(state, previous, a) };
        previous = a;
        out.displacement.push(state.0);
        out.velocity.push(state.1);
        out.absolute_acceleration.push(osc.absolute_acceleration(state));
    }
    Ok(out)
}

/// Displacement, pseudo-velocity, pseudo-acceleration and absolute-acceleration spectra of
/// `ground_acceleration` (m/s², every `dt_s`) at the oscillator periods `period_s`.
///
/// ```
/// let ag: Vec<f64> = (0..4000).map(|n| (n as f64 * 0.01).sin()).collect();
/// let s = rild_dsp::response_spectrum(&ag, 0.01, &[0.5, 1.0, 2.0], 0.05).unwrap();
/// let w = 2.0 * std::f64::consts::PI / 0.5;
/// assert!((s.pseudo_acceleration_m_per_s2[0] - w * w * s.displacement_m[0]).abs() < 1e-12);
/// ```
pub fn response_spectrum(
    ground_acceleration: &[f64],
    dt_s: f64,
    period_s: &[f64],
    damping_ratio: f64,
) -> Result<ResponseSpectrum, ConfigError> {
    let mut acc = SpectrumAccumulator::new(dt_s, period_s, damping_ratio)?;
    acc.push(ground_acceleration);
    Ok(acc.spectrum())
}

/// Oscillators advanced together, one per lane: a fixed-width loop the compiler keeps in
/// vector registers (the periods are independent; only the samples are sequential).
const LANES: usize = 8;

/// [`LANES`] oscillators' coefficients (lane-major), states and peaks.
#[derive(Clone, Debug, Default)]
struct Group {
    phi: [[f64; LANES]; 4],
    g0: [[f64; LANES]; 2],
    g1: [[f64; LANES]; 2],
    accel: [[f64; LANES]; 2],
    u: [f64; LANES],
    v: [f64; LANES],
    peak_u: [f64; LANES],
    peak_a: [f64; LANES],
}

impl Group {
    fn set(&mut self, lane: usize, s: &Step) {
        for (c, p) in self.phi.iter_mut().zip(s.phi) {
            c[lane] = p;
        }
        for i in 0..2 {
            (self.g0[i][lane], self.g1[i][lane], self.accel[i][lane]) = (s.g0[i], s.g1[i], s.accel[i]);
        }
    }

    /// Steps every lane through `samples`, the input before the first being `previous`; the
    /// arithmetic of [`Step::advance`] and [`Step::absolute_acceleration`], lane by lane.
    fn run(&mut self, mut previous: f64, samples: &[f64]) {
        let (phi, g0, g1, accel) = (&self.phi, &self.g0, &self.g1, &self.accel);
        let (mut u, mut v, mut pu, mut pa) = (self.u, self.v, self.peak_u, self.peak_a);
        for &a in samples {
            for i in 0..LANES {
                let u1 = phi[0][i] * u[i] + phi[1][i] * v[i] + g0[0][i] * previous + g1[0][i] * a;
                let v1 = phi[2][i] * u[i] + phi[3][i] * v[i] + g0[1][i] * previous + g1[1][i] * a;
                u[i] = u1;
                v[i] = v1;
                pu[i] = running_peak(pu[i], u1.abs());
                pa[i] = running_peak(pa[i], (accel[0][i] * u1 + accel[1][i] * v1).abs());
            }
            previous = a;
        }
        (self.u, self.v, self.peak_u, self.peak_a) = (u, v, pu, pa);
    }
}

/// [`response_spectrum`] fed in blocks: the same recurrence, one oscillator per period, so a
/// long record streamed block by block gives the same numbers as the whole record at once.
/// The step's coefficients are computed once per period; pushing allocates nothing.
#[derive(Clone, Debug)]
pub struct SpectrumAccumulator {
    periods: Vec<f64>,
    omega: Vec<f64>,
    /// The periods in groups of [`LANES`], the last padded with copies of the last period.
    groups: Vec<Group>,
    previous: Option<f64>,
}

impl SpectrumAccumulator {
    /// Oscillators of periods `period_s` and damping ratio `damping_ratio` (`0 ≤ ζ ≤ 0.999`)
    /// at rest, for input sampled every `dt_s`.
    pub fn new(dt_s: f64, period_s: &[f64], damping_ratio: f64) -> Result<Self, ConfigError> {
        let steps = period_s
            .iter()
            .map(|&t| check(dt_s, t, damping_ratio).map(|()| Step::new(t, damping_ratio, dt_s)))
            .collect::<Result<Vec<_>, _>>()?;
        let groups = steps
            .chunks(LANES)
            .map(|chunk| {
                let mut g = Group::default();
                for lane in 0..LANES {
                    g.set(lane, chunk.get(lane).unwrap_or(&chunk[chunk.len() - 1]));
                }
                g
            })
            .collect();
        Ok(Self {
            periods: period_s.to_vec(),
            omega: steps.iter().map(|s| s.omega).collect(),
            groups,
            previous: None,
        })
    }

    /// The next samples of the input (m/s²).
    pub fn push(&mut self, samples: &[f64]) {
        let Some((&last, _)) = samples.split_last() else { return };
        // The first sample of the record only starts the recurrence.
        let (first, rest) = match self.previous {
            Some(p) => (p, samples),
            None => (samples[0], &samples[1..]),
        };
        for g in &mut self.groups {
            g.run(first, rest);
        }
        self.previous = Some(last);
    }

    /// Per period, in order: peak `|u|` and peak absolute acceleration.
    fn peaks(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.groups.iter().flat_map(|g| g.peak_u.into_iter().zip(g.peak_a)).take(self.periods.len())
    }

    /// The spectra of what was pushed.
    pub fn spectrum(&self) -> ResponseSpectrum {
        let sd: Vec<f64> = self.peaks().map(|p| p.0).collect();
        ResponseSpectrum {
            period_s: self.periods.clone(),
            pseudo_velocity_m_per_s: sd.iter().zip(&self.omega).map(|(d, w)| w * d).collect(),
            pseudo_acceleration_m_per_s2: sd.iter().zip(&self.omega).map(|(d, w)| w * w * d).collect(),
            absolute_acceleration_m_per_s2: self.peaks().map(|p| p.1).collect(),
            displacement_m: sd,
        }
    }
}

/// `count` periods spaced evenly in log from `from_s` to `to_s` (both included), merged with
/// `exact` and sorted ascending, duplicates removed: a spectrum's grid that also hits the
/// periods a reader quotes.
///
/// ```
/// let p = rild_dsp::offline::log_periods(60, 0.05, 10.0, &[0.5, 1.0, 2.0, 4.0]);
/// assert!(p.len() >= 60 && p.contains(&1.0) && p[0] == 0.05);
/// ```
pub fn log_periods(count: usize, from_s: f64, to_s: f64, exact: &[f64]) -> Vec<f64> {
    let steps = count.saturating_sub(1).max(1) as f64;
    let ratio = (to_s / from_s).ln() / steps;
    let mut p: Vec<f64> = (0..count).map(|i| from_s * (ratio * i as f64).exp()).collect();
    if let Some(last) = p.last_mut() {
        *last = to_s;
    }
    p.extend_from_slice(exact);
    p.sort_by(f64::total_cmp);
    p.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * b.abs());
    p
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::PI;

    /// Free response with initial conditions `(u0, v0)` at time `t`.
    fn free(omega: f64, zeta: f64, u0: f64, v0: f64, t: f64) -> f64 {
        let wd = omega * (1.0 - zeta * zeta).sqrt();
        (-zeta * omega * t).exp() * (u0 * (wd * t).cos() + (v0 + zeta * omega * u0) / wd * (wd * t).sin())
    }

    /// A ramp is piecewise linear, so the recurrence must reproduce the closed form to
    /// rounding (1e-12 relative to the peak), even with Δt = T/3.
    #[test]
    fn exact_for_a_ramp() {
        for (dt, period, zeta) in [(0.01, 1.0, 0.05), (0.3, 0.9, 0.0), (0.002, 0.05, 0.4)] {
            let r = 2.0;
            let n = 600_u32;
            let ag: Vec<f64> = (0..n).map(|i| r * f64::from(i) * dt).collect();
            let out = sdof_response(&ag, dt, period, zeta).unwrap();
            let w = 2.0 * PI / period;
            let (up0, vp) = (2.0 * zeta * r / w.powi(3), -r / (w * w));
            let peak = out.displacement.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            for (i, u) in out.displacement.iter().enumerate() {
                let t = f64::from(u32::try_from(i).unwrap()) * dt;
                let exact = up0 + vp * t + free(w, zeta, -up0, -vp, t);
                assert!((u - exact).abs() < 1e-12 * peak, "dt={dt} T={period} i={i}: {u} vs {exact}");
            }
        }
    }

    /// Harmonic ground acceleration `A sin Ωt` from rest: closed form = steady state +
    /// free response cancelling it at t = 0. The sampled sine is only piecewise linear to
    /// O((ΩΔt)²/8) ≈ 5e-6 here, so spectral values agree to 1e-4 relative.
    #[test]
    fn harmonic_input_matches_closed_form_spectrum() {
        let (dt, amp, big_omega, zeta) = (0.001, 3.0, 2.0 * PI * 1.0, 0.05);
        let n = 20_000_u32;
        let ag: Vec<f64> = (0..n).map(|i| amp * (big_omega * f64::from(i) * dt).sin()).collect();
        let periods = [0.3, 0.8, 1.0, 1.25, 3.0];
        let spec = response_spectrum(&ag, dt, &periods, zeta).unwrap();
        for (k, &period) in periods.iter().enumerate() {
            let w = 2.0 * PI / period;
            // Steady state u_s = Im[−A e^{iΩt}/(ω² − Ω² + 2iζωΩ)] = X sin Ωt + Y cos Ωt.
            let (dr, di) = (w * w - big_omega * big_omega, 2.0 * zeta * w * big_omega);
            let mag2 = dr * dr + di * di;
            let (x_coef, y_coef) = (-amp * dr / mag2, amp * di / mag2);
            let (us0, vs0) = (y_coef, x_coef * big_omega);
            let exact = (0..n)
                .map(|i| {
                    let t = f64::from(i) * dt;
                    let steady = x_coef * (big_omega * t).sin() + y_coef * (big_omega * t).cos();
                    (steady + free(w, zeta, -us0, -vs0, t)).abs()
                })
                .fold(0.0, f64::max);
            let sd = spec.displacement_m[k];
            assert!((sd - exact).abs() < 1e-4 * exact, "T={period}: {sd} vs {exact}");
            assert!((spec.pseudo_velocity_m_per_s[k] - w * exact).abs() < 1e-4 * w * exact);
        }
    }

    /// A sine at the oscillator's own period from rest: `u` grows towards the steady amplitude
    /// `A/(2ζω²)` as `1 − e^{−ζωt}`, and with the transient in closed form the spectral
    /// pseudo-acceleration after 40 cycles is `ω²·max|u|` of the closed form, to the
    /// piecewise-linear sampling error `(ωΔt)²/8` (5e-6 here): 1e-4 relative.
    #[test]
    fn sine_at_resonance_matches_its_closed_form() {
        let (dt, amp, zeta, period) = (0.001, 1.5, 0.05, 1.0);
        let w = 2.0 * PI / period;
        let n = 40_000_u32;
        let ag: Vec<f64> = (0..n).map(|i| amp * (w * f64::from(i) * dt).sin()).collect();
        let spec = response_spectrum(&ag, dt, &[period], zeta).unwrap();
        // Steady state at Ω = ω: u_s = A/(2ζω²)·cos ωt; the free part cancels u_s(0), u̇_s(0).
        let x = amp / (2.0 * zeta * w * w);
        let exact = (0..n)
            .map(|i| {
                let t = f64::from(i) * dt;
                (x * (w * t).cos() + free(w, zeta, -x, 0.0, t)).abs()
            })
            .fold(0.0, f64::max);
        let psa = spec.pseudo_acceleration_m_per_s2[0];
        assert!((psa - w * w * exact).abs() < 1e-4 * w * w * exact, "{psa} vs {}", w * w * exact);
        // After 40 cycles the envelope is within e^{−ζω·40 s} of the steady amplitude.
        assert!((psa - amp / (2.0 * zeta)).abs() < 1e-3 * amp / (2.0 * zeta));
    }

    /// Streaming in uneven blocks gives the numbers of the whole record at once, bit for bit.
    #[test]
    fn blocks_give_the_whole_record_numbers() {
        let ag: Vec<f64> = (0..5000_u32).map(|i| (f64::from(i) * 0.013).sin() * f64::from(i % 7)).collect();
        let periods = log_periods(60, 0.05, 10.0, &[0.5, 1.0, 2.0, 4.0]);
        let whole = response_spectrum(&ag, 0.005, &periods, 0.05).unwrap();
        let mut acc = SpectrumAccumulator::new(0.005, &periods, 0.05).unwrap();
        for block in ag.chunks(777) {
            acc.push(block);
        }
        assert_eq!(acc.spectrum(), whole);
        assert_eq!(periods.len(), 64);
        for p in [0.5, 1.0, 2.0, 4.0] {
            assert!(periods.contains(&p));
        }
    }

    #[test]
    fn rejects_bad_parameters() {
        assert!(matches!(
            response_spectrum(&[0.0; 4], 0.01, &[1.0, -1.0], 0.05),
            Err(ConfigError::NotPositive { parameter: "period_s", .. })
        ));
        assert!(sdof_response(&[0.0; 4], 0.01, 1.0, 1.0).is_err());
    }
}
