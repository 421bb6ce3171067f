//! Velocity-weakening shapes shared by several models (written once).

/// Stribeck curve magnitude `Fc + (Fs − Fc) exp(−(|v|/vs)^δ)` [N].
#[inline]
pub fn stribeck(fc: f64, fs: f64, vs: f64, delta: f64, v: f64) -> f64 {
    let r = (v.abs() / vs).powf(delta);
    fc + (fs - fc) * (-r).exp()
}

/// `d/dv` of [`stribeck_gauss`]: `(Fs − Fc) e^{−(v/vs)²} (−2v/vs²)` [N·s/m] (analytic
/// Jacobians of the models built on it).
#[inline]
pub fn stribeck_gauss_slope(fc: f64, fs: f64, vs: f64, v: f64) -> f64 {
    let r = v / vs;
    (fs - fc) * (-r * r).exp() * (-2.0 * v / (vs * vs))
}

/// Gaussian Stribeck magnitude (δ = 2), the LuGre paper's `σ0 g(v)` [N].
#[inline]
pub fn stribeck_gauss(fc: f64, fs: f64, vs: f64, v: f64) -> f64 {
    let r = v / vs;
    fc + (fs - fc) * (-r * r).exp()
}
