//! The body of `study damping-types`, one function per section: each computes its numbers,
//! prints its table and writes its figures, in the order the text has them.

use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::Path;

use rild_structures::{Element, ElementKind, FrequencyDomainModel, Output};

use super::super::elements::loop_energy_j;
use super::super::{Report, Sdof, SdofRun, frequency_response, load_record, peak, write_figure};
use super::summary::{
    DampingTypesSummary, MhfComparison, PseudoVelocity, RecordRun, SdofRunRow, SineEnergy, TransferRow,
};
use super::{DampingTypes, DampingTypesConfig, ELEMENTS, ElementCalibration, SineInput, element_cycle};
use crate::StudyError;
use rild_study_kit::Study;
use rild_study_kit::outputs::write_csv;
use rild_study_kit::plot::{Chart, Series};

/// A prescribed sine, its displacement and the three element forces over one cycle.
type SineCycle = (SineInput, Vec<f64>, [Vec<f64>; 3]);

/// Viscous (`ζ`) and RILD (`η`) elements of the SDOF comparisons, and the viscous coefficient.
#[derive(Clone, Copy)]
struct SdofDampers {
    viscous_n_s_per_m: f64,
    viscous: ElementKind,
    rild: ElementKind,
}

/// Closed-form energy per cycle of viscous, Coulomb and RILD under `u₀ sin ωt`
/// (docs/theory.md §2).
fn closed_energies(cal: &ElementCalibration, u0: f64, w: f64) -> [f64; 3] {
    [
        PI * cal.viscous_n_s_per_m * w * u0 * u0,
        4.0 * cal.coulomb_force_n * u0,
        PI * cal.rild_eta_k_n_per_m * u0 * u0,
    ]
}

/// `n` points evenly spaced over `(lo, hi)`, both ends included (`n ≥ 2`).
fn even(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n).map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64).collect()
}

impl DampingTypesConfig {
    /// Runs the study (validated), writing its files under `out_dir`.
    pub(super) fn run_into(&self, out_dir: &Path) -> Result<Report<DampingTypesSummary>, StudyError> {
        let sdof = Sdof::load(&self.structure)?;
        let cal = &self.elements;
        let (f_lo, f_hi) = self.frequency_band_hz;
        let freqs = even(f_lo, f_hi, self.frequency_points);
        let crossover = cal.rild_eta_k_n_per_m / (2.0 * PI * cal.viscous_n_s_per_m);
        let mut text = format!(
            "study damping-types: {} (m = {:.0} kg, k = {:.1} N/m, f_n = {:.4} Hz)\n\
             elements: c = {} N·s/m, ηk = {} N/m, μN = {} N (v_ε = {} m/s); |c·iω| = ηk at {crossover:.4} Hz\n\n",
            self.structure,
            sdof.mass_kg,
            sdof.stiffness_n_per_m,
            sdof.natural_frequency_rad_s / (2.0 * PI),
            cal.viscous_n_s_per_m,
            cal.rild_eta_k_n_per_m,
            cal.coulomb_force_n,
            cal.coulomb_regularisation_velocity_m_per_s,
        );
        self.element_transfer_figure(out_dir, &freqs)?;
        let sines = self.sine_loops(out_dir, &mut text)?;
        let energy_sweep_max_relative_difference = self.energy_sweep(out_dir, &mut text)?;
        let dampers = self.sdof_dampers(&sdof)?;
        let mhf = self.mhf_comparison(out_dir, &sdof, dampers, &mut text)?;
        let transfer = self.transfer_functions(out_dir, &sdof, dampers, &freqs, &mut text)?;
        let records = self.record_histories(out_dir, &sdof, dampers, &mut text)?;
        let pseudo_velocity = self.pseudo_velocity(out_dir, &mut text)?;
        let summary = DampingTypesSummary {
            crossover_hz: crossover,
            elements: cal.clone(),
            energy_sweep_max_relative_difference,
            mass_kg: sdof.mass_kg,
            pseudo_velocity,
            records,
            scenario: <DampingTypes as Study>::NAME,
            sdof: mhf,
            sines,
            stiffness_n_per_m: sdof.stiffness_n_per_m,
            structure: self.structure.clone(),
            transfer,
        };
        Ok(Report { text, summary })
    }

    /// The element force transfer functions `F/x` (figure only).
    fn element_transfer_figure(&self, out_dir: &Path, freqs: &[f64]) -> Result<(), StudyError> {
        let cal = &self.elements;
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
                        Series { label: "viscous c·ω".into(), x: freqs, y: &visc_mag, dashed: false },
                        Series { label: "RILD ηk".into(), x: freqs, y: &rild_mag, dashed: true },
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
        )
    }

    /// Hysteresis loops under the prescribed sines: their energies against the closed forms,
    /// and the loop figure.
    fn sine_loops(&self, out_dir: &Path, text: &mut String) -> Result<Vec<SineEnergy>, StudyError> {
        let cal = &self.elements;
        let _ = writeln!(
            text,
            "{:>8} {:>8} {:<9} {:>14} {:>14} {:>10}",
            "u₀ m", "f Hz", "element", "E/cycle J", "closed form J", "peak F N"
        );
        let mut rows = Vec::new();
        let mut cycles = Vec::new();
        for sine in &self.sines {
            let (x, forces) = element_cycle(cal, *sine)?;
            let u0 = sine.amplitude_m;
            let closed = closed_energies(cal, u0, 2.0 * PI * sine.frequency_hz);
            for (j, f) in forces.iter().enumerate() {
                let row = SineEnergy {
                    amplitude_m: u0,
                    closed_form_j: closed[j],
                    element: ELEMENTS[j],
                    energy_per_cycle_j: loop_energy_j(&x, f),
                    frequency_hz: sine.frequency_hz,
                    peak_force_n: peak(f),
                };
                let _ = writeln!(
                    text,
                    "{u0:>8.3} {:>8.3} {:<9} {:>14.2} {:>14.2} {:>10.1}",
                    row.frequency_hz,
                    row.element,
                    row.energy_per_cycle_j,
                    row.closed_form_j,
                    row.peak_force_n
                );
                rows.push(row);
            }
            cycles.push((*sine, x, forces));
        }
        self.loop_figure(out_dir, &cycles)?;
        Ok(rows)
    }

    fn loop_figure(&self, out_dir: &Path, cycles: &[SineCycle]) -> Result<(), StudyError> {
        let cal = &self.elements;
        let labels = [
            format!("viscous c = {}", cal.viscous_n_s_per_m),
            format!("Coulomb μN = {}", cal.coulomb_force_n),
            format!("RILD ηk = {}", cal.rild_eta_k_n_per_m),
        ];
        let loop_charts: Vec<Chart<'_>> = cycles
            .iter()
            .map(|(sine, x, forces)| Chart {
                title: format!(
                    "Element loops under {} m at {} Hz (equal-energy calibration)",
                    sine.amplitude_m, sine.frequency_hz
                ),
                x_label: "displacement x (m)".into(),
                y_label: "force (N)".into(),
                series: (0..3)
                    .map(|j| Series { label: labels[j].clone(), x, y: &forces[j], dashed: j == 2 })
                    .collect(),
                x_range: None,
            })
            .collect();
        write_figure(out_dir, "element_loops", &loop_charts)
    }

    /// Energy per cycle against frequency, from the loops and closed forms: the largest
    /// relative difference between them, and the figure.
    fn energy_sweep(&self, out_dir: &Path, text: &mut String) -> Result<f64, StudyError> {
        let cal = &self.elements;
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
        let sweep_f = even(sweep.band_hz.0, sweep.band_hz.1, sweep.points);
        let mut energy: [Vec<f64>; 3] = Default::default();
        let mut energy_closed: [Vec<f64>; 3] = Default::default();
        let u0 = sweep.amplitude_m;
        let mut worst: f64 = 0.0;
        for &f in &sweep_f {
            let (x, forces) = element_cycle(cal, SineInput { amplitude_m: u0, frequency_hz: f })?;
            // Not `closed_energies`: the viscous product in this order is what the figure has shown.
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
        let loops = (0..3).map(|j| Series {
            label: format!("{} (loops)", labels[j]),
            x: &sweep_f,
            y: &energy[j],
            dashed: false,
        });
        let closed = (0..3).map(|j| Series {
            label: format!("{} closed form", labels[j]),
            x: &sweep_f,
            y: &energy_closed[j],
            dashed: true,
        });
        write_figure(
            out_dir,
            "energy_per_cycle",
            &[Chart {
                title: format!("Energy dissipated per cycle at u₀ = {u0} m"),
                x_label: "frequency (Hz)".into(),
                y_label: "energy per cycle (J)".into(),
                series: loops.chain(closed).collect(),
                x_range: None,
            }],
        )?;
        Ok(worst)
    }

    fn sdof_dampers(&self, sdof: &Sdof) -> Result<SdofDampers, StudyError> {
        crate::positive("viscous_damping_ratio", self.viscous_damping_ratio)?;
        crate::positive("loss_factor", self.loss_factor)?;
        let c = 2.0 * self.viscous_damping_ratio * (sdof.stiffness_n_per_m * sdof.mass_kg).sqrt();
        Ok(SdofDampers {
            viscous_n_s_per_m: c,
            viscous: ElementKind::Viscous { damping_n_s_per_m: c },
            rild: ElementKind::Rild { loss_factor: self.loss_factor },
        })
    }

    /// The SDOF with viscous `ζ`, MHF (gain found for RILD's peak drift) and RILD `η` under
    /// the MHF record.
    fn mhf_comparison(
        &self,
        out_dir: &Path,
        sdof: &Sdof,
        dampers: SdofDampers,
        text: &mut String,
    ) -> Result<MhfComparison, StudyError> {
        let record = load_record(&self.mhf_record, "mhf_record", Some(self.dt_s))?;
        let ag = &record.acceleration_m_per_s2;
        let visc = frequency_response(sdof, &[dampers.viscous], ag, self.dt_s)?;
        let rild = frequency_response(sdof, &[dampers.rild], ag, self.dt_s)?;
        let target = peak(&rild.drift_m);
        let (gain, mhf) = self.tune_mhf(sdof, ag, target)?;
        let _ = writeln!(
            text,
            "\nSDOF under {} ×{}: viscous ζ = {} (c = {:.1} N·s/m), RILD η = {}, MHF g = {gain:.1} N/m (bisection for RILD's peak drift; v_ε = {} m/s)\n\
             {:<10} {:>10} {:>12} {:>10} {:>12}",
            self.mhf_record.name,
            self.mhf_record.scale,
            self.viscous_damping_ratio,
            dampers.viscous_n_s_per_m,
            self.loss_factor,
            self.mhf_regularisation_velocity_m_per_s,
            "damping",
            "peak x m",
            "peak a m/s²",
            "peak F N",
            "energy J"
        );
        let mut runs = Vec::new();
        for (name, run) in [("viscous", &visc), ("mhf", &mhf), ("rild", &rild)] {
            let f = &run.forces_n[0];
            let row = SdofRunRow {
                damping: name,
                dissipated_energy_j: loop_energy_j(&run.drift_m, f),
                peak_abs_accel_m_per_s2: peak(&run.abs_accel_m_per_s2),
                peak_drift_m: peak(&run.drift_m),
                peak_force_n: peak(f),
            };
            let _ = writeln!(
                text,
                "{name:<10} {:>10.4} {:>12.4} {:>10.1} {:>12.1}",
                row.peak_drift_m, row.peak_abs_accel_m_per_s2, row.peak_force_n, row.dissipated_energy_j
            );
            runs.push(row);
        }
        self.sdof_figures(out_dir, &[("viscous", &visc), ("MHF", &mhf), ("RILD", &rild)])?;
        Ok(MhfComparison {
            mhf_gain_n_per_m: gain,
            record: self.mhf_record.name.clone(),
            runs,
            scale: self.mhf_record.scale,
            viscous_damping_n_s_per_m: dampers.viscous_n_s_per_m,
        })
    }

    /// RILD against viscous transfer functions: the figure, and their values at the natural
    /// frequency and the top of the band.
    fn transfer_functions(
        &self,
        out_dir: &Path,
        sdof: &Sdof,
        dampers: SdofDampers,
        freqs: &[f64],
        text: &mut String,
    ) -> Result<Vec<TransferRow>, StudyError> {
        let tf = [
            transfer_magnitudes(sdof, dampers.viscous, freqs)?,
            transfer_magnitudes(sdof, dampers.rild, freqs)?,
        ];
        self.transfer_figure(out_dir, freqs, &tf)?;
        let at = |v: &[f64], f: f64| {
            let j = freqs.iter().position(|&x| x >= f).unwrap_or(freqs.len() - 1);
            v[j]
        };
        let _ = writeln!(
            text,
            "\ntransfer functions {:<10} {:>14} {:>14} {:>14} {:>14}",
            "", "|H_d| at f_n", "|H_a| at f_n", "|H_a| at 1 Hz", "|H_F| at 1 Hz"
        );
        let (fnat, f_hi) = (sdof.natural_frequency_rad_s / (2.0 * PI), self.frequency_band_hz.1);
        let mut rows = Vec::new();
        for (i, name) in ["viscous", "rild"].into_iter().enumerate() {
            let row = TransferRow {
                abs_accel_at_band_top: at(&tf[i][2], f_hi),
                abs_accel_at_fn: at(&tf[i][2], fnat),
                damping: name,
                displacement_at_fn_s2: at(&tf[i][0], fnat),
                force_coefficient_at_band_top: at(&tf[i][3], f_hi),
            };
            let _ = writeln!(
                text,
                "{:<29} {:>14.4} {:>14.4} {:>14.4} {:>14.4}",
                name,
                row.displacement_at_fn_s2,
                row.abs_accel_at_fn,
                row.abs_accel_at_band_top,
                row.force_coefficient_at_band_top
            );
            rows.push(row);
        }
        Ok(rows)
    }

    fn transfer_figure(
        &self,
        out_dir: &Path,
        freqs: &[f64],
        tf: &[[Vec<f64>; 4]; 2],
    ) -> Result<(), StudyError> {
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
                    x: freqs,
                    y: &tf[0][i],
                    dashed: false,
                },
                Series {
                    label: format!("RILD η = {}", self.loss_factor),
                    x: freqs,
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
        )
    }

    /// RILD against viscous time histories under the records.
    fn record_histories(
        &self,
        out_dir: &Path,
        sdof: &Sdof,
        dampers: SdofDampers,
        text: &mut String,
    ) -> Result<Vec<RecordRun>, StudyError> {
        let mut rows = Vec::new();
        let _ = writeln!(
            text,
            "\n{:<44} {:<8} {:>10} {:>12} {:>10}",
            "record", "damping", "peak x m", "peak a m/s²", "peak F/W"
        );
        for (i, choice) in self.records.iter().enumerate() {
            let record = load_record(choice, &format!("records[{i}]"), Some(self.dt_s))?;
            let ag = &record.acceleration_m_per_s2;
            let runs: [SdofRun; 2] = [
                frequency_response(sdof, &[dampers.viscous], ag, self.dt_s)?,
                frequency_response(sdof, &[dampers.rild], ag, self.dt_s)?,
            ];
            for (name, run) in ["viscous", "rild"].into_iter().zip(&runs) {
                let row = RecordRun {
                    damping: name,
                    peak_abs_accel_m_per_s2: peak(&run.abs_accel_m_per_s2),
                    peak_drift_m: peak(&run.drift_m),
                    peak_force_coefficient: peak(&run.forces_n[0]) / sdof.weight_n(),
                    record: choice.name.clone(),
                    scale: choice.scale,
                };
                let _ = writeln!(
                    text,
                    "{:<44} {name:<8} {:>10.4} {:>12.4} {:>10.4}",
                    format!("{} ×{}", choice.name, choice.scale),
                    row.peak_drift_m,
                    row.peak_abs_accel_m_per_s2,
                    row.peak_force_coefficient
                );
                rows.push(row);
            }
            if let Some(note) = &choice.note {
                let _ = writeln!(text, "  note: {note}");
            }
            self.record_figures(out_dir, choice, sdof, &runs)?;
        }
        Ok(rows)
    }

    /// The pseudo-velocity spectrum of the long-period record: its peak beside the source's,
    /// the figure and the CSV.
    fn pseudo_velocity(&self, out_dir: &Path, text: &mut String) -> Result<PseudoVelocity, StudyError> {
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
        let periods = even(sp.period_band_s.0, sp.period_band_s.1, sp.points);
        let spectrum = rild_dsp::response_spectrum(
            &record.acceleration_m_per_s2,
            record.dt_s,
            &periods,
            sp.damping_ratio,
        )
        .map_err(|source| StudyError::Signal { context: "response spectrum", source })?;
        let psv = &spectrum.pseudo_velocity_m_per_s;
        let (jp, peak_psv) =
            psv.iter().enumerate().fold((0, 0.0), |b, (j, &v)| if v > b.1 { (j, v) } else { b });
        let _ = writeln!(
            text,
            "\npseudo-velocity spectrum (ζ = {}) of {} ×{}: peak {:.1} cm/s at {:.2} s; the source's Sakishima record: {:.1} cm/s at {:.1} s\n  note: {}",
            sp.damping_ratio,
            sp.record.name,
            sp.record.scale,
            100.0 * peak_psv,
            periods[jp],
            100.0 * sp.source_peak_m_per_s,
            sp.source_peak_period_s,
            sp.note
        );
        self.spectrum_figure(out_dir, &periods, psv)?;
        write_csv(
            &out_dir.join("pseudo_velocity_spectrum.csv"),
            &["period_s".into(), "pseudo_velocity_m_per_s".into()],
            &[&periods, psv],
        )?;
        Ok(PseudoVelocity {
            damping_ratio: sp.damping_ratio,
            note: sp.note.clone(),
            peak_m_per_s: peak_psv,
            peak_period_s: periods[jp],
            record: sp.record.name.clone(),
            source_peak_m_per_s: sp.source_peak_m_per_s,
            source_peak_period_s: sp.source_peak_period_s,
        })
    }

    fn spectrum_figure(&self, out_dir: &Path, periods: &[f64], psv: &[f64]) -> Result<(), StudyError> {
        let sp = &self.spectrum;
        let psv_cm: Vec<f64> = psv.iter().map(|v| 100.0 * v).collect();
        let source_y = 100.0 * sp.source_peak_m_per_s;
        let t = sp.source_peak_period_s;
        let cross_x = [t - 0.15, t + 0.15, f64::NAN, t, t];
        let cross_y = [source_y, source_y, f64::NAN, source_y - 3.0, source_y + 3.0];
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
                        x: periods,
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
        )
    }
}

/// `|H|` of displacement, velocity, absolute acceleration and damper force over mass, per
/// unit ground acceleration, of the SDOF with one element.
fn transfer_magnitudes(sdof: &Sdof, kind: ElementKind, freqs: &[f64]) -> Result<[Vec<f64>; 4], StudyError> {
    let analysis = |source| StudyError::Analysis { context: "SDOF transfer function", source };
    let omegas: Vec<f64> = freqs.iter().map(|f| 2.0 * PI * f).collect();
    let label = sdof.structure.links()[0].label.clone();
    let e = Element::new(&sdof.structure, &label, kind).map_err(analysis)?;
    let model = FrequencyDomainModel::new_direct(&sdof.structure, &[e]).map_err(analysis)?;
    let h = |o| -> Result<Vec<f64>, StudyError> {
        Ok(model.transfer(o, &omegas).map_err(analysis)?.iter().map(|z| z.norm()).collect())
    };
    let force: Vec<f64> = h(Output::ElementForce(0))?.iter().map(|f| f / sdof.mass_kg).collect();
    Ok([h(Output::Displacement(0))?, h(Output::Velocity(0))?, h(Output::AbsoluteAcceleration(0))?, force])
}
