//! The one integration loop. Every run in the product goes through [`Simulator::run_with`]:
//! step attempts and step-size control, exact landing on stop instants, event location by
//! root finding on the dense output, recording, statistics and the final status.

use super::options::{Options, Report, StepGrid};
use super::recorder::{Flow, MemoryRecorder, Recorder, Sampling};
use super::solution::{Event, Solution, Status};
use crate::core::{EventAction, OdeSystem};
use crate::solve::control::{pi_factor, predictive_step, step_factor, StepControl};
use crate::solve::erk::Erk;
use crate::solve::rodas::{Rodas, RODAS5P};
use crate::solve::rosenbrock::{Rosenbrock, RODASP, ROS34PW2};
use crate::solve::{root, tableau, Method, Stats, Stepper, Tolerance};

/// The simulator: options plus the loop.
#[derive(Debug, Clone, Default)]
pub struct Simulator {
    /// Solver options.
    pub opts: Options,
}

/// A replayed step counts as over the tolerance ([`Stats::over_tolerance`]) when its error
/// estimate exceeds the tolerance this many times: a replay of a run at nearby parameters
/// carries its Jacobians differently (no rejections refresh them), so steps the run accepted
/// at an estimate just below 1 may replay just above it without being wrong.
const REPLAY_ERROR_MARGIN: f64 = 10.0;

/// Sub-intervals of each step in which guards are checked for a sign change.
const EVENT_SCAN: usize = 4;

/// Most events allowed at one instant before the run is declared chattering.
const MAX_EVENTS_AT_ONE_INSTANT: u32 = 64;

/// A Zeno point: this many located events within a span of `ZENO_SPAN · max(|t|, 1)` (event
/// times accumulating, e.g. a bouncing contact with restitution below one). Without this
/// check the step size grinds down to round-off and the run ends only at `max_steps`.
const ZENO_EVENTS: usize = 256;
const ZENO_SPAN: f64 = 1e-9;

/// The times of the last [`ZENO_EVENTS`] located events.
struct ZenoWatch {
    times: std::collections::VecDeque<f64>,
}

impl ZenoWatch {
    fn new() -> Self {
        ZenoWatch { times: std::collections::VecDeque::with_capacity(ZENO_EVENTS) }
    }
    /// Record an event at `t`; true when the last events accumulate.
    fn accumulates(&mut self, t: f64) -> bool {
        if self.times.len() == ZENO_EVENTS {
            self.times.pop_front();
        }
        self.times.push_back(t);
        self.times.len() == ZENO_EVENTS && t - self.times[0] <= ZENO_SPAN * t.abs().max(1.0)
    }
}

impl Simulator {
    /// A simulator with the given options.
    pub fn new(opts: Options) -> Self {
        Simulator { opts }
    }

    /// Run from `(t0, x0)` to `t_end`, keeping the samples in memory.
    pub fn run<S: OdeSystem + ?Sized>(&self, sys: &mut S, t0: f64, x0: &[f64], t_end: f64) -> Solution {
        let mut rec = MemoryRecorder::default();
        let rep = self.run_with(sys, t0, x0, t_end, &mut rec);
        let mut sol = rec.sol;
        sol.stats = rep.stats;
        sol.status = rep.status;
        sol.steps = rep.steps;
        sol
    }

    /// Run from `(t0, x0)` to `t_end`, pushing samples and events to `rec`.
    pub fn run_with<S: OdeSystem + ?Sized, R: Recorder + ?Sized>(
        &self,
        sys: &mut S,
        t0: f64,
        x0: &[f64],
        t_end: f64,
        rec: &mut R,
    ) -> Report {
        let n = sys.dim();
        match self.opts.method {
            Method::Euler => self.integrate(Erk::new(&tableau::EULER, n), sys, t0, x0, t_end, rec),
            Method::Heun => self.integrate(Erk::new(&tableau::HEUN, n), sys, t0, x0, t_end, rec),
            Method::Rk4 => self.integrate(Erk::new(&tableau::RK4, n), sys, t0, x0, t_end, rec),
            Method::Bs3 => self.integrate(Erk::new(&tableau::BS3, n), sys, t0, x0, t_end, rec),
            Method::Dp5 => self.integrate(Erk::new(&tableau::DP5, n), sys, t0, x0, t_end, rec),
            Method::Ros34pw2 => self.integrate(Rosenbrock::new(&ROS34PW2, n), sys, t0, x0, t_end, rec),
            Method::Rodasp => self.integrate(Rosenbrock::new(&RODASP, n), sys, t0, x0, t_end, rec),
            Method::Rodas5p => self.integrate(Rodas::new(&RODAS5P, n), sys, t0, x0, t_end, rec),
        }
    }

    fn integrate<St: Stepper, S: OdeSystem + ?Sized, R: Recorder + ?Sized>(
        &self,
        mut st: St,
        sys: &mut S,
        t0: f64,
        x0: &[f64],
        t_end: f64,
        rec: &mut R,
    ) -> Report {
        let o = &self.opts;
        let (n, ne, ny) = (sys.dim(), sys.n_events(), sys.output_names().len());
        let mut stats = Stats::default();
        let mut t = t0;
        let mut x = x0.to_vec();
        let mut x_new = vec![0.0; n];
        let mut xs = vec![0.0; n];
        let mut y = vec![0.0; ny];
        let (mut g_prev, mut g_new, mut g_tmp) = (vec![0.0; ne], vec![0.0; ne], vec![0.0; ne]);
        let (mut g_lo, mut g_hi) = (vec![0.0; ne], vec![0.0; ne]);
        let mut n_events = 0u64;
        let mut zeno = ZenoWatch::new();
        rec.begin(&sys.state_names(), &sys.output_names());

        sys.init(t, &mut x);
        let mut status = Status::Success;
        let with_outputs = rec.wants_outputs();
        let push = |rec: &mut R, sys: &S, t: f64, x: &[f64], y: &mut [f64]| {
            if with_outputs {
                sys.outputs(t, x, y);
            }
            rec.sample(t, x, y) == Flow::Continue
        };
        // Settle the start mode first, so the first sample is already a valid one.
        if let Err(s) = settle_guards(sys, t, &mut x, &mut g_prev, rec, &mut n_events) {
            return Report { stats, status: s, t, x, n_events, steps: Vec::new() };
        }
        // `At`: the index of the next listed instant; otherwise the count of interval samples.
        let mut next_sample = match &o.sampling {
            Sampling::At(times) => times.iter().take_while(|&&ts| ts < t).count() as u64,
            _ => 1u64,
        };
        let at_start = match &o.sampling {
            Sampling::At(times) => times.get(next_sample as usize) == Some(&t),
            _ => true,
        };
        if at_start {
            if matches!(o.sampling, Sampling::At(_)) {
                next_sample += 1;
            }
            if !push(rec, sys, t, &x, &mut y) {
                return Report {
                    stats,
                    status: Status::StoppedByRecorder { t },
                    t,
                    x,
                    n_events,
                    steps: Vec::new(),
                };
            }
        }
        st.restart(sys, t, &x, &mut stats);

        let replay = match &o.grid {
            StepGrid::Replay(g) => Some(g.clone()),
            _ => None,
        };
        let mut step_ends: Vec<f64> = Vec::new();
        let record = o.grid == StepGrid::Record;
        let mut grid_next = 0usize;
        let adaptive = if o.fixed_step || replay.is_some() { None } else { st.error_order() };
        let span = t_end - t0;
        let mut h_nom = match (adaptive, o.h) {
            (_, Some(h)) => h,
            (None, None) => span / 1000.0,
            (Some(_), None) => initial_step(sys, t, &x, &o.tol, span, &mut stats),
        }
        .min(o.h_max);
        let h_hint = sys.max_step();
        let mut after_reject = false;
        // the last accepted step's (h, err), for the PI and predictive controllers (none
        // after a restart)
        let mut last_step: Option<(f64, f64)> = None;
        let mut steps = 0u64;
        let wall = std::time::Instant::now();

        'outer: while t < t_end {
            if steps >= o.max_steps {
                status = Status::MaxSteps { t, steps };
                break;
            }
            if steps.is_multiple_of(1024) {
                if let Some(w) = o.max_wall_s {
                    if wall.elapsed().as_secs_f64() > w {
                        status = Status::WallTime { t, steps };
                        break;
                    }
                }
            }
            steps += 1;
            let t_target = sys.next_tstop(t).map_or(t_end, |s| s.min(t_end));
            let mut h = h_nom.min(o.h_max).min(h_hint);
            // a replayed step ends exactly on its recorded time
            let mut grid_end = None;
            if let Some(g) = &replay {
                // (a located event may have cut the run's step just short of a listed time)
                let floor = t + 16.0 * f64::EPSILON * t.abs().max(1.0);
                while grid_next < g.len() && g[grid_next] <= floor {
                    grid_next += 1;
                }
                let tg = g.get(grid_next).copied().unwrap_or(t_end);
                h = tg - t;
                grid_end = Some(tg);
            }
            let lands = t + h >= t_target - 1e-12 * h.abs().max(f64::MIN_POSITIVE);
            if lands {
                h = t_target - t;
            }
            let h_min = 16.0 * f64::EPSILON * t.abs().max(1.0);
            if h < h_min && !lands {
                status = Status::StepSizeTooSmall { t, h };
                break;
            }
            let err = st.attempt(sys, t, &x, h, &mut x_new, &o.tol, &mut stats);
            let finite = err.is_finite() && x_new.iter().all(|v| v.is_finite());
            if !finite && adaptive.is_none() {
                status = Status::NonFinite { t };
                break;
            }
            if replay.is_some() && err > REPLAY_ERROR_MARGIN {
                stats.over_tolerance += 1;
            }
            if let Some(q) = adaptive {
                if !finite || err > 1.0 {
                    stats.rejected += 1;
                    h_nom = h * step_factor(if finite { err } else { f64::NAN }, q, after_reject);
                    after_reject = true;
                    if h_nom < h_min {
                        status = if finite {
                            Status::StepSizeTooSmall { t, h: h_nom }
                        } else {
                            Status::NonFinite { t }
                        };
                        break;
                    }
                    continue;
                }
                let next = h * match (o.step_control, last_step) {
                    (StepControl::Pi, Some((_, ep))) if !after_reject => pi_factor(err, ep, q),
                    (StepControl::Predictive, Some((hp, ep))) => {
                        predictive_step(h / hp, err, ep, q, after_reject)
                    }
                    _ => step_factor(err, q, after_reject),
                };
                last_step = Some((h, err));
                // a landing step may be short; do not let it shrink the nominal step
                h_nom = if lands { h_nom.max(next) } else { next };
                after_reject = false;
            }
            stats.accepted += 1;
            let t_new = if lands { t_target } else { grid_end.unwrap_or(t + h) };
            st.accept(sys, t_new, &x_new, &mut stats);

            // Event location on the dense output of this step, scanned in EVENT_SCAN
            // sub-intervals so a guard that dips below zero and recovers within one long
            // step (a stuck contact under a sine force takes long steps) is not missed. A
            // system without guards is not asked at all (`events` may cost a contact
            // evaluation even when it writes nothing).
            let mut first: Option<(f64, usize)> = None;
            if ne > 0 {
                sys.events(t_new, &x_new, &mut g_new);
                g_lo.copy_from_slice(&g_prev);
                let mut ta = t;
                for k in 1..=EVENT_SCAN {
                    let tb = if k == EVENT_SCAN { t_new } else { t + h * k as f64 / EVENT_SCAN as f64 };
                    if k == EVENT_SCAN {
                        g_hi.copy_from_slice(&g_new);
                    } else {
                        st.dense((tb - t) / h, &mut xs);
                        sys.events(tb, &xs, &mut g_hi);
                    }
                    for i in 0..ne {
                        if g_lo[i] >= 0.0 && g_hi[i] < 0.0 {
                            let gi = |tau: f64| {
                                st.dense((tau - t) / h, &mut xs);
                                sys.events(tau, &xs, &mut g_tmp);
                                g_tmp[i]
                            };
                            let te = root::locate(gi, ta, tb, g_lo[i], g_hi[i]);
                            if first.is_none_or(|(tf, _)| te < tf) {
                                first = Some((te, i));
                            }
                        }
                    }
                    if first.is_some() {
                        break;
                    }
                    std::mem::swap(&mut g_lo, &mut g_hi);
                    ta = tb;
                }
            }
            let seg_end = first.map_or(t_new, |(te, _)| te);
            if record {
                step_ends.push(seg_end);
            }
            // Samples inside the (possibly truncated) step.
            match &o.sampling {
                Sampling::Interval(_) | Sampling::At(_) => loop {
                    let ts = match &o.sampling {
                        Sampling::Interval(dt) => t0 + next_sample as f64 * dt,
                        Sampling::At(times) => *times.get(next_sample as usize).unwrap_or(&f64::INFINITY),
                        _ => f64::INFINITY,
                    };
                    if ts > seg_end || ts > t_end {
                        break;
                    }
                    st.dense(((ts - t) / h).clamp(0.0, 1.0), &mut xs);
                    next_sample += 1;
                    if !push(rec, sys, ts, &xs, &mut y) {
                        status = Status::StoppedByRecorder { t: ts };
                        t = ts;
                        x.copy_from_slice(&xs);
                        break 'outer;
                    }
                },
                Sampling::EverySteps => {
                    if first.is_some() {
                        st.dense((seg_end - t) / h, &mut xs);
                    } else {
                        xs.copy_from_slice(&x_new);
                    }
                    if !push(rec, sys, seg_end, &xs, &mut y) {
                        status = Status::StoppedByRecorder { t: seg_end };
                        break 'outer;
                    }
                }
                Sampling::None => {}
            }
            if let Some((te, i)) = first {
                st.dense((te - t) / h, &mut x);
                t = te;
                let (action, kind) = sys.on_event(t, &mut x, i);
                n_events += 1;
                let flow = rec.event(&Event { t, index: i, kind, x: x.to_vec() });
                if zeno.accumulates(t) {
                    status = Status::EventChatter { t, count: ZENO_EVENTS as u32 };
                    break;
                }
                if action == EventAction::Stop {
                    status = Status::StoppedByEvent { t };
                    break;
                }
                if flow == Flow::Stop {
                    status = Status::StoppedByRecorder { t };
                    break;
                }
                if let Err(s) = settle_guards(sys, t, &mut x, &mut g_prev, rec, &mut n_events) {
                    status = s;
                    break;
                }
                // an event located at the very stop instant the step landed on: the stop
                // instant is still due (a sample must not be skipped)
                if lands && t == t_target && t < t_end {
                    sys.on_tstop(t, &mut x);
                    if let Err(s) = settle_guards(sys, t, &mut x, &mut g_prev, rec, &mut n_events) {
                        status = s;
                        break;
                    }
                }
                if o.sampling == Sampling::EverySteps && !push(rec, sys, t, &x, &mut y) {
                    status = Status::StoppedByRecorder { t };
                    break;
                }
                st.restart(sys, t, &x, &mut stats);
                last_step = None;
                continue;
            }
            t = t_new;
            x.copy_from_slice(&x_new);
            std::mem::swap(&mut g_prev, &mut g_new);
            if lands && t < t_end {
                sys.on_tstop(t, &mut x);
                if let Err(s) = settle_guards(sys, t, &mut x, &mut g_prev, rec, &mut n_events) {
                    status = s;
                    break;
                }
                st.restart(sys, t, &x, &mut stats);
                last_step = None;
            }
        }
        if !matches!(o.sampling, Sampling::EverySteps | Sampling::At(_)) && status == Status::Success {
            let last_sampled = match o.sampling {
                Sampling::Interval(dt) => t0 + (next_sample - 1) as f64 * dt,
                _ => t0,
            };
            if last_sampled < t {
                push(rec, sys, t, &x, &mut y);
            }
        }
        Report { stats, status, t, x, n_events, steps: step_ends }
    }
}

/// Evaluate guards at `(t, x)`; while one is negative, fire it (a mode entered at an instant
/// may be invalid at once, e.g. stuck with the applied force beyond the static limit).
fn settle_guards<S: OdeSystem + ?Sized, R: Recorder + ?Sized>(
    sys: &mut S,
    t: f64,
    x: &mut [f64],
    g: &mut [f64],
    rec: &mut R,
    n_events: &mut u64,
) -> Result<(), Status> {
    for count in 0..=MAX_EVENTS_AT_ONE_INSTANT {
        sys.events(t, x, g);
        let Some(i) = g.iter().position(|&v| v < 0.0) else {
            return Ok(());
        };
        if count == MAX_EVENTS_AT_ONE_INSTANT {
            return Err(Status::EventChatter { t, count });
        }
        let (action, kind) = sys.on_event(t, x, i);
        *n_events += 1;
        let flow = rec.event(&Event { t, index: i, kind, x: x.to_vec() });
        if action == EventAction::Stop {
            return Err(Status::StoppedByEvent { t });
        }
        if flow == Flow::Stop {
            return Err(Status::StoppedByRecorder { t });
        }
    }
    Ok(())
}

/// Starting step from the scaled sizes of `x` and `f(t, x)` (Hairer–Nørsett–Wanner I, II.4).
fn initial_step<S: OdeSystem + ?Sized>(
    sys: &S,
    t: f64,
    x: &[f64],
    tol: &Tolerance,
    span: f64,
    stats: &mut Stats,
) -> f64 {
    let mut f = vec![0.0; x.len()];
    sys.rhs(t, x, &mut f);
    stats.rhs_evals += 1;
    let d0 = tol.norm(x, x, x);
    let d1 = tol.norm(&f, x, x);
    let h = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 };
    h.min(span.abs()).max(1e-12 * span.abs())
}
