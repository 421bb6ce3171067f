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
    let mut text = String::from("omega,gain,gain_db,phase_deg,distortion,ok\n");
    for p in &f.points {
        text += &format!(
            "{:e},{:e},{:e},{:e},{:e},{}\n",
            p.omega,
            p.gain,
            20.0 * p.gain.log10(),
            p.phase.to_degrees(),
            p.distortion,
            u8::from(p.ok)
        );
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

/// Bode plot (first-harmonic gain in dB and phase in degrees over log10 ω) of one or more
/// responses.
pub fn bode(path: &Path, name: &str, runs: &[(&str, &FrfResult)]) -> Result<(), ReportError> {
    let (output, amplitude) = (&runs[0].1.output, runs[0].1.amplitude);
    let cols: Vec<[Vec<f64>; 3]> = runs
        .iter()
        .map(|(_, f)| {
            let pts = &f.points;
            [
                pts.iter().map(|p| p.omega.log10()).collect(),
                pts.iter().map(|p| 20.0 * p.gain.log10()).collect(),
                pts.iter().map(|p| p.phase.to_degrees()).collect(),
            ]
        })
        .collect();
    let panel = |ylabel: String, k: usize| plot::Panel {
        ylabel,
        series: runs
            .iter()
            .zip(&cols)
            .map(|((l, _), c)| plot::Series { label: l.to_string(), x: &c[0], y: &c[k] })
            .collect(),
    };
    let panels = [panel(format!("|{output}|/A [dB]"), 1), panel("phase [deg]".into(), 2)];
    let title = format!("{name}: first-harmonic response of {output} to A sin(wt), A = {amplitude}");
    plot::panels(path, &title, "log10 w [rad/s]", &panels)
        .map_err(|message| ReportError::Plot { path: path.display().to_string(), message })
}
