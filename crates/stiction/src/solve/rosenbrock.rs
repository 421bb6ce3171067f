//! Rosenbrock-W stepper ROS34PW2 (J. Rang, L. Angermann, "New Rosenbrock W-methods of order 3
//! for partial differential algebraic equations of index 1", BIT 45, 2005): 4 stages, order
//! 3 with an embedded order-2 estimate, L-stable, and a W-method — it keeps order 3 with an
//! inexact Jacobian, so the finite-difference Jacobian below is enough.
//!
//! Stage equations (Hairer–Wanner II, IV.7, non-autonomous form):
//! `(I − hγJ) k_i = h f(t + α_i h, x + Σ_j α_ij k_j) + hJ Σ_j γ_ij k_j + h² γ_i f_t`,
//! `x₁ = x + Σ b_i k_i`, error `Σ (b_i − b̂_i) k_i`.
//!
//! Why our own: LuGre's bristle state makes the problem stiff (`σ0|v|/g ≈ 1e4 1/s`), the
//! systems are tiny (n ≲ 30), and a W-method needs one LU per step and no Newton iteration,
//! so it never fails to converge — the failure mode of Radau5 seen on sweeps (issue notes).

use super::linalg::{factor, solve};
pub use super::rosenbrock_tableaus::{RosenbrockTableau, RODASP, ROS34PW2};
use super::{hermite, Stats, Stepper, Tolerance};
use crate::core::OdeSystem;

/// Rosenbrock-W stepper with a finite-difference Jacobian and cubic Hermite dense output.
pub struct Rosenbrock {
    tab: &'static RosenbrockTableau,
    n: usize,
    jac: Vec<f64>,
    w: Vec<f64>,
    piv: Vec<usize>,
    /// Stage increments, stage-major (`stages × n`).
    k: Vec<f64>,
    f0: Vec<f64>,
    f1: Vec<f64>,
    ft: Vec<f64>,
    x0: Vec<f64>,
    x1: Vec<f64>,
    tmp: Vec<f64>,
    tmp2: Vec<f64>,
    /// `Σ_j γ_ij k_j` of the current stage (systems beyond [`LOCAL_DIM`]).
    gk: Vec<f64>,
    h: f64,
    /// Accepted steps since the Jacobian was evaluated (`None`: no valid Jacobian).
    jac_age: Option<u32>,
    /// Whether the Jacobian was evaluated at the current step's start point.
    jac_here: bool,
    /// An attempt is pending (not yet accepted): a further attempt is a retry.
    pending: bool,
}

/// Accepted steps a Jacobian may be carried over before it is evaluated afresh. A W-method
/// keeps its order with any Jacobian approximation; a rejected step with a carried-over
/// Jacobian always re-evaluates it at the current point.
pub const JACOBIAN_MAX_AGE: u32 = 2;

/// Dimension up to which a stage's `Σ γ_ij k_j` lives in a local array. Why: written as
/// scalars into a heap buffer, it was read back as pairs by the vectorised `J·(Σ γ k)`, a
/// store-to-load forwarding stall (~13 % of `attempt` on the LuGre rig, perf annotate); a
/// local array of constant length stays in registers.
const LOCAL_DIM: usize = 4;

impl Rosenbrock {
    /// A stepper for systems of dimension `n`.
    pub fn new(tab: &'static RosenbrockTableau, n: usize) -> Self {
        Rosenbrock {
            tab,
            n,
            jac: vec![0.0; n * n],
            w: vec![0.0; n * n],
            piv: vec![0; 2 * n],
            k: vec![0.0; n * tab.stages],
            f0: vec![0.0; n],
            f1: vec![0.0; n],
            ft: vec![0.0; n],
            x0: vec![0.0; n],
            x1: vec![0.0; n],
            tmp: vec![0.0; n],
            tmp2: vec![0.0; n],
            gk: vec![0.0; n],
            h: 0.0,
            jac_age: None,
            jac_here: false,
            pending: false,
        }
    }

    fn jacobian<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &S,
        t: f64,
        x: &[f64],
        tol: &Tolerance,
        stats: &mut Stats,
    ) {
        let mut work =
            JacobianWork { jac: &mut self.jac, ft: &mut self.ft, tmp: &mut self.tmp, tmp2: &mut self.tmp2 };
        jacobian(sys, t, x, &self.f0, tol, &mut work, stats);
    }
}

/// The buffers [`jacobian`] writes: `∂f/∂x` (row-major `n×n`), `∂f/∂t` and two scratch
/// vectors of length `n`.
pub(crate) struct JacobianWork<'a> {
    pub jac: &'a mut [f64],
    pub ft: &'a mut [f64],
    pub tmp: &'a mut [f64],
    pub tmp2: &'a mut [f64],
}

/// Jacobian `∂f/∂x` and time derivative `∂f/∂t` at `(t, x)` with `f0 = f(t, x)`: the
/// system's analytic ones where it has them, else forward differences (column by column;
/// in `t`). Shared by both Rosenbrock forms ([`Rosenbrock`], [`super::rodas::Rodas`]).
///
/// A column's perturbation points away from zero (`x_j + δ` keeps the sign of `x_j`). Why:
/// friction laws have a kink at `v = 0` (`|v|` in LuGre's `ż`), and a velocity resting at
/// `|v| ~ 1e-12`, below the perturbation `√ε·max(|v|, atol/rtol)`, was differenced across
/// it — the column then mixed both sides (`∂|v|/∂v` anywhere in [−1, 1]). A W-method
/// (ROS34PW2) keeps its order with such a Jacobian; Rodas5P does not, and on
/// `lugre_observer_compensation` it was unstable at rest (spurious slips of 2 mm).
pub(crate) fn jacobian<S: OdeSystem + ?Sized>(
    sys: &S,
    t: f64,
    x: &[f64],
    f0: &[f64],
    tol: &Tolerance,
    w: &mut JacobianWork<'_>,
    stats: &mut Stats,
) {
    let n = x.len();
    let sq = f64::EPSILON.sqrt();
    let analytic = sys.jacobian(t, x, w.jac);
    if !analytic {
        w.tmp.copy_from_slice(x);
        for j in 0..n {
            let scale = x[j].abs().max(tol.atol / tol.rtol.max(f64::EPSILON)).max(1e-12);
            let d = if x[j] < 0.0 { -sq * scale } else { sq * scale };
            w.tmp[j] = x[j] + d;
            let d = w.tmp[j] - x[j];
            sys.rhs(t, w.tmp, w.tmp2);
            for i in 0..n {
                w.jac[i * n + j] = (w.tmp2[i] - f0[i]) / d;
            }
            w.tmp[j] = x[j];
        }
    }
    let analytic_t = analytic && sys.time_derivative(t, x, w.ft);
    if !analytic_t {
        let dt = sq * t.abs().max(1.0);
        sys.rhs(t + dt, x, w.tmp2);
        for i in 0..n {
            w.ft[i] = (w.tmp2[i] - f0[i]) / dt;
        }
    }
    stats.rhs_evals += if analytic { u64::from(!analytic_t) } else { n as u64 + 1 };
    stats.jacobians += 1;
}

/// `W = I − hγ J` (`hg = hγ`) written into `w` and factorised in place for [`solve`];
/// `false` if singular. Shared by both Rosenbrock forms.
#[inline(always)]
pub(crate) fn factor_w(
    jac: &[f64],
    hg: f64,
    w: &mut [f64],
    n: usize,
    piv: &mut [usize],
    stats: &mut Stats,
) -> bool {
    for i in 0..n {
        for j in 0..n {
            w[i * n + j] = -hg * jac[i * n + j];
        }
        w[i * n + i] += 1.0;
    }
    stats.factorizations += 1;
    factor(w, n, piv)
}

impl Rosenbrock {
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn attempt_body<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &S,
        t: f64,
        x: &[f64],
        h: f64,
        x_new: &mut [f64],
        tol: &Tolerance,
        stats: &mut Stats,
        n: usize,
        s: usize,
    ) -> f64 {
        let tab = self.tab;
        let (x, x_new) = (&x[..n], &mut x_new[..n]);
        let retry = std::mem::replace(&mut self.pending, true);
        let max_age = if tab.w_method { JACOBIAN_MAX_AGE } else { 0 };
        let stale = self.jac_age.is_none_or(|age| age > max_age);
        if stale || (retry && !self.jac_here) {
            self.jacobian(sys, t, x, tol, stats);
            self.jac_age = Some(0);
            self.jac_here = true;
        }
        // the buffers as slices of their exact lengths (no bounds checks in the loops)
        let (alpha, gamma_ij) = (&tab.alpha[..s * s], &tab.gamma_ij[..s * s]);
        let (b, b_hat) = (&tab.b[..s], &tab.b_hat[..s]);
        let (jac, w, piv, k) =
            (&self.jac[..n * n], &mut self.w[..n * n], &mut self.piv[..2 * n], &mut self.k[..s * n]);
        let (f0, ft) = (&self.f0[..n], &self.ft[..n]);
        let (tmp, tmp2) = (&mut self.tmp[..n], &mut self.tmp2[..n]);
        if !factor_w(jac, h * tab.gamma, w, n, piv, stats) {
            return f64::INFINITY;
        }
        for i in 0..s {
            // stage point and its f
            let mut alpha_i = 0.0;
            let mut gamma_i = tab.gamma;
            for j in 0..i {
                alpha_i += alpha[i * s + j];
                gamma_i += gamma_ij[i * s + j];
            }
            if i == 0 {
                tmp.copy_from_slice(f0);
            } else {
                for m in 0..n {
                    let mut acc = 0.0;
                    for j in 0..i {
                        acc += alpha[i * s + j] * k[j * n + m];
                    }
                    tmp2[m] = x[m] + acc;
                }
                sys.rhs(t + alpha_i * h, tmp2, tmp);
                stats.rhs_evals += 1;
            }
            // Σ γ_ij k_j, then J times it
            let mut gk_local = [0.0; LOCAL_DIM];
            let gk: &mut [f64] = if n <= LOCAL_DIM { &mut gk_local[..n] } else { &mut self.gk[..n] };
            for m in 0..n {
                let mut acc = 0.0;
                for j in 0..i {
                    acc += gamma_ij[i * s + j] * k[j * n + m];
                }
                gk[m] = acc;
            }
            let ki = &mut k[i * n..(i + 1) * n];
            for r in 0..n {
                let mut jg = 0.0;
                if i > 0 {
                    for c in 0..n {
                        jg += jac[r * n + c] * gk[c];
                    }
                }
                ki[r] = h * tmp[r] + h * jg + h * h * gamma_i * ft[r];
            }
            solve(w, n, piv, ki);
        }
        for m in 0..n {
            let mut acc = 0.0;
            let mut e = 0.0;
            for i in 0..s {
                acc += b[i] * k[i * n + m];
                e += (b[i] - b_hat[i]) * k[i * n + m];
            }
            x_new[m] = x[m] + acc;
            tmp[m] = e;
        }
        self.h = h;
        self.x0.copy_from_slice(x);
        self.x1.copy_from_slice(x_new);
        tol.norm(&self.tmp, x, x_new)
    }
}

impl Stepper for Rosenbrock {
    fn error_order(&self) -> Option<u32> {
        Some(self.tab.embedded_order.min(self.tab.order))
    }

    fn restart<S: OdeSystem + ?Sized>(&mut self, sys: &S, t: f64, x: &[f64], stats: &mut Stats) {
        sys.rhs(t, x, &mut self.f0);
        stats.rhs_evals += 1;
        self.jac_age = None;
        self.jac_here = false;
        self.pending = false;
    }

    fn attempt<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &S,
        t: f64,
        x: &[f64],
        h: f64,
        x_new: &mut [f64],
        tol: &Tolerance,
        stats: &mut Stats,
    ) -> f64 {
        // The same body with the sizes as constants for the small systems that dominate
        // (plant of 2, one friction state; the two shipped tableaus): the loops unroll and
        // lose their bounds checks, ~1/3 of the instructions of a LuGre rig run.
        match (self.n, self.tab.stages) {
            (2, 4) => self.attempt_body(sys, t, x, h, x_new, tol, stats, 2, 4),
            (3, 4) => self.attempt_body(sys, t, x, h, x_new, tol, stats, 3, 4),
            (4, 4) => self.attempt_body(sys, t, x, h, x_new, tol, stats, 4, 4),
            (2, 6) => self.attempt_body(sys, t, x, h, x_new, tol, stats, 2, 6),
            (3, 6) => self.attempt_body(sys, t, x, h, x_new, tol, stats, 3, 6),
            (4, 6) => self.attempt_body(sys, t, x, h, x_new, tol, stats, 4, 6),
            (n, st) => self.attempt_body(sys, t, x, h, x_new, tol, stats, n, st),
        }
    }

    fn accept<S: OdeSystem + ?Sized>(&mut self, sys: &S, t_new: f64, x_new: &[f64], stats: &mut Stats) {
        self.pending = false;
        self.jac_here = false;
        self.jac_age = self.jac_age.map(|a| a + 1);
        // f at the step start moves to f1 for Hermite; f at the new point is next step's f0.
        std::mem::swap(&mut self.f0, &mut self.f1);
        sys.rhs(t_new, x_new, &mut self.f0);
        stats.rhs_evals += 1;
    }

    fn dense(&self, theta: f64, out: &mut [f64]) {
        hermite(theta, self.h, &self.x0, &self.f1, &self.x1, &self.f0, out);
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::{jacobian, JacobianWork, RosenbrockTableau, RODASP, ROS34PW2};
    use crate::core::OdeSystem;
    use crate::solve::{Stats, Tolerance};

    /// `ẋ = |x|`, no analytic Jacobian.
    struct Kink;
    impl OdeSystem for Kink {
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
            dx[0] = x[0].abs();
        }
    }

    /// A differenced column does not straddle a kink at zero: at `x = ∓1e-14` (below the
    /// perturbation 1.5e-12 for rtol 1e-8, atol 1e-12) `∂|x|/∂x` is ∓1, the side the state is on.
    #[test]
    fn differenced_jacobian_stays_on_the_side_of_zero_it_starts_on() {
        let tol = Tolerance { rtol: 1e-8, atol: 1e-12 };
        for x0 in [-1e-14, 1e-14, -0.5, 0.0] {
            let (mut jac, mut ft, mut tmp, mut tmp2) = ([0.0], [0.0], [0.0], [0.0]);
            let mut w = JacobianWork { jac: &mut jac, ft: &mut ft, tmp: &mut tmp, tmp2: &mut tmp2 };
            jacobian(&Kink, 0.0, &[x0], &[x0.abs()], &tol, &mut w, &mut Stats::default());
            let want = if x0 < 0.0 { -1.0 } else { 1.0 };
            assert!((jac[0] - want).abs() < 1e-6, "x = {x0:e}: {} vs {want}", jac[0]);
        }
    }

    /// The order conditions of a Rosenbrock method up to order 4 (Hairer–Wanner II, Table
    /// IV.7.1) for the weights `w`, as `(value, required)` pairs — the first 1, 2, 4 or 8 for
    /// orders 1 to 4 — with `β_ij = α_ij + γ_ij`, `β_i = Σ_j β_ij`, `α_i = Σ_j α_ij`.
    fn order_conditions(t: &RosenbrockTableau, w: &[f64], order: u32) -> Vec<(f64, f64)> {
        let (s, g) = (t.stages, t.gamma);
        let a = |i: usize, j: usize| t.alpha[i * s + j];
        let beta = |i: usize, j: usize| t.alpha[i * s + j] + t.gamma_ij[i * s + j];
        let ai: Vec<f64> = (0..s).map(|i| (0..i).map(|j| a(i, j)).sum()).collect();
        let bi: Vec<f64> = (0..s).map(|i| (0..i).map(|j| beta(i, j)).sum()).collect();
        // β_jk β_k, β_jk α_k², β_jk (β_kl β_l) and α_jk β_k summed over k < j
        let bb: Vec<f64> = (0..s).map(|j| (0..j).map(|k| beta(j, k) * bi[k]).sum()).collect();
        let ba2: Vec<f64> = (0..s).map(|j| (0..j).map(|k| beta(j, k) * ai[k] * ai[k]).sum()).collect();
        let bbb: Vec<f64> = (0..s).map(|j| (0..j).map(|k| beta(j, k) * bb[k]).sum()).collect();
        let ab: Vec<f64> = (0..s).map(|j| (0..j).map(|k| a(j, k) * bi[k]).sum()).collect();
        let sum = |f: &dyn Fn(usize) -> f64| (0..s).map(|i| w[i] * f(i)).sum::<f64>();
        let all = [
            (sum(&|_| 1.0), 1.0),
            (sum(&|i| bi[i]), 0.5 - g),
            (sum(&|i| ai[i] * ai[i]), 1.0 / 3.0),
            (sum(&|i| bb[i]), 1.0 / 6.0 - g + g * g),
            (sum(&|i| ai[i].powi(3)), 0.25),
            (sum(&|i| ai[i] * ab[i]), 1.0 / 8.0 - g / 3.0),
            (sum(&|i| ba2[i]), 1.0 / 12.0 - g / 3.0),
            (sum(&|i| bbb[i]), 1.0 / 24.0 - g / 2.0 + 1.5 * g * g - g.powi(3)),
        ];
        all[..[1, 2, 4, 8][order as usize - 1]].to_vec()
    }

    pub(crate) fn assert_order(t: &RosenbrockTableau, tol: f64) {
        for (w, ord) in [(t.b, t.order), (t.b_hat, t.embedded_order)] {
            for (k, (got, want)) in order_conditions(t, w, ord).iter().enumerate() {
                assert!((got - want).abs() < tol, "order {ord}, condition {k}: {got} vs {want}");
            }
        }
    }

    /// RODASP: order 4 and its embedded order 3, residuals to 1e-13 (the coefficients are
    /// published to 16 digits), and stiffly accurate.
    #[test]
    fn rodasp_satisfies_order_conditions_4_and_3() {
        let t = &RODASP;
        assert_order(t, 1e-13);
        // stiffly accurate: b is the last row of β with γ on the diagonal
        let s = t.stages;
        for j in 0..s - 1 {
            assert!((t.b[j] - (t.alpha[(s - 1) * s + j] + t.gamma_ij[(s - 1) * s + j])).abs() < 1e-15);
        }
        assert_eq!(t.b[s - 1], t.gamma);
    }

    /// ROS34PW2: order 3 and its embedded order 2, residuals to 1e-14.
    #[test]
    fn ros34pw2_satisfies_order_conditions() {
        assert_order(&ROS34PW2, 1e-14);
    }
}
