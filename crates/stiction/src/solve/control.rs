//! Error norms and step-size control.

/// Mixed absolute/relative tolerance: component `i` is scaled by `atol + rtol·max(|x0_i|, |x1_i|)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// Relative tolerance [-].
    pub rtol: f64,
    /// Absolute tolerance [state units].
    pub atol: f64,
}

impl Default for Tolerance {
    fn default() -> Self {
        Tolerance { rtol: 1e-8, atol: 1e-10 }
    }
}

impl Tolerance {
    /// RMS norm of `err` scaled componentwise (Hairer–Wanner II, IV.8).
    pub fn norm(&self, err: &[f64], x0: &[f64], x1: &[f64]) -> f64 {
        let mut s = 0.0;
        for i in 0..err.len() {
            let sc = self.atol + self.rtol * x0[i].abs().max(x1[i].abs());
            let r = err[i] / sc;
            s += r * r;
        }
        (s / err.len().max(1) as f64).sqrt()
    }
}

const SAFETY: f64 = 0.9;
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 5.0;

/// How an adaptive method chooses its next step.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash)]
pub enum StepControl {
    /// The elementary (integral) controller `0.9 err^{−1/(q+1)}`.
    #[default]
    Integral,
    /// The PI controller of Gustafsson (Hairer–Nørsett–Wanner I, IV.2): after an accepted
    /// step, `0.9 err^{−0.7/(q+1)} err_prev^{0.4/(q+1)}` — smoother step sequences where the
    /// error estimate oscillates; after a rejection the integral one.
    Pi,
    /// Gustafsson's predictive controller for stiff methods (as in Hairer–Wanner's RODAS and
    /// RADAU5, HW II IV.8): after an accepted step, the smaller of the integral factor and
    /// `0.9 (h/h_prev) (err_prev/err²)^{1/(q+1)}`, which sees an error that grows from step
    /// to step (an approaching break-away) and shortens the step before it is rejected.
    Predictive,
}

/// The PI factor from this accepted step's error `err` and the previous accepted step's
/// `err_prev` (both floored at 1e-4, as Hairer's codes do), clamped as [`step_factor`].
pub fn pi_factor(err: f64, err_prev: f64, q: u32) -> f64 {
    if !err.is_finite() {
        return 0.25;
    }
    let k = q as f64 + 1.0;
    (SAFETY * err.max(1e-4).powf(-0.7 / k) * err_prev.max(1e-4).powf(0.4 / k)).clamp(FAC_MIN, FAC_MAX)
}

/// The predictive factor from the ratio `h/h_prev` of this accepted step to the previous
/// one and their errors (the previous floored at 1e-2 as in RODAS), clamped as
/// [`step_factor`].
pub fn predictive_factor(ratio: f64, err: f64, err_prev: f64, q: u32) -> f64 {
    if !err.is_finite() || !ratio.is_finite() {
        return 0.25;
    }
    let k = q as f64 + 1.0;
    let e = err.max(1e-10);
    (SAFETY * ratio * (err_prev.max(1e-2) / (e * e)).powf(1.0 / k)).clamp(FAC_MIN, FAC_MAX)
}

/// The predictive controller's factor after an accepted step: the smaller of
/// [`step_factor`] and [`predictive_factor`], with one root instead of two. Why: the roots
/// are `powf` for Rodas5P (`k = 5`), two per accepted step were ~5 % of a LuGre rig run. The
/// integral factor `0.9 err^{−1/k}` is the smaller exactly when `err < (h/h_prev)^k err_prev`
/// (raise both to the power `k`), so only the smaller one is formed; the result is the bits of
/// the two-root minimum except where the two factors agree to rounding (tested).
pub fn predictive_step(ratio: f64, err: f64, err_prev: f64, q: u32, after_reject: bool) -> f64 {
    if !err.is_finite() || !ratio.is_finite() {
        return step_factor(err, q, after_reject).min(0.25);
    }
    // at or below the edge the integral factor is its cap, reached without a root; above it
    // (where err > edge ≥ 1e-10, the predictive formula's floor on err does not apply) the
    // comparison picks the smaller factor
    if err > growth_edge(q) && err < ratio.powi(q as i32 + 1) * err_prev.max(1e-2) {
        step_factor(err, q, after_reject)
    } else {
        predictive_factor(ratio, err, err_prev, q).min(if after_reject { 1.0 } else { FAC_MAX })
    }
}

/// The error at or below which [`step_factor`]'s growth is clamped to `FAC_MAX` anyway:
/// `(SAFETY/FAC_MAX)^(q+1)`, less a margin of 1e-12 that no root's rounding can cross.
fn growth_edge(q: u32) -> f64 {
    (SAFETY / FAC_MAX).powi(q as i32 + 1) * (1.0 - 1e-12)
}

/// `err^(−1/k)`: by square roots for k = 4 (the Rosenbrock methods' embedded order 3) and
/// the cube root for k = 3, `powf` otherwise. Why: one `powf` per attempt was 3–5 % of a
/// stiff run (perf: the LuGre rig, the FRF); `sqrt` is a single instruction. Equal to `powf`
/// within a few ulps (tested), which moves a step size by ~1e-16 relative.
#[inline]
pub fn inverse_root(err: f64, k: u32) -> f64 {
    match k {
        4 => 1.0 / err.sqrt().sqrt(),
        3 => 1.0 / err.cbrt(),
        _ => err.powf(-1.0 / k as f64),
    }
}

/// Factor for the next step size from a scaled error norm `err` (≤ 1 accepted), the error
/// order `q` and whether the last attempt was a rejection (then no growth).
pub fn step_factor(err: f64, q: u32, after_reject: bool) -> f64 {
    if !err.is_finite() {
        return 0.25;
    }
    // where the factor is clamped to FAC_MAX anyway (`growth_edge`: the result is the same
    // bits), no root: a step held short by a sample instant or output time is usually such a step
    let f = if err <= growth_edge(q) { FAC_MAX } else { SAFETY * inverse_root(err, q + 1) };
    let max = if after_reject { 1.0 } else { FAC_MAX };
    f.clamp(FAC_MIN, max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_factor_skips_the_root_only_where_it_is_clamped_anyway() {
        for q in 1..=5 {
            let edge = (SAFETY / FAC_MAX).powi(q as i32 + 1);
            for e in [
                0.0,
                1e-300,
                edge * 0.5,
                edge * (1.0 - 2e-12),
                edge,
                edge * (1.0 + 1e-12),
                edge * 1.01,
                0.3,
                1.0,
                7.0,
            ] {
                let by_root = (SAFETY * e.powf(-1.0 / (q + 1) as f64)).clamp(FAC_MIN, FAC_MAX);
                let got = step_factor(e, q, false);
                assert!(
                    (got - by_root).abs() <= 4.0 * f64::EPSILON * by_root,
                    "q {q}, err {e:e}: {got} vs {by_root}"
                );
                if e <= edge * (1.0 - 1e-12) {
                    assert_eq!(got, FAC_MAX);
                }
            }
        }
    }

    #[test]
    fn one_root_gives_the_minimum_of_the_two_factors() {
        // the two-root minimum the simulator formed before, on a grid of errors, previous
        // errors and step ratios, the edges and non-finite values included
        let errs: Vec<f64> =
            (-120..=12).map(|j| 10f64.powf(j as f64 / 10.0)).chain([0.0, f64::NAN]).collect();
        let (mut n, mut differ) = (0, 0);
        for q in 1..=5 {
            for &e in &errs {
                for ep in [1e-6, 1e-3, 0.01, 0.05, 0.3, 0.9, 1.0] {
                    for r in [0.05, 0.2, 0.5, 0.99, 1.0, 1.7, 4.0, 25.0, f64::INFINITY] {
                        for rej in [false, true] {
                            let two = step_factor(e, q, rej).min(predictive_factor(r, e, ep, q));
                            let one = predictive_step(r, e, ep, q, rej);
                            n += 1;
                            differ += usize::from(one.to_bits() != two.to_bits());
                            assert!(
                                (one - two).abs() <= 4.0 * f64::EPSILON * two,
                                "q {q} e {e:e} ep {ep} r {r}: {one} vs {two}"
                            );
                        }
                    }
                }
            }
        }
        assert!(differ * 1000 < n, "{differ} of {n} differ in their bits");
    }

    #[test]
    fn predictive_factor_follows_gustafssons_formula_and_its_limits() {
        let (r, e, ep, q) = (1.5_f64, 0.4_f64, 0.1_f64, 3);
        let want = 0.9 * r * (ep / (e * e)).powf(0.25);
        assert!((predictive_factor(r, e, ep, q) - want).abs() < 1e-15);
        // a growing error (err > err_prev) predicts a shorter step than a steady one
        assert!(predictive_factor(1.0, 0.8, 0.2, q) < predictive_factor(1.0, 0.8, 0.8, q));
        assert_eq!(predictive_factor(1.0, 0.5, 1e-9, q), predictive_factor(1.0, 0.5, 1e-2, q));
        assert_eq!(predictive_factor(1.0, 1e8, 1.0, q), FAC_MIN);
        assert_eq!(predictive_factor(100.0, 1e-6, 1.0, q), FAC_MAX);
        assert_eq!(predictive_factor(1.0, f64::NAN, 1.0, q), 0.25);
    }

    #[test]
    fn inverse_roots_agree_with_powf_to_a_few_ulps() {
        for k in 1..=6 {
            for e in (-300..=300).map(|j| 10f64.powf(j as f64 / 10.0)) {
                let (a, b) = (inverse_root(e, k), e.powf(-1.0 / k as f64));
                // powf's exponent −1/k is itself rounded (not for k = 1, 2, 4): that costs
                // |ln err| times its relative error, which the roots do not have
                let tol = (4.0 + e.ln().abs()) * f64::EPSILON;
                assert!((a - b).abs() <= tol * b, "k = {k}, err = {e:e}: {a:e} vs {b:e}");
            }
        }
        assert!(inverse_root(f64::INFINITY, 4) == 0.0 && inverse_root(0.0, 4).is_infinite());
    }

    #[test]
    fn pi_factor_follows_gustafssons_formula_and_its_limits() {
        let (e, ep, q) = (0.3_f64, 0.05_f64, 3);
        let want = 0.9 * e.powf(-0.7 / 4.0) * ep.powf(0.4 / 4.0);
        assert!((pi_factor(e, ep, q) - want).abs() < 1e-15);
        // a falling error lets the step grow more than a rising one
        assert!(pi_factor(0.1, 0.5, q) > pi_factor(0.1, 0.01, q));
        // floors and clamps
        assert_eq!(pi_factor(0.0, 0.0, q), pi_factor(1e-4, 1e-4, q));
        assert_eq!(pi_factor(1e-30, 1.0, q), pi_factor(1e-4, 1.0, q));
        assert_eq!(pi_factor(1e8, 1e-4, q), FAC_MIN);
        assert_eq!(pi_factor(f64::NAN, 1.0, q), 0.25);
    }
}
