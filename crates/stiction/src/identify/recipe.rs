//! The LuGre two-stage recipe (Canudas de Wit et al. 1995, sec. 4; Olsson's thesis):
//!
//! 1. the static curve `Fc, Fs, vs, σ2` from steady sliding — a static fit of the means of
//!    the constant-velocity segments of the fitting window (`[fit.segments]`, default: at
//!    least 0.1 s within 5 % of the segment's mean velocity);
//! 2. the presliding parameters `σ0, σ1` by prescribed motion with the static curve held at
//!    its stage-1 values (the static part is then fixed, so the fit sees the force build-up
//!    after each reversal, where only `σ0` and `σ1` act);
//! 3. a joint prescribed-motion refinement of all six from the stage-2 values.
//!
//! The result is stage 3's fit, with the stages' parameters kept in [`ModelFit::stages`].

use super::driver::fit_model;
use super::lm;
use super::result::{ModelFit, Stage};
use super::spec::{Mode, ModelSpec, SegmentSpec};
use super::Fit;
use crate::scenario::SpecError;

const STATIC: [&str; 4] = ["friction.fc", "friction.fs", "friction.vs", "friction.sigma2"];
const PRESLIDING: [&str; 2] = ["friction.sigma0", "friction.sigma1"];

/// Run the three stages for one `[[model]]` (its friction model must be `lugre`).
pub fn run(
    fit: &Fit,
    m: &ModelSpec,
    at: &str,
    progress: &mut dyn FnMut(&lm::Progress),
) -> Result<ModelFit, SpecError> {
    let model = m.friction.as_ref().and_then(|t| t.get("model")).and_then(|v| v.as_str());
    if model != Some("lugre") {
        return Err(SpecError::at(
            format!("{at}.friction.model"),
            format!("the LuGre recipe fits model `lugre`, not `{}`", model.unwrap_or("(none)")),
        ));
    }
    let stage =
        |mode: Mode, free: &[&str], friction: toml::Table, progress: &mut dyn FnMut(&lm::Progress)| {
            let mut f = fit.clone();
            f.file.fit.mode = mode;
            if mode == Mode::Static && f.file.fit.segments.is_none() {
                f.file.fit.segments =
                    Some(SegmentSpec { min_duration: 0.1, tolerance: 0.05, min_speed: 0.0 });
            }
            let wanted: Vec<String> = if m.free.is_empty() {
                free.iter().map(|s| s.to_string()).collect()
            } else {
                free.iter().filter(|p| m.free.iter().any(|q| q == *p)).map(|s| s.to_string()).collect()
            };
            let keep = |k: &String| wanted.contains(k);
            let ms = ModelSpec {
                friction: Some(friction),
                free: wanted.clone(),
                start: m.start.iter().filter(|(k, _)| keep(k)).map(|(k, v)| (k.clone(), *v)).collect(),
                bounds: m.bounds.iter().filter(|(k, _)| keep(k)).map(|(k, v)| (k.clone(), *v)).collect(),
                linear: m.linear.iter().filter(|k| keep(k)).cloned().collect(),
                label: m.label.clone(),
                multistart: m.multistart,
            };
            fit_model(&f, &ms, at, progress)
        };
    let start = m.friction.clone().unwrap_or_default();
    let s1 = stage(Mode::Static, &STATIC, start, progress)?;
    let s2 = stage(Mode::Prescribed, &PRESLIDING, s1.fitted.clone(), progress)?;
    let all: Vec<&str> = STATIC.iter().chain(&PRESLIDING).copied().collect();
    let mut s3 = stage(Mode::Prescribed, &all, s2.fitted.clone(), progress)?;
    s3.stages = vec![
        Stage::of("static curve from sliding segments", &s1),
        Stage::of("presliding: sigma0, sigma1", &s2),
    ];
    Ok(s3)
}
