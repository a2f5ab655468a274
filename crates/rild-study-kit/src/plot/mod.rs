//! Publication-style SVG charts, written directly: line charts ([`render`] stacked, [`render_log_x`]
//! the same on a log horizontal axis,
//! [`render_grid`] in columns) and grouped bar charts on a log axis ([`bar_charts`], the
//! benchmark's criteria, in `bar`).
//!
//! Why not `plotters`: its text layout needs a font backend (system fonts through font-kit, or a
//! bundled TTF); an SVG `<text>` element needs neither, and the charts here are simple line
//! plots with axes, ticks, labels and a legend.

use std::fmt::Write as _;

mod bar;
mod heatmap;
mod marks;
pub use bar::{BarPanel, bar_charts};
pub use heatmap::{Heatmap, heatmap};
pub use marks::{Marks, render_grid_marked};

/// One line on a chart.
#[derive(Clone, Debug)]
pub struct Series<'a> {
    /// Legend label.
    pub label: String,
    /// Abscissae.
    pub x: &'a [f64],
    /// Ordinates (same length as `x`; extra points are ignored).
    pub y: &'a [f64],
    /// Dashed line (for references such as the noncausal ideal).
    pub dashed: bool,
}

/// A single panel: title, axis labels with units, and its series.
#[derive(Clone, Debug)]
pub struct Chart<'a> {
    /// Title above the panel.
    pub title: String,
    /// Horizontal axis label, with unit.
    pub x_label: String,
    /// Vertical axis label, with unit.
    pub y_label: String,
    /// Lines.
    pub series: Vec<Series<'a>>,
    /// Optional fixed x range.
    pub x_range: Option<(f64, f64)>,
}

const PALETTE: [&str; 8] =
    ["#000000", "#d62728", "#1f77b4", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#17becf"];
/// Width of the plotting area; the panel adds the left margin and a legend column as wide as
/// its longest label.
const PLOT_W: f64 = 492.0;
const PANEL_H: f64 = 260.0;
const MARGIN_L: f64 = 78.0;
/// Legend column: 10 px gap, 22 px line sample, 5 px gap, then the label at about 6.3 px per
/// character of 11 px Helvetica (a generous average, so labels are not cut).
const LEGEND_MIN_W: f64 = 150.0;
const LEGEND_CHAR_W: f64 = 6.3;
const MARGIN_T: f64 = 30.0;
const MARGIN_B: f64 = 46.0;
/// Most points drawn per series: longer series are reduced by keeping each bucket's min and max,
/// which preserves peaks (what a reader checks) while keeping files small.
const MAX_POINTS: usize = 4000;
/// Most points drawn per parametric curve (x not increasing), taken at a fixed stride.
const MAX_PATH_POINTS: usize = 12_000;

/// "Nice" tick positions covering `[lo, hi]` (1–2–5 steps).
pub fn ticks(lo: f64, hi: f64, target: usize) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo {
        return vec![lo];
    }
    let raw = (hi - lo) / target.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * mag).find(|s| *s >= raw).unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

pub(crate) fn format_tick(v: f64) -> String {
    if v == 0.0 {
        return "0".to_owned();
    }
    let a = v.abs();
    if (1e-3..1e5).contains(&a) {
        let s = format!("{v:.4}");
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        format!("{v:.1e}")
    }
}

/// Appends `v` with `decimals` decimals, the same text as `write!(out, "{v:.decimals$}")`, for
/// the coordinates that are the bulk of a figure's text. The standard formatter rounds `v`'s exact
/// binary value, which takes Grisu's exact mode per number; here `|v| · 10^decimals` is rounded
/// in `f64` instead. Below 1e10 that product is off by at most half an ulp (under 1e-6), so it
/// rounds to the same integer unless it lies within 1e-5 of a tie; those numbers, larger ones and
/// more than three decimals go to the standard formatter.
pub(crate) fn push_fixed(out: &mut String, v: f64, decimals: usize) {
    const SCALES: [u64; 4] = [1, 10, 100, 1000];
    let Some(&scale) = SCALES.get(decimals) else {
        let _ = write!(out, "{v:.decimals$}");
        return;
    };
    let scaled = v.abs() * scale as f64;
    // `!(scaled < 1e10)` also sends NaN and the infinities to the standard formatter.
    if !(scaled < 1e10) || (scaled - scaled.floor() - 0.5).abs() < 1e-5 {
        let _ = write!(out, "{v:.decimals$}");
        return;
    }
    let n = scaled.round() as u64;
    if v.is_sign_negative() {
        out.push('-');
    }
    push_digits(out, n / scale, 1);
    if decimals > 0 {
        out.push('.');
        push_digits(out, n % scale, decimals);
    }
}

/// Appends a polyline point `x,y`, each with one decimal.
pub(crate) fn push_point(out: &mut String, x: f64, y: f64) {
    push_fixed(out, x, 1);
    out.push(',');
    push_fixed(out, y, 1);
}

/// Appends `n` in decimal, zero-padded to `width` digits (`n` < 1e10, `width` ≤ 10).
fn push_digits(out: &mut String, mut n: u64, width: usize) {
    let mut digits = [b'0'; 10];
    let mut first = digits.len();
    while first > 0 && (n > 0 || digits.len() - first < width) {
        first -= 1;
        digits[first] = b'0' + (n % 10) as u8;
        n /= 10;
    }
    digits[first..].iter().for_each(|d| out.push(char::from(*d)));
}

/// Escapes text for an SVG `<text>` element.
pub(crate) fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// A series cut to `range` first when its abscissae increase (a zoomed time history keeps its
/// full resolution), then reduced.
fn reduce_in(s: &Series<'_>, range: Option<(f64, f64)>) -> Vec<(f64, f64)> {
    let n = s.x.len().min(s.y.len());
    let (x, y) = (&s.x[..n], &s.y[..n]);
    match range {
        Some((lo, hi)) if x.windows(2).all(|w| w[1] >= w[0]) => {
            // One point either side, so lines run to the panel's edges.
            let a = x.partition_point(|v| *v < lo).saturating_sub(1);
            let b = (x.partition_point(|v| *v <= hi) + 1).min(n);
            if a >= b { Vec::new() } else { reduce(&x[a..b], &y[a..b]) }
        }
        _ => reduce(x, y),
    }
}

fn reduce(x: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
    let n = x.len().min(y.len());
    let finite = |i: usize| x[i].is_finite() && y[i].is_finite();
    if n <= MAX_POINTS {
        return (0..n).filter(|&i| finite(i)).map(|i| (x[i], y[i])).collect();
    }
    if x.windows(2).any(|w| w[1] < w[0]) {
        // A parametric curve (a force–displacement loop): keep the path's order and take
        // every k-th point, more of them than for a history (a loop cannot keep its peaks by
        // bucketing, which would join unrelated points).
        if n <= MAX_PATH_POINTS {
            return (0..n).filter(|&i| finite(i)).map(|i| (x[i], y[i])).collect();
        }
        let stride = n.div_ceil(MAX_PATH_POINTS);
        return (0..n).step_by(stride).filter(|&i| finite(i)).map(|i| (x[i], y[i])).collect();
    }
    let bucket = n.div_ceil(MAX_POINTS / 2);
    let mut out = Vec::with_capacity(MAX_POINTS + 2);
    for start in (0..n).step_by(bucket) {
        let end = (start + bucket).min(n);
        let (mut lo, mut hi) = (None::<usize>, None::<usize>);
        for i in (start..end).filter(|&i| finite(i)) {
            if lo.is_none_or(|l| y[i] < y[l]) {
                lo = Some(i);
            }
            if hi.is_none_or(|h| y[i] > y[h]) {
                hi = Some(i);
            }
        }
        if let (Some(l), Some(h)) = (lo, hi) {
            let (a, b) = if l <= h { (l, h) } else { (h, l) };
            out.push((x[a], y[a]));
            if b != a {
                out.push((x[b], y[b]));
            }
        }
    }
    out
}

fn bounds(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    (lo <= hi).then(|| {
        if lo == hi { (lo - 1.0_f64.max(lo.abs() * 0.1), hi + 1.0_f64.max(hi.abs() * 0.1)) } else { (lo, hi) }
    })
}

fn legend_width(charts: &[Chart<'_>]) -> f64 {
    let longest = charts.iter().flat_map(|c| &c.series).map(|s| s.label.chars().count()).max().unwrap_or(0);
    (37.0 + LEGEND_CHAR_W * longest as f64 + 8.0).max(LEGEND_MIN_W)
}

/// Draws one panel with its top-left corner at (`left`, `top`); `clip_id` names its clip path
/// (unique in the document).
fn draw_panel(svg: &mut String, chart: &Chart<'_>, left: f64, top: f64, clip_id: &str, log_x: bool) {
    draw_marked_panel(svg, chart, &[], (left, top), clip_id, log_x);
}

/// [`draw_panel`] with `marks` drawn over the lines; they count in the axes' bounds.
fn draw_marked_panel(
    svg: &mut String,
    chart: &Chart<'_>,
    marks: &[Marks<'_>],
    (left, top): (f64, f64),
    clip_id: &str,
    log_x: bool,
) {
    let plot_w = PLOT_W;
    let plot_h = PANEL_H - MARGIN_T - MARGIN_B;
    let (x0, y0) = (left + MARGIN_L, top + MARGIN_T);
    let mut reduced: Vec<Vec<(f64, f64)>> =
        chart.series.iter().map(|s| reduce_in(s, chart.x_range)).collect();
    reduced.push(marks::points(marks));
    let (xlo, xhi) =
        chart.x_range.or_else(|| bounds(reduced.iter().flatten().map(|p| p.0))).unwrap_or((0.0, 1.0));
    let in_range = |p: &&(f64, f64)| p.0 >= xlo && p.0 <= xhi;
    let (ylo, yhi) = bounds(reduced.iter().flatten().filter(in_range).map(|p| p.1)).unwrap_or((-1.0, 1.0));
    reduced.pop();
    let pad = 0.05 * (yhi - ylo);
    let (ylo, yhi) = (ylo - pad, yhi + pad);
    let sx = |x: f64| x0 + (x - xlo) / (xhi - xlo) * plot_w;
    let sy = |y: f64| y0 + plot_h - (y - ylo) / (yhi - ylo) * plot_h;

    let _ = writeln!(
        svg,
        r#"<text x="{:.1}" y="{:.1}" font-size="14" font-weight="bold">{}</text>"#,
        x0,
        top + 18.0,
        escape(&chart.title)
    );
    let _ = writeln!(
        svg,
        r##"<rect x="{x0:.1}" y="{y0:.1}" width="{plot_w:.1}" height="{plot_h:.1}" fill="none" stroke="#444"/>"##
    );
    let x_ticks = if log_x { decades(xlo, xhi) } else { ticks(xlo, xhi, 8) };
    for t in x_ticks {
        let x = sx(t);
        let _ = writeln!(
            svg,
            r##"<line x1="{x:.1}" y1="{y0:.1}" x2="{x:.1}" y2="{:.1}" stroke="#ddd"/>"##,
            y0 + plot_h
        );
        let _ = writeln!(
            svg,
            r#"<text x="{x:.1}" y="{:.1}" font-size="11" text-anchor="middle">{}</text>"#,
            y0 + plot_h + 15.0,
            if log_x { power_of_ten(t) } else { format_tick(t) }
        );
    }
    for t in ticks(ylo, yhi, 5) {
        y_gridline(svg, x0, plot_w, sy(t), &format_tick(t));
    }
    let _ = writeln!(
        svg,
        r#"<text x="{:.1}" y="{:.1}" font-size="12" text-anchor="middle">{}</text>"#,
        x0 + plot_w / 2.0,
        y0 + plot_h + 34.0,
        escape(&chart.x_label)
    );
    let (lx, ly) = (left + 18.0, y0 + plot_h / 2.0);
    let _ = writeln!(
        svg,
        r#"<text x="{lx:.1}" y="{ly:.1}" font-size="12" text-anchor="middle" transform="rotate(-90 {lx:.1} {ly:.1})">{}</text>"#,
        escape(&chart.y_label)
    );
    let _ = writeln!(
        svg,
        r#"<clipPath id="{clip_id}"><rect x="{x0:.1}" y="{y0:.1}" width="{plot_w:.1}" height="{plot_h:.1}"/></clipPath>"#
    );
    for (i, (series, points)) in chart.series.iter().zip(&reduced).enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let dash = if series.dashed { r#" stroke-dasharray="6 3""# } else { "" };
        let mut path = String::with_capacity(points.len() * 16);
        for (x, y) in points {
            push_point(&mut path, sx(*x), sy(*y));
            path.push(' ');
        }
        let _ = writeln!(
            svg,
            r#"<polyline clip-path="url(#{clip_id})" fill="none" stroke="{color}" stroke-width="1.2"{dash} points="{path}"/>"#
        );
        let ly = y0 + 12.0 + 16.0 * i as f64;
        let lx = x0 + plot_w + 10.0;
        let _ = writeln!(
            svg,
            r#"<line x1="{lx:.1}" y1="{ly:.1}" x2="{:.1}" y2="{ly:.1}" stroke="{color}" stroke-width="2"{dash}/>"#,
            lx + 22.0
        );
        let _ = writeln!(
            svg,
            r#"<text x="{:.1}" y="{:.1}" font-size="11">{}</text>"#,
            lx + 27.0,
            ly + 4.0,
            escape(&series.label)
        );
    }
    let legend = (x0 + plot_w + 10.0, y0 + 12.0 + 16.0 * chart.series.len() as f64);
    marks::draw(svg, marks, (&sx, &sy), clip_id, legend);
}

/// A horizontal grid line across the plot at `y` with its label left of the axis.
fn y_gridline(svg: &mut String, x0: f64, plot_w: f64, y: f64, label: &str) {
    let _ = writeln!(
        svg,
        r##"<line x1="{x0:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#ddd"/>"##,
        x0 + plot_w
    );
    let _ = writeln!(
        svg,
        r#"<text x="{:.1}" y="{:.1}" font-size="11" text-anchor="end">{}</text>"#,
        x0 - 5.0,
        y + 4.0,
        label
    );
}

/// The `<svg>` element and a white background.
pub(crate) fn open_document(width: f64, height: f64) -> String {
    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="Helvetica, Arial, sans-serif">"#
    );
    let _ = writeln!(svg, r#"<rect width="100%" height="100%" fill="white"/>"#);
    svg
}

/// Renders panels stacked vertically into one SVG document.
///
/// ```
/// use rild_study_kit::plot::{render, Chart, Series};
/// let x = [0.0, 1.0, 2.0];
/// let y = [0.0, 1.0, 0.5];
/// let svg = render(&[Chart { title: "t".into(), x_label: "time (s)".into(), y_label: "x (m)".into(),
///     series: vec![Series { label: "a".into(), x: &x, y: &y, dashed: false }], x_range: None }]);
/// assert!(svg.starts_with("<svg") && svg.contains("polyline"));
/// ```
pub fn render(charts: &[Chart<'_>]) -> String {
    stacked(charts, false)
}

/// [`render`] with a logarithmic horizontal axis: each series' abscissae are the base-10
/// logarithms of the quantity, and the ticks are its decades, labelled `10ⁿ`.
///
/// ```
/// use rild_study_kit::plot::{render_log_x, Chart, Series};
/// let (x, y) = ([5.0, 6.5, 8.0], [0.0, 1.0, 0.0]);
/// let chart = Chart { title: "t".into(), x_label: "c (N·s/m)".into(), y_label: "ζ (%)".into(),
///     series: vec![Series { label: "a".into(), x: &x, y: &y, dashed: false }], x_range: None };
/// let svg = render_log_x(&[chart]);
/// assert!(svg.contains(">10⁵<") && svg.contains(">10⁸<") && !svg.contains(">6.5<"));
/// ```
pub fn render_log_x(charts: &[Chart<'_>]) -> String {
    stacked(charts, true)
}

/// The integers in `[lo, hi]`: the decades of a log axis.
fn decades(lo: f64, hi: f64) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite()) || hi < lo {
        return Vec::new();
    }
    ((lo.ceil() as i64)..=(hi.floor() as i64)).map(|k| k as f64).collect()
}

/// `10ⁿ` for the integer `n` nearest `t`, in superscript digits.
fn power_of_ten(t: f64) -> String {
    const SUPERSCRIPT: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let n = t.round() as i64;
    let mut label = String::from("10");
    if n < 0 {
        label.push('⁻');
    }
    for d in n.unsigned_abs().to_string().bytes() {
        label.push(SUPERSCRIPT[usize::from(d - b'0')]);
    }
    label
}

fn stacked(charts: &[Chart<'_>], log_x: bool) -> String {
    let height = PANEL_H * charts.len().max(1) as f64;
    let width = (MARGIN_L + PLOT_W + legend_width(charts)).ceil();
    let mut svg = open_document(width, height);
    for (i, chart) in charts.iter().enumerate() {
        let top = PANEL_H * i as f64;
        draw_panel(&mut svg, chart, 0.0, top, &format!("clip{top:.0}"), log_x);
    }
    svg.push_str("</svg>\n");
    svg
}

/// Renders panels in a grid of `columns` (at least one), filled row by row: for figures with
/// many panels of one kind (one row per controller), which stacked in one column would be too
/// tall to read or print.
///
/// ```
/// use rild_study_kit::plot::{render_grid, Chart, Series};
/// let (x, y) = ([0.0, 1.0], [1.0, 0.0]);
/// let chart = |t: &str| Chart { title: t.into(), x_label: "x (m)".into(), y_label: "y (m)".into(),
///     series: vec![Series { label: "a".into(), x: &x, y: &y, dashed: false }], x_range: None };
/// let svg = render_grid(&[chart("a"), chart("b"), chart("c")], 2);
/// assert_eq!(svg.matches("<polyline").count(), 3);
/// assert!(svg.contains(r#"height="520""#));
/// ```
pub fn render_grid(charts: &[Chart<'_>], columns: usize) -> String {
    let columns = columns.clamp(1, charts.len().max(1));
    let rows = charts.len().div_ceil(columns).max(1);
    let cell_w = (MARGIN_L + PLOT_W + legend_width(charts)).ceil();
    let mut svg = open_document(cell_w * columns as f64, PANEL_H * rows as f64);
    for (i, chart) in charts.iter().enumerate() {
        let (row, column) = (i / columns, i % columns);
        draw_panel(
            &mut svg,
            chart,
            cell_w * column as f64,
            PANEL_H * row as f64,
            &format!("clip-{row}-{column}"),
            false,
        );
    }
    svg.push_str("</svg>\n");
    svg
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed_decimals_are_the_text_of_the_standard_formatter() {
        let edges = [
            0.0,
            -0.0,
            0.04,
            -0.04,
            0.05,
            -0.05,
            0.15,
            0.25,
            12.25,
            -12.35,
            0.95,
            9.95,
            99.95,
            1e9 - 0.05,
            1e9 + 0.04,
            1e10,
            -1e12,
            1e-300,
            f64::MIN_POSITIVE,
            f64::MAX,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            123.449_999_999,
            123.450_000_001,
        ];
        for v in edges {
            for decimals in 0..6 {
                let mut fast = String::new();
                push_fixed(&mut fast, v, decimals);
                assert_eq!(fast, format!("{v:.decimals$}"), "{v:e} to {decimals}");
            }
        }
    }

    proptest::proptest! {
        #[test]
        fn fixed_decimals_agree_with_the_standard_formatter(
            v in proptest::num::f64::ANY,
            coordinate in -2_000.0f64..2_000.0,
            k in -100_000i64..100_000,
        ) {
            // Any bit pattern; chart coordinates; exact ties of one and two decimals; hundredths.
            for x in [v, coordinate, k as f64 / 10.0 + 0.05, k as f64 / 20.0, k as f64 / 200.0] {
                for decimals in 0..4 {
                    let mut fast = String::new();
                    push_fixed(&mut fast, x, decimals);
                    proptest::prop_assert_eq!(fast, format!("{x:.decimals$}"), "{:e} to {}", x, decimals);
                }
            }
        }
    }

    #[test]
    fn ticks_are_round_and_cover_the_range() {
        // What a reader sees: the labels, worked out by hand (step 0.2 for 5 ticks over 1).
        let labels = |t: Vec<f64>| t.into_iter().map(format_tick).collect::<Vec<_>>();
        assert_eq!(labels(ticks(0.0, 1.0, 5)), ["0", "0.2", "0.4", "0.6", "0.8", "1"]);
        assert_eq!(labels(ticks(-0.37, 0.52, 5)), ["-0.2", "0", "0.2", "0.4"]);
        assert_eq!(labels(ticks(0.0, 2.1e6, 4)), ["0", "1.0e6", "2.0e6"]);
    }

    proptest::proptest! {
        /// Any range: the ticks lie in it, none is missing at either end, and they are evenly
        /// spaced by the smallest step of the form 1, 2 or 5 × 10^k that gives at most
        /// `target` intervals over the range.
        #[test]
        fn ticks_are_the_smallest_round_step_over_any_range(
            lo in -1e6_f64..1e6,
            width_exp in -6.0_f64..6.0,
            target in 1_usize..12,
        ) {
            let hi = lo + 10f64.powf(width_exp);
            proptest::prop_assume!(hi > lo);
            let t = ticks(lo, hi, target);
            let raw = (hi - lo) / target as f64;
            let step = {
                let mag = 10f64.powf(raw.log10().floor());
                [1.0, 2.0, 5.0, 10.0].into_iter().map(|m| m * mag).find(|s| *s >= raw * (1.0 - 1e-12)).unwrap()
            };
            // `step` is round: its mantissa is 1, 2 or 5 (10 is the next decade's 1).
            let mantissa = step / 10f64.powf(step.log10().floor());
            proptest::prop_assert!([1.0, 2.0, 5.0, 10.0].iter().any(|m| (mantissa - m).abs() < 1e-9), "{step}");
            proptest::prop_assert!(!t.is_empty() || step > hi - lo, "{lo}..{hi}: no tick");
            // Rounding of `k·step` far from zero (lo up to 1e6 with steps down to 1e-7).
            let slack = 1e-9 * step + 8.0 * f64::EPSILON * lo.abs().max(hi.abs());
            for w in t.windows(2) {
                proptest::prop_assert!(((w[1] - w[0]) - step).abs() < slack, "{t:?}, step {step}");
            }
            if let (Some(first), Some(last)) = (t.first(), t.last()) {
                proptest::prop_assert!(*first >= lo - slack && *last <= hi + slack, "{t:?} in {lo}..{hi}");
                proptest::prop_assert!(first - step < lo + slack && last + step > hi - slack, "{t:?} misses one");
                // Each tick is an integer multiple of the step, so its label is round.
                let q = first / step;
                proptest::prop_assert!((q - q.round()).abs() < 64.0 * f64::EPSILON * q.abs().max(1.0), "{first}");
                proptest::prop_assert!(t.len() <= target + 1, "{} ticks for {target}", t.len());
            }
        }
    }

    #[test]
    fn a_zoomed_history_keeps_full_resolution() {
        let x: Vec<f64> = (0..100_000).map(|i| f64::from(i) * 1e-3).collect();
        let y: Vec<f64> = x.iter().map(|t| (50.0 * t).sin()).collect();
        let s = Series { label: String::new(), x: &x, y: &y, dashed: false };
        let zoomed = reduce_in(&s, Some((10.0, 11.0)));
        // 1 s of 1 kHz samples plus one either side, none dropped.
        assert_eq!(zoomed.len(), 1003);
        assert!(zoomed.first().unwrap().0 < 10.0 && zoomed.last().unwrap().0 > 11.0);
        assert!(reduce_in(&s, None).len() <= MAX_POINTS + 2);
        assert!(reduce_in(&s, Some((200.0, 300.0))).len() <= 1);
    }

    #[test]
    fn long_series_keep_their_peaks() {
        let x: Vec<f64> = (0..100_000).map(f64::from).collect();
        let mut y = vec![0.0; 100_000];
        y[54_321] = 7.0;
        y[12_345] = -3.0;
        let r = reduce(&x, &y);
        assert!(r.len() <= MAX_POINTS + 2);
        assert!(r.iter().any(|p| p.1 == 7.0) && r.iter().any(|p| p.1 == -3.0));
    }
}
