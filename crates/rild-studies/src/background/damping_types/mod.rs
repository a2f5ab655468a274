//! `study damping-types` (docs/studies.md §7; the source's chapter 4): viscous, Coulomb, MHF
//! and RILD damping side by side. The element force transfer functions (`c·iω` against
//! `iηk·sgn ω`); hysteresis loops of viscous, Coulomb and RILD under prescribed sines with the
//! equal-energy calibration, and the energy each dissipates per cycle against frequency
//! (computed from the loops, beside the closed forms of docs/theory.md §2); the docs/models.md B SDOF
//! with viscous `ζ`, MHF (gain found by bisection for RILD's peak displacement) and RILD `η`
//! under a record; RILD against viscous transfer functions and time histories under two
//! records; the pseudo-velocity response spectrum of the long-period record.

use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::Path;

use rild_devices::{CoulombConfig, DeviceInput};
use rild_dsp::Process;
use rild_structures::{Element, ElementKind, FrequencyDomainModel, Output};
use serde::{Deserialize, Serialize};
use serde_json::json;

use super::elements::loop_energy_j;
use super::{Report, Sdof, SdofOutcome, frequency_response, load_record, peak, write_figure};
use rild_study_kit::{Context, Scenario, Study};

use crate::StudyError;
use rild_study_kit::RecordChoice;
use rild_study_kit::outputs::write_csv;
use rild_study_kit::plot::{Chart, Series};

mod sdof;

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
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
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

impl DampingTypesConfig {
    /// Runs the study (validated), writing its files under `out_dir`.
    #[allow(clippy::too_many_lines, reason = "one section per figure, in the order the report prints them")]
    fn run_into(&self, out_dir: &Path) -> Result<Report, StudyError> {
        let sdof = Sdof::load(&self.structure)?;
        let (m, k, wn) = (sdof.mass_kg, sdof.stiffness_n_per_m, sdof.natural_frequency_rad_s);
        let cal = &self.elements;
        let (f_lo, f_hi) = self.frequency_band_hz;
        let freqs: Vec<f64> = (0..self.frequency_points)
            .map(|i| f_lo + (f_hi - f_lo) * i as f64 / (self.frequency_points - 1) as f64)
            .collect();
        let crossover = cal.rild_eta_k_n_per_m / (2.0 * PI * cal.viscous_n_s_per_m);
        let mut text = format!(
            "study damping-types: {} (m = {m:.0} kg, k = {k:.1} N/m, f_n = {:.4} Hz)\n\
             elements: c = {} N·s/m, ηk = {} N/m, μN = {} N (v_ε = {} m/s); |c·iω| = ηk at {crossover:.4} Hz\n\n",
            self.structure,
            wn / (2.0 * PI),
            cal.viscous_n_s_per_m,
            cal.rild_eta_k_n_per_m,
            cal.coulomb_force_n,
            cal.coulomb_regularisation_velocity_m_per_s,
        );

        // Element force transfer functions F/x.
        let signed: Vec<f64> = freqs.iter().rev().map(|f| -f).chain(freqs.iter().copied()).collect();
        let visc_mag: Vec<f64> = freqs.iter().map(|f| cal.viscous_n_s_per_m * 2.0 * PI * f).collect();
        let rild_mag = vec![cal.rild_eta_k_n_per_m; freqs.len()];
        let phase = |f: f64| {
            if f > 0.0 {
                90.0
            } else if f < 0.0 {
                -90.0
            } else {
                0.0
            }
        };
        let visc_phase: Vec<f64> = signed.iter().map(|&f| phase(f)).collect();
        let rild_phase = visc_phase.clone();
        write_figure(
            out_dir,
            "element_transfer",
            &[
                Chart {
                    title: format!(
                        "Element force per displacement: c = {} N·s/m, ηk = {} N/m",
                        cal.viscous_n_s_per_m, cal.rild_eta_k_n_per_m
                    ),
                    x_label: "frequency (Hz)".into(),
                    y_label: "|F/x| (N/m)".into(),
                    series: vec![
                        Series { label: "viscous c·ω".into(), x: &freqs, y: &visc_mag, dashed: false },
                        Series { label: "RILD ηk".into(), x: &freqs, y: &rild_mag, dashed: true },
                    ],
                    x_range: None,
                },
                Chart {
                    title: "Element force per displacement: phase (both +90° for ω > 0, −90° for ω < 0)"
                        .into(),
                    x_label: "frequency (Hz)".into(),
                    y_label: "phase of F/x (°)".into(),
                    series: vec![
                        Series {
                            label: "viscous i·c·ω".into(), x: &signed, y: &visc_phase, dashed: false
                        },
                        Series {
                            label: "RILD i·ηk·sgn ω".into(), x: &signed, y: &rild_phase, dashed: true
                        },
                    ],
                    x_range: None,
                },
            ],
        )?;

        // Hysteresis under sines.
        let _ = writeln!(
            text,
            "{:>8} {:>8} {:<9} {:>14} {:>14} {:>10}",
            "u₀ m", "f Hz", "element", "E/cycle J", "closed form J", "peak F N"
        );
        let mut sine_rows = Vec::new();
        let mut cycles = Vec::new();
        for sine in &self.sines {
            let (x, forces) = element_cycle(cal, *sine)?;
            let (u0, w) = (sine.amplitude_m, 2.0 * PI * sine.frequency_hz);
            let closed = [
                PI * cal.viscous_n_s_per_m * w * u0 * u0,
                4.0 * cal.coulomb_force_n * u0,
                PI * cal.rild_eta_k_n_per_m * u0 * u0,
            ];
            for (j, f) in forces.iter().enumerate() {
                let e = loop_energy_j(&x, f);
                let _ = writeln!(
                    text,
                    "{u0:>8.3} {:>8.3} {:<9} {e:>14.2} {:>14.2} {:>10.1}",
                    sine.frequency_hz,
                    ELEMENTS[j],
                    closed[j],
                    peak(f)
                );
                sine_rows.push(
                    json!({"amplitude_m": u0, "frequency_hz": sine.frequency_hz, "element": ELEMENTS[j],
                    "energy_per_cycle_j": e, "closed_form_j": closed[j], "peak_force_n": peak(f)}),
                );
            }
            cycles.push((*sine, x, forces));
        }
        let loop_charts: Vec<Chart<'_>> = cycles
            .iter()
            .map(|(sine, x, forces)| Chart {
                title: format!(
                    "Element loops under {} m at {} Hz (equal-energy calibration)",
                    sine.amplitude_m, sine.frequency_hz
                ),
                x_label: "displacement x (m)".into(),
                y_label: "force (N)".into(),
                series: vec![
                    Series {
                        label: format!("viscous c = {}", cal.viscous_n_s_per_m),
                        x,
                        y: &forces[0],
                        dashed: false,
                    },
                    Series {
                        label: format!("Coulomb μN = {}", cal.coulomb_force_n),
                        x,
                        y: &forces[1],
                        dashed: false,
                    },
                    Series {
                        label: format!("RILD ηk = {}", cal.rild_eta_k_n_per_m),
                        x,
                        y: &forces[2],
                        dashed: true,
                    },
                ],
                x_range: None,
            })
            .collect();
        write_figure(out_dir, "element_loops", &loop_charts)?;

        // Energy per cycle against frequency.
        let sweep = &self.energy_sweep;
        crate::positive("energy_sweep.amplitude_m", sweep.amplitude_m)?;
        crate::positive("energy_sweep.band_hz.0", sweep.band_hz.0)?;
        if !(sweep.band_hz.1 > sweep.band_hz.0) || sweep.points < 2 {
            return Err(StudyError::parameter(
                "energy_sweep.band_hz.1",
                sweep.band_hz.1,
                "need low < high and points ≥ 2",
            ));
        }
        let sweep_f: Vec<f64> = (0..sweep.points)
            .map(|i| {
                sweep.band_hz.0 + (sweep.band_hz.1 - sweep.band_hz.0) * i as f64 / (sweep.points - 1) as f64
            })
            .collect();
        let mut energy: [Vec<f64>; 3] = Default::default();
        let mut energy_closed: [Vec<f64>; 3] = Default::default();
        let u0 = sweep.amplitude_m;
        let mut worst: f64 = 0.0;
        for &f in &sweep_f {
            let (x, forces) = element_cycle(cal, SineInput { amplitude_m: u0, frequency_hz: f })?;
            let closed = [
                PI * cal.viscous_n_s_per_m * 2.0 * PI * f * u0 * u0,
                4.0 * cal.coulomb_force_n * u0,
                PI * cal.rild_eta_k_n_per_m * u0 * u0,
            ];
            for j in 0..3 {
                let e = loop_energy_j(&x, &forces[j]);
                worst = worst.max((e / closed[j] - 1.0).abs());
                energy[j].push(e);
                energy_closed[j].push(closed[j]);
            }
        }
        let _ = writeln!(
            text,
            "energy per cycle at u₀ = {u0} m over {}–{} Hz: largest relative difference of the loops from the closed forms {worst:.2e}",
            sweep.band_hz.0, sweep.band_hz.1
        );
        let labels = ["viscous", "Coulomb", "RILD"];
        let mut energy_series = Vec::new();
        for j in 0..3 {
            energy_series.push(Series {
                label: format!("{} (loops)", labels[j]),
                x: &sweep_f,
                y: &energy[j],
                dashed: false,
            });
        }
        for j in 0..3 {
            energy_series.push(Series {
                label: format!("{} closed form", labels[j]),
                x: &sweep_f,
                y: &energy_closed[j],
                dashed: true,
            });
        }
        write_figure(
            out_dir,
            "energy_per_cycle",
            &[Chart {
                title: format!("Energy dissipated per cycle at u₀ = {u0} m"),
                x_label: "frequency (Hz)".into(),
                y_label: "energy per cycle (J)".into(),
                series: energy_series,
                x_range: None,
            }],
        )?;

        // SDOF: viscous ζ, MHF, RILD η under the MHF record.
        crate::positive("viscous_damping_ratio", self.viscous_damping_ratio)?;
        crate::positive("loss_factor", self.loss_factor)?;
        let c = 2.0 * self.viscous_damping_ratio * (k * m).sqrt();
        let viscous_kind = ElementKind::Viscous { damping_n_s_per_m: c };
        let rild_kind = ElementKind::Rild { loss_factor: self.loss_factor };
        let record = load_record(&self.mhf_record, "mhf_record", Some(self.dt_s))?;
        let ag = &record.acceleration_m_per_s2;
        let visc = frequency_response(&sdof, &[viscous_kind], ag, self.dt_s)?;
        let rild = frequency_response(&sdof, &[rild_kind], ag, self.dt_s)?;
        let target = peak(&rild.drift_m);
        let (gain, mhf) = self.tune_mhf(&sdof, ag, target)?;
        let _ = writeln!(
            text,
            "\nSDOF under {} ×{}: viscous ζ = {} (c = {c:.1} N·s/m), RILD η = {}, MHF g = {gain:.1} N/m (bisection for RILD's peak drift; v_ε = {} m/s)\n\
             {:<10} {:>10} {:>12} {:>10} {:>12}",
            self.mhf_record.name,
            self.mhf_record.scale,
            self.viscous_damping_ratio,
            self.loss_factor,
            self.mhf_regularisation_velocity_m_per_s,
            "damping",
            "peak x m",
            "peak a m/s²",
            "peak F N",
            "energy J"
        );
        let mut sdof_rows = Vec::new();
        for (name, run) in [("viscous", &visc), ("mhf", &mhf), ("rild", &rild)] {
            let f = &run.forces_n[0];
            let e = loop_energy_j(&run.drift_m, f);
            let _ = writeln!(
                text,
                "{name:<10} {:>10.4} {:>12.4} {:>10.1} {e:>12.1}",
                peak(&run.drift_m),
                peak(&run.abs_accel_m_per_s2),
                peak(f)
            );
            sdof_rows.push(json!({"damping": name, "peak_drift_m": peak(&run.drift_m),
                "peak_abs_accel_m_per_s2": peak(&run.abs_accel_m_per_s2), "peak_force_n": peak(f), "dissipated_energy_j": e}));
        }
        self.sdof_figures(out_dir, &[("viscous", &visc), ("MHF", &mhf), ("RILD", &rild)])?;

        // RILD against viscous: transfer functions.
        let analysis = |source| StudyError::Analysis { context: "SDOF transfer function", source };
        let omegas: Vec<f64> = freqs.iter().map(|f| 2.0 * PI * f).collect();
        let label = sdof.structure.links()[0].label.clone();
        let mut tf: Vec<[Vec<f64>; 4]> = Vec::new();
        for kind in [viscous_kind, rild_kind] {
            let e = Element::new(&sdof.structure, &label, kind).map_err(analysis)?;
            let model = FrequencyDomainModel::new_direct(&sdof.structure, &[e]).map_err(analysis)?;
            let h = |o| -> Result<Vec<f64>, StudyError> {
                Ok(model.transfer(o, &omegas).map_err(analysis)?.iter().map(|z| z.norm()).collect())
            };
            let force: Vec<f64> = h(Output::ElementForce(0))?.iter().map(|f| f / m).collect();
            tf.push([
                h(Output::Displacement(0))?,
                h(Output::Velocity(0))?,
                h(Output::AbsoluteAcceleration(0))?,
                force,
            ]);
        }
        let tf_chart = |i: usize, title: &str, unit: &str| Chart {
            title: format!(
                "{title}: viscous ζ = {} against RILD η = {}",
                self.viscous_damping_ratio, self.loss_factor
            ),
            x_label: "frequency (Hz)".into(),
            y_label: unit.into(),
            series: vec![
                Series {
                    label: format!("viscous ζ = {}", self.viscous_damping_ratio),
                    x: &freqs,
                    y: &tf[0][i],
                    dashed: false,
                },
                Series {
                    label: format!("RILD η = {}", self.loss_factor),
                    x: &freqs,
                    y: &tf[1][i],
                    dashed: true,
                },
            ],
            x_range: None,
        };
        write_figure(
            out_dir,
            "rild_viscous_transfer",
            &[
                tf_chart(0, "Displacement", "|x / ẍ_g| (s²)"),
                tf_chart(1, "Relative velocity", "|ẋ / ẍ_g| (s)"),
                tf_chart(2, "Absolute acceleration", "|ẍ_abs / ẍ_g|"),
                tf_chart(3, "Force coefficient", "|F/W| per |ẍ_g|/g"),
            ],
        )?;
        let at = |v: &[f64], f: f64| {
            let j = freqs.iter().position(|&x| x >= f).unwrap_or(freqs.len() - 1);
            v[j]
        };
        let mut tf_rows = Vec::new();
        let _ = writeln!(
            text,
            "\ntransfer functions {:<10} {:>14} {:>14} {:>14} {:>14}",
            "", "|H_d| at f_n", "|H_a| at f_n", "|H_a| at 1 Hz", "|H_F| at 1 Hz"
        );
        for (i, name) in ["viscous", "rild"].iter().enumerate() {
            let fnat = wn / (2.0 * PI);
            let row = [at(&tf[i][0], fnat), at(&tf[i][2], fnat), at(&tf[i][2], f_hi), at(&tf[i][3], f_hi)];
            let _ = writeln!(
                text,
                "{:<29} {:>14.4} {:>14.4} {:>14.4} {:>14.4}",
                name, row[0], row[1], row[2], row[3]
            );
            tf_rows.push(json!({"damping": name, "displacement_at_fn_s2": row[0], "abs_accel_at_fn": row[1],
                "abs_accel_at_band_top": row[2], "force_coefficient_at_band_top": row[3]}));
        }

        // RILD against viscous: time histories.
        let mut record_rows = Vec::new();
        let _ = writeln!(
            text,
            "\n{:<44} {:<8} {:>10} {:>12} {:>10}",
            "record", "damping", "peak x m", "peak a m/s²", "peak F/W"
        );
        for (i, choice) in self.records.iter().enumerate() {
            let record = load_record(choice, &format!("records[{i}]"), Some(self.dt_s))?;
            let ag = &record.acceleration_m_per_s2;
            let runs = [
                frequency_response(&sdof, &[viscous_kind], ag, self.dt_s)?,
                frequency_response(&sdof, &[rild_kind], ag, self.dt_s)?,
            ];
            for (name, run) in ["viscous", "rild"].iter().zip(&runs) {
                let fw = peak(&run.forces_n[0]) / sdof.weight_n();
                let _ = writeln!(
                    text,
                    "{:<44} {name:<8} {:>10.4} {:>12.4} {fw:>10.4}",
                    format!("{} ×{}", choice.name, choice.scale),
                    peak(&run.drift_m),
                    peak(&run.abs_accel_m_per_s2)
                );
                record_rows.push(json!({"record": choice.name, "scale": choice.scale, "damping": name,
                    "peak_drift_m": peak(&run.drift_m), "peak_abs_accel_m_per_s2": peak(&run.abs_accel_m_per_s2), "peak_force_coefficient": fw}));
            }
            if let Some(note) = &choice.note {
                let _ = writeln!(text, "  note: {note}");
            }
            self.record_figures(out_dir, choice, &sdof, &runs)?;
        }

        // Pseudo-velocity spectrum of the long-period record.
        let sp = &self.spectrum;
        crate::positive("spectrum.period_band_s.0", sp.period_band_s.0)?;
        if !(sp.period_band_s.1 > sp.period_band_s.0) || sp.points < 2 {
            return Err(StudyError::parameter(
                "spectrum.period_band_s.1",
                sp.period_band_s.1,
                "need low < high and points ≥ 2",
            ));
        }
        let record = load_record(&sp.record, "spectrum.record", None)?;
        let periods: Vec<f64> = (0..sp.points)
            .map(|i| {
                sp.period_band_s.0
                    + (sp.period_band_s.1 - sp.period_band_s.0) * i as f64 / (sp.points - 1) as f64
            })
            .collect();
        let spectrum = rild_dsp::response_spectrum(
            &record.acceleration_m_per_s2,
            record.dt_s,
            &periods,
            sp.damping_ratio,
        )
        .map_err(|source| StudyError::Signal { context: "response spectrum", source })?;
        let (jp, psv) = spectrum
            .pseudo_velocity_m_per_s
            .iter()
            .enumerate()
            .fold((0, 0.0), |b, (j, &v)| if v > b.1 { (j, v) } else { b });
        let _ = writeln!(
            text,
            "\npseudo-velocity spectrum (ζ = {}) of {} ×{}: peak {:.1} cm/s at {:.2} s; the source's Sakishima record: {:.1} cm/s at {:.1} s\n  note: {}",
            sp.damping_ratio,
            sp.record.name,
            sp.record.scale,
            100.0 * psv,
            periods[jp],
            100.0 * sp.source_peak_m_per_s,
            sp.source_peak_period_s,
            sp.note
        );
        let psv_cm: Vec<f64> = spectrum.pseudo_velocity_m_per_s.iter().map(|v| 100.0 * v).collect();
        let source_y = [100.0 * sp.source_peak_m_per_s];
        let cross_x = [
            sp.source_peak_period_s - 0.15,
            sp.source_peak_period_s + 0.15,
            f64::NAN,
            sp.source_peak_period_s,
            sp.source_peak_period_s,
        ];
        let cross_y = [source_y[0], source_y[0], f64::NAN, source_y[0] - 3.0, source_y[0] + 3.0];
        write_figure(
            out_dir,
            "pseudo_velocity_spectrum",
            &[Chart {
                title: format!("Pseudo-velocity spectrum (ζ = {}), the long-period record", sp.damping_ratio),
                x_label: "period (s)".into(),
                y_label: "pseudo-velocity (cm/s)".into(),
                series: vec![
                    Series {
                        label: format!("{} ×{} (SUBSTITUTE, not Sakishima)", sp.record.name, sp.record.scale),
                        x: &periods,
                        y: &psv_cm,
                        dashed: false,
                    },
                    Series {
                        label: format!(
                            "source Sakishima peak {:.1} cm/s at {} s",
                            100.0 * sp.source_peak_m_per_s,
                            sp.source_peak_period_s
                        ),
                        x: &cross_x,
                        y: &cross_y,
                        dashed: false,
                    },
                ],
                x_range: None,
            }],
        )?;
        write_csv(
            &out_dir.join("pseudo_velocity_spectrum.csv"),
            &["period_s".into(), "pseudo_velocity_m_per_s".into()],
            &[&periods, &spectrum.pseudo_velocity_m_per_s],
        )?;

        let summary = json!({
            "scenario": <DampingTypes as Study>::NAME,
            "structure": self.structure,
            "mass_kg": m,
            "stiffness_n_per_m": k,
            "elements": cal,
            "crossover_hz": crossover,
            "sines": sine_rows,
            "energy_sweep_max_relative_difference": worst,
            "sdof": {"record": self.mhf_record.name, "scale": self.mhf_record.scale, "viscous_damping_n_s_per_m": c,
                "mhf_gain_n_per_m": gain, "runs": sdof_rows},
            "transfer": tf_rows,
            "records": record_rows,
            "pseudo_velocity": {"record": sp.record.name, "damping_ratio": sp.damping_ratio, "peak_m_per_s": psv,
                "peak_period_s": periods[jp], "source_peak_m_per_s": sp.source_peak_m_per_s,
                "source_peak_period_s": sp.source_peak_period_s, "note": sp.note},
        });
        Ok(Report { text, summary })
    }
}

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
    type Outcome = SdofOutcome;

    fn run(scenario: &DampingTypesConfig, ctx: &Context<'_>) -> Result<SdofOutcome, StudyError> {
        super::run(scenario, ctx, DampingTypesConfig::run_into)
    }
}

#[cfg(test)]
mod tests {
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
