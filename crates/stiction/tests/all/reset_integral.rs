//! Reset integral control (Beerens et al. 2019) on a mass with Coulomb friction: the reset
//! lands on the error's zero crossing, the stick phases after a reset follow the force
//! balance, continuous (event-located) and sampled (per-sample) resets agree, and the reset
//! removes the slow stick-slip tail of plain PID on the LuGre paper's gains.

use crate::common;

use common::closed_loop;
use stiction::model::control::*;
use stiction::model::friction::Coulomb;
use stiction::sim::{Sampling, Solution, Status};

const GAINS: (f64, f64, f64) = (3.0, 4.0, 6.0); // Kp, Ki, Kd of Canudas de Wit et al. 1995

fn run(law: Box<dyn Controller>, fc: f64, sampler: Option<Sampler>, t_end: f64, s: Sampling) -> Solution {
    let (sol, _) = closed_loop(
        1.0,
        Box::new(Coulomb::new(fc, fc).unwrap()),
        law,
        Reference::Constant(1.0),
        sampler,
        0.0,
        t_end,
        s,
    );
    assert_eq!(sol.status, Status::Success);
    sol
}

fn reset(kp: f64, ki: f64, kd: f64) -> Box<dyn Controller> {
    Box::new(ResetIntegral::new(Pid::pid(kp, ki, kd)))
}

/// Rows recorded at instant `t`: (first = before the jump, last = after it).
fn rows_at(sol: &Solution, t: f64) -> (usize, usize) {
    (sol.t.iter().position(|&s| s == t).unwrap(), sol.t.iter().rposition(|&s| s == t).unwrap())
}

#[test]
fn continuous_reset_lands_on_the_zero_crossing_and_stick_phases_follow_the_force_balance() {
    let (kp, ki, kd, fc) = (4.0, 2.0, 1.0, 0.5);
    let sol = run(reset(kp, ki, kd), fc, None, 40.0, Sampling::EverySteps);
    let (x, z, side) =
        (sol.column("x").unwrap(), sol.column("integral_e").unwrap(), sol.column("error_side").unwrap());
    let resets: Vec<f64> = sol.events.iter().filter(|e| e.kind == "integrator_reset").map(|e| e.t).collect();
    assert!(resets.len() >= 3, "{:?}", sol.events);
    for &te in &resets {
        let (pre, post) = rows_at(&sol, te);
        assert!((1.0 - x[pre]).abs() < 1e-9, "reset at e = {} (t = {te})", 1.0 - x[pre]);
        assert!(z[pre] * side[post] < 0.0, "sign condition: z = {} on the new side {}", z[pre], side[post]);
        assert_eq!(z[post], 0.0);
    }
    // stuck at e with integral z: e constant, z grows at rate e, break-away when
    // Kp e + Ki z reaches sgn(e) Fc; a reset leaves z ≈ 0, so this stick lasts long
    let mut checked = 0;
    for w in sol.events.windows(2).filter(|w| w[0].kind == "stick" && w[1].kind == "slip") {
        let (_, k) = rows_at(&sol, w[0].t);
        let e = 1.0 - x[k];
        let t_b = w[0].t + ((e.signum() * fc - kp * e) / ki - z[k]) / e;
        assert!((w[1].t - t_b).abs() < 1e-8 * t_b, "stuck until {} vs force balance {t_b}", w[1].t);
        checked += 1;
    }
    assert!(checked >= 2);
}

#[test]
fn sampled_reset_converges_to_the_event_located_continuous_reset_at_first_order() {
    // Two independent paths: the crossing located as a simulator event (continuous) and seen
    // at the first sample past it (sampled, ZOH, forward-Euler integrator): the sampled
    // trajectory must approach the continuous one as O(ts).
    let (kp, ki, kd) = GAINS;
    let cont = run(reset(kp, ki, kd), 1.0, None, 10.0, Sampling::Interval(0.01));
    let dev = |ts: f64| {
        let sampler = Sampler { ts, delay: 0, counts_per_unit: None, t_first: 0.0 };
        let samp = run(reset(kp, ki, kd), 1.0, Some(sampler), 10.0, Sampling::Interval(0.01));
        let (a, b) = (cont.column("x").unwrap(), samp.column("x").unwrap());
        a.iter().zip(b).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max)
    };
    let (d1, d2) = (dev(1e-3), dev(1e-4));
    println!("max |x_cont - x_sampled|: ts 1e-3 {d1:e}, ts 1e-4 {d2:e}, ratio {}", d1 / d2);
    assert!(d2 < 2e-4, "{d2}");
    assert!(d1 / d2 > 5.0 && d1 / d2 < 20.0, "first order: ratio {}", d1 / d2);
}

#[test]
fn reset_removes_the_slow_stick_slip_tail_of_plain_pid() {
    let (kp, ki, kd) = GAINS;
    let s = Sampling::Interval(0.01);
    let plain = run(Box::new(Pid::pid(kp, ki, kd)), 1.0, None, 60.0, s.clone());
    let with = run(reset(kp, ki, kd), 1.0, None, 60.0, s);
    let err = |sol: &Solution, from: f64| {
        sol.t
            .iter()
            .zip(sol.column("x").unwrap())
            .filter(|(t, _)| **t >= from)
            .map(|(_, x)| (1.0 - x).abs())
            .fold(0.0, f64::max)
    };
    let over = |sol: &Solution| sol.column("x").unwrap().iter().fold(f64::MIN, |m, x| m.max(x - 1.0));
    println!(
        "late error: plain {:e} reset {:e}; overshoot {} vs {}",
        err(&plain, 50.0),
        err(&with, 10.0),
        over(&plain),
        over(&with)
    );
    assert!(err(&with, 10.0) < 1e-3, "reset settled by 10 s");
    assert!(err(&plain, 50.0) > 1e-3, "plain PID still in stick-slip after 50 s");
    assert!(over(&with) < 0.2 * over(&plain));
}
