//! Break-away from a stuck contact is a slip, never a "graze": the shipped Coulomb runs whose
//! static and sliding levels are equal (no net force at break-away, v ~ t²) under every stiff
//! method. A stuck velocity is zero up to the round-off of the stage solves (~1e-19 m/s); left in
//! at the break-away, a negative one fired the new slip mode's guard at once.

use stiction::Experiment;

use crate::common;
use common::shipped;

#[test]
fn shipped_coulomb_runs_break_away_without_a_graze_under_every_stiff_method() {
    for name in ["pid_coulomb_stick_slip", "reset_integral_coulomb", "friction_observer_tracking"] {
        for method in ["ros34pw2", "rodasp", "rodas5p"] {
            let e = Experiment::from_file(shipped(name))
                .unwrap()
                .with("solver.method", method)
                .unwrap()
                .with("output.plots", toml::Value::Array(vec![]))
                .unwrap();
            for r in e.run_all().unwrap() {
                let ev = &r.events;
                assert!(
                    ev.by_kind.contains_key("slip"),
                    "{} {method}: no slip at all: {:?}",
                    r.run,
                    ev.by_kind
                );
                assert!(!ev.by_kind.contains_key("graze"), "{} {method}: {:?}", r.run, ev.by_kind);
                // no mode change undone at the same instant (slip, stick, slip at one t)
                for w in ev.list.windows(2) {
                    let same = (w[1].t - w[0].t).abs() <= 1e-12 * w[0].t.abs().max(1.0);
                    assert!(
                        !(same && w[0].kind != w[1].kind && ["slip", "stick"].contains(&w[1].kind)),
                        "{} {method}: {:?} then {:?}",
                        r.run,
                        w[0],
                        w[1]
                    );
                }
            }
        }
    }
}
