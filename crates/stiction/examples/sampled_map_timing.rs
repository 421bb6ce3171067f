//! Timing helper for `bench/sampled_map_vs_c.py`: steps the exact sampled-data map with
//! dry friction (P control, ZOH) `N` times from many starts and prints map steps per second,
//! single-threaded and over all rayon threads, as JSON.
//!
//! `cargo run --release --example sampled_map_timing -- N_STEPS STARTS`

use rayon::prelude::*;
use stiction::analysis::sampled_map::{MapState, SampledDrive};

fn run(d: &SampledDrive, x0: f64, n: usize) -> f64 {
    let mut s = MapState { x: x0, v: 0.0, pending: 0.0 };
    let mut acc = 0.0;
    d.iterate(&mut s, n, |_, st, _| {
        acc += st.x;
        true
    });
    acc
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(1_000_000);
    let starts: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(64);
    // case "mixed": settles into the dead zone (many stuck intervals); "sliding": tiny
    // friction, slow decay, almost every interval slides and reverses.
    // "undamped": c = 0 (parabolic intervals, no exp/log), F 1e-3, kp 1.
    let mut d = SampledDrive { m: 1.0, c: 0.1, f: 0.05, f_neg: None, kp: 4.0, kd: 0.0, ts: 0.05, delay: 0 };
    match args.get(3).map(String::as_str) {
        Some("sliding") => d.f = 1e-4,
        Some("undamped") => (d.c, d.f, d.kp) = (0.0, 1e-3, 1.0),
        _ => {}
    }
    let x0s: Vec<f64> = (0..starts).map(|k| 0.2 + 0.8 * k as f64 / starts as f64).collect();
    let mut walls = Vec::new();
    let mut check = 0.0;
    for _ in 0..5 {
        let t0 = std::time::Instant::now();
        check = x0s.iter().map(|&x0| run(&d, x0, n / starts)).sum::<f64>();
        walls.push(t0.elapsed().as_secs_f64());
    }
    let mut pwalls = Vec::new();
    let mut pcheck = 0.0;
    for _ in 0..5 {
        let t0 = std::time::Instant::now();
        pcheck = x0s.par_iter().map(|&x0| run(&d, x0, n / starts)).sum::<f64>();
        pwalls.push(t0.elapsed().as_secs_f64());
    }
    walls.sort_by(f64::total_cmp);
    pwalls.sort_by(f64::total_cmp);
    let steps = (n / starts * starts) as f64;
    println!(
        "{{\"steps\":{steps},\"checksum\":{check:.17e},\"par_checksum\":{pcheck:.17e},\"serial_steps_per_s\":{:e},\"parallel_steps_per_s\":{:e},\"threads\":{}}}",
        steps / walls[2],
        steps / pwalls[2],
        rayon::current_num_threads()
    );
}
