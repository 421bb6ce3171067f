//! Timing helper for `bench/lugre_vs_scipy.py`: runs the LuGre stick-slip rig (Table I, 30 s)
//! at a given tolerance `repeat` times and prints, as JSON, the median wall time and the
//! position sampled every 0.1 s.
//!
//! `cargo run --release --example lugre_rig_timing -- RTOL REPEAT [METHOD] [integral|pi|predictive] [ATOL]`
//! (ATOL defaults to RTOL·1e-2.)

use stiction::model::presets::lugre_stick_slip_rig;
use stiction::sim::{Options, Sampling, Simulator};
use stiction::solve::{Method, StepControl, Tolerance};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let rtol: f64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(1e-8);
    let repeat: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(5);
    let method = match args.get(3).map(String::as_str) {
        Some("dp5") => Method::Dp5,
        Some("bs3") => Method::Bs3,
        Some("rodasp") => Method::Rodasp,
        Some("rodas5p") => Method::Rodas5p,
        _ => Method::Ros34pw2,
    };
    let step_control = match args.get(4).map(String::as_str) {
        Some("pi") => StepControl::Pi,
        Some("predictive") => StepControl::Predictive,
        _ => StepControl::Integral,
    };
    let atol: f64 = args.get(5).and_then(|s| s.parse().ok()).unwrap_or(rtol * 1e-2);
    let opts = Options {
        method,
        tol: Tolerance { rtol, atol },
        sampling: Sampling::Interval(0.1),
        step_control,
        ..Options::default()
    };
    let sim = Simulator::new(opts);
    let mut walls = Vec::new();
    let mut last = None;
    for _ in 0..repeat.max(1) {
        let mut sys = lugre_stick_slip_rig();
        let x0 = sys.initial_state(&[0.0, 0.0]);
        let t0 = std::time::Instant::now();
        let sol = sim.run(&mut sys, 0.0, &x0, 30.0);
        walls.push(t0.elapsed().as_secs_f64());
        last = Some(sol);
    }
    walls.sort_by(f64::total_cmp);
    let sol = last.unwrap();
    let fmt = |v: &[f64]| v.iter().map(|x| format!("{x:.17e}")).collect::<Vec<_>>().join(",");
    println!(
        "{{\"method\":\"{}\",\"rtol\":{rtol:e},\"status\":\"{}\",\"wall_median_s\":{:e},\"steps\":{},\"rejected\":{},\"rhs_evals\":{},\"t\":[{}],\"x\":[{}]}}",
        method.name(),
        sol.status.name(),
        walls[walls.len() / 2],
        sol.stats.accepted,
        sol.stats.rejected,
        sol.stats.rhs_evals,
        fmt(&sol.t),
        fmt(&sol.x[0])
    );
}
