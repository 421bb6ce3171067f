//! A continuous relay law (sliding-mode control) inside [`FrictionSystem`]: the plant's view
//! the Filippov mode machine needs (`v̇ = a + b u`, the holding control), and the mode state.
//! The machine itself is `model::control::filippov`.

use super::{FrictionSystem, RelayState};
use crate::model::control::{PlantView, Relay, RelayMode};
use crate::model::friction::Contact;
use crate::model::stick_slip::{Mode, Treatment};

/// Two switches closer than this (relative to `t`) are an accumulation point: twisting
/// (`α ≤ 1/2` in the time-optimal law) reaches the target after infinitely many switches in
/// finite time, their intervals shrinking geometrically.
const ZENO_GAP: f64 = 1e-12;

impl FrictionSystem {
    /// The relay law at `(t, x)`, if the actuation is a continuous relay law; while sliding,
    /// on the branch entered (`Relay::on_branch`).
    pub(super) fn relay_law(&self, t: f64, x: &[f64]) -> Option<Relay> {
        let st = self.relay?;
        let (pos, v) = self.kinematics(x);
        let r = self.act.relay(t, pos, v, &x[self.np + self.nz..])?;
        Some(if st.mode == RelayMode::Sliding { r.on_branch(st.dir) } else { r })
    }

    /// Velocity rate of the plant for controller output `u` and friction force `f`.
    fn vdot(&self, t: f64, x: &[f64], u: f64, f: f64) -> f64 {
        self.plant_vdot(self.plant(), t, x, self.act.apply(t, u), f)
    }

    /// `(a, b)` of `v̇ = a + b u` over `[lo, hi]` for friction force `f`.
    fn affine(&self, t: f64, x: &[f64], r: &Relay, f: f64) -> (f64, f64) {
        let lo = self.vdot(t, x, r.lo, f);
        if r.hi <= r.lo {
            return (lo, 0.0);
        }
        let b = (self.vdot(t, x, r.hi, f) - lo) / (r.hi - r.lo);
        (lo - b * r.lo, b)
    }

    /// What the relay needs of the plant at `(t, x)`.
    pub(super) fn plant_view(&self, t: f64, x: &[f64], r: &Relay) -> PlantView {
        let (np, nz) = (self.np, self.nz);
        let (pos, v) = self.kinematics(x);
        let exact = self.exact().is_some();
        let at_rest = exact && (self.mode == Mode::Stuck || v == 0.0);
        // the control with the smallest applied force: v̇ at zero friction vanishes
        let (a0, b0) = self.affine(t, x, r, 0.0);
        let u_rest = if b0 != 0.0 { (-a0 / b0).clamp(r.lo, r.hi) } else { r.lo };
        let r_ddot = self.act.reference_accel(t);
        if at_rest {
            return PlantView { v, a: 0.0, b: 0.0, r_ddot, at_rest, u_rest };
        }
        // the friction force of the current mode; sliding it does not use the applied force
        // (exact, tanh and sign treatments; Karnopp is refused)
        let f = self.force(&Contact::moving(pos, v), &x[np..np + nz]);
        let (a, b) = self.affine(t, x, r, f);
        PlantView { v, a, b, r_ddot, at_rest, u_rest }
    }

    /// The controller output of the relay law in its current mode.
    pub(super) fn relay_control(&self, t: f64, x: &[f64], r: &Relay) -> f64 {
        let st = self.relay.expect("relay state");
        r.control(st.mode, &self.plant_view(t, x, r))
    }

    /// Why a continuous relay law cannot be run exactly on this system, if it cannot: the
    /// equivalent control needs the input to act on the acceleration directly (relative
    /// degree one: not through an inductance), and a friction force that does not itself
    /// depend on the applied force (not Karnopp).
    pub fn relay_unsupported(&self) -> Option<&'static str> {
        self.relay?;
        if self.friction().needs_applied_force()
            || (self.fs.is_some() && matches!(self.treatment, Treatment::Karnopp { .. }))
        {
            return Some(
                "continuous sliding-mode control with the Karnopp law or treatment: its equivalent control \
                 would depend on the friction's own applied-force band",
            );
        }
        let x = vec![0.0; self.np];
        if self.vdot(0.0, &x, 1.0, 0.0) == self.vdot(0.0, &x, 0.0, 0.0) {
            return Some(
                "continuous sliding-mode control needs the input to act on the acceleration directly; \
                 this plant's input acts through another state (a motor inductance: set l = 0)",
            );
        }
        None
    }

    /// Relay guards into `g[..2]`.
    pub(super) fn relay_guards(&self, t: f64, x: &[f64], g: &mut [f64]) {
        let (Some(st), Some(r)) = (self.relay, self.relay_law(t, x)) else { return };
        g[..2].copy_from_slice(&r.guards(st.mode, &self.plant_view(t, x, &r), st.dir));
    }

    /// Relay guard `k` fired: the new mode and the event label.
    pub(super) fn relay_event(&mut self, t: f64, x: &[f64], k: usize) -> &'static str {
        let (Some(st), Some(r)) = (self.relay, self.relay_law(t, x)) else { return "relay" };
        let p = self.plant_view(t, x, &r);
        let (mut mode, mut label) = r.transition(st.mode, k, &p);
        let dir =
            if mode == RelayMode::Sliding && st.mode != RelayMode::Sliding { r.direction() } else { st.dir };
        let mut last_switch = st.last_switch;
        if label == "relay_switch" {
            // the Filippov continuation past a Zeno point at the target is rest there
            let rest = r.needed(RelayMode::Rest, &p);
            let quick = t - st.last_switch <= ZENO_GAP * t.abs().max(1.0);
            if r.singular_at_rest && quick && rest >= r.lo && rest <= r.hi {
                (mode, label) = (RelayMode::Rest, "target_reached");
            }
            last_switch = t;
        }
        self.relay = Some(RelayState { mode, dir, last_switch });
        label
    }

    /// Mode at the start.
    pub(super) fn relay_init(&mut self, t: f64, x: &[f64]) {
        if let Some(r) = self.relay_law(t, x) {
            let mode = r.initial_mode(&self.plant_view(t, x, &r));
            self.relay = Some(RelayState { mode, dir: r.direction(), last_switch: f64::NEG_INFINITY });
        }
    }
}
