//! The summary figure of a file with variants that differ in one number: every scalar
//! analysis result over that number (the LuGre paper's Fig. 4, break-away force over force
//! rate, is this figure of `lugre_breakaway.toml`). Stdout and the JSON have the numbers; the
//! figure shows the trend.

use super::legend::{symbol, varying};
use super::{plot, ReportError};
use crate::experiment::RunResult;
use crate::scenario::Scenario;
use std::path::{Path, PathBuf};

/// At most this many panels (results) in one figure.
const MAX_PANELS: usize = 6;

/// Every number in `v` with its dotted key (`period.period_s`), in the value's order: the
/// scalar results of a run's analyses, for this figure and for `stiction reproduce`'s index.
pub fn scalars(prefix: &str, v: &serde_json::Value, out: &mut Vec<(String, f64)>) {
    match v {
        serde_json::Value::Object(m) => {
            for (k, x) in m {
                let p = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
                scalars(&p, x, out);
            }
        }
        serde_json::Value::Number(n) => out.push((prefix.to_string(), n.as_f64().unwrap_or(f64::NAN))),
        _ => {}
    }
}

/// A unit for an analysis result by its key, where the key says it.
fn unit_guess(key: &str, force: &str) -> &'static str {
    let last = key.rsplit('.').next().unwrap_or(key);
    if last == "t" || last.ends_with("_s") || last.starts_with("period") || last.ends_with("_time") {
        "s"
    } else if last.contains("force") {
        if force == "N" {
            "N"
        } else {
            "N*m"
        }
    } else {
        ""
    }
}

/// Write `<name>-summary.<ext>` when three or more runs differ in exactly one number and
/// have scalar analysis results; nothing otherwise.
pub fn write(
    scs: &[&Scenario],
    results: &[RunResult],
    dir: &Path,
    exts: &[&str],
) -> Result<Vec<PathBuf>, ReportError> {
    let numeric: Vec<_> =
        varying(scs).into_iter().filter(|v| v.values.iter().all(|x| x.is_some_and(f64::is_finite))).collect();
    if scs.len() < 3 || numeric.len() != 1 || exts.is_empty() {
        return Ok(Vec::new());
    }
    let vary = &numeric[0];
    let xs: Vec<f64> = vary.values.iter().map(|x| x.unwrap_or(f64::NAN)).collect();
    let per_run: Vec<Vec<(String, f64)>> = results
        .iter()
        .map(|r| {
            let mut out = Vec::new();
            if let Ok(v) = serde_json::to_value(&r.analysis) {
                scalars("", &v, &mut out);
            }
            out
        })
        .collect();
    // results every run has, with a value in at least two runs
    let keys: Vec<String> = per_run[0]
        .iter()
        .map(|(k, _)| k.clone())
        .filter(|k| {
            per_run.iter().all(|r| r.iter().any(|(q, _)| q == k))
                && per_run.iter().filter(|r| r.iter().any(|(q, v)| q == k && v.is_finite())).count() >= 2
        })
        .take(MAX_PANELS)
        .collect();
    if keys.is_empty() {
        return Ok(Vec::new());
    }
    let mut order: Vec<usize> = (0..xs.len()).collect();
    order.sort_by(|&a, &b| xs[a].total_cmp(&xs[b]));
    let x_sorted: Vec<f64> = order.iter().map(|&i| xs[i]).collect();
    let cols: Vec<Vec<f64>> = keys
        .iter()
        .map(|k| {
            order
                .iter()
                .map(|&i| per_run[i].iter().find(|(q, _)| q == k).map_or(f64::NAN, |(_, v)| *v))
                .collect()
        })
        .collect();
    let force = crate::core::units::unit_of("friction", scs[0].units);
    let panels: Vec<plot::Panel> = keys
        .iter()
        .zip(&cols)
        .map(|(k, y)| {
            let u = unit_guess(k, force);
            let label = if u.is_empty() { k.clone() } else { format!("{k} [{u}]") };
            plot::Panel::new(label.clone(), vec![plot::Series { label, x: &x_sorted, y }])
        })
        .collect();
    let key = vary.path.rsplit('.').next().unwrap_or(&vary.path);
    let xlabel = if vary.unit.is_empty() || vary.unit == "-" {
        symbol(key)
    } else {
        format!("{} [{}]", symbol(key), vary.unit)
    };
    // a logarithmic axis where the values span more than a decade and a half
    let (lo, hi) = (x_sorted[0], x_sorted[x_sorted.len() - 1]);
    let layout = plot::Layout { logx: lo > 0.0 && hi / lo > 30.0, ..plot::Layout::default() };
    let name = &scs[0].name;
    let title = format!("{name}: analysis results over {} ({} runs)", vary.path, scs.len());
    let mut files = Vec::new();
    for ext in exts {
        let path = dir.join(format!("{name}-summary.{ext}"));
        plot::panels_with(&path, &title, &xlabel, &panels, &layout)
            .map_err(|message| ReportError::Plot { path: path.display().to_string(), message })?;
        files.push(path);
    }
    Ok(files)
}
