//! Writing a fit: the JSON report, one CSV per model (time, position, velocity, measured,
//! model, residual, window), the fitted `[friction]` section or experiment, the summary table,
//! and the plots — measured vs model over time with the residual, and the overlays of every
//! model on the measurement in the force–displacement (hysteresis) and force–velocity planes.

use super::plot::{panels, panels_high, Panel, Series};
use super::{io, ReportError};
use crate::identify::{FitReport, ModelFit};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Seconds of the end of the validation window (else the fit window) shown in the overlays:
/// a few strokes read better than fifty on top of each other.
const OVERLAY_S: f64 = 8.0;

/// The summary table of every model: parameters with start, fit, SE, 95 % CI and unit; the
/// goodness on both windows; the verdict in words.
pub fn table(rep: &FitReport) -> String {
    let mut s = String::new();
    let d = &rep.data;
    let _ = writeln!(
        s,
        "{} ({} mode): {} rows read, {} kept, velocity {}",
        rep.name, rep.mode, d.rows_read, d.rows_kept, d.velocity_from
    );
    for m in &rep.models {
        let o = &m.optimiser;
        let _ = writeln!(
            s,
            "\n{} [{}]: {} ({} iterations, {} of {} jumps taken, {} evaluations, {} failed, stop: {}, {:.2} s)",
            m.label,
            m.model,
            m.status,
            o.iterations,
            o.jumps_taken,
            o.jumps_tried,
            o.evaluations,
            o.failed_evaluations,
            o.stop,
            o.wall_s
        );
        for n in &m.notes {
            let _ = writeln!(s, "  note: {n}");
        }
        for (why, n) in &o.failures {
            let _ = writeln!(s, "  failed evaluations: {n} × {why}");
        }
        let _ = writeln!(
            s,
            "  {:<22} {:>12} {:>13} {:>11} {:>27} {:>11}  unit",
            "parameter", "start", "fit", "SE", "95 % CI", "SE (N-W)"
        );
        for p in &m.parameters {
            let _ = writeln!(
                s,
                "  {:<22} {:>12.5e} {:>13.6e} {:>11.3e} [{:>12.5e}, {:>12.5e}] {:>11.3e}  {}{}",
                p.path,
                p.start,
                p.value,
                p.se,
                p.ci95[0],
                p.ci95[1],
                p.se_hac,
                p.unit,
                if p.at_bound { "  (at bound)" } else { "" }
            );
        }
        let g = &m.fit;
        let _ = write!(s, "  fit window: RMS {:.4e}, R² {:.5}, NRMSE {:.4}", g.rms, g.r2, g.nrmse);
        if let Some(v) = &m.validation {
            let _ = write!(s, "; validation: RMS {:.4e}, R² {:.5}, NRMSE {:.4}", v.rms, v.r2, v.nrmse);
        }
        let _ = writeln!(s, "; condition number {:.3e}", m.statistics.condition);
        let d = &m.verdict.diagnostics;
        if let (Some(f), Some(q)) = (d.noise_floor, d.residual_over_floor) {
            let _ = write!(s, "  noise floor (model-free) {:.4e}: residual {q:.2} x the floor", f.sigma);
            if let Some(w) = &d.whiteness {
                let _ = write!(
                    s,
                    "; residual correlation time {:.1} samples, Ljung-Box p {:.2e}",
                    w.tau, w.p_value
                );
            }
            let _ = writeln!(s);
        }
        for w in &m.verdict.words {
            let _ = writeln!(s, "  - {w}");
        }
    }
    s
}

/// Write everything into `out`; returns the files written.
pub fn write(rep: &FitReport, out: &Path, plots: bool) -> Result<Vec<PathBuf>, ReportError> {
    std::fs::create_dir_all(out).map_err(io(out))?;
    let mut files = Vec::new();
    let json = out.join(format!("{}.fit.json", rep.name));
    let text = serde_json::to_string_pretty(rep).map_err(|e| ReportError::Unsupported(e.to_string()))?;
    std::fs::write(&json, text).map_err(io(&json))?;
    files.push(json);
    for m in &rep.models {
        let stem = format!("{}_{}", rep.name, m.label);
        let csv = out.join(format!("{stem}.csv"));
        std::fs::write(&csv, series_csv(rep, m)).map_err(io(&csv))?;
        files.push(csv);
        let toml_path = out.join(format!("{stem}.fitted.toml"));
        let motion = format!("{stem}_motion.csv");
        let rerun = matches!(rep.mode, "prescribed" | "lugre_recipe") && m.series.t.len() >= 2;
        std::fs::write(&toml_path, fitted_text(rep, m, rerun.then_some(motion.as_str())))
            .map_err(io(&toml_path))?;
        files.push(toml_path);
        if rerun {
            let p = out.join(&motion);
            let mut text = format!("t [s],v [{}]\n", rep.data.units.get("v").map_or("m/s", String::as_str));
            for (t, v) in m.series.t.iter().zip(&m.series.v) {
                let _ = writeln!(text, "{t},{v}");
            }
            std::fs::write(&p, text).map_err(io(&p))?;
            files.push(p);
        }
        if plots {
            files.push(time_plot(rep, m, &out.join(format!("{stem}.png")))?);
        }
    }
    if plots && rep.models.iter().any(|m| !m.series.x.is_empty()) {
        files.push(overlay(rep, &out.join(format!("{}_hysteresis.png", rep.name)), true)?);
    }
    if plots && rep.models.iter().any(|m| !m.series.v.is_empty()) {
        files.push(overlay(rep, &out.join(format!("{}_force_velocity.png", rep.name)), false)?);
    }
    Ok(files)
}

fn series_csv(rep: &FitReport, m: &ModelFit) -> String {
    let s = &m.series;
    let u = |r: &str| rep.data.units.get(r).map_or("", String::as_str);
    let y = u(&rep.data.signal);
    let mut out = format!(
        "t [{}],x [{}],v [{}],measured [{y}],model [{y}],residual [{y}],window\n",
        u("t"),
        u("x"),
        u("v")
    );
    for i in 0..s.t.len() {
        let w = if s.fit.contains(&i) {
            "fit"
        } else if s.validation.as_ref().is_some_and(|v| v.contains(&i)) {
            "validation"
        } else {
            "between"
        };
        let opt = |c: &[f64]| c.get(i).map_or(String::new(), |v| v.to_string());
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{w}",
            s.t[i],
            opt(&s.x),
            opt(&s.v),
            s.measured[i],
            s.model[i],
            s.model[i] - s.measured[i]
        );
    }
    out
}

/// The fitted model as a file, headed by where it came from: for prescribed motion a whole
/// kinematic experiment that re-runs the fitted model on the measured velocity (`motion`, the
/// CSV written beside it); for simulation the fitted experiment; else the `[friction]` section.
fn fitted_text(rep: &FitReport, m: &ModelFit, motion: Option<&str>) -> String {
    let mut head = format!(
        "# Fitted by `stiction fit` ({}, model `{}`, {} mode) to {}\n# fit-window NRMSE {:.4}",
        rep.name, m.label, rep.mode, rep.data.file, m.fit.nrmse
    );
    if let Some(v) = &m.validation {
        let _ = write!(head, ", validation NRMSE {:.4}", v.nrmse);
    }
    let _ = writeln!(head, "; verdict: {}", m.status);
    let mut doc = toml::Table::new();
    if rep.mode == "simulation" {
        doc = m.fitted.clone();
    } else if let Some(file) = motion {
        let s = &m.series;
        let _ = writeln!(
            head,
            "# Re-runs the fitted model on the measured velocity ({file}, t = {} to {} s); the\n\
             # internal states start at zero at t0 (the fit started them `warmup` s earlier).",
            s.t[0],
            s.t[s.t.len() - 1]
        );
        let table = |pairs: Vec<(&str, toml::Value)>| {
            toml::Value::Table(pairs.into_iter().map(|(k, v)| (k.to_string(), v)).collect())
        };
        let dt = (s.t[s.t.len() - 1] - s.t[0]) / (s.t.len() - 1) as f64;
        doc.insert(
            "experiment".into(),
            table(vec![
                ("name", format!("{}_{}_fitted", rep.name, m.label).into()),
                (
                    "description",
                    format!("{} fitted to {}, re-run on the measured motion", m.label, rep.data.file).into(),
                ),
                ("t0", s.t[0].into()),
                ("t_end", s.t[s.t.len() - 1].into()),
            ]),
        );
        doc.insert("plant".into(), table(vec![("type", "kinematic".into())]));
        doc.insert("friction".into(), toml::Value::Table(m.fitted.clone()));
        doc.insert(
            "input".into(),
            table(vec![
                ("type", "data".into()),
                ("file", file.into()),
                ("t", "t".into()),
                ("column", "v".into()),
            ]),
        );
        doc.insert("initial".into(), table(vec![("x", s.x.first().copied().unwrap_or(0.0).into())]));
        doc.insert("output".into(), table(vec![("interval", dt.into())]));
    } else {
        doc.insert("friction".into(), toml::Value::Table(m.fitted.clone()));
    }
    head + "\n" + &toml::to_string(&doc).unwrap_or_default()
}

/// The axis name of a data role.
fn label_of(role: &str) -> &str {
    match role {
        "f" => "friction force F",
        "x" => "position x",
        "v" => "velocity v",
        "u" => "input u",
        other => other,
    }
}

fn unit_of(rep: &FitReport) -> &'static str {
    match rep.data.signal.as_str() {
        "f" | "u" | "normal" => "N",
        "x" => "m",
        "v" => "m/s",
        _ => "-",
    }
}

fn time_plot(rep: &FitReport, m: &ModelFit, path: &Path) -> Result<PathBuf, ReportError> {
    let s = &m.series;
    let res: Vec<f64> = s.model.iter().zip(&s.measured).map(|(a, b)| a - b).collect();
    let unit = unit_of(rep);
    let sig = &rep.data.signal;
    let title = format!(
        "{}: {} fit NRMSE {:.4}{}",
        rep.name,
        m.label,
        m.fit.nrmse,
        m.validation.as_ref().map_or(String::new(), |v| format!(", validation {:.4}", v.nrmse))
    );
    // the start of the held-out window as a vertical line across the measurement's range
    let (lo, hi) =
        s.measured.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    let split_t: Vec<f64> = s.validation.as_ref().map(|w| vec![s.t[w.start]; 2]).unwrap_or_default();
    let split_y = [lo, hi];
    let mut top = vec![
        Series { label: "measured".into(), x: &s.t, y: &s.measured },
        Series { label: format!("{} (fitted)", m.label), x: &s.t, y: &s.model },
    ];
    if !split_t.is_empty() {
        top.push(Series { label: format!("validation from t = {} s", split_t[0]), x: &split_t, y: &split_y });
    }
    let p = [
        Panel::new(format!("{} [{unit}]", label_of(sig)), top),
        Panel::new(
            format!("residual [{unit}]"),
            vec![Series { label: "model − measured".into(), x: &s.t, y: &res }],
        ),
    ];
    panels(path, &title, "t [s]", &p)
        .map_err(|message| ReportError::Plot { path: path.display().to_string(), message })?;
    Ok(path.to_path_buf())
}

/// Every model over the measurement in the force–displacement (`by_x`) or force–velocity
/// plane, over the last [`OVERLAY_S`] seconds shown.
fn overlay(rep: &FitReport, path: &Path, by_x: bool) -> Result<PathBuf, ReportError> {
    let first = &rep.models[0].series;
    let end = first.validation.clone().unwrap_or(first.fit.clone()).end;
    let t_end = first.t[end - 1];
    let lo = first.t.partition_point(|&t| t < t_end - OVERLAY_S);
    let scaled: Vec<Vec<f64>> = rep
        .models
        .iter()
        .map(|m| {
            let c = if by_x { &m.series.x } else { &m.series.v };
            c.get(lo..end).unwrap_or(&[]).iter().map(|v| v * 1e3).collect()
        })
        .collect();
    let sig = &rep.data.signal;
    let unit = unit_of(rep);
    let mut series = vec![Series { label: "measured".into(), x: &scaled[0], y: &first.measured[lo..end] }];
    for (m, xs) in rep.models.iter().zip(&scaled) {
        if xs.len() == end - lo {
            series.push(Series { label: m.label.clone(), x: xs, y: &m.series.model[lo..end] });
        }
    }
    let (xlabel, what) = if by_x { ("x [mm]", "hysteresis") } else { ("v [mm/s]", "force-velocity") };
    let title =
        format!("{}: {what}, last {OVERLAY_S} s (t {:.0}-{:.0} s)", rep.name, t_end - OVERLAY_S, t_end);
    let p = [Panel::new(format!("{} [{unit}]", label_of(sig)), series)];
    panels_high(path, &title, xlabel, &p, 640)
        .map_err(|message| ReportError::Plot { path: path.display().to_string(), message })?;
    Ok(path.to_path_buf())
}

/// Run `fit` with a spinner on stderr (when `progress`): model, iteration, cost, step.
pub fn run_with_progress(
    fit: &crate::identify::Fit,
    progress: bool,
) -> Result<FitReport, crate::scenario::SpecError> {
    let bar = progress.then(|| {
        let b = indicatif::ProgressBar::new_spinner();
        b.set_style(
            indicatif::ProgressStyle::with_template("{spinner} {elapsed_precise} {msg}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_spinner()),
        );
        b
    });
    let rep = fit.run(&mut |label, p| {
        if let Some(b) = &bar {
            b.set_message(format!(
                "{label}: iteration {}, cost {:.6e}, step {:.3e}, lambda {:.1e}",
                p.iteration, p.cost, p.step, p.lambda
            ));
            b.tick();
        }
    });
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    rep
}
