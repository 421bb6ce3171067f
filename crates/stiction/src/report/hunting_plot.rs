//! The describing-function figure of `[analysis.hunting]`: the loop's Nyquist curve `G(jω)`
//! and the locus `−1/N(A)` of the friction law's describing function in one complex plane,
//! their intersection (the predicted cycle) marked — the textbook picture of the harmonic
//! balance. A loop whose curve never meets the locus (a stable linear loop) shows why the
//! prediction is empty. The curves come in the result (`HuntingResult::figure`); this file only draws.

use super::{plot, ReportError};
use crate::experiment::analyses::HuntingResult;
use crate::scenario::spec::PlotFormat;
use crate::scenario::Scenario;
use std::path::{Path, PathBuf};

/// Write `<run>-describing-function.<ext>`.
pub fn write(
    sc: &Scenario,
    h: &HuntingResult,
    dir: &Path,
    plots: &[PlotFormat],
) -> Result<Vec<PathBuf>, ReportError> {
    let Some(pic) = &h.figure.curves else { return Ok(Vec::new()) };
    let (gx, gy): (Vec<f64>, Vec<f64>) = pic.g.iter().map(|g| (g.re, g.im)).unzip();
    let (lx, ly): (Vec<f64>, Vec<f64>) = pic.locus.iter().map(|g| (g.re, g.im)).unzip();
    let omegas = &pic.omegas;
    // the predicted balance: a small cross
    let s = 0.03 * pic.reach;
    let mut marks: Vec<(Vec<f64>, Vec<f64>, String)> = Vec::new();
    for (p, g) in h.predicted.iter().zip(&h.figure.balances) {
        let label = format!("balance: A = {:.4} m/s, omega = {:.4} rad/s", p.velocity_amplitude, p.omega);
        marks.push((
            vec![g.re - s, g.re + s, g.re, g.re, g.re],
            vec![g.im, g.im, g.im, g.im - s, g.im + s],
            label,
        ));
    }
    let mut series = vec![
        plot::Series {
            label: format!("G(j omega), omega = {:.3}..{:.3} rad/s", omegas[0], omegas[omegas.len() - 1]),
            x: &gx,
            y: &gy,
        },
        plot::Series { label: format!("-1/N(A) of `{}`", sc.spec.friction.model), x: &lx, y: &ly },
    ];
    series.extend(marks.iter().map(|(x, y, label)| plot::Series { label: label.clone(), x, y }));
    let panel = plot::Panel::new("Im [s/kg]", series);
    let title = match &h.reason {
        None => format!("{}: harmonic balance 1 + G(j omega) N(A) = 0", sc.label),
        Some(_) => format!("{}: no harmonic balance (the curve misses the locus)", sc.label),
    };
    let mut files = Vec::new();
    for f in plots {
        let path = dir.join(format!("{}-describing-function.{}", sc.label, f.ext()));
        plot::panels_with(
            &path,
            &title,
            "Re [s/kg]",
            std::slice::from_ref(&panel),
            &plot::Layout { height: Some(640), ..plot::Layout::default() },
        )
        .map_err(|message| ReportError::Plot { path: path.display().to_string(), message })?;
        files.push(path);
    }
    Ok(files)
}
