//! The eigen-study's figures: ζ of the first modes against each device's parameter (log axis),
//! the first mode's optimum marked, and the peak ζ₁ against the outrigger's height.

use rild_study_kit::plot::{Chart, Series, render, render_log_x};

use super::config::OutriggerSummary;

/// `zeta_vs_parameter.svg`: one panel per device, ζ (%) of each mode, a dashed line at the
/// first mode's optimum.
pub fn zeta_vs_parameter(s: &OutriggerSummary) -> String {
    let log = |v: &[f64]| v.iter().map(|x| x.log10()).collect::<Vec<_>>();
    let pct = |v: &[f64]| v.iter().map(|x| 100.0 * x).collect::<Vec<_>>();
    let (xc, xg) = (log(&s.viscous.c_n_s_per_m), log(&s.rild.g_n_per_m));
    let zc: Vec<Vec<f64>> = s.viscous.zeta.iter().map(|z| pct(z)).collect();
    let zg: Vec<Vec<f64>> = s.rild.zeta.iter().map(|z| pct(z)).collect();
    let (oc, og) = (s.optimum.viscous.c_n_s_per_m, s.optimum.rild.g_n_per_m);
    let (zc1, zg1) = (100.0 * s.optimum.viscous.zeta[0], 100.0 * s.optimum.rild.zeta[0]);
    let mark_c = ([oc.log10(); 2], [0.0, zc1]);
    let mark_g = ([og.log10(); 2], [0.0, zg1]);
    let charts = [
        panel(
            format!("Viscous device per arm: ζ₁ peaks at {zc1:.2} % (c = {oc:.3e} N·s/m)"),
            "viscous coefficient c per arm (N·s/m)",
            &xc,
            &zc,
            (&mark_c.0, &mark_c.1),
            format!("mode-1 optimum, c = {oc:.2e}"),
        ),
        panel(
            format!("Ideal RILD per arm: ζ₁ peaks at {zg1:.2} % (g = {og:.3e} N/m)"),
            "RILD coefficient g per arm (N/m)",
            &xg,
            &zg,
            (&mark_g.0, &mark_g.1),
            format!("mode-1 optimum, g = {og:.2e}"),
        ),
    ];
    render_log_x(&charts)
}

/// One device's panel: each mode's curve and the dashed mark of the first mode's optimum.
fn panel<'a>(
    title: String,
    x_label: &str,
    x: &'a [f64],
    z: &'a [Vec<f64>],
    mark: (&'a [f64], &'a [f64]),
    what: String,
) -> Chart<'a> {
    let mut series: Vec<Series<'a>> = z
        .iter()
        .enumerate()
        .map(|(m, zm)| Series { label: format!("mode {}", m + 1), x, y: zm, dashed: false })
        .collect();
    series.push(Series { label: what, x: mark.0, y: mark.1, dashed: true });
    Chart { title, x_label: x_label.into(), y_label: "damping ratio ζ (%)".into(), series, x_range: None }
}

/// `zeta_vs_height.svg`: the peak ζ₁ of both devices and their optimal parameters against
/// `h_o/H`.
pub fn zeta_vs_height(s: &OutriggerSummary) -> String {
    let x: Vec<f64> = s.by_height.iter().map(|r| r.height_fraction).collect();
    let zv: Vec<f64> = s.by_height.iter().map(|r| 100.0 * r.optimum.viscous.zeta[0]).collect();
    let zr: Vec<f64> = s.by_height.iter().map(|r| 100.0 * r.optimum.rild.zeta[0]).collect();
    let pv: Vec<f64> = s.by_height.iter().map(|r| r.optimum.viscous.c_n_s_per_m.log10()).collect();
    let pr: Vec<f64> = s.by_height.iter().map(|r| r.optimum.rild.g_n_per_m.log10()).collect();
    let charts = [
        Chart {
            title: "Peak first-mode damping ratio against the outrigger's height".into(),
            x_label: "outrigger height h_o / H".into(),
            y_label: "peak ζ₁ (%)".into(),
            series: vec![
                Series { label: "viscous".into(), x: &x, y: &zv, dashed: false },
                Series { label: "ideal RILD".into(), x: &x, y: &zr, dashed: true },
            ],
            x_range: None,
        },
        Chart {
            title: "The first mode's optimal parameter per arm".into(),
            x_label: "outrigger height h_o / H".into(),
            y_label: "log₁₀ of c (N·s/m) or g (N/m)".into(),
            series: vec![
                Series { label: "viscous c".into(), x: &x, y: &pv, dashed: false },
                Series { label: "ideal RILD g".into(), x: &x, y: &pr, dashed: true },
            ],
            x_range: None,
        },
    ];
    render(&charts)
}
