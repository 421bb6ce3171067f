//! A signal section (`[input]`, `[reference]`) built into a `model::input::Input`: the
//! closed-form signals, piecewise-linear points, multisines and data files.

use super::error::{param_err, SpecError};
use super::spec::{InputSpec, Interpolation};
use crate::model::input::Input;

/// Build a signal (`[input]` or `[reference]`, named by `section`).
pub(crate) fn signal(section: &str, i: &InputSpec) -> Result<Input, SpecError> {
    let u = match i {
        InputSpec::Constant(p) => Input::Constant(p.value),
        InputSpec::Step(p) => Input::Step { at: p.at, before: p.before, after: p.after },
        InputSpec::Ramp(p) => Input::Ramp { start: p.start, offset: p.offset, rate: p.rate },
        InputSpec::Sine(p) => {
            Input::Sine { offset: p.offset, amplitude: p.amplitude, omega: p.omega, phase: p.phase }
        }
        InputSpec::Pwl { points } => Input::Pwl(points.iter().map(|p| (p[0], p[1])).collect()),
        InputSpec::PointToPoint(p) => {
            Input::PointToPoint { from: p.from, to: p.to, start: p.start, duration: p.duration }
        }
        InputSpec::Data { file, t, column, scale, interpolation, delimiter } => {
            let path = std::path::Path::new(file);
            let delim =
                super::data_file::delimiter(delimiter.as_deref(), path, &format!("{section}.delimiter"))?;
            if !(scale.is_finite() && *scale != 0.0) {
                return Err(SpecError::at(
                    format!("{section}.scale"),
                    format!("value {scale} is out of range: a finite nonzero factor"),
                ));
            }
            let wanted = [(format!("{section}.t"), t.clone()), (format!("{section}.column"), column.clone())];
            let (cols, rows) = super::data_file::read_columns(path, delim, &wanted)?;
            if rows == 0 {
                return Err(SpecError::at(format!("{section}.file"), format!("{file} has no data rows")));
            }
            if let Some((line, tk, prev)) = super::data_file::first_non_increasing(&cols[0]) {
                return Err(SpecError::at(
                    format!("{section}.t"),
                    format!("line {line} of {file}: time {tk} does not increase (previous {prev})"),
                ));
            }
            let pts: Vec<(f64, f64)> = cols[0].iter().zip(&cols[1]).map(|(t, u)| (*t, u * scale)).collect();
            match interpolation {
                Interpolation::Linear => Input::Pwl(pts.into()),
                Interpolation::Zoh => Input::Zoh(pts.into()),
            }
        }
        InputSpec::Multisine { amplitudes, omegas, phases, offset } => {
            let n = amplitudes.len();
            let phases = phases.clone().unwrap_or_else(|| vec![0.0; n]);
            for (key, len) in [("omegas", omegas.len()), ("phases", phases.len())] {
                if len != n {
                    return Err(SpecError::at(
                        format!("{section}.{key}"),
                        format!("{len} values for {n} amplitudes: give one per amplitude"),
                    ));
                }
            }
            let terms = (0..n).map(|k| (amplitudes[k], omegas[k], phases[k])).collect();
            Input::Multisine { offset: *offset, terms }
        }
    };
    u.validate().map_err(|e| param_err(section, e))?;
    Ok(u)
}
