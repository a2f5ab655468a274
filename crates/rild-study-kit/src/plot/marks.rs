//! Point markers over a panel's lines (data points without a line: measured or empirical values
//! beside a fitted curve).

use std::fmt::Write as _;

use super::{
    Chart, MARGIN_L, PALETTE, PANEL_H, PLOT_W, draw_marked_panel, escape, legend_width, open_document,
};

/// Points drawn as circles, one legend entry (none when `label` is empty).
#[derive(Clone, Debug)]
pub struct Marks<'a> {
    /// Legend label.
    pub label: String,
    /// Abscissae.
    pub x: &'a [f64],
    /// Ordinates (same length as `x`; extra points are ignored).
    pub y: &'a [f64],
    /// Colour: the palette index of the panel's series they belong to (a fit and its data share it).
    pub color: usize,
    /// Open circles (e.g. censored values) instead of filled ones.
    pub hollow: bool,
}

/// [`super::render_grid`] with markers: `marks[i]` are drawn over panel `i` (missing: none).
///
/// ```
/// use rild_study_kit::plot::{render_grid_marked, Chart, Marks, Series};
/// let (x, y) = ([0.0, 1.0], [0.0, 1.0]);
/// let chart = Chart { title: "t".into(), x_label: "x (m)".into(), y_label: "y (m)".into(),
///     series: vec![Series { label: "fit".into(), x: &x, y: &y, dashed: false }], x_range: None };
/// let (mx, my) = ([0.5, 2.0], [0.4, 0.9]);
/// let marks = vec![vec![Marks { label: "data".into(), x: &mx, y: &my, color: 0, hollow: false }]];
/// let svg = render_grid_marked(&[chart], &marks, 1);
/// assert_eq!(svg.matches("<circle").count(), 3); // two points and the legend's sample
/// ```
pub fn render_grid_marked(charts: &[Chart<'_>], marks: &[Vec<Marks<'_>>], columns: usize) -> String {
    let columns = columns.clamp(1, charts.len().max(1));
    let rows = charts.len().div_ceil(columns).max(1);
    let longest_mark = marks.iter().flatten().map(|m| m.label.chars().count()).max().unwrap_or(0);
    let legend = legend_width(charts).max(37.0 + super::LEGEND_CHAR_W * longest_mark as f64 + 8.0);
    let cell_w = (MARGIN_L + PLOT_W + legend).ceil();
    let mut svg = open_document(cell_w * columns as f64, PANEL_H * rows as f64);
    for (i, chart) in charts.iter().enumerate() {
        let (row, column) = (i / columns, i % columns);
        let own = marks.get(i).map_or(&[][..], Vec::as_slice);
        draw_marked_panel(
            &mut svg,
            chart,
            own,
            (cell_w * column as f64, PANEL_H * row as f64),
            &format!("clip-{row}-{column}"),
            false,
        );
    }
    svg.push_str("</svg>\n");
    svg
}

/// Every finite point of `marks`, for the axes' bounds.
pub(super) fn points(marks: &[Marks<'_>]) -> Vec<(f64, f64)> {
    marks
        .iter()
        .flat_map(|m| m.x.iter().zip(m.y).map(|(x, y)| (*x, *y)))
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .collect()
}

/// Draws `marks` through the panel's scales, clipped to it, their legend entries from `legend`
/// (the position below the lines' entries) down.
pub(super) fn draw(
    svg: &mut String,
    marks: &[Marks<'_>],
    (sx, sy): (&dyn Fn(f64) -> f64, &dyn Fn(f64) -> f64),
    clip_id: &str,
    (lx, mut ly): (f64, f64),
) {
    let circle = |svg: &mut String, x: f64, y: f64, m: &Marks<'_>, clip: bool| {
        let color = PALETTE[m.color % PALETTE.len()];
        let fill = if m.hollow { "white" } else { color };
        let clip = if clip { format!(r#" clip-path="url(#{clip_id})""#) } else { String::new() };
        let _ = writeln!(
            svg,
            r#"<circle{clip} cx="{x:.1}" cy="{y:.1}" r="3.2" fill="{fill}" stroke="{color}" stroke-width="1.2"/>"#
        );
    };
    for m in marks {
        for (x, y) in m.x.iter().zip(m.y).filter(|(x, y)| x.is_finite() && y.is_finite()) {
            circle(svg, sx(*x), sy(*y), m, true);
        }
        if !m.label.is_empty() {
            circle(svg, lx + 11.0, ly, m, false);
            let _ = writeln!(
                svg,
                r#"<text x="{:.1}" y="{:.1}" font-size="11">{}</text>"#,
                lx + 27.0,
                ly + 4.0,
                escape(&m.label)
            );
            ly += 16.0;
        }
    }
}
