//! A friction model driven by a prescribed velocity `v(t)` (no plant): the set-up of the
//! LuGre paper's Hess–Soom experiment and of the conformance tests. States
//! `[x, internal friction states…]`, `ẋ = v(t)`.

use super::friction::{Contact, FrictionModel};
use super::input::Input;
use crate::core::{EventAction, OdeSystem};

/// Friction under prescribed motion.
#[derive(Debug, Clone)]
pub struct KinematicDrive {
    /// The friction law.
    pub friction: Box<dyn FrictionModel>,
    /// The prescribed velocity `v(t)` [m/s].
    pub velocity: Input,
}

impl KinematicDrive {
    /// Drive `friction` with velocity `velocity(t)`.
    pub fn new(friction: Box<dyn FrictionModel>, velocity: Input) -> Self {
        KinematicDrive { friction, velocity }
    }
    fn contact(&self, t: f64, x: &[f64]) -> Contact {
        Contact::moving(x[0], self.velocity.value(t))
    }
    /// `with(p)` on the model's analytic partials at `(t, x)` (layout of
    /// `friction::partials`), if it has them; on the stack for models of up to four states
    /// (a heap buffer per Jacobian was ~3 % of an inverse-dynamics fit).
    fn with_partials<R>(&self, t: f64, x: &[f64], with: impl FnOnce(&[f64]) -> R) -> Option<R> {
        let len = super::friction::partials::len(self.friction.n_states());
        let mut local = [0.0; 30];
        let mut heap;
        let p: &mut [f64] = if len <= local.len() {
            &mut local[..len]
        } else {
            heap = vec![0.0; len];
            &mut heap
        };
        self.friction.partials(&self.contact(t, x), &x[1..], p).then(|| with(p))
    }
    /// Friction force at `(t, x)`.
    pub fn force(&self, t: f64, x: &[f64]) -> f64 {
        self.friction.force(&self.contact(t, x), &x[1..])
    }
}

impl OdeSystem for KinematicDrive {
    fn dim(&self) -> usize {
        1 + self.friction.n_states()
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        let c = self.contact(t, x);
        dx[0] = c.v;
        self.friction.derivatives(&c, &x[1..], &mut dx[1..]);
    }
    fn jacobian(&self, t: f64, x: &[f64], jac: &mut [f64]) -> bool {
        // ẋ = v(t): a zero row; ż's rows are the model's ∂ż/∂x and ∂ż/∂z (v is no state)
        let nz = self.friction.n_states();
        let (n, cols) = (1 + nz, 2 + nz);
        self.with_partials(t, x, |p| {
            jac[..n].fill(0.0);
            for r in 0..nz {
                let row = &p[(1 + r) * cols..(2 + r) * cols];
                jac[(1 + r) * n] = row[0];
                jac[(1 + r) * n + 1..(2 + r) * n].copy_from_slice(&row[2..]);
            }
            jac[..n * n].iter().all(|v| v.is_finite())
        })
        .unwrap_or(false)
    }
    fn time_derivative(&self, t: f64, x: &[f64], ft: &mut [f64]) -> bool {
        // ∂/∂t through v(t) only: ẋ row v̇(t), ż rows ∂ż/∂v · v̇(t)
        let nz = self.friction.n_states();
        let cols = 2 + nz;
        let a = self.velocity.eval(t).1;
        self.with_partials(t, x, |p| {
            ft[0] = a;
            for r in 0..nz {
                ft[1 + r] = p[(1 + r) * cols + 1] * a;
            }
            ft[..1 + nz].iter().all(|v| v.is_finite())
        })
        .unwrap_or(false)
    }
    fn n_events(&self) -> usize {
        self.friction.n_switches()
    }
    fn events(&self, t: f64, x: &[f64], g: &mut [f64]) {
        self.friction.switches(&self.contact(t, x), &x[1..], g);
    }
    fn on_event(&mut self, t: f64, x: &mut [f64], index: usize) -> (EventAction, &'static str) {
        let c = self.contact(t, x);
        self.friction.on_switch(index, &c, &mut x[1..]);
        (EventAction::Continue, "element_switch")
    }
    fn init(&mut self, t: f64, x: &mut [f64]) {
        let c = self.contact(t, x);
        self.friction.init_modes(&c, &mut x[1..]);
    }
    fn max_step(&self) -> f64 {
        self.velocity.max_step()
    }

    fn next_tstop(&self, t: f64) -> Option<f64> {
        self.velocity.next_breakpoint(t)
    }
    fn state_names(&self) -> Vec<String> {
        let mut n = vec!["x".to_string()];
        n.extend(self.friction.state_names());
        n
    }
    fn output_names(&self) -> Vec<String> {
        vec!["v".into(), "friction".into()]
    }
    fn outputs(&self, t: f64, x: &[f64], y: &mut [f64]) {
        y[0] = self.velocity.value(t);
        y[1] = self.force(t, x);
    }
}
