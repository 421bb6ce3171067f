//! Plots with plotters: stacked time-series panels and x–y (phase, hysteresis) plots, PNG or
//! SVG by file extension. Pure Rust: the embedded DejaVu Sans font (assets/, Bitstream Vera
//! licence) is registered with plotters' `ab_glyph` backend, so no system fonts are needed.

use plotters::prelude::*;
use std::path::Path;

static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

pub(crate) fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The embedded font is known to parse; a failure would only lose the text.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// One line: label and points.
pub struct Series<'a> {
    /// Legend label.
    pub label: String,
    /// Horizontal values.
    pub x: &'a [f64],
    /// Vertical values.
    pub y: &'a [f64],
}

/// One panel: vertical-axis label (with unit) and its lines.
pub struct Panel<'a> {
    /// Axis label, e.g. `v [m/s]`.
    pub ylabel: String,
    /// Lines drawn in the panel.
    pub series: Vec<Series<'a>>,
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let pad = if hi > lo { 0.05 * (hi - lo) } else { 0.5 * lo.abs().max(1e-12) };
    (lo - pad, hi + pad)
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    xlabel: &str,
    panels: &[Panel],
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    // the title shrinks (down to 11 px) until it fits the width
    let width = root.dim_in_pixel().0;
    let mut size = 20.0;
    while size > 11.0
        && root.estimate_text_size(title, &("sans-serif", size).into_text_style(&root)).map_or(0, |d| d.0)
            + 20
            > width
    {
        size -= 1.0;
    }
    let root = root.titled(title, ("sans-serif", size)).map_err(e)?;
    let areas = root.split_evenly((panels.len().max(1), 1));
    for (area, panel) in areas.iter().zip(panels) {
        let (x0, x1) = range(panel.series.iter().flat_map(|s| s.x.iter().copied()));
        let (y0, y1) = range(panel.series.iter().flat_map(|s| s.y.iter().copied()));
        let mut chart = ChartBuilder::on(area)
            .margin(8)
            .x_label_area_size(40)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc(xlabel)
            .y_desc(panel.ylabel.as_str())
            .label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 15))
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .map_err(e)?;
        for (k, s) in panel.series.iter().enumerate() {
            let color = Palette99::pick(k).to_rgba();
            // segment by segment: a 2-px polyline gets mitred joins, and at a narrow zig-zag
            // (a relay switching ever faster) the mitre spikes far beyond the data and the
            // panel (plotters-rs/plotters#347); separate segments have no joins
            let pts: Vec<(f64, f64)> = s.x.iter().zip(s.y).map(|(a, b)| (*a, *b)).collect();
            chart
                .draw_series(
                    pts.windows(2).map(|w| PathElement::new(vec![w[0], w[1]], color.stroke_width(2))),
                )
                .map_err(e)?
                .label(s.label.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2)));
        }
        if panel.series.len() > 1 {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(("sans-serif", 13))
                .draw()
                .map_err(e)?;
        }
    }
    root.present().map_err(e)
}

/// Draw `panels` stacked vertically into `path` (`.png` or `.svg`).
pub fn panels(path: &Path, title: &str, xlabel: &str, panels: &[Panel]) -> Result<(), String> {
    panels_high(path, title, xlabel, panels, (260 * panels.len().max(1)) as u32 + 40)
}

/// [`panels`] with a given height [px] (x–y loops read better nearly square).
pub fn panels_high(path: &Path, title: &str, xlabel: &str, panels: &[Panel], h: u32) -> Result<(), String> {
    register_font();
    match path.extension().and_then(|e| e.to_str()) {
        Some("svg") => draw(SVGBackend::new(path, (1000, h)).into_drawing_area(), title, xlabel, panels),
        Some("png") => draw(BitMapBackend::new(path, (1000, h)).into_drawing_area(), title, xlabel, panels),
        other => Err(format!("unknown plot format {other:?}: use .png or .svg")),
    }
}
