//! Simulate the LuGre paper's stick-slip rig (Figs. 5-6, Table I) and print the stick-slip
//! period and the events (slip onset / stick, where the velocity crosses a small threshold,
//! located exactly on the dense output).
//!
//! `cargo run --release --example lugre_stick_slip`

use stiction::analysis::crossings::Crossings;
use stiction::analysis::period::from_crossings;
use stiction::model::presets::lugre_stick_slip_rig;
use stiction::sim::{Options, Sampling, Simulator};
use stiction::solve::Tolerance;

fn main() {
    let mut sys = lugre_stick_slip_rig();
    for w in sys.warnings() {
        println!("warning: {w}");
    }
    let x0 = sys.initial_state(&[0.0, 0.0]);
    let threshold = 1e-3; // m/s: "sliding" above, "sticking" below
    let mut cx = Crossings::new(&mut sys, 1, threshold);
    let rtol: f64 = std::env::var("RTOL").ok().and_then(|s| s.parse().ok()).unwrap_or(1e-8);
    let opts = Options {
        tol: Tolerance { rtol, atol: rtol * 1e-2 },
        sampling: Sampling::None,
        ..Options::default()
    };
    let t0 = std::time::Instant::now();
    let sol = Simulator::new(opts).run(&mut cx, 0.0, &x0, 30.0);
    let wall = t0.elapsed().as_secs_f64();
    println!("status: {} ({:?}); wall {:.2} ms", sol.status.name(), sol.stats, wall * 1e3);
    match from_crossings(&cx.up(0), 1) {
        Some(p) => {
            println!("stick-slip period: {:.9} s (std {:.1e} s over {} cycles)", p.mean, p.std, p.cycles)
        }
        None => println!("no periodic stick-slip found"),
    }
    println!("events (|v| = {threshold} m/s):");
    let mut ev: Vec<(f64, &str)> = cx
        .up(0)
        .into_iter()
        .map(|t| (t, "slip"))
        .chain(cx.down(0).into_iter().map(|t| (t, "stick")))
        .collect();
    ev.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (t, k) in ev {
        println!("  t = {t:12.6} s  {k}");
    }
}
