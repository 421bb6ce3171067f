//! Writing studies (the sweep itself is `Study::run`): `<name>.csv` (or one shard's file), a
//! JSON summary carrying the study's hash, the merge of shards — refused for shards of another
//! study, base, grid or with non-finite axis values — and plots: a line plot of every numeric
//! metric over one axis, a heat map of every metric over two (classes as categories).

use super::heatmap::{self, Heat, CLASS_COLORS};
use super::study_table::{csv_to_parquet, Kept, StudyOut};
use super::{io, plot, ReportError};
use crate::analysis::sweep::Shard;
use crate::experiment::study::{Design, Metric, Row, Study};
use std::path::{Path, PathBuf};

fn summary(study: &Study, kept: &Kept, shard: Option<Shard>, wall_s: f64) -> serde_json::Value {
    serde_json::json!({
        "stiction_version": env!("CARGO_PKG_VERSION"),
        "study": study.spec.study.name,
        "description": study.spec.study.description,
        "hash": study.hash,
        "base": study.spec.study.base.display().to_string(),
        "variant": study.spec.study.variant,
        "points": kept.rows,
        "grid_points": study.points.len(),
        "shard": shard.map(|s| format!("{}/{}", s.k + 1, s.n)),
        "failed": kept.failed,
        "failures": kept.failures,
        "threads": rayon::current_num_threads(),
        "wall_s": wall_s,
        "columns": study.columns(),
        "units": study.units,
    })
}

/// Whether plots will be drawn for this output (unsharded, a grid or one axis, ≤ 2 axes).
fn plotted(study: &Study, shard: Option<Shard>) -> bool {
    let spec = &study.spec;
    let grid = spec.study.sampling == Design::Grid || spec.axis.len() == 1;
    shard.is_none() && !spec.output.plots.is_empty() && grid && spec.axis.len() <= 2
}

/// Evaluate the study (or one shard) and write its table, summary and (unsharded) plots.
/// Rows stream to the CSV chunk by chunk (bounded memory).
pub fn sweep(
    study: &Study,
    out: &Path,
    shard: Option<Shard>,
    progress: bool,
) -> Result<Vec<PathBuf>, ReportError> {
    std::fs::create_dir_all(out).map_err(io(out))?;
    let started = std::time::Instant::now();
    let stem = super::shards::stem(&study.spec.study.name, shard);
    let mut t = StudyOut::create(study, &out.join(format!("{stem}.csv")), plotted(study, shard))?;
    super::recorders::with_count_bar(&study.spec.study.name, study.points.len() as u64, progress, |tick| {
        study.run_chunked(shard, Study::default_chunk(), tick, |rows| rows.iter().try_for_each(|r| t.push(r)))
    })?;
    finish(study, t, out, shard, started.elapsed().as_secs_f64())
}

/// Close the table, write the summary, the Parquet table and the plots.
fn finish(
    study: &Study,
    t: StudyOut,
    out: &Path,
    shard: Option<Shard>,
    wall_s: f64,
) -> Result<Vec<PathBuf>, ReportError> {
    let (csv, kept) = t.finish()?;
    let stem = super::shards::stem(&study.spec.study.name, shard);
    let json = out.join(format!("{stem}.json"));
    let text = serde_json::to_string_pretty(&summary(study, &kept, shard, wall_s)).unwrap_or_default();
    std::fs::write(&json, text).map_err(io(&json))?;
    let mut files = vec![csv.clone(), json];
    if study.spec.output.formats.contains(&crate::scenario::spec::DataFormat::Parquet) {
        files.push(csv_to_parquet(study, &csv, &out.join(format!("{stem}.parquet")))?);
    }
    if plotted(study, shard) && kept.rows > 0 {
        files.extend(plots(study, &kept, out)?);
    }
    Ok(files)
}

/// Join the shards of `study` in `out` into exactly the unsharded table, and plot it. The
/// shards are read in lockstep (point `i` is in shard `i mod n`), so memory stays bounded.
pub fn merge(study: &Study, out: &Path) -> Result<Vec<PathBuf>, ReportError> {
    let refuse = |m: String| ReportError::Unsupported(m);
    let mut shards = super::shards::find(out, &study.spec.study.name)?;
    shards.sort_by_key(|s| s.0);
    let total = study.points.len();
    let na = study.spec.axis.len();
    let nm = study.spec.study.metrics.len();
    let mut readers = Vec::with_capacity(shards.len());
    for (k, n, p) in &shards {
        let s = super::shards::summary(p, *k, *n, &study.hash, "study")?;
        if s["grid_points"].as_u64() != Some(total as u64) {
            return Err(refuse(format!("{}: another grid ({} points)", p.display(), s["grid_points"])));
        }
        let mut rd = csv::Reader::from_path(p).map_err(|e| refuse(format!("{}: {e}", p.display())))?;
        let head: Vec<String> =
            rd.headers().map(|h| h.iter().map(String::from).collect()).unwrap_or_default();
        if head != study.header() {
            return Err(refuse(format!("{}: header does not match the study", p.display())));
        }
        readers.push((p.clone(), rd.into_records()));
    }
    let mut t =
        StudyOut::create(study, &out.join(format!("{}.csv", study.spec.study.name)), plotted(study, None))?;
    let n = readers.len();
    for i in 0..total {
        let (p, records) = &mut readers[i % n];
        let rec = records
            .next()
            .ok_or_else(|| refuse(format!("point {i} missing from the shards ({} ends early)", p.display())))?
            .map_err(|e| refuse(format!("{}: {e}", p.display())))?;
        let bad = || refuse(format!("{}: bad row {:?}", p.display(), rec));
        let index: usize = rec[0].parse().map_err(|_| bad())?;
        let x: Vec<f64> =
            (1..=na).map(|c| rec[c].parse::<f64>()).collect::<Result<_, _>>().map_err(|_| bad())?;
        if index != i || x.iter().any(|v| !v.is_finite()) || x != study.points[i] {
            return Err(refuse(format!(
                "{}: row {index} is not a point of this study's grid (point {i} expected here; axis values {x:?})",
                p.display()
            )));
        }
        let metrics = (0..nm)
            .map(|c| {
                let t = &rec[1 + na + c];
                t.parse::<f64>().map_or_else(|_| Metric::Text(t.to_string()), Metric::Num)
            })
            .collect();
        t.push(&Row { index, x, metrics, status: rec[1 + na + nm].to_string(), message: String::new() })?;
    }
    if let Some((p, _)) = readers.iter_mut().find_map(|(p, r)| r.next().map(|_| (p.clone(), ()))) {
        return Err(refuse(format!("{}: rows beyond this study's points", p.display())));
    }
    finish(study, t, out, None, 0.0)
}

/// Numeric values of metric `m`, or the classes of a text metric.
fn values(kept: &Kept, m: usize) -> (&[f64], Vec<String>) {
    (&kept.values[m], kept.classes[m].clone())
}

/// `path [unit]` for axis `k`, by the unit its CSV column carries (none for a
/// dimensionless or unknown one).
fn axis_label(study: &Study, k: usize) -> String {
    let path = &study.spec.axis[k].path;
    match study.units[1 + k].as_str() {
        "" | "-" => path.clone(),
        u => format!("{path} [{u}]"),
    }
}

/// The plots of a whole study (rows in point order).
fn plots(study: &Study, kept: &Kept, out: &Path) -> Result<Vec<PathBuf>, ReportError> {
    let mut files = Vec::new();
    let spec = &study.spec;
    let name = &spec.study.name;
    for f in &spec.output.plots {
        if spec.axis.len() == 1 {
            let log = spec.axis[0].log;
            // one line per numeric metric, over the points where it has a value (NaN: none)
            let cols: Vec<(String, Vec<f64>, Vec<f64>)> = (0..spec.study.metrics.len())
                .filter_map(|m| {
                    let (v, classes) = values(kept, m);
                    let (xs, ys): (Vec<f64>, Vec<f64>) = study
                        .points
                        .iter()
                        .zip(v)
                        .filter(|(_, y)| y.is_finite())
                        .map(|(p, &y)| (p[0], y))
                        .unzip();
                    classes.is_empty().then(|| (spec.study.metrics[m].clone(), xs, ys))
                })
                .collect();
            let panels: Vec<plot::Panel> = cols
                .iter()
                .map(|(label, xs, ys)| {
                    plot::Panel::new(label.clone(), vec![plot::Series { label: label.clone(), x: xs, y: ys }])
                })
                .collect();
            let xlabel = axis_label(study, 0);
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
            let (v, classes) = values(kept, m);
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
                xlabel: axis_label(study, 0),
                ylabel: axis_label(study, 1),
                xs: study.axes[0].clone(),
                ys: study.axes[1].clone(),
                log: (spec.axis[0].log, spec.axis[1].log),
                cells: study.points.iter().zip(v).map(|(p, &x)| (p[0], p[1], color(x))).collect(),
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
