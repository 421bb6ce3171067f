//! Criterion bench: the LuGre stick-slip rig (Table I, 30 s simulated) with the default
//! stiff method at three tolerances, RODASP and Rodas5P at tight ones, and DP5 for comparison.
//!
//! `cargo bench -p stiction --bench lugre_rig`

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use stiction::model::presets::lugre_stick_slip_rig;
use stiction::sim::{Options, Sampling, Simulator};
use stiction::solve::{Method, Tolerance};

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("lugre_rig_30s");
    for (method, rtol) in [
        (Method::Ros34pw2, 1e-6),
        (Method::Ros34pw2, 1e-8),
        (Method::Ros34pw2, 1e-10),
        (Method::Rodasp, 1e-8),
        (Method::Rodas5p, 1e-8),
        (Method::Rodas5p, 1e-9),
        (Method::Dp5, 1e-8),
    ] {
        let opts = Options {
            method,
            tol: Tolerance { rtol, atol: rtol * 1e-2 },
            sampling: Sampling::None,
            ..Options::default()
        };
        let sim = Simulator::new(opts);
        g.bench_function(format!("{}_rtol{rtol:e}", method.name()), |b| {
            b.iter(|| {
                let mut sys = lugre_stick_slip_rig();
                let x0 = sys.initial_state(&[0.0, 0.0]);
                black_box(sim.run(&mut sys, 0.0, &x0, 30.0).last_state())
            })
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench
}
criterion_main!(benches);
