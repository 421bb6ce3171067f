//! The frequency response of an experiment (`[analysis.frf]`): rebuild the run with
//! `[input]` = `A sin(ω t)` per frequency, measure, and write `<run>-frf.csv` and a Bode plot.

use super::{io, plot, ReportError};
use crate::analysis::frf::{frequency_response, FrfPoint, FrfSettings};
use crate::scenario::spec::InputSpec;
use crate::scenario::{build, Scenario};
use std::path::{Path, PathBuf};

/// Compute the FRF of `sc` and write its table and plots. No-op without `[analysis.frf]`.
pub fn run(
    sc: &Scenario,
    dir: &Path,
    plots: &[String],
) -> Result<(Vec<FrfPoint>, Vec<PathBuf>), ReportError> {
    let Some(f) = sc.analysis.frf.clone() else { return Ok((Vec::new(), Vec::new())) };
    let omegas: Vec<f64> = (0..f.n)
        .map(|k| if f.n == 1 { f.from } else { f.from * (f.to / f.from).powf(k as f64 / (f.n - 1) as f64) })
        .collect();
    let names: Vec<String> = sc.system.state_names().into_iter().chain(sc.system.output_names()).collect();
    let output = names.iter().position(|n| *n == f.output).unwrap_or(0);
    let settings = FrfSettings {
        amplitude: f.amplitude,
        settle: f.settle,
        settle_time: f.settle_time,
        measure: f.measure,
        samples_per_period: f.samples,
    };
    let (base, label) = (&sc.spec, sc.label.clone());
    let points = frequency_response(&omegas, &settings, &sc.options, output, |w| {
        let mut spec = base.clone();
        spec.input = InputSpec::Sine { offset: 0.0, amplitude: f.amplitude, omega: w, phase: 0.0 };
        spec.analysis = Default::default();
        spec.variant.clear();
        build::build(&spec, label.clone()).ok().map(|s| (s.system, s.x0))
    });
    let mut files = Vec::new();
    let csv = dir.join(format!("{}-frf.csv", sc.label));
    let mut text = String::from("omega,gain,gain_db,phase_deg,distortion,ok\n");
    for p in &points {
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
    for ext in plots {
        let path = dir.join(format!("{}-bode.{ext}", sc.label));
        bode(&path, &sc.name, &f.output, f.amplitude, &[(sc.label.as_str(), points.as_slice())])?;
        files.push(path);
    }
    Ok((points, files))
}

/// Bode plot (first-harmonic gain in dB and phase in degrees over log10 ω) of one or more
/// responses.
pub fn bode(
    path: &Path,
    name: &str,
    output: &str,
    amplitude: f64,
    runs: &[(&str, &[FrfPoint])],
) -> Result<(), ReportError> {
    let cols: Vec<[Vec<f64>; 3]> = runs
        .iter()
        .map(|(_, pts)| {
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
