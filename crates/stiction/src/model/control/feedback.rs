//! The actuation path: open-loop input, or feedback through a controller — continuous, or
//! sampled with zero-order hold, a computation delay of `d` samples, encoder quantisation,
//! actuator saturation and PWM duty-cycle quantisation.
//!
//! Sample instants are `t_j = t_first + j·ts` computed from the integer `j` (never by
//! accumulation), and the simulator lands on them exactly: updates stay on the sample grid to
//! the last bit over any number of samples.

use super::{Controller, Reference, Relay, Signals};
use crate::model::input::Input;
use std::collections::VecDeque;

/// Actuator limits on the controller output.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Actuator {
    /// `|u| ≤ u_max` [N or V].
    pub saturation: Option<f64>,
    /// Duty-cycle resolution: `u = round(u/u_max · N)/N · u_max` (needs `saturation`),
    /// e.g. 794 levels in the dissertation's drive.
    pub pwm_levels: Option<u32>,
}

impl Actuator {
    /// The applied output for a commanded `u`.
    pub fn apply(&self, u: f64) -> f64 {
        let Some(m) = self.saturation else { return u };
        let u = u.clamp(-m, m);
        match self.pwm_levels {
            Some(n) if n > 0 => (u / m * n as f64).round() / n as f64 * m,
            _ => u,
        }
    }
}

/// Sample-and-hold of a digital controller.
#[derive(Debug, Clone, PartialEq)]
pub struct Sampler {
    /// Sample period `ts` [s].
    pub ts: f64,
    /// Computation delay in samples: `u_j` is applied from `t_{j+d}` on (zeros before).
    pub delay: usize,
    /// Encoder resolution [counts per m or rad]: the position is quantised to it and the
    /// velocity is the backward difference of quantised positions.
    pub counts_per_unit: Option<f64>,
    /// First sample instant `t_first` [s].
    pub t_first: f64,
}

/// Feedback through a controller, with its discrete state when sampled.
#[derive(Debug, Clone)]
pub struct Feedback {
    /// The control law.
    pub controller: Box<dyn Controller>,
    /// Position reference.
    pub reference: Reference,
    /// Actuator limits.
    pub actuator: Actuator,
    /// `None`: continuous control.
    pub sampler: Option<Sampler>,
    /// Force added after the actuator (load disturbance) [N].
    pub disturbance: Input,
    xc: Vec<f64>,
    /// The sampled law's state rates, reused at every sample (no allocation per sample).
    dxc: Vec<f64>,
    held: f64,
    pipeline: VecDeque<f64>,
    j: u64,
    last_x: Option<f64>,
    late: u64,
    /// Continuous use: 0 while the output is inside the saturation, ±1 while saturated at ±U
    /// (a located mode, so the right-hand side stays smooth between the crossings).
    saturated: f64,
}

impl Feedback {
    /// Feedback with the given parts; the sampled state starts at rest.
    pub fn new(
        controller: Box<dyn Controller>,
        reference: Reference,
        actuator: Actuator,
        sampler: Option<Sampler>,
    ) -> Self {
        let n = controller.n_states();
        Feedback {
            controller,
            reference,
            actuator,
            sampler,
            disturbance: Input::Constant(0.0),
            xc: vec![0.0; n],
            dxc: vec![0.0; n],
            held: 0.0,
            pipeline: VecDeque::new(),
            j: 0,
            last_x: None,
            late: 0,
            saturated: 0.0,
        }
    }
    /// Number of samples taken so far.
    pub fn samples(&self) -> u64 {
        self.j
    }
    /// Samples taken after their instant (the integration did not land on it); 0 in every
    /// correct run — tested over 10^6 samples.
    pub fn late_samples(&self) -> u64 {
        self.late
    }
    /// What a sampled law sees (no plant acceleration, no limit: its update is discrete).
    #[inline(always)]
    fn signals(&self, t: f64, x: f64, v: f64) -> Signals {
        let (r, r_dot, r_ddot) = self.reference.eval(t);
        let r_jerk = self.reference.jerk(t);
        Signals { t, x, v, r, r_dot, r_ddot, r_jerk, a: 0.0, u_band: None, u_band_rate: 0.0 }
    }
    /// Commanded and applied output of a continuous law. A law that keeps its own output
    /// within the limit by located modes (clamping anti-windup) is not clamped again: its
    /// right-hand side then stays smooth within each mode, as the simulator needs (a clamp
    /// kink inside a step spoils the dense output that events are located on).
    fn continuous_output(&self, sig: &Signals, xc: &[f64]) -> (f64, f64) {
        let raw = self.controller.output(sig, xc);
        if self.controller.limits_output(sig) && self.actuator.pwm_levels.is_none() {
            (raw, raw)
        } else if let Some(u_max) = self.saturation_mode() {
            // inside: the output continues smoothly past the limit until the crossing is located
            (raw, if self.saturated == 0.0 { raw } else { self.saturated * u_max })
        } else {
            (raw, self.actuator.apply(raw))
        }
    }
    /// The limit, when saturation is a located mode of this continuous loop: not sampled,
    /// no PWM quantisation (discontinuous anyway), not a law that keeps its own limit.
    fn saturation_mode(&self) -> Option<f64> {
        let u_max = self.actuator.saturation?;
        (self.sampler.is_none() && self.actuator.pwm_levels.is_none() && !self.keeps_own_limit())
            .then_some(u_max)
    }
    /// Whether the continuous law keeps its own output within the actuator limit by located
    /// modes (clamping anti-windup, also under a compensator whose estimate rate is known).
    fn keeps_own_limit(&self) -> bool {
        self.sampler.is_none()
            && self.actuator.saturation.is_some_and(|m| {
                self.controller.limits_output(&Signals { u_band: Some((-m, m)), ..Signals::default() })
            })
    }
    /// Guard of the saturation mode.
    fn saturation_guard(&self, sig: &Signals, xc: &[f64]) -> f64 {
        let (Some(u_max), raw) = (self.saturation_mode(), self.controller.output(sig, xc)) else {
            return 1.0;
        };
        if self.saturated == 0.0 {
            u_max - raw.abs()
        } else {
            self.saturated * raw - u_max
        }
    }
    /// One evaluation of this continuous loop at `a = 0` ([`Actuation::continuous_loop`]).
    #[inline(always)]
    fn continuous(&self, t: f64, x: f64, v: f64, xc: &[f64]) -> LoopEval {
        let sig = self.signals_with(t, x, v, 0.0);
        let (raw, applied) = self.continuous_output(&sig, xc);
        LoopEval { sig, raw, applied, u: applied + self.disturbance.value(t) }
    }
    /// What a continuous law sees: also the plant acceleration `a` and the actuator limit.
    #[inline(always)]
    fn signals_with(&self, t: f64, x: f64, v: f64, a: f64) -> Signals {
        Signals { a, u_band: self.actuator.saturation.map(|m| (-m, m)), ..self.signals(t, x, v) }
    }
    fn instant(&self, s: &Sampler, j: u64) -> f64 {
        s.t_first + j as f64 * s.ts
    }
    /// One controller update at sample instant `t`.
    fn sample(&mut self, t: f64, x: f64, v: f64) {
        let Some(s) = self.sampler.clone() else { return };
        let (xm, vm) = match s.counts_per_unit {
            Some(c) => {
                let xq = (x * c).round() / c;
                let vq = self.last_x.map_or(0.0, |p| (xq - p) / s.ts);
                self.last_x = Some(xq);
                (xq, vq)
            }
            None => (x, v),
        };
        let sig = self.signals(t, xm, vm);
        let raw = self.controller.output(&sig, &self.xc);
        let applied = self.actuator.apply(raw);
        let d = &mut self.dxc;
        d.clear();
        d.resize(self.xc.len(), 0.0);
        self.controller.derivatives(&sig, &self.xc, raw, applied, d);
        for (xc, dx) in self.xc.iter_mut().zip(d.iter()) {
            *xc += s.ts * dx;
        }
        self.controller.on_sample(&sig, &mut self.xc);
        if self.pipeline.is_empty() && self.j == 0 {
            self.pipeline.extend(std::iter::repeat_n(0.0, s.delay));
        }
        self.pipeline.push_back(applied);
        self.held = self.pipeline.pop_front().unwrap_or(applied);
        self.j += 1;
    }
}

/// One evaluation of a continuous loop ([`Actuation::continuous_loop`]): the signals at
/// `a = 0`, the law's commanded and applied output and the force on the plant.
#[derive(Debug, Clone, Copy)]
pub struct LoopEval {
    sig: Signals,
    raw: f64,
    applied: f64,
    /// Force on the plant (applied output plus disturbance).
    pub u: f64,
}

/// What drives the plant.
#[derive(Debug, Clone)]
pub enum Actuation {
    /// A prescribed input `u(t)`.
    Open(Input),
    /// Feedback control.
    Feedback(Feedback),
}

impl Actuation {
    /// Continuous controller states carried in the ODE state.
    pub fn n_states(&self) -> usize {
        match self {
            Actuation::Feedback(f) if f.sampler.is_none() => f.controller.n_states(),
            _ => 0,
        }
    }
    /// Their names.
    pub fn state_names(&self) -> Vec<String> {
        match self {
            Actuation::Feedback(f) if f.sampler.is_none() => f.controller.state_names(),
            _ => Vec::new(),
        }
    }
    /// Applied force `u` at `t` for measured position `x`, velocity `v`, controller states `xc`.
    pub fn u(&self, t: f64, x: f64, v: f64, xc: &[f64]) -> f64 {
        match self {
            Actuation::Open(i) => i.value(t),
            Actuation::Feedback(f) => match &f.sampler {
                Some(_) => f.held + f.disturbance.value(t),
                None => f.continuous(t, x, v, xc).u,
            },
        }
    }
    /// Guards of a continuous loop: the law's own (a hybrid law), then the actuator
    /// saturation (a sampled law jumps at its samples instead).
    pub fn n_guards(&self) -> usize {
        match self {
            Actuation::Feedback(f) if f.sampler.is_none() => {
                f.controller.n_guards() + usize::from(f.saturation_mode().is_some())
            }
            _ => 0,
        }
    }
    /// Evaluate them for measured position `x`, velocity `v`, plant acceleration `a` and
    /// controller states `xc`.
    pub fn guards(&self, t: f64, x: f64, v: f64, a: f64, xc: &[f64], g: &mut [f64]) {
        if let Actuation::Feedback(f) = self {
            if f.sampler.is_none() {
                let (sig, nc) = (f.signals_with(t, x, v, a), f.controller.n_guards());
                if nc > 0 {
                    f.controller.guards(&sig, xc, &mut g[..nc]);
                }
                if f.saturation_mode().is_some() {
                    g[nc] = f.saturation_guard(&sig, xc);
                }
            }
        }
    }
    /// The jump when guard `k` fires; returns the event label.
    pub fn on_guard(&mut self, k: usize, t: f64, x: f64, v: f64, a: f64, xc: &mut [f64]) -> &'static str {
        match self {
            Actuation::Feedback(f) => {
                let sig = f.signals_with(t, x, v, a);
                if k < f.controller.n_guards() {
                    return f.controller.on_guard(k, &sig, xc);
                }
                let raw = f.controller.output(&sig, xc);
                if f.saturated == 0.0 {
                    f.saturated = raw.signum();
                    "saturated"
                } else {
                    f.saturated = 0.0;
                    "desaturated"
                }
            }
            Actuation::Open(_) => "controller",
        }
    }
    /// The relay description of a continuous relay law, its interval narrowed to the
    /// actuator's saturation (so the applied force is the commanded one).
    pub fn relay(&self, t: f64, x: f64, v: f64, xc: &[f64]) -> Option<Relay> {
        match self {
            Actuation::Feedback(f) if f.sampler.is_none() => {
                let mut r = f.controller.relay(&f.signals_with(t, x, v, 0.0), xc)?;
                if let Some(m) = f.actuator.saturation {
                    (r.lo, r.hi) = (r.lo.clamp(-m, m), r.hi.clamp(-m, m));
                }
                Some(r)
            }
            _ => None,
        }
    }
    /// Whether a continuous law keeps its own output within the actuator limit by located
    /// modes (clamping anti-windup, also under a compensator whose estimate rate is known).
    pub fn law_keeps_limit(&self) -> bool {
        matches!(self, Actuation::Feedback(f) if f.keeps_own_limit())
    }
    /// Whether the actuation is a continuous relay law.
    pub fn has_relay(&self, t: f64) -> bool {
        self.relay(t, 0.0, 0.0, &vec![0.0; self.n_states()]).is_some()
    }
    /// Force on the plant for a controller output `u` decided elsewhere (a relay mode).
    pub fn apply(&self, t: f64, u: f64) -> f64 {
        match self {
            Actuation::Feedback(f) => f.actuator.apply(u) + f.disturbance.value(t),
            Actuation::Open(i) => i.value(t),
        }
    }
    /// Reference acceleration (0 in open loop).
    pub fn reference_accel(&self, t: f64) -> f64 {
        match self {
            Actuation::Open(_) => 0.0,
            Actuation::Feedback(f) => f.reference.eval(t).2,
        }
    }
    /// Reference position (0 in open loop).
    pub fn reference(&self, t: f64) -> f64 {
        match self {
            Actuation::Open(_) => 0.0,
            Actuation::Feedback(f) => f.reference.eval(t).0,
        }
    }
    /// Continuous controller state rates (`a`: the plant's acceleration).
    pub fn derivatives(&self, t: f64, x: f64, v: f64, a: f64, xc: &[f64], dxc: &mut [f64]) {
        if let Some(ev) = self.continuous_loop(t, x, v, xc) {
            self.rates(&ev, a, xc, dxc);
        }
    }
    /// A continuous loop with states, evaluated once for a right-hand side: the force
    /// [`Actuation::u`] gives and what [`Actuation::rates`] needs, from one evaluation of the
    /// reference and the law (`None` for open loop and sampled laws). The same numbers as
    /// `u` then `derivatives`: no law's output reads the plant acceleration `Signals::a`
    /// (it is computed from the output), so the output evaluated at `a = 0` is the one the
    /// rates are evaluated with.
    #[inline(always)]
    pub fn continuous_loop(&self, t: f64, x: f64, v: f64, xc: &[f64]) -> Option<LoopEval> {
        match self {
            Actuation::Feedback(f) if f.sampler.is_none() => Some(f.continuous(t, x, v, xc)),
            _ => None,
        }
    }
    /// The controller state rates of a [`LoopEval`] under plant acceleration `a`.
    #[inline(always)]
    pub fn rates(&self, ev: &LoopEval, a: f64, xc: &[f64], dxc: &mut [f64]) {
        if let Actuation::Feedback(f) = self {
            f.controller.derivatives(&Signals { a, ..ev.sig }, xc, ev.raw, ev.applied, dxc);
        }
    }
    /// Breakpoints of inputs and references.
    pub fn breakpoints(&self) -> Vec<f64> {
        let mut b = match self {
            Actuation::Open(i) => i.breakpoints(),
            Actuation::Feedback(f) => {
                let mut b = f.reference.breakpoints();
                b.extend(f.disturbance.breakpoints());
                b
            }
        };
        b.sort_by(f64::total_cmp);
        b.dedup();
        b
    }
    /// Step bound from periodic inputs.
    pub fn max_step(&self) -> f64 {
        match self {
            Actuation::Open(i) => i.max_step(),
            Actuation::Feedback(f) => f.disturbance.max_step(),
        }
    }
    /// The next sample instant strictly after `t`.
    pub fn next_sample(&self, t: f64) -> Option<f64> {
        match self {
            Actuation::Feedback(Feedback { sampler: Some(s), j, .. }) => {
                let f = self.as_feedback()?;
                let tj = f.instant(s, *j);
                (tj > t).then_some(tj)
            }
            _ => None,
        }
    }
    fn as_feedback(&self) -> Option<&Feedback> {
        match self {
            Actuation::Feedback(f) => Some(f),
            _ => None,
        }
    }
    /// At start (`t = t_first`, the first sample) and at every stop instant: take a sample if
    /// `t` is the next sample instant. Returns whether one was taken.
    pub fn on_instant(&mut self, t: f64, x: f64, v: f64) -> bool {
        if let Actuation::Feedback(f) = self {
            if let Some(s) = &f.sampler {
                let tj = f.instant(s, f.j);
                if t >= tj {
                    if t != tj {
                        f.late += 1;
                    }
                    f.sample(t, x, v);
                    return true;
                }
            }
        }
        false
    }
}
