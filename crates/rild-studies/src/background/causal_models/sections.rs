//! The body of `study causal-models`, one function per section: each computes its numbers,
//! prints its table and writes its figures, in the order the text has them.

use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::Path;

use rild_structures::{Element, ElementKind, FrequencyDomainModel, Output, biot1_epsilon_rad_s};

use super::super::elements::{cfb, loop_energy_j};
use super::super::{
    Report, Sdof, SdofRun, frequency_response, load_record, nrmse, peak, time_response, times, write_figure,
};
use super::summary::{
    CausalModelsSummary, CfbSine, ModelAtNaturalFrequency, ModelRun, PrecededDisplacement, RecordResponses,
    TransferPeak,
};
use super::{
    CausalModels, CausalModelsConfig, MODEL_LABELS, MODELS, cfb_sine_cycle, chart, model_series,
    phase_and_amplitude,
};
use crate::StudyError;
use rild_study_kit::Study;
use rild_study_kit::outputs::write_csv;
use rild_study_kit::plot::{Chart, Series};

/// What every section needs: the SDOF, the five models and the frequency grid.
struct Setting {
    sdof: Sdof,
    kinds: [ElementKind; 5],
    /// CFB's tuning `ω_f` (rad/s).
    wf: f64,
    freqs: Vec<f64>,
    omegas: Vec<f64>,
}

impl Setting {
    fn k(&self) -> f64 {
        self.sdof.stiffness_n_per_m
    }
}

impl CausalModelsConfig {
    /// Runs the study (validated), writing its files under `out_dir`.
    pub(super) fn run_into(&self, out_dir: &Path) -> Result<Report<CausalModelsSummary>, StudyError> {
        let sdof = Sdof::load(&self.structure)?;
        let kinds = self.kinds(&sdof)?;
        let (f_lo, f_hi) = self.frequency_band_hz;
        let freqs: Vec<f64> = (0..self.frequency_points)
            .map(|i| f_lo + (f_hi - f_lo) * i as f64 / (self.frequency_points - 1) as f64)
            .collect();
        let omegas: Vec<f64> = freqs.iter().map(|f| 2.0 * PI * f).collect();
        let wn = sdof.natural_frequency_rad_s;
        let wf = match kinds[4] {
            ElementKind::Cfb { filter_frequency_rad_s, .. } => filter_frequency_rad_s,
            _ => wn,
        };
        let s = Setting { sdof, kinds, wf, freqs, omegas };
        let (k, eta) = (s.k(), self.loss_factor);
        let eps1 = biot1_epsilon_rad_s(wn);
        let biot1_check = kinds[1].dynamic_stiffness(wn, k).norm() / (eta * k);
        let mut text = format!(
            "study causal-models: {} (m = {:.0} kg, k = {k:.1} N/m, ω_n = {wn:.4} rad/s), η = {eta}\n\
             Biot 1: ε = {eps1:.5} rad/s ({:.5} Hz), |K_B(ω_n) − k|/ηk = {biot1_check:.12}; Biot 2: ε = {} rad/s; Makris ε = {:.4} rad/s; CFB ω_f = {wf:.4} rad/s\n\n",
            self.structure,
            s.sdof.mass_kg,
            eps1 / (2.0 * PI),
            self.biot2_epsilon_rad_s,
            match kinds[3] {
                ElementKind::Makris { epsilon_rad_s, .. } => epsilon_rad_s,
                _ => wn,
            },
        );
        let at_natural_frequency = self.moduli(out_dir, &s, &mut text)?;
        let sdof_transfer_peaks = sdof_transfer(out_dir, &s, &mut text)?;
        let record = self.record_responses(out_dir, &s, &mut text)?;
        let cfb_sines = self.cfb_sines(out_dir, &s, &mut text)?;
        let preceded_displacement = self.preceded_displacement(out_dir, &s, &mut text)?;
        let summary = CausalModelsSummary {
            at_natural_frequency,
            biot1_check_abs_k_minus_k_over_eta_k: biot1_check,
            biot1_epsilon_rad_s: eps1,
            biot2_epsilon_rad_s: self.biot2_epsilon_rad_s,
            cfb_frequency_rad_s: wf,
            cfb_sines,
            loss_factor: eta,
            mass_kg: s.sdof.mass_kg,
            preceded_displacement,
            record,
            scenario: <CausalModels as Study>::NAME,
            sdof_transfer_peaks,
            stiffness_n_per_m: k,
            structure: self.structure.clone(),
        };
        Ok(Report { text, summary })
    }

    /// Storage and loss moduli and the damping-force transfer functions: the values at the
    /// natural frequency, and the two figures.
    fn moduli(
        &self,
        out_dir: &Path,
        s: &Setting,
        text: &mut String,
    ) -> Result<Vec<ModelAtNaturalFrequency>, StudyError> {
        let (k, eta, wn) = (s.k(), self.loss_factor, s.sdof.natural_frequency_rad_s);
        let _ = writeln!(
            text,
            "{:<10} {:>14} {:>14} {:>14} {:>14}",
            "model", "storage/k ω_n", "loss/k ω_n", "|K_add|/ηk ω_n", "phase ω_n °"
        );
        let mut at_wn = Vec::new();
        for (name, kind) in MODELS.into_iter().zip(&s.kinds) {
            let z = kind.dynamic_stiffness(wn, k);
            let row = ModelAtNaturalFrequency {
                force_magnitude_over_eta_k: z.norm() / (eta * k),
                force_phase_deg: z.arg().to_degrees(),
                loss_over_k: z.im / k,
                model: name,
                storage_over_k: 1.0 + z.re / k,
            };
            let _ = writeln!(
                text,
                "{name:<10} {:>14.4} {:>14.4} {:>14.4} {:>14.2}",
                row.storage_over_k, row.loss_over_k, row.force_magnitude_over_eta_k, row.force_phase_deg
            );
            at_wn.push(row);
        }
        let dynamic: Vec<Vec<rild_dsp::Complex<f64>>> = s
            .kinds
            .iter()
            .map(|kind| s.omegas.iter().map(|&w| kind.dynamic_stiffness(w, k)).collect())
            .collect();
        let per_model = |f: &dyn Fn(&rild_dsp::Complex<f64>) -> f64| -> Vec<Vec<f64>> {
            dynamic.iter().map(|d| d.iter().map(f).collect()).collect()
        };
        let storage = per_model(&|z| 1.0 + z.re / k);
        let loss = per_model(&|z| z.im / k);
        let magnitude = per_model(&|z| z.norm() / (eta * k));
        let phase = per_model(&|z| z.arg().to_degrees());
        let freqs = &s.freqs;
        write_figure(
            out_dir,
            "moduli",
            &[
                chart(
                    "Storage modulus (with the structure's k)",
                    "storage modulus / k",
                    model_series(freqs, &storage),
                ),
                chart("Loss modulus", "loss modulus / k", model_series(freqs, &loss)),
            ],
        )?;
        write_figure(
            out_dir,
            "force_transfer",
            &[
                chart(
                    "Damping-force transfer function: magnitude",
                    "|K_add| / ηk",
                    model_series(freqs, &magnitude),
                ),
                chart(
                    "Damping-force transfer function: phase",
                    "phase of K_add (°)",
                    model_series(freqs, &phase),
                ),
            ],
        )?;
        Ok(at_wn)
    }

    /// Time histories and loops of the five models under the record (each exact through
    /// the frequency-domain solver), against noncausal RILD.
    fn record_responses(
        &self,
        out_dir: &Path,
        s: &Setting,
        text: &mut String,
    ) -> Result<RecordResponses, StudyError> {
        let record = load_record(&self.record, "record", Some(self.dt_s))?;
        let ag = &record.acceleration_m_per_s2;
        let runs = s
            .kinds
            .iter()
            .map(|kind| frequency_response(&s.sdof, &[*kind], ag, self.dt_s))
            .collect::<Result<Vec<_>, _>>()?;
        let _ = writeln!(
            text,
            "\n{} ×{}: {:<10} {:>10} {:>12} {:>10} {:>10} {:>10} {:>12}",
            self.record.name,
            self.record.scale,
            "model",
            "peak x m",
            "peak a m/s²",
            "peak F N",
            "nrmse x %",
            "nrmse a %",
            "energy J"
        );
        let mut rows = Vec::new();
        for (i, run) in runs.iter().enumerate() {
            let f = &run.forces_n[0];
            let row = ModelRun {
                dissipated_energy_j: loop_energy_j(&run.drift_m, f),
                model: MODELS[i],
                nrmse_abs_accel: nrmse(&run.abs_accel_m_per_s2, &runs[0].abs_accel_m_per_s2),
                nrmse_drift: nrmse(&run.drift_m, &runs[0].drift_m),
                peak_abs_accel_m_per_s2: peak(&run.abs_accel_m_per_s2),
                peak_drift_m: peak(&run.drift_m),
                peak_force_n: peak(f),
            };
            let _ = writeln!(
                text,
                "{:>w$}{:<10} {:>10.4} {:>12.4} {:>10.1} {:>10.2} {:>10.2} {:>12.1}",
                "",
                row.model,
                row.peak_drift_m,
                row.peak_abs_accel_m_per_s2,
                row.peak_force_n,
                100.0 * row.nrmse_drift,
                100.0 * row.nrmse_abs_accel,
                row.dissipated_energy_j,
                w = self.record.name.len() + 4 + self.record.scale.to_string().len(),
            );
            rows.push(row);
        }
        self.record_outputs(out_dir, &times(ag.len(), self.dt_s), &runs)?;
        Ok(RecordResponses {
            dt_s: self.dt_s,
            name: self.record.name.clone(),
            runs: rows,
            scale: self.record.scale,
        })
    }

    /// The record's figures and `timeseries.csv`.
    fn record_outputs(&self, out_dir: &Path, t: &[f64], runs: &[SdofRun]) -> Result<(), StudyError> {
        let drifts: Vec<Vec<f64>> = runs.iter().map(|r| r.drift_m.clone()).collect();
        let accels: Vec<Vec<f64>> = runs.iter().map(|r| r.abs_accel_m_per_s2.clone()).collect();
        let forces: Vec<Vec<f64>> = runs.iter().map(|r| r.forces_n[0].clone()).collect();
        let title = |what: &str| format!("{what}: {} ×{}", self.record.name, self.record.scale);
        let charts = [
            history(title("Drift"), "drift x (m)", t, &drifts, self.record.window_s),
            history(
                title("Absolute acceleration"),
                "absolute acceleration (m/s²)",
                t,
                &accels,
                self.record.window_s,
            ),
            history(title("Damping force"), "damping force (N)", t, &forces, self.record.window_s),
        ];
        write_figure(out_dir, "record_histories", &charts)?;
        let loops: Vec<Series<'_>> = runs
            .iter()
            .enumerate()
            .map(|(i, r)| Series {
                label: MODEL_LABELS[i].into(),
                x: &r.drift_m,
                y: &r.forces_n[0],
                dashed: i == 0,
            })
            .collect();
        write_figure(
            out_dir,
            "record_loops",
            &[Chart {
                title: title("Damping force–drift loops"),
                x_label: "drift x (m)".into(),
                y_label: "damping force (N)".into(),
                series: loops,
                x_range: None,
            }],
        )?;
        let mut names = vec!["time_s".to_owned()];
        let mut columns: Vec<&[f64]> = vec![t];
        for (name, run) in MODELS.iter().zip(runs) {
            names.extend([
                format!("drift_{name}_m"),
                format!("abs_accel_{name}_m_per_s2"),
                format!("force_{name}_n"),
            ]);
            columns.extend([
                run.drift_m.as_slice(),
                run.abs_accel_m_per_s2.as_slice(),
                run.forces_n[0].as_slice(),
            ]);
        }
        write_csv(&out_dir.join("timeseries.csv"), &names, &columns)
    }

    /// The discrete CFB under prescribed sines: phase lead and energy against the closed
    /// forms, and the loop figure.
    fn cfb_sines(&self, out_dir: &Path, s: &Setting, text: &mut String) -> Result<Vec<CfbSine>, StudyError> {
        let (k, eta, wf) = (s.k(), self.loss_factor, s.wf);
        crate::positive("sine_amplitude_m", self.sine_amplitude_m)?;
        let u0 = self.sine_amplitude_m;
        let _ = writeln!(
            text,
            "\nCFB under u₀ sin ωt, u₀ = {u0} m (ω_f = {:.4} Hz): phase lead of F over x; ideal 90°\n{:>8} {:>16} {:>16} {:>14} {:>16} {:>16}",
            wf / (2.0 * PI),
            "f Hz",
            "lead meas. °",
            "lead closed °",
            "error °",
            "E_cfb/E_ideal",
            "closed form"
        );
        let mut rows = Vec::new();
        let mut cycles = Vec::new();
        for (i, &fs) in self.sine_frequencies_hz.iter().enumerate() {
            crate::positive(&format!("sine_frequencies_hz[{i}]"), fs)?;
            let (ts, xs, fcfb) = cfb_sine_cycle(eta, k, wf / (2.0 * PI), u0, fs, self.sine_cycles)?;
            let w = 2.0 * PI * fs;
            let (lead, amp) = phase_and_amplitude(&ts, &fcfb, w);
            let closed = PI - 2.0 * (w / wf).atan();
            let ideal: Vec<f64> = ts.iter().map(|&t| eta * k * u0 * (w * t).cos()).collect();
            let close = |mut v: Vec<f64>| {
                v.push(v[0]);
                v
            };
            let (x_closed, f_closed, i_closed) = (close(xs), close(fcfb), close(ideal));
            let row = CfbSine {
                amplitude_over_eta_k_u0: amp / (eta * k * u0),
                closed_form_energy_ratio: 2.0 * wf * w / (w * w + wf * wf),
                closed_form_lead_deg: closed.to_degrees(),
                energy_ratio_to_ideal: loop_energy_j(&x_closed, &f_closed)
                    / loop_energy_j(&x_closed, &i_closed),
                frequency_hz: fs,
                phase_error_deg: (lead - PI / 2.0).to_degrees(),
                phase_lead_deg: lead.to_degrees(),
            };
            let _ = writeln!(
                text,
                "{fs:>8.3} {:>16.3} {:>16.3} {:>14.3} {:>16.4} {:>16.4}",
                row.phase_lead_deg,
                row.closed_form_lead_deg,
                row.phase_error_deg,
                row.energy_ratio_to_ideal,
                row.closed_form_energy_ratio,
            );
            rows.push(row);
            cycles.push((fs, x_closed, f_closed, i_closed));
        }
        let sine_charts: Vec<Chart<'_>> = cycles
            .iter()
            .map(|(fs, x, f, ideal)| Chart {
                title: format!("CFB loop under {u0} m sine at {fs} Hz (ω_f at {:.2} Hz)", wf / (2.0 * PI)),
                x_label: "displacement x (m)".into(),
                y_label: "damping force (N)".into(),
                series: vec![
                    Series { label: "ideal RILD ηk·x̃".into(), x, y: ideal, dashed: true },
                    Series { label: "CFB (discrete all-pass)".into(), x, y: f, dashed: false },
                ],
                x_range: None,
            })
            .collect();
        write_figure(out_dir, "cfb_sine_loops", &sine_charts)?;
        Ok(rows)
    }

    /// The discrete CFB in the time-stepped SDOF: its preceded displacement against the
    /// exact `−H{x}` of the same drift, and the figure.
    fn preceded_displacement(
        &self,
        out_dir: &Path,
        s: &Setting,
        text: &mut String,
    ) -> Result<PrecededDisplacement, StudyError> {
        let (k, wf) = (s.k(), s.wf);
        let pre = &self.preceded;
        crate::positive("preceded.loss_factor", pre.loss_factor)?;
        if !(pre.free_vibration_s.is_finite() && pre.free_vibration_s >= 0.0) {
            return Err(StudyError::parameter(
                "preceded.free_vibration_s",
                pre.free_vibration_s,
                "must be finite and non-negative",
            ));
        }
        let record = load_record(&pre.record, "preceded.record", Some(self.dt_s))?;
        let mut ag = record.acceleration_m_per_s2.clone();
        ag.resize(ag.len() + (pre.free_vibration_s / self.dt_s).round() as usize, 0.0);
        let run = time_response(
            &s.sdof,
            vec![cfb(pre.loss_factor, k, wf / (2.0 * PI), self.dt_s)?],
            &ag,
            self.dt_s,
        )?;
        let gain = pre.loss_factor * k;
        let cfb_preceded: Vec<f64> = run.forces_n[0].iter().map(|f| f / gain).collect();
        let padded = rild_structures::fft_friendly_length(4 * ag.len());
        let exact = rild_dsp::preceded_displacement(&run.drift_m, padded)
            .map_err(|source| StudyError::Signal { context: "Hilbert transform", source })?;
        let pre_nrmse = nrmse(&cfb_preceded, &exact);
        let delay =
            rild_dsp::cross_correlation_delay(&exact, &cfb_preceded, self.dt_s, (4.0 / self.dt_s) as usize)
                .map_err(|source| StudyError::Signal { context: "delay estimate", source })?;
        let _ = writeln!(
            text,
            "\npreceded displacement, CFB (η = {}, ω_f = {:.4} Hz) under {} ×{}: NRMSE of the all-pass x̃ against −H{{x}} = {:.2}%, \
             peaks {:.4} m vs {:.4} m, cross-correlation lag {:+.3} s (correlation {:.4})",
            pre.loss_factor,
            wf / (2.0 * PI),
            pre.record.name,
            pre.record.scale,
            100.0 * pre_nrmse,
            peak(&cfb_preceded),
            peak(&exact),
            delay.delay_s,
            delay.correlation,
        );
        let tp = times(ag.len(), self.dt_s);
        write_figure(
            out_dir,
            "preceded_displacement",
            &[Chart {
                title: format!(
                    "Preceded displacement, CFB SDOF (η = {}): {} ×{}",
                    pre.loss_factor, pre.record.name, pre.record.scale
                ),
                x_label: "time (s)".into(),
                y_label: "displacement (m)".into(),
                series: vec![
                    Series { label: "x".into(), x: &tp, y: &run.drift_m, dashed: false },
                    Series { label: "x̃ exact −H{x}".into(), x: &tp, y: &exact, dashed: true },
                    Series { label: "x̃ CFB all-pass".into(), x: &tp, y: &cfb_preceded, dashed: false },
                ],
                x_range: pre.record.window_s,
            }],
        )?;
        Ok(PrecededDisplacement {
            correlation: delay.correlation,
            lag_s: delay.delay_s,
            loss_factor: pre.loss_factor,
            nrmse: pre_nrmse,
            record: pre.record.name.clone(),
            scale: pre.record.scale,
        })
    }
}

/// The SDOF's displacement, acceleration and force transfer functions: their peaks, and
/// the figure.
fn sdof_transfer(out_dir: &Path, s: &Setting, text: &mut String) -> Result<Vec<TransferPeak>, StudyError> {
    let (mut tf_d, mut tf_a, mut tf_f) = (Vec::new(), Vec::new(), Vec::new());
    for kind in &s.kinds {
        let [d, a, f] = sdof_transfer_magnitudes(&s.sdof, *kind, &s.omegas)?;
        tf_d.push(d);
        tf_a.push(a);
        tf_f.push(f);
    }
    let _ = writeln!(
        text,
        "\n{:<10} {:>16} {:>12} {:>14} {:>14}",
        "model", "max |H_d| s²", "at f Hz", "max |H_a|", "max |H_f|/m"
    );
    let mut peaks = Vec::new();
    for i in 0..5 {
        let (j, hd) =
            tf_d[i].iter().enumerate().fold((0, 0.0), |b, (j, &v)| if v > b.1 { (j, v) } else { b });
        let row = TransferPeak {
            at_hz: s.freqs[j],
            model: MODELS[i],
            peak_abs_accel_transfer: peak(&tf_a[i]),
            peak_displacement_transfer_s2: hd,
            peak_force_transfer_over_mass: peak(&tf_f[i]),
        };
        let _ = writeln!(
            text,
            "{:<10} {hd:>16.5} {:>12.4} {:>14.4} {:>14.4}",
            row.model, row.at_hz, row.peak_abs_accel_transfer, row.peak_force_transfer_over_mass
        );
        peaks.push(row);
    }
    let freqs = &s.freqs;
    write_figure(
        out_dir,
        "sdof_transfer",
        &[
            chart("SDOF displacement transfer function", "|x / ẍ_g| (s²)", model_series(freqs, &tf_d)),
            chart(
                "SDOF absolute-acceleration transfer function",
                "|ẍ_abs / ẍ_g|",
                model_series(freqs, &tf_a),
            ),
            chart("SDOF damping-force transfer function", "|F / (m ẍ_g)|", model_series(freqs, &tf_f)),
        ],
    )?;
    Ok(peaks)
}

/// One time-history panel, a series per model.
fn history<'a>(
    title: String,
    y_label: &str,
    t: &'a [f64],
    ys: &'a [Vec<f64>],
    x_range: Option<(f64, f64)>,
) -> Chart<'a> {
    Chart { title, x_label: "time (s)".into(), y_label: y_label.into(), series: model_series(t, ys), x_range }
}

/// `|H|` of displacement, absolute acceleration and damping force over mass, per unit
/// ground acceleration, of the SDOF with one element.
fn sdof_transfer_magnitudes(
    sdof: &Sdof,
    kind: ElementKind,
    omegas: &[f64],
) -> Result<[Vec<f64>; 3], StudyError> {
    let analysis = |source| StudyError::Analysis { context: "SDOF transfer function", source };
    let element = Element::new(&sdof.structure, &sdof.structure.links()[0].label, kind).map_err(analysis)?;
    let model = FrequencyDomainModel::new_direct(&sdof.structure, &[element]).map_err(analysis)?;
    let h = |o| model.transfer(o, omegas).map_err(analysis);
    Ok([
        h(Output::Displacement(0))?.iter().map(|z| z.norm()).collect(),
        h(Output::AbsoluteAcceleration(0))?.iter().map(|z| z.norm()).collect(),
        h(Output::ElementForce(0))?.iter().map(|z| z.norm() / sdof.mass_kg).collect(),
    ])
}
