//! The noise floor of a measured signal, estimated without any model of the system.
//!
//! The measurement `y_i = s(t_i) + e_i` is cut into non-overlapping blocks of `w` consecutive
//! samples; in each block a polynomial of degree `d` in `t` is fitted by least squares and the
//! block's residual variance `s_b² = SSR_b / (w − d − 1)` is formed. A smooth signal leaves
//! (almost) nothing in `s_b²`; a block holding a fast event (a break-away, a reversal) leaves a
//! lot, so the blocks are combined by their **median** (corrected for the median of
//! `χ²_ν/ν`, Wilson–Hilferty: `(1 − 2/(9ν))³`). Several `(w, d)` are tried and the smallest
//! estimate is kept: leakage of the signal only ever raises an estimate.
//!
//! Only windows of 31 samples or more with degree ≥ 5 are used. Measured on 12 000 samples
//! (docs/identification.md): white noise gives 0.99–1.01 σ with every such window; noise
//! filtered to first order (`e_i = 0.9 e_{i−1} + …`, correlated over ~10 samples) 0.40 σ —
//! a polynomial over a short window follows slow noise, and noise correlated longer than the
//! window cannot be told from the signal by any model-free estimate; a 15-sample window would
//! give 0.34 σ. With the signal of a drive at 1e-7 of its range the best window leaves 1.4 σ.
//! So a residual of 3 × this floor is beyond white noise and beyond noise correlated over ~10
//! samples: the model leaves structure in the data.

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

/// `(window, degree)` pairs tried, shortest first.
pub const WINDOWS: [(usize, usize); 4] = [(31, 5), (61, 5), (61, 7), (121, 7)];

/// A model-free estimate of the measurement noise.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct NoiseFloor {
    /// Estimated standard deviation of the noise [unit of the signal].
    pub sigma: f64,
    /// The block length that gave it [samples].
    pub window: usize,
    /// The polynomial degree that gave it.
    pub degree: usize,
    /// Blocks combined.
    pub blocks: usize,
}

/// The noise floor of `y` sampled at `t` (`None` when fewer than two blocks of the shortest
/// window fit in the data).
pub fn noise_floor(t: &[f64], y: &[f64]) -> Option<NoiseFloor> {
    let mut best: Option<NoiseFloor> = None;
    for &(w, d) in &WINDOWS {
        let Some(sigma) = estimate(t, y, w, d) else { continue };
        if best.is_none_or(|b| sigma < b.sigma) {
            best = Some(NoiseFloor { sigma, window: w, degree: d, blocks: y.len() / w });
        }
    }
    best
}

/// The median-of-blocks estimate for one `(w, d)`.
fn estimate(t: &[f64], y: &[f64], w: usize, d: usize) -> Option<f64> {
    let blocks = y.len().min(t.len()) / w;
    if blocks < 2 {
        return None;
    }
    let nu = (w - d - 1) as f64;
    let mut s2: Vec<f64> =
        (0..blocks).filter_map(|b| block_variance(&t[b * w..][..w], &y[b * w..][..w], d)).collect();
    if s2.len() < 2 {
        return None;
    }
    let mid = s2.len() / 2;
    let (_, m, _) = s2.select_nth_unstable_by(mid, f64::total_cmp);
    let median_chi2 = (1.0 - 2.0 / (9.0 * nu)).powi(3);
    Some((*m / median_chi2).sqrt())
}

/// `SSR / (w − d − 1)` of a degree-`d` polynomial through one block (time centred and scaled
/// to [−1, 1]); `None` if the block is degenerate.
fn block_variance(t: &[f64], y: &[f64], d: usize) -> Option<f64> {
    let w = t.len();
    let (a, b) = (t[0], t[w - 1]);
    if !(b > a) {
        return None;
    }
    let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
    let v = DMatrix::from_fn(w, d + 1, |i, j| ((t[i] - mid) / half).powi(j as i32));
    let rhs = DVector::from_column_slice(y);
    // the normal equations: on [-1, 1] with d <= 7 they are well conditioned (cond < 1e6)
    let coef = (v.transpose() * &v).cholesky()?.solve(&(v.transpose() * &rhs));
    let r = rhs - v * coef;
    Some(r.norm_squared() / (w - d - 1) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::core::seeded::normals;

    #[test]
    fn white_noise_on_a_smooth_signal_with_kinks_is_found() {
        let n = 12_000;
        let t: Vec<f64> = (0..n).map(|i| i as f64 / 1000.0).collect();
        let e = normals(n, 7);
        for sigma in [1e-7, 1e-5] {
            // a sine and a kink every 1.3 s (|sin| has a jump in slope: a break-away)
            let y: Vec<f64> = t
                .iter()
                .zip(&e)
                .map(|(t, e)| 0.01 * (3.0 * t).sin() + 0.002 * (2.4 * t).sin().abs() + sigma * e)
                .collect();
            let f = noise_floor(&t, &y).unwrap();
            assert!((f.sigma / sigma - 1.0).abs() < 0.1, "sigma {sigma}: {f:?}");
        }
    }

    #[test]
    fn correlated_noise_reads_low_but_not_below_a_third() {
        // first-order filtered noise, correlation ~10 samples: the floor is 0.3-0.5 sigma
        let n = 12_000;
        let t: Vec<f64> = (0..n).map(|i| i as f64 * 1e-3).collect();
        let w = normals(n, 11);
        let mut e = vec![0.0; n];
        for i in 1..n {
            e[i] = 0.9 * e[i - 1] + (1.0f64 - 0.81).sqrt() * w[i];
        }
        let f = noise_floor(&t, &e).unwrap();
        assert!(f.sigma > 0.34 && f.sigma < 0.6, "{f:?}");
    }

    #[test]
    fn too_short_a_record_has_no_floor() {
        let t: Vec<f64> = (0..40).map(f64::from).collect();
        assert!(noise_floor(&t, &t).is_none());
    }
}
