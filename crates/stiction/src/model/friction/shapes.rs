//! Velocity-weakening shapes shared by several models (written once).

/// `e^{−a}`, returning the 0 that `exp` would return where it underflows (`a > 746`)
/// without calling it. Why: in steady sliding `(v/vs)²` is 1e4 and more, and glibc's
/// underflow path (errno, `xflow`) cost ~12 % of a LuGre rig run. Bit-identical to
/// `(-a).exp()` for every `a`, NaN included.
#[inline(always)]
pub fn exp_neg(a: f64) -> f64 {
    if a > 746.0 {
        0.0
    } else {
        (-a).exp()
    }
}

/// Stribeck curve magnitude `Fc + (Fs − Fc) exp(−(|v|/vs)^δ)` [N].
#[inline]
pub fn stribeck(fc: f64, fs: f64, vs: f64, delta: f64, v: f64) -> f64 {
    let r = (v.abs() / vs).powf(delta);
    fc + (fs - fc) * exp_neg(r)
}

/// [`stribeck_gauss`] and its slope `d/dv = (Fs − Fc) e^{−(v/vs)²} (−2v/vs²)` [N·s/m] from one
/// exponential (the analytic Jacobians of the models built on it need both; `exp` was ~12 %
/// of a LuGre rig run). The curve is bit-identical to [`stribeck_gauss`] (tested).
#[inline]
pub fn stribeck_gauss_and_slope(fc: f64, fs: f64, vs: f64, v: f64) -> (f64, f64) {
    let r = v * (1.0 / vs);
    let e = exp_neg(r * r);
    (fc + (fs - fc) * e, (fs - fc) * e * (-2.0 * v / (vs * vs)))
}

/// Gaussian Stribeck magnitude (δ = 2), the LuGre paper's `σ0 g(v)` [N].
///
/// `v · (1/vs)` rather than `v / vs`: the reciprocal depends on a parameter only and is formed
/// beside the chain of dependent operations from a stage's velocity to its rates, where a
/// division's latency (~13 cycles) sat; with the plants' `1/m` 0.92× the time per attempt of
/// a LuGre rig run (it differs from the quotient by ≤ 1 ulp).
#[inline]
pub fn stribeck_gauss(fc: f64, fs: f64, vs: f64, v: f64) -> f64 {
    let r = v * (1.0 / vs);
    fc + (fs - fc) * exp_neg(r * r)
}

#[cfg(test)]
mod tests {
    use super::{exp_neg, stribeck_gauss, stribeck_gauss_and_slope};

    #[test]
    fn one_exponential_gives_the_bits_of_the_curve_and_its_slope() {
        let (fc, fs, vs) = (1.0, 1.5, 0.001);
        for k in -4000i32..=4000 {
            let v = f64::from(k) * 1.37e-6 * (1.0 + f64::from(k.abs()) / 40.0);
            let (g, dg) = stribeck_gauss_and_slope(fc, fs, vs, v);
            assert_eq!(g.to_bits(), stribeck_gauss(fc, fs, vs, v).to_bits(), "v = {v:e}");
            let slope = (fs - fc) * (-(v * (1.0 / vs)).powi(2)).exp() * (-2.0 * v / (vs * vs));
            assert_eq!(dg.to_bits(), slope.to_bits(), "v = {v:e}");
        }
    }

    #[test]
    fn exp_neg_is_bit_identical_to_exp_across_the_underflow() {
        // every decade, the subnormal range and the thresholds
        let mut a: Vec<f64> = (-300..=300).map(|k| 10f64.powf(k as f64 / 100.0)).collect();
        a.extend((0..4000).map(|k| 700.0 + k as f64 * 0.0125));
        a.extend([0.0, -0.0, -1.0, 745.1332191019411, 745.1332191019412, 746.0, f64::INFINITY]);
        for &x in &a {
            assert_eq!(exp_neg(x).to_bits(), (-x).exp().to_bits(), "a = {x:e}");
        }
        assert!(exp_neg(f64::NAN).is_nan());
    }
}
