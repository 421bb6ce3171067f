//! `FrictionSystem` holds a mass or the stick-slip rig with LuGre as concrete types, so that
//! its right-hand side and Jacobian are monomorphised and inlined (`model/system/parts.rs`).
//! The concrete path must give the very bits of the boxed one: here LuGre is hidden behind a
//! wrapper that the system cannot see through (it stays boxed), and every sample, event and
//! counter of the two runs must agree exactly.

use stiction::model::control::{Actuation, Actuator, Feedback, Pid, Reference, Sampler};
use stiction::model::friction::{Contact, FrictionModel, LuGre, ParamError, ParamSpec};
use stiction::model::input::Input;
use stiction::model::plant::{Mass, Plant, StickSlipRig};
use stiction::model::stick_slip::Treatment;
use stiction::model::system::FrictionSystem;
use stiction::sim::{Options, Sampling, Simulator, Solution};
use stiction::solve::{Method, StepControl, Tolerance};

/// LuGre behind a type the system does not recognise: it takes the boxed path.
#[derive(Debug, Clone)]
struct Opaque(LuGre);

impl FrictionModel for Opaque {
    fn name(&self) -> &'static str {
        self.0.name()
    }
    fn n_states(&self) -> usize {
        self.0.n_states()
    }
    fn state_names(&self) -> Vec<String> {
        self.0.state_names()
    }
    fn force(&self, c: &Contact, z: &[f64]) -> f64 {
        self.0.force(c, z)
    }
    fn derivatives(&self, c: &Contact, z: &[f64], dz: &mut [f64]) {
        self.0.derivatives(c, z, dz)
    }
    fn force_and_derivatives(&self, c: &Contact, z: &[f64], dz: &mut [f64]) -> f64 {
        self.0.force_and_derivatives(c, z, dz)
    }
    fn partials(&self, c: &Contact, z: &[f64], p: &mut [f64]) -> bool {
        self.0.partials(c, z, p)
    }
    fn steady_force(&self, v: f64) -> f64 {
        self.0.steady_force(v)
    }
    fn params(&self) -> Vec<ParamSpec> {
        self.0.params()
    }
    fn values(&self) -> Vec<f64> {
        self.0.values()
    }
    fn with_values(&self, values: &[f64]) -> Result<Box<dyn FrictionModel>, ParamError> {
        self.0.with_values(values)
    }
    fn clone_box(&self) -> Box<dyn FrictionModel> {
        Box::new(self.clone())
    }
}

fn assert_same_bits(a: &Solution, b: &Solution, what: &str) {
    assert_eq!(a.status, b.status, "{what}: status");
    assert_eq!(a.t.len(), b.t.len(), "{what}: samples");
    assert!(a.t.len() > 100, "{what}: {} samples", a.t.len());
    assert_eq!(
        (a.stats.accepted, a.stats.rejected, a.stats.rhs_evals, a.stats.jacobians),
        (b.stats.accepted, b.stats.rejected, b.stats.rhs_evals, b.stats.jacobians),
        "{what}: counters"
    );
    for (k, (ta, tb)) in a.t.iter().zip(&b.t).enumerate() {
        assert_eq!(ta.to_bits(), tb.to_bits(), "{what}: t[{k}]");
    }
    for (i, (xa, xb)) in a.x.iter().zip(&b.x).chain(a.y.iter().zip(&b.y)).enumerate() {
        for (k, (p, q)) in xa.iter().zip(xb).enumerate() {
            assert_eq!(p.to_bits(), q.to_bits(), "{what}: column {i}, sample {k}: {p} vs {q}");
        }
    }
    assert_eq!(a.events.len(), b.events.len(), "{what}: events");
}

/// The same run with LuGre recognised (concrete) and hidden (boxed).
fn both(plant: &dyn Plant, act: Actuation, opts: Options, t_end: f64) -> (Solution, Solution) {
    let sim = Simulator::new(opts);
    let run = |friction: Box<dyn FrictionModel>| {
        let mut sys =
            FrictionSystem::with_actuation(plant.clone_box(), friction, Treatment::Exact, act.clone());
        let x0 = sys.initial_state(&vec![0.0; plant.dim()]);
        sim.run(&mut sys, 0.0, &x0, t_end)
    };
    (run(Box::new(LuGre::table1())), run(Box::new(Opaque(LuGre::table1()))))
}

#[test]
fn the_rig_gives_the_bits_of_the_boxed_path() {
    // the LuGre rig of the paper (Figs. 5-6) through its stick-slip cycles, both stiff methods
    for (method, control) in
        [(Method::Rodas5p, StepControl::Predictive), (Method::Ros34pw2, StepControl::Integral)]
    {
        let opts = Options {
            method,
            step_control: control,
            tol: Tolerance { rtol: 1e-8, atol: 1e-10 },
            sampling: Sampling::Interval(0.05),
            ..Options::default()
        };
        let (a, b) = both(&StickSlipRig::paper(), Actuation::Open(Input::Constant(0.0)), opts, 30.0);
        assert_same_bits(&a, &b, method.name());
    }
}

#[test]
fn a_sampled_pid_on_a_mass_gives_the_bits_of_the_boxed_path() {
    // the LuGre paper's hunting case (Kp 3, Ki 4, Kv 6, step to 1) under 1 kHz digital PID
    let sampler = Sampler { ts: 1e-3, delay: 0, counts_per_unit: None, t_first: 0.0 };
    let fb = Feedback::new(
        Box::new(Pid::pid(3.0, 4.0, 6.0)),
        Reference::Constant(1.0),
        Actuator::default(),
        Some(sampler),
    );
    let opts = Options {
        method: Method::Rodas5p,
        tol: Tolerance { rtol: 1e-8, atol: 1e-12 },
        sampling: Sampling::Interval(0.01),
        ..Options::default()
    };
    let (a, b) = both(&Mass::new(1.0, 0.0).unwrap(), Actuation::Feedback(fb), opts, 10.0);
    assert_same_bits(&a, &b, "sampled pid");
    // and a continuous one, whose controller state is part of the system's state
    let fb =
        Feedback::new(Box::new(Pid::pid(3.0, 4.0, 6.0)), Reference::Constant(1.0), Actuator::default(), None);
    let opts = Options { method: Method::Rodasp, sampling: Sampling::Interval(0.01), ..Options::default() };
    let (a, b) = both(&Mass::new(1.0, 0.0).unwrap(), Actuation::Feedback(fb), opts, 10.0);
    assert_same_bits(&a, &b, "continuous pid");
}
