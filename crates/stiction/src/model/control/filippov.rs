//! Exact continuous-time relay control `u ∈ −k Sgn(s)` in Filippov's sense (A. F. Filippov,
//! *Differential Equations with Discontinuous Righthand Sides*, 1988; V. I. Utkin, *Sliding
//! Modes in Control and Optimization*, 1992): instead of letting an ODE integrator chatter
//! through `sgn(s)`, the switching surface `s = 0` is a located event and the law is a mode
//! machine, written once for every relay law, like the stick/slip machine for friction:
//!
//! * `Above` (`s > 0`, `u = lo`), `Below` (`s < 0`, `u = hi`): guard `±s`.
//! * `Sliding` (`s ≡ 0`): entered at a crossing where both fields point to the surface,
//!   `ṡ(lo) < 0 < ṡ(hi)`; the control is the equivalent control `u_eq` solving `ṡ = 0`, with
//!   `ṡ = s_t + s_x v + s_v v̇` and the plant's `v̇ = a + b u`. Left when `u_eq` leaves
//!   `[lo, hi]` (guard `min(u_eq − lo, hi − u_eq)`).
//! * `Rest` (target reached): for surfaces whose `s_v` vanishes with the error rate (the
//!   time-optimal and terminal surfaces), reaching `ε̇ = 0` on the surface means reaching
//!   `ε = ε̇ = 0`; the control then keeps `v̇ = r̈` (guard: that control within `[lo, hi]`).
//!
//! While the contact is at rest under set-valued friction (`v̇ ≡ 0` whatever `u`), `ṡ = s_t`
//! does not depend on `u`: the relay picks the control in `[lo, hi]` that holds the contact
//! best (smallest applied force, `u_rest`), and leaves the surface as soon as `s_t ≠ 0`.

use crate::model::friction::sgn;

/// Relative round-off allowance at the edges of the control band (see `Relay::attractive`).
const EDGE: f64 = 1e-12;

/// A relay law `u ∈ [lo, hi]` switched by `s`, with the partial derivatives of `s`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Relay {
    /// Switching function `s`.
    pub s: f64,
    /// `∂s/∂x`.
    pub s_x: f64,
    /// `∂s/∂v`.
    pub s_v: f64,
    /// `∂s/∂t` (through the reference).
    pub s_t: f64,
    /// Control while `s > 0`.
    pub lo: f64,
    /// Control while `s < 0`.
    pub hi: f64,
    /// Error rate `ε̇ = v − ṙ`.
    pub rate: f64,
    /// `s_v → 0` with `ε̇` on the surface: `ε̇ = 0` there is the target.
    pub singular_at_rest: bool,
    /// The part `κ |ε̇|` of `s_v` (`κ = 2 α m/U` for the time-optimal surface): while
    /// sliding it is continued along the branch entered, `κ dir ε̇` (see [`Relay::on_branch`]).
    pub s_v_kink: f64,
}

/// What the relay needs of the plant at an instant (all for the controller output `u`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlantView {
    /// Velocity `v`.
    pub v: f64,
    /// `v̇ = a + b u` with the friction force of the current mode.
    pub a: f64,
    /// (0 while the contact is held at rest by set-valued friction.)
    pub b: f64,
    /// Reference acceleration `r̈`.
    pub r_ddot: f64,
    /// The contact is at rest under set-valued friction.
    pub at_rest: bool,
    /// The control in `[lo, hi]` with the smallest applied force at the contact.
    pub u_rest: f64,
}

/// Mode of a relay law.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RelayMode {
    /// `s > 0`, `u = lo`.
    Above,
    /// `s < 0`, `u = hi`.
    Below,
    /// On the surface with the equivalent control.
    Sliding,
    /// At the target (`ε = ε̇ = 0`) on a surface singular there.
    Rest,
}

impl RelayMode {
    /// Value in the `relay_mode` output column: 1 above, −1 below, 0 sliding, 2 at the target.
    pub fn code(self) -> f64 {
        match self {
            RelayMode::Above => 1.0,
            RelayMode::Below => -1.0,
            RelayMode::Sliding => 0.0,
            RelayMode::Rest => 2.0,
        }
    }
}

impl Relay {
    /// The law on the sliding branch entered with error-rate direction `dir`: `|ε̇|` in `s_v`
    /// continued as `dir ε̇`. On the branch this changes nothing; past its end (the target,
    /// `ε̇ = 0`) the equivalent control stays smooth instead of flipping with `sgn ε̇`, so a
    /// step across the target is accepted and the target guard located, rather than the
    /// step size shrinking to round-off against a kink in the right-hand side.
    pub fn on_branch(mut self, dir: f64) -> Relay {
        self.s_v += self.s_v_kink * (dir * self.rate - self.rate.abs());
        self
    }
    /// `ṡ = c0 + c1 u`.
    fn sdot(&self, p: &PlantView) -> (f64, f64) {
        (self.s_t + self.s_x * p.v + self.s_v * p.a, self.s_v * p.b)
    }
    /// Round-off band of `ṡ` at the edges of the control band: `EDGE` times the control's
    /// whole authority over `ṡ`, `|c1| (hi − lo)`.
    fn edge(&self, c1: f64) -> f64 {
        EDGE * c1.abs() * (self.hi - self.lo)
    }
    /// Whether both fields point to the surface — or one is tangent to it (`ṡ = 0` at a
    /// limit of the band, within round-off): then the surface is a trajectory of that limit
    /// control and sliding with `u_eq` at the limit is the solution (the time-optimal
    /// surface at `α = 1/2` is exactly the bang-bang switching curve, `u_eq = −U`). Deciding
    /// this by the sign of a round-off residual made the result depend on the tolerance.
    fn attractive(&self, p: &PlantView) -> bool {
        let (c0, c1) = self.sdot(p);
        let tol = self.edge(c1);
        c1 > 0.0 && c0 + c1 * self.lo < tol && c0 + c1 * self.hi > -tol
    }
    /// The control mode `m` asks for (possibly outside `[lo, hi]`: then the guard fires).
    pub fn needed(&self, m: RelayMode, p: &PlantView) -> f64 {
        match m {
            RelayMode::Above => self.lo,
            RelayMode::Below => self.hi,
            _ if p.at_rest => p.u_rest,
            RelayMode::Sliding => {
                let (c0, c1) = self.sdot(p);
                if c1 != 0.0 {
                    -c0 / c1
                } else {
                    p.u_rest
                }
            }
            RelayMode::Rest => {
                if p.b != 0.0 {
                    (p.r_ddot - p.a) / p.b
                } else {
                    p.u_rest
                }
            }
        }
    }
    /// The applied control in mode `m`.
    pub fn control(&self, m: RelayMode, p: &PlantView) -> f64 {
        self.needed(m, p).clamp(self.lo, self.hi)
    }
    /// Guards of mode `m` (`dir`: sign of `ε̇` when sliding began).
    pub fn guards(&self, m: RelayMode, p: &PlantView, dir: f64) -> [f64; 2] {
        // `u_eq` within the band, with the same round-off allowance at its edges (the
        // applied control is clamped into the band)
        let feasible = |u: f64| (u - self.lo).min(self.hi - u) + EDGE * (self.hi - self.lo);
        match m {
            RelayMode::Above => [self.s, 1.0],
            RelayMode::Below => [-self.s, 1.0],
            // held at rest: ṡ = s_t whatever u, so the surface holds only while s_t = 0
            _ if p.at_rest => [if self.s_t == 0.0 { 1.0 } else { -self.s_t.abs() }, 1.0],
            RelayMode::Sliding => {
                let g1 = if self.singular_at_rest { dir * self.rate } else { 1.0 };
                [feasible(self.needed(m, p)), g1]
            }
            RelayMode::Rest => [feasible(self.needed(m, p)), 1.0],
        }
    }
    /// The mode after guard `k` of mode `m` fired, and the event label.
    pub fn transition(&self, m: RelayMode, k: usize, p: &PlantView) -> (RelayMode, &'static str) {
        match (m, k) {
            (RelayMode::Above | RelayMode::Below, _) => {
                if self.attractive(p) {
                    (RelayMode::Sliding, "sliding")
                } else if m == RelayMode::Above {
                    (RelayMode::Below, "relay_switch")
                } else {
                    (RelayMode::Above, "relay_switch")
                }
            }
            (RelayMode::Sliding, 1) => (RelayMode::Rest, "target_reached"),
            _ => {
                let leave_up = if p.at_rest { self.s_t > 0.0 } else { self.needed(m, p) < self.lo };
                // u below lo is not available: with u = lo, ṡ > 0 and s grows
                if leave_up {
                    (RelayMode::Above, "leave_sliding")
                } else {
                    (RelayMode::Below, "leave_sliding")
                }
            }
        }
    }
    /// Mode at the start.
    pub fn initial_mode(&self, p: &PlantView) -> RelayMode {
        if self.s > 0.0 {
            RelayMode::Above
        } else if self.s < 0.0 {
            RelayMode::Below
        } else if self.singular_at_rest && self.rate == 0.0 {
            RelayMode::Rest
        } else if self.attractive(p) {
            RelayMode::Sliding
        } else {
            let (c0, c1) = self.sdot(p);
            if c0 + c1 * self.lo > 0.0 {
                RelayMode::Above
            } else {
                RelayMode::Below
            }
        }
    }
    /// Direction of the error rate (for the target guard of `Sliding`).
    pub fn direction(&self) -> f64 {
        sgn(self.rate)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn view(v: f64, a: f64, b: f64) -> PlantView {
        PlantView { v, a, b, r_ddot: 0.0, at_rest: false, u_rest: 0.0 }
    }

    #[test]
    fn linear_surface_on_a_free_mass_slides_with_the_equivalent_control() {
        // s = v + lambda x, m = 2: v' = u/2; on s = 0, u_eq = -m lambda v
        let (lambda, v) = (3.0, 0.4);
        let r = Relay { s: 0.0, s_x: lambda, s_v: 1.0, lo: -5.0, hi: 5.0, rate: v, ..Relay::default() };
        let p = view(v, 0.0, 0.5);
        assert_eq!(r.transition(RelayMode::Below, 0, &p), (RelayMode::Sliding, "sliding"));
        assert!((r.control(RelayMode::Sliding, &p) - (-2.0 * lambda * v)).abs() < 1e-15);
        // too fast for k: not attractive, the relay switches
        let p = view(10.0, 0.0, 0.5);
        assert_eq!(r.transition(RelayMode::Below, 0, &p), (RelayMode::Above, "relay_switch"));
        let g = r.guards(RelayMode::Sliding, &p, 1.0);
        assert!(g[0] < 0.0, "u_eq = -60 is beyond lo = -5: {g:?}");
        assert_eq!(r.transition(RelayMode::Sliding, 0, &p).0, RelayMode::Above);
    }

    #[test]
    fn a_contact_held_by_friction_picks_the_holding_control_and_leaves_when_the_reference_moves() {
        let mut r = Relay { s: 0.0, s_x: 1.0, s_v: 0.0, lo: -1.0, hi: 1.0, ..Relay::default() };
        let p = PlantView { at_rest: true, u_rest: 0.25, ..PlantView::default() };
        assert_eq!(r.control(RelayMode::Sliding, &p), 0.25);
        assert!(r.guards(RelayMode::Sliding, &p, 1.0)[0] > 0.0);
        r.s_t = -0.1;
        assert!(r.guards(RelayMode::Sliding, &p, 1.0)[0] < 0.0);
        assert_eq!(r.transition(RelayMode::Sliding, 0, &p).0, RelayMode::Below);
    }
}
