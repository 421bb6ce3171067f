//! Velocity from sampled position: the local-polynomial (Savitzky–Golay) derivative.
//!
//! At each sample a polynomial of degree `order` is fitted by least squares to the `window`
//! samples centred on it (shifted inwards at the ends), on the actual time stamps, and its
//! slope at the sample is the velocity. Why this one: a plain difference of a position
//! quantised to `q` (an encoder count, 0.1 µm in the tribometer data) at interval `dt` has
//! noise of order `q/dt` per sample; the slope of a fit through `w` samples averages it down
//! by about `w^{3/2}` and is symmetric, so it adds no lag. Fitting on the time stamps, not on
//! sample indices, keeps the derivative right across the gaps of real logs (the tribometer
//! file has a few 10 ms gaps in a 5 ms series). A smoothing spline would also do; it needs a
//! smoothing weight where this needs a window length, which is easier to reason about in
//! samples of an encoder step.

/// Slope of the local least-squares polynomial at every sample.
///
/// Requires `t.len() >= window`, `window` odd and `order + 2 <= window` (checked by the
/// caller's spec).
pub fn local_polynomial(t: &[f64], x: &[f64], window: usize, order: usize) -> Vec<f64> {
    derivatives(t, x, window, order).0
}

/// First and second derivative of the local least-squares polynomial at every sample (the
/// second is zero for `order` 1).
pub fn derivatives(t: &[f64], x: &[f64], window: usize, order: usize) -> (Vec<f64>, Vec<f64>) {
    let n = t.len();
    let h = window / 2;
    let m = order + 1;
    let mut out = Vec::with_capacity(n);
    let mut second = Vec::with_capacity(n);
    for i in 0..n {
        let lo = i.saturating_sub(h).min(n - window);
        let (ts, xs) = (&t[lo..lo + window], &x[lo..lo + window]);
        // powers of the scaled offset s = (t - t_i)/span keep the normal equations conditioned
        let span = (ts[window - 1] - ts[0]).max(f64::MIN_POSITIVE);
        let mut a = [[0.0f64; 5]; 5];
        let mut b = [0.0f64; 5];
        for (tk, xk) in ts.iter().zip(xs) {
            let s = (tk - t[i]) / span;
            let mut p = [1.0f64; 9];
            for j in 1..2 * m - 1 {
                p[j] = p[j - 1] * s;
            }
            for r in 0..m {
                for c in 0..m {
                    a[r][c] += p[r + c];
                }
                b[r] += p[r] * xk;
            }
        }
        let coef = solve_small(&mut a, &mut b, m);
        out.push(coef[1] / span);
        second.push(if m > 2 { 2.0 * coef[2] / (span * span) } else { 0.0 });
    }
    (out, second)
}

/// Solve the `m × m` system by Gaussian elimination with partial pivoting (m ≤ 5).
fn solve_small(a: &mut [[f64; 5]; 5], b: &mut [f64; 5], m: usize) -> [f64; 5] {
    for c in 0..m {
        let p = (c..m).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs())).unwrap_or(c);
        a.swap(c, p);
        b.swap(c, p);
        for r in c + 1..m {
            let f = a[r][c] / a[c][c];
            for k in c..m {
                a[r][k] -= f * a[c][k];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = [0.0; 5];
    for r in (0..m).rev() {
        let s: f64 = (r + 1..m).map(|k| a[r][k] * x[k]).sum();
        x[r] = (b[r] - s) / a[r][r];
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_on_polynomials_of_its_order_even_on_uneven_times() {
        // times with a gap; a quadratic is differentiated exactly by an order-2 fit
        let t: Vec<f64> = (0..40).map(|k| k as f64 * 0.005 + if k > 20 { 0.01 } else { 0.0 }).collect();
        let x: Vec<f64> = t.iter().map(|t| 0.3 - 2.0 * t + 5.0 * t * t).collect();
        let (v, a) = derivatives(&t, &x, 11, 2);
        for ((tk, vk), ak) in t.iter().zip(&v).zip(&a) {
            assert!((vk - (-2.0 + 10.0 * tk)).abs() < 1e-9, "{tk}: {vk}");
            assert!((ak - 10.0).abs() < 1e-6, "{tk}: {ak}");
        }
    }

    #[test]
    fn quantised_position_gives_a_smooth_velocity() {
        // 0.2 mm/s sampled at 5 ms, quantised to 0.1 µm: a plain difference is off by up to
        // 1e-7/5e-3 = 2e-5 m/s (10 %); the window-21 slope stays within 1 %
        let q = 1e-7;
        let t: Vec<f64> = (0..400).map(|k| k as f64 * 0.005).collect();
        let x: Vec<f64> = t.iter().map(|t| (2e-4 * t / q).round() * q).collect();
        let v = local_polynomial(&t, &x, 21, 2);
        let worst = v.iter().map(|v| (v - 2e-4).abs()).fold(0.0, f64::max);
        assert!(worst < 2e-6, "worst {worst}");
    }
}
