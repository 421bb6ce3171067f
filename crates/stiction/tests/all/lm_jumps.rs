//! Jumps along the optimiser's path (`identify::jump`) on a valley with a known optimum.

use stiction::identify::lm::{minimise, Coordinate, Options, Problem};

/// Rosenbrock's valley as residuals `[k (y − x²), 1 − x]`: its floor `y = x²` is a
/// parabola, narrow for large `k`, and the full Gauss–Newton step leaves it by
/// `(1 − x)²`, so Levenberg–Marquardt walks along it in short steps.
struct Valley {
    k: f64,
}
impl Problem for Valley {
    fn measured(&self) -> &[f64] {
        &[0.0, 0.0]
    }
    fn predict(&self, p: &[f64]) -> Result<Vec<f64>, String> {
        Ok(vec![self.k * (p[1] - p[0] * p[0]), 1.0 - p[0]])
    }
}

#[test]
fn jumps_shorten_a_walk_along_a_narrow_valley_to_the_same_optimum() {
    let free = Coordinate { lo: f64::NEG_INFINITY, hi: f64::INFINITY, log: false };
    let coords = [free.clone(), free];
    let prob = Valley { k: 1e4 };
    let run = |jumps| {
        let opts = Options { jumps, max_iter: 100_000, ..Options::default() };
        minimise(&prob, &coords, &[-1.2, 1.44], &opts, &mut |_| {}).unwrap()
    };
    let (plain, jumping) = (run(false), run(true));
    for o in [&plain, &jumping] {
        assert!((o.p[0] - 1.0).abs() < 1e-8 && (o.p[1] - 1.0).abs() < 1e-8, "{:?}", o.p);
    }
    // plain: ~1000 iterations, ~3000 evaluations; with jumps fewer than half of them
    assert_eq!(plain.jumps_tried, 0);
    assert!(plain.iterations > 500, "{} iterations: no walk to shorten", plain.iterations);
    assert!(jumping.jumps_taken > 0 && jumping.jumps_taken <= jumping.jumps_tried);
    assert!(
        2 * jumping.evaluations < plain.evaluations,
        "{} evaluations with jumps, {} without",
        jumping.evaluations,
        plain.evaluations
    );
}
