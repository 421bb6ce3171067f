//! Running a file's runs to files, in two parallel phases: every run's simulation (its data
//! streamed to disk, its plot buffer filled), then every run's analyses beside the figures —
//! its own, and the overlay of all runs, which needs only the buffers and so is drawn while
//! the analyses (a limit cycle's shooting, an FRF) still run.

use super::recorders::{CsvRecorder, PlotBuffer, Progress, Tee};
use super::{frf_out, hunting_plot, io, legend, plot_jobs, render, rest_errors, summary_plot, PlotJob};
use super::{ReportError, RunOptions};
use crate::experiment::analyses::{FrfResult, HuntingResult, StuckResult};
use crate::experiment::{Run, RunResult, Simulated};
use crate::scenario::spec::{DataFormat, PlotFormat};
use crate::scenario::Scenario;
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// Run every run and write its outputs into `o.out_dir`: data streamed while it runs, then
/// the plots and the JSON summary (the serialisation of its [`RunResult`]). The runs of a file
/// (base and variants) are independent and write files of their own: they run in parallel, and
/// the results keep the runs' order. Errors: the first failing run's, in the runs' order, of
/// the first phase (simulation, then analyses and figures) in which any run fails.
///
/// Nothing here blocks a rayon worker on a plain join or channel that waits for pool work
/// (a figure thread joined that way deadlocked the pool once): figures are tasks of a
/// `rayon::in_place_scope`, whose end keeps the waiting worker stealing.
pub fn execute(runs: &mut [Run], o: &RunOptions) -> Result<Vec<RunResult>, ReportError> {
    std::fs::create_dir_all(&o.out_dir).map_err(io(&o.out_dir))?;
    // one terminal area for the bars of runs in flight together
    let bars = indicatif::MultiProgress::with_draw_target(indicatif::ProgressDrawTarget::hidden());
    let started: Vec<Result<(Started, PlotBuffer), ReportError>> =
        runs.par_iter_mut().map(|run| start(run, o, &bars)).collect();
    let (mut parts, mut buffers) = (Vec::new(), Vec::new());
    for s in started {
        let (part, buf) = s?;
        parts.push(part);
        buffers.push(buf);
    }
    // Overlay of all runs of a file with variants, labelled by what differs between them.
    let labels = {
        let scs: Vec<&Scenario> = runs.iter().map(|r| &r.scenario).collect();
        legend::labels(&scs)
    };
    let formats0 = parts[0].plots.clone();
    let overlay = if runs.len() > 1 {
        let all: Vec<(&str, &PlotBuffer)> =
            buffers.iter().zip(&labels).map(|(b, l)| (l.as_str(), b)).collect();
        formats0
            .iter()
            .flat_map(|f| plot_jobs(&runs[0].scenario, &all, &o.out_dir, f.ext(), "-compare"))
            .collect()
    } else {
        Vec::new()
    };
    let (done, overlay_drawn): (Vec<Result<RunResult, ReportError>>, _) = beside(overlay, || {
        runs.par_iter_mut()
            .zip(parts.into_par_iter())
            .zip(buffers.par_iter())
            .map(|((run, part), buf)| finish(run, part, buf, o))
            .collect()
    });
    let out: Result<Vec<RunResult>, ReportError> = done.into_iter().collect();
    let mut out = out?;
    let overlay_drawn = overlay_drawn?;
    let scs: Vec<&Scenario> = runs.iter().map(|r| &r.scenario).collect();
    let with_frf: Vec<(&str, &FrfResult)> = out
        .iter()
        .zip(&labels)
        .filter_map(|(r, l)| Some((l.as_str(), r.analysis.get::<FrfResult>()?)))
        .collect();
    let name = runs[0].scenario.name.clone();
    let mut written: Vec<PathBuf> = Vec::new();
    if with_frf.len() > 1 {
        for f in &formats0 {
            let p = o.out_dir.join(format!("{name}-bode-compare.{}", f.ext()));
            frf_out::bode(&p, &name, &with_frf)?;
            written.push(p);
        }
    }
    if runs.len() > 1 {
        written.extend(overlay_drawn);
        let exts: Vec<&str> = formats0.iter().map(|f| f.ext()).collect();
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

/// A run after its simulation: what its second phase needs (its data files still open).
struct Started {
    simulated: Simulated,
    formats: Vec<DataFormat>,
    plots: Vec<PlotFormat>,
    csv: Option<(CsvRecorder<std::io::BufWriter<std::fs::File>>, PathBuf)>,
    #[cfg(feature = "parquet")]
    pq: Option<(super::parquet_out::ParquetRecorder, PathBuf)>,
}

/// The first phase of one run: its data files opened and streamed while it is simulated,
/// its plot buffer filled (only where there are plots to draw).
fn start(
    run: &mut Run,
    o: &RunOptions,
    bars: &indicatif::MultiProgress,
) -> Result<(Started, PlotBuffer), ReportError> {
    let sc = &run.scenario;
    let formats = o.formats.clone().unwrap_or_else(|| sc.output.formats.clone());
    let plots = o.plots.clone().unwrap_or_else(|| sc.output.plots.clone());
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
        Some(super::parquet_out::ParquetRecorder::create(&pq_path, sc.units).map_err(io(&pq_path))?)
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
    let started = Started {
        simulated,
        formats,
        plots,
        csv: csv.map(|c| (c, csv_path)),
        #[cfg(feature = "parquet")]
        pq: pq.map(|p| (p, pq_path)),
    };
    Ok((started, buf))
}

/// The second phase of one run: its analyses with its figures drawn beside them (they need
/// only the buffer; the CSV's writer thread drains its last chunks meanwhile too), its data
/// files closed, the analyses' own figures and the JSON summary.
fn finish(run: &mut Run, part: Started, buf: &PlotBuffer, o: &RunOptions) -> Result<RunResult, ReportError> {
    let sc = &run.scenario;
    #[cfg(feature = "parquet")]
    let Started { simulated, formats, plots, csv, pq } = part;
    #[cfg(not(feature = "parquet"))]
    let Started { simulated, formats, plots, csv } = part;
    let jobs: Vec<_> =
        plots.iter().flat_map(|p| plot_jobs(sc, &[(&sc.label, buf)], &o.out_dir, p.ext(), "")).collect();
    let (mut result, drawn) = beside(jobs, || run.analyse(simulated));
    let mut files = Vec::new();
    if let Some((c, path)) = csv {
        c.finish().map_err(io(&path))?;
        files.push(path);
    }
    #[cfg(feature = "parquet")]
    if let Some((p, path)) = pq {
        p.finish().map_err(io(&path))?;
        files.push(path);
    }
    files.extend(drawn?);
    if let Some(frf) = result.analysis.get::<FrfResult>() {
        files.extend(frf_out::write(sc, frf, &o.out_dir, &plots)?);
    }
    if let Some(st) = result.analysis.get::<StuckResult>() {
        files.extend(rest_errors::write(sc, st, &o.out_dir, &plots)?);
    }
    if let Some(h) = result.analysis.get::<HuntingResult>() {
        files.extend(hunting_plot::write(sc, h, &o.out_dir, &plots)?);
    }
    let json = formats.contains(&DataFormat::Json).then(|| o.out_dir.join(format!("{}.json", sc.label)));
    files.extend(json.clone());
    result.files = files.iter().map(|p| p.display().to_string()).collect();
    if let Some(p) = json {
        std::fs::write(&p, result.to_json()).map_err(io(&p))?;
    }
    Ok(result)
}

/// `work`, with the figures `jobs` rendered beside it as a task of a `rayon::in_place_scope`
/// (not a thread joined by a rayon worker: see [`execute`]); nothing is spawned where there
/// is nothing to draw. Returns what `work` returned and the files drawn.
fn beside<R>(jobs: Vec<PlotJob<'_>>, work: impl FnOnce() -> R) -> (R, Result<Vec<PathBuf>, ReportError>) {
    if jobs.is_empty() {
        return (work(), Ok(Vec::new()));
    }
    let mut drawn = Ok(Vec::new());
    let slot = &mut drawn;
    let done = rayon::in_place_scope(|scope| {
        scope.spawn(move |_| *slot = render(jobs));
        work()
    });
    (done, drawn)
}
