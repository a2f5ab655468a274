//! Along-wind turbulence at many heights (docs/models.md H): a power-law mean profile, the
//! Kaimal spectrum and Davenport's coherence, simulated by the spectral representation method
//! (Shinozuka and Deodatis 1991; Deodatis 1996) and turned into quasi-steady drag.
//!
//! - mean speed `U(z) = U_ref (z/z_ref)^α`;
//! - one-sided Kaimal spectrum `S(z, n) = 200 u*² (z/U) / (1 + 50 n z/U)^{5/3}` (m²/s²/Hz) with
//!   the friction velocity `u* = κ U_ref / ln(z_ref/z₀)` of the log law at the reference
//!   height (`κ = 0.4`);
//! - Davenport's coherence `γ(Δz, n) = exp(−C_z n |z_j − z_k| / ((U_j + U_k)/2))`;
//! - cross-spectral matrix `S_jk = √(S_j S_k) γ_jk`, factorised `S = H Hᵀ` (Cholesky, real, as
//!   the coherence is) at each frequency `n_l = l Δn`, `Δn = 1/T`, `l = 1..=L` up to the cutoff;
//! - `u_j(t) = Σ_{m ≤ j} Σ_l H_jm(n_l) √(2 Δn) cos(2π n_l t + φ_ml)` with independent phases
//!   `φ_ml ~ U[0, 2π)` (ChaCha8 seeded with `seed`), summed by one inverse real FFT per height:
//!   the first point's variance over the record is exactly `Σ_l S_11(n_l) Δn`; the others' is
//!   that sum only over the ensemble, since at one frequency their components of different
//!   phases `φ_ml` leave cross terms in a single record (single-indexed frequencies: Gaussian
//!   with the target cross-spectrum over the ensemble; a single record's coherence scatters
//!   about the target and converges when averaged over frequency bands);
//! - drag on a tributary height `h_j`: `F_j = ½ ρ C_d B h_j (U_j + u_j)|U_j + u_j|`, whose
//!   fluctuating linear part is `ρ C_d B h_j U_j u_j` (the `½ρC_dB·2Uu` term); the structure's
//!   own velocity is left out of the relative speed (no aerodynamic damping).

use std::f64::consts::TAU;

use num_complex::Complex;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rild_dsp::RealFftPlans;
use serde::{Deserialize, Serialize};

use crate::RecordError;
use crate::road::{parameter, positive};

/// Von Kármán's constant of the log law.
pub const VON_KARMAN: f64 = 0.4;

/// Settings of the turbulence field.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WindConfig {
    /// Mean speed at the reference height (m/s).
    pub reference_speed_m_per_s: f64,
    /// Reference height (m).
    pub reference_height_m: f64,
    /// Power-law exponent `α` of the mean profile.
    pub profile_exponent: f64,
    /// Roughness length `z₀` (m) of the friction velocity.
    pub roughness_length_m: f64,
    /// Davenport's decay coefficient `C_z` (vertical).
    pub coherence_decay: f64,
    /// Highest simulated frequency (Hz).
    pub cutoff_hz: f64,
    /// Record length `T` (s), also the period of the simulated record.
    pub duration_s: f64,
    /// Sample period (s); `1/(2 dt)` must exceed the cutoff.
    pub dt_s: f64,
    /// Air density (kg/m³).
    pub air_density_kg_per_m3: f64,
    /// Seed of the phases.
    pub seed: u64,
}

/// Largest number of heights simulated together (the Cholesky per frequency grows as its cube).
pub const MAX_POINTS: usize = 1000;

impl WindConfig {
    /// Checks every field; errors name it and its value.
    pub fn validate(&self) -> Result<(), RecordError> {
        positive("reference_speed_m_per_s", self.reference_speed_m_per_s)?;
        positive("reference_height_m", self.reference_height_m)?;
        positive("roughness_length_m", self.roughness_length_m)?;
        if self.roughness_length_m >= self.reference_height_m {
            return Err(parameter(
                "roughness_length_m",
                self.roughness_length_m,
                "must be below reference_height_m",
            ));
        }
        if !(self.profile_exponent.is_finite() && (0.0..1.0).contains(&self.profile_exponent)) {
            return Err(parameter("profile_exponent", self.profile_exponent, "must be in [0, 1)"));
        }
        positive("coherence_decay", self.coherence_decay)?;
        positive("cutoff_hz", self.cutoff_hz)?;
        positive("duration_s", self.duration_s)?;
        positive("dt_s", self.dt_s)?;
        positive("air_density_kg_per_m3", self.air_density_kg_per_m3)?;
        if self.cutoff_hz * 2.0 * self.dt_s >= 1.0 {
            return Err(parameter(
                "cutoff_hz",
                self.cutoff_hz,
                "must lie below the Nyquist frequency 1/(2 dt_s)",
            ));
        }
        let samples = self.duration_s / self.dt_s;
        if !(16.0..=1e8).contains(&samples) {
            return Err(parameter("duration_s", self.duration_s, "must hold 16 to 1e8 samples of dt_s"));
        }
        if self.cutoff_hz * self.duration_s < 1.0 {
            return Err(parameter("cutoff_hz", self.cutoff_hz, "holds no harmonic of the record"));
        }
        Ok(())
    }

    /// Mean speed at height `z_m` (m/s).
    pub fn mean_speed_m_per_s(&self, z_m: f64) -> f64 {
        self.reference_speed_m_per_s * (z_m / self.reference_height_m).powf(self.profile_exponent)
    }

    /// Friction velocity `u*` (m/s).
    pub fn friction_velocity_m_per_s(&self) -> f64 {
        VON_KARMAN * self.reference_speed_m_per_s / (self.reference_height_m / self.roughness_length_m).ln()
    }

    /// One-sided Kaimal spectrum at height `z_m` and frequency `n_hz` (m²/s²/Hz).
    pub fn kaimal(&self, z_m: f64, n_hz: f64) -> f64 {
        let u = self.mean_speed_m_per_s(z_m);
        let us = self.friction_velocity_m_per_s();
        200.0 * us * us * (z_m / u) / (1.0 + 50.0 * n_hz * z_m / u).powf(5.0 / 3.0)
    }

    /// Davenport's coherence between heights `z1`, `z2` at `n_hz`.
    pub fn coherence(&self, z1: f64, z2: f64, n_hz: f64) -> f64 {
        let u = 0.5 * (self.mean_speed_m_per_s(z1) + self.mean_speed_m_per_s(z2));
        (-self.coherence_decay * n_hz * (z1 - z2).abs() / u).exp()
    }
}

/// Simulated turbulence `u_j(t)` (m/s) at each of `heights_m`, sampled every `dt_s` from
/// `t = 0`, `round(duration/dt)` samples each (module docs).
///
/// # Errors
///
/// A setting or height is out of range, the memory budget is exceeded, or the cross-spectral
/// matrix is not positive definite (coincident heights).
pub fn turbulence(config: &WindConfig, heights_m: &[f64]) -> Result<Vec<Vec<f64>>, RecordError> {
    config.validate()?;
    let p = heights_m.len();
    if p == 0 || p > MAX_POINTS {
        return Err(parameter("heights", p as f64, "must hold 1 to 1000 heights"));
    }
    for &z in heights_m {
        positive("height_m", z)?;
    }
    let samples = (config.duration_s / config.dt_s).round() as usize;
    let samples = samples + samples % 2;
    let dn = 1.0 / (samples as f64 * config.dt_s);
    let harmonics = ((config.cutoff_hz / dn * (1.0 + 1e-12)).floor() as usize).min(samples / 2 - 1);
    crate::budget::check((p as u128) * (samples as u128 + 2 * harmonics as u128 + p as u128) * 16, || {
        format!("wind field: {p} heights × {samples} samples")
    })?;
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    // phases[m][l]: one draw per (height, harmonic), in that order, so a realisation depends
    // on the seed, the heights and the harmonic grid only.
    let phases: Vec<Vec<Complex<f64>>> = (0..p)
        .map(|_| (0..harmonics).map(|_| Complex::from_polar(1.0, TAU * rng.random::<f64>())).collect())
        .collect();
    let mut spectra: Vec<Vec<Complex<f64>>> = vec![vec![Complex::new(0.0, 0.0); samples / 2 + 1]; p];
    let mut h = vec![0.0; p * p];
    for l in 0..harmonics {
        let n = (l + 1) as f64 * dn;
        let s: Vec<f64> = heights_m.iter().map(|&z| config.kaimal(z, n)).collect();
        cholesky_of_cross_spectrum(config, heights_m, &s, n, &mut h).ok_or_else(|| {
            parameter(
                "heights",
                n,
                "cross-spectral matrix not positive definite at this frequency (Hz): coincident heights?",
            )
        })?;
        let scale = (2.0 * dn).sqrt() * 0.5;
        for j in 0..p {
            let mut sum = Complex::new(0.0, 0.0);
            for m in 0..=j {
                sum += phases[m][l] * h[j * p + m];
            }
            // The unnormalised inverse real FFT of X_k = (A/2) e^{iφ} is A cos(2πki/N + φ).
            spectra[j][l + 1] = sum * scale;
        }
    }
    let mut planner = RealFftPlans::new();
    let inverse = planner.inverse(samples);
    let mut scratch = inverse.make_scratch_vec();
    let mut out = Vec::with_capacity(p);
    for spectrum in &mut spectra {
        let mut u = inverse.make_output_vec();
        inverse.process_with_scratch(spectrum, &mut u, &mut scratch).map_err(|e| RecordError::Format {
            file: "<wind>".into(),
            line: 0,
            message: e.to_string(),
        })?;
        out.push(u);
    }
    Ok(out)
}

/// Lower Cholesky factor of `S_jk = √(S_j S_k) γ_jk` into `h` (row-major `p×p`), `None` if not
/// positive definite.
fn cholesky_of_cross_spectrum(
    config: &WindConfig,
    z: &[f64],
    s: &[f64],
    n: f64,
    h: &mut [f64],
) -> Option<()> {
    let p = z.len();
    for j in 0..p {
        for k in 0..=j {
            let target = (s[j] * s[k]).sqrt() * config.coherence(z[j], z[k], n);
            let dot: f64 = (0..k).map(|m| h[j * p + m] * h[k * p + m]).sum();
            if j == k {
                let d = target - dot;
                if !(d > 0.0) {
                    return None;
                }
                h[j * p + j] = d.sqrt();
            } else {
                h[j * p + k] = (target - dot) / h[k * p + k];
            }
        }
        for k in j + 1..p {
            h[j * p + k] = 0.0;
        }
    }
    Some(())
}

/// Quasi-steady drag `½ ρ C_d B h (U + u)|U + u|` (N) of one tributary area.
pub fn drag_n(
    config: &WindConfig,
    drag_coefficient: f64,
    area_m2: f64,
    mean_m_per_s: f64,
    gust_m_per_s: f64,
) -> f64 {
    let v = mean_m_per_s + gust_m_per_s;
    0.5 * config.air_density_kg_per_m3 * drag_coefficient * area_m2 * v * v.abs()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn config() -> WindConfig {
        WindConfig {
            reference_speed_m_per_s: 20.0,
            reference_height_m: 10.0,
            profile_exponent: 0.25,
            roughness_length_m: 0.3,
            coherence_decay: 10.0,
            cutoff_hz: 4.0,
            duration_s: 3600.0,
            dt_s: 0.1,
            air_density_kg_per_m3: 1.22,
            seed: 7,
        }
    }

    /// Means of `x` over the bins of `f` in each band.
    fn band_means(f: &[f64], x: &[f64], bands: &[(f64, f64)]) -> Vec<f64> {
        bands
            .iter()
            .map(|&(lo, hi)| {
                let v: Vec<f64> =
                    f.iter().zip(x).filter(|(f, _)| (lo..hi).contains(*f)).map(|(_, x)| *x).collect();
                v.iter().sum::<f64>() / v.len() as f64
            })
            .collect()
    }

    const BANDS: [(f64, f64); 5] = [(0.02, 0.05), (0.05, 0.1), (0.1, 0.2), (0.2, 0.5), (0.5, 1.0)];

    #[test]
    fn the_simulated_spectrum_and_coherence_match_the_targets_band_by_band() {
        // One hour at 10 Hz, Welch segments of 2048 samples (205 s, 34 half-overlapping):
        // about 17 % scatter per bin, averaged over 6 to 100 bins per band. Tolerances fixed
        // before looking: 12 % on the PSD's band means, 0.06 on the coherence γ²'s (whose
        // Welch estimate is biased up by about (1 − γ²)²/segments, under 0.03 here).
        let c = config();
        let z = [100.0, 108.0, 200.0];
        let u = turbulence(&c, &z).unwrap();
        let dt = c.dt_s;
        for (j, &zj) in z.iter().enumerate() {
            let psd = rild_dsp::welch_psd(&u[j], dt, 2048, 1024).unwrap();
            let target: Vec<f64> = psd.frequency_hz.iter().map(|&n| c.kaimal(zj, n)).collect();
            let got = band_means(&psd.frequency_hz, &psd.density, &BANDS);
            let want = band_means(&psd.frequency_hz, &target, &BANDS);
            for (b, (g, w)) in got.iter().zip(&want).enumerate() {
                assert!((g / w - 1.0).abs() < 0.12, "z = {zj}, band {:?}: {g} vs {w}", BANDS[b]);
            }
        }
        let h = rild_dsp::welch_h1(&u[0], &u[1], dt, 2048, 1024).unwrap();
        let target: Vec<f64> = h.frequency_hz.iter().map(|&n| c.coherence(z[0], z[1], n).powi(2)).collect();
        let got = band_means(&h.frequency_hz, &h.coherence, &BANDS);
        let want = band_means(&h.frequency_hz, &target, &BANDS);
        for (b, (g, w)) in got.iter().zip(&want).enumerate() {
            assert!((g - w).abs() < 0.06, "band {:?}: γ² {g} vs {w}", BANDS[b]);
        }
    }

    #[test]
    fn the_variance_is_the_sum_of_the_target_over_the_harmonics_and_the_seed_fixes_the_record() {
        let c = WindConfig { duration_s: 600.0, ..config() };
        let u = turbulence(&c, &[50.0]).unwrap();
        let dn = 1.0 / 600.0;
        let expected: f64 = (1..=2400).map(|l| c.kaimal(50.0, f64::from(l) * dn) * dn).sum();
        let var = u[0].iter().map(|x| x * x).sum::<f64>() / u[0].len() as f64;
        assert!((var / expected - 1.0).abs() < 1e-9, "{var} vs {expected}");
        assert_eq!(u, turbulence(&c, &[50.0]).unwrap());
        assert_ne!(u, turbulence(&WindConfig { seed: 8, ..c }, &[50.0]).unwrap());
    }

    #[test]
    fn bad_settings_are_named() {
        let e = WindConfig { cutoff_hz: 6.0, ..config() }.validate().unwrap_err().to_string();
        assert!(e.contains("cutoff_hz = 6"), "{e}");
        let e = turbulence(&config(), &[10.0, 10.0]).unwrap_err().to_string();
        assert!(e.contains("heights"), "{e}");
    }
}
