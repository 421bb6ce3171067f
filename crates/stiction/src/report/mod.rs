//! Running experiment files to files: CSV/Parquet data streamed to disk, a JSON summary,
//! PNG/SVG plots. The numerics live below; this layer only writes what they return.

pub mod chart;
mod chart_table;
mod csv_out;
pub mod fit;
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
pub use summary_plot::scalars;
pub(crate) mod ticks;
pub use crate::core::units;

use crate::experiment::analyses::{FrfResult, StuckResult};
use crate::experiment::{Run, RunResult};
use crate::scenario::spec::{DataFormat, PanelColumns, PlotFormat, PlotSpec};
use crate::scenario::Scenario;
use recorders::{CsvRecorder, PlotBuffer, Progress, Tee};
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

/// Run every run and write its outputs into `o.out_dir`: data streamed while it runs, then
/// the plots and the JSON summary (the serialisation of its [`RunResult`]). The runs of a file
/// (base and variants) are independent and write files of their own: they run in parallel, and
/// the results keep the runs' order (the first failing run's error is returned).
pub fn execute(runs: &mut [Run], o: &RunOptions) -> Result<Vec<RunResult>, ReportError> {
    use rayon::prelude::*;
    std::fs::create_dir_all(&o.out_dir).map_err(io(&o.out_dir))?;
    // one terminal area for the bars of runs in flight together
    let bars = indicatif::MultiProgress::with_draw_target(indicatif::ProgressDrawTarget::hidden());
    let done: Vec<Result<RunDone, ReportError>> =
        runs.par_iter_mut().map(|run| execute_one(run, o, &bars)).collect();
    let mut out: Vec<RunResult> = Vec::new();
    let mut buffers = Vec::new();
    for d in done {
        let (result, buf, plots) = d?;
        out.push(result);
        buffers.push((buf, plots));
    }
    // Overlay of all runs of a file with variants, labelled by what differs between them.
    let scs: Vec<&Scenario> = runs.iter().map(|r| &r.scenario).collect();
    let labels = legend::labels(&scs);
    let with_frf: Vec<(&str, &FrfResult)> = out
        .iter()
        .zip(&labels)
        .filter_map(|(r, l)| Some((l.as_str(), r.analysis.get::<FrfResult>()?)))
        .collect();
    let name = runs[0].scenario.name.clone();
    let mut written: Vec<PathBuf> = Vec::new();
    if with_frf.len() > 1 {
        for f in &buffers[0].1 {
            let p = o.out_dir.join(format!("{name}-bode-compare.{}", f.ext()));
            frf_out::bode(&p, &name, &with_frf)?;
            written.push(p);
        }
    }
    if runs.len() > 1 {
        let all: Vec<(&str, &PlotBuffer)> =
            buffers.iter().zip(&labels).map(|((b, _), l)| (l.as_str(), b)).collect();
        for f in &buffers[0].1 {
            written.extend(draw_plots(&runs[0].scenario, &all, &o.out_dir, f.ext(), "-compare")?);
        }
        let exts: Vec<&str> = buffers[0].1.iter().map(|f| f.ext()).collect();
        written.extend(summary_plot::write(&scs, &out, &o.out_dir, &exts)?);
    }
    if !written.is_empty() {
        // the first run's summary lists the files of the whole set too: written again
        out[0].files.extend(written.iter().map(|p| p.display().to_string()));
        let json = o.out_dir.join(format!("{}.json", runs[0].scenario.label));
        if out[0].files.iter().any(|f| Path::new(f) == json) {
            std::fs::write(&json, out[0].to_json()).map_err(io(&json))?;
        }
    }
    Ok(out)
}

/// What one run of [`execute`] leaves for the set's overlays: its result, its plot buffer
/// and its figure formats.
type RunDone = (RunResult, PlotBuffer, Vec<PlotFormat>);

/// One run of [`execute`]: its data, analyses, plots and JSON summary, and the plot buffer
/// for the overlays of the whole set.
fn execute_one(
    run: &mut Run,
    o: &RunOptions,
    bars: &indicatif::MultiProgress,
) -> Result<RunDone, ReportError> {
    let sc = &run.scenario;
    let formats = o.formats.clone().unwrap_or_else(|| sc.output.formats.clone());
    let plots = o.plots.clone().unwrap_or_else(|| sc.output.plots.clone());
    let mut files = Vec::new();
    let csv_path = o.out_dir.join(format!("{}.csv", sc.label));
    let mut csv = if formats.contains(&DataFormat::Csv) {
        let f = std::fs::File::create(&csv_path).map_err(io(&csv_path))?;
        Some(CsvRecorder::new(std::io::BufWriter::new(f), sc.units))
    } else {
        None
    };
    #[cfg(feature = "parquet")]
    let pq_path = o.out_dir.join(format!("{}.parquet", sc.label));
    #[cfg(feature = "parquet")]
    let mut pq = if formats.contains(&DataFormat::Parquet) {
        Some(parquet_out::ParquetRecorder::create(&pq_path, sc.units).map_err(io(&pq_path))?)
    } else {
        None
    };
    #[cfg(not(feature = "parquet"))]
    if formats.contains(&DataFormat::Parquet) {
        return Err(ReportError::Unsupported(
            "this build has no Parquet support: rebuild with `--features parquet`".into(),
        ));
    }
    // 4000 time slots: four per pixel column of a 1000-px figure
    let mut buf = PlotBuffer::new(sc.output.t_start.unwrap_or(sc.t0).max(sc.t0), sc.t_end, 4000);
    let mut progress = Progress::new(&sc.label, sc.t0, sc.t_end, o.progress, bars);
    let simulated = {
        // the plot buffer only where there are plots to draw
        let mut sinks: Vec<&mut dyn crate::sim::Recorder> = Vec::new();
        if !plots.is_empty() {
            sinks.push(&mut buf);
        }
        sinks.push(&mut progress);
        if let Some(c) = csv.as_mut() {
            sinks.push(c);
        }
        #[cfg(feature = "parquet")]
        if let Some(p) = pq.as_mut() {
            sinks.push(p);
        }
        run.simulate(&mut Tee(sinks))
    };
    progress.finish();
    buf.finish();
    let sc = &run.scenario;
    // The run's figures are drawn while the analyses run (a limit cycle's shooting or an FRF
    // takes as long as the figures): they need only the buffer, and the CSV's writer thread
    // drains its last chunks meanwhile too. A rayon task, not a thread of its own: this runs
    // on a rayon worker, and a worker blocked on a plain join while the figures waited for
    // the pool deadlocked it; at the end of the scope this thread works on pool tasks until
    // the figures are done.
    let jobs: Vec<PlotJob<'_>> =
        plots.iter().flat_map(|p| plot_jobs(sc, &[(&sc.label, &buf)], &o.out_dir, p.ext(), "")).collect();
    let mut drawn = Ok(Vec::new());
    let mut result = if jobs.is_empty() {
        run.analyse(simulated)
    } else {
        let slot = &mut drawn;
        rayon::in_place_scope(|scope| {
            scope.spawn(move |_| *slot = render(jobs));
            run.analyse(simulated)
        })
    };
    if let Some(c) = csv {
        c.finish().map_err(io(&csv_path))?;
        files.push(csv_path);
    }
    #[cfg(feature = "parquet")]
    if let Some(p) = pq {
        p.finish().map_err(io(&pq_path))?;
        files.push(pq_path);
    }
    files.extend(drawn?);
    if let Some(frf) = result.analysis.get::<FrfResult>() {
        files.extend(frf_out::write(sc, frf, &o.out_dir, &plots)?);
    }
    if let Some(st) = result.analysis.get::<StuckResult>() {
        files.extend(rest_errors::write(sc, st, &o.out_dir, &plots)?);
    }
    if let Some(h) = result.analysis.get::<crate::experiment::analyses::HuntingResult>() {
        files.extend(hunting_plot::write(sc, h, &o.out_dir, &plots)?);
    }
    let json = formats.contains(&DataFormat::Json).then(|| o.out_dir.join(format!("{}.json", sc.label)));
    files.extend(json.clone());
    result.files = files.iter().map(|p| p.display().to_string()).collect();
    if let Some(p) = json {
        std::fs::write(&p, result.to_json()).map_err(io(&p))?;
    }
    Ok((result, buf, plots))
}

/// The plots of a run (or an overlay of several runs' buffers).
fn draw_plots(
    sc: &Scenario,
    bufs: &[(&str, &PlotBuffer)],
    dir: &Path,
    ext: &str,
    suffix: &str,
) -> Result<Vec<PathBuf>, ReportError> {
    render(plot_jobs(sc, bufs, dir, ext, suffix))
}

/// One figure, built and not yet drawn: its file, title, x label, panels and layout.
type PlotJob<'a> = (PathBuf, String, String, Vec<plot::Panel<'a>>, plot::Layout);

/// The figures of [`draw_plots`], built (what to draw from `sc` and the buffers) but not
/// drawn: what [`render`] needs holds no reference into the scenario.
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
