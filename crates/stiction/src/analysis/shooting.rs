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
//! `2 (n − 1)` extra runs per Newton step, which are independent and run in parallel (rayon;
//! the same bits as one after another, tested). On the LuGre hunting cycle the leading multiplier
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
use rayon::prelude::*;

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
/// `Sync`: [`shoot`] evaluates it at several points at once.
pub trait Poincare: Sync {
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

impl<F: Fn() -> Result<Box<dyn OdeSystem + Send>, String> + Sync> Poincare for ReturnMap<F> {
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

impl<F: Fn() -> Result<Box<dyn OdeSystem + Send>, String> + Sync> Poincare for Stroboscopic<F> {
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

/// `P(y)` and its return time (where asked for), and the map's Jacobian there.
type MapAndJacobian = (Option<(Vec<f64>, f64)>, DMatrix<f64>);

/// `P(y)` (where `center`) and the central-difference Jacobian `DP(y)`: the `2n (+1)` runs
/// are independent, so they run in parallel under rayon; each run is the one a serial loop
/// would make (the same bits), and of several failures the first in the serial order
/// (`P(y)`, then coordinate by coordinate, `+h` before `−h`) is the one returned.
fn map_and_jacobian(
    pm: &impl Poincare,
    y: &[f64],
    scale: &[f64],
    fd_step: f64,
    center: bool,
) -> Result<MapAndJacobian, String> {
    let n = y.len();
    // each coordinate's difference step, for its two runs and its column
    let steps: Vec<f64> = scale.iter().map(|s| fd_step * s).collect();
    let jobs: Vec<Option<(usize, f64)>> = center
        .then_some(None)
        .into_iter()
        .chain(steps.iter().enumerate().flat_map(|(j, &h)| [Some((j, h)), Some((j, -h))]))
        .collect();
    let runs: Vec<Result<(Vec<f64>, f64), String>> = jobs
        .par_iter()
        .map(|job| match *job {
            None => pm.map(y),
            Some((j, d)) => {
                let mut yj = y.to_vec();
                yj[j] += d;
                pm.map(&yj).map_err(|e| format!("difference run {j}: {e}"))
            }
        })
        .collect();
    let mut runs = runs.into_iter();
    let at_y = if center { Some(runs.next().expect("the centre run")?) } else { None };
    let mut dp = DMatrix::zeros(n, n);
    for (j, h) in steps.into_iter().enumerate() {
        let (pp, pm_) = (runs.next().expect("a +h run")?.0, runs.next().expect("a -h run")?.0);
        for i in 0..n {
            dp[(i, j)] = (pp[i] - pm_[i]) / (2.0 * h);
        }
    }
    Ok((at_y, dp))
}

/// Shoot from `y0`: Newton on `P(y) − y` with a finite-difference `DP` and a halving line
/// search; the multipliers are the eigenvalues of `DP` at the last point.
pub fn shoot(pm: &impl Poincare, y0: &[f64], o: ShootingOptions) -> Result<Cycle, String> {
    let n = y0.len();
    let big = y0.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    // per-coordinate scale: a state near zero (a bristle deflection) still has its own size
    let scale: Vec<f64> = y0.iter().map(|v| v.abs().max(1e-6 * big).max(1e-12)).collect();
    let mut y = y0.to_vec();
    // the first P(y0) runs beside the first Jacobian's difference runs
    let (first, mut dp) = map_and_jacobian(pm, &y, &scale, o.fd_step, true)?;
    let (mut py, mut period) = first.expect("the centre run");
    let mut evaluations = 1 + 2 * n;
    let mut iterations = 0;
    loop {
        let r: Vec<f64> = py.iter().zip(&y).map(|(p, q)| p - q).collect();
        let res = scaled_max(&r, &scale);
        // dp: the Jacobian of the map at y (also what the multipliers come from)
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
        dp = map_and_jacobian(pm, &y, &scale, o.fd_step, false)?.1;
        evaluations += 2 * n;
    }
}

#[cfg(test)]
mod tests {
    use super::{shoot, Cycle, Poincare, ShootingOptions};

    /// `P(y) = y* + A (y − y*) + 0.3 (y − y*)²` (component-wise square): fixed point `y*`,
    /// Jacobian `A` there; a map fails (no return) where `Σ y` exceeds `fail_above`.
    struct Quadratic {
        a: [[f64; 3]; 3],
        fix: [f64; 3],
        fail_above: f64,
    }

    impl Poincare for Quadratic {
        fn map(&self, y: &[f64]) -> Result<(Vec<f64>, f64), String> {
            let sum: f64 = y.iter().sum();
            if sum > self.fail_above {
                return Err(format!("no return from Σy = {sum:e}"));
            }
            let d: Vec<f64> = (0..3).map(|i| y[i] - self.fix[i]).collect();
            let p = (0..3)
                .map(|i| self.fix[i] + (0..3).map(|j| self.a[i][j] * d[j]).sum::<f64>() + 0.3 * d[i] * d[i]);
            Ok((p.collect(), 2.0 + d[0]))
        }
    }

    const A: [[f64; 3]; 3] = [[0.5, 0.1, 0.0], [0.0, -0.25, 0.2], [0.05, 0.0, 0.1]];
    const FIX: [f64; 3] = [1.0, -2.0, 0.5];
    const OPTS: ShootingOptions = ShootingOptions { max_iter: 20, tol: 1e-12, fd_step: 1e-6 };

    fn on(threads: usize, pm: &Quadratic, y0: &[f64]) -> Result<Cycle, String> {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| shoot(pm, y0, OPTS))
    }

    #[test]
    fn newton_finds_the_fixed_point_and_the_multipliers_are_the_eigenvalues_of_the_jacobian() {
        let pm = Quadratic { a: A, fix: FIX, fail_above: f64::INFINITY };
        let c = on(2, &pm, &[1.2, -1.7, 0.4]).unwrap();
        assert!(c.converged && c.iterations >= 2, "{c:?}");
        for (y, f) in c.y.iter().zip(FIX) {
            assert!((y - f).abs() < 1e-11, "{:?}", c.y);
        }
        assert!((c.period - 2.0).abs() < 1e-11);
        // the runs counted: 1 + 6 at the start, per Newton step its line search and 6 more
        assert!(c.evaluations >= 1 + 6 * (c.iterations + 1) + c.iterations, "{c:?}");
        // eigenvalues of A, by a characteristic polynomial evaluated at the returned values
        let det = |l: f64| {
            let m = |i: usize, j: usize| A[i][j] - if i == j { l } else { 0.0 };
            m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1))
                - m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0))
                + m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0))
        };
        assert_eq!(c.multipliers.len(), 3);
        for &(re, im) in &c.multipliers {
            assert!(im == 0.0 && det(re).abs() < 1e-8, "multiplier {re} + {im}i: det {:e}", det(re));
        }
    }

    #[test]
    fn the_parallel_runs_give_the_bits_of_one_thread() {
        let pm = Quadratic { a: A, fix: FIX, fail_above: f64::INFINITY };
        let y0 = [1.3, -1.5, 0.2];
        let one = on(1, &pm, &y0).unwrap();
        for threads in [2, 3, 7] {
            assert_eq!(on(threads, &pm, &y0).unwrap(), one, "{threads} threads");
        }
    }

    #[test]
    fn of_several_failed_runs_the_first_in_serial_order_is_reported() {
        // Σ y0 = −0.5; the +h runs add 1e-6, 2e-6 and 0.5e-6 (h = 1e-6 × scale 1, 2, 0.5): all
        // three fail, the −h runs and the centre do not; coordinate 0's is the one reported,
        // on any number of threads
        let pm = Quadratic { a: A, fix: FIX, fail_above: -0.5 + 0.4e-6 };
        for threads in [1, 2, 5] {
            let e = on(threads, &pm, &[1.0, -2.0, 0.5]).unwrap_err();
            assert!(e.starts_with("difference run 0: no return"), "{threads} threads: {e}");
        }
        // the centre run fails too: its error comes first
        let pm = Quadratic { a: A, fix: FIX, fail_above: -1.0 };
        for threads in [1, 2, 5] {
            let e = on(threads, &pm, &[1.0, -2.0, 0.5]).unwrap_err();
            assert!(e.starts_with("no return from Σy = -5e-1"), "{threads} threads: {e}");
        }
    }
}
