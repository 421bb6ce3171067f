//! The explicit Runge–Kutta stepper, driven by a [`Tableau`].

use super::tableau::Tableau;
use super::{hermite, Stats, Stepper, Tolerance};
use crate::core::OdeSystem;

/// Explicit RK stepper with FSAL reuse and dense output (DOPRI continuous extension where
/// the tableau has one, cubic Hermite otherwise).
pub struct Erk {
    tab: &'static Tableau,
    k: Vec<Vec<f64>>,
    f0: Vec<f64>,
    f1: Vec<f64>,
    x0: Vec<f64>,
    x1: Vec<f64>,
    tmp: Vec<f64>,
    err: Vec<f64>,
    h: f64,
}

impl Erk {
    /// A stepper for systems of dimension `n`.
    pub fn new(tab: &'static Tableau, n: usize) -> Self {
        Erk {
            tab,
            k: vec![vec![0.0; n]; tab.stages],
            f0: vec![0.0; n],
            f1: vec![0.0; n],
            x0: vec![0.0; n],
            x1: vec![0.0; n],
            tmp: vec![0.0; n],
            err: vec![0.0; n],
            h: 0.0,
        }
    }
}

impl Stepper for Erk {
    fn error_order(&self) -> Option<u32> {
        self.tab.b_hat.map(|_| self.tab.embedded_order.min(self.tab.order))
    }

    fn restart<S: OdeSystem + ?Sized>(&mut self, sys: &S, t: f64, x: &[f64], stats: &mut Stats) {
        sys.rhs(t, x, &mut self.f0);
        stats.rhs_evals += 1;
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
        let tab = self.tab;
        let (s, n) = (tab.stages, x.len());
        self.k[0].copy_from_slice(&self.f0);
        for i in 1..s {
            for m in 0..n {
                let mut acc = 0.0;
                for j in 0..i {
                    acc += tab.a[i * s + j] * self.k[j][m];
                }
                self.tmp[m] = x[m] + h * acc;
            }
            sys.rhs(t + tab.c[i] * h, &self.tmp, &mut self.k[i]);
            stats.rhs_evals += 1;
        }
        for m in 0..n {
            let mut acc = 0.0;
            for i in 0..s {
                acc += tab.b[i] * self.k[i][m];
            }
            x_new[m] = x[m] + h * acc;
        }
        self.h = h;
        self.x0.copy_from_slice(x);
        self.x1.copy_from_slice(x_new);
        match tab.b_hat {
            Some(bh) => {
                for m in 0..n {
                    let mut acc = 0.0;
                    for i in 0..s {
                        acc += (tab.b[i] - bh[i]) * self.k[i][m];
                    }
                    self.err[m] = h * acc;
                }
                tol.norm(&self.err, x, x_new)
            }
            None => 0.0,
        }
    }

    fn accept<S: OdeSystem + ?Sized>(&mut self, sys: &S, t_new: f64, x_new: &[f64], stats: &mut Stats) {
        if self.tab.fsal {
            self.f1.copy_from_slice(&self.k[self.tab.stages - 1]);
        } else {
            sys.rhs(t_new, x_new, &mut self.f1);
            stats.rhs_evals += 1;
        }
        if let Some(d) = self.tab.dense {
            // rcont5 = h Σ d_i k_i, kept in `err` (free after acceptance).
            for m in 0..x_new.len() {
                let mut acc = 0.0;
                for i in 0..self.tab.stages {
                    acc += d[i] * self.k[i][m];
                }
                self.err[m] = self.h * acc;
            }
        }
        // Dense data uses k[0] = f0 of this step; keep it, then roll f1 into f0.
        std::mem::swap(&mut self.f0, &mut self.f1);
        // After the swap: f0 = f(t_new) (next step), f1 = old f0 (for Hermite).
    }

    fn dense(&self, theta: f64, out: &mut [f64]) {
        // f at step start is k[0]; f at step end is self.f0 (after the swap in `accept`).
        let (f_start, f_end) = (&self.k[0], &self.f0);
        match self.tab.dense {
            Some(_) => {
                for m in 0..out.len() {
                    let r2 = self.x1[m] - self.x0[m];
                    let r3 = self.h * f_start[m] - r2;
                    let r4 = r2 - self.h * f_end[m] - r3;
                    let r5 = self.err[m];
                    out[m] =
                        self.x0[m] + theta * (r2 + (1.0 - theta) * (r3 + theta * (r4 + (1.0 - theta) * r5)));
                }
            }
            None => hermite(theta, self.h, &self.x0, f_start, &self.x1, f_end, out),
        }
    }
}
