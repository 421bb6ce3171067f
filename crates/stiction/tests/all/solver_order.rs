//! Observed convergence order of every stepper, its dense output, and stiff stability of
//! the Rosenbrock-W method, on problems with closed-form solutions.

use stiction::core::OdeSystem;
use stiction::sim::{Options, Sampling, Simulator, Status};
use stiction::solve::{Method, Tolerance};

/// Prothero–Robinson type problem `y' = λ (y − sin t) + cos t`, exact `y = sin t + y0 e^{λt}`,
/// plus a rotation `p' = q, q' = −p` (exact `p = cos t, q = −sin t`): non-autonomous and
/// two-dimensional.
struct Test {
    lambda: f64,
}

impl OdeSystem for Test {
    fn dim(&self) -> usize {
        3
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = self.lambda * (x[0] - t.sin()) + t.cos();
        dx[1] = x[2];
        dx[2] = -x[1];
    }
}

fn exact(lambda: f64, y0: f64, t: f64) -> [f64; 3] {
    [t.sin() + y0 * (lambda * t).exp(), t.cos(), -t.sin()]
}

fn error_fixed(method: Method, n: usize, lambda: f64) -> f64 {
    let t_end = 2.0;
    let opts = Options {
        method,
        h: Some(t_end / n as f64),
        fixed_step: true,
        sampling: Sampling::None,
        ..Options::default()
    };
    let y0 = 0.5;
    let sol = Simulator::new(opts).run(&mut Test { lambda }, 0.0, &[y0, 1.0, 0.0], t_end);
    assert_eq!(sol.status, Status::Success);
    let x = sol.last_state();
    let e = exact(lambda, y0, t_end);
    (0..3).map(|i| (x[i] - e[i]).abs()).fold(0.0, f64::max)
}

#[test]
fn every_method_shows_its_order() {
    for m in Method::ALL {
        // order 5 reaches round-off (1e-13) at 128 steps: measured on coarser grids
        let n = if m.order() >= 5 { 16 } else { 64 };
        let (e1, e2) = (error_fixed(m, n, -1.0), error_fixed(m, 2 * n, -1.0));
        let p = (e1 / e2).log2();
        let want = m.order() as f64;
        assert!((p - want).abs() < 0.25, "{}: observed order {p:.3}, expected {want}", m.name());
    }
}

#[test]
fn dense_output_is_accurate_between_steps() {
    // Interpolation error at off-grid instants must shrink at least with order 3 in h.
    for m in [Method::Rk4, Method::Bs3, Method::Dp5, Method::Ros34pw2, Method::Rodasp, Method::Rodas5p] {
        let err = |n: usize| {
            let t_end = 2.0;
            let opts = Options {
                method: m,
                h: Some(t_end / n as f64),
                fixed_step: true,
                sampling: Sampling::Interval(t_end / 7.0 / n as f64 * 3.0),
                ..Options::default()
            };
            let sol = Simulator::new(opts).run(&mut Test { lambda: -1.0 }, 0.0, &[0.5, 1.0, 0.0], t_end);
            sol.t.iter().enumerate().map(|(k, &t)| (sol.x[1][k] - t.cos()).abs()).fold(0.0, f64::max)
        };
        let p = (err(32) / err(64)).log2();
        assert!(p > 2.8, "{}: dense-output order {p:.2}", m.name());
        // Rodas5P's stage-based interpolant is of order 4 (Steinebach 2023), one above the
        // cubic Hermite of the other Rosenbrock methods
        if m == Method::Rodas5p {
            assert!(p > 3.8, "{}: dense-output order {p:.2}", m.name());
        }
    }
}

#[test]
fn rosenbrock_is_stable_and_accurate_on_a_stiff_problem() {
    // λ = −1e6: explicit methods would need h < 2e-6; the L-stable W-method takes large
    // steps and still meets the tolerance.
    let lambda = -1e6;
    for method in [Method::Ros34pw2, Method::Rodasp, Method::Rodas5p] {
        let opts = Options {
            method,
            tol: Tolerance { rtol: 1e-8, atol: 1e-10 },
            sampling: Sampling::None,
            ..Options::default()
        };
        let sol = Simulator::new(opts).run(&mut Test { lambda }, 0.0, &[0.5, 1.0, 0.0], 2.0);
        assert_eq!(sol.status, Status::Success);
        let e = exact(lambda, 0.5, 2.0);
        let x = sol.last_state();
        for i in 0..3 {
            assert!((x[i] - e[i]).abs() < 1e-6, "{}: component {i}: {} vs {}", method.name(), x[i], e[i]);
        }
        assert!(sol.stats.accepted < 2000, "{}: {:?}", method.name(), sol.stats);
    }
}

#[test]
fn adaptive_error_follows_tolerance() {
    for m in [Method::Bs3, Method::Dp5, Method::Ros34pw2, Method::Rodasp, Method::Rodas5p] {
        let run = |rtol: f64| {
            let opts = Options {
                method: m,
                tol: Tolerance { rtol, atol: rtol },
                sampling: Sampling::None,
                ..Options::default()
            };
            let sol = Simulator::new(opts).run(&mut Test { lambda: -1.0 }, 0.0, &[0.5, 1.0, 0.0], 5.0);
            let e = exact(-1.0, 0.5, 5.0);
            let x = sol.last_state();
            (0..3).map(|i| (x[i] - e[i]).abs()).fold(0.0, f64::max)
        };
        let (loose, tight) = (run(1e-5), run(1e-9));
        assert!(loose < 1e-3 && tight < 1e-7, "{}: {loose:e} {tight:e}", m.name());
        assert!(tight < loose / 100.0, "{}: {loose:e} {tight:e}", m.name());
    }
}

/// A system whose state blows up in finite time: `y' = y²`, `y(0) = 1` (pole at t = 1).
struct Blowup;
impl OdeSystem for Blowup {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[0] * x[0];
    }
}

#[test]
fn regression_blowup_is_a_status_not_a_panic() {
    for m in Method::ALL {
        let opts = Options {
            method: m,
            h: Some(0.01),
            sampling: Sampling::None,
            max_steps: 100_000,
            ..Options::default()
        };
        let sol = Simulator::new(opts).run(&mut Blowup, 0.0, &[1.0], 2.0);
        assert!(!sol.status.is_success(), "{}: {:?}", m.name(), sol.status);
    }
}

/// `x' = −1` from 1 with a guard `x − 1e-16` (zero within one ulp before t = 1) and a stop
/// instant at t = 1.
struct EventAtStop {
    fired: Vec<f64>,
    stops: Vec<f64>,
}

impl OdeSystem for EventAtStop {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, _x: &[f64], dx: &mut [f64]) {
        dx[0] = -1.0;
    }
    fn n_events(&self) -> usize {
        1
    }
    fn events(&self, _t: f64, x: &[f64], g: &mut [f64]) {
        g[0] = if self.fired.is_empty() { x[0] - 1e-16 } else { 1.0 };
    }
    fn on_event(&mut self, t: f64, _x: &mut [f64], _i: usize) -> (stiction::core::EventAction, &'static str) {
        self.fired.push(t);
        (stiction::core::EventAction::Continue, "guard")
    }
    fn next_tstop(&self, t: f64) -> Option<f64> {
        (t < 1.0).then_some(1.0)
    }
    fn on_tstop(&mut self, t: f64, _x: &mut [f64]) {
        self.stops.push(t);
    }
}

#[test]
fn regression_an_event_located_at_a_stop_instant_does_not_skip_it() {
    let mut sys = EventAtStop { fired: Vec::new(), stops: Vec::new() };
    let opts = Options {
        method: Method::Rk4,
        h: Some(0.25),
        fixed_step: true,
        sampling: Sampling::None,
        ..Options::default()
    };
    let sol = Simulator::new(opts).run(&mut sys, 0.0, &[1.0], 2.0);
    assert_eq!(sol.status, Status::Success);
    assert_eq!(sys.fired, [1.0], "the guard fires at the stop instant itself");
    assert_eq!(sys.stops, [1.0], "and the stop instant is still handled");
}
