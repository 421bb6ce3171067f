//! The analytic Jacobian of a [`FrictionSystem`], assembled by the chain rule from the
//! plant's partials (`Plant::jacobian`) and the friction model's (`FrictionModel::partials`):
//!
//! `∂ẋp/∂xp = J_p + b_u ∂u/∂xp + b_F (∂F/∂pos · ∂pos/∂xp + ∂F/∂v · e_v)`,
//! `∂ẋp/∂z = b_F ∂F/∂z`, `∂ż/∂xp = ∂ż/∂pos · ∂pos/∂xp + ∂ż/∂v · e_v`, `∂ż/∂z` the model's.
//!
//! Offered where every part has its form (the contact position one state, `Plant::position_index`):
//! a single-valued law (dynamic models, viscous) without an applied-force law (Karnopp), or a
//! set-valued map under the exact treatment — sliding, the sliding force `F_ss(v)` on the
//! mode's side of `v = 0` (its partials; zero past it, where the rhs holds `F_ss(d·0⁺)`);
//! stuck, `v̇ = 0` (where the friction force enters only the velocity row) —, no relay
//! (sliding-mode) law and no continuous controller states. Why for the exact maps: a
//! differenced Jacobian's √ε error reaches a non-W method's error estimate at O(h²)
//! (Rodas5P at rtol 1e-11 on a Coulomb drive rejected a third of its steps, and a
//! stroboscopic shooting stalled on the noise). A continuous stateless feedback law enters by
//! central differences of `u(pos, v)` (two evaluations of the law, not of the system).
//! Everything else answers `false` and is differenced by the stepper as before.

use super::parts::with_parts;
use super::FrictionSystem;
use crate::model::control::Actuation;
use crate::model::friction::{partials, Contact, FrictionModel};
use crate::model::plant::Plant;
use crate::model::stick_slip::Mode;

/// Largest plant and internal-state sizes assembled on the stack.
const MAX_P: usize = 4;
const MAX_Z: usize = 2;

impl FrictionSystem {
    /// Whether the analytic forms apply (module docs).
    fn offers_jacobian(&self) -> bool {
        // a set-valued map under the exact treatment: its sliding force is single-valued on
        // each side of v = 0 and the stuck mode holds v fixed (see `jacobian_body`)
        let friction = match self.fs {
            None => !self.needs_f_app,
            Some(_) => self.exact().is_some() && self.nz == 0,
        };
        friction
            && self.relay.is_none()
            && self.act.n_states() == 0
            && self.ip.is_some()
            && self.np <= MAX_P
            && self.nz <= MAX_Z
    }

    /// `∂f/∂t` into `ft`: the plant's explicit time dependence plus `∂rhs/∂u · u̇(t)` (the
    /// input's derivative; a sampled law's held value does not move, its disturbance may; a
    /// continuous stateless law by a central difference in `t`). Friction rows are zero.
    pub(super) fn analytic_time_derivative(&self, t: f64, x: &[f64], ft: &mut [f64]) -> bool {
        if !self.offers_jacobian() {
            return false;
        }
        with_parts!(&self.parts, |p, _f| self.time_derivative_of(p, t, x, ft))
    }

    /// [`Self::analytic_time_derivative`] with the plant as given.
    #[inline(always)]
    fn time_derivative_of<P: Plant + ?Sized>(&self, plant: &P, t: f64, x: &[f64], ft: &mut [f64]) -> bool {
        let (np, n) = (self.np, self.np + self.nz);
        let (mut jx, mut du, mut df) = ([0.0; MAX_P * MAX_P], [0.0; MAX_P], [0.0; MAX_P]);
        let mut dt = [0.0; MAX_P];
        if !plant.jacobian(t, &x[..np], &mut jx, &mut du, &mut df)
            || !plant.time_partial(t, &x[..np], &mut dt)
        {
            return false;
        }
        let u_dot = match &self.act {
            Actuation::Open(i) => i.eval(t).1,
            Actuation::Feedback(f) if f.sampler.is_some() => f.disturbance.eval(t).1,
            Actuation::Feedback(_) => {
                let (pos, v) = self.kinematics(x);
                let h = f64::EPSILON.cbrt() * t.abs().max(1.0);
                (self.act.u(t + h, pos, v, &[]) - self.act.u(t - h, pos, v, &[])) / (2.0 * h)
            }
        };
        for i in 0..np {
            ft[i] = dt[i] + du[i] * u_dot;
        }
        ft[np..n].fill(0.0);
        if self.fs.is_some() && self.mode == Mode::Stuck {
            ft[self.iv] = 0.0;
        }
        ft[..n].iter().all(|v| v.is_finite())
    }

    /// `∂f/∂x` into `jac` (row-major), or `false` where it is not offered (module docs).
    pub(super) fn analytic_jacobian(&self, t: f64, x: &[f64], jac: &mut [f64]) -> bool {
        if !self.offers_jacobian() {
            return false;
        }
        // one body, the common sizes as constants (as the Rosenbrock stepper does), the
        // common parts as concrete types (`parts.rs`)
        with_parts!(&self.parts, |p, f| match (self.np, self.nz) {
            (2, 1) => self.jacobian_body(p, f, t, x, jac, 2, 1),
            (3, 1) => self.jacobian_body(p, f, t, x, jac, 3, 1),
            (np, nz) => self.jacobian_body(p, f, t, x, jac, np, nz),
        })
    }

    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn jacobian_body<P: Plant + ?Sized, F: FrictionModel + ?Sized>(
        &self,
        plant: &P,
        friction: &F,
        t: f64,
        x: &[f64],
        jac: &mut [f64],
        np: usize,
        nz: usize,
    ) -> bool {
        let n = np + nz;
        let (mut jx, mut du, mut df) = ([0.0; MAX_P * MAX_P], [0.0; MAX_P], [0.0; MAX_P]);
        if !plant.jacobian(t, &x[..np], &mut jx, &mut du, &mut df) {
            return false;
        }
        let Some(ip) = self.ip else { return false };
        let (pos, v) = self.kinematics_of(plant, x);
        let c = Contact::moving(pos, v);
        let z = &x[np..n];
        let mut p = [0.0; (1 + MAX_Z) * (2 + MAX_Z)];
        let stuck = self.fs.is_some() && self.mode == Mode::Stuck;
        if stuck {
            // v̇ = 0 while stuck (the row is zeroed below); the force, f_app, enters no other
            // row where only the velocity row carries it — else difference the system
            if (0..np).any(|i| i != self.iv && df[i] != 0.0) {
                return false;
            }
        } else if self.fs.is_some() {
            // sliding in direction d: F_ss(v) while v has the sign of d (and at v = 0, the
            // slip's start, where the motion goes that way), past zero the constant
            // F_ss(d·0⁺) (the rhs's `slip_force`)
            if c.v * self.mode.direction() >= 0.0 && !friction.partials(&c, z, &mut p[..2]) {
                return false;
            }
        } else if !friction.partials(&c, z, &mut p[..partials::len(nz)]) {
            return false;
        }
        // ∂u/∂pos, ∂u/∂v: zero for a prescribed input and a sampled (held) law
        let (u_pos, u_v) = match &self.act {
            Actuation::Feedback(f) if f.sampler.is_none() => {
                let d = |a: f64| f64::EPSILON.cbrt() * a.abs().max(1e-3);
                let (hp, hv) = (d(pos), d(v));
                (
                    (self.act.u(t, pos + hp, v, &[]) - self.act.u(t, pos - hp, v, &[])) / (2.0 * hp),
                    (self.act.u(t, pos, v + hv, &[]) - self.act.u(t, pos, v - hv, &[])) / (2.0 * hv),
                )
            }
            _ => (0.0, 0.0),
        };
        let cols = 2 + nz;
        let iv = self.iv;
        // d(pos)/dxp_j, d(v)/dxp_j: the contact position and velocity are states
        let unit = |j: usize, i: usize| if j == i { 1.0 } else { 0.0 };
        let dk = |j: usize| (unit(j, ip), unit(j, iv));
        for i in 0..np {
            for j in 0..np {
                let (dp, dv) = dk(j);
                jac[i * n + j] =
                    jx[i * np + j] + du[i] * (u_pos * dp + u_v * dv) + df[i] * (p[0] * dp + p[1] * dv);
            }
            for k in 0..nz {
                jac[i * n + np + k] = df[i] * p[2 + k];
            }
        }
        for r in 0..nz {
            let row = &p[(1 + r) * cols..(2 + r) * cols];
            for j in 0..np {
                let (dp, dv) = dk(j);
                jac[(np + r) * n + j] = row[0] * dp + row[1] * dv;
            }
            jac[(np + r) * n + np..(np + r + 1) * n].copy_from_slice(&row[2..]);
        }
        if stuck {
            jac[self.iv * n..(self.iv + 1) * n].fill(0.0);
        }
        jac[..n * n].iter().all(|v| v.is_finite())
    }
}
