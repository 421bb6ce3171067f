//! The Rust side of `bench/python_vs_rust.py`: the median wall time of building and running
//! an experiment from its text (`Experiment::from_toml(text)?.run()`), the work
//! `stiction.run(text)` does in Python besides its own overhead.
//!
//! `cargo run --release --example run_timing -- FILE [REPEATS]` prints `median_us=...`.

use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let path = args.next().ok_or("usage: run_timing FILE [REPEATS]")?;
    let repeats: usize = args.next().map_or(Ok(2000), |s| s.parse())?;
    let text = std::fs::read_to_string(&path)?;
    let mut times = Vec::with_capacity(repeats);
    let mut rows = 0;
    for _ in 0..repeats {
        let t0 = Instant::now();
        let r = stiction::Experiment::from_toml(&text)?.run()?;
        times.push(t0.elapsed().as_secs_f64());
        rows = r.t().len();
    }
    times.sort_by(f64::total_cmp);
    println!("median_us={:.3} rows={rows}", times[repeats / 2] * 1e6);
    Ok(())
}
