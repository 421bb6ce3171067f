//! `[analysis.sliding_stability]`: linear stability of steady sliding on the stick-slip rig
//! (`m ẍ = k (y0 + vp t − x) − F`) with a dynamic friction model without element switches
//! (LuGre, Dahl, elasto-plastic). Steady sliding moves at `v = vp` with the friction states
//! at their steady values (found by driving the model at `vp` for `settle_s`) and the spring
//! stretched by `F_ss(vp)/k`; in the stretch coordinate `s = y0 + vp t − x` the system is
//! autonomous, and its Jacobian (central differences of the run's own right-hand side)
//! decides: all eigenvalues in the left half-plane — steady sliding is stable, no stick-slip
//! grows from near it; one pair on the right — it is unstable, and stick-slip (or another
//! attractor) takes over. This is the linear boundary a (k, vp) stick-slip map is read against.

use super::{Analysis, BaseRun};
use crate::analysis::crossings::Probe;
use crate::model::friction::Contact;
use crate::model::input::Input;
use crate::model::kinematic::KinematicDrive;
use crate::scenario::spec::PlantSpec;
use crate::scenario::{Scenario, SpecError};
use crate::sim::{Options, Sampling, Simulator};
use serde::{Deserialize, Serialize};

/// The steady-sliding stability analysis.
pub struct SlidingStability;

/// `[analysis.sliding_stability]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SlidingStabilityConfig {
    /// Sliding time at `vp` that settles the friction states [s] (default 10).
    #[serde(default = "ten")]
    pub settle_s: f64,
}

fn ten() -> f64 {
    10.0
}

/// The linearisation at steady sliding.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SlidingStabilityResult {
    /// Steady friction force `F_ss(vp)` [N].
    pub steady_force: f64,
    /// Steady friction states.
    pub steady_states: Vec<f64>,
    /// Eigenvalues `[re, im]` of the Jacobian [1/s], by decreasing real part.
    pub eigenvalues: Vec<[f64; 2]>,
    /// Largest real part [1/s].
    pub max_real: f64,
    /// `max_real < 0`: steady sliding is linearly stable.
    pub stable: bool,
}

impl Analysis for SlidingStability {
    const NAME: &'static str = "sliding_stability";
    const DOC: &'static str =
        "linear stability of steady sliding on the stick-slip rig (eigenvalues at v = vp)";
    type Config = SlidingStabilityConfig;
    type Output = SlidingStabilityResult;

    fn prepare(cfg: &SlidingStabilityConfig, sc: &Scenario) -> Result<Vec<Probe>, SpecError> {
        let PlantSpec::StickSlipRig(p) = &sc.spec.plant else {
            return Err(SpecError::at(
                "",
                "needs `[plant] type = \"stick_slip_rig\"` (steady sliding at v = vp)",
            ));
        };
        if p.vp == 0.0 {
            return Err(SpecError::at("", "needs plant.vp != 0: at vp = 0 there is no steady sliding"));
        }
        if sc.spec.controller.is_some() {
            return Err(SpecError::at("", "the rig is driven by its spring: no [controller]"));
        }
        let f = &sc.friction;
        if f.static_limit().is_some() || f.n_switches() > 0 || f.n_states() == 0 {
            return Err(SpecError::at(
                "",
                format!(
                    "model `{}` is not a smooth dynamic model (set-valued maps and element models switch): use lugre, dahl or elasto_plastic",
                    f.name()
                ),
            ));
        }
        if !(cfg.settle_s.is_finite() && cfg.settle_s > 0.0) {
            return Err(SpecError::at(
                "settle_s",
                format!("value {} is out of range: allowed (0, inf) s", cfg.settle_s),
            ));
        }
        Ok(Vec::new())
    }

    fn evaluate(cfg: &SlidingStabilityConfig, run: &BaseRun<'_>) -> Result<SlidingStabilityResult, String> {
        let sc = run.scenario;
        let PlantSpec::StickSlipRig(p) = &sc.spec.plant else { return Err("not a stick-slip rig".into()) };
        let f = &sc.friction;
        let nz = f.n_states();
        // the friction states at steady sliding: drive the model at vp
        let mut drive = KinematicDrive::new(f.clone(), Input::Constant(p.vp));
        let opts = Options { sampling: Sampling::None, ..Options::default() };
        let mut x0 = vec![0.0];
        x0.extend(std::iter::repeat_n(0.0, nz));
        let sol = Simulator::new(opts).run(&mut drive, 0.0, &x0, cfg.settle_s);
        if !sol.status.is_success() {
            return Err(format!("settling the friction states failed: {}", sol.status.name()));
        }
        let z = sol.last_state()[1..].to_vec();
        let steady_force = f.force(&Contact::moving(p.vp * cfg.settle_s, p.vp), &z);
        // the steady state of the rig at t = 0: stretch F_ss/k, velocity vp
        let mut x = vec![p.y0 - steady_force / p.k, p.vp];
        x.extend(&z);
        let n = x.len();
        if sc.system.dim() != n {
            return Err(format!("the system has {} states, expected {n}", sc.system.dim()));
        }
        let mut jac = nalgebra::DMatrix::zeros(n, n);
        let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
        for j in 0..n {
            let h = 1e-6 * x[j].abs().max(1e-6);
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp[j] += h;
            xm[j] -= h;
            sc.system.rhs(0.0, &xp, &mut fp);
            sc.system.rhs(0.0, &xm, &mut fm);
            for i in 0..n {
                jac[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
            }
        }
        let mut eig: Vec<[f64; 2]> = jac.complex_eigenvalues().iter().map(|c| [c.re, c.im]).collect();
        eig.sort_by(|a, b| b[0].total_cmp(&a[0]).then(b[1].total_cmp(&a[1])));
        let max_real = eig.first().map_or(f64::NAN, |e| e[0]);
        Ok(SlidingStabilityResult {
            steady_force,
            steady_states: z,
            eigenvalues: eig,
            max_real,
            stable: max_real < 0.0,
        })
    }
}
