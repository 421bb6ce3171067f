//! Rosenbrock method Rodas5P (G. Steinebach, "Construction of Rosenbrock–Wanner method
//! Rodas5P and numerical benchmarks within the Julia Differential Equations package", BIT
//! Numer. Math. 63, 27, 2023): 8 stages, order 5 with an embedded order-4 solution,
//! L-stable and stiffly accurate, with a dense output of order 4 from the stages (no extra
//! right-hand side). Not a W-method: the Jacobian is evaluated at every step.
//!
//! Written in the transformed form (Hairer–Wanner II, IV.7, (7.25)), `u_i = Σ_j γ_ij k_j`:
//! `(I/(hγ) − J) u_i = f(t + c_i h, x + Σ_{j<i} a_ij u_j) + Σ_{j<i} (C_ij/h) u_j + h d_i f_t`,
//! `x₁ = x + Σ_{j<s} a_sj u_j + u_s` (stiffly accurate: the last stage point plus `u_s`),
//! error `u_s` (the embedded solution is the last stage point). Unlike the `(α, γ)` form of
//! [`super::rosenbrock`] it needs no product `J·Σ γ_ij k_j` per stage.
//!
//! Why a second stiff method: on the LuGre rig the bristle oscillation after each slip and
//! the Stribeck break-away are resolved to 1e-7…1e-9 with fewer steps at order 5 than at
//! RODASP's 4, and the stage-based dense output keeps the sampled trajectory at that order
//! (RODASP's cubic Hermite interpolation is order 3). Coefficients as published with the
//! method (and in OrdinaryDiffEq.jl's `Rodas5PTableau`); the tests check that they are
//! consistent (`Γ` from `C` and `γ` reproduces `c` and `d`), satisfy the order conditions up
//! to 4 in the `(α, γ)` form, and show order 5 in a convergence test.

use super::linalg::solve;
use super::rosenbrock::{factor_w, jacobian, JacobianWork};
use super::{Stats, Stepper, Tolerance};
use crate::core::OdeSystem;
use std::cell::{Cell, RefCell};

/// Coefficients of a stiffly accurate Rodas-type method in the transformed form.
#[derive(Debug, Clone, Copy)]
pub struct RodasTableau {
    /// Stage count `s`.
    pub stages: usize,
    /// Diagonal `γ`.
    pub gamma: f64,
    /// `a_ij`, row-major `s×s`, strictly lower.
    pub a: &'static [f64],
    /// `C_ij`, row-major `s×s`, strictly lower.
    pub c_mat: &'static [f64],
    /// Nodes `c_i`.
    pub c: &'static [f64],
    /// Time-derivative weights `d_i` (the row sums of `Γ`).
    pub d: &'static [f64],
    /// Dense-output weights, row-major `3×s`: `q_m = Σ_i H_mi u_i`.
    pub dense: &'static [f64],
    /// Order of `x₁`.
    pub order: u32,
    /// Order of the embedded solution.
    pub embedded_order: u32,
}

/// Rodas5P (Steinebach 2023).
#[rustfmt::skip]
pub static RODAS5P: RodasTableau = RodasTableau {
    stages: 8,
    gamma: 0.21193756319429014,
    a: &[
        0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        3.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        2.849394379747939, 0.45842242204463923, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        -6.954028509809101, 2.489845061869568, -10.358996098473584, 0.0, 0.0, 0.0, 0.0, 0.0,
        2.8029986275628964, 0.5072464736228206, -0.3988312541770524, -0.04721187230404641, 0.0, 0.0, 0.0, 0.0,
        -7.502846399306121, 2.561846144803919, -11.627539656261098, -0.18268767659942256, 0.030198172008377946, 0.0, 0.0, 0.0,
        -7.502846399306121, 2.561846144803919, -11.627539656261098, -0.18268767659942256, 0.030198172008377946, 1.0, 0.0, 0.0,
        -7.502846399306121, 2.561846144803919, -11.627539656261098, -0.18268767659942256, 0.030198172008377946, 1.0, 1.0, 0.0,
    ],
    c_mat: &[
        0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        -14.155112264123755, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        -17.97296035885952, -2.859693295451294, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        147.12150275711716, -1.41221402718213, 71.68940251302358, 0.0, 0.0, 0.0, 0.0, 0.0,
        165.43517024871676, -0.4592823456491126, 42.90938336958603, -5.961986721573306, 0.0, 0.0, 0.0, 0.0,
        24.854864614690072, -3.0009227002832186, 47.4931110020768, 5.5814197821558125, -0.6610691825249471, 0.0, 0.0, 0.0,
        30.91273214028599, -3.1208243349937974, 77.79954646070892, 34.28646028294783, -19.097331116725623, -28.087943162872662, 0.0, 0.0,
        37.80277123390563, -3.2571969029072276, 112.26918849496327, 66.9347231244047, -40.06618937091002, -54.66780262877968, -9.48861652309627, 0.0,
    ],
    c: &[0.0, 0.6358126895828704, 0.4095798393397535, 0.9769306725060716, 0.4288403609558664, 1.0, 1.0, 1.0],
    d: &[0.21193756319429014, -0.42387512638858027, -0.3384627126235924, 1.8046452872882734, 2.325825639765069, 0.0, 0.0, 0.0],
    dense: &[
        25.948786856663858, -2.5579724845846235, 10.433815404888879, -2.3679251022685204, 0.524948541321073, 1.1241088310450404, 0.4272876194431874, -0.17202221070155493,
        -9.91568850695171, -0.9689944594115154, 3.0438037242978453, -24.495224566215796, 20.176138334709044, 15.98066361424651, -6.789040303419874, -6.710236069923372,
        11.419903575922262, 2.8879645146136994, 72.92137995996029, 80.12511834622643, -52.072871366152654, -59.78993625266729, -0.15582684282751913, 4.883087185713722,
    ],
    order: 5,
    embedded_order: 4,
};

/// Rodas-type stepper (transformed form) with the stage-based dense output.
pub struct Rodas {
    tab: &'static RodasTableau,
    n: usize,
    /// `γ C_ij`, row-major `s×s` (the stage equations times `hγ`).
    gc: Vec<f64>,
    jac: Vec<f64>,
    w: Vec<f64>,
    piv: Vec<usize>,
    /// Stage increments `u_i`, stage-major (`stages × n`).
    u: Vec<f64>,
    f0: Vec<f64>,
    ft: Vec<f64>,
    tmp: Vec<f64>,
    tmp2: Vec<f64>,
    /// Dense output of the last attempt (the accepted step when asked): `x0`, `x1` and
    /// `q_1..q_3`, the `q` formed from the stages at the first `dense` call after the attempt.
    /// Why lazily: forming them at every accepted step was ~4 % of a sampled Rodas5P loop,
    /// whose steps end on the sample instants and are rarely interpolated.
    x0: Vec<f64>,
    x1: Vec<f64>,
    q: RefCell<Vec<f64>>,
    /// Whether `q` is formed from the current stages.
    q_ready: Cell<bool>,
    /// Whether the Jacobian was evaluated at the current step's start point.
    jac_here: bool,
    /// Whether `f0` is `f` at the current step's start point. Evaluated by the first attempt
    /// from a point, not by `accept`: the dense output needs no end-point slope, and after a
    /// stop instant (every sample of a sampled loop) the system changes and `restart` would
    /// evaluate it again — one right-hand side in nine saved there.
    f0_here: bool,
}

impl Rodas {
    /// A stepper for systems of dimension `n`.
    pub fn new(tab: &'static RodasTableau, n: usize) -> Self {
        Rodas {
            tab,
            n,
            gc: tab.c_mat.iter().map(|c| tab.gamma * c).collect(),
            jac: vec![0.0; n * n],
            w: vec![0.0; n * n],
            piv: vec![0; 2 * n],
            u: vec![0.0; n * tab.stages],
            f0: vec![0.0; n],
            ft: vec![0.0; n],
            tmp: vec![0.0; n],
            tmp2: vec![0.0; n],
            x0: vec![0.0; n],
            x1: vec![0.0; n],
            q: RefCell::new(vec![0.0; 3 * n]),
            q_ready: Cell::new(false),
            jac_here: false,
            f0_here: false,
        }
    }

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
        if !self.f0_here {
            sys.rhs(t, x, &mut self.f0);
            stats.rhs_evals += 1;
            self.f0_here = true;
        }
        if !self.jac_here {
            let mut work = JacobianWork {
                jac: &mut self.jac,
                ft: &mut self.ft,
                tmp: &mut self.tmp,
                tmp2: &mut self.tmp2,
            };
            jacobian(sys, t, x, &self.f0, tol, &mut work, stats);
            self.jac_here = true;
        }
        let a = &tab.a[..s * s];
        let (jac, w, piv, u) =
            (&self.jac[..n * n], &mut self.w[..n * n], &mut self.piv[..2 * n], &mut self.u[..s * n]);
        let (f0, ft) = (&self.f0[..n], &self.ft[..n]);
        let (tmp, tmp2) = (&mut self.tmp[..n], &mut self.tmp2[..n]);
        let hg = h * tab.gamma;
        // W = I − hγJ; the stage equations times hγ:
        // W u_i = hγ f_i + γ Σ_j C_ij u_j + h² γ d_i f_t
        if !factor_w(jac, hg, w, n, piv, stats) {
            return f64::INFINITY;
        }
        let gc = &self.gc[..s * s];
        for i in 0..s {
            if i == 0 {
                tmp.copy_from_slice(f0);
            } else {
                for m in 0..n {
                    let mut acc = 0.0;
                    for j in 0..i {
                        acc += a[i * s + j] * u[j * n + m];
                    }
                    tmp2[m] = x[m] + acc;
                }
                sys.rhs(t + tab.c[i] * h, tmp2, tmp);
                stats.rhs_evals += 1;
            }
            let hhd = h * hg * tab.d[i];
            let (done, rest) = u.split_at_mut(i * n);
            let ui = &mut rest[..n];
            for m in 0..n {
                let mut acc = hg * tmp[m] + hhd * ft[m];
                for j in 0..i {
                    acc += gc[i * s + j] * done[j * n + m];
                }
                ui[m] = acc;
            }
            solve(w, n, piv, ui);
        }
        // x₁ = last stage point + u_s; the error is u_s
        let last = s - 1;
        for m in 0..n {
            let mut acc = 0.0;
            for j in 0..last {
                acc += a[last * s + j] * u[j * n + m];
            }
            let e = u[last * n + m];
            x_new[m] = x[m] + acc + e;
            tmp[m] = e;
        }
        let err = tol.norm(&self.tmp[..n], x, x_new);
        self.x0.copy_from_slice(x);
        self.x1.copy_from_slice(x_new);
        self.q_ready.set(false);
        err
    }

    /// The dense output's weights `q_r = Σ_i H_ri u_i` from the last attempt's stages.
    fn form_dense_weights(&self) {
        let (n, s) = (self.n, self.tab.stages);
        let (hd, u) = (&self.tab.dense[..3 * s], &self.u[..s * n]);
        let mut q = self.q.borrow_mut();
        for r in 0..3 {
            for m in 0..n {
                let mut acc = 0.0;
                for i in 0..s {
                    acc += hd[r * s + i] * u[i * n + m];
                }
                q[r * n + m] = acc;
            }
        }
        self.q_ready.set(true);
    }
}

impl Stepper for Rodas {
    fn error_order(&self) -> Option<u32> {
        Some(self.tab.embedded_order.min(self.tab.order))
    }

    fn restart<S: OdeSystem + ?Sized>(&mut self, _sys: &S, _t: f64, _x: &[f64], _stats: &mut Stats) {
        self.f0_here = false;
        self.jac_here = false;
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
        // sizes as constants for the small systems that dominate (see Rosenbrock::attempt)
        match (self.n, self.tab.stages) {
            (2, 8) => self.attempt_body(sys, t, x, h, x_new, tol, stats, 2, 8),
            (3, 8) => self.attempt_body(sys, t, x, h, x_new, tol, stats, 3, 8),
            (4, 8) => self.attempt_body(sys, t, x, h, x_new, tol, stats, 4, 8),
            (n, st) => self.attempt_body(sys, t, x, h, x_new, tol, stats, n, st),
        }
    }

    fn accept<S: OdeSystem + ?Sized>(&mut self, _sys: &S, _t_new: f64, _x_new: &[f64], _stats: &mut Stats) {
        self.jac_here = false;
        self.f0_here = false;
    }

    /// `x(θ) = (1−θ) x0 + θ (x1 + (1−θ) (q1 + θ (q2 + θ q3)))`.
    fn dense(&self, theta: f64, out: &mut [f64]) {
        if !self.q_ready.get() {
            self.form_dense_weights();
        }
        let (n, th, th1) = (self.n, theta, 1.0 - theta);
        let q = self.q.borrow();
        for m in 0..n {
            let (q1, q2, q3) = (q[m], q[n + m], q[2 * n + m]);
            out[m] = th1 * self.x0[m] + th * (self.x1[m] + th1 * (q1 + th * (q2 + th * q3)));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::RODAS5P;

    /// `Γ = (diag(1/γ) − C)⁻¹` (lower triangular, by forward substitution), row-major.
    fn gamma_matrix() -> Vec<f64> {
        let (s, g) = (RODAS5P.stages, RODAS5P.gamma);
        // M = diag(1/γ) − C; solve M Γ = I column by column
        let m = |i: usize, j: usize| if i == j { 1.0 / g } else { -RODAS5P.c_mat[i * s + j] };
        let mut gam = vec![0.0; s * s];
        for col in 0..s {
            for i in col..s {
                let mut r = if i == col { 1.0 } else { 0.0 };
                for k in col..i {
                    r -= m(i, k) * gam[k * s + col];
                }
                gam[i * s + col] = r / m(i, i);
            }
        }
        gam
    }

    /// The coefficients are consistent: `d_i = Σ_j Γ_ij` and `c_i = Σ_j α_ij` with
    /// `α = A Γ` (Hairer–Wanner II, (7.25)), to the published digits.
    #[test]
    fn rodas5p_coefficients_are_consistent() {
        let s = RODAS5P.stages;
        let gam = gamma_matrix();
        for i in 0..s {
            let d: f64 = (0..s).map(|j| gam[i * s + j]).sum();
            assert!((d - RODAS5P.d[i]).abs() < 1e-12, "d[{i}]: {d} vs {}", RODAS5P.d[i]);
            let alpha_i: f64 =
                (0..s).map(|j| (0..s).map(|k| RODAS5P.a[i * s + k] * gam[k * s + j]).sum::<f64>()).sum();
            assert!((alpha_i - RODAS5P.c[i]).abs() < 1e-12, "c[{i}]: {alpha_i} vs {}", RODAS5P.c[i]);
        }
    }

    /// Order conditions up to 4 of `x₁` and of the embedded solution, in the `(α, γ)` form
    /// (order 5 is checked by convergence in `tests/all/solver_order.rs`).
    #[test]
    fn rodas5p_satisfies_the_order_conditions_up_to_4() {
        let s = RODAS5P.stages;
        let gam = gamma_matrix();
        let mul = |a: &[f64], b: &[f64]| -> Vec<f64> {
            (0..s * s).map(|ij| (0..s).map(|k| a[(ij / s) * s + k] * b[k * s + ij % s]).sum()).collect()
        };
        let alpha = mul(RODAS5P.a, &gam);
        // transformed weights: x₁ = last row of A plus e_s, the embedded one the last row of A
        let mut m1: Vec<f64> = RODAS5P.a[(s - 1) * s..].to_vec();
        let m0 = m1.clone();
        m1[s - 1] = 1.0;
        let weights =
            |m: &[f64]| -> Vec<f64> { (0..s).map(|j| (0..s).map(|i| m[i] * gam[i * s + j]).sum()).collect() };
        let (b, b_hat) = (weights(&m1), weights(&m0));
        let gamma_ij: Vec<f64> = (0..s * s).map(|ij| if ij / s > ij % s { gam[ij] } else { 0.0 }).collect();
        let alpha: Vec<f64> = (0..s * s).map(|ij| if ij / s > ij % s { alpha[ij] } else { 0.0 }).collect();
        let leak = |v: Vec<f64>| -> &'static [f64] { Box::leak(v.into_boxed_slice()) };
        let t = super::super::rosenbrock::RosenbrockTableau {
            stages: s,
            gamma: RODAS5P.gamma,
            alpha: leak(alpha),
            gamma_ij: leak(gamma_ij),
            b: leak(b),
            b_hat: leak(b_hat),
            order: 4,
            embedded_order: 4,
            w_method: false,
        };
        super::super::rosenbrock::tests::assert_order(&t, 1e-11);
    }

    /// The dense output is formed from the stages of the latest attempt, whenever it is
    /// asked for: after two attempts it is the second's, bit for bit as a fresh stepper that
    /// made only the second (a weight left from the first would differ).
    #[test]
    fn the_dense_output_is_formed_from_the_latest_attempts_stages() {
        use crate::core::OdeSystem;
        use crate::solve::{Stats, Stepper, Tolerance};
        struct Pendulum;
        impl OdeSystem for Pendulum {
            fn dim(&self) -> usize {
                2
            }
            fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
                dx[0] = x[1];
                dx[1] = -x[0].sin() - 30.0 * x[1];
            }
        }
        let (tol, x0) = (Tolerance { rtol: 1e-8, atol: 1e-10 }, [1.0, 0.0]);
        let (mut st, mut x1, mut stats) = (super::Rodas::new(&RODAS5P, 2), [0.0; 2], Stats::default());
        st.attempt(&Pendulum, 0.0, &x0, 0.3, &mut x1, &tol, &mut stats);
        let mut first = [0.0; 2];
        st.dense(0.5, &mut first);
        st.attempt(&Pendulum, 0.0, &x0, 0.1, &mut x1, &tol, &mut stats);
        st.accept(&Pendulum, 0.1, &x1, &mut stats);
        let mut second = [0.0; 2];
        st.dense(0.5, &mut second);
        let (mut fresh, mut y1, mut expect) = (super::Rodas::new(&RODAS5P, 2), [0.0; 2], [0.0; 2]);
        fresh.attempt(&Pendulum, 0.0, &x0, 0.1, &mut y1, &tol, &mut stats);
        fresh.accept(&Pendulum, 0.1, &y1, &mut stats);
        fresh.dense(0.5, &mut expect);
        assert_eq!(x1, y1);
        assert_eq!(second, expect);
        assert_ne!(first, second);
    }
}
