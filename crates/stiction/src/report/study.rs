//! Writing studies (the sweep itself is `Study::run`): `<name>.csv` (or one shard's file), a
//! JSON summary carrying the study's hash, the merge of shards — refused for shards of another
//! study, base, grid or with non-finite axis values — and plots: a line plot of every numeric
//! metric over one axis, a heat map of every metric over two (classes as categories).

use super::heatmap::{self, Heat, CLASS_COLORS};
use super::{io, plot, ReportError};
use crate::analysis::sweep::Shard;
use crate::experiment::study::{Design, Metric, Row, Study};
use std::path::{Path, PathBuf};

fn cell(m: &Metric) -> String {
    match m {
        Metric::Num(v) => super::recorders::format_cell(*v, false),
        Metric::Text(t) => t.clone(),
    }
}

fn write_csv(study: &Study, rows: &[Row], path: &Path) -> Result<(), ReportError> {
    let mut w = csv::Writer::from_path(path)
        .map_err(|e| ReportError::Io { path: path.display().to_string(), source: e.into() })?;
    let err = |e: csv::Error| ReportError::Io { path: path.display().to_string(), source: e.into() };
    w.write_record(study.columns()).map_err(err)?;
    for r in rows {
        let rec: Vec<String> = std::iter::once(r.index.to_string())
            .chain(r.x.iter().map(|&v| super::recorders::format_cell(v, false)))
            .chain(r.metrics.iter().map(cell))
            .chain([r.status.clone()])
            .collect();
        w.write_record(&rec).map_err(err)?;
    }
    w.flush().map_err(io(path))
}

fn summary(study: &Study, rows: &[Row], shard: Option<Shard>, wall_s: f64) -> serde_json::Value {
    let failed: Vec<serde_json::Value> = rows
        .iter()
        .filter(|r| r.status != "success")
        .take(100)
        .map(|r| serde_json::json!({ "index": r.index, "status": r.status, "message": r.message }))
        .collect();
    serde_json::json!({
        "stiction_version": env!("CARGO_PKG_VERSION"),
        "study": study.spec.study.name,
        "description": study.spec.study.description,
        "hash": study.hash,
        "base": study.spec.study.base.display().to_string(),
        "variant": study.spec.study.variant,
        "points": rows.len(),
        "grid_points": study.points.len(),
        "shard": shard.map(|s| format!("{}/{}", s.k + 1, s.n)),
        "failed": rows.iter().filter(|r| r.status != "success").count(),
        "failures": failed,
        "threads": rayon::current_num_threads(),
        "wall_s": wall_s,
        "columns": study.columns(),
    })
}

/// Evaluate the study (or one shard) and write its table, summary and (unsharded) plots.
pub fn sweep(
    study: &Study,
    out: &Path,
    shard: Option<Shard>,
    progress: bool,
) -> Result<Vec<PathBuf>, ReportError> {
    std::fs::create_dir_all(out).map_err(io(out))?;
    let started = std::time::Instant::now();
    let rows = super::recorders::with_count_bar(
        &study.spec.study.name,
        study.points.len() as u64,
        progress,
        |tick| study.run(shard, tick),
    );
    write_all(study, &rows, out, shard, started.elapsed().as_secs_f64())
}

fn write_all(
    study: &Study,
    rows: &[Row],
    out: &Path,
    shard: Option<Shard>,
    wall_s: f64,
) -> Result<Vec<PathBuf>, ReportError> {
    let stem = super::shards::stem(&study.spec.study.name, shard);
    let csv = out.join(format!("{stem}.csv"));
    write_csv(study, rows, &csv)?;
    let json = out.join(format!("{stem}.json"));
    let text = serde_json::to_string_pretty(&summary(study, rows, shard, wall_s)).unwrap_or_default();
    std::fs::write(&json, text).map_err(io(&json))?;
    let mut files = vec![csv, json];
    if study.spec.output.formats.contains(&crate::scenario::spec::DataFormat::Parquet) {
        files.push(write_parquet(study, rows, &out.join(format!("{stem}.parquet")))?);
    }
    if shard.is_none() {
        files.extend(plots(study, rows, out)?);
    }
    Ok(files)
}

/// The table as Parquet: index, axes and numeric metrics as Float64; a metric with any label,
/// and the status, as UTF-8 (the same cells as the CSV).
#[cfg(feature = "parquet")]
fn write_parquet(study: &Study, rows: &[Row], path: &Path) -> Result<PathBuf, ReportError> {
    use super::parquet_out::{write_columns, Col};
    let names = study.columns();
    let mut cols = vec![Col::F64(rows.iter().map(|r| r.index as f64).collect())];
    for k in 0..rows.first().map_or(0, |r| r.x.len()) {
        cols.push(Col::F64(rows.iter().map(|r| r.x[k]).collect()));
    }
    for k in 0..rows.first().map_or(0, |r| r.metrics.len()) {
        let nums: Option<Vec<f64>> = rows
            .iter()
            .map(|r| match &r.metrics[k] {
                Metric::Num(v) => Some(*v),
                Metric::Text(_) => None,
            })
            .collect();
        cols.push(match nums {
            Some(v) => Col::F64(v),
            None => Col::Text(rows.iter().map(|r| cell(&r.metrics[k])).collect()),
        });
    }
    cols.push(Col::Text(rows.iter().map(|r| r.status.clone()).collect()));
    write_columns(path, &names, cols).map_err(io(path))?;
    Ok(path.to_path_buf())
}

#[cfg(not(feature = "parquet"))]
fn write_parquet(_: &Study, _: &[Row], path: &Path) -> Result<PathBuf, ReportError> {
    Err(ReportError::Unsupported(format!("{}: this build has no Parquet support", path.display())))
}

/// Join the shards of `study` in `out` into exactly the unsharded table, and plot it.
pub fn merge(study: &Study, out: &Path) -> Result<Vec<PathBuf>, ReportError> {
    let refuse = |m: String| ReportError::Unsupported(m);
    let shards = super::shards::find(out, &study.spec.study.name)?;
    let n = shards.len();
    let total = study.points.len();
    let mut rows: Vec<Option<Row>> = vec![None; total];
    let na = study.spec.axis.len();
    let nm = study.spec.study.metrics.len();
    for (k, _, p) in &shards {
        let s = super::shards::summary(p, *k, n, &study.hash, "study")?;
        if s["grid_points"].as_u64() != Some(total as u64) {
            return Err(refuse(format!("{}: another grid ({} points)", p.display(), s["grid_points"])));
        }
        let mut rd = csv::Reader::from_path(p).map_err(|e| refuse(format!("{}: {e}", p.display())))?;
        let head: Vec<String> =
            rd.headers().map(|h| h.iter().map(String::from).collect()).unwrap_or_default();
        if head != study.columns() {
            return Err(refuse(format!("{}: header does not match the study", p.display())));
        }
        for rec in rd.records() {
            let rec = rec.map_err(|e| refuse(format!("{}: {e}", p.display())))?;
            let bad = || refuse(format!("{}: bad row {:?}", p.display(), rec));
            let i: usize = rec[0].parse().map_err(|_| bad())?;
            let x: Vec<f64> =
                (1..=na).map(|c| rec[c].parse::<f64>()).collect::<Result<_, _>>().map_err(|_| bad())?;
            if i >= total || x.iter().any(|v| !v.is_finite()) || x != study.points[i] {
                return Err(refuse(format!(
                    "{}: row {i} is not a point of this study's grid (axis values {x:?})",
                    p.display()
                )));
            }
            let metrics = (0..nm)
                .map(|c| {
                    let t = &rec[1 + na + c];
                    t.parse::<f64>().map_or_else(|_| Metric::Text(t.to_string()), Metric::Num)
                })
                .collect();
            let row =
                Row { index: i, x, metrics, status: rec[1 + na + nm].to_string(), message: String::new() };
            if rows[i].replace(row).is_some() {
                return Err(refuse(format!("point {i} appears twice")));
            }
        }
    }
    let rows: Vec<Row> = rows
        .into_iter()
        .enumerate()
        .map(|(i, r)| r.ok_or_else(|| refuse(format!("point {i} missing from the shards"))))
        .collect::<Result<_, _>>()?;
    write_all(study, &rows, out, None, 0.0)
}

/// Numeric values of metric `m`, or the classes of a text metric.
fn values(rows: &[Row], m: usize) -> (Vec<f64>, Vec<String>) {
    let mut classes: Vec<String> = Vec::new();
    let v = rows
        .iter()
        .map(|r| match &r.metrics[m] {
            Metric::Num(v) => *v,
            Metric::Text(t) => {
                let k = classes.iter().position(|c| c == t).unwrap_or_else(|| {
                    classes.push(t.clone());
                    classes.len() - 1
                });
                k as f64
            }
        })
        .collect();
    (v, classes)
}

/// `path [unit]` for an axis whose parameter has a unit in the base's tables.
fn axis_label(study: &Study, path: &str) -> String {
    let unit = study
        .base
        .parameters()
        .ok()
        .and_then(|ps| ps.into_iter().find(|p| p.path == path))
        .map(|p| p.spec.unit);
    match unit {
        Some(u) if !u.is_empty() && u != "-" => format!("{path} [{u}]"),
        _ => path.to_string(),
    }
}

fn plots(study: &Study, rows: &[Row], out: &Path) -> Result<Vec<PathBuf>, ReportError> {
    let mut files = Vec::new();
    let spec = &study.spec;
    let grid = spec.study.sampling == Design::Grid || spec.axis.len() == 1;
    if spec.output.plots.is_empty() || !grid || spec.axis.len() > 2 || rows.is_empty() {
        return Ok(files);
    }
    let name = &spec.study.name;
    for f in &spec.output.plots {
        if spec.axis.len() == 1 {
            let log = spec.axis[0].log;
            // one line per numeric metric, over the points where it has a value (NaN: none)
            let cols: Vec<(String, Vec<f64>, Vec<f64>)> = (0..spec.study.metrics.len())
                .filter_map(|m| {
                    let (v, classes) = values(rows, m);
                    let (xs, ys): (Vec<f64>, Vec<f64>) =
                        rows.iter().zip(&v).filter(|(_, y)| y.is_finite()).map(|(r, &y)| (r.x[0], y)).unzip();
                    classes.is_empty().then(|| (spec.study.metrics[m].clone(), xs, ys))
                })
                .collect();
            let panels: Vec<plot::Panel> = cols
                .iter()
                .map(|(label, xs, ys)| {
                    plot::Panel::new(label.clone(), vec![plot::Series { label: label.clone(), x: xs, y: ys }])
                })
                .collect();
            let xlabel = axis_label(study, &spec.axis[0].path);
            let p = out.join(format!("{name}-metrics.{}", f.ext()));
            plot::panels_with(
                &p,
                &format!("{name}: metrics over {} (points without a value left out)", spec.axis[0].path),
                &xlabel,
                &panels,
                &plot::Layout { logx: log, ..plot::Layout::default() },
            )
            .map_err(|message| ReportError::Plot { path: p.display().to_string(), message })?;
            files.push(p);
            continue;
        }
        for (m, metric) in spec.study.metrics.iter().enumerate() {
            let (v, classes) = values(rows, m);
            // a flag (every value 0 or 1) reads as two classes, not as a colour scale
            let flag = classes.is_empty() && v.iter().all(|x| !x.is_finite() || *x == 0.0 || *x == 1.0);
            let short = metric.rsplit('.').next().unwrap_or(metric);
            let classes = if flag { vec![format!("{short} = 0"), format!("{short} = 1")] } else { classes };
            let (lo, hi) = v
                .iter()
                .filter(|x| x.is_finite())
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
            let color = |x: f64| {
                if !x.is_finite() {
                    heatmap::scale(f64::NAN)
                } else if !classes.is_empty() {
                    // the classes the analyses name keep one colour everywhere (as in charts)
                    let fixed =
                        ["settled", "bounded", "diverged"].iter().position(|c| *c == classes[x as usize]);
                    let shift =
                        if classes.iter().any(|c| ["settled", "bounded", "diverged"].contains(&c.as_str())) {
                            3
                        } else {
                            0
                        };
                    fixed.map_or(CLASS_COLORS[(x as usize + shift) % CLASS_COLORS.len()], |k| CLASS_COLORS[k])
                } else if hi > lo {
                    heatmap::scale((x - lo) / (hi - lo))
                } else {
                    heatmap::scale(if x.is_finite() { 0.5 } else { f64::NAN })
                }
            };
            let legend = if classes.is_empty() && lo > hi {
                vec![("no value".into(), heatmap::scale(f64::NAN))]
            } else if classes.is_empty() {
                // the values on the colour bar; the legend names only the cells without one
                if v.iter().any(|x| !x.is_finite()) {
                    vec![("no value".into(), heatmap::scale(f64::NAN))]
                } else {
                    Vec::new()
                }
            } else {
                // the classes that occur, and the cells without one
                let mut l: Vec<(String, plotters::style::RGBColor)> = classes
                    .iter()
                    .enumerate()
                    .filter(|(k, _)| v.contains(&(*k as f64)))
                    .map(|(k, c)| (c.clone(), color(k as f64)))
                    .collect();
                if v.iter().any(|x| !x.is_finite()) {
                    l.push(("no value".into(), heatmap::scale(f64::NAN)));
                }
                l
            };
            let heat = Heat {
                title: format!("{name}: {metric}"),
                xlabel: axis_label(study, &spec.axis[0].path),
                ylabel: axis_label(study, &spec.axis[1].path),
                xs: study.axes[0].clone(),
                ys: study.axes[1].clone(),
                log: (spec.axis[0].log, spec.axis[1].log),
                cells: rows.iter().zip(&v).map(|(r, &x)| (r.x[0], r.x[1], color(x))).collect(),
                lines: Vec::new(),
                legend,
                colorbar: (classes.is_empty() && hi > lo).then(|| (lo, hi, metric.clone())),
            };
            let safe: String =
                metric.chars().map(|c| if c.is_ascii_alphanumeric() || c == '_' { c } else { '-' }).collect();
            let p = out.join(format!("{name}-{safe}.{}", f.ext()));
            heatmap::draw(&p, &heat)
                .map_err(|message| ReportError::Plot { path: p.display().to_string(), message })?;
            files.push(p);
        }
    }
    Ok(files)
}
