//! Plots with plotters: stacked time-series panels and x–y (phase, hysteresis) plots, PNG or
//! SVG by file extension. Pure Rust: the embedded DejaVu Sans font (assets/, Bitstream Vera
//! licence) is registered with plotters' `ab_glyph` backend, so no system fonts are needed.

use super::font::register_font;
use super::pixel_path::visible_vertices;
use super::stroke::{clip_polyline, Stroke};
use super::ticks::Axis;
use plotters::prelude::*;
use std::path::Path;

/// Half the width [px] of a PNG figure's curves: the same ink as plotters' "2-px" polygon
/// strokes that they replace (measured on `smc_continuous`'s comparison figure: 2 514, 2 832
/// and 3 084 px of ink at 1.0, 1.2, 1.4 against plotters' 2 860).
const HALF_WIDTH: f64 = 1.2;

/// One line: label and points.
pub struct Series<'a> {
    /// Legend label.
    pub label: String,
    /// Horizontal values (data units, also on a logarithmic axis).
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
    /// Logarithmic vertical axis (points ≤ 0 are left out).
    pub logy: bool,
    /// Vertical range in data units (the lines are clipped to it); `None`: the data's.
    pub ylim: Option<(f64, f64)>,
}

impl<'a> Panel<'a> {
    /// A linear panel over the data's range.
    pub fn new(ylabel: impl Into<String>, series: Vec<Series<'a>>) -> Self {
        Panel { ylabel: ylabel.into(), series, logy: false, ylim: None }
    }
}

/// Figure-wide settings.
#[derive(Debug, Clone, Copy, Default)]
pub struct Layout {
    /// Logarithmic horizontal axis (decade ticks).
    pub logx: bool,
    /// Height [px]; `None`: 260 per panel.
    pub height: Option<u32>,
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

/// A series' points in plotted coordinates (log10 on a log axis, non-positive values left
/// out there), non-finite points dropped.
fn plotted(s: &Series, logx: bool, logy: bool) -> Vec<(f64, f64)> {
    let t = |v: f64, log: bool| {
        if log {
            if v > 0.0 {
                v.log10()
            } else {
                f64::NAN
            }
        } else {
            v
        }
    };
    s.x.iter()
        .zip(s.y)
        .map(|(&a, &b)| (t(a, logx), t(b, logy)))
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect()
}

/// Do two series draw the same curve: the same points, or both one constant value over the
/// same horizontal range (a reference sampled at other instants)?
pub fn same_curve(a: &Series, b: &Series) -> bool {
    if a.x == b.x && a.y == b.y {
        return true;
    }
    let constant = |s: &Series| s.y.first().filter(|&&y0| s.y.iter().all(|&y| y == y0)).copied();
    match (constant(a), constant(b)) {
        (Some(ya), Some(yb)) => ya == yb && a.x.first() == b.x.first() && a.x.last() == b.x.last(),
        _ => false,
    }
}

/// The legend labels: a curve identical to an earlier one says so (it is drawn over it).
fn legend_labels(panel: &Panel) -> Vec<String> {
    panel
        .series
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let same = panel.series[..k].iter().find(|o| same_curve(o, s));
            match same {
                Some(o) => format!("{} (identical to {}, drawn over it)", s.label, o.label),
                None => s.label.clone(),
            }
        })
        .collect()
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    xlabel: &str,
    panels: &[Panel],
    layout: &Layout,
    mut strokes: Option<&mut Vec<Stroke>>,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    // the title shrinks (down to 11 px) until it fits the width
    let width = root.dim_in_pixel().0;
    let text_w = |t: &str, size: f64| {
        root.estimate_text_size(t, &("sans-serif", size).into_text_style(&root)).map_or(0, |d| d.0)
    };
    let mut size = 20.0;
    while size > 11.0 && text_w(title, size) + 20 > width {
        size -= 1.0;
    }
    let root = root.titled(title, ("sans-serif", size)).map_err(e)?;
    let areas = root.split_evenly((panels.len().max(1), 1));
    let pts: Vec<Vec<Vec<(f64, f64)>>> =
        panels.iter().map(|p| p.series.iter().map(|s| plotted(s, layout.logx, p.logy)).collect()).collect();
    // one horizontal range for all panels, so that they line up
    let (x0, x1) = range(pts.iter().flatten().flatten().map(|p| p.0));
    // the curves with a point in view, and their legends (outside the data, on the right, one
    // strip width for all panels so that their horizontal axes line up)
    let labels: Vec<Vec<String>> = panels.iter().map(legend_labels).collect();
    let shown: Vec<Vec<usize>> =
        pts.iter().map(|p| (0..p.len()).filter(|&k| !p[k].is_empty()).collect()).collect();
    let widest = shown
        .iter()
        .zip(&labels)
        .filter(|(sh, _)| sh.len() > 1)
        .flat_map(|(sh, l)| sh.iter().map(|&k| text_w(&l[k], 13.0)))
        .max();
    let legend_w = widest.map_or(0, |w| (w + 44).clamp(100, width * 2 / 5));
    for (k_panel, ((area, panel), pts)) in areas.iter().zip(panels).zip(&pts).enumerate() {
        let lim = panel.ylim.map(|(a, b)| if panel.logy { (a.log10(), b.log10()) } else { (a, b) });
        let (y0, y1) = lim.unwrap_or_else(|| range(pts.iter().flatten().map(|p| p.1)));
        let (labels, shown) = (&labels[k_panel], &shown[k_panel]);
        let has_legend = shown.len() > 1;
        let (plot_area, legend_area) = area.split_horizontally(width - legend_w);
        let mut chart = ChartBuilder::on(&plot_area)
            .margin(8)
            .x_label_area_size(40)
            .y_label_area_size(80)
            .build_cartesian_2d(Axis::new(x0, x1, 10, layout.logx), Axis::new(y0, y1, 6, panel.logy))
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
        for (n, &k) in shown.iter().enumerate() {
            let color = Palette99::pick(k).to_rgba();
            // only the vertices the raster shows (`pixel_path`): most segments of a long run
            // are empty or straight continuations once rounded to pixels
            let px: Vec<(i32, i32)> = pts[k].iter().map(|p| chart.backend_coord(p)).collect();
            let visible = visible_vertices(&px);
            if let Some(strokes) = strokes.as_deref_mut() {
                // a raster's curves are painted after plotters has drawn the rest (`stroke`),
                // with round joins, through the same pixels as its segments, cut at the frame
                let (xr, yr) = chart.plotting_area().get_pixel_range();
                let path: Vec<(i32, i32)> = visible.iter().map(|&i| px[i]).collect();
                let (rgb, alpha) = (color.rgb(), color.alpha());
                for piece in clip_polyline(&path, (xr.start, xr.end), (yr.start, yr.end)) {
                    strokes.push(Stroke { px: piece, rgb, alpha, half_width: HALF_WIDTH });
                }
            } else {
                let path: Vec<(f64, f64)> = visible.iter().map(|&i| pts[k][i]).collect();
                // segment by segment: a 2-px polyline gets mitred joins, and at a narrow
                // zig-zag (a relay switching ever faster) the mitre spikes far beyond the data
                // and the panel (plotters-rs/plotters#347); separate segments have no joins
                chart
                    .draw_series(
                        path.windows(2).map(|w| PathElement::new(vec![w[0], w[1]], color.stroke_width(2))),
                    )
                    .map_err(e)?;
            }
            if has_legend {
                let y = 20 + 20 * n as i32;
                legend_area
                    .draw(&PathElement::new(vec![(6, y), (30, y)], color.stroke_width(3)))
                    .map_err(e)?;
                legend_area
                    .draw(&Text::new(
                        labels[k].clone(),
                        (36, y - 7),
                        ("sans-serif", 13).into_font().color(&BLACK),
                    ))
                    .map_err(e)?;
            }
        }
    }
    root.present().map_err(e)
}

/// Draw `panels` stacked vertically into `path` (`.png` or `.svg`).
pub fn panels(path: &Path, title: &str, xlabel: &str, panels: &[Panel]) -> Result<(), String> {
    panels_with(path, title, xlabel, panels, &Layout::default())
}

/// [`panels`] with a given height [px] (x–y loops read better nearly square).
pub fn panels_high(path: &Path, title: &str, xlabel: &str, panels: &[Panel], h: u32) -> Result<(), String> {
    panels_with(path, title, xlabel, panels, &Layout { height: Some(h), ..Layout::default() })
}

/// [`panels`] with a [`Layout`] (logarithmic horizontal axis, height).
pub fn panels_with(
    path: &Path,
    title: &str,
    xlabel: &str,
    panels: &[Panel],
    layout: &Layout,
) -> Result<(), String> {
    register_font();
    let h = layout.height.unwrap_or((260 * panels.len().max(1)) as u32 + 40);
    match path.extension().and_then(|e| e.to_str()) {
        Some("svg") => {
            draw(SVGBackend::new(path, (1000, h)).into_drawing_area(), title, xlabel, panels, layout, None)
        }
        Some("png") => super::png_out::write(path, (1000, h), |root, strokes| {
            draw(root, title, xlabel, panels, layout, Some(strokes))
        }),
        other => Err(format!("unknown plot format {other:?}: use .png or .svg")),
    }
}
