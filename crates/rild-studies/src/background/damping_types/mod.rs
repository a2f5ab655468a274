//! `study damping-types` (docs/studies.md §7; the source's chapter 4): viscous, Coulomb, MHF
//! and RILD damping side by side. The element force transfer functions (`c·iω` against
//! `iηk·sgn ω`); hysteresis loops of viscous, Coulomb and RILD under prescribed sines with the
//! equal-energy calibration, and the energy each dissipates per cycle against frequency
//! (computed from the loops, beside the closed forms of docs/theory.md §2); the docs/models.md B SDOF
//! with viscous `ζ`, MHF (gain found by bisection for RILD's peak displacement) and RILD `η`
//! under a record; RILD against viscous transfer functions and time histories under two
//! records; the pseudo-velocity response spectrum of the long-period record.

use std::f64::consts::PI;

use rild_devices::{CoulombConfig, DeviceInput};
use rild_dsp::Process;
use serde::{Deserialize, Serialize};

use super::SdofOutcome;
use rild_study_kit::{Context, Scenario, Study};

use crate::StudyError;
use rild_study_kit::RecordChoice;

mod sdof;
mod sections;
mod summary;

pub use summary::{
    DampingTypesSummary, MhfComparison, PseudoVelocity, RecordRun, SdofRunRow, SineEnergy, TransferRow,
};

/// The scenario of `study damping-types` (`fixtures/scenarios/damping-types.ron`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DampingTypesConfig {
    /// SDOF structure fixture (docs/models.md B).
    pub structure: String,
    /// The element calibration of docs/theory.md §2.
    pub elements: ElementCalibration,
    /// Prescribed sine inputs of the hysteresis loops.
    pub sines: Vec<SineInput>,
    /// Energy-per-cycle sweep: amplitude (m), band (Hz) and points.
    pub energy_sweep: EnergySweep,
    /// Viscous damping ratio `ζ` of the SDOF comparison.
    pub viscous_damping_ratio: f64,
    /// RILD loss factor `η` of the SDOF comparison.
    pub loss_factor: f64,
    /// MHF regularisation velocity `v_ε` (m/s): `sgn ẋ` becomes `tanh(ẋ/v_ε)`.
    pub mhf_regularisation_velocity_m_per_s: f64,
    /// Time step of the time-stepped runs (s; records resampled to it).
    pub dt_s: f64,
    /// The record of the viscous–MHF–RILD comparison (Kobe in the source).
    pub mhf_record: RecordChoice,
    /// Records of the RILD-against-viscous time histories (Kobe and Sakishima in the source).
    pub records: Vec<RecordChoice>,
    /// Band of the transfer-function figures (Hz).
    pub frequency_band_hz: (f64, f64),
    /// Points across that band.
    pub frequency_points: usize,
    /// The pseudo-velocity spectrum of the long-period record.
    pub spectrum: SpectrumSettings,
}

/// docs/theory.md §2: harmonic 0.25 m, 0.25 Hz; `c = 3134 N·s/m`, `ηk = 4910 N/m`, `μN = 981 N`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ElementCalibration {
    /// Viscous coefficient `c` (N·s/m).
    pub viscous_n_s_per_m: f64,
    /// RILD gain `ηk` (N/m).
    pub rild_eta_k_n_per_m: f64,
    /// Coulomb force `μN` (N).
    pub coulomb_force_n: f64,
    /// Coulomb regularisation velocity `v_ε` (m/s).
    pub coulomb_regularisation_velocity_m_per_s: f64,
}

/// A prescribed sine `u₀ sin 2πft`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SineInput {
    /// Amplitude `u₀` (m).
    pub amplitude_m: f64,
    /// Frequency `f` (Hz).
    pub frequency_hz: f64,
}

/// Energy-per-cycle sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnergySweep {
    /// Amplitude (m).
    pub amplitude_m: f64,
    /// Band (Hz).
    pub band_hz: (f64, f64),
    /// Points.
    pub points: usize,
}

/// Pseudo-velocity spectrum settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpectrumSettings {
    /// The record (the shipped substitute for Sakishima).
    pub record: RecordChoice,
    /// Damping ratio of the oscillators.
    pub damping_ratio: f64,
    /// Period band (s).
    pub period_band_s: (f64, f64),
    /// Periods across it.
    pub points: usize,
    /// Figure and table note on what the record stands for.
    pub note: String,
    /// The source's published peak of its record (m/s) and its period (s), printed beside ours.
    pub source_peak_m_per_s: f64,
    /// Period of the source's peak (s).
    pub source_peak_period_s: f64,
}

/// Samples per cycle of the prescribed sines.
const PER_CYCLE: usize = 4000;

/// Forces of viscous, Coulomb and RILD elements over one closed cycle of `u₀ sin ωt`
/// (the last of three, so the Coulomb element's start is forgotten): `(x, [F_visc, F_coul, F_rild])`.
/// RILD is `ηk·x̃` with `x̃ = −H{x}` by FFT over the whole periods, which is exact there.
fn element_cycle(cal: &ElementCalibration, sine: SineInput) -> Result<(Vec<f64>, [Vec<f64>; 3]), StudyError> {
    crate::positive("sines.amplitude_m", sine.amplitude_m)?;
    crate::positive("sines.frequency_hz", sine.frequency_hz)?;
    let w = 2.0 * PI * sine.frequency_hz;
    let dt = 1.0 / (sine.frequency_hz * PER_CYCLE as f64);
    let n = 3 * PER_CYCLE;
    let x: Vec<f64> = (0..n).map(|i| sine.amplitude_m * (w * i as f64 * dt).sin()).collect();
    let v: Vec<f64> = (0..n).map(|i| sine.amplitude_m * w * (w * i as f64 * dt).cos()).collect();
    let mut coulomb = CoulombConfig {
        friction_force_n: cal.coulomb_force_n,
        regularisation_velocity_m_per_s: cal.coulomb_regularisation_velocity_m_per_s,
    }
    .build(dt)
    .map_err(|source| StudyError::Device { component: "elements coulomb", source })?;
    let preceded = rild_dsp::preceded_displacement(&x, n)
        .map_err(|source| StudyError::Signal { context: "Hilbert transform", source })?;
    let last = 2 * PER_CYCLE..=n - 1;
    let closed = |y: Vec<f64>| {
        let mut c: Vec<f64> = y[last.clone()].to_vec();
        c.push(y[2 * PER_CYCLE]);
        c
    };
    let viscous = closed(v.iter().map(|v| cal.viscous_n_s_per_m * v).collect());
    let friction =
        closed(x.iter().zip(&v).map(|(&x, &v)| coulomb.process(DeviceInput::motion(x, v))).collect());
    let rild = closed(preceded.iter().map(|p| cal.rild_eta_k_n_per_m * p).collect());
    Ok((closed(x), [viscous, friction, rild]))
}

const ELEMENTS: [&str; 3] = ["viscous", "coulomb", "rild"];

impl Scenario for DampingTypesConfig {
    fn validate(&self) -> Result<(), StudyError> {
        let cal = &self.elements;
        let (f_lo, f_hi) = self.frequency_band_hz;
        crate::positive("elements.viscous_n_s_per_m", cal.viscous_n_s_per_m)?;
        crate::positive("elements.rild_eta_k_n_per_m", cal.rild_eta_k_n_per_m)?;
        crate::positive("elements.coulomb_force_n", cal.coulomb_force_n)?;
        crate::positive("dt_s", self.dt_s)?;
        rild_study_kit::records::check_unique_folders(&self.records, "records")?;
        if !(f_lo >= 0.0 && f_hi > f_lo && f_hi.is_finite()) || self.frequency_points < 2 {
            return Err(StudyError::parameter(
                "frequency_band_hz.1",
                f_hi,
                "need 0 ≤ low < high, finite, and frequency_points ≥ 2",
            ));
        }
        Ok(())
    }
}

/// The study.
#[derive(Clone, Copy, Debug)]
pub struct DampingTypes;

impl Study for DampingTypes {
    const NAME: &'static str = "damping-types";
    const DESCRIPTION: &'static str = "viscous, Coulomb, MHF and RILD damping on an SDOF: loops, energy per cycle, responses, transfer functions, spectra";

    type Scenario = DampingTypesConfig;
    type Outcome = SdofOutcome<DampingTypesSummary>;

    fn run(
        scenario: &DampingTypesConfig,
        ctx: &Context<'_>,
    ) -> Result<SdofOutcome<DampingTypesSummary>, StudyError> {
        super::run(scenario, ctx, DampingTypesConfig::run_into)
    }
}

#[cfg(test)]
mod tests {
    use super::super::elements::loop_energy_j;
    use super::*;

    fn calibration() -> ElementCalibration {
        ElementCalibration {
            viscous_n_s_per_m: 3134.0,
            rild_eta_k_n_per_m: 4910.0,
            coulomb_force_n: 981.0,
            coulomb_regularisation_velocity_m_per_s: 1e-4,
        }
    }

    #[test]
    fn loop_energies_match_theory_closed_forms() {
        // docs/theory.md §2: πcωu₀², 4μNu₀ (regularised: O(v_ε/(u₀ω)) low), πηku₀². Trapezoidal
        // loops of 4000 points: 1e-5 for the smooth ones, 2e-3 for Coulomb at v_ε = 0.1 mm/s.
        let cal = calibration();
        for sine in [
            SineInput { amplitude_m: 0.25, frequency_hz: 0.25 },
            SineInput { amplitude_m: 0.5, frequency_hz: 0.5 },
        ] {
            let (x, f) = element_cycle(&cal, sine).unwrap();
            let (u0, w) = (sine.amplitude_m, 2.0 * PI * sine.frequency_hz);
            let closed = [
                PI * cal.viscous_n_s_per_m * w * u0 * u0,
                4.0 * cal.coulomb_force_n * u0,
                PI * cal.rild_eta_k_n_per_m * u0 * u0,
            ];
            let tolerance = [1e-5, 2e-3, 1e-5];
            for j in 0..3 {
                let e = loop_energy_j(&x, &f[j]);
                assert!((e / closed[j] - 1.0).abs() < tolerance[j], "{j}: {e} vs {}", closed[j]);
            }
        }
    }

    #[test]
    fn equal_energy_calibration_holds_at_quarter_metre_quarter_hertz() {
        // The source's calibration gives each element about 965–981 J per cycle (within 2%).
        let cal = calibration();
        let (x, f) = element_cycle(&cal, SineInput { amplitude_m: 0.25, frequency_hz: 0.25 }).unwrap();
        let e: Vec<f64> = f.iter().map(|f| loop_energy_j(&x, f)).collect();
        let mean = e.iter().sum::<f64>() / 3.0;
        assert!(e.iter().all(|e| (e / mean - 1.0).abs() < 0.02), "{e:?}");
    }
}
