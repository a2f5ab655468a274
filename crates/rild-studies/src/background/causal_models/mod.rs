//! `study causal-models` (docs/studies.md §7; the source's chapter 5): the causal models of
//! RILD side by side on the docs/models.md B SDOF. Storage and loss moduli and damping-force
//! transfer functions of noncausal RILD, Biot 1 (`ε` with `|K_B(ω_n) − k| = ηk`), Biot 2
//! (`ε` given), Makris (`ε = ω_n`) and CFB (`ω_f = ω_n`); the SDOF's displacement,
//! acceleration and force transfer functions; time histories and loops under a record (all
//! five are linear, so the frequency-domain solver gives each exactly); CFB loops under
//! sines against the ideal ellipse, with the phase error measured and in closed form; and
//! the preceded displacement of the discrete CFB controller in a time-stepped SDOF against
//! the exact Hilbert-based `x̃ = −H{x}` of the same displacement.

use std::f64::consts::PI;

use rild_dsp::Process;
use rild_structures::{ElementKind, biot1_epsilon_rad_s};
use serde::{Deserialize, Serialize};

use super::elements::cfb_controller;
use super::{Sdof, SdofOutcome};
use rild_study_kit::{Context, Scenario, Study};

use crate::StudyError;
use rild_study_kit::RecordChoice;
use rild_study_kit::plot::{Chart, Series};

mod sections;
mod summary;

pub use summary::{
    CausalModelsSummary, CfbSine, ModelAtNaturalFrequency, ModelRun, PrecededDisplacement, RecordResponses,
    TransferPeak,
};

/// The scenario of `study causal-models` (`fixtures/scenarios/causal-models.ron`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CausalModelsConfig {
    /// SDOF structure fixture.
    pub structure: String,
    /// Loss factor `η` of every model.
    pub loss_factor: f64,
    /// `ε` of "Biot 2" (rad/s; 1.6 in the source).
    pub biot2_epsilon_rad_s: f64,
    /// Makris' `ε` (rad/s); `None` means `ω_n`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub makris_epsilon_rad_s: Option<f64>,
    /// CFB tuning (Hz); `None` means the natural frequency.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cfb_frequency_hz: Option<f64>,
    /// Frequency band of the transfer-function figures (Hz), lowest above 0 (Makris' storage
    /// modulus is unbounded at DC).
    pub frequency_band_hz: (f64, f64),
    /// Points across that band.
    pub frequency_points: usize,
    /// Time step of the record runs (s; records resampled to it).
    pub dt_s: f64,
    /// The record of the time histories and loops (full Hachinohe in the source).
    pub record: RecordChoice,
    /// Frequencies of the CFB sine loops (Hz).
    pub sine_frequencies_hz: Vec<f64>,
    /// Amplitude of the sine inputs (m).
    pub sine_amplitude_m: f64,
    /// Sine cycles run; the last one is measured (the all-pass settles within a few `1/ω_f`).
    pub sine_cycles: usize,
    /// The preceded-displacement check: record and loss factor of the CFB-controlled SDOF.
    pub preceded: PrecededCheck,
}

/// Settings of the preceded-displacement comparison.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PrecededCheck {
    /// The record (50% Hachinohe in the source).
    pub record: RecordChoice,
    /// Loss factor of the CFB controller (0.6 in the source).
    pub loss_factor: f64,
    /// Zeros appended to the record (s), so that the response has decayed before the
    /// Hilbert transform sees its end (a cut-off response would wrap a step into `−H{x}`).
    pub free_vibration_s: f64,
}

const MODELS: [&str; 5] = ["noncausal", "biot1", "biot2", "makris", "cfb"];
const MODEL_LABELS: [&str; 5] = ["noncausal RILD", "Biot 1", "Biot 2", "Makris", "CFB"];

impl CausalModelsConfig {
    fn kinds(&self, sdof: &Sdof) -> Result<[ElementKind; 5], StudyError> {
        let eta = self.loss_factor;
        crate::positive("loss_factor", eta)?;
        crate::positive("biot2_epsilon_rad_s", self.biot2_epsilon_rad_s)?;
        let wn = sdof.natural_frequency_rad_s;
        let makris = self.makris_epsilon_rad_s.unwrap_or(wn);
        crate::positive("makris_epsilon_rad_s", makris)?;
        let wf = self.cfb_frequency_hz.map_or(wn, |f| 2.0 * PI * f);
        crate::positive("cfb_frequency_hz", wf)?;
        Ok([
            ElementKind::Rild { loss_factor: eta },
            ElementKind::Biot { loss_factor: eta, epsilon_rad_s: biot1_epsilon_rad_s(wn) },
            ElementKind::Biot { loss_factor: eta, epsilon_rad_s: self.biot2_epsilon_rad_s },
            ElementKind::Makris { loss_factor: eta, epsilon_rad_s: makris },
            ElementKind::Cfb { loss_factor: eta, filter_frequency_rad_s: wf },
        ])
    }
}

/// Steady-state phase lead (rad) and amplitude of `f` relative to `x = u₀ sin ωt` over whole
/// cycles, by projection on `sin` and `cos` (exact for a sinusoid sampled over whole periods).
pub fn phase_and_amplitude(t: &[f64], f: &[f64], omega: f64) -> (f64, f64) {
    let (mut s, mut c) = (0.0, 0.0);
    for (&t, &f) in t.iter().zip(f) {
        s += f * (omega * t).sin();
        c += f * (omega * t).cos();
    }
    let n = t.len() as f64;
    let (a, b) = (2.0 * s / n, 2.0 * c / n);
    (b.atan2(a), a.hypot(b))
}

/// One sampled cycle: time (s), displacement (m), force (N).
pub type Cycle = (Vec<f64>, Vec<f64>, Vec<f64>);

/// The force of the discrete CFB controller on a prescribed sine `u₀ sin ωt`: the last whole
/// cycle's `(t, x, F)`.
///
/// # Errors
///
/// The controller refuses its parameters.
pub fn cfb_sine_cycle(
    loss_factor: f64,
    k: f64,
    cfb_hz: f64,
    u0: f64,
    sine_hz: f64,
    cycles: usize,
) -> Result<Cycle, StudyError> {
    let per_cycle = 2000;
    let dt = 1.0 / (sine_hz * per_cycle as f64);
    let mut controller = cfb_controller(loss_factor, k, cfb_hz, dt)?;
    let w = 2.0 * PI * sine_hz;
    let total = cycles.max(2) * per_cycle;
    let (mut t, mut x, mut f) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..total {
        let time = i as f64 * dt;
        let xi = u0 * (w * time).sin();
        let fi =
            controller.process(rild_control::Measurement::device(xi, u0 * w * (w * time).cos(), 0.0, 0.0));
        if i >= total - per_cycle {
            t.push(time);
            x.push(xi);
            f.push(fi);
        }
    }
    Ok((t, x, f))
}

impl Scenario for CausalModelsConfig {
    fn validate(&self) -> Result<(), StudyError> {
        let (f_lo, f_hi) = self.frequency_band_hz;
        crate::positive("dt_s", self.dt_s)?;
        crate::positive("frequency_band_hz.0", f_lo)?;
        if !(f_hi > f_lo && f_hi.is_finite()) {
            return Err(StudyError::parameter(
                "frequency_band_hz.1",
                f_hi,
                "must be finite and above the lower bound",
            ));
        }
        if self.frequency_points < 2 {
            return Err(StudyError::parameter(
                "frequency_points",
                self.frequency_points as f64,
                "must be at least 2",
            ));
        }
        Ok(())
    }
}

/// The study.
#[derive(Clone, Copy, Debug)]
pub struct CausalModels;

impl Study for CausalModels {
    const NAME: &'static str = "causal-models";
    const DESCRIPTION: &'static str = "noncausal RILD, Biot, Makris and CFB on an SDOF: moduli, transfer functions, loops, preceded displacement";

    type Scenario = CausalModelsConfig;
    type Outcome = SdofOutcome<CausalModelsSummary>;

    fn run(
        scenario: &CausalModelsConfig,
        ctx: &Context<'_>,
    ) -> Result<SdofOutcome<CausalModelsSummary>, StudyError> {
        super::run(scenario, ctx, CausalModelsConfig::run_into)
    }
}

/// One series per model over `x`, the noncausal ideal dashed.
fn model_series<'a>(x: &'a [f64], ys: &'a [Vec<f64>]) -> Vec<Series<'a>> {
    ys.iter()
        .enumerate()
        .map(|(i, y)| Series { label: MODEL_LABELS[i].into(), x, y, dashed: i == 0 })
        .collect()
}

fn chart<'a>(title: &str, y_label: &str, series: Vec<Series<'a>>) -> Chart<'a> {
    Chart {
        title: title.into(),
        x_label: "frequency (Hz)".into(),
        y_label: y_label.into(),
        series,
        x_range: None,
    }
}

#[cfg(test)]
mod tests {
    use super::super::{frequency_response, nrmse};
    use super::*;

    #[test]
    fn discrete_cfb_phase_is_exactly_90_degrees_at_the_tuning_frequency() {
        // Pre-warped bilinear all-pass (docs/theory.md §6): phase π/2 at ω_f whatever Δt; away from
        // it the continuous closed form π − 2 atan(ω/ω_f) holds to O((ωΔt)²).
        let k = 12_337.0;
        let (lead, amp) = {
            let (t, _, f) = cfb_sine_cycle(0.4, k, 0.25, 0.25, 0.25, 6).unwrap();
            phase_and_amplitude(&t, &f, 2.0 * PI * 0.25)
        };
        assert!((lead - PI / 2.0).abs() < 1e-6, "{lead}");
        assert!((amp / (0.4 * k * 0.25) - 1.0).abs() < 1e-4, "{amp}");
        let (t, _, f) = cfb_sine_cycle(0.4, k, 0.25, 0.25, 0.1, 6).unwrap();
        let (lead, _) = phase_and_amplitude(&t, &f, 2.0 * PI * 0.1);
        let closed = PI - 2.0 * (0.1_f64 / 0.25).atan();
        assert!((lead - closed).abs() < 1e-4, "{lead} vs {closed}");
    }

    #[test]
    fn hilbert_preceded_displacement_reproduces_the_noncausal_rild_force() {
        // Independent check of the sign and scale used against CFB: the frequency-domain
        // RILD force is ηk·x̃ with x̃ = −H{x}; the FFT Hilbert transform of the same drift must
        // give it back. The RILD response is noncausal with algebraic (Hilbert-kernel) tails
        // before the excitation, so the pulse sits 60 s into a 160 s record, which then holds
        // nearly all of both tails; 1% NRMSE bounds what is left outside.
        let sdof = Sdof::load("damping-comparison-sdof").unwrap();
        let dt = 0.01;
        let ag: Vec<f64> = (0..16_000)
            .map(|i| {
                let t = (f64::from(i) - 6000.0) * dt;
                if (0.0..10.0).contains(&t) { (0.9 * t).sin() * (-0.2 * t).exp() } else { 0.0 }
            })
            .collect();
        let eta_k = 0.6 * sdof.stiffness_n_per_m;
        let run = frequency_response(&sdof, &[ElementKind::Rild { loss_factor: 0.6 }], &ag, dt).unwrap();
        let from_force: Vec<f64> = run.forces_n[0].iter().map(|f| f / eta_k).collect();
        let exact = rild_dsp::preceded_displacement(&run.drift_m, 4 * 16_384).unwrap();
        let e = nrmse(&exact, &from_force);
        assert!(e < 1e-2, "{e}");
    }
}
