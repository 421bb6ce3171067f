//! [`FrictionSystem`]: a plant, one friction contact, its actuation (open-loop input or
//! feedback, see `model::control`) and a treatment, joined into an [`OdeSystem`]. State
//! `[plant states…, friction internal states…, continuous controller states…]`.
//!
//! The applied force at the contact, `f_app` (what friction must balance to hold it at
//! rest), is obtained from the plant itself: the velocity row of the plant is affine in the
//! friction force, `v̇ = α − β F` with `β > 0`, so `f_app = α/β` from two evaluations. This
//! keeps the mode machine independent of the plant's equations.

mod jacobian;
mod parts;
mod relay;

use super::control::{Actuation, RelayMode};
use super::friction::{Contact, FrictionModel, ParamWarning};
use super::input::Input;
use super::plant::Plant;
use super::stick_slip::{guard, transition, treated_force, Mode, Treatment};
use crate::core::{EventAction, OdeSystem};
use parts::{with_parts, Parts};
use std::cell::Cell;

/// Mode of the relay, the direction of the error rate when sliding began, and the time of
/// the last switch (to recognise a Zeno accumulation of switches, as in twisting).
#[derive(Debug, Clone, Copy, PartialEq)]
struct RelayState {
    mode: RelayMode,
    dir: f64,
    last_switch: f64,
}

/// Plant + friction + input + treatment.
#[derive(Debug, Clone)]
pub struct FrictionSystem {
    /// The plant and the friction law (concrete types for the common pairs: `parts.rs`).
    parts: Parts,
    treatment: Treatment,
    act: Actuation,
    /// Static bounds `(Fs⁻, Fs⁺)` of a set-valued map.
    fs: Option<(f64, f64)>,
    /// Whether rhs evaluations need the applied force (set-valued map or Karnopp law).
    needs_f_app: bool,
    mode: Mode,
    breakpoints: Vec<f64>,
    /// A continuous relay law's mode (exact Filippov treatment, `relay.rs`).
    relay: Option<RelayState>,
    /// Plant dimension, internal friction states and the plant's velocity index, read once
    /// (the rhs asks for them several times per call; through `dyn` that was measurable).
    np: usize,
    nz: usize,
    iv: usize,
    /// The state that is the contact position, where the plant says it is one.
    ip: Option<usize>,
    /// The last open-loop input value `(t, u(t))`: a Rosenbrock step asks for `u` at its two
    /// stiffly accurate stages and the step end, three times at one `t` (rodasp's
    /// `c₅ = c₆ = 1` to round-off); a multisine's `sin` was 16 % of a fit's runs. Exact: the
    /// same `t` gives the same bits.
    input_memo: Cell<(f64, f64)>,
}

impl FrictionSystem {
    /// Join the parts with an open-loop input. The treatment applies to set-valued maps
    /// only; laws that are single-valued at rest (dynamic models, viscous, Karnopp) are used
    /// as they are.
    pub fn new(
        plant: Box<dyn Plant>,
        friction: Box<dyn FrictionModel>,
        treatment: Treatment,
        input: Input,
    ) -> Self {
        Self::with_actuation(plant, friction, treatment, Actuation::Open(input))
    }

    /// Join the parts with any actuation (feedback control included).
    pub fn with_actuation(
        plant: Box<dyn Plant>,
        friction: Box<dyn FrictionModel>,
        treatment: Treatment,
        act: Actuation,
    ) -> Self {
        let mut breakpoints = act.breakpoints();
        breakpoints.sort_by(f64::total_cmp);
        let fs = friction.static_bounds();
        let needs_f_app = fs.is_some() || friction.needs_applied_force();
        let relay = act.has_relay(0.0).then_some(RelayState {
            mode: RelayMode::Above,
            dir: 0.0,
            last_switch: f64::NEG_INFINITY,
        });
        FrictionSystem {
            np: plant.dim(),
            nz: friction.n_states(),
            iv: plant.velocity_index(),
            ip: plant.position_index(),
            parts: Parts::new(plant, friction),
            treatment,
            act,
            fs,
            needs_f_app,
            mode: Mode::Stuck,
            breakpoints,
            relay,
            input_memo: Cell::new((f64::NAN, 0.0)),
        }
    }

    /// Dimension of the plant part of the state.
    pub fn plant_dim(&self) -> usize {
        self.np
    }
    /// The friction model.
    pub fn friction(&self) -> &dyn FrictionModel {
        self.parts.friction()
    }
    /// The plant.
    fn plant(&self) -> &dyn Plant {
        self.parts.plant()
    }
    /// The actuation (input or feedback, with its sampled state).
    pub fn actuation(&self) -> &Actuation {
        &self.act
    }
    /// The current stick/slip mode (exact treatment of set-valued maps).
    pub fn mode(&self) -> Mode {
        self.mode
    }
    /// Remarks on the combination (e.g. LuGre passivity, a treatment that does not apply).
    pub fn warnings(&self) -> Vec<ParamWarning> {
        let mut w = self.friction().warnings();
        if self.fs.is_none() && self.treatment != Treatment::Exact {
            w.push(ParamWarning(format!(
                "treatment `{}` has no effect on `{}`: it is single-valued at rest",
                self.treatment.name(),
                self.friction().name()
            )));
        }
        if let Some(why) = self.relay_unsupported() {
            w.push(ParamWarning(format!("{why}: the sliding mode is only approximate; sample the law")));
        }
        w
    }
    /// Initial state: plant state `xp` followed by zero internal friction states.
    pub fn initial_state(&self, xp: &[f64]) -> Vec<f64> {
        let mut x = xp.to_vec();
        x.resize(self.dim(), 0.0);
        x
    }

    fn exact(&self) -> Option<(f64, f64)> {
        if self.treatment == Treatment::Exact {
            self.fs
        } else {
            None
        }
    }

    /// Contact position and velocity.
    #[inline(always)]
    fn kinematics(&self, x: &[f64]) -> (f64, f64) {
        self.kinematics_of(self.plant(), x)
    }

    /// [`Self::kinematics`] with the plant as given (the hot bodies pass a concrete one).
    #[inline(always)]
    fn kinematics_of<P: Plant + ?Sized>(&self, plant: &P, x: &[f64]) -> (f64, f64) {
        let pos = match self.ip {
            Some(i) => x[i],
            None => plant.contact_position(&x[..self.np]),
        };
        (pos, x[self.iv])
    }

    /// Actuator force at `(t, x)`.
    #[inline(always)]
    fn u(&self, t: f64, x: &[f64]) -> f64 {
        if let (Actuation::Open(i), None) = (&self.act, &self.relay) {
            let (tm, um) = self.input_memo.get();
            if tm == t {
                return um;
            }
            let u = i.value(t);
            self.input_memo.set((t, u));
            return u;
        }
        if let Some(r) = self.relay_law(t, x) {
            return self.act.apply(t, self.relay_control(t, x, &r));
        }
        let (pos, v) = self.kinematics(x);
        self.act.u(t, pos, v, &x[self.np + self.nz..])
    }

    /// Mode of a continuous relay law (sliding-mode control), if there is one.
    pub fn relay_mode(&self) -> Option<RelayMode> {
        self.relay.map(|r| r.mode)
    }

    fn n_relay(&self) -> usize {
        if self.relay.is_some() {
            2
        } else {
            0
        }
    }

    /// Contact kinematics (with the applied force where the law needs it) and the input.
    /// Inlined, like the helpers it calls: returned through memory, the `(Contact, f64)`
    /// was stored as scalars and reloaded as a pair, a store-forwarding stall that was ~80 %
    /// of `rhs`'s own time on the LuGre rig (perf annotate).
    #[inline(always)]
    fn contact(&self, t: f64, x: &[f64]) -> (Contact, f64) {
        self.contact_under(self.plant(), t, x, self.u(t, x))
    }

    /// [`Self::contact`] under a known input `u`.
    #[inline(always)]
    fn contact_under<P: Plant + ?Sized>(&self, plant: &P, t: f64, x: &[f64], u: f64) -> (Contact, f64) {
        if self.needs_f_app {
            self.contact_with_f_app(plant, t, x, u)
        } else {
            let (pos, v) = self.kinematics_of(plant, x);
            (Contact::moving(pos, v), u)
        }
    }

    /// Contact kinematics with the applied force `f_app = α/β` under input `u` (see the
    /// module docs).
    #[inline(always)]
    fn contact_with_f_app<P: Plant + ?Sized>(&self, plant: &P, t: f64, x: &[f64], u: f64) -> (Contact, f64) {
        let a = self.plant_vdot(plant, t, x, u, 0.0);
        let beta = a - self.plant_vdot(plant, t, x, u, 1.0);
        let (pos, v) = self.kinematics_of(plant, x);
        (Contact { x: pos, v, f_app: a / beta }, u)
    }

    /// Velocity rate of the plant for plant input `u` and friction force `f`.
    fn plant_vdot<P: Plant + ?Sized>(&self, plant: &P, t: f64, x: &[f64], u: f64, f: f64) -> f64 {
        let np = self.np;
        let mut d = [0.0; 16];
        let mut buf;
        let dx: &mut [f64] = if np <= 16 {
            &mut d[..np]
        } else {
            buf = vec![0.0; np];
            &mut buf
        };
        plant.rhs(t, &x[..np], u, f, dx);
        dx[self.iv]
    }

    /// The plant's acceleration at `(t, x)` under input `u` (0 while held by exact friction).
    fn accel(&self, t: f64, x: &[f64], c: &Contact, u: f64) -> f64 {
        if self.exact().is_some() && self.mode == Mode::Stuck {
            return 0.0;
        }
        let np = self.np;
        let f = self.force(c, &x[np..np + self.nz]);
        self.plant_vdot(self.plant(), t, x, u, f)
    }

    fn force(&self, c: &Contact, z: &[f64]) -> f64 {
        match self.fs {
            Some(fs) => treated_force(self.friction(), self.treatment, self.mode, c.v, c.f_app, fs),
            None => self.friction().force(c, z),
        }
    }

    /// The rates with the parts as given ([`OdeSystem::rhs`] passes the concrete pair).
    #[inline(always)]
    fn rhs_of<P: Plant + ?Sized, F: FrictionModel + ?Sized>(
        &self,
        plant: &P,
        friction: &F,
        t: f64,
        x: &[f64],
        dx: &mut [f64],
    ) {
        let (np, nz) = (self.np, self.nz);
        // a continuous loop with states: the reference and the law once, for u and the rates
        let with_states = self.act.n_states() > 0;
        let fused = (with_states && self.relay.is_none())
            .then(|| {
                let (pos, v) = self.kinematics_of(plant, x);
                self.act.continuous_loop(t, pos, v, &x[np + nz..])
            })
            .flatten();
        let (c, u) = match &fused {
            Some(ev) => self.contact_under(plant, t, x, ev.u),
            None => self.contact_under(plant, t, x, self.u(t, x)),
        };
        let z = &x[np..np + nz];
        let (dp, dz) = dx.split_at_mut(np);
        let f = match self.fs {
            Some(fs) => {
                // set-valued maps are never among the concrete pairs: through `dyn`
                friction.derivatives(&c, z, &mut dz[..nz]);
                treated_force(self.friction(), self.treatment, self.mode, c.v, c.f_app, fs)
            }
            None => friction.force_and_derivatives(&c, z, &mut dz[..nz]),
        };
        plant.rhs(t, &x[..np], u, f, dp);
        if self.exact().is_some() && self.mode == Mode::Stuck {
            dx[self.iv] = 0.0;
        }
        if with_states {
            let a = dx[self.iv];
            let (xc, dxc) = (&x[np + nz..], &mut dx[np + nz..]);
            match &fused {
                Some(ev) => self.act.rates(ev, a, xc, dxc),
                None => self.act.derivatives(t, c.x, c.v, a, xc, dxc),
            }
        }
    }
}

impl OdeSystem for FrictionSystem {
    fn dim(&self) -> usize {
        self.np + self.nz + self.act.n_states()
    }

    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        with_parts!(&self.parts, |p, f| self.rhs_of(p, f, t, x, dx))
    }

    fn jacobian(&self, t: f64, x: &[f64], jac: &mut [f64]) -> bool {
        self.analytic_jacobian(t, x, jac)
    }

    fn time_derivative(&self, t: f64, x: &[f64], ft: &mut [f64]) -> bool {
        self.analytic_time_derivative(t, x, ft)
    }

    fn n_events(&self) -> usize {
        usize::from(self.exact().is_some())
            + self.friction().n_switches()
            + self.act.n_guards()
            + self.n_relay()
    }

    fn events(&self, t: f64, x: &[f64], g: &mut [f64]) {
        // no guards (a wrapper's own probes only): not even the contact to compute
        if g.is_empty() {
            return;
        }
        let np = self.np;
        let (c, u) = self.contact(t, x);
        let mut k = 0;
        if let Some(fs) = self.exact() {
            g[0] = guard(self.mode, c.v, c.f_app, fs);
            k = 1;
        }
        let (nz, ns) = (self.nz, self.friction().n_switches());
        self.friction().switches(&c, &x[np..np + nz], &mut g[k..k + ns]);
        let nc = self.act.n_guards();
        if nc > 0 {
            let a = self.accel(t, x, &c, u);
            self.act.guards(t, c.x, c.v, a, &x[np + nz..], &mut g[k + ns..k + ns + nc]);
        }
        if self.relay.is_some() {
            self.relay_guards(t, x, &mut g[k + ns + nc..]);
        }
    }

    fn on_event(&mut self, t: f64, x: &mut [f64], index: usize) -> (EventAction, &'static str) {
        let np = self.np;
        let mut index = index;
        if let Some(fs) = self.exact() {
            if index == 0 {
                // the guard fires at v = 0: at a velocity zero of a slip and at a break-away
                // alike. A stuck contact's velocity is zero up to the round-off of the stage
                // solves (pivoting mixes its row of W with the others: ~1e-19 m/s); left in at
                // a break-away with Fs = Fc (no net force yet, v ~ t²), a negative one fired the
                // new slip mode's guard at once, a spurious "graze"
                x[self.iv] = 0.0;
                let (c, _) = self.contact(t, x);
                let (mode, label) = transition(self.mode, c.f_app, fs);
                self.mode = mode;
                return (EventAction::Continue, label);
            }
            index -= 1;
        }
        let (c, u) = self.contact(t, x);
        let (nz, ns, nc) = (self.nz, self.friction().n_switches(), self.act.n_guards());
        if index >= ns + nc {
            return (EventAction::Continue, self.relay_event(t, x, index - ns - nc));
        }
        if index >= ns {
            let a = self.accel(t, x, &c, u);
            let label = self.act.on_guard(index - ns, t, c.x, c.v, a, &mut x[np + nz..]);
            return (EventAction::Continue, label);
        }
        self.friction().on_switch(index, &c, &mut x[np..np + nz]);
        (EventAction::Continue, "element_switch")
    }

    fn init(&mut self, t: f64, x: &mut [f64]) {
        let (np, nz) = (self.np, self.nz);
        let (pos, v) = self.kinematics(x);
        self.act.on_instant(t, pos, v); // a sample due at the start time
        let (c, _) = self.contact(t, x);
        self.mode = Mode::from_velocity(c.v);
        self.friction().init_modes(&c, &mut x[np..np + nz]);
        self.relay_init(t, x);
    }

    fn max_step(&self) -> f64 {
        self.act.max_step()
    }

    fn next_tstop(&self, t: f64) -> Option<f64> {
        let b = self.breakpoints.get(self.breakpoints.partition_point(|&b| b <= t)).copied();
        match (b, self.act.next_sample(t)) {
            (Some(a), Some(s)) => Some(a.min(s)),
            (a, s) => a.or(s),
        }
    }

    fn on_tstop(&mut self, t: f64, x: &mut [f64]) {
        let (pos, v) = self.kinematics(x);
        self.act.on_instant(t, pos, v);
    }

    fn state_names(&self) -> Vec<String> {
        let mut n = self.plant().state_names();
        n.extend(self.friction().state_names());
        n.extend(self.act.state_names());
        n
    }

    fn output_names(&self) -> Vec<String> {
        let mut n: Vec<String> = ["u", "friction", "f_applied", "mode"].map(String::from).to_vec();
        if matches!(self.act, Actuation::Feedback(_)) {
            n.push("r".into());
        }
        if self.relay.is_some() {
            n.push("relay_mode".into());
        }
        n
    }

    fn outputs(&self, t: f64, x: &[f64], y: &mut [f64]) {
        let np = self.np;
        let (c, u) = self.contact_with_f_app(self.plant(), t, x, self.u(t, x));
        y[0] = u;
        y[1] = self.force(&c, &x[np..np + self.nz]);
        y[2] = c.f_app;
        y[3] = if self.exact().is_some() { self.mode.direction() } else { super::friction::sgn(c.v) };
        if y.len() > 4 {
            y[4] = self.act.reference(t);
        }
        if let Some(r) = self.relay {
            y[5] = r.mode.code();
        }
    }
}
