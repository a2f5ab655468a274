//! `study inerter-rild` (beyond the source; its last chapter proposes it): a passive network
//! of springs, dashpots and one inerter whose dynamic stiffness approximates ideal RILD's
//! `K_add = iηk` (constant loss, no storage change) over a stated band. The network is `N`
//! Maxwell branches (spring `k_j` in series with dashpot `c_j = k_j τ_j`) in parallel with an
//! inerter `b`: `K_add(ω) = Σ k_j iωτ_j/(1 + iωτ_j) − bω²`. Each branch's loss is a bell
//! around `1/τ_j`, so log-spaced branches give a nearly flat loss; their storage rises as
//! `Σ k_j τ_j² ω²` at low frequency, which the inerter's `−bω²` cancels. No negative stiffness
//! is needed, so every element is passive. The parameters are fitted by Nelder–Mead on their
//! logarithms (positivity for free) to the least squares of `|K_add − iηk|/ηk` over
//! log-spaced band frequencies. Compared with CFB (identical in the frequency domain to
//! Maxwell + ideal NSD, docs/theory.md §9) and, on the SDOF, under three records.

use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::Path;

use rild_dsp::Complex;
use rild_structures::ElementKind;
use serde::{Deserialize, Serialize};

use super::{Report, Sdof, SdofOutcome, frequency_response, load_record, nrmse, peak, write_figure};
use rild_study_kit::{Context, Scenario, Study};

use crate::StudyError;
use rild_study_kit::RecordChoice;
use rild_study_kit::plot::{Chart, Series};

/// The scenario of `study inerter-rild` (`fixtures/scenarios/inerter-rild.ron`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InerterConfig {
    /// SDOF structure fixture.
    pub structure: String,
    /// Loss factor `η` of the RILD target.
    pub loss_factor: f64,
    /// Band of the fit (Hz).
    pub band_hz: (f64, f64),
    /// Number of Maxwell branches.
    pub branches: usize,
    /// Log-spaced fit frequencies across the band.
    pub fit_points: usize,
    /// Nelder–Mead iterations.
    pub iterations: usize,
    /// Band of the figures (Hz).
    pub plot_band_hz: (f64, f64),
    /// Time step of the record responses (s; records resampled to it).
    pub dt_s: f64,
    /// Records of the SDOF comparison.
    pub records: Vec<RecordChoice>,
}

/// What `study inerter-rild` found: its `summary.json`, and the findings the validation
/// report reads. Fields in alphabetical order (see [`SdofOutcome`]).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct InerterSummary {
    /// Band of the fit (Hz).
    pub band_hz: (f64, f64),
    /// RMS of `|K_add − iηk|/ηk` over the fit points, passive network.
    pub fit_rms_relative_error: f64,
    /// The same with the parallel spring of free sign.
    pub fit_with_nsd_rms_relative_error: f64,
    /// Worst errors over the band, on a fine grid.
    pub in_band: InBand,
    /// Loss factor `η`.
    pub loss_factor: f64,
    /// The passive network.
    pub network: Network,
    /// The network with the parallel spring of free sign.
    pub network_with_nsd: Network,
    /// One row per record and case.
    pub runs: Vec<InerterRun>,
    /// `inerter-rild`.
    pub scenario: &'static str,
    /// Structure fixture.
    pub structure: String,
}

/// Worst phase error (°), `|K|/ηk − 1` and `|storage|/ηk` of each network over the band.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
#[allow(missing_docs, reason = "one field per network and measure, named by both")]
pub struct InBand {
    pub cfb_worst_magnitude_error: f64,
    pub cfb_worst_phase_error_deg: f64,
    pub cfb_worst_storage_over_eta_k: f64,
    pub inerter_nsd_worst_magnitude_error: f64,
    pub inerter_nsd_worst_phase_error_deg: f64,
    pub inerter_nsd_worst_storage_over_eta_k: f64,
    pub inerter_worst_magnitude_error: f64,
    pub inerter_worst_phase_error_deg: f64,
    pub inerter_worst_storage_over_eta_k: f64,
}

/// One case under one record, against the noncausal reference.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct InerterRun {
    /// Case name.
    pub case: &'static str,
    /// Absolute-acceleration NRMSE against the reference.
    pub nrmse_abs_accel: f64,
    /// Drift NRMSE against the reference.
    pub nrmse_drift: f64,
    /// Peak absolute acceleration (m/s²).
    pub peak_abs_accel_m_per_s2: f64,
    /// Peak drift (m).
    pub peak_drift_m: f64,
    /// Peak total added force (N).
    pub peak_force_n: f64,
    /// Record name.
    pub record: String,
    /// Scale of the record.
    pub scale: f64,
}

/// A fitted network: Maxwell branches `(k_j N/m, c_j N·s/m)` and the inerter `b` (kg).
/// Fields in alphabetical order: it is part of [`InerterSummary`].
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Network {
    /// `(k_j, c_j)` of each Maxwell branch.
    pub branches: Vec<(f64, f64)>,
    /// Inertance `b` (kg).
    pub inertance_kg: f64,
    /// Parallel spring `k_0` (N/m; negative for a negative-stiffness device, 0 when not allowed).
    pub spring_n_per_m: f64,
}

impl Network {
    /// The network as rild-structures elements (for the frequency-domain solver); branches the
    /// fit switched off (`k_j = 0`) are left out.
    pub fn elements(&self) -> Vec<ElementKind> {
        let mut e: Vec<ElementKind> = self
            .branches
            .iter()
            .filter(|(k, c)| *k > 0.0 && *c > 0.0)
            .map(|&(k, c)| ElementKind::Maxwell { stiffness_n_per_m: k, damping_n_s_per_m: c })
            .collect();
        e.push(ElementKind::Inerter { inertance_kg: self.inertance_kg });
        if self.spring_n_per_m != 0.0 {
            e.push(ElementKind::Spring { stiffness_n_per_m: self.spring_n_per_m });
        }
        e
    }

    /// `K_add(ω)` (N/m) for `ω ≥ 0`, through the same element formulas the solver uses.
    pub fn dynamic_stiffness(&self, omega_rad_s: f64) -> Complex<f64> {
        self.elements().iter().map(|e| e.dynamic_stiffness(omega_rad_s, 0.0)).sum()
    }
}

/// Nelder–Mead simplex minimisation of `f` from `x0` with initial steps `step` (standard
/// coefficients: reflection 1, expansion 2, contraction ½, shrink ½). Returns the best point
/// and its value after `iterations` steps.
pub fn nelder_mead(f: &dyn Fn(&[f64]) -> f64, x0: &[f64], step: f64, iterations: usize) -> (Vec<f64>, f64) {
    let n = x0.len();
    let mut simplex: Vec<(Vec<f64>, f64)> = (0..=n)
        .map(|i| {
            let mut x = x0.to_vec();
            if i > 0 {
                x[i - 1] += step;
            }
            let fx = f(&x);
            (x, fx)
        })
        .collect();
    let point = |a: &[f64], b: &[f64], t: f64| -> Vec<f64> {
        a.iter().zip(b).map(|(a, b)| a + t * (b - a)).collect()
    };
    for _ in 0..iterations {
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        let centroid: Vec<f64> =
            (0..n).map(|j| simplex[..n].iter().map(|p| p.0[j]).sum::<f64>() / n as f64).collect();
        let worst = simplex[n].clone();
        let reflected = point(&centroid, &worst.0, -1.0);
        let fr = f(&reflected);
        if fr < simplex[0].1 {
            let expanded = point(&centroid, &worst.0, -2.0);
            let fe = f(&expanded);
            simplex[n] = if fe < fr { (expanded, fe) } else { (reflected, fr) };
        } else if fr < simplex[n - 1].1 {
            simplex[n] = (reflected, fr);
        } else {
            let contracted = point(&centroid, &worst.0, 0.5);
            let fc = f(&contracted);
            if fc < worst.1 {
                simplex[n] = (contracted, fc);
            } else {
                let best = simplex[0].0.clone();
                for p in simplex.iter_mut().skip(1) {
                    p.0 = point(&best, &p.0, 0.5);
                    p.1 = f(&p.0);
                }
            }
        }
    }
    simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
    simplex.swap_remove(0)
}

/// Non-negative least squares `min ‖Ax − y‖², x ≥ 0` by cyclic coordinate descent on the
/// normal equations (each step is the exact minimiser along one coordinate, clipped at 0; the
/// objective is convex, so the sweeps converge to the solution).
fn nnls(rows: &[Vec<f64>], y: &[f64], sweeps: usize) -> Vec<f64> {
    let n = rows.first().map_or(0, Vec::len);
    let mut ata = vec![vec![0.0; n]; n];
    let mut aty = vec![0.0; n];
    for (r, &yi) in rows.iter().zip(y) {
        for i in 0..n {
            aty[i] += r[i] * yi;
            for j in 0..n {
                ata[i][j] += r[i] * r[j];
            }
        }
    }
    let mut x = vec![0.0; n];
    for _ in 0..sweeps {
        for i in 0..n {
            if ata[i][i] <= 0.0 {
                continue;
            }
            let g: f64 = (0..n).map(|j| ata[i][j] * x[j]).sum::<f64>() - aty[i];
            x[i] = (x[i] - g / ata[i][i]).max(0.0);
        }
    }
    x
}

/// For relaxation times `taus`, the non-negative branch stiffnesses and inertance that best fit
/// `iηk` at `omegas` (linear in them), and the RMS of `|K_add − iηk|/ηk`. Unknowns are scaled
/// to `ηk` (stiffnesses) and `ηk/ω²_top` (inertance) so the normal equations are well scaled.
fn fit_for_taus(eta_k: f64, taus: &[f64], omegas: &[f64], spring: bool) -> (Network, f64) {
    let w_top = omegas.iter().copied().fold(0.0_f64, f64::max);
    let b_unit = eta_k / (w_top * w_top);
    let mut rows = Vec::with_capacity(2 * omegas.len());
    let mut y = Vec::with_capacity(2 * omegas.len());
    for &w in omegas {
        let mut re: Vec<f64> = taus.iter().map(|t| (w * t).powi(2) / (1.0 + (w * t).powi(2))).collect();
        re.push(-w * w * b_unit / eta_k);
        let mut im: Vec<f64> = taus.iter().map(|t| w * t / (1.0 + (w * t).powi(2))).collect();
        im.push(0.0);
        if spring {
            // A spring of either sign as two non-negative unknowns, k₀ = ηk (s₊ − s₋).
            re.extend([1.0, -1.0]);
            im.extend([0.0, 0.0]);
        }
        rows.push(re);
        y.push(0.0);
        rows.push(im);
        y.push(1.0);
    }
    let x = nnls(&rows, &y, 400);
    let net = Network {
        branches: taus.iter().zip(&x).map(|(t, s)| (s * eta_k, s * eta_k * t)).collect(),
        inertance_kg: x[taus.len()] * b_unit,
        spring_n_per_m: if spring { (x[taus.len() + 1] - x[taus.len() + 2]) * eta_k } else { 0.0 },
    };
    let target = Complex::new(0.0, eta_k);
    let rms = (omegas.iter().map(|&w| (net.dynamic_stiffness(w) - target).norm_sqr()).sum::<f64>()
        / (omegas.len() as f64 * eta_k * eta_k))
        .sqrt();
    (net, rms)
}

/// Fits the network to `iηk` over `band_hz` (see the module docs): Nelder–Mead over the
/// logarithms of the relaxation times, each evaluation solving the linear non-negative
/// least squares for the stiffnesses and the inertance (variable projection).
///
/// # Errors
///
/// A setting out of range, named.
pub fn fit_network(
    eta_k: f64,
    band_hz: (f64, f64),
    branches: usize,
    points: usize,
    iterations: usize,
    spring: bool,
) -> Result<(Network, f64), StudyError> {
    crate::positive("band_hz.0", band_hz.0)?;
    if !(band_hz.1 > band_hz.0 && band_hz.1.is_finite()) {
        return Err(StudyError::parameter("band_hz.1", band_hz.1, "must be finite and above the lower edge"));
    }
    if branches == 0 || points < 2 {
        return Err(StudyError::parameter(
            "branches",
            branches as f64,
            "need at least one branch and two fit points",
        ));
    }
    let omegas = log_spaced(2.0 * PI * band_hz.0, 2.0 * PI * band_hz.1, points);
    let cost = |p: &[f64]| -> f64 {
        let taus: Vec<f64> = p.iter().map(|l| l.exp()).collect();
        fit_for_taus(eta_k, &taus, &omegas, spring).1
    };
    let start = log_spaced(1.0 / (2.0 * PI * band_hz.1), 1.0 / (2.0 * PI * band_hz.0), branches);
    let x0: Vec<f64> = start.iter().map(|t| t.ln()).collect();
    let (best, _) = nelder_mead(&cost, &x0, 0.3, iterations);
    let taus: Vec<f64> = best.iter().map(|l| l.exp()).collect();
    Ok(fit_for_taus(eta_k, &taus, &omegas, spring))
}

fn log_spaced(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    if n == 1 {
        return vec![(lo * hi).sqrt()];
    }
    (0..n).map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64)).collect()
}

impl InerterConfig {
    /// Runs the study (validated), writing its files under `out_dir`.
    fn run_into(&self, out_dir: &Path) -> Result<Report<InerterSummary>, StudyError> {
        let sdof = Sdof::load(&self.structure)?;
        let (k, wn) = (sdof.stiffness_n_per_m, sdof.natural_frequency_rad_s);
        let eta_k = self.loss_factor * k;
        let (net, rms) =
            fit_network(eta_k, self.band_hz, self.branches, self.fit_points, self.iterations, false)?;
        let (nsd_net, nsd_rms) =
            fit_network(eta_k, self.band_hz, self.branches, self.fit_points, self.iterations, true)?;
        let cfb = ElementKind::Cfb { loss_factor: self.loss_factor, filter_frequency_rad_s: wn };
        let band = log_spaced(2.0 * PI * self.band_hz.0, 2.0 * PI * self.band_hz.1, 2001);
        let worst = |h: &dyn Fn(f64) -> Complex<f64>| -> (f64, f64, f64) {
            band.iter().fold((0.0_f64, 0.0_f64, 0.0_f64), |acc, &w| {
                let z = h(w);
                (
                    acc.0.max((z.arg() - PI / 2.0).abs().to_degrees()),
                    acc.1.max((z.norm() / eta_k - 1.0).abs()),
                    acc.2.max((z.re / eta_k).abs()),
                )
            })
        };
        let (net_phase, net_mag, net_storage) = worst(&|w| net.dynamic_stiffness(w));
        let (nsd_phase, nsd_mag, nsd_storage) = worst(&|w| nsd_net.dynamic_stiffness(w));
        let (cfb_phase, cfb_mag, cfb_storage) = worst(&|w| cfb.dynamic_stiffness(w, k));
        let mut text = format!(
            "study inerter-rild: {} (m = {:.0} kg, k = {k:.1} N/m, f_n = {:.4} Hz), target ideal RILD iηk with η = {} (ηk = {eta_k:.1} N/m)\n\
             band {}–{} Hz, up to {} Maxwell branches + 1 inerter, relaxation times by Nelder–Mead, k_j and b by NNLS\n",
            self.structure,
            sdof.mass_kg,
            wn / (2.0 * PI),
            self.loss_factor,
            self.band_hz.0,
            self.band_hz.1,
            self.branches
        );
        for (title, n, r) in [
            ("springs, dashpots, inerter (passive)", &net, rms),
            ("the same plus a parallel spring of free sign (NSD)", &nsd_net, nsd_rms),
        ] {
            let _ = writeln!(text, "{title}: fit RMS |K_add − iηk|/ηk = {r:.4}");
            for (j, (kj, cj)) in n.branches.iter().enumerate().filter(|(_, (k, _))| *k > 0.0) {
                let _ = writeln!(
                    text,
                    "  branch {j}: k = {kj:.1} N/m, c = {cj:.1} N·s/m (relaxation {:.4} Hz)",
                    kj / cj / (2.0 * PI)
                );
            }
            let _ = writeln!(
                text,
                "  inerter b = {:.1} kg ({:.3} × the structure's mass), spring k₀ = {:.1} N/m",
                n.inertance_kg,
                n.inertance_kg / sdof.mass_kg,
                n.spring_n_per_m
            );
        }
        let _ = writeln!(
            text,
            "\n\
             over {}–{} Hz          worst phase error °   worst |K|/ηk − 1   worst |storage|/ηk\n\
             inerter network        {net_phase:>19.2} {net_mag:>18.4} {net_storage:>20.4}\n\
             inerter network + NSD  {nsd_phase:>19.2} {nsd_mag:>18.4} {nsd_storage:>20.4}\n\
             CFB = Maxwell + NSD    {cfb_phase:>19.2} {cfb_mag:>18.4} {cfb_storage:>20.4}",
            self.band_hz.0, self.band_hz.1
        );

        self.stiffness_figure(out_dir, k, &[&net, &nsd_net], cfb)?;
        let rows = self.record_runs(&sdof, cfb, [&net, &nsd_net], &mut text)?;
        let summary = InerterSummary {
            band_hz: self.band_hz,
            fit_rms_relative_error: rms,
            fit_with_nsd_rms_relative_error: nsd_rms,
            in_band: InBand {
                cfb_worst_magnitude_error: cfb_mag,
                cfb_worst_phase_error_deg: cfb_phase,
                cfb_worst_storage_over_eta_k: cfb_storage,
                inerter_nsd_worst_magnitude_error: nsd_mag,
                inerter_nsd_worst_phase_error_deg: nsd_phase,
                inerter_nsd_worst_storage_over_eta_k: nsd_storage,
                inerter_worst_magnitude_error: net_mag,
                inerter_worst_phase_error_deg: net_phase,
                inerter_worst_storage_over_eta_k: net_storage,
            },
            loss_factor: self.loss_factor,
            network: net,
            network_with_nsd: nsd_net,
            runs: rows,
            scenario: <InerterRild as Study>::NAME,
            structure: self.structure.clone(),
        };
        Ok(Report { text, summary })
    }

    /// Modulus and phase of the fitted networks, CFB and ideal RILD over the plot band.
    fn stiffness_figure(
        &self,
        out_dir: &Path,
        k: f64,
        nets: &[&Network; 2],
        cfb: ElementKind,
    ) -> Result<(), StudyError> {
        let eta_k = self.loss_factor * k;
        let (net, nsd_net) = (nets[0], nets[1]);
        let (plo, phi) = self.plot_band_hz;
        crate::positive("plot_band_hz.0", plo)?;
        let freqs: Vec<f64> = (0..600).map(|i| plo + (phi - plo) * f64::from(i) / 599.0).collect();
        let curves = |h: &dyn Fn(f64) -> Complex<f64>| -> (Vec<f64>, Vec<f64>) {
            freqs.iter().map(|f| h(2.0 * PI * f)).map(|z| (z.norm() / eta_k, z.arg().to_degrees())).unzip()
        };
        let (net_m, net_p) = curves(&|w| net.dynamic_stiffness(w));
        let (nsd_m, nsd_p) = curves(&|w| nsd_net.dynamic_stiffness(w));
        let (cfb_m, cfb_p) = curves(&|w| cfb.dynamic_stiffness(w, k));
        let ideal_m = vec![1.0; freqs.len()];
        let ideal_p = vec![90.0; freqs.len()];
        let edges_x = [self.band_hz.0, self.band_hz.0, f64::NAN, self.band_hz.1, self.band_hz.1];
        let edges_m = [0.0, 2.0, f64::NAN, 2.0, 0.0];
        let edges_p = [0.0, 180.0, f64::NAN, 180.0, 0.0];
        write_figure(
            out_dir,
            "dynamic_stiffness",
            &[
                Chart {
                    title: format!("Added dynamic stiffness, η = {}: modulus", self.loss_factor),
                    x_label: "frequency (Hz)".into(),
                    y_label: "|K_add| / ηk".into(),
                    series: four(&freqs, [&ideal_m, &net_m, &nsd_m, &cfb_m], &edges_x, &edges_m),
                    x_range: None,
                },
                Chart {
                    title: format!("Added dynamic stiffness, η = {}: phase", self.loss_factor),
                    x_label: "frequency (Hz)".into(),
                    y_label: "phase of K_add (°)".into(),
                    series: four(&freqs, [&ideal_p, &net_p, &nsd_p, &cfb_p], &edges_x, &edges_p),
                    x_range: None,
                },
            ],
        )
    }

    /// The SDOF under each record with ideal RILD (the reference), CFB and both networks.
    fn record_runs(
        &self,
        sdof: &Sdof,
        cfb: ElementKind,
        nets: [&Network; 2],
        text: &mut String,
    ) -> Result<Vec<InerterRun>, StudyError> {
        let (net, nsd_net) = (nets[0], nets[1]);
        let _ = writeln!(
            text,
            "\n{:<34} {:<10} {:>10} {:>12} {:>10} {:>10} {:>10}",
            "record", "case", "peak x m", "peak a m/s²", "peak F N", "nrmse x %", "nrmse a %"
        );
        let mut rows = Vec::new();
        for (i, choice) in self.records.iter().enumerate() {
            let record = load_record(choice, &format!("records[{i}]"), Some(self.dt_s))?;
            let ag = &record.acceleration_m_per_s2;
            let reference = frequency_response(
                sdof,
                &[ElementKind::Rild { loss_factor: self.loss_factor }],
                ag,
                self.dt_s,
            )?;
            let cfb_run = frequency_response(sdof, &[cfb], ag, self.dt_s)?;
            let net_run = frequency_response(sdof, &net.elements(), ag, self.dt_s)?;
            let nsd_run = frequency_response(sdof, &nsd_net.elements(), ag, self.dt_s)?;
            for (name, run) in [
                ("noncausal", &reference),
                ("cfb", &cfb_run),
                ("inerter", &net_run),
                ("inerter_nsd", &nsd_run),
            ] {
                let force = run.total_force_n();
                let row = InerterRun {
                    case: name,
                    nrmse_abs_accel: nrmse(&run.abs_accel_m_per_s2, &reference.abs_accel_m_per_s2),
                    nrmse_drift: nrmse(&run.drift_m, &reference.drift_m),
                    peak_abs_accel_m_per_s2: peak(&run.abs_accel_m_per_s2),
                    peak_drift_m: peak(&run.drift_m),
                    peak_force_n: peak(&force),
                    record: choice.name.clone(),
                    scale: choice.scale,
                };
                let _ = writeln!(
                    text,
                    "{:<34} {name:<10} {:>10.4} {:>12.4} {:>10.1} {:>10.2} {:>10.2}",
                    format!("{} ×{}", choice.name, choice.scale),
                    row.peak_drift_m,
                    row.peak_abs_accel_m_per_s2,
                    row.peak_force_n,
                    100.0 * row.nrmse_drift,
                    100.0 * row.nrmse_abs_accel,
                );
                rows.push(row);
            }
        }
        Ok(rows)
    }
}

impl Scenario for InerterConfig {
    fn validate(&self) -> Result<(), StudyError> {
        crate::positive("loss_factor", self.loss_factor)?;
        crate::positive("dt_s", self.dt_s)?;
        Ok(())
    }
}

/// The study.
#[derive(Clone, Copy, Debug)]
pub struct InerterRild;

impl Study for InerterRild {
    const NAME: &'static str = "inerter-rild";
    const DESCRIPTION: &'static str = "beyond the source: a fitted spring–dashpot–inerter network approximating ideal RILD, against CFB and Maxwell + NSD";

    type Scenario = InerterConfig;
    type Outcome = SdofOutcome<InerterSummary>;

    fn run(scenario: &InerterConfig, ctx: &Context<'_>) -> Result<SdofOutcome<InerterSummary>, StudyError> {
        super::run(scenario, ctx, InerterConfig::run_into)
    }
}

/// Ideal, network and CFB curves over `x`, plus the fit band's edges.
fn four<'a>(x: &'a [f64], ys: [&'a [f64]; 4], edges_x: &'a [f64], edges_y: &'a [f64]) -> Vec<Series<'a>> {
    vec![
        Series { label: "ideal RILD iηk".into(), x, y: ys[0], dashed: true },
        Series { label: "inerter network (fit)".into(), x, y: ys[1], dashed: false },
        Series { label: "inerter network + NSD (fit)".into(), x, y: ys[2], dashed: false },
        Series { label: "CFB = Maxwell + NSD".into(), x, y: ys[3], dashed: false },
        Series { label: "fit band".into(), x: edges_x, y: edges_y, dashed: true },
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nelder_mead_finds_the_rosenbrock_minimum() {
        // Rosenbrock's minimum is (1, 1) with value 0.
        let f = |x: &[f64]| (1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2);
        let (x, v) = nelder_mead(&f, &[-1.2, 1.0], 0.5, 2000);
        assert!((x[0] - 1.0).abs() < 1e-5 && (x[1] - 1.0).abs() < 1e-5 && v < 1e-10, "{x:?} {v}");
    }

    #[test]
    fn nnls_recovers_an_exact_non_negative_solution_and_clips_a_negative_one() {
        let rows = vec![vec![1.0, 0.0], vec![0.0, 2.0], vec![1.0, 1.0]];
        let x = nnls(&rows, &[3.0, 4.0, 5.0], 500);
        assert!((x[0] - 3.0).abs() < 1e-9 && (x[1] - 2.0).abs() < 1e-9, "{x:?}");
        // Unconstrained optimum x₁ = −1: the constrained one is x₁ = 0, x₀ = mean.
        let x = nnls(&[vec![1.0, 0.0], vec![0.0, 1.0]], &[2.0, -1.0], 50);
        assert_eq!(x, vec![2.0, 0.0]);
    }

    #[test]
    fn a_fitted_network_beats_cfb_over_its_band() {
        // Two branches over 0.2–1 Hz, few iterations (fast in debug): the fit's worst phase error
        // is well below CFB's over the same band (CFB: 90° − 2 atan(ω/ω_f) at the edges). Its
        // RMS error cannot be small: constant loss over a 5:1 band implies (Kramers–Kronig) a
        // storage change of about (2/π)·ln 5 ≈ ηk that springs and an inerter cannot cancel;
        // 0.27 is reached, 0.35 is the bound.
        let eta_k = 4934.8;
        let (net, rms) = fit_network(eta_k, (0.2, 1.0), 2, 40, 200, false).unwrap();
        let wf = 2.0 * PI * 0.25;
        let worst = log_spaced(2.0 * PI * 0.2, 2.0 * PI, 200)
            .iter()
            .map(|&w| (net.dynamic_stiffness(w).arg() - PI / 2.0).abs())
            .fold(0.0_f64, f64::max);
        let cfb_worst = (PI / 2.0 - 2.0 * (2.0 * PI / wf).atan()).abs();
        assert!(rms < 0.35 && worst < 0.5 * cfb_worst, "rms {rms}, worst {worst} vs {cfb_worst}");
    }

    #[test]
    fn the_summary_keeps_its_keys_in_alphabetical_order() {
        let net = Network { branches: vec![(1.0, 2.0)], ..Network::default() };
        let summary = InerterSummary {
            network: net.clone(),
            network_with_nsd: net,
            runs: vec![InerterRun::default()],
            ..InerterSummary::default()
        };
        super::super::assert_keys_sorted(&summary);
    }
}
