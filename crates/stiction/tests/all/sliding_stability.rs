//! `[analysis.sliding_stability]` against the Jacobian of LuGre steady sliding on the rig
//! written out by hand: with `a = σ0 vp/g`, `q = vp g'(vp)/g(vp)`, in (s, v, z),
//!   ṡ = −v,  v̇ = (k s − F)/m,  ż = v − σ0|v| z/g,  F = σ0 z + σ1 ż + σ2 v
//!   J = [[0, −1, 0], [k/m, −(σ1 q + σ2)/m, −(σ0 − σ1 a)/m], [0, q, −a]].
//! Near vs the Stribeck slope makes sliding unstable; at the paper's vp = 0.1 m/s (far above
//! vs = 1e-3) steady sliding is linearly stable although the rig, started at rest, sticks and
//! slips: the cycle there coexists with stable sliding.

use stiction::analyses::SlidingStabilityResult;
use stiction::Experiment;

fn hand(vp: f64) -> Vec<[f64; 2]> {
    let (m, k, s0, s1, s2, fc, fs, vs) = (1.0, 2.0, 1e5, 1e5f64.sqrt(), 0.4, 1.0, 1.5, 1e-3);
    let e = (-(vp / vs).powi(2)).exp();
    let g = fc + (fs - fc) * e;
    let gp = (fs - fc) * (-2.0 * vp / (vs * vs)) * e;
    let (a, q) = (s0 * vp / g, vp * gp / g);
    let j = nalgebra::DMatrix::from_row_slice(
        3,
        3,
        &[0.0, -1.0, 0.0, k / m, -(s1 * q + s2) / m, -(s0 - s1 * a) / m, 0.0, q, -a],
    );
    let mut ev: Vec<[f64; 2]> = j.complex_eigenvalues().iter().map(|c| [c.re, c.im]).collect();
    ev.sort_by(|a, b| b[0].total_cmp(&a[0]).then(b[1].total_cmp(&a[1])));
    ev
}

fn analysed(vp: f64) -> SlidingStabilityResult {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../experiments/lugre_stick_slip.toml");
    let r = Experiment::from_file(path)
        .unwrap()
        .with("plant.vp", vp)
        .unwrap()
        .with("experiment.t_end", 1.0)
        .unwrap()
        .with("analysis.sliding_stability.settle_s", 10.0)
        .unwrap()
        .run()
        .unwrap();
    r.analysis.get::<SlidingStabilityResult>().expect("result").clone()
}

#[test]
fn eigenvalues_match_the_hand_jacobian_and_the_stribeck_slope_destabilises() {
    for vp in [1e-3, 2e-3, 0.1] {
        let got = analysed(vp);
        let want = hand(vp);
        assert_eq!(got.eigenvalues.len(), 3);
        for (g, w) in got.eigenvalues.iter().zip(&want) {
            let scale = w[0].hypot(w[1]).max(1e-3);
            assert!(
                (g[0] - w[0]).abs() < 1e-5 * scale && (g[1] - w[1]).abs() < 1e-5 * scale,
                "vp {vp}: {g:?} vs {w:?}"
            );
        }
    }
    assert!(!analysed(1e-3).stable, "negative Stribeck slope at vs: unstable");
    let fast = analysed(0.1);
    assert!(fast.stable && (fast.steady_force - (1.0 + 0.4 * 0.1)).abs() < 1e-9, "{fast:?}");
}
