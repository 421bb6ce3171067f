//! The rest that `experiments/lugre_observer_compensation.toml` (PID + the LuGre paper's
//! observer, k = 10) reaches is unstable to a forward velocity, as its comments say: the
//! closed loop linearised at that rest (a differenced Jacobian of the whole system, its
//! eigenvalues by nalgebra) has a mode growing at ~530 1/s for `v > 0` and none for `v < 0`,
//! because the observer then holds `ẑ ≈ 2.1 z` and its `σ1 ż̂` outweighs the bristles' `σ1 ż`.
//! (Checked independently with numpy on the same Jacobian when the comment was written.)

use crate::common;

use nalgebra::DMatrix;
use stiction::core::OdeSystem;
use stiction::sim::{Options, Sampling, Simulator};
use stiction::solve::{Method, Tolerance};

/// The largest real part of the eigenvalues of `∂f/∂x` at `x` with the velocity set to `v`.
fn growth_rate(sys: &dyn OdeSystem, t: f64, x: &[f64], v: f64) -> f64 {
    let n = x.len();
    let mut xb = x.to_vec();
    xb[1] = v;
    let mut f0 = vec![0.0; n];
    sys.rhs(t, &xb, &mut f0);
    let mut jac = DMatrix::zeros(n, n);
    for j in 0..n {
        // a velocity step well inside its side of v = 0, the others relative
        let d = if j == 1 { v.abs() * 1e-3 } else { (1e-7 * xb[j].abs()).max(1e-14) };
        let mut xp = xb.clone();
        xp[j] += d;
        let mut f1 = vec![0.0; n];
        sys.rhs(t, &xp, &mut f1);
        for i in 0..n {
            jac[(i, j)] = (f1[i] - f0[i]) / d;
        }
    }
    jac.complex_eigenvalues().iter().map(|c| c.re).fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn the_observer_compensated_rest_is_unstable_to_a_forward_velocity() {
    let src = std::fs::read_to_string(common::shipped("lugre_observer_compensation")).unwrap();
    let mut sc = stiction::scenario::parse(&src).unwrap().remove(0);
    assert_eq!(sc.system.state_names(), ["x", "v", "z", "integral_e", "z_hat"]);
    let o = Options {
        method: Method::Ros34pw2,
        tol: Tolerance { rtol: 1e-10, atol: 1e-14 },
        sampling: Sampling::None,
        ..Options::default()
    };
    let t = 13.8;
    let r = Simulator::new(o).run(&mut sc.system, sc.t0, &sc.x0, t);
    assert!(r.status.is_success());
    let x: Vec<f64> = r.x.iter().map(|c| *c.last().unwrap()).collect();
    // at rest on the set-point, the observer's state about twice the bristles'
    assert!((x[0] - 1.0).abs() < 1e-9 && x[1].abs() < 1e-9, "not at rest: {x:?}");
    let ratio = x[4] / x[2];
    assert!((1.9..2.3).contains(&ratio), "z_hat / z = {ratio}");
    let forward = growth_rate(&*sc.system, t, &x, 1e-9);
    let backward = growth_rate(&*sc.system, t, &x, -1e-9);
    assert!((400.0..700.0).contains(&forward), "forward growth rate {forward} 1/s");
    assert!(backward < 1e-3, "backward growth rate {backward} 1/s");
}
