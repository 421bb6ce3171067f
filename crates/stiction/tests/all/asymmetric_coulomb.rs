//! Asymmetric Coulomb friction through the stick/slip machine against its closed form: the
//! spring-mass of `experiments/asymmetric_coulomb_oscillator.toml` swings half periods about
//! a centre that depends on the direction, and sticks where the spring force first lies inside
//! the asymmetric static bounds. A symmetric law reads the same through the bounds.

use stiction::analyses::TurningPoint;
use stiction::model::friction::{Coulomb, CoulombAsymmetric, FrictionModel};
use stiction::Experiment;

fn run(set: &[(&str, f64)]) -> stiction::RunResult {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../experiments/asymmetric_coulomb_oscillator.toml");
    let mut e =
        Experiment::from_file(path).and_then(|e| e.with("output.plots", toml::Value::Array(vec![]))).unwrap();
    for (k, v) in set {
        e = e.with(k, *v).unwrap();
    }
    e.run().unwrap()
}

/// Turning points and rest of `m x'' + k x + F = 0` from `(x0, 0)`: half swings about
/// `+fc_neg/k` (moving back) or `−fc_pos/k` (moving forward) while `−k x` leaves the bounds.
fn closed_form(m: f64, k: f64, f: &CoulombAsymmetric, x0: f64) -> (Vec<(f64, f64)>, f64) {
    let half = std::f64::consts::PI * (m / k).sqrt();
    let (mut x, mut t, mut out) = (x0, 0.0, Vec::new());
    loop {
        let push = -k * x;
        let centre = if push > f.fs_pos {
            -f.fc_pos / k
        } else if push < -f.fs_neg {
            f.fc_neg / k
        } else {
            return (out, x);
        };
        x = 2.0 * centre - x;
        t += half;
        out.push((t, x));
    }
}

#[test]
fn the_asymmetric_oscillator_turns_and_rests_where_the_closed_form_says() {
    let f = CoulombAsymmetric { fc_pos: 1.0, fc_neg: 0.6, fs_pos: 1.2, fs_neg: 0.8 };
    let (turns, rest) = closed_form(2.0, 8.0, &f, 1.3125);
    assert_eq!(turns.len(), 7);
    let r = run(&[]);
    assert!(r.status.is_success());
    let ex = r.analysis.get::<Vec<TurningPoint>>().unwrap();
    // the turning points with motion on both sides (the last swing ends in a stick)
    assert_eq!(ex.len(), turns.len() - 1, "{ex:?}");
    for (p, (t, x)) in ex.iter().zip(&turns) {
        assert!((p.t - t).abs() < 1e-9 && (p.x - x).abs() < 1e-9, "{p:?} vs ({t}, {x})");
    }
    assert!(
        (r.final_state[0] - rest).abs() < 1e-9 && r.final_state[1] == 0.0,
        "{:?} vs {rest}",
        r.final_state
    );
    assert!((rest - 0.0375).abs() < 1e-12, "{rest}");
    let stick = r.events.list.iter().find(|e| e.kind == "stick").unwrap();
    assert!((stick.t - turns[turns.len() - 1].0).abs() < 1e-9);
    // with a symmetric static level of 1.2 N the 0.1125 m turning point would hold
    let sym = run(&[("friction.fs_neg", 1.2)]);
    assert!((sym.final_state[0] - 0.1125).abs() < 1e-9, "{:?}", sym.final_state);
}

#[test]
fn the_bounds_of_a_symmetric_law_are_its_static_limit_and_the_asymmetric_levels_are_checked() {
    let c = Coulomb::new(1.0, 1.5).unwrap();
    assert_eq!(c.static_bounds(), Some((1.5, 1.5)));
    let a = CoulombAsymmetric { fc_pos: 1.0, fc_neg: 0.6, fs_pos: 1.2, fs_neg: 0.8 };
    assert_eq!(a.static_bounds(), Some((0.8, 1.2)));
    assert_eq!((a.steady_force(0.3), a.steady_force(-0.3), a.steady_force(0.0)), (1.0, -0.6, 0.0));
    let e = CoulombAsymmetric::from_values(&[1.0, 0.6, 1.2, 0.5]).unwrap_err().to_string();
    assert!(e.contains("fs_neg") && e.contains("fc_neg"), "{e}");
    // equal levels give the symmetric Coulomb run bit for bit
    let sym = run(&[("friction.fc_neg", 1.0), ("friction.fs_neg", 1.2)]);
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../experiments/asymmetric_coulomb_oscillator.toml");
    let coul = Experiment::from_file(path)
        .and_then(|e| e.with("output.plots", toml::Value::Array(vec![])))
        .and_then(|e| {
            e.with(
                "friction",
                toml::Value::Table(toml::from_str("model = \"coulomb\"\nfc = 1.0\nfs = 1.2").unwrap()),
            )
        })
        .unwrap()
        .run()
        .unwrap();
    assert_eq!(sym.final_state, coul.final_state);
    assert_eq!(sym.t_reached, coul.t_reached);
}
