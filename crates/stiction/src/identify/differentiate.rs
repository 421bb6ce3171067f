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

/// Derivatives by two local polynomials: the `long` window's where the motion is slow, the
/// `short` one's elsewhere. Returns `(v, a, slow)`, `slow` the count of samples that took
/// the long window.
///
/// A sample is slow when the short window's speed stays below `slow_below` at every sample
/// within half a long window of it. Why: presliding and creep move at micrometres per
/// second, where the short window's velocity noise (`σ_x/dt · w^{-3/2}`) is as large as the
/// velocity itself, and a friction law that reads `|v|` (LuGre's `ż = v − σ0|v|z/g(v)`)
/// turns that noise into a bias — `E|v + noise| > |v|` relaxes the bristle as if it slid.
/// Slow motion changes slowly, so a long window there costs no resolution, while break-away
/// and sticking keep the short one.
pub fn two_window(
    t: &[f64],
    x: &[f64],
    short: usize,
    long: usize,
    order: usize,
    slow_below: f64,
) -> (Vec<f64>, Vec<f64>, usize) {
    let (mut v, mut a) = derivatives(t, x, short, order);
    let (vl, al) = derivatives(t, x, long, order);
    let n = t.len();
    let reach = long / 2;
    // fast[i]: a sample within `reach` of i moves at or above `slow_below`
    let mut last_fast: Option<usize> = None;
    let mut near_fast = vec![false; n];
    for i in 0..n {
        if v[i].abs() >= slow_below {
            last_fast = Some(i);
        }
        near_fast[i] = last_fast.is_some_and(|j| i - j <= reach);
    }
    let mut next_fast: Option<usize> = None;
    let mut slow = 0;
    for i in (0..n).rev() {
        if v[i].abs() >= slow_below {
            next_fast = Some(i);
        }
        let fast = near_fast[i] || next_fast.is_some_and(|j| j - i <= reach);
        if !fast {
            v[i] = vl[i];
            a[i] = al[i];
            slow += 1;
        }
    }
    (v, a, slow)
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

    #[test]
    fn two_windows_take_the_long_one_only_far_from_fast_motion() {
        // at rest, then a ramp at 1 m/s from t = 1 s: the long window is taken only more
        // than half of it before the ramp starts
        let t: Vec<f64> = (0..2001).map(|k| k as f64 * 1e-3).collect();
        let x: Vec<f64> = t.iter().map(|&t| (t - 1.0).max(0.0)).collect();
        let (v, _, slow) = two_window(&t, &x, 11, 201, 2, 0.1);
        let first_fast = derivatives(&t, &x, 11, 2).0.iter().position(|v| v.abs() >= 0.1).unwrap();
        assert!((995..=1000).contains(&first_fast), "{first_fast}");
        assert_eq!(slow, first_fast - 100, "slow samples");
        assert_eq!(v[0], 0.0);
        assert!((v[1500] - 1.0).abs() < 1e-9, "{}", v[1500]);
    }
}
