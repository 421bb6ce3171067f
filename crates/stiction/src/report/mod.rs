//! Running experiment files to files: CSV/Parquet data streamed to disk, a JSON summary,
//! PNG/SVG plots. The numerics live below; this layer only writes what they return.

mod cells;
pub mod chart;
mod chart_table;
mod csv_out;
mod execute;
pub mod fit;
mod font;
mod frf_out;
pub(crate) mod heatmap;
mod hunting_plot;
pub(crate) mod legend;
#[cfg(feature = "parquet")]
pub mod parquet_out;
mod pixel_path;
pub(crate) mod plot;
mod png_out;
pub mod recorders;
pub mod replot;
pub mod reproduce;
mod rest_errors;
mod shards;
mod stroke;
pub mod study;
mod study_table;
mod summary_plot;
pub use execute::execute;
pub use summary_plot::scalars;
pub(crate) mod ticks;
pub use crate::core::units;

use crate::scenario::spec::{DataFormat, PanelColumns, PlotFormat, PlotSpec};
use crate::scenario::Scenario;
use recorders::PlotBuffer;
use std::path::{Path, PathBuf};

/// How to run and where to write.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Output folder.
    pub out_dir: PathBuf,
    /// Data formats overriding the file's `output.formats`.
    pub formats: Option<Vec<DataFormat>>,
    /// Plot formats overriding the file's `output.plots`.
    pub plots: Option<Vec<PlotFormat>>,
    /// Progress of long runs: a bar on a terminal, lines in a log, or nothing.
    pub progress: recorders::ProgressMode,
}

/// A failure writing results (the numerics themselves report through `Status`).
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// File system trouble.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// Plotting trouble.
    #[error("plot {path}: {message}")]
    Plot {
        /// The file.
        path: String,
        /// What went wrong.
        message: String,
    },
    /// A format this build cannot write.
    #[error("{0}")]
    Unsupported(String),
}

pub(crate) fn io(path: &Path) -> impl FnOnce(std::io::Error) -> ReportError + '_ {
    move |source| ReportError::Io { path: path.display().to_string(), source }
}

/// One figure, built and not yet drawn: its file, title, x label, panels and layout.
type PlotJob<'a> = (PathBuf, String, String, Vec<plot::Panel<'a>>, plot::Layout);

/// The figures of a run (or an overlay of several runs' buffers), built (what to draw from
/// `sc` and the buffers) but not drawn: what [`render`] needs holds no reference into the
/// scenario.
fn plot_jobs<'a>(
    sc: &Scenario,
    bufs: &[(&str, &'a PlotBuffer)],
    dir: &Path,
    ext: &str,
    suffix: &str,
) -> Vec<PlotJob<'a>> {
    let b0 = bufs[0].1;
    let specs: Vec<PlotSpec> = if sc.output.plot.is_empty() {
        let states: Vec<String> =
            b0.names.iter().skip(1).take_while(|n| n.as_str() != "u").cloned().collect();
        let mut y: Vec<String> = states.iter().filter(|n| !n.contains("mode")).take(3).cloned().collect();
        if b0.column("friction").is_some() {
            y.push("friction".into());
        }
        // phase portrait of a plant (position, velocity); friction vs velocity (hysteresis)
        // for a kinematic drive, whose velocity is an output
        let (phase_x, phase_y) = match states.get(1) {
            Some(v) if v == "v" || v == "w" => (states[0].clone(), v.clone()),
            _ => ("v".to_string(), "friction".to_string()),
        };
        let plot = |name: &str, x: String, y: Vec<String>| PlotSpec {
            name: name.into(),
            x,
            y: y.into_iter().map(PanelColumns::One).collect(),
            ylim: Default::default(),
            logy: Vec::new(),
            logx: false,
        };
        vec![plot("timeseries", "t".into(), y), plot("phase", phase_x, vec![phase_y])]
    } else {
        sc.output.plot.clone()
    };
    let mut jobs = Vec::new();
    for spec in &specs {
        let (name, x) = (&spec.name, &spec.x);
        let base = if suffix.is_empty() { sc.label.clone() } else { sc.name.clone() };
        let path = dir.join(format!("{base}-{name}{suffix}.{ext}"));
        let panels: Vec<plot::Panel> = spec
            .y
            .iter()
            .map(|cols| {
                let cols = cols.columns();
                let first = &cols[0];
                let mut series: Vec<plot::Series> = Vec::new();
                for c in cols {
                    let of_runs: Vec<plot::Series> = bufs
                        .iter()
                        .filter_map(|(label, b)| {
                            let label = match (bufs.len(), cols.len()) {
                                (_, 1) => label.to_string(),
                                (1, _) => c.clone(),
                                _ => format!("{label}: {c}"),
                            };
                            Some(plot::Series { label, x: b.column(x)?, y: b.column(c)? })
                        })
                        .collect();
                    // a column of an overlay that every run shares (the reference) is drawn once
                    if cols.len() > 1
                        && of_runs.len() > 1
                        && of_runs.iter().all(|s| plot::same_curve(s, &of_runs[0]))
                    {
                        series.push(plot::Series { label: c.clone(), ..of_runs.into_iter().next().unwrap() });
                    } else {
                        series.extend(of_runs);
                    }
                }
                // overlaid columns of one unit share it: `x, r [m]`
                let unit = units::unit_of(first, sc.units);
                let ylabel = if cols.iter().all(|c| units::unit_of(c, sc.units) == unit) {
                    format!("{} [{unit}]", cols.join(", "))
                } else {
                    cols.iter().map(|c| units::label(c, sc.units)).collect::<Vec<_>>().join(", ")
                };
                plot::Panel {
                    ylabel,
                    logy: spec.logy.contains(first),
                    ylim: spec.ylim.get(first).map(|[lo, hi]| (*lo, *hi)),
                    series,
                }
            })
            .collect();
        let title = if sc.description.is_empty() {
            sc.name.clone()
        } else {
            format!("{}: {}", sc.name, first_sentence(&sc.description))
        };
        // an x-y plot of one panel (a loop, a portrait) reads better nearly square
        let layout = plot::Layout { height: (x != "t" && panels.len() == 1).then_some(640), logx: spec.logx };
        jobs.push((path, title, units::label(x, sc.units), panels, layout));
    }
    jobs
}

/// Draw built figures, in parallel (rendering and PNG encoding are most of the time of a
/// short run).
fn render(jobs: Vec<PlotJob<'_>>) -> Result<Vec<PathBuf>, ReportError> {
    use rayon::prelude::*;
    jobs.into_par_iter()
        .map(|(path, title, xlabel, panels, layout)| {
            plot::panels_with(&path, &title, &xlabel, &panels, &layout)
                .map_err(|message| ReportError::Plot { path: path.display().to_string(), message })?;
            Ok(path)
        })
        .collect()
}

/// The description shortened to a title (at most 100 characters, cut at a word).
fn first_sentence(s: &str) -> &str {
    if s.chars().count() <= 100 {
        return s;
    }
    let cut = s.char_indices().nth(100).map_or(s.len(), |(i, _)| i);
    s[..cut].rsplit_once(' ').map_or(&s[..cut], |(a, _)| a)
}
