//! Are a fit's residuals white? The normalised autocorrelation, its integrated correlation
//! time, and the Ljung–Box statistic.
//!
//! `ρ̂(k) = Σ_{i>k} r_i r_{i−k} / Σ r_i²` (Box, Jenkins & Reinsel, *Time Series Analysis*,
//! §2.1.6); for white residuals `ρ̂(k) ≈ N(0, 1/n)`, so ±1.96/√n bounds 95 % of the lags.
//! The Ljung–Box statistic `Q = n (n+2) Σ_{k=1}^{h} ρ̂(k)²/(n − k)` is `χ²_h` for white
//! residuals (Ljung & Box, Biometrika 65, 1978); its p-value is given, but with 10⁴ samples it
//! rejects any noise that is not perfectly white, so it is reported, not judged by.
//!
//! What the verdict judges by is the **integrated correlation time**
//! `τ = 1 + 2 Σ_{k=1}^{M} ρ̂(k)` with Sokal's automatic window (the smallest `M ≥ 5 τ(M)`;
//! A. Sokal, *Monte Carlo methods in statistical mechanics*, 1997): 1 for white residuals,
//! `(1 + a)/(1 − a)` = 19 samples for first-order filtered noise with `a = 0.9`, and hundreds
//! to thousands where the model leaves slow structure (a drift, a missed stick, a wrong level).
//! [`TAU_LIMIT`] separates the two.

use serde::Serialize;

/// Correlation time [samples] beyond which residuals fail whiteness badly: the model leaves
/// structure slower than any plausible sensor noise (first-order filtered noise correlated
/// over ~10 samples has τ = 19).
pub const TAU_LIMIT: f64 = 50.0;

/// Lags of the Ljung–Box statistic.
pub const LB_LAGS: usize = 20;

/// Whiteness of a residual sequence.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Whiteness {
    /// Samples.
    pub n: usize,
    /// `ρ̂(1)`, the lag-one autocorrelation.
    pub lag1: f64,
    /// The 95 % bound `1.96/√n` of `ρ̂(k)` for white residuals.
    pub bound: f64,
    /// Of lags 1..=[`LB_LAGS`], the fraction outside the bound (≈ 0.05 when white).
    pub outside: f64,
    /// Integrated correlation time `τ` [samples] (1 when white; a lower bound above 200,
    /// where the window is cut at 1 000 lags).
    pub tau: f64,
    /// Ljung–Box `Q` over [`LB_LAGS`] lags.
    pub ljung_box: f64,
    /// Its p-value under `χ²_h` (Wilson–Hilferty).
    pub p_value: f64,
    /// `τ > TAU_LIMIT`: the residuals hold structure the model did not explain.
    pub fails_badly: bool,
}

/// The whiteness of `r` (`None` with fewer than `2·LB_LAGS` samples or zero residuals).
pub fn whiteness(r: &[f64]) -> Option<Whiteness> {
    let n = r.len();
    if n < 2 * LB_LAGS {
        return None;
    }
    let mean = r.iter().sum::<f64>() / n as f64;
    let c: Vec<f64> = r.iter().map(|x| x - mean).collect();
    let c0: f64 = c.iter().map(|x| x * x).sum();
    if !(c0 > 0.0) {
        return None;
    }
    let rho = |k: usize| c[k..].iter().zip(&c).map(|(a, b)| a * b).sum::<f64>() / c0;
    let nf = n as f64;
    let bound = 1.96 / nf.sqrt();
    let mut q = 0.0;
    let mut outside = 0usize;
    let mut tau = 1.0;
    let mut window_closed = false;
    // beyond 1 000 lags an unclosed window already means tau > 200: far past the limit
    let max_lag = (n / 4).min(1000);
    let mut lag1 = 0.0;
    let mut k = 1;
    while k <= max_lag && (k <= LB_LAGS || !window_closed) {
        let p = rho(k);
        if k == 1 {
            lag1 = p;
        }
        if k <= LB_LAGS {
            q += p * p / (nf - k as f64);
            outside += usize::from(p.abs() > bound);
        }
        if !window_closed {
            tau += 2.0 * p;
            window_closed = k as f64 >= 5.0 * tau;
        }
        k += 1;
    }
    let q = nf * (nf + 2.0) * q;
    Some(Whiteness {
        n,
        lag1,
        bound,
        outside: outside as f64 / LB_LAGS as f64,
        tau,
        ljung_box: q,
        p_value: chi2_sf(q, LB_LAGS as f64),
        fails_badly: tau > TAU_LIMIT,
    })
}

/// Upper tail of `χ²_ν` at `q` by Wilson–Hilferty's cube-root normal approximation
/// (Johnson, Kotz & Balakrishnan, vol. 1, §18.5; absolute error below 1e-3 for ν ≥ 10).
fn chi2_sf(q: f64, nu: f64) -> f64 {
    let z = ((q / nu).cbrt() - (1.0 - 2.0 / (9.0 * nu))) / (2.0 / (9.0 * nu)).sqrt();
    0.5 * erfc(z / std::f64::consts::SQRT_2)
}

/// Complementary error function (Numerical Recipes' Chebyshev fit `erfcc`, fractional error
/// below 1.2e-7 everywhere).
fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.26551223
        + t * (1.00002368
            + t * (0.37409196
                + t * (0.09678418
                    + t * (-0.18628806
                        + t * (0.27886807
                            + t * (-1.13520398 + t * (1.48851587 + t * (-0.82215223 + t * 0.17087277))))))));
    let r = t * poly.exp();
    if x >= 0.0 {
        r
    } else {
        2.0 - r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::core::seeded::normals;

    #[test]
    fn erfc_and_chi2_tail_match_scipy() {
        // scipy.special.erfc, scipy.stats.chi2.sf
        assert!((erfc(0.5) - 0.4795001221869535).abs() < 2e-7);
        assert!((erfc(-1.2) - 1.9103139782296354).abs() < 2e-7);
        assert!((chi2_sf(31.410432844230918, 20.0) - 0.05).abs() < 1e-3);
        assert!((chi2_sf(20.0, 20.0) - 0.4579297144718523).abs() < 2e-3);
    }

    #[test]
    fn white_is_white_and_filtered_noise_is_not_lack_of_fit() {
        let e = normals(10_000, 3);
        let w = whiteness(&e).unwrap();
        assert!(w.tau < 1.5 && !w.fails_badly && w.lag1.abs() < 3.0 * w.bound, "{w:?}");
        assert!(w.p_value > 0.001, "{w:?}");
        let mut f = vec![0.0; e.len()];
        for i in 1..e.len() {
            f[i] = 0.9 * f[i - 1] + e[i];
        }
        let w = whiteness(&f).unwrap();
        // tau = (1 + a)/(1 - a) = 19 for a = 0.9
        assert!((w.tau - 19.0).abs() < 5.0 && !w.fails_badly && w.p_value < 1e-6, "{w:?}");
    }

    #[test]
    fn slow_structure_fails_badly() {
        // a misfit of the noise's size, slow (a period of 2 000 samples), on white noise
        let e = normals(10_000, 5);
        let r: Vec<f64> = e
            .iter()
            .enumerate()
            .map(|(i, e)| e + (i as f64 * std::f64::consts::TAU / 2000.0).sin())
            .collect();
        let w = whiteness(&r).unwrap();
        assert!(w.fails_badly, "{w:?}");
    }
}
