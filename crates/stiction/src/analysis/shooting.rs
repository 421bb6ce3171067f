//! Shooting on a Poincaré section: the fixed point of the return map of a hybrid system,
//! the period of the cycle through it and its characteristic multipliers.
//!
//! The section is the upward crossing of one state through a level (`v = v_s`, slip onset).
//! Points on it are written in *section coordinates*: every state but the sectioned one, which
//! is fixed at the level. The return map `P(y)` runs the system from `y` on the section (just
//! above the level, so the start itself is no crossing) until its next upward crossing,
//! located exactly by the simulator's event machinery; stick/slip switches on the way are the
//! system's own events, so `P` is the hybrid system's map, stuck phases included.
//!
//! The fixed point `P(y*) = y*` is found by Newton's method on `P(y) − y`, with the Jacobian
//! `DP` by central finite differences of the return map (two runs per coordinate; the runs go
//! at a tolerance well below the difference step). The eigenvalues of `DP` at `y*` are the
//! cycle's nontrivial characteristic multipliers (the trivial multiplier 1 along the flow is
//! not in section coordinates): all inside the unit circle — an orbitally stable cycle; one
//! outside — unstable. Finite differences of the map rather than a monodromy matrix with
//! saltation matrices at every event: the simulator already locates the events exactly, and
//! differencing the located map needs no derivative of any guard or reset; the price is
//! `2 (n − 1)` extra runs per Newton step. On the LuGre hunting cycle the leading multiplier
//! (6.1458e-3) agrees to 1.5e-5 relative over difference steps 1e-6 to 1e-4 (forward
//! differences moved it by 1e-2 over the same range).
//!
//! A sampled-data loop is not autonomous (the sample clock's phase is a state of its own),
//! so a crossing section does not give a map of the state. Its section is stroboscopic
//! instead, [`Stroboscopic`]: the state after a whole number of sample periods, from a start
//! on a sample instant; the fixed point of that map is a periodic orbit of the loop (used for
//! the unstable cycle of sampled P control with dry friction, `analysis::peak_map`).

use crate::core::{EventAction, OdeSystem};
use crate::sim::{NullRecorder, Options, Sampling, Simulator, Status};
use nalgebra::{DMatrix, DVector};

/// The system with one more guard: the sectioned state crossing the level. Stops at the first
/// upward crossing; starts "above", so the start on the section is not a crossing.
struct Section<'a, S: OdeSystem + ?Sized> {
    inner: &'a mut S,
    index: usize,
    level: f64,
    above: bool,
}

impl<S: OdeSystem + ?Sized> OdeSystem for Section<'_, S> {
    fn dim(&self) -> usize {
        self.inner.dim()
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.inner.rhs(t, x, dx)
    }
    // the same states: the inner system's analytic Jacobian holds (the probes are guards)
    fn jacobian(&self, t: f64, x: &[f64], jac: &mut [f64]) -> bool {
        self.inner.jacobian(t, x, jac)
    }
    fn time_derivative(&self, t: f64, x: &[f64], ft: &mut [f64]) -> bool {
        self.inner.time_derivative(t, x, ft)
    }
    fn n_events(&self) -> usize {
        self.inner.n_events() + 1
    }
    fn events(&self, t: f64, x: &[f64], g: &mut [f64]) {
        let n = self.inner.n_events();
        self.inner.events(t, x, &mut g[..n]);
        let d = x[self.index] - self.level;
        g[n] = if self.above { d } else { -d };
    }
    fn on_event(&mut self, t: f64, x: &mut [f64], index: usize) -> (EventAction, &'static str) {
        if index < self.inner.n_events() {
            return self.inner.on_event(t, x, index);
        }
        self.above = !self.above;
        if self.above {
            (EventAction::Stop, "section")
        } else {
            (EventAction::Continue, "below_section")
        }
    }
    fn next_tstop(&self, t: f64) -> Option<f64> {
        self.inner.next_tstop(t)
    }
    fn on_tstop(&mut self, t: f64, x: &mut [f64]) {
        self.inner.on_tstop(t, x)
    }
    fn max_step(&self) -> f64 {
        self.inner.max_step()
    }
    fn init(&mut self, t: f64, x: &mut [f64]) {
        self.inner.init(t, x);
        self.above = true;
    }
}

/// A map of a section onto itself: `map(y)` is the image of `y` and the time it took.
pub trait Poincare {
    /// `P(y)` and the return time, or why there is none.
    fn map(&self, y: &[f64]) -> Result<(Vec<f64>, f64), String>;
}

/// A return map: a fresh system per evaluation (so discrete modes settle from the state),
/// the sectioned state and level, the longest return, and the solver options.
pub struct ReturnMap<F: Fn() -> Result<Box<dyn OdeSystem + Send>, String>> {
    /// Makes the system.
    pub make: F,
    /// The sectioned state.
    pub index: usize,
    /// Its level on the section.
    pub level: f64,
    /// Longest time to the next crossing [s] (beyond it: no return).
    pub max_time: f64,
    /// Solver options of the runs (sampling is ignored).
    pub options: Options,
    /// Start time of every run [s] (the system must be autonomous).
    pub t0: f64,
}

impl<F: Fn() -> Result<Box<dyn OdeSystem + Send>, String>> ReturnMap<F> {
    /// The full state of section point `y`.
    pub fn full(&self, y: &[f64]) -> Vec<f64> {
        let mut x = y.to_vec();
        x.insert(self.index, self.level);
        x
    }
}

impl<F: Fn() -> Result<Box<dyn OdeSystem + Send>, String>> Poincare for ReturnMap<F> {
    fn map(&self, y: &[f64]) -> Result<(Vec<f64>, f64), String> {
        let mut sys = (self.make)()?;
        let mut sec = Section { inner: sys.as_mut(), index: self.index, level: self.level, above: true };
        let opts = Options { sampling: Sampling::None, ..self.options.clone() };
        let x0 = self.full(y);
        let rep =
            Simulator::new(opts).run_with(&mut sec, self.t0, &x0, self.t0 + self.max_time, &mut NullRecorder);
        match rep.status {
            Status::StoppedByEvent { .. } => {
                let mut x = rep.x;
                x.remove(self.index);
                Ok((x, rep.t - self.t0))
            }
            Status::Success => Err(format!("no return to the section within {} s", self.max_time)),
            s => Err(format!("the return run failed: {}", s.name())),
        }
    }
}

/// The stroboscopic map: a fresh system from the full state `y` at `t0` run for `period`
/// (a whole number of sample periods of its clock, which starts at `t0`), the state there.
pub struct Stroboscopic<F: Fn() -> Result<Box<dyn OdeSystem + Send>, String>> {
    /// Makes the system.
    pub make: F,
    /// The time between section points [s].
    pub period: f64,
    /// Solver options of the runs (sampling is ignored).
    pub options: Options,
    /// Start time of every run [s].
    pub t0: f64,
}

impl<F: Fn() -> Result<Box<dyn OdeSystem + Send>, String>> Poincare for Stroboscopic<F> {
    fn map(&self, y: &[f64]) -> Result<(Vec<f64>, f64), String> {
        let mut sys = (self.make)()?;
        let opts = Options { sampling: Sampling::None, ..self.options.clone() };
        let rep =
            Simulator::new(opts).run_with(sys.as_mut(), self.t0, y, self.t0 + self.period, &mut NullRecorder);
        match rep.status {
            Status::Success => Ok((rep.x, self.period)),
            s => Err(format!("the stroboscopic run failed: {}", s.name())),
        }
    }
}

/// Newton's settings.
#[derive(Debug, Clone, Copy)]
pub struct ShootingOptions {
    /// Most Newton iterations.
    pub max_iter: usize,
    /// Converged when the scaled residual `max |P(y) − y| / s` is below this.
    pub tol: f64,
    /// Relative difference step of the Jacobian.
    pub fd_step: f64,
}

/// The located cycle.
#[derive(Debug, Clone, PartialEq)]
pub struct Cycle {
    /// The fixed point, in section coordinates.
    pub y: Vec<f64>,
    /// The period [s] (return time at the fixed point).
    pub period: f64,
    /// The multipliers `(re, im)`, by decreasing modulus.
    pub multipliers: Vec<(f64, f64)>,
    /// Scaled residual at the end.
    pub residual: f64,
    /// Newton iterations taken.
    pub iterations: usize,
    /// Return-map evaluations (runs) in all.
    pub evaluations: usize,
    /// Whether the residual fell below the tolerance.
    pub converged: bool,
}

fn scaled_max(r: &[f64], s: &[f64]) -> f64 {
    r.iter().zip(s).map(|(a, b)| (a / b).abs()).fold(0.0, f64::max)
}

/// Shoot from `y0`: Newton on `P(y) − y` with a finite-difference `DP` and a halving line
/// search; the multipliers are the eigenvalues of `DP` at the last point.
pub fn shoot(pm: &impl Poincare, y0: &[f64], o: ShootingOptions) -> Result<Cycle, String> {
    let n = y0.len();
    let big = y0.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    // per-coordinate scale: a state near zero (a bristle deflection) still has its own size
    let scale: Vec<f64> = y0.iter().map(|v| v.abs().max(1e-6 * big).max(1e-12)).collect();
    let mut y = y0.to_vec();
    let mut evaluations = 1;
    let (mut py, mut period) = pm.map(&y)?;
    let mut iterations = 0;
    loop {
        let r: Vec<f64> = py.iter().zip(&y).map(|(p, q)| p - q).collect();
        let res = scaled_max(&r, &scale);
        // the Jacobian of the map at y (also what the multipliers come from)
        let mut dp = DMatrix::zeros(n, n);
        for j in 0..n {
            let h = o.fd_step * scale[j];
            let side = |d: f64| {
                let mut yj = y.clone();
                yj[j] += d;
                pm.map(&yj).map(|(p, _)| p).map_err(|e| format!("difference run {j}: {e}"))
            };
            let (pp, pm_) = (side(h)?, side(-h)?);
            evaluations += 2;
            for i in 0..n {
                dp[(i, j)] = (pp[i] - pm_[i]) / (2.0 * h);
            }
        }
        if res < o.tol || iterations >= o.max_iter {
            let mut mult: Vec<(f64, f64)> = dp.complex_eigenvalues().iter().map(|c| (c.re, c.im)).collect();
            mult.sort_by(|a, b| b.0.hypot(b.1).total_cmp(&a.0.hypot(a.1)));
            return Ok(Cycle {
                y,
                period,
                multipliers: mult,
                residual: res,
                iterations,
                evaluations,
                converged: res < o.tol,
            });
        }
        let jac = dp - DMatrix::identity(n, n);
        let step = jac
            .lu()
            .solve(&DVector::from_iterator(n, r.iter().map(|v| -v)))
            .ok_or("the Newton matrix DP - I is singular (a multiplier at 1)")?;
        // halve the step until the residual decreases (at most 8 times)
        let mut lambda = 1.0;
        let mut accepted = None;
        for _ in 0..8 {
            let yt: Vec<f64> = y.iter().zip(step.iter()).map(|(a, d)| a + lambda * d).collect();
            evaluations += 1;
            if let Ok((pt, tt)) = pm.map(&yt) {
                let rt: Vec<f64> = pt.iter().zip(&yt).map(|(p, q)| p - q).collect();
                if scaled_max(&rt, &scale) < res {
                    accepted = Some((yt, pt, tt));
                    break;
                }
            }
            lambda *= 0.5;
        }
        let Some((yt, pt, tt)) = accepted else {
            return Err(format!(
                "Newton stalled at residual {res:.3e} after {iterations} iterations (no step decreases it)"
            ));
        };
        y = yt;
        py = pt;
        period = tt;
        iterations += 1;
    }
}
