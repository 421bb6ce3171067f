//! The true local error of every accepted step of the LuGre stick-slip rig (Table I, 30 s),
//! as the step-size controller would scale it: each step is redone from its start state by
//! Rodas5P at rtol 1e-14 / atol 1e-18 and the difference is normed like the controller's
//! estimate (RMS of `e_i / (atol + rtol max(|x_i|, |x_i'|))`), so a value above 1 is a step
//! that the embedded estimate accepted although its real error exceeded the tolerance.
//! Prints one line per step: index, start time [s], step [s], scaled true error, v at both
//! ends [m/s]; then a summary line on stderr.
//!
//! `cargo run --release --example rig_local_errors -- RTOL [rodas5p|rodasp|ros34pw2] [integral|pi|predictive]`
//! (atol = rtol·1e-2, as in bench/lugre_vs_scipy.py).

use stiction::model::presets::lugre_stick_slip_rig;
use stiction::sim::{Options, Sampling, Simulator};
use stiction::solve::{Method, StepControl, Tolerance};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let rtol: f64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(5e-9);
    let method = match args.get(2).map(String::as_str) {
        Some("rodasp") => Method::Rodasp,
        Some("ros34pw2") => Method::Ros34pw2,
        _ => Method::Rodas5p,
    };
    let step_control = match args.get(3).map(String::as_str) {
        Some("pi") => StepControl::Pi,
        Some("predictive") => StepControl::Predictive,
        _ => StepControl::Integral,
    };
    let atol = rtol * 1e-2;
    let tol = Tolerance { rtol, atol };
    let opts = Options { method, tol, step_control, sampling: Sampling::EverySteps, ..Options::default() };
    let mut sys = lugre_stick_slip_rig();
    let x0 = sys.initial_state(&[0.0, 0.0]);
    let sol = Simulator::new(opts).run(&mut sys, 0.0, &x0, 30.0);
    let exact = Simulator::new(Options {
        method: Method::Rodas5p,
        tol: Tolerance { rtol: 1e-14, atol: 1e-18 },
        sampling: Sampling::None,
        ..Options::default()
    });
    let n = sol.x.len();
    let (mut over, mut worst) = (0usize, 0.0f64);
    for k in 0..sol.t.len() - 1 {
        let (xa, xb): (Vec<f64>, Vec<f64>) = (0..n).map(|i| (sol.x[i][k], sol.x[i][k + 1])).unzip();
        let mut fresh = lugre_stick_slip_rig();
        let r = exact.run(&mut fresh, sol.t[k], &xa, sol.t[k + 1]);
        let e2: f64 = (0..n)
            .map(|i| {
                ((xb[i] - r.x[i].last().unwrap()) / (atol + rtol * xa[i].abs().max(xb[i].abs()))).powi(2)
            })
            .sum();
        let e = (e2 / n as f64).sqrt();
        (over, worst) = (over + usize::from(e > 1.0), worst.max(e));
        println!("{k} {:.9} {:.3e} {e:.3e} {:.3e} {:.3e}", sol.t[k], sol.t[k + 1] - sol.t[k], xa[1], xb[1]);
    }
    eprintln!(
        "{} ({step_control:?}): rtol {rtol:e}, {} accepted steps, {over} with a true local error above the tolerance, the worst {worst:.1} times it",
        method.name(),
        sol.t.len() - 1
    );
}
