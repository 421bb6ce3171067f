//! A Zeno accumulation of events (a bouncing ball with restitution below one: infinitely
//! many impacts before a finite time) ends as an `EventChatter` status at the accumulation
//! time, quickly, instead of grinding the step size down.

use stiction::core::{EventAction, OdeSystem};
use stiction::sim::{Options, Simulator, Status};

struct Ball {
    restitution: f64,
}

impl OdeSystem for Ball {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = -9.81;
    }
    fn n_events(&self) -> usize {
        1
    }
    fn events(&self, _t: f64, x: &[f64], g: &mut [f64]) {
        // the floor, active while falling or at rest above it
        g[0] = if x[1] > 0.0 { 1.0 } else { x[0] };
    }
    fn on_event(&mut self, _t: f64, x: &mut [f64], _index: usize) -> (EventAction, &'static str) {
        x[0] = 0.0;
        x[1] *= -self.restitution;
        (EventAction::Continue, "impact")
    }
}

#[test]
fn a_bouncing_ball_stops_at_the_zeno_time_with_event_chatter() {
    let (g, e, h): (f64, f64, f64) = (9.81, 0.5, 1.0);
    // first impact at sqrt(2h/g) with speed v1; each flight lasts 2 v/g and v shrinks by e
    let t1 = (2.0 * h / g).sqrt();
    let v1 = g * t1;
    let t_zeno = t1 + 2.0 * e * v1 / (g * (1.0 - e));
    let t0 = std::time::Instant::now();
    let sol = Simulator::new(Options::default()).run(&mut Ball { restitution: e }, 0.0, &[h, 0.0], 5.0);
    let wall = t0.elapsed().as_secs_f64();
    match sol.status {
        Status::EventChatter { t, .. } => {
            assert!((t - t_zeno).abs() < 1e-6, "stopped at {t}, Zeno time {t_zeno}")
        }
        ref s => panic!("expected event chatter, got {s:?} after {} events", sol.events.len()),
    }
    assert!(wall < 5.0, "took {wall} s");
}
