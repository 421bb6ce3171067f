//! Heat maps over a two-parameter grid (charts and studies): cells coloured by a value or a
//! class, optional curves drawn over them, a legend, PNG or SVG by extension.

use super::ticks::Axis;
use plotters::prelude::*;
use std::path::Path;

/// A curve over a heat map: label, points in data units, colour.
pub type Curve = (String, Vec<(f64, f64)>, RGBColor);

/// What a heat map shows.
pub struct Heat {
    /// Title.
    pub title: String,
    /// Axis labels (with units).
    pub xlabel: String,
    /// Vertical axis label.
    pub ylabel: String,
    /// Grid values of each axis (ascending or descending), in data units.
    pub xs: Vec<f64>,
    /// Vertical grid values.
    pub ys: Vec<f64>,
    /// Logarithmic axes (decade ticks).
    pub log: (bool, bool),
    /// Cells: `(x, y, colour)` in data units.
    pub cells: Vec<(f64, f64, RGBColor)>,
    /// Curves over the map: label, points in data units, colour.
    pub lines: Vec<Curve>,
    /// Legend entries for the cell colours.
    pub legend: Vec<(String, RGBColor)>,
    /// A colour bar for a continuous value: `(lo, hi, label)`, drawn with [`scale`] beside
    /// the map (`None` for classes, whose colours the legend names).
    pub colorbar: Option<(f64, f64, String)>,
}

/// The colour bar: the scale from `lo` (bottom) to `hi` (top) with labelled ticks.
fn colorbar<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    (lo, hi, label): (f64, f64, &str),
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let mut ch = ChartBuilder::on(area)
        .margin_top(40)
        .margin_bottom(55)
        .margin_right(10)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..1.0, Axis::new(lo, hi, 10, false))
        .map_err(e)?;
    ch.configure_mesh()
        .disable_x_axis()
        .disable_mesh()
        .y_desc(label)
        .label_style(("sans-serif", 12))
        .axis_desc_style(("sans-serif", 13))
        .draw()
        .map_err(e)?;
    let n = 100;
    let dv = (hi - lo) / n as f64;
    ch.draw_series((0..n).map(|k| {
        let v = lo + k as f64 * dv;
        Rectangle::new([(0.0, v), (1.0, v + dv)], scale((k as f64 + 0.5) / n as f64).filled())
    }))
    .map_err(e)?;
    Ok(())
}

/// Axis extent (in plotted coordinates) and half cell width.
fn extent(values: &[f64], log: bool) -> (f64, f64, f64) {
    let t = |v: f64| if log { v.log10() } else { v };
    let (lo, hi) = (t(values[0]), t(*values.last().unwrap_or(&values[0])));
    let h = if values.len() > 1 { (hi - lo).abs() / (values.len() - 1) as f64 / 2.0 } else { 0.5 };
    (lo.min(hi) - h, lo.max(hi) + h, h)
}

/// The cells as horizontal runs of one colour, `(x_first, x_last, y, colour)` in plotted
/// coordinates: one rectangle per run instead of per cell (an SVG chart of 120 x 120 cells
/// shrinks from 1.2 MB to a fraction; the picture is the same).
fn cell_runs(
    cells: &[(f64, f64, RGBColor)],
    tx: impl Fn(f64) -> f64,
    ty: impl Fn(f64) -> f64,
) -> Vec<(f64, f64, f64, RGBColor)> {
    let mut c: Vec<(f64, f64, RGBColor)> = cells.iter().map(|&(x, y, col)| (ty(y), tx(x), col)).collect();
    c.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let mut runs: Vec<(f64, f64, f64, RGBColor)> = Vec::new();
    for (y, x, col) in c {
        match runs.last_mut() {
            Some(run) if run.2 == y && run.3 == col => run.1 = x,
            _ => runs.push((x, x, y, col)),
        }
    }
    runs
}

/// A continuous colour scale (dark blue → teal → yellow) for `s` in [0, 1]; grey for NaN.
pub fn scale(s: f64) -> RGBColor {
    if !s.is_finite() {
        return RGBColor(200, 200, 200);
    }
    const STOPS: [(f64, f64, f64); 4] =
        [(40.0, 30.0, 110.0), (30.0, 120.0, 150.0), (90.0, 190.0, 100.0), (250.0, 230.0, 40.0)];
    let s = s.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let k = (s.floor() as usize).min(STOPS.len() - 2);
    let f = s - k as f64;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    let mix = |p: f64, q: f64| (p + (q - p) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Colours of classes, in order of first appearance.
pub const CLASS_COLORS: [RGBColor; 6] = [
    RGBColor(60, 110, 200),
    RGBColor(240, 160, 40),
    RGBColor(210, 50, 50),
    RGBColor(90, 170, 90),
    RGBColor(150, 90, 190),
    RGBColor(120, 120, 120),
];

/// What a legend entry shows.
enum Mark {
    Cell(RGBColor),
    Line(RGBColor),
}

/// A curve's points in plotted coordinates within the vertical range.
fn line_in_view(pts: &[(f64, f64)], (lx, ly): (bool, bool), (y0, y1): (f64, f64)) -> Vec<(f64, f64)> {
    pts.iter()
        .filter(|p| p.1.is_finite() && (!ly || p.1 > 0.0) && (!lx || p.0 > 0.0))
        .map(|&(x, y)| (if lx { x.log10() } else { x }, if ly { y.log10() } else { y }))
        .filter(|p| p.1 >= y0 && p.1 <= y1)
        .collect()
}

/// The legend: the cell colours it names, then the curves with a point in view (a curve
/// outside the map gets no entry).
fn legend_entries(h: &Heat) -> Vec<(String, Mark)> {
    let (y0, y1, _) = extent(&h.ys, h.log.1);
    let cells = h.legend.iter().map(|(l, c)| (l.clone(), Mark::Cell(*c)));
    let lines = h
        .lines
        .iter()
        .filter(|(_, pts, _)| !line_in_view(pts, h.log, (y0, y1)).is_empty())
        .map(|(l, _, c)| (l.clone(), Mark::Line(*c)));
    cells.chain(lines).collect()
}

fn render<DB: DrawingBackend>(root: DrawingArea<DB, plotters::coord::Shift>, h: &Heat) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let (lx, ly) = h.log;
    let tx = |v: f64| if lx { v.log10() } else { v };
    let ty = |v: f64| if ly { v.log10() } else { v };
    let (x0, x1, hx) = extent(&h.xs, lx);
    let (y0, y1, hy) = extent(&h.ys, ly);
    root.fill(&WHITE).map_err(e)?;
    // a strip on the right for the colour bar and the legend: nothing drawn over the cells
    let entries = legend_entries(h);
    let bar = h.colorbar.as_ref().filter(|(lo, hi, _)| hi > lo);
    let root = if bar.is_some() || !entries.is_empty() {
        let widest = entries
            .iter()
            .map(|(l, _)| {
                root.estimate_text_size(l, &("sans-serif", 13).into_text_style(&root)).map_or(0, |d| d.0)
            })
            .max()
            .unwrap_or(0);
        let strip = (widest + 40).clamp(150, 320);
        let (map, side) = root.split_horizontally(root.dim_in_pixel().0 - strip);
        let side = match bar {
            Some((lo, hi, label)) => {
                let (top, bottom) =
                    side.split_vertically(side.dim_in_pixel().1 - 20 * entries.len() as u32 - 20);
                colorbar(&top, (*lo, *hi, label))?;
                bottom
            }
            None => side.margin(50, 0, 0, 0),
        };
        for (k, (label, mark)) in entries.iter().enumerate() {
            let y = 10 + 20 * k as i32;
            match mark {
                Mark::Cell(c) => side.draw(&Rectangle::new([(6, y - 5), (20, y + 5)], c.filled())),
                Mark::Line(c) => side.draw(&PathElement::new(vec![(4, y), (22, y)], c.stroke_width(2))),
            }
            .map_err(e)?;
            side.draw(&Text::new(label.clone(), (28, y - 7), ("sans-serif", 13).into_font().color(&BLACK)))
                .map_err(e)?;
        }
        map
    } else {
        root
    };
    let mut ch = ChartBuilder::on(&root)
        .caption(&h.title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(Axis::new(x0, x1, 8, lx), Axis::new(y0, y1, 8, ly))
        .map_err(e)?;
    ch.configure_mesh()
        .x_desc(h.xlabel.as_str())
        .y_desc(h.ylabel.as_str())
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 15))
        .disable_mesh()
        .draw()
        .map_err(e)?;
    ch.draw_series(
        cell_runs(&h.cells, tx, ty)
            .into_iter()
            // a hair wider than the cell: neighbours' shared edges can round to different
            // pixels and leave a white seam
            .map(|(xa, xb, y, color)| {
                Rectangle::new([(xa - hx, y - hy), (xb + hx * 1.002, y + hy * 1.002)], color.filled())
            }),
    )
    .map_err(e)?;
    for (_, pts, color) in &h.lines {
        let pts = line_in_view(pts, h.log, (y0, y1));
        if !pts.is_empty() {
            ch.draw_series(LineSeries::new(pts, color.stroke_width(2))).map_err(e)?;
        }
    }
    root.present().map_err(e)
}

/// Draw `h` into `path` (`.png` or `.svg`).
pub fn draw(path: &Path, h: &Heat) -> Result<(), String> {
    super::font::register_font();
    match path.extension().and_then(|e| e.to_str()) {
        Some("png") => super::png_out::write(path, (900, 760), |root, _| render(root, h)),
        Some("svg") => render(SVGBackend::new(path, (900, 760)).into_drawing_area(), h),
        other => Err(format!("unknown plot format {other:?}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_merge_into_runs_of_one_colour_per_row_whatever_the_order() {
        // two rows of y, colours a a b | c c c, shuffled
        let (a, b, c) = (CLASS_COLORS[0], CLASS_COLORS[1], CLASS_COLORS[2]);
        let cells =
            [(3.0, 0.0, b), (1.0, 0.0, a), (2.0, 0.0, a), (3.0, 1.0, c), (1.0, 1.0, c), (2.0, 1.0, c)];
        let runs = cell_runs(&cells, |v| v, |v| v);
        assert_eq!(runs, vec![(1.0, 2.0, 0.0, a), (3.0, 3.0, 0.0, b), (1.0, 3.0, 1.0, c)]);
    }

    #[test]
    fn the_colour_scale_runs_from_dark_to_bright_and_greys_out_nan() {
        let lum = |c: RGBColor| u32::from(c.0) + u32::from(c.1) + u32::from(c.2);
        assert!(lum(scale(0.0)) < lum(scale(0.5)) && lum(scale(0.5)) < lum(scale(1.0)));
        assert_eq!(scale(f64::NAN), RGBColor(200, 200, 200));
        assert_eq!(scale(2.0), scale(1.0));
    }
}
