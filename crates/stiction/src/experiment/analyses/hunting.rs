//! `[analysis.hunting]`: the describing-function prediction of a hunting limit cycle beside
//! the simulated one. For a mass (spring `k` to ground allowed) under continuous PID control
//! (`tf = 0`, no feedforward) to a constant reference, with no disturbance, compensation or
//! actuator limits, the harmonic balance `1 + G(jω) N(A) = 0` of `analysis::hunting` is solved
//! with the friction law's static describing function (its steady curve) and, with
//! `dynamic = true`, with `N(A, ω)` measured on the driven contact (LuGre's presliding lag
//! included). The run itself gives the simulated cycle: the period between its last upward
//! crossings of the reference, and half the swing of its turning points over those `cycles`
//! periods, and the relative errors of the prediction are
//! reported side by side. Where the balance has no solution the result says why — the linear
//! loop is stable (`Ki m ≤ Kd (Kp + k)`), so a real `N > 0` cannot balance it — while the
//! simulated loop may still hunt by stick-slip (`Fs > Fc`): the case the describing function
//! misses.

use super::{velocity_index, Analysis, BaseRun};
use crate::analysis::crossings::Probe;
use crate::analysis::frf::FrfSettings;
use crate::analysis::hunting::{BalancePicture, PidLoop, Prediction};
use crate::analysis::nonlinearity_df::{dynamic, gain_of, steady, steady_rough, Gain};
use crate::scenario::control_spec::{ActuatorSpec, ControllerSpec};
use crate::scenario::spec::{InputSpec, PlantSpec, ScenarioSpec};
use crate::scenario::{Scenario, SpecError};
use serde::{Deserialize, Serialize};

/// The hunting-prediction analysis.
pub struct Hunting;

/// `[analysis.hunting]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HuntingConfig {
    /// Also solve with the dynamic `N(A, ω)` of the friction law (a simulation per evaluation).
    #[serde(default)]
    pub dynamic: bool,
    /// Periods at the end of the run the simulated cycle is measured over.
    #[serde(default = "cycles")]
    pub cycles: usize,
    /// Velocity amplitudes searched [m/s]: `[lo, hi]`.
    #[serde(default = "range")]
    pub amplitudes: [f64; 2],
}

fn cycles() -> usize {
    5
}
fn range() -> [f64; 2] {
    [1e-9, 1e3]
}

/// The simulated cycle from the run's turning points.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Simulated {
    /// Mean period over the measured cycles [s].
    pub period_s: f64,
    /// Half the swing `(x_max − x_min)/2` over the measured periods [m or rad].
    pub position_amplitude: f64,
    /// Periods measured.
    pub cycles: usize,
}

/// Prediction and simulation side by side.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HuntingResult {
    /// Whether the loop without friction is asymptotically stable.
    pub linear_loop_stable: bool,
    /// Every static-DF solution (amplitude ascending).
    pub predicted: Vec<Prediction>,
    /// The dynamic-DF solution, from the largest static one (`dynamic = true`).
    pub predicted_dynamic: Option<Prediction>,
    /// Why there is no prediction, where there is none.
    pub reason: Option<String>,
    /// The simulated cycle (`null`: the run settles or has too few turning points).
    pub simulated: Option<Simulated>,
    /// `(predicted − simulated)/simulated` of the period and of the position amplitude, for
    /// the largest static solution.
    pub period_error: Option<f64>,
    /// See `period_error`.
    pub amplitude_error: Option<f64>,
    /// The numbers of the describing-function figure (the report draws them; not in the JSON).
    #[serde(skip)]
    pub figure: HuntingFigure,
}

/// The describing-function figure's curves: the loop's Nyquist curve and the locus `−1/N(A)`
/// ([`PidLoop::balance_picture`], the locus around the largest predicted amplitude, else
/// 1 m/s), and `G(jω)` at each predicted balance.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HuntingFigure {
    /// The curves (`None`: none drawn).
    pub curves: Option<BalancePicture>,
    /// `G(jω)` at each static prediction's frequency, in the order of `predicted` [s/kg].
    pub balances: Vec<Gain>,
}

/// The loop of `spec`, or why it is not one the balance covers.
pub(crate) fn pid_loop(spec: &ScenarioSpec) -> Result<PidLoop, String> {
    let PlantSpec::Mass(p) = &spec.plant else { return Err("needs a mass plant".into()) };
    let Some(ControllerSpec::Pid(c)) = &spec.controller else {
        return Err("needs a continuous PID controller (type \"pid\")".into());
    };
    if c.tf != 0.0 || c.mass_ff != 0.0 || spec.sampling.is_some() {
        return Err("needs continuous PID control: tf = 0, mass_ff = 0, no [sampling]".into());
    }
    let plain = spec.compensation.is_none() && spec.actuator == ActuatorSpec::default();
    let free = matches!(spec.input, InputSpec::Constant(ref u) if u.value == 0.0);
    if !plain || !free || !matches!(spec.reference, InputSpec::Constant(_)) {
        return Err(
            "needs a constant reference, no disturbance input, compensation or actuator limits".into()
        );
    }
    Ok(PidLoop { m: p.m, k: p.k, kp: c.kp, ki: c.ki, kd: c.kd })
}

impl Analysis for Hunting {
    const NAME: &'static str = "hunting";
    const DOC: &'static str =
        "describing-function prediction of a PID hunting cycle (static and dynamic N) beside the simulated one";
    type Config = HuntingConfig;
    type Output = HuntingResult;

    fn prepare(cfg: &HuntingConfig, sc: &Scenario) -> Result<Vec<Probe>, SpecError> {
        pid_loop(&sc.spec).map_err(|why| SpecError::at("", why))?;
        let [lo, hi] = cfg.amplitudes;
        if !(lo > 0.0 && hi > lo && hi.is_finite()) {
            return Err(SpecError::at("amplitudes", format!("[{lo}, {hi}] must satisfy 0 < lo < hi < inf")));
        }
        if cfg.cycles == 0 || cfg.cycles > 10_000 {
            return Err(SpecError::at(
                "cycles",
                format!("value {} is out of range: allowed [1, 10000]", cfg.cycles),
            ));
        }
        let r = match &sc.spec.reference {
            InputSpec::Constant(c) => c.value,
            _ => 0.0,
        };
        // the cycle: upward crossings of the reference (the period) and turning points (swing)
        Ok(vec![Probe::level(sc.position_index, r), Probe::extremum(velocity_index(sc, "turning points")?)])
    }

    fn evaluate(cfg: &HuntingConfig, run: &BaseRun<'_>) -> Result<HuntingResult, String> {
        let sc = run.scenario;
        let l = pid_loop(&sc.spec)?;
        let model = &sc.friction;
        let [lo, hi] = cfg.amplitudes;
        let predicted = l.predict_static_scanned(
            |a| steady(model.as_ref(), a).re,
            |a| steady_rough(model.as_ref(), a).re,
            lo,
            hi,
        );
        let reason = if !predicted.is_empty() {
            None
        } else if l.static_target().is_none() {
            Some("the linear loop is stable (Ki m <= Kd (Kp + k)): no positive real N balances it".into())
        } else {
            Some(format!("N(A) of the steady curve does not reach the needed value in A = [{lo}, {hi}] m/s"))
        };
        let predicted_dynamic = match (cfg.dynamic, predicted.last()) {
            (true, Some(p)) => {
                let settings = FrfSettings {
                    amplitude: p.velocity_amplitude,
                    settle: 60,
                    settle_time: 0.0,
                    settle_tol: 1e-7,
                    measure: 1,
                    samples_per_period: 2048,
                };
                let opts = crate::sim::Options { sampling: crate::sim::Sampling::None, ..sc.options.clone() };
                let n = |a: f64, w: f64| {
                    let pts = dynamic(model.as_ref(), a, &[w], &settings, &opts);
                    pts.first().filter(|p| p.ok).map(gain_of)
                };
                l.predict_dynamic(n, (p.velocity_amplitude, p.omega), 1e-5, 1e-8, 40)
            }
            _ => None,
        };
        // the simulated cycle: the last `cycles` periods between upward crossings of the
        // reference, and the swing of the turning points inside them
        let xi = sc.position_index;
        let ups: Vec<f64> = run.crossings[0].iter().filter(|c| c.up).map(|c| c.t).collect();
        let simulated = (ups.len() > cfg.cycles).then(|| {
            let (t0, t1) = (ups[ups.len() - 1 - cfg.cycles], ups[ups.len() - 1]);
            let xs = run.crossings[1].iter().filter(|c| c.t >= t0 && c.t <= t1).map(|c| c.x[xi]);
            let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
            Simulated {
                period_s: (t1 - t0) / cfg.cycles as f64,
                position_amplitude: if hi >= lo { 0.5 * (hi - lo) } else { f64::NAN },
                cycles: cfg.cycles,
            }
        });
        let rel = |p: f64, s: f64| (p - s) / s;
        let both = predicted.last().zip(simulated);
        let a_mid = predicted.last().map_or(1.0, |p| p.velocity_amplitude);
        let figure = HuntingFigure {
            curves: Some(l.balance_picture(|a| steady_rough(model.as_ref(), a), a_mid)),
            balances: predicted.iter().map(|p| l.g(p.omega)).collect(),
        };
        Ok(HuntingResult {
            linear_loop_stable: l.linear_stable(),
            period_error: both.map(|(p, s)| rel(p.period_s, s.period_s)),
            amplitude_error: both.map(|(p, s)| rel(p.position_amplitude, s.position_amplitude)),
            predicted,
            predicted_dynamic,
            reason,
            simulated,
            figure,
        })
    }
}
