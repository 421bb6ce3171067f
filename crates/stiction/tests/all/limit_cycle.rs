//! Shooting on a Poincaré section (`[analysis.limit_cycle]`) against plain long simulation:
//! the LuGre paper's PID hunting cycle (Kp 3, Ki 4, Kv 6; period 24.437 s, Figs. 7-8).

use stiction::analyses::{LimitCycleResult, PeriodResult};
use stiction::Experiment;

fn hunting() -> Experiment {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../experiments/lugre_pid_hunting.toml");
    Experiment::from_file(path)
        .and_then(|e| e.with("output.plots", toml::Value::Array(vec![])))
        .and_then(|e| e.with("analysis.limit_cycle.velocity", 1e-3))
        .unwrap()
}

fn cycle(e: Experiment) -> (LimitCycleResult, PeriodResult) {
    let r = e.run().unwrap();
    assert!(r.status.is_success(), "{:?}", r.status);
    let lc = r.analysis.get::<LimitCycleResult>().expect("a limit cycle").clone();
    let p = r.analysis.get::<PeriodResult>().expect("a period").clone();
    (lc, p)
}

#[test]
fn shooting_finds_the_hunting_cycle_of_the_lugre_paper_with_its_multipliers() {
    // the base run at a tight tolerance: its intervals between slip onsets converge to the
    // period the long simulation sees, an independent measurement of the same cycle
    let base = hunting().with("solver.rtol", 1e-11).and_then(|e| e.with("solver.atol", 1e-14)).unwrap();
    // shooting from the second slip onset, far in the transient (interval 20.1 s, not 24.4)
    let (lc, p) = cycle(base.with("analysis.limit_cycle.from_onset", 1i64).unwrap());
    assert!(lc.converged && lc.residual < 1e-9, "{lc:?}");
    assert!(lc.iterations >= 2, "started far off, Newton needs more than one step: {lc:?}");
    let t = lc.period_s;
    assert!((t - 24.437).abs() < 1e-3, "the paper's period 24.437 s, got {t}");
    let last = *p.intervals.last().unwrap();
    assert!((t - last).abs() < 1e-9 * t, "shooting {t} vs the long run's last interval {last}");
    // the fixed point lies on the section
    assert_eq!(lc.state[1], ("v".to_string(), 1e-3));
    // stable, as the simulation shows (hunting is an attractor), with a real leading
    // multiplier: the contraction of the intervals towards the period, measured in the run
    assert_eq!(lc.stability, "stable");
    let mu = &lc.multipliers[0];
    assert!(mu.im == 0.0 && mu.re > 0.0 && mu.re < 0.02, "{mu:?}");
    let d: Vec<f64> = p.intervals.iter().map(|i| i - t).collect();
    let k = (0..d.len() - 1)
        .find(|&k| d[k].abs() < 1e-5 * t && d[k + 1].abs() > 1e-8 * t)
        .expect("a pair in the linear regime");
    let ratio = d[k + 1] / d[k];
    assert!((ratio / mu.re - 1.0).abs() < 0.1, "contraction of the run {ratio} vs multiplier {}", mu.re);
    // the friction state's multipliers are tiny (the bristle settles within a cycle)
    assert!(lc.multipliers[1..].iter().all(|m| m.abs < 1e-4), "{:?}", lc.multipliers);
}

#[test]
fn the_cycle_does_not_depend_on_the_start_or_the_difference_step() {
    let (a, _) = cycle(hunting());
    let (b, _) = cycle(hunting().with("analysis.limit_cycle.from_onset", 2i64).unwrap());
    let (c, _) = cycle(hunting().with("analysis.limit_cycle.fd_step", 1e-5).unwrap());
    for o in [&b, &c] {
        assert!((o.period_s - a.period_s).abs() < 1e-9 * a.period_s, "{} vs {}", o.period_s, a.period_s);
        for ((n, x), (_, y)) in a.state.iter().zip(&o.state) {
            assert!((x - y).abs() <= 1e-7 * x.abs().max(1e-5), "{n}: {x} vs {y}");
        }
        let (ma, mo) = (a.multipliers[0].re, o.multipliers[0].re);
        assert!((ma - mo).abs() < 1e-4 * ma, "leading multiplier {ma} vs {mo}");
    }
}

#[test]
fn shooting_refuses_sampled_and_driven_systems_and_says_why() {
    // a sampled loop is shot on the stroboscopic section, which needs `samples` and no
    // discrete state besides the plant's: the PID's integral is one
    let sampled = hunting().with("sampling.ts", 0.01).unwrap();
    let e = sampled.run().unwrap_err();
    assert!(e.path.ends_with("samples") && e.message.contains("stroboscopic"), "{e}");
    let e = sampled.clone().with("analysis.limit_cycle.samples", 100i64).unwrap().run().unwrap_err();
    assert!(e.path.ends_with("velocity") && e.message.contains("give `samples` only"), "{e}");
    let strobe = sampled.with("analysis.limit_cycle", toml::toml! { samples = 100 }).unwrap();
    let e = strobe.run().unwrap_err();
    assert!(e.message.contains("P/PD loop (ki = 0") && e.message.contains("integral"), "{e}");
    let e = strobe
        .clone()
        .with("controller.ki", 0.0)
        .unwrap()
        .with("experiment.t_end", 12.345)
        .unwrap()
        .run()
        .unwrap_err();
    assert!(e.message.contains("sample instant"), "{e}");
    // and `samples` without sampling is refused
    let e = hunting().with("analysis.limit_cycle.samples", 10i64).unwrap().run().unwrap_err();
    assert!(e.path.ends_with("samples") && e.message.contains("[sampling]"), "{e}");
    let driven = hunting()
        .with(
            "reference",
            toml::toml! { type = "sine"
            amplitude = 1.0
            omega = 1.0 },
        )
        .unwrap();
    let e = driven.run().unwrap_err();
    assert!(e.message.contains("reference") && e.message.contains("constant"), "{e}");
    let bad = hunting().with("analysis.limit_cycle.fd_step", 0.5).unwrap();
    let e = bad.run().unwrap_err();
    assert!(e.path.ends_with("fd_step") && e.message.contains("allowed (0, 0.1]"), "{e}");
    // no onset to start from: a status-free explanation in the summary, not a panic
    let r = hunting().with("analysis.limit_cycle.from_onset", 99i64).unwrap().run().unwrap();
    assert!(r.analysis.get::<LimitCycleResult>().is_none());
    let j = r.analysis.json("limit_cycle").unwrap();
    assert!(j["unavailable"].as_str().unwrap().contains("slip onset 99"), "{j}");
}

#[test]
fn shooting_goes_through_true_stick_phases_of_a_set_valued_model() {
    // the same loop with static Stribeck friction, set-valued at rest: every cycle has a
    // stuck phase ended by the located break-away event
    let stribeck = toml::toml! { model = "stribeck"
    fc = 1.0
    fs = 1.5
    vs = 0.001
    sigma2 = 0.4 };
    let e = hunting()
        .with("friction", stribeck)
        .and_then(|e| e.with("solver.rtol", 1e-11))
        .and_then(|e| e.with("solver.atol", 1e-14))
        .and_then(|e| e.with("analysis.limit_cycle.from_onset", 1i64))
        .unwrap();
    let r = e.run().unwrap();
    assert!(r.events.by_kind.get("stick").copied().unwrap_or(0) >= 5, "{:?}", r.events.by_kind);
    let lc = r.analysis.get::<LimitCycleResult>().expect("a limit cycle");
    let p = r.analysis.get::<PeriodResult>().unwrap();
    assert!(lc.converged, "{lc:?}");
    let last = *p.intervals.last().unwrap();
    assert!((lc.period_s - last).abs() < 1e-9 * last, "shooting {} vs the run {last}", lc.period_s);
    assert_eq!(lc.stability, "stable");
    // sticking forgets the velocity and freezes the position: break-away happens on a curve
    // of the section, so the map has rank one and its second multiplier vanishes
    assert_eq!(lc.multipliers.len(), 2);
    assert!(lc.multipliers[0].abs > 1e-3 && lc.multipliers[1].abs < 1e-6, "{:?}", lc.multipliers);
}
