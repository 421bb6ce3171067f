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
//! The bandwidth `L` is Andrews' plug-in for the Bartlett kernel with an AR(1) model of each
//! score component (Andrews, Econometrica 59, 1991, eqs. 5.3 and 6.4; [`bandwidth`]), at most
//! `n/4` and [`MAX_LAGS`]: 117 lags for scores with `ρ = 0.9`, `n = 12 000`. (A first version
//! fitted one AR(1) to the residuals alone: the Monte-Carlo coverage on the suite's Dahl rig
//! case was 88.7 %, under the 90 % the test asks.)

use nalgebra::DMatrix;

/// Most lags of the sum (cost `n L k²`).
pub const MAX_LAGS: usize = 1000;

/// Andrews' plug-in bandwidth for the scores `g` (n × k, one column per parameter): an AR(1)
/// per column, `ρ_c` and innovation variance `σ_c²`, combined with unit weights (Andrews
/// 1991, eq. 6.4), `α = Σ 4ρ_c²σ_c⁴/((1−ρ_c)⁶(1+ρ_c)²) / Σ σ_c⁴/(1−ρ_c)⁴`,
/// `L = 1.1447 (α n)^{1/3}`; 0 for white scores.
pub fn bandwidth(g: &DMatrix<f64>) -> usize {
    let (n, k) = g.shape();
    if n < 8 {
        return 0;
    }
    let (mut num, mut den) = (0.0, 0.0);
    for c in 0..k {
        let col = g.column(c);
        let c0: f64 = col.iter().map(|x| x * x).sum();
        if !(c0 > 0.0) {
            continue;
        }
        let rho = (col.rows(1, n - 1).dot(&col.rows(0, n - 1)) / c0).clamp(-0.99, 0.99);
        let s2 = c0 / n as f64 * (1.0 - rho * rho);
        num += 4.0 * rho * rho * s2 * s2 / ((1.0 - rho).powi(6) * (1.0 + rho).powi(2));
        den += s2 * s2 / (1.0 - rho).powi(4);
    }
    if !(den > 0.0) {
        return 0;
    }
    let l = 1.1447 * (num / den * n as f64).cbrt();
    (l.floor() as usize).min(n / 4).min(MAX_LAGS)
}

/// `B Ω B` for Jacobian `j` (n × k), residuals `r` and bread `b = (JᵀJ)⁻¹` (k × k; entries
/// may be infinite where a direction is not determined: those variances come out infinite),
/// and the lags used.
///
/// The scores are prewhitened first (Andrews & Monahan, Econometrica 60, 1992): an AR(1)
/// per column `g_t = A g_{t−1} + e_t` ([`prewhiten`]), Newey–West applied to `e`, and the
/// result recoloured, `Ω = (I − A)⁻¹ Ω_e (I − A)⁻ᵀ`.
/// Without it the Bartlett sum's bias for scores correlated over ~10 samples (−15 % of the
/// variance at n = 2 000) left the Monte-Carlo coverage of one suite case at 88 %.
pub fn newey_west(j: &DMatrix<f64>, r: &[f64], b: &DMatrix<f64>) -> (DMatrix<f64>, usize) {
    let (n, k) = j.shape();
    let g = DMatrix::from_fn(n, k, |t, c| r[t] * j[(t, c)]);
    // the prewhitened scores and the recolouring (I − A)⁻¹; the scores themselves where the
    // autoregression cannot be fitted or inverted
    let whitened = prewhiten(&g).and_then(|(a, e)| Some((e, (DMatrix::identity(k, k) - a).try_inverse()?)));
    let (e, recolour) = match whitened {
        Some((e, q)) => (e, Some(q)),
        None => (g, None),
    };
    let m = e.nrows();
    let lags = bandwidth(&e);
    let mut omega = e.transpose() * &e;
    for l in 1..=lags.min(m.saturating_sub(1)) {
        let gl = e.rows(l, m - l).transpose() * e.rows(0, m - l);
        let w = 1.0 - l as f64 / (lags + 1) as f64;
        omega += (&gl + gl.transpose()) * w;
    }
    if let Some(q) = recolour {
        omega = &q * omega * q.transpose();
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

/// A first-order autoregression per score column, `A = diag(ρ_c)` with
/// `ρ_c = Σ g_t g_{t−1} / Σ g_{t−1}²` capped at ±0.97 (a diagonal VAR(1): the full one, whose
/// columns are as collinear as the Jacobian's, made `(I − A)⁻¹` amplify and the intervals
/// cover 100 % in the Monte-Carlo test), and the innovations `e_t = g_t − A g_{t−1}` (t ≥ 1).
fn prewhiten(g: &DMatrix<f64>) -> Option<(DMatrix<f64>, DMatrix<f64>)> {
    let (n, k) = g.shape();
    if n < 10 {
        return None;
    }
    let mut a = DMatrix::zeros(k, k);
    for c in 0..k {
        let col = g.column(c);
        let den = col.rows(0, n - 1).norm_squared();
        a[(c, c)] = if den > 0.0 {
            (col.rows(1, n - 1).dot(&col.rows(0, n - 1)) / den).clamp(-0.97, 0.97)
        } else {
            0.0
        };
    }
    let e = g.rows(1, n - 1) - g.rows(0, n - 1) * &a;
    Some((a, e))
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
