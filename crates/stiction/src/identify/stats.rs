//! Statistics of a least-squares fit and the identifiability verdict.
//!
//! At the optimum `p̂` with Jacobian `J = ∂r/∂p` (n residuals, k parameters), residual
//! variance `s² = Σr²/(n − k)`, the covariance is `s² (JᵀJ)⁻¹`, computed through the SVD of
//! `J D` (`D` scales each column to unit norm) so that a rank-deficient fit gives infinite
//! standard errors instead of round-off. Confidence intervals are `p̂ ± t_{0.975, n−k} SE`.
//! The verdict names what the data cannot determine: the condition number of `J D` above
//! [`COND_LIMIT`], parameters whose 95 % interval is wider than their value, pairs correlated
//! beyond [`CORR_LIMIT`], and parameters held on a bound. Residuals of time series are
//! correlated more often than not: the intervals are then too narrow, and the verdict is
//! the more useful part — and beside the classical covariance the Newey–West one ([`super::hac`])
//! is given, whose intervals survive correlated residuals.
//!
//! Before any of that the verdict asks whether the model explains the data at all
//! ([`Diagnostics`]): the residual RMS against a model-free noise floor
//! ([`super::noise_floor`]) and the residuals' correlation time ([`super::whiteness`]). A fit
//! whose residual is 3 × the floor or more, or whose residuals stay correlated over more than
//! [`super::whiteness::TAU_LIMIT`] samples, is a **lack of fit** (code 2), never
//! "identifiable": its intervals assume a model that the data contradicts. A fit the
//! optimiser left at its iteration limit is **not converged** (code 3).

use super::noise_floor::NoiseFloor;
use super::whiteness::Whiteness;
use nalgebra::DMatrix;
use serde::Serialize;

/// A residual RMS of this many noise floors or more is a lack of fit.
pub const LACK_OF_FIT_RATIO: f64 = 3.0;
/// Residuals below this fraction of the measurement's range are not judged for lack of fit
/// (round-off and integration error of noise-free synthetic data).
pub const JUDGED_BELOW: f64 = 1e-9;

/// Condition number of the column-scaled Jacobian above which a fit is ill-conditioned.
pub const COND_LIMIT: f64 = 1e8;
/// Correlation beyond which two parameters are not separable.
pub const CORR_LIMIT: f64 = 0.99;

/// Goodness of fit on one window.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Goodness {
    /// Samples.
    pub n: usize,
    /// Root-mean-square residual [unit of the signal].
    pub rms: f64,
    /// Coefficient of determination `1 − SSR/SST`.
    pub r2: f64,
    /// RMS divided by the range (max − min) of the measurement.
    pub nrmse: f64,
}

impl Goodness {
    /// From residuals and the measurement they belong to.
    pub fn of(r: &[f64], y: &[f64]) -> Self {
        let n = r.len();
        let ssr: f64 = r.iter().map(|x| x * x).sum();
        let mean = y.iter().sum::<f64>() / n.max(1) as f64;
        let sst: f64 = y.iter().map(|y| (y - mean).powi(2)).sum();
        let rms = (ssr / n.max(1) as f64).sqrt();
        Goodness { n, rms, r2: 1.0 - ssr / sst, nrmse: rms / range(y) }
    }
}

/// `max − min` of a measurement.
fn range(y: &[f64]) -> f64 {
    let (lo, hi) = y.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    hi - lo
}

/// The statistics of the fitted parameters.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Statistics {
    /// Standard errors (natural units; `inf` where not determined).
    pub se: Vec<f64>,
    /// 95 % confidence intervals `[lo, hi]`.
    pub ci95: Vec<[f64; 2]>,
    /// Correlation matrix (row-major).
    pub correlation: Vec<Vec<f64>>,
    /// Condition number of the column-scaled Jacobian.
    pub condition: f64,
    /// Residual degrees of freedom `n − k`.
    pub dof: usize,
    /// Residual standard deviation `s`.
    pub sigma: f64,
    /// Newey–West standard errors ([`super::hac`]; natural units).
    pub se_hac: Vec<f64>,
    /// Their 95 % intervals.
    pub ci95_hac: Vec<[f64; 2]>,
    /// Lags of the Newey–West sum (0: residuals uncorrelated at lag one).
    pub hac_lags: usize,
}

/// What the residuals say about the model, independently of the parameters.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Diagnostics {
    /// Residual RMS on the fit window.
    pub rms: f64,
    /// Range (max − min) of the measurement on the fit window.
    pub range: f64,
    /// The model-free noise floor of the measurement (`None`: too few samples, or segment means).
    pub noise_floor: Option<NoiseFloor>,
    /// `rms / noise_floor.sigma`.
    pub residual_over_floor: Option<f64>,
    /// Whiteness of the residuals in time order.
    pub whiteness: Option<Whiteness>,
    /// Why the optimiser stopped.
    pub stop: &'static str,
}

impl Diagnostics {
    /// The diagnostics of residuals `r` of a measurement `y` at times `t` (`time_series`:
    /// consecutive samples of one signal, so that a floor and a correlation mean something).
    pub fn of(t: &[f64], y: &[f64], r: &[f64], time_series: bool, stop: &'static str) -> Self {
        let g = Goodness::of(r, y);
        let range = range(y);
        let noise_floor = if time_series { super::noise_floor::noise_floor(t, y) } else { None };
        let residual_over_floor = noise_floor.map(|f| g.rms / f.sigma);
        let whiteness = if time_series { super::whiteness::whiteness(r) } else { None };
        Diagnostics { rms: g.rms, range, noise_floor, residual_over_floor, whiteness, stop }
    }
    /// The model does not explain the data: the residual is beyond the noise floor, or the
    /// residuals hold slow structure.
    pub fn lack_of_fit(&self) -> bool {
        if !(self.rms > JUDGED_BELOW * self.range) {
            return false;
        }
        self.residual_over_floor.is_some_and(|q| !(q < LACK_OF_FIT_RATIO))
            || self.whiteness.as_ref().is_some_and(|w| w.fails_badly)
    }
}

/// The identifiability verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verdict {
    /// `"identifiable"`, `"ill_conditioned"`, `"lack_of_fit"`, `"not_converged"` or
    /// `"failed"` (no start could be evaluated).
    pub status: &'static str,
    /// 0 identifiable, 1 ill-conditioned, 2 lack of fit, 3 not converged, 4 failed (the JSON's
    /// numeric status; a lack of fit outranks the others, then not converged, then
    /// ill-conditioned).
    pub code: u8,
    /// The residual and noise diagnostics the status was judged by.
    pub diagnostics: Diagnostics,
    /// Parameters whose 95 % interval is wider than their value (or unbounded).
    pub undetermined: Vec<String>,
    /// Pairs correlated beyond [`CORR_LIMIT`], with the correlation.
    pub correlated: Vec<(String, String, f64)>,
    /// Parameters ending on a bound.
    pub at_bound: Vec<String>,
    /// The verdict in words, one sentence per finding.
    pub words: Vec<String>,
}

/// Statistics at the optimum: `j` is `∂r/∂p` (natural units), `r` the residuals.
pub fn statistics(j: &DMatrix<f64>, r: &[f64], p: &[f64]) -> Statistics {
    let (n, k) = j.shape();
    let dof = n.saturating_sub(k);
    let ssr: f64 = r.iter().map(|x| x * x).sum();
    let s2 = if dof > 0 { ssr / dof as f64 } else { f64::INFINITY };
    let norms: Vec<f64> = (0..k).map(|i| j.column(i).norm()).collect();
    let mut js = j.clone();
    for (i, nm) in norms.iter().enumerate() {
        if *nm > 0.0 {
            js.column_mut(i).scale_mut(1.0 / nm);
        }
    }
    let svd = js.svd(false, true);
    let sv = &svd.singular_values;
    let smax = sv.max();
    let smin = sv.min();
    let condition = if smin > 0.0 { smax / smin } else { f64::INFINITY };
    let vt = svd.v_t.as_ref().expect("v_t requested");
    // (JᵀJ)⁻¹ = D V Σ⁻² Vᵀ D, with singular values below round-off treated as zero
    let tiny = smax * 1e-14 * (n.max(k) as f64);
    let mut bread = DMatrix::zeros(k, k);
    for a in 0..k {
        for b in 0..k {
            let mut s = 0.0;
            for (m, &sig) in sv.iter().enumerate() {
                let w = if sig > tiny { 1.0 / (sig * sig) } else { f64::INFINITY };
                let term = vt[(m, a)] * vt[(m, b)];
                if term != 0.0 {
                    s += term * w;
                }
            }
            bread[(a, b)] = s / (norms[a] * norms[b]);
        }
    }
    let cov = &bread * s2;
    let (hac, hac_lags) = super::hac::newey_west(j, r, &bread);
    let se: Vec<f64> =
        (0..k).map(|i| if norms[i] > 0.0 { cov[(i, i)].sqrt() } else { f64::INFINITY }).collect();
    let tq = t_quantile_975(dof.max(1));
    let interval =
        |se: &[f64]| -> Vec<[f64; 2]> { p.iter().zip(se).map(|(p, s)| [p - tq * s, p + tq * s]).collect() };
    let ci95 = interval(&se);
    let se_hac: Vec<f64> = (0..k)
        .map(|i| if se[i].is_finite() && hac[(i, i)] >= 0.0 { hac[(i, i)].sqrt() } else { f64::INFINITY })
        .collect();
    let ci95_hac = interval(&se_hac);
    let correlation = (0..k)
        .map(|a| (0..k).map(|b| if a == b { 1.0 } else { cov[(a, b)] / (se[a] * se[b]) }).collect())
        .collect();
    Statistics { se, ci95, correlation, condition, dof, sigma: s2.sqrt(), se_hac, ci95_hac, hac_lags }
}

/// The verdict from the statistics (parameter `names`, values `p`, `at_bound` flags, and
/// the parameters whose sensitivity could not be evaluated).
pub fn verdict(
    names: &[String],
    p: &[f64],
    st: &Statistics,
    at_bound: &[bool],
    unevaluated: &[bool],
    diagnostics: Diagnostics,
) -> Verdict {
    let mut words = Vec::new();
    let lack = diagnostics.lack_of_fit();
    if lack {
        words.push(lack_of_fit_words(&diagnostics));
    }
    let unconverged = diagnostics.stop == "max_iter";
    if unconverged {
        words.push(
            "the optimiser stopped at its iteration limit (`fit.max_iter`): the fit has not converged and \
             may lie short of the optimum"
                .into(),
        );
    }
    for (n, _) in names.iter().zip(unevaluated).filter(|(_, u)| **u) {
        words.push(format!(
            "the sensitivity to `{n}` could not be evaluated (the model failed on both sides of the optimum): \
             its standard error and correlations are unknown"
        ));
    }
    // the wider of the classical and the Newey–West interval decides
    let tq = t_quantile_975(st.dof.max(1));
    // a parameter whose column could not be evaluated is named once, above, not again as
    // undetermined or correlated (its zero column would say so for the wrong reason)
    let known = |i: usize| !unevaluated.get(i).copied().unwrap_or(false);
    let undetermined: Vec<String> = (0..names.len())
        .filter(|&i| known(i) && !(tq * st.se[i].max(st.se_hac[i]) < p[i].abs()))
        .map(|i| names[i].clone())
        .collect();
    let mut correlated = Vec::new();
    for a in (0..names.len()).filter(|&a| known(a)) {
        for b in (a + 1..names.len()).filter(|&b| known(b)) {
            let c = st.correlation[a][b];
            if !(c.abs() <= CORR_LIMIT) {
                correlated.push((names[a].clone(), names[b].clone(), c));
            }
        }
    }
    let at: Vec<String> = names.iter().zip(at_bound).filter(|(_, b)| **b).map(|(n, _)| n.clone()).collect();
    if !(st.condition <= COND_LIMIT) && unevaluated.iter().all(|u| !u) {
        words.push(format!(
            "the Jacobian is ill-conditioned (condition number {:.3e} > {COND_LIMIT:e}): some combination \
             of parameters barely changes the output",
            st.condition
        ));
    }
    for n in &undetermined {
        words
            .push(format!("`{n}` is not determined by this data: its 95 % interval (the wider of the classical and the Newey–West one) is wider than its value"));
    }
    for (a, b, c) in &correlated {
        words.push(format!(
            "`{a}` and `{b}` are correlated ({c:+.4}): the data fixes a combination, not each"
        ));
    }
    for n in &at {
        words.push(format!("`{n}` ended on a bound: its value is set by the bound, not by the data"));
    }
    let bad = !words.is_empty();
    let judged = diagnostics.noise_floor.is_some() || diagnostics.whiteness.is_some();
    if !bad {
        words.push(if judged {
            "every parameter is determined: the residual is at the noise floor and white, intervals narrower \
             than the values, no pair beyond 0.99"
                .into()
        } else {
            "every parameter is determined: intervals narrower than the values, no pair beyond 0.99".into()
        });
    }
    if !judged {
        // said, but no finding: too few samples to tell a misfit from noise is not a misfit
        words.push(
            "the residuals were not judged against a noise floor (fewer than 62 samples in time order, or \
             segment means): a lack of fit would go unseen"
                .into(),
        );
    }
    let (status, code) = match (lack, unconverged, bad) {
        (true, _, _) => ("lack_of_fit", 2),
        (false, true, _) => ("not_converged", 3),
        (false, false, true) => ("ill_conditioned", 1),
        (false, false, false) => ("identifiable", 0),
    };
    Verdict { status, code, diagnostics, undetermined, correlated, at_bound: at, words }
}

/// The lack-of-fit finding in words, with the numbers it was judged by.
fn lack_of_fit_words(d: &Diagnostics) -> String {
    let mut why = Vec::new();
    if let (Some(q), Some(f)) = (d.residual_over_floor, d.noise_floor) {
        if !(q < LACK_OF_FIT_RATIO) {
            why.push(format!(
                "the residual RMS {:.3e} is {q:.1} times the noise floor {:.3e} of the measurement (limit {LACK_OF_FIT_RATIO})",
                d.rms, f.sigma
            ));
        }
    }
    if let Some(w) = d.whiteness.as_ref().filter(|w| w.fails_badly) {
        why.push(format!(
            "the residuals stay correlated over {:.0} samples (white: 1; limit {})",
            w.tau,
            super::whiteness::TAU_LIMIT
        ));
    }
    format!(
        "lack of fit: the model does not explain the data ({}); the intervals below assume it does and are not meaningful",
        why.join("; ")
    )
}

/// `t_{0.975, ν}` for ν = 1..30, from scipy.stats.t.ppf (a peer, not this code).
const T975: [f64; 30] = [
    12.706204736174694,
    4.302652729749462,
    3.1824463052837078,
    2.7764451051977934,
    2.5705818356363146,
    2.4469118511449786,
    2.364624251592784,
    2.306004135204166,
    2.262157162798205,
    2.228138851986274,
    2.200985160091639,
    2.1788128296672284,
    2.1603686564627913,
    2.144786687917804,
    2.131449545559776,
    2.1199052992212546,
    2.1098155778333156,
    2.1009220402410382,
    2.0930240544083087,
    2.085963447265864,
    2.0796138447276795,
    2.0738730679040254,
    2.0686576104190486,
    2.0638985616280245,
    2.0595385527532972,
    2.0555294386428735,
    2.0518305164802846,
    2.0484071417952454,
    2.045229642132703,
    2.0422724563012378,
];

/// The 97.5 % quantile of Student's t with `dof` degrees of freedom: tabled up to 30, then
/// the Cornish–Fisher expansion (Abramowitz & Stegun 26.7.5; error below 1e-7 from 30 on).
pub fn t_quantile_975(dof: usize) -> f64 {
    match dof {
        0 => f64::INFINITY,
        1..=30 => T975[dof - 1],
        _ => {
            let z: f64 = 1.959963984540054;
            let nu = dof as f64;
            let g1 = (z.powi(3) + z) / 4.0;
            let g2 = (5.0 * z.powi(5) + 16.0 * z.powi(3) + 3.0 * z) / 96.0;
            let g3 = (3.0 * z.powi(7) + 19.0 * z.powi(5) + 17.0 * z.powi(3) - 15.0 * z) / 384.0;
            let g4 =
                (79.0 * z.powi(9) + 776.0 * z.powi(7) + 1482.0 * z.powi(5) - 1920.0 * z.powi(3) - 945.0 * z)
                    / 92160.0;
            z + g1 / nu + g2 / nu.powi(2) + g3 / nu.powi(3) + g4 / nu.powi(4)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn t_quantiles_match_tables() {
        // scipy.stats.t.ppf(0.975, df); 30 checks the expansion against the table's last entry
        for (df, want, tol) in [
            (3, 3.1824463052837078, 1e-15),
            (31, 2.039513446396408, 1e-7),
            (40, 2.021075390306273, 1e-8),
            (100, 1.9839715185235518, 1e-10),
        ] {
            assert!((t_quantile_975(df) - want).abs() < tol, "{df}: {}", t_quantile_975(df));
        }
        let nu = 30.0f64;
        let z: f64 = 1.959963984540054;
        let cf = z
            + (z.powi(3) + z) / 4.0 / nu
            + (5.0 * z.powi(5) + 16.0 * z.powi(3) + 3.0 * z) / 96.0 / nu.powi(2);
        assert!((cf - T975[29]).abs() < 1e-4, "expansion and table meet at 30: {cf}");
    }

    #[test]
    fn straight_line_errors_match_the_textbook_formula() {
        // y = a + b x: SE(b) = s / sqrt(Σ (x - x̄)²)
        let x: Vec<f64> = (0..20).map(|k| k as f64).collect();
        let r: Vec<f64> = (0..20).map(|k| if k % 2 == 0 { 0.1 } else { -0.1 }).collect();
        let j = DMatrix::from_fn(20, 2, |i, c| if c == 0 { 1.0 } else { x[i] });
        let st = statistics(&j, &r, &[1.0, 2.0]);
        let s = (0.2f64 / 18.0).sqrt();
        let sxx: f64 = x.iter().map(|x| (x - 9.5).powi(2)).sum();
        assert!((st.se[1] - s / sxx.sqrt()).abs() < 1e-12 * st.se[1].max(1.0));
        // a duplicated column is flagged
        let jd = DMatrix::from_fn(20, 2, |i, _| x[i]);
        let sd = statistics(&jd, &r, &[1.0, 1.0]);
        let d = Diagnostics::of(&x, &x, &r, false, "cost");
        let v = verdict(&["a".into(), "b".into()], &[1.0, 1.0], &sd, &[false, false], &[false, false], d);
        assert_eq!(v.status, "ill_conditioned");
        assert!(sd.se[0].is_infinite() && v.undetermined.len() == 2, "{sd:?}");
    }
}
