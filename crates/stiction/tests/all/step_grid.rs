//! Recorded and replayed step grids (`sim::StepGrid`): a replay of a run's own steps
//! reproduces it, a replay at nearby parameters is a smooth function of them (its difference
//! quotients converge where two adaptive runs' do not), and a grid that does not suit the
//! system is flagged.

use std::sync::Arc;
use stiction::experiment::Experiment;
use stiction::sim::{Sampling, Simulator, StepGrid};

const MODEL: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../bench/lugre_id/model.toml");

/// x at 0.01 s intervals over 0-20 s of the identification benchmark's model with `path`
/// set to `value`, on `grid`; the recorded steps and the count of replayed steps over the
/// tolerance.
fn run(path: &str, value: f64, grid: StepGrid) -> (Vec<f64>, Vec<f64>, u64) {
    try_run(path, value, grid).unwrap()
}

/// As [`run`]; `Err(status)` where the run fails.
fn try_run(path: &str, value: f64, grid: StepGrid) -> Result<(Vec<f64>, Vec<f64>, u64), String> {
    let e = Experiment::from_file(MODEL).unwrap().with(path, value).unwrap();
    let mut sc = e.build_selected().unwrap().scenario;
    let mut opts = sc.options.clone();
    let times: Arc<[f64]> = (0..=2000).map(|k| k as f64 * 0.01).collect();
    opts.sampling = Sampling::At(times);
    opts.grid = grid;
    let sol = Simulator::new(opts).run(sc.system.as_mut(), sc.t0, &sc.x0, sc.t_end);
    if !sol.status.is_success() {
        return Err(format!("{:?}", sol.status));
    }
    Ok((sol.column("x").unwrap().to_vec(), sol.steps, sol.stats.over_tolerance))
}

#[test]
fn a_replay_reproduces_its_run_and_differences_on_one_grid_are_smooth() {
    let (x, steps, _) = run("friction.fs", 1.5, StepGrid::Record);
    assert!(steps.len() > 100 && steps.windows(2).all(|w| w[0] < w[1]), "{} steps", steps.len());
    let grid: Arc<[f64]> = steps.clone().into();
    let (xr, steps_r, over) = run("friction.fs", 1.5, StepGrid::Replay(grid.clone()));
    assert!(steps_r.is_empty());
    let dev = x.iter().zip(&xr).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    // the same steps; only the Jacobian refreshes that rejections caused differ
    assert!(dev < 1e-7, "replay deviates by {dev:e} m");
    assert_eq!(over, 0, "replaying its own grid is within the tolerance");
    // difference quotients of x(19.99 s) by sigma1 (a parameter this output hardly sees) at
    // two steps: on one grid they agree to O(h); between two adaptive runs they are the
    // integration noise over h and do not
    let s1 = 316.22776601683796;
    let quotient = |h: f64, frozen: bool| -> f64 {
        let g = if frozen { StepGrid::Replay(grid.clone()) } else { StepGrid::Adaptive };
        let (base, _, _) = run("friction.sigma1", s1, g.clone());
        let (xp, _, _) = run("friction.sigma1", s1 * (1.0 + h), g);
        (xp[1999] - base[1999]) / (s1 * h)
    };
    let (f1, f2) = (quotient(1e-5, true), quotient(1e-7, true));
    let (a1, a2) = (quotient(1e-5, false), quotient(1e-7, false));
    eprintln!("frozen {f1:e} {f2:e}, adaptive {a1:e} {a2:e}");
    assert!((f1 - f2).abs() < 1e-3 * f1.abs(), "frozen quotients {f1:e} vs {f2:e}");
    assert!((a1 - a2).abs() > 10.0 * (f1 - f2).abs(), "adaptive quotients {a1:e} vs {a2:e}");
}

#[test]
fn a_grid_replayed_where_it_does_not_suit_is_flagged() {
    let (_, steps, _) = run("friction.fs", 1.5, StepGrid::Record);
    let grid = StepGrid::Replay(steps.clone().into());
    // 0.1 % off: the slip hardly moves; 15 % off it starts seconds earlier, on long steps,
    // where the replay either fails outright or flags its steps
    let (_, _, near) = run("friction.fs", 1.5015, grid.clone());
    assert!(near * 100 <= steps.len() as u64, "{near} of {} steps over the tolerance", steps.len());
    match try_run("friction.fs", 1.3, grid) {
        Ok((_, _, far)) => assert!(far * 100 > steps.len() as u64, "{far} of {} steps flagged", steps.len()),
        Err(status) => assert!(status.contains("NonFinite") || status.contains("StepSize"), "{status}"),
    }
}

#[test]
fn a_state_recorder_keeps_the_column_a_full_recording_has_without_outputs() {
    use stiction::sim::{Recorder, StateRecorder};
    // counts the output evaluations the simulator makes on its behalf
    struct Counting(StateRecorder, usize);
    impl Recorder for Counting {
        fn sample(&mut self, t: f64, x: &[f64], y: &[f64]) -> stiction::sim::Flow {
            self.1 += y.iter().filter(|v| **v != 0.0).count();
            self.0.sample(t, x, y)
        }
        fn wants_outputs(&self) -> bool {
            false
        }
    }
    let (x, _, _) = run("friction.fs", 1.5, StepGrid::Adaptive);
    let e = Experiment::from_file(MODEL).unwrap();
    let mut sc = e.build_selected().unwrap().scenario;
    let mut opts = sc.options.clone();
    opts.sampling = Sampling::At((0..=2000).map(|k| k as f64 * 0.01).collect());
    let mut rec = Counting(StateRecorder { index: 0, values: Vec::new() }, 0);
    let rep = Simulator::new(opts).run_with(sc.system.as_mut(), sc.t0, &sc.x0, sc.t_end, &mut rec);
    assert!(rep.status.is_success());
    assert_eq!(rec.0.values, x, "the same x, bit for bit");
    assert_eq!(rec.1, 0, "no output was evaluated");
}
