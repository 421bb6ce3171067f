//! Writing chart files (the sweep itself is `Chart::sweep`): the parallel sweep to CSV (whole or one shard), the merge of shards
//! into exactly the unsharded file, a JSON summary, and heat maps with the closed-form
//! stability boundaries drawn over them.

use super::heatmap::Heat;
use super::{io, ReportError};
use crate::analysis::sampled_stability::{p_flip, p_neimark_sacker};
use crate::analysis::sweep::Shard;
use crate::scenario::chart::Chart;
use plotters::style::{RGBColor, BLACK};
use std::path::{Path, PathBuf};

/// Columns holding counts or class codes, written as integers (`class` 0/1/2, `samples`).
const INTEGER_COLUMNS: [&str; 2] = ["class", "samples"];

/// One CSV row: the index and the integer columns (`integer[k]`) as integers, the values in
/// `{:e}` (shortest round-trip form, so a row read back and written again is byte-identical).
fn format_row(row: &[f64], integer: &[bool]) -> String {
    std::iter::once(format!("{}", row[0] as u64))
        .chain(row[1..].iter().zip(&integer[1..]).map(|(v, &int)| {
            if int && v.fract() == 0.0 && v.abs() < 1e15 {
                format!("{}", *v as i64)
            } else {
                format!("{v:e}")
            }
        }))
        .collect::<Vec<_>>()
        .join(",")
}

/// Write the table row by row through a buffer (a 10^7-point chart's text was built whole in
/// memory before: about as large as the file again).
fn write_table(chart: &Chart, rows: &[Vec<f64>], path: &Path) -> Result<(), ReportError> {
    use std::io::Write;
    let file = std::fs::File::create(path).map_err(io(path))?;
    let mut w = std::io::BufWriter::with_capacity(1 << 20, file);
    let columns = chart.columns();
    writeln!(w, "{}", columns.join(",")).map_err(io(path))?;
    let integer: Vec<bool> = columns.iter().map(|c| INTEGER_COLUMNS.contains(&c.as_str())).collect();
    for r in rows {
        writeln!(w, "{}", format_row(r, &integer)).map_err(io(path))?;
    }
    w.flush().map_err(io(path))
}

/// Evaluate the chart (or one shard) and write `<name>.csv` (or the shard file), the JSON
/// summary and, when unsharded, the plots. Returns the files written.
pub fn sweep(
    chart: &Chart,
    out: &Path,
    shard: Option<Shard>,
    progress: bool,
) -> Result<Vec<PathBuf>, ReportError> {
    std::fs::create_dir_all(out).map_err(io(out))?;
    let total = (chart.x.values.len() * chart.y.values.len()) as u64;
    let started = std::time::Instant::now();
    let rows = super::recorders::with_count_bar(&chart.spec.chart.name, total, progress, |tick| {
        chart.sweep(shard, tick)
    });
    let wall = started.elapsed().as_secs_f64();
    let name = &chart.spec.chart.name;
    let stem = super::shards::stem(name, shard);
    let csv = out.join(format!("{stem}.csv"));
    write_table(chart, &rows, &csv)?;
    let mut files = vec![csv];
    files.push(write_summary(chart, &rows, out, shard, wall, None)?);
    if shard.is_none() {
        files.extend(plots(chart, &rows, out)?);
    }
    Ok(files)
}

/// Write `<stem>.json`: the chart, grid, shard, class counts; for a merge, how many shards
/// it joined (`merged_shards`; `wall_s` is then their sum).
fn write_summary(
    chart: &Chart,
    rows: &[Vec<f64>],
    out: &Path,
    shard: Option<Shard>,
    wall: f64,
    merged_shards: Option<usize>,
) -> Result<PathBuf, ReportError> {
    let name = &chart.spec.chart.name;
    let total = chart.x.values.len() * chart.y.values.len();
    let json = out.join(format!("{}.json", super::shards::stem(name, shard)));
    let summary = serde_json::json!({
        "stiction_version": env!("CARGO_PKG_VERSION"),
        "hash": chart.hash,
        "chart": name,
        "kind": chart.spec.chart.kind,
        "description": chart.spec.chart.description,
        "source": chart.spec.chart.source,
        "points": rows.len(),
        "grid_points": total,
        "shard": shard.map(|s| format!("{}/{}", s.k + 1, s.n)),
        "threads": rayon::current_num_threads(),
        "wall_s": wall,
        "merged_shards": merged_shards,
        "x": { "param": chart.x.name, "from": chart.x.values.first(), "to": chart.x.values.last(), "n": chart.x.values.len() },
        "y": { "param": chart.y.name, "from": chart.y.values.first(), "to": chart.y.values.last(), "n": chart.y.values.len() },
        "class_codes": chart.friction.then(|| serde_json::json!({ "0": "settled", "1": "bounded", "2": "diverged" })),
        "classes": chart.friction.then(|| {
            let col = chart.columns().iter().position(|c| c == "class").unwrap_or(0);
            let count = |k: f64| rows.iter().filter(|v| v[col] == k).count();
            serde_json::json!({ "settled": count(0.0), "bounded": count(1.0), "diverged": count(2.0) })
        }),
    });
    std::fs::write(&json, serde_json::to_string_pretty(&summary).unwrap_or_default()).map_err(io(&json))?;
    Ok(json)
}

/// Join the shard files of `chart` in `out` into `<name>.csv` — byte for byte the file an
/// unsharded run writes — and draw the plots.
pub fn merge(chart: &Chart, out: &Path) -> Result<Vec<PathBuf>, ReportError> {
    let name = &chart.spec.chart.name;
    let shards = super::shards::find(out, name)?;
    let n = shards.len();
    let header = chart.columns().join(",");
    let total = chart.x.values.len() * chart.y.values.len();
    let mut rows: Vec<Option<Vec<f64>>> = vec![None; total];
    let mut wall = 0.0;
    for (k, _, p) in &shards {
        wall += super::shards::summary(p, *k, n, &chart.hash, "chart")?["wall_s"].as_f64().unwrap_or(0.0);
        let text = std::fs::read_to_string(p).map_err(io(p))?;
        let mut lines = text.lines();
        if lines.next() != Some(header.as_str()) {
            return Err(ReportError::Unsupported(format!(
                "{}: header does not match the chart",
                p.display()
            )));
        }
        let width = chart.columns().len();
        for l in lines {
            let bad = || ReportError::Unsupported(format!("{}: bad row `{l}`", p.display()));
            let row: Vec<f64> =
                l.split(',').map(|v| v.parse::<f64>()).collect::<Result<_, _>>().map_err(|_| bad())?;
            let i = row[0] as usize;
            if row.len() != width || row[0] != i as f64 || i >= total {
                return Err(bad());
            }
            let nx = chart.x.values.len();
            if row[1] != chart.x.values[i % nx] || row[2] != chart.y.values[i / nx] {
                return Err(ReportError::Unsupported(format!(
                    "{}: row {i} is not a point of this chart's grid ({}, {})",
                    p.display(),
                    row[1],
                    row[2]
                )));
            }
            if rows[i].replace(row).is_some() {
                return Err(ReportError::Unsupported(format!("point {i} appears twice")));
            }
        }
    }
    let rows: Vec<Vec<f64>> = rows
        .into_iter()
        .enumerate()
        .map(|(i, r)| r.ok_or_else(|| ReportError::Unsupported(format!("point {i} missing from the shards"))))
        .collect::<Result<_, _>>()?;
    let csv = out.join(format!("{name}.csv"));
    write_table(chart, &rows, &csv)?;
    let mut files = vec![csv];
    files.push(write_summary(chart, &rows, out, None, wall, Some(n))?);
    files.extend(plots(chart, &rows, out)?);
    Ok(files)
}

fn plots(chart: &Chart, rows: &[Vec<f64>], out: &Path) -> Result<Vec<PathBuf>, ReportError> {
    let mut files = Vec::new();
    if chart.spec.output.formats.contains(&crate::scenario::spec::DataFormat::Parquet) {
        files.push(parquet(chart, rows, out)?);
    }
    for f in &chart.spec.output.plots {
        let p = out.join(format!("{}-chart.{}", chart.spec.chart.name, f.ext()));
        heat_map(chart, rows, &p)
            .map_err(|message| ReportError::Plot { path: p.display().to_string(), message })?;
        files.push(p);
    }
    Ok(files)
}

/// Closed-form boundaries in axis coordinates, where the axes allow it (P control, no delay,
/// axes (ts, kp) or (theta, P), c > 0).
fn boundaries(chart: &Chart) -> Vec<(&'static str, Vec<(f64, f64)>)> {
    let d = &chart.spec.drive;
    let (xn, yn) = (chart.x.name.as_str(), chart.y.name.as_str());
    let ok = d.delay == 0 && d.kd == 0.0 && d.c > 0.0 && matches!((xn, yn), ("ts", "kp") | ("theta", "P"));
    if !ok {
        return Vec::new();
    }
    let (m, c) = (d.m, d.c);
    let to_theta = |x: f64| if xn == "ts" { c * x / m } else { x };
    let from_p = |p: f64| if yn == "kp" { p * c * c / m } else { p };
    let xs: Vec<f64> = (0..400)
        .map(|k| {
            let (a, b) = (chart.x.values[0], *chart.x.values.last().unwrap());
            a + (b - a) * k as f64 / 399.0
        })
        .filter(|&x| to_theta(x) > 0.0)
        .collect();
    vec![
        ("Neimark-Sacker", xs.iter().map(|&x| (x, from_p(p_neimark_sacker(to_theta(x))))).collect()),
        ("flip", xs.iter().map(|&x| (x, from_p(p_flip(to_theta(x))))).collect()),
    ]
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
    let unit = match name {
        "ts" => " [s]",
        "kp" => " [N/m]",
        "kd" | "c" => " [N*s/m]",
        "f" => " [N]",
        "m" => " [kg]",
        "x0" => " [m]",
        _ => " [-]",
    };
    format!("{name}{unit}")
}

fn heat_map(chart: &Chart, rows: &[Vec<f64>], path: &Path) -> Result<(), String> {
    let cols = chart.columns();
    let iv =
        cols.iter().position(|c| c == if chart.friction { "class" } else { "spectral_radius" }).unwrap_or(0);
    let title = if chart.friction {
        format!("{}: settled (blue) / bounded (orange) / diverged (red)", chart.spec.chart.name)
    } else {
        format!("{}: spectral radius (green: < 1, stable)", chart.spec.chart.name)
    };
    let boundary_colors = [BLACK, RGBColor(120, 0, 160)];
    let heat = Heat {
        title,
        xlabel: axis_label(&chart.x.name),
        ylabel: axis_label(&chart.y.name),
        xs: chart.x.values.clone(),
        ys: chart.y.values.clone(),
        log: (chart.spec.grid.x.log, chart.spec.grid.y.log),
        cells: rows.iter().map(|r| (r[1], r[2], cell_color(chart.friction, r[iv]))).collect(),
        lines: boundaries(chart)
            .into_iter()
            .zip(boundary_colors)
            .map(|((name, pts), c)| (name.to_string(), pts, c))
            .collect(),
        legend: Vec::new(),
        colorbar: None,
    };
    super::heatmap::draw(path, &heat)
}

/// The merged/unsharded table as Parquet (feature `parquet`).
#[cfg(feature = "parquet")]
fn parquet(chart: &Chart, rows: &[Vec<f64>], out: &Path) -> Result<PathBuf, ReportError> {
    let names = chart.columns();
    let mut cols = vec![Vec::new(); names.len()];
    for r in rows {
        for (c, v) in cols.iter_mut().zip(r) {
            c.push(*v);
        }
    }
    let p = out.join(format!("{}.parquet", chart.spec.chart.name));
    super::parquet_out::write_table(&p, &names, cols).map_err(io(&p))?;
    Ok(p)
}

#[cfg(not(feature = "parquet"))]
fn parquet(_: &Chart, _: &[Vec<f64>], _: &Path) -> Result<PathBuf, ReportError> {
    Err(ReportError::Unsupported(
        "this build has no Parquet support: rebuild with `--features parquet`".into(),
    ))
}
