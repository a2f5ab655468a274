//! The printed tables and the files the study writes.

use std::fmt::Write as _;
use std::path::Path;

use super::super::scenario::SuspensionScenario;
use super::{Peak, Report, RunSummary, inputs, label};
use crate::StudyError;
use rild_study_kit::outputs::{write_csv, write_json, write_text};

impl Report {
    /// The `--json` view: `{"transmissibility": …, "runs": […]}`.
    pub fn json_view(&self) -> serde_json::Value {
        serde_json::json!({ "transmissibility": self.transmissibility, "runs": self.runs })
    }

    /// The tables as text.
    pub fn text(&self, s: &SuspensionScenario) -> String {
        let mut t = String::new();
        let [f1, f2] = self.modal_frequencies_hz;
        let _ =
            writeln!(t, "suspension: structure {} (docs/models.md F), dt = {} s", self.structure, self.dt_s);
        let _ = writeln!(t, "modal frequencies: body bounce {f1:.3} Hz, wheel hop {f2:.3} Hz");
        let _ = writeln!(
            t,
            "controllers: ideal RILD (noncausal) and CFB (at {f1:.3} Hz) and MCFB with eta = {}; skyhook {} and groundhook {} N·s/m (clipped); hybrid {}",
            s.loss_factor,
            s.skyhook_damping_n_s_per_m,
            s.groundhook_damping_n_s_per_m,
            super::super::describe_hybrid(&s.hybrid)
        );
        let d = &s.semi_active.damper;
        let _ = writeln!(
            t,
            "semi-active (-mr): small MR damper f_MR(V) = {:?} kN (V in 0..{} V), c0 = {} N·s/m, lag {} s; desired force clipped to dissipative, voltage by the inverse of f_MR with sign check",
            d.force_coefficients_kn, d.max_voltage_v, d.viscous_damping_n_s_per_m, d.lag_time_constant_s
        );
        let _ = writeln!(
            t,
            "inputs: white road displacement {}-{} Hz, {} s, RMS {} m, seed {}; ISO 8608 road G_d(n0) = {:.0}e-6 m^3, {} m, seed {}, at {:?} km/h",
            s.white_noise.band_low_hz,
            s.white_noise.band_high_hz,
            s.white_noise.duration_s,
            s.white_noise.rms_m,
            s.white_noise.seed,
            s.road.roughness.displacement_psd_at_n0_m3() * 1e6,
            s.road.length_m,
            s.road.seed,
            s.speeds_kmh
        );
        self.gains_text(&mut t);
        let _ = writeln!(
            t,
            "\ntransmissibility peaks (value @ Hz) within an octave of f1 (low) and f2 (high); * = maximum on the band edge (no resonance there):"
        );
        let _ = writeln!(
            t,
            "  {:<21} {:<6} {:>17} {:>17} {:>17} {:>17} {:>19} {:>19}",
            "controller",
            "method",
            "|z_s/z_r| low",
            "|z_s/z_r| high",
            "|z_u/z_r| low",
            "|z_u/z_r| high",
            "|A_s/z_r| 1/s^2",
            "|A_u/z_r| 1/s^2"
        );
        let p = |x: &Peak| {
            format!("{:.3} @ {:.2}{}", x.value, x.frequency_hz, if x.at_band_edge { "*" } else { "" })
        };
        let pa = |x: &[Peak; 2]| {
            let m = if x[0].value >= x[1].value { x[0] } else { x[1] };
            format!("{:.1} @ {:.2}{}", m.value, m.frequency_hz, if m.at_band_edge { "*" } else { "" })
        };
        let _ = writeln!(
            t,
            "  exact: the linear laws on a log grid of {} points per decade; h1: Welch H1 from the white-noise run, {} samples per segment (resolution {:.4} Hz), Hann, 50 % overlap; skyhook, groundhook and hybrid are clipped (not linear): H1 only, their unclipped forms are the -active rows",
            super::super::frequency::EXACT_POINTS_PER_DECADE,
            s.transmissibility.segment_samples,
            self.h1_resolution_hz
        );
        for pk in &self.transmissibility_peaks {
            let _ = writeln!(
                t,
                "  {:<21} {:<6} {:>17} {:>17} {:>17} {:>17} {:>19} {:>19}",
                pk.controller,
                pk.method,
                p(&pk.z_s[0]),
                p(&pk.z_s[1]),
                p(&pk.z_u[0]),
                p(&pk.z_u[1]),
                pa(&pk.a_s),
                pa(&pk.a_u)
            );
        }
        self.h1_bias_text(&mut t);
        for (input, speed) in inputs(&self.runs) {
            let _ = writeln!(
                t,
                "\n{}:",
                if input == "white-noise" {
                    "white noise".to_owned()
                } else {
                    format!("road at {}", label(&input, speed))
                }
            );
            table(&mut t, self.runs.iter().filter(|r| r.input == input && r.speed_kmh == speed));
        }
        self.robustness_and_kalman_text(s, &mut t);
        self.adaptive_and_findings_text(s, &mut t);
        t
    }

    /// The robustness table and the Kalman comparison.
    fn robustness_and_kalman_text(&self, s: &SuspensionScenario, t: &mut String) {
        let _ = writeln!(
            t,
            "\nrobustness at {} km/h (m_s scaled, designs fixed at nominal):",
            s.robustness.speed_kmh
        );
        let _ = writeln!(
            t,
            "  {:<11} {:>7} {:>11} {:>11} {:>11} {:>11}",
            "controller", "m_s x", "rms x (mm)", "Wk A_s", "rms A_s", "tire ratio"
        );
        for r in &self.robustness {
            let _ = writeln!(
                t,
                "  {:<11} {:>7.2} {:>11.3} {:>11.4} {:>11.4} {:>11.4}",
                r.controller,
                r.sprung_mass_factor,
                1e3 * r.rms.suspension_deflection_m,
                r.iso2631_weighted_rms_m_per_s2,
                r.rms.a_s_m_per_s2,
                r.dynamic_tire_load_ratio_rms
            );
        }
        let _ = writeln!(
            t,
            "\nMCFB on Kalman estimates (accelerometer noise {} m/s^2 RMS, seed {}) vs true states:",
            s.kalman.accelerometer.noise_rms, s.kalman.accelerometer.seed
        );
        let _ = writeln!(
            t,
            "  {:>6} {:>10} {:>19} {:>19} {:>19} {:>19} {:>10}",
            "km/h",
            "q m^2/s",
            "Wk A_s true/kalman",
            "rms x mm true/kalm",
            "tire true/kalman",
            "F NRMSE ideal t/k",
            "F vs true"
        );
        for k in &self.kalman {
            let _ = writeln!(
                t,
                "  {:>6} {:>10.3e} {:>9.4}/{:<9.4} {:>9.3}/{:<9.3} {:>9.4}/{:<9.4} {:>9.3}/{:<9.3} {:>10.3}",
                k.speed_kmh,
                k.road_velocity_density_m2_per_s,
                k.true_states.iso2631_weighted_rms_m_per_s2,
                k.kalman.iso2631_weighted_rms_m_per_s2,
                1e3 * k.true_states.rms.suspension_deflection_m,
                1e3 * k.kalman.rms.suspension_deflection_m,
                k.true_states.dynamic_tire_load_ratio_rms,
                k.kalman.dynamic_tire_load_ratio_rms,
                k.true_states.nrmse_force_vs_ideal,
                k.kalman.nrmse_force_vs_ideal,
                k.nrmse_force_vs_true_states
            );
        }
    }

    /// The stop-and-go drive and the findings.
    fn adaptive_and_findings_text(&self, s: &SuspensionScenario, t: &mut String) {
        let a = &self.adaptive;
        let _ = writeln!(
            t,
            "\nstop-and-go drive: {} cycles 0-{} km/h, classes {:?}, {:.0} m in {:.0} s; adaptive estimator {:?} at {} Hz over {} s, band {:?} Hz",
            s.adaptive.cycles,
            s.adaptive.top_speed_kmh,
            s.adaptive.classes,
            a.distance_m,
            a.duration_s,
            s.adaptive.estimator,
            s.adaptive.sampling_rate_hz,
            s.adaptive.sampling_range_s,
            s.adaptive.band_hz
        );
        table(t, a.runs.iter());
        for (name, e) in &a.mean_estimates_hz {
            let _ = writeln!(
                t,
                "  mean estimate while moving, {name}: {:.3} Hz{}",
                e[0],
                if e[1].is_finite() { format!(", {:.3} Hz", e[1]) } else { String::new() }
            );
        }
        let _ = writeln!(t, "\nfindings:");
        for f in &self.findings {
            let _ = writeln!(
                t,
                "  [{}] {}\n      {}",
                if f.holds { "holds" } else { "does not hold" },
                f.statement,
                f.evidence
            );
        }
    }

    /// Writes summary.json, the CSV files, scenario.ron and the figures into `dir`.
    pub fn write(&self, s: &SuspensionScenario, dir: &Path) -> Result<Vec<std::path::PathBuf>, StudyError> {
        let mut written = Vec::new();
        let mut file = |name: &str| {
            let p = dir.join(name);
            written.push(p.clone());
            p
        };
        write_json(&file("summary.json"), self)?;
        write_text(&file("scenario.ron"), &rild_study_kit::scenario_to_ron(s)?)?;
        for (csv, exact, grid) in [
            ("transmissibility.csv", false, &self.frequency_hz),
            ("transmissibility-exact.csv", true, &self.exact_frequency_hz),
        ] {
            let mut names = vec!["frequency_hz".to_owned()];
            let mut columns: Vec<&[f64]> = vec![grid];
            for (name, _, t) in self.curves.iter().filter(|c| c.1 == exact) {
                let suffix = if exact { "exact" } else { "h1" };
                for (q, v) in
                    [("z_s", &t.z_s), ("z_u", &t.z_u), ("a_s_per_s2", &t.a_s), ("a_u_per_s2", &t.a_u)]
                {
                    names.push(format!("{name}.{suffix}.{q}"));
                    columns.push(v);
                }
            }
            write_csv(&file(csv), &names, &columns)?;
        }
        let (names, columns): (Vec<String>, Vec<&[f64]>) =
            self.timeseries.iter().map(|(n, c)| (n.clone(), c.as_slice())).unzip();
        write_csv(&file("timeseries.csv"), &names, &columns)?;
        let (names, columns): (Vec<String>, Vec<&[f64]>) =
            self.figures.drive.iter().map(|(n, c)| (n.clone(), c.as_slice())).unzip();
        write_csv(&file("stop-and-go.csv"), &names, &columns)?;
        for (name, svg) in super::super::figures::all(self, s) {
            write_text(&file(&name), &svg)?;
        }
        Ok(written)
    }
}

impl Report {
    fn gains_text(&self, t: &mut String) {
        let g = &self.gains;
        let _ = writeln!(
            t,
            "\ngains by the source's criterion (§8.4.1: equal maximum displacement to MCFB), read as the peak of the displacement transmissibility; the target is MCFB's exact peak, the clipped laws' metric their H1 peak:"
        );
        let _ = writeln!(
            t,
            "  skyhook    {:>8.1} N·s/m (source {}): H1 peak |z_s/z_r| {:.4} vs MCFB exact {:.4}; active (unclipped, exact) {:.1} N·s/m",
            g.skyhook_n_s_per_m,
            g.source_skyhook_n_s_per_m,
            g.skyhook_peak_z_s,
            g.mcfb_peak_z_s,
            g.skyhook_active_n_s_per_m
        );
        let _ = writeln!(
            t,
            "  groundhook {:>8.1} N·s/m (source {}): H1 peak |z_u/z_r| {:.4} vs MCFB exact {:.4}; active (unclipped, exact) {:.1} N·s/m",
            g.groundhook_n_s_per_m,
            g.source_groundhook_n_s_per_m,
            g.groundhook_peak_z_u,
            g.mcfb_peak_z_u,
            g.groundhook_active_n_s_per_m
        );
        let _ = writeln!(
            t,
            "  the metric against the gain (peak |z_s/z_r| for skyhook, |z_u/z_r| for groundhook; the former metric, the peak of one white-noise history, for comparison):"
        );
        for x in &g.sensitivity {
            let _ = writeln!(
                t,
                "    {:<10} {:>4} x source = {:>7.1} N·s/m: clipped H1 {:.4}, active exact {:.4}, history peak {:.3} mm",
                x.law,
                x.factor,
                x.damping_n_s_per_m,
                x.peak_transmissibility_h1,
                x.peak_transmissibility_active,
                1e3 * x.peak_history_m
            );
        }
    }

    /// H1 against exact at the peaks of the laws that have both: the estimate's bias at this
    /// resolution (for CFB and MCFB it also holds the discrete filter at the loop rate against
    /// the continuous design, and the one-step force lag).
    fn h1_bias_text(&self, t: &mut String) {
        let _ = writeln!(
            t,
            "  H1 / exact - 1 at the peaks (f1, f2; edge: the octave's maximum is on its edge, no resonance), the estimate's bias at this resolution:"
        );
        for h1 in self.transmissibility_peaks.iter().filter(|p| p.method == "h1") {
            let Some(ex) = self
                .transmissibility_peaks
                .iter()
                .find(|p| p.method == "exact" && p.controller == h1.controller)
            else {
                continue;
            };
            // A maximum on the octave's edge is no resonance: nothing to resolve there.
            let one = |a: &Peak, b: &Peak| {
                if b.at_band_edge {
                    "edge".to_owned()
                } else {
                    format!("{:+.2} %", 100.0 * (a.value / b.value - 1.0))
                }
            };
            let d = |a: &[Peak; 2], b: &[Peak; 2]| format!("{} / {}", one(&a[0], &b[0]), one(&a[1], &b[1]));
            let _ = writeln!(
                t,
                "    {:<12} z_s {}   z_u {}   A_s {}   A_u {}",
                h1.controller,
                d(&h1.z_s, &ex.z_s),
                d(&h1.z_u, &ex.z_u),
                d(&h1.a_s, &ex.a_s),
                d(&h1.a_u, &ex.a_u)
            );
        }
    }
}

pub(super) fn table<'a>(t: &mut String, rows: impl Iterator<Item = &'a RunSummary>) {
    let _ = writeln!(
        t,
        "  {:<21} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>7} {:>7}",
        "controller",
        "pk x mm",
        "rms x",
        "pk z_u",
        "rms z_u",
        "pk A_s",
        "rms A_s",
        "pk A_u",
        "rms A_u",
        "Wk A_s",
        "tire",
        "F nrmse",
        "corrFx"
    );
    for r in rows {
        let _ = writeln!(
            t,
            "  {:<21} {:>8.3} {:>8.3} {:>8.3} {:>8.3} {:>8.3} {:>8.3} {:>8.2} {:>8.2} {:>8.4} {:>8.4} {:>7.3} {:>7.3}",
            r.controller,
            1e3 * r.peak.suspension_deflection_m,
            1e3 * r.rms.suspension_deflection_m,
            1e3 * r.peak.z_u_m,
            1e3 * r.rms.z_u_m,
            r.peak.a_s_m_per_s2,
            r.rms.a_s_m_per_s2,
            r.peak.a_u_m_per_s2,
            r.rms.a_u_m_per_s2,
            r.iso2631_weighted_rms_m_per_s2,
            r.dynamic_tire_load_ratio_rms,
            r.nrmse_force_vs_ideal,
            r.force_deflection_correlation
        );
    }
}
