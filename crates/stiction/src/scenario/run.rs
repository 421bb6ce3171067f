//! Running a scenario with its analyses (exact velocity crossings for periods and
//! break-away).

use super::Scenario;
use crate::analysis::crossings::Crossings;
use crate::analysis::period::{from_crossings, Period};
use crate::core::OdeSystem;
use crate::sim::{simulator::Report, Recorder, Simulator};

/// A finished run.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// Simulator report (status, statistics, final state).
    pub report: Report,
    /// Stick-slip period from velocity up-crossings (`analysis.period_velocity`).
    pub period: Option<Period>,
    /// Times of velocity up-crossings used for the period [s].
    pub slip_onsets: Vec<f64>,
    /// Break-away at the first velocity up-crossing of `analysis.breakaway_velocity`.
    pub breakaway: Option<Breakaway>,
}

/// The instant the contact breaks away (velocity crosses a level upwards).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Breakaway {
    /// Time [s].
    pub t: f64,
    /// Applied force at that instant [N].
    pub applied: f64,
    /// Friction force at that instant [N].
    pub friction: f64,
}

/// Run `sc` from its initial state, pushing samples to `rec`.
pub fn run(sc: &mut Scenario, rec: &mut dyn Recorder) -> Outcome {
    let sim = Simulator::new(sc.options.clone());
    let vi = sc.velocity_index;
    let sys: &mut dyn OdeSystem = sc.system.as_mut();
    let (t0, t_end, x0) = (sc.t0, sc.t_end, sc.x0.clone());
    let a = sc.analysis.clone();
    let names = sys.output_names();
    let col = |name: &str| names.iter().position(|n| n == name);
    let (ia, ifr) = (col("f_applied"), col("friction"));
    match (vi, a.period_velocity, a.breakaway_velocity) {
        (Some(vi), p, b) if p.is_some() || b.is_some() => {
            let level_p = p.unwrap_or(f64::INFINITY);
            let level_b = b.unwrap_or(f64::INFINITY);
            let mut cp = Crossings::new(sys, vi, level_p);
            let mut cb = Crossings::new(&mut cp, vi, level_b);
            let report = sim.run_with(&mut cb, t0, &x0, t_end, rec);
            let breakaway = match (b, cb.up.first(), ia, ifr) {
                (Some(_), Some(&t), Some(ia), Some(ifr)) => {
                    let y = &cb.up_outputs[0];
                    Some(Breakaway { t, applied: y[ia], friction: y[ifr] })
                }
                _ => None,
            };
            drop(cb);
            let period = p.and_then(|_| from_crossings(&cp.up, 1));
            Outcome {
                report,
                period,
                slip_onsets: if p.is_some() { cp.up.clone() } else { Vec::new() },
                breakaway,
            }
        }
        _ => Outcome {
            report: sim.run_with(sys, t0, &x0, t_end, rec),
            period: None,
            slip_onsets: Vec::new(),
            breakaway: None,
        },
    }
}
