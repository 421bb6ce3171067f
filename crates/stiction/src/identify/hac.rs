//! A covariance of least-squares estimates that survives correlated residuals: Newey–West.
//!
//! The classical `s² (JᵀJ)⁻¹` assumes white residuals; for residuals correlated in time it is
//! too small (by about the correlation time `τ` of [`super::whiteness`]). The
//! heteroskedasticity-and-autocorrelation-consistent sandwich (Newey & West, Econometrica 55,
//! 1987) is `B Ω B` with the bread `B = (JᵀJ)⁻¹` and the meat
//!
//! `Ω = n/(n−k) [Γ₀ + Σ_{l=1}^{L} (1 − l/(L+1)) (Γ_l + Γ_lᵀ)]`, `Γ_l = Σ_t g_t g_{t−l}ᵀ`,
//! `g_t = r_t J_t` (the score of sample `t`), Bartlett weights.
//!
//! The bandwidth `L` is Andrews' plug-in for the Bartlett kernel with an AR(1) model of the
//! residuals (Andrews, Econometrica 59, 1991, eqs. 5.3 and 6.4): `α = 4ρ²/(1 − ρ²)²`,
//! `L = 1.1447 (α n)^{1/3}` (ρ the lag-one autocorrelation, capped at 0.99), at most `n/4`
//! and [`MAX_LAGS`]: 117 lags for `ρ = 0.9`, `n = 12 000`.

use nalgebra::DMatrix;

/// Most lags of the sum (cost `n L k²`).
pub const MAX_LAGS: usize = 1000;

/// The bandwidth for residuals `r` (0 for white ones).
pub fn bandwidth(r: &[f64]) -> usize {
    let n = r.len();
    let c0: f64 = r.iter().map(|x| x * x).sum();
    if n < 8 || !(c0 > 0.0) {
        return 0;
    }
    let rho = (r[1..].iter().zip(r).map(|(a, b)| a * b).sum::<f64>() / c0).clamp(-0.99, 0.99);
    let alpha = 4.0 * rho * rho / (1.0 - rho * rho).powi(2);
    let l = 1.1447 * (alpha * n as f64).cbrt();
    (l.floor() as usize).min(n / 4).min(MAX_LAGS)
}

/// `B Ω B` for Jacobian `j` (n × k), residuals `r` and bread `b = (JᵀJ)⁻¹` (k × k; entries
/// may be infinite where a direction is not determined: those variances come out infinite),
/// and the lags used.
pub fn newey_west(j: &DMatrix<f64>, r: &[f64], b: &DMatrix<f64>) -> (DMatrix<f64>, usize) {
    let (n, k) = j.shape();
    let lags = bandwidth(r);
    let g = DMatrix::from_fn(n, k, |t, c| r[t] * j[(t, c)]);
    let mut omega = g.transpose() * &g;
    for l in 1..=lags {
        let gl = g.rows(l, n - l).transpose() * g.rows(0, n - l);
        let w = 1.0 - l as f64 / (lags + 1) as f64;
        omega += (&gl + gl.transpose()) * w;
    }
    omega *= n as f64 / n.saturating_sub(k).max(1) as f64;
    // B Ω B with ∞·0 read as ∞ where B is infinite (an undetermined direction)
    let mut out = DMatrix::zeros(k, k);
    for a in 0..k {
        for c in 0..k {
            let mut s = 0.0;
            for p in 0..k {
                for q in 0..k {
                    let term = b[(a, p)] * omega[(p, q)] * b[(q, c)];
                    s += if term.is_nan() { f64::INFINITY } else { term };
                }
            }
            out[(a, c)] = s;
        }
    }
    (out, lags)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn white_residuals_give_the_classical_covariance() {
        // a mean of n samples: J = 1, B = 1/n; with L = 0 the sandwich is Σr²/(n(n-1))
        let r: Vec<f64> = (0..1000).map(|i| if i % 3 == 0 { 1.0 } else { -0.5 }).collect();
        let n = r.len();
        let j = DMatrix::from_element(n, 1, 1.0);
        let b = DMatrix::from_element(1, 1, 1.0 / n as f64);
        let rho_lag0 = newey_west(&j, &r, &b);
        let ssr: f64 = r.iter().map(|x| x * x).sum();
        let lags = rho_lag0.1;
        // the pattern (+1, -.5, -.5) has lag-1 correlation -0.5: a few lags, not many
        assert!(lags < 30, "{lags}");
        assert!(rho_lag0.0[(0, 0)] > 0.0 && rho_lag0.0[(0, 0)] < 2.0 * ssr / (n * (n - 1)) as f64);
    }

    #[test]
    fn ar1_mean_variance_is_the_long_run_variance() {
        // the mean of AR(1) noise with a = 0.8: Var = σ²/n (1 + a)/(1 − a) = 9 σ²/n
        let n = 20_000;
        let z = crate::core::seeded::normals(n, 9);
        let mut e = vec![0.0; n];
        for i in 1..n {
            e[i] = 0.8 * e[i - 1] + (1.0f64 - 0.64).sqrt() * z[i];
        }
        let j = DMatrix::from_element(n, 1, 1.0);
        let b = DMatrix::from_element(1, 1, 1.0 / n as f64);
        let (v, _) = newey_west(&j, &e, &b);
        let want = 9.0 / n as f64;
        assert!((v[(0, 0)] / want - 1.0).abs() < 0.25, "{} vs {want}", v[(0, 0)]);
    }
}
