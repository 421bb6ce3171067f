//! `[analysis.energy]`: the energy balance of a run, a verification figure.
//!
//! The run is repeated with five more states integrated beside it by the same solver: the
//! input work `W_u = ∫ u v dt`, the friction work `W_F = ∫ F v dt`, the first-order drive's
//! damping `W_D = ∫ D w² dt`, the stick-slip rig's pulling work `W_pull = ∫ k s vp dt`
//! (`s = y0 + vp t − x` the spring stretch) and the throughput (below). The mechanical energy is `E = ½ m v² + ½ k x²` (mass with spring), `½ m v²
//! + ½ k s²` (rig), `½ J w²` (first-order drive), and the balance
//!
//! `E(t_end) − E(t0) = W_u − W_F − W_D + W_pull`
//!
//! must close to the integration tolerance; `residual` is the difference, `relative_residual`
//! it over the energy that flowed (`throughput`, the integral of the absolute powers: a drive
//! that returns to rest has net input work near zero however much it moved). `W_F` is the
//! friction work, dissipation and stored presliding energy together; it is split by the energy
//! the model's states hold (`FrictionModel::stored_energy`: LuGre's bristles `½ σ0 z²`, the
//! Maxwell-slip elements `Σ ½ k_i z_i²`) into `friction_stored` (its change over the run) and
//! `friction_dissipated = W_F − ΔE_z`. For exact Coulomb friction `W_F` is `Fc` times the
//! distance slid, all of it dissipated.

use super::{Analysis, BaseRun};
use crate::analysis::crossings::Probe;
use crate::core::{EventAction, OdeSystem};
use crate::scenario::spec::PlantSpec;
use crate::scenario::{Scenario, SpecError};
use crate::sim::{NullRecorder, Options, Sampling, Simulator};
use serde::{Deserialize, Serialize};

/// The energy-balance analysis.
pub struct Energy;

/// `[analysis.energy]` (no keys).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnergyConfig {}

/// The balance at the end of the run [J].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EnergyResult {
    /// Mechanical energy at the start.
    pub initial: f64,
    /// Mechanical energy at the end.
    #[serde(rename = "final")]
    pub final_: f64,
    /// Kinetic energy at the end.
    pub kinetic: f64,
    /// Potential (spring) energy at the end.
    pub potential: f64,
    /// Work of the input (control or drive force) `∫ u v dt`.
    pub input_work: f64,
    /// Work done against friction `∫ F v dt`.
    pub friction_work: f64,
    /// Energy the plant's damping dissipated `∫ D w² dt` (first-order drive; else 0).
    pub damping: f64,
    /// Work of the pulling point on the rig's spring `∫ k s vp dt` (else 0).
    pub pulling_work: f64,
    /// Change of the energy held in the friction model's states `ΔE_z` (LuGre's and the
    /// elasto-plastic bristles' `½ σ0 z²`, the Maxwell-slip/GMS elements' `Σ ½ k_i z_i²`; 0
    /// for memoryless laws; `null` where the model has no such potential: Dahl).
    pub friction_stored: Option<f64>,
    /// What friction dissipated, `W_F − ΔE_z` (`null` with `friction_stored`).
    pub friction_dissipated: Option<f64>,
    /// `ΔE − (W_u − W_F − W_D + W_pull)`.
    pub residual: f64,
    /// The energy that flowed: `∫ (|u v| + |F v| + D w² + |k s vp|) dt`.
    pub throughput: f64,
    /// `|residual|` over the larger of the throughput and the initial energy.
    pub relative_residual: f64,
}

/// The plant's energy and power terms, by plant type.
#[derive(Clone, Copy)]
enum Ledger {
    Mass { m: f64, k: f64 },
    Rig { m: f64, k: f64, vp: f64, y0: f64 },
    Drive { j: f64, d: f64 },
}

impl Ledger {
    fn of(p: &PlantSpec) -> Option<Ledger> {
        Some(match p {
            PlantSpec::Mass(p) => Ledger::Mass { m: p.m, k: p.k },
            PlantSpec::StickSlipRig(p) => Ledger::Rig { m: p.m, k: p.k, vp: p.vp, y0: p.y0 },
            PlantSpec::FirstOrderDrive(p) => Ledger::Drive { j: p.j, d: p.d },
            _ => return None,
        })
    }
    /// `(kinetic, potential)` at `(t, x)`.
    fn energy(&self, t: f64, x: &[f64]) -> (f64, f64) {
        match *self {
            Ledger::Mass { m, k } => (0.5 * m * x[1] * x[1], 0.5 * k * x[0] * x[0]),
            Ledger::Rig { m, k, vp, y0 } => {
                let s = y0 + vp * t - x[0];
                (0.5 * m * x[1] * x[1], 0.5 * k * s * s)
            }
            Ledger::Drive { j, .. } => (0.5 * j * x[1] * x[1], 0.0),
        }
    }
    /// `(damping power, pulling power)`.
    fn plant_power(&self, t: f64, x: &[f64]) -> (f64, f64) {
        match *self {
            Ledger::Drive { d, .. } => (d * x[1] * x[1], 0.0),
            Ledger::Rig { k, vp, y0, .. } => (0.0, k * (y0 + vp * t - x[0]) * vp),
            Ledger::Mass { .. } => (0.0, 0.0),
        }
    }
}

/// The system with five integrals appended: `W_u, W_F, W_D, W_pull` and the throughput.
struct Books<'a> {
    inner: &'a mut (dyn OdeSystem + Send),
    ledger: Ledger,
    n: usize,
    iu: usize,
    if_: usize,
    /// The inner system's outputs, sized once (the right-hand side is called per stage).
    y: std::cell::RefCell<Vec<f64>>,
}

impl OdeSystem for Books<'_> {
    fn dim(&self) -> usize {
        self.n + 5
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        let n = self.n;
        self.inner.rhs(t, &x[..n], &mut dx[..n]);
        let mut y = self.y.borrow_mut();
        self.inner.outputs(t, &x[..n], &mut y);
        let v = x[1];
        let (pd, pp) = self.ledger.plant_power(t, x);
        dx[n] = y[self.iu] * v;
        dx[n + 1] = y[self.if_] * v;
        dx[n + 2] = pd;
        dx[n + 3] = pp;
        dx[n + 4] = dx[n].abs() + dx[n + 1].abs() + pd + pp.abs();
    }
    fn n_events(&self) -> usize {
        self.inner.n_events()
    }
    fn events(&self, t: f64, x: &[f64], g: &mut [f64]) {
        self.inner.events(t, &x[..self.n], g)
    }
    fn on_event(&mut self, t: f64, x: &mut [f64], index: usize) -> (EventAction, &'static str) {
        self.inner.on_event(t, &mut x[..self.n], index)
    }
    fn next_tstop(&self, t: f64) -> Option<f64> {
        self.inner.next_tstop(t)
    }
    fn on_tstop(&mut self, t: f64, x: &mut [f64]) {
        self.inner.on_tstop(t, &mut x[..self.n])
    }
    fn max_step(&self) -> f64 {
        self.inner.max_step()
    }
    fn init(&mut self, t: f64, x: &mut [f64]) {
        self.inner.init(t, &mut x[..self.n])
    }
}

impl Analysis for Energy {
    const NAME: &'static str = "energy";
    const DOC: &'static str =
        "energy balance: input, friction and damping work, kinetic and spring energy, residual";
    type Config = EnergyConfig;
    type Output = EnergyResult;

    fn prepare(_: &EnergyConfig, sc: &Scenario) -> Result<Vec<Probe>, SpecError> {
        if Ledger::of(&sc.spec.plant).is_none() {
            return Err(SpecError::at(
                "",
                "needs a mechanical plant: mass, stick_slip_rig or first_order_drive (the DC motor's electrical side is not booked)",
            ));
        }
        let names = sc.system.output_names();
        if !(names.iter().any(|n| n == "u") && names.iter().any(|n| n == "friction")) {
            return Err(SpecError::at("", "the system has no `u` and `friction` outputs to book"));
        }
        Ok(Vec::new())
    }

    fn evaluate(_: &EnergyConfig, run: &BaseRun<'_>) -> Result<EnergyResult, String> {
        let sc = run.scenario;
        let ledger = Ledger::of(&sc.spec.plant).ok_or("not a mechanical plant")?;
        let mut system = sc.fresh_system().map_err(|e| e.message)?;
        let names = system.output_names();
        let pos = |n: &str| names.iter().position(|c| c == n).ok_or(format!("no `{n}` output"));
        let (iu, if_) = (pos("u")?, pos("friction")?);
        let n = system.dim();
        let y = std::cell::RefCell::new(vec![0.0; names.len()]);
        let mut books = Books { inner: system.as_mut(), ledger, n, iu, if_, y };
        let mut x0 = sc.x0.clone();
        x0.extend([0.0; 5]);
        let opts = Options { sampling: Sampling::None, ..sc.options.clone() };
        let rep = Simulator::new(opts).run_with(&mut books, sc.t0, &x0, sc.t_end, &mut NullRecorder);
        if !rep.status.is_success() {
            return Err(format!("the booked run ended with status {}", rep.status.name()));
        }
        let (k0, p0) = ledger.energy(sc.t0, &sc.x0);
        let (k1, p1) = ledger.energy(rep.t, &rep.x[..n]);
        let w = &rep.x[n..];
        let (initial, final_) = (k0 + p0, k1 + p1);
        let residual = (final_ - initial) - (w[0] - w[1] - w[2] + w[3]);
        let stored = stored_change(sc, &sc.x0, &rep.x[..n])?;
        let scale = w[4].max(initial.abs());
        Ok(EnergyResult {
            initial,
            final_,
            kinetic: k1,
            potential: p1,
            input_work: w[0],
            friction_work: w[1],
            damping: w[2],
            pulling_work: w[3],
            throughput: w[4],
            friction_stored: stored,
            friction_dissipated: stored.map(|e| w[1] - e),
            residual,
            relative_residual: residual.abs() / scale.max(f64::MIN_POSITIVE),
        })
    }
}

/// `ΔE_z` of the friction states between `x0` and `x1` (the system's whole states), found
/// by the model's state names in the system's.
fn stored_change(sc: &Scenario, x0: &[f64], x1: &[f64]) -> Result<Option<f64>, String> {
    let f = &sc.friction;
    let names = f.state_names();
    if names.is_empty() {
        return Ok(f.stored_energy(&[]));
    }
    let all = sc.system.state_names();
    let Some(at) = all.windows(names.len()).position(|w| w == names.as_slice()) else {
        return Ok(None);
    };
    let z = |x: &[f64]| f.stored_energy(&x[at..at + names.len()]);
    Ok(z(x1).zip(z(x0)).map(|(a, b)| a - b))
}
