//! Writing chart files (the sweep itself is `Chart::sweep`): the parallel sweep to CSV (whole or one shard), the merge of shards
//! into exactly the unsharded file, a JSON summary, and heat maps with the closed-form
//! stability boundaries drawn over them.

use super::chart_table::{Kept, TableOut};
use super::heatmap::Heat;
use super::{io, ReportError};
use crate::analysis::sweep::Shard;
use crate::scenario::chart::Chart;
use plotters::style::{RGBColor, BLACK};
use std::path::{Path, PathBuf};

/// The table's writer for `stem`: CSV, Parquet when the chart asks for it and this is the
/// whole grid (not a shard), the heat-map values when plots will be drawn.
fn table(chart: &Chart, out: &Path, stem: &str, whole: bool) -> Result<TableOut, ReportError> {
    let wants_parquet = chart.spec.output.formats.contains(&crate::scenario::spec::DataFormat::Parquet);
    let pq = out.join(format!("{stem}.parquet"));
    let heat = whole && !chart.spec.output.plots.is_empty();
    TableOut::create(
        chart,
        &out.join(format!("{stem}.csv")),
        (whole && wants_parquet).then_some(pq.as_path()),
        heat,
    )
}

/// Evaluate the chart (or one shard) and write `<name>.csv` (or the shard file), the JSON
/// summary and, when unsharded, the Parquet table and the plots. Rows stream to the files
/// chunk by chunk (bounded memory). Returns the files written.
pub fn sweep(
    chart: &Chart,
    out: &Path,
    shard: Option<Shard>,
    progress: bool,
) -> Result<Vec<PathBuf>, ReportError> {
    std::fs::create_dir_all(out).map_err(io(out))?;
    let total = (chart.x.values.len() * chart.y.values.len()) as u64;
    let started = std::time::Instant::now();
    let stem = super::shards::stem(&chart.spec.chart.name, shard);
    let mut t = table(chart, out, &stem, shard.is_none())?;
    super::recorders::with_count_bar(&chart.spec.chart.name, total, progress, |tick| {
        chart.sweep_chunked(shard, tick, |rows| rows.iter().try_for_each(|r| t.push(r)))
    })?;
    let (mut files, kept) = t.finish()?;
    let wall = started.elapsed().as_secs_f64();
    files.push(write_summary(chart, &kept, out, shard, wall, None)?);
    if shard.is_none() {
        files.extend(plots(chart, &kept, out)?);
    }
    Ok(files)
}

/// Write `<stem>.json`: the chart, grid, shard, class counts; for a merge, how many shards
/// it joined (`merged_shards`; `wall_s` is then their sum).
fn write_summary(
    chart: &Chart,
    kept: &Kept,
    out: &Path,
    shard: Option<Shard>,
    wall: f64,
    merged_shards: Option<usize>,
) -> Result<PathBuf, ReportError> {
    let name = &chart.spec.chart.name;
    let total = chart.x.values.len() * chart.y.values.len();
    let json = out.join(format!("{}.json", super::shards::stem(name, shard)));
    let [settled, bounded, diverged] = kept.classes;
    let summary = serde_json::json!({
        "stiction_version": env!("CARGO_PKG_VERSION"),
        "hash": chart.hash,
        "chart": name,
        "kind": chart.spec.chart.kind,
        "description": chart.spec.chart.description,
        "source": chart.spec.chart.source,
        "points": kept.rows,
        "grid_points": total,
        "shard": shard.map(|s| format!("{}/{}", s.k + 1, s.n)),
        "threads": rayon::current_num_threads(),
        "wall_s": wall,
        "merged_shards": merged_shards,
        "x": { "param": chart.x.name, "from": chart.x.values.first(), "to": chart.x.values.last(), "n": chart.x.values.len() },
        "y": { "param": chart.y.name, "from": chart.y.values.first(), "to": chart.y.values.last(), "n": chart.y.values.len() },
        "class_codes": chart.friction.then(|| serde_json::json!({ "0": "settled", "1": "bounded", "2": "diverged" })),
        "classes": chart.friction.then(|| serde_json::json!({ "settled": settled, "bounded": bounded, "diverged": diverged })),
    });
    std::fs::write(&json, serde_json::to_string_pretty(&summary).unwrap_or_default()).map_err(io(&json))?;
    Ok(json)
}

/// Join the shard files of `chart` in `out` into `<name>.csv` — byte for byte the file an
/// unsharded run writes — with its summary and plots. The shards are read side by side, line
/// by line (point `i` is the next line of shard `i mod n`), so memory stays bounded.
pub fn merge(chart: &Chart, out: &Path) -> Result<Vec<PathBuf>, ReportError> {
    use std::io::BufRead;
    let name = &chart.spec.chart.name;
    let mut shards = super::shards::find(out, name)?;
    // shard k (1-based) holds the points i with i mod n = k - 1
    shards.sort_by_key(|s| s.0);
    let n = shards.len();
    if let Some((k, _, p)) = shards.iter().enumerate().find(|(j, s)| s.0 != j + 1).map(|(_, s)| s) {
        return Err(ReportError::Unsupported(format!("{}: shard {k} of {n} does not exist", p.display())));
    }
    let header = chart.header().join(",");
    let (nx, total, width) =
        (chart.x.values.len(), chart.x.values.len() * chart.y.values.len(), chart.columns().len());
    let mut wall = 0.0;
    let mut readers = Vec::with_capacity(n);
    for (k, _, p) in &shards {
        wall += super::shards::summary(p, *k, n, &chart.hash, "chart")?["wall_s"].as_f64().unwrap_or(0.0);
        let mut lines = std::io::BufReader::new(std::fs::File::open(p).map_err(io(p))?).lines();
        if lines.next().transpose().map_err(io(p))?.as_deref() != Some(header.as_str()) {
            return Err(ReportError::Unsupported(format!(
                "{}: header does not match the chart",
                p.display()
            )));
        }
        readers.push((p.clone(), lines));
    }
    let mut t = table(chart, out, name, true)?;
    for i in 0..total {
        let (p, lines) = &mut readers[i % n];
        let Some(l) = lines.next().transpose().map_err(io(p))? else {
            return Err(ReportError::Unsupported(format!(
                "point {i} missing from the shards ({} ends)",
                p.display()
            )));
        };
        let bad = || ReportError::Unsupported(format!("{}: bad row `{l}`", p.display()));
        let row: Vec<f64> =
            l.split(',').map(|v| v.parse::<f64>()).collect::<Result<_, _>>().map_err(|_| bad())?;
        if row.len() != width || row[0] != row[0].trunc() || row[0] < 0.0 {
            return Err(bad());
        }
        if row[0] as usize != i {
            return Err(ReportError::Unsupported(format!(
                "{}: row {} where point {i} belongs (a point missing, repeated or out of order)",
                p.display(),
                row[0]
            )));
        }
        if row[1] != chart.x.values[i % nx] || row[2] != chart.y.values[i / nx] {
            return Err(ReportError::Unsupported(format!(
                "{}: row {i} is not a point of this chart's grid ({}, {})",
                p.display(),
                row[1],
                row[2]
            )));
        }
        t.push(&row)?;
    }
    for (p, lines) in &mut readers {
        if let Some(l) = lines.next().transpose().map_err(io(p))?.filter(|l| !l.is_empty()) {
            return Err(ReportError::Unsupported(format!(
                "{}: a row beyond the grid's {total} points (`{l}`): a point appears twice",
                p.display()
            )));
        }
    }
    let (mut files, kept) = t.finish()?;
    files.push(write_summary(chart, &kept, out, None, wall, Some(n))?);
    files.extend(plots(chart, &kept, out)?);
    Ok(files)
}

fn plots(chart: &Chart, kept: &Kept, out: &Path) -> Result<Vec<PathBuf>, ReportError> {
    let mut files = Vec::new();
    for f in &chart.spec.output.plots {
        let p = out.join(format!("{}-chart.{}", chart.spec.chart.name, f.ext()));
        heat_map(chart, &kept.heat, &p)
            .map_err(|message| ReportError::Plot { path: p.display().to_string(), message })?;
        files.push(p);
    }
    Ok(files)
}

/// Cell colour: the friction class, or the spectral radius (green shades < 1, red > 1).
fn cell_color(friction: bool, v: f64) -> RGBColor {
    if friction {
        match v as i64 {
            0 => RGBColor(60, 110, 200),
            1 => RGBColor(240, 160, 40),
            _ => RGBColor(210, 50, 50),
        }
    } else if v < 1.0 {
        let s = (v.clamp(0.0, 1.0) * 180.0) as u8;
        RGBColor(20, 120 + s / 3, 20 + s / 2)
    } else {
        let s = ((v - 1.0).min(1.0) * 150.0) as u8;
        RGBColor(255, 180 - s, 160 - s)
    }
}

fn axis_label(name: &str) -> String {
    format!("{name} [{}]", crate::scenario::chart::unit(name))
}

/// Most grid points drawn per axis: a figure of ~1000 pixels cannot show more, and the cells
/// of a 4096² chart would take ~1 GB to draw. Larger grids are drawn at every k-th point
/// (the title says so; the table holds every point).
const MAX_DRAWN_PER_AXIS: usize = 2048;

/// The stride that draws at most [`MAX_DRAWN_PER_AXIS`] of `n` points.
fn drawn_stride(n: usize) -> usize {
    n.div_ceil(MAX_DRAWN_PER_AXIS).max(1)
}

/// The heat map of the value per grid point (`class` or `spectral_radius`, index order).
fn heat_map(chart: &Chart, values: &[f32], path: &Path) -> Result<(), String> {
    let (nx, ny) = (chart.x.values.len(), chart.y.values.len());
    let (sx, sy) = (drawn_stride(nx), drawn_stride(ny));
    let mut title = if chart.friction {
        format!("{}: settled (blue) / bounded (orange) / diverged (red)", chart.spec.chart.name)
    } else {
        format!("{}: spectral radius (green: < 1, stable)", chart.spec.chart.name)
    };
    let (xs, ys): (Vec<f64>, Vec<f64>) = (
        chart.x.values.iter().copied().step_by(sx).collect(),
        chart.y.values.iter().copied().step_by(sy).collect(),
    );
    if sx * sy > 1 {
        title += &format!(" (drawn on a {} x {} subgrid)", xs.len(), ys.len());
    }
    let boundary_colors = [BLACK, RGBColor(120, 0, 160)];
    let heat = Heat {
        title,
        xlabel: axis_label(&chart.x.name),
        ylabel: axis_label(&chart.y.name),
        log: (chart.spec.grid.x.log, chart.spec.grid.y.log),
        cells: (0..ny)
            .step_by(sy)
            .flat_map(|iy| (0..nx).step_by(sx).map(move |ix| (ix, iy)))
            .map(|(ix, iy)| {
                let v = f64::from(values[iy * nx + ix]);
                (chart.x.values[ix], chart.y.values[iy], cell_color(chart.friction, v))
            })
            .collect(),
        xs,
        ys,
        lines: chart
            .boundaries()
            .into_iter()
            .zip(boundary_colors)
            .map(|((name, pts), c)| (name.to_string(), pts, c))
            .collect(),
        legend: Vec::new(),
        colorbar: None,
    };
    super::heatmap::draw(path, &heat)
}
