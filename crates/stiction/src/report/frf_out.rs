//! Writing the frequency response of an experiment (`[analysis.frf]`, computed by
//! `experiment::analyses::frf`): `<run>-frf.csv` and Bode plots.

use super::{io, plot, ReportError};
use crate::experiment::analyses::FrfResult;
use crate::scenario::spec::PlotFormat;
use crate::scenario::Scenario;
use std::path::{Path, PathBuf};

/// Write the FRF table `<run>-frf.csv` and a Bode plot per plot format.
pub fn write(
    sc: &Scenario,
    f: &FrfResult,
    dir: &Path,
    plots: &[PlotFormat],
) -> Result<Vec<PathBuf>, ReportError> {
    let mut files = Vec::new();
    let csv = dir.join(format!("{}-frf.csv", sc.label));
    let df = f.describing_function.as_ref().map(|d| d.points.as_slice());
    // the phase in radians under the JSON's name (`phase_rad`), and in degrees beside it
    let mut text = String::from(
        "omega [rad/s],gain [-],gain_db [dB],phase_rad [rad],phase_deg [deg],distortion [-],ok [-]",
    );
    text += if df.is_some() { ",df_gain [-],df_phase_rad [rad],df_phase_deg [deg]\n" } else { "\n" };
    for (i, p) in f.points.iter().enumerate() {
        let cells = [p.omega, p.gain, 20.0 * p.gain.log10(), p.phase, p.phase.to_degrees(), p.distortion];
        for v in cells {
            super::cells::push_cell(&mut text, v, false);
            text.push(',');
        }
        text += if p.ok { "1" } else { "0" };
        if let Some(q) = df.and_then(|d| d.get(i)) {
            for v in [q.gain, q.phase, q.phase.to_degrees()] {
                text.push(',');
                super::cells::push_cell(&mut text, v, false);
            }
        }
        text.push('\n');
    }
    std::fs::write(&csv, text).map_err(io(&csv))?;
    files.push(csv);
    for p in plots {
        let path = dir.join(format!("{}-bode.{}", sc.label, p.ext()));
        bode(&path, &sc.name, &[(sc.label.as_str(), f)])?;
        files.push(path);
    }
    Ok(files)
}

/// Bode plot (first-harmonic gain in dB and phase in degrees over ω, decade ticks) of one or more
/// responses.
pub fn bode(path: &Path, name: &str, runs: &[(&str, &FrfResult)]) -> Result<(), ReportError> {
    let (output, amplitude) = (&runs[0].1.output, runs[0].1.amplitude);
    // each run's simulated response, and its describing-function prediction where it has one
    let mut cols: Vec<(String, [Vec<f64>; 3])> = Vec::new();
    for (label, f) in runs {
        let pts = &f.points;
        cols.push((
            label.to_string(),
            [
                pts.iter().map(|p| p.omega).collect(),
                pts.iter().map(|p| 20.0 * p.gain.log10()).collect(),
                pts.iter().map(|p| p.phase.to_degrees()).collect(),
            ],
        ));
        // without friction the prediction is the linear response itself: not drawn twice
        if let Some(df) = f.describing_function.as_ref().filter(|d| d.fc > 0.0) {
            let moving: Vec<_> = df.points.iter().filter(|q| q.moving).collect();
            cols.push((
                format!("{label}: describing function"),
                [
                    moving.iter().map(|q| q.omega).collect(),
                    moving.iter().map(|q| 20.0 * q.gain.log10()).collect(),
                    moving.iter().map(|q| q.phase.to_degrees()).collect(),
                ],
            ));
        }
    }
    let panel = |ylabel: String, k: usize| {
        plot::Panel::new(
            ylabel,
            cols.iter().map(|(l, c)| plot::Series { label: l.clone(), x: &c[0], y: &c[k] }).collect(),
        )
    };
    let panels = [panel(format!("|{output}|/A [dB]"), 1), panel("phase [deg]".into(), 2)];
    let title = format!("{name}: first-harmonic response of {output} to A sin(ωt), A = {amplitude}");
    let layout = plot::Layout { logx: true, ..plot::Layout::default() };
    plot::panels_with(path, &title, "ω [rad/s]", &panels, &layout)
        .map_err(|message| ReportError::Plot { path: path.display().to_string(), message })
}
