//! `[analysis.sampled_map]`: the chart kinds of `charts/` for one experiment. Where the run is
//! the dissertation's drive — a free mass (`m`), Coulomb friction with `Fs = Fc` (symmetric,
//! or asymmetric with `fs_pos = fc_pos`, `fs_neg = fc_neg`) and viscous damping, digital P/PD control with zero-order hold and 0 or 1 sample of delay, a constant
//! reference, no encoder or actuator limits — the exact piecewise-analytic map
//! (`analysis::sampled_map`, independent of the simulator) gives the frictionless stability
//! of the loop (spectral radius, dominant eigenvalue, damping) and the dry-friction outcome
//! from the run's own start, position and velocity (settled / bounded / diverged, rest
//! position). When the map
//! settles within the run, the simulator's final position is reported beside its rest
//! position: two independent methods in one result. A study over any of the run's
//! parameters maps these as the charts do.

use super::{Analysis, BaseRun};
use crate::analysis::crossings::Probe;
use crate::analysis::peak_map::{peak_map, virtual_sampling, PeakMap};
use crate::analysis::sampled_energy::{zoh_energy, ZohEnergy};
use crate::analysis::sampled_friction::{classify_from, critical_amplitude, Outcome};
use crate::analysis::sampled_map::SampledDrive;
use crate::analysis::sampled_stability::{
    dominant_damping_ratio, dominant_eigenvalue, effective_damping, spectral_radius,
};
use crate::scenario::control_spec::{ActuatorSpec, ControllerSpec};
use crate::scenario::spec::{InputSpec, PlantSpec, ScenarioSpec, TreatmentSpec};
use crate::scenario::{Scenario, SpecError};
use serde::{Deserialize, Serialize};

/// The sampled-map analysis.
pub struct SampledMap;

/// `[analysis.sampled_map]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SampledMapConfig {
    /// Most samples of the map.
    #[serde(default = "samples")]
    pub samples: usize,
    /// Divergence when `|x − r| > blowup·|x0 − r|`.
    #[serde(default = "blowup")]
    pub blowup: f64,
    /// Also bisect the exact map's critical amplitude from rest (beside the peak map's).
    #[serde(default)]
    pub critical: bool,
}

fn samples() -> usize {
    100_000
}
fn blowup() -> f64 {
    1e6
}

/// Stability and dry-friction outcome of the sampled drive.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SampledMapResult {
    /// Spectral radius of the frictionless one-step matrix (< 1: stable).
    pub spectral_radius: f64,
    /// Damping ratio of the dominant eigenvalue.
    pub damping_ratio: f64,
    /// Dominant eigenvalue, real part.
    pub eig_re: f64,
    /// Dominant eigenvalue, imaginary part (≥ 0).
    pub eig_im: f64,
    /// `c − kp ts/2` [N·s/m].
    pub effective_damping: f64,
    /// `settled`, `bounded` or `diverged` (from the run's initial position and velocity).
    pub class: &'static str,
    /// Samples the map ran.
    pub samples: usize,
    /// Rest position when settled [m].
    pub rest_x: Option<f64>,
    /// Largest `|x − r|` of the last tenth when bounded [m].
    pub amplitude: Option<f64>,
    /// The map settles before the run ends, so the simulator must rest there too.
    pub settles_within_run: bool,
    /// The simulator's final position [m].
    pub simulated_x: f64,
    /// The energy the zero-order hold injects and friction dissipates over the run's samples
    /// (P control; `null` for PD): [`crate::analysis::sampled_energy`].
    pub zoh_energy: Option<ZohEnergy>,
    /// The dissertation's peak-to-peak map at `ts` and at the virtual sampling time
    /// ([`crate::analysis::peak_map`]; `null` with a delay, asymmetric friction or no vibration).
    pub peak_map: Option<PeakMaps>,
    /// The exact map's critical amplitude from rest `|x0 − r|` [m], by bisection about the peak
    /// map's (`critical = true`; `null` otherwise or without a bracket).
    pub critical_amplitude: Option<f64>,
}

/// The peak-to-peak map at the drive's `ts` (quasi-analytic) and at the virtual `tv` (exact).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PeakMaps {
    /// At `ts`: `q = ρ^{π/ϑ}`.
    pub at_ts: PeakMap,
    /// At `tv` (its `ts`), `n = π/ϑ` a whole number.
    pub virtual_ts: PeakMap,
}

/// The drive of `spec`, or why the run is not one.
fn drive(spec: &ScenarioSpec, params: &[(String, f64, &'static str)]) -> Result<(SampledDrive, f64), String> {
    let p = |n: &str| params.iter().find(|q| q.0 == n).map(|q| q.1);
    let m = match &spec.plant {
        PlantSpec::Mass(p) if p.k == 0.0 => p.m,
        _ => return Err("needs a free mass (plant type \"mass\", k = 0)".into()),
    };
    let (f, f_neg, c) = match spec.friction.model.as_str() {
        "coulomb" | "coulomb_viscous" if p("fs") == p("fc") => {
            (p("fc").unwrap_or(0.0), None, p("sigma2").unwrap_or(0.0))
        }
        "coulomb_asymmetric" if p("fs_pos") == p("fc_pos") && p("fs_neg") == p("fc_neg") => {
            (p("fc_pos").unwrap_or(0.0), p("fc_neg"), 0.0)
        }
        "viscous" => (0.0, None, p("sigma2").unwrap_or(0.0)),
        _ => {
            return Err("needs Coulomb (fs = fc), Coulomb + viscous (fs = fc), asymmetric Coulomb \
                        (fs_pos = fc_pos, fs_neg = fc_neg) or viscous friction"
                .into())
        }
    };
    let Some(ControllerSpec::Pid(pid)) = &spec.controller else {
        return Err("needs a P/PD controller (type \"pid\", ki = 0)".into());
    };
    if pid.ki != 0.0 || pid.tf != 0.0 || pid.mass_ff != 0.0 {
        return Err("needs P/PD control: ki = 0, tf = 0, mass_ff = 0".into());
    }
    let Some(s) = &spec.sampling else { return Err("needs [sampling] ts".into()) };
    if s.delay > 1 || s.counts_per_unit.is_some() {
        return Err("needs sampling.delay 0 or 1 and no encoder".into());
    }
    let r = match &spec.reference {
        InputSpec::Constant(c) => c.value,
        _ => return Err("needs a constant reference".into()),
    };
    let free = matches!(spec.input, InputSpec::Constant(ref c) if c.value == 0.0);
    let plain = spec.compensation.is_none() && spec.actuator == ActuatorSpec::default();
    if !free || !plain || !matches!(spec.treatment, TreatmentSpec::Exact) {
        return Err("needs no disturbance input, compensation or actuator limits, and exact stick".into());
    }
    let d = SampledDrive { m, c, f, f_neg, kp: pid.kp, kd: pid.kd, ts: s.ts, delay: s.delay as u8 };
    d.validate().map_err(|e| e.to_string())?;
    Ok((d, r))
}

impl Analysis for SampledMap {
    const NAME: &'static str = "sampled_map";
    const DOC: &'static str =
        "exact sampled-data map of a P/PD drive with dry friction: stability, eigenvalue, settled/bounded/diverged";
    type Config = SampledMapConfig;
    type Output = SampledMapResult;

    fn prepare(cfg: &SampledMapConfig, sc: &Scenario) -> Result<Vec<Probe>, SpecError> {
        drive(&sc.spec, &sc.friction_params).map_err(|why| SpecError::at("", why))?;
        if cfg.samples == 0 || cfg.samples > 100_000_000 {
            return Err(SpecError::at(
                "samples",
                format!("value {} is out of range: allowed [1, 1e8]", cfg.samples),
            ));
        }
        if !(cfg.blowup.is_finite() && cfg.blowup > 1.0) {
            return Err(SpecError::at(
                "blowup",
                format!("value {} is out of range: allowed (1, inf)", cfg.blowup),
            ));
        }
        Ok(Vec::new())
    }

    fn evaluate(cfg: &SampledMapConfig, run: &BaseRun<'_>) -> Result<SampledMapResult, String> {
        let sc = run.scenario;
        let (d, r) = drive(&sc.spec, &sc.friction_params)?;
        let x0 = sc.spec.initial.x - r;
        let v0 = sc.spec.initial.v;
        let o = classify_from(&d, x0, v0, cfg.samples, cfg.blowup);
        let eig = dominant_eigenvalue(&d);
        // the samples that fit the run (and the map's budget)
        let run_samples = (((sc.t_end - sc.t0) / d.ts + 1e-9).floor() as usize).min(cfg.samples);
        let (samples, rest_x, amplitude) = match o {
            Outcome::Settled { samples, x } => (samples, Some(x + r), None),
            Outcome::Diverged { samples } => (samples, None, None),
            Outcome::Bounded { amplitude } => (cfg.samples, None, Some(amplitude)),
        };
        let peaks =
            peak_map(&d).and_then(|at_ts| Ok(PeakMaps { at_ts, virtual_ts: virtual_sampling(&d)?.1 })).ok();
        let crit = peaks.as_ref().and_then(|p| p.at_ts.critical).filter(|_| cfg.critical);
        let critical_amplitude =
            crit.and_then(|x| critical_amplitude(&d, 0.25 * x, 4.0 * x, cfg.samples, cfg.blowup, 50));
        Ok(SampledMapResult {
            spectral_radius: spectral_radius(&d),
            damping_ratio: dominant_damping_ratio(&d),
            eig_re: eig.0,
            eig_im: eig.1,
            effective_damping: effective_damping(&d),
            class: o.name(),
            samples,
            rest_x,
            amplitude,
            settles_within_run: rest_x.is_some() && (samples as f64) * d.ts < sc.t_end - sc.t0,
            simulated_x: run.report.x[sc.position_index],
            zoh_energy: zoh_energy(&d, x0, v0, run_samples),
            peak_map: peaks,
            critical_amplitude,
        })
    }
}
