//! The figure of the rest errors of a run under feedback control to a constant reference
//! (`[analysis.stuck]`): `|e_k| = |x_k − r|` of each rest on a logarithmic axis, and the ratio
//! `e_{k+1}/e_k`. PID with Coulomb friction sticks infinitely often with a constant ratio
//! (Ruderman 2022): on the log axis the rests lie on a straight line.

use super::{plot, units, ReportError};
use crate::experiment::analyses::StuckResult;
use crate::scenario::spec::PlotFormat;
use crate::scenario::Scenario;
use std::path::{Path, PathBuf};

/// Write `<run>-rest-errors.<ext>` when the run rested at least three times with a nonzero
/// error; nothing otherwise.
pub fn write(
    sc: &Scenario,
    st: &StuckResult,
    dir: &Path,
    plots: &[PlotFormat],
) -> Result<Vec<PathBuf>, ReportError> {
    let e = &st.rest_errors;
    if e.iter().filter(|x| **x != 0.0 && x.is_finite()).count() < 3 {
        return Ok(Vec::new());
    }
    let k: Vec<f64> = (1..=e.len()).map(|k| k as f64).collect();
    let abs: Vec<f64> = e.iter().map(|x| x.abs()).collect();
    let ratio = &st.rest_error_ratios;
    let pos = units::unit_of("x", sc.units);
    let panels = [
        plot::Panel {
            logy: true,
            ..plot::Panel::new(
                format!("|x_k - r| [{pos}]"),
                vec![plot::Series { label: "rest error".into(), x: &k, y: &abs }],
            )
        },
        plot::Panel::new(
            "e_k+1 / e_k [-]",
            vec![plot::Series { label: "ratio of successive rests".into(), x: &k[..ratio.len()], y: ratio }],
        ),
    ];
    let title = format!("{}: rest errors (constant ratio: a straight line on the log axis)", sc.label);
    let mut files = Vec::new();
    for p in plots {
        let path = dir.join(format!("{}-rest-errors.{}", sc.label, p.ext()));
        plot::panels_with(&path, &title, "rest k [-]", &panels, &plot::Layout::default())
            .map_err(|message| ReportError::Plot { path: path.display().to_string(), message })?;
        files.push(path);
    }
    Ok(files)
}
