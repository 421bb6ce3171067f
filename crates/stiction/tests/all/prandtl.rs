//! The stop-type (Prandtl) presliding operator in free motion (experiments/prandtl_free_motion
//! .toml) against its closed form: elastic loading, sliding against `w`, the reversal, and the
//! undamped presliding oscillation after it; with three elements (Masing), hysteresis damping
//! that stops once every element is elastic; and the Coulomb boundary (constant damping rate):
//! a stiff element's swing shrinks as 2w/k, Coulomb friction stops at the reversal for ever.

use stiction::analyses::{EnergyResult, TurningPoint};
use stiction::Experiment;

fn run(variant: Option<&str>) -> stiction::RunResult {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../experiments/prandtl_free_motion.toml");
    Experiment::from_file(path)
        .and_then(|e| e.with("output.plots", toml::Value::Array(vec![])))
        .and_then(|e| e.variant(variant))
        .unwrap()
        .run()
        .unwrap()
}

#[test]
fn one_element_slides_reverses_and_oscillates_undamped() {
    let (m, k, w, v0) = (1.0f64, 100.0f64, 1.0f64, 1.0f64);
    let om = (k / m).sqrt();
    let ta = (w / k * om / v0).asin() / om; // elastic loading until F = w
    let va = v0 * (om * ta).cos();
    let tr = ta + va * m / w; // sliding against w until v = 0
    let xr = w / k + va * va * m / (2.0 * w);
    let r = run(None);
    assert!(r.status.is_success());
    // one slip onset and one re-stick of the element, no slipping after the reversal
    assert_eq!(r.events.by_kind.get("element_switch"), Some(&2), "{:?}", r.events.by_kind);
    let ex = r.analysis.get::<Vec<TurningPoint>>().expect("turning points");
    assert!(ex.len() >= 12, "{}", ex.len());
    assert!((ex[0].t - tr).abs() < 1e-10 && (ex[0].x - xr).abs() < 1e-10, "{:?} vs {tr}, {xr}", ex[0]);
    for (i, p) in ex.iter().enumerate() {
        // between x_r and x_r - 2w/k, every half period pi sqrt(m/k), for ever
        let (x, t) = if i % 2 == 0 { (xr, tr) } else { (xr - 2.0 * w / k, tr) };
        assert!((p.x - x).abs() < 1e-10, "extreme {i}: {} vs {x}", p.x);
        assert!((p.t - t - i as f64 * std::f64::consts::PI / om).abs() < 1e-9, "extreme {i} at {}", p.t);
        assert_eq!(p.maximum, i % 2 == 0);
    }
    // the energy slid off is w times the distance slid; the rest stays in the oscillation
    let en = r.analysis.get::<EnergyResult>().unwrap();
    assert!((en.initial - 0.5 * m * v0 * v0).abs() < 1e-15);
    assert!(en.relative_residual < 1e-10, "{en:?}");
}

#[test]
fn three_elements_damp_by_hysteresis_until_all_are_elastic() {
    let r = run(Some("masing3"));
    let ex = r.analysis.get::<Vec<TurningPoint>>().expect("turning points");
    let swings: Vec<f64> = ex.windows(2).map(|p| (p[1].x - p[0].x).abs()).collect();
    // the first swings shrink (elements still slip and dissipate) ...
    assert!(swings[0] > swings[1] && swings[1] > swings[2], "{swings:?}");
    // ... then the swing is constant: every element elastic, no more dissipation (to the
    // integration error accumulated over 35 swings at rtol 1e-11: about 6e-11 per swing)
    let last = swings[swings.len() - 1];
    assert!(swings[3..].iter().all(|s| (s - last).abs() < 1e-8 * last), "{swings:?}");
    assert!(swings[2] - last < 1e-3 * (swings[1] - swings[2]), "the damping stops at once: {swings:?}");
    // and the oscillation has the stiffness of all elements in parallel
    let half = std::f64::consts::PI / (170.0f64).sqrt();
    let n = ex.len();
    assert!(((ex[n - 1].t - ex[n - 3].t) / 2.0 - half).abs() < 1e-9, "half period");
    // no element switch after the damped swings
    let switches = r.events.list.iter().filter(|e| e.kind == "element_switch").map(|e| e.t);
    assert!(switches.fold(0.0f64, f64::max) < ex[4].t);
}

#[test]
fn the_coulomb_boundary_stops_at_the_reversal_and_a_stiff_element_approaches_it() {
    let (m, w, v0) = (1.0f64, 1.0f64, 1.0f64);
    // Coulomb (constant damping rate w/m): rest at t = m v0/w, x = m v0^2/(2w), for ever
    let r = run(Some("coulomb"));
    assert!(r.status.is_success());
    let (tr, xr) = (m * v0 / w, m * v0 * v0 / (2.0 * w));
    let stick = r.events.list.iter().find(|e| e.kind == "stick").expect("the mass sticks");
    assert!((stick.t - tr).abs() < 1e-10, "stick at {}", stick.t);
    assert!((r.final_state[0] - xr).abs() < 1e-10 && r.final_state[1] == 0.0, "{:?}", r.final_state);
    assert_eq!(r.events.by_kind.get("slip"), None, "no break-away: the static level holds");
    // a stiff element (k = 1e4): the reversal of the closed form, then the swing 2w/k
    let k = 1.0e4f64;
    let om = (k / m).sqrt();
    let ta = (w / k * om / v0).asin() / om;
    let va = v0 * (om * ta).cos();
    let (tr_k, xr_k) = (ta + va * m / w, w / k + va * va * m / (2.0 * w));
    let r = run(Some("stiff"));
    let ex = r.analysis.get::<Vec<TurningPoint>>().expect("turning points");
    assert!((ex[0].t - tr_k).abs() < 1e-10 && (ex[0].x - xr_k).abs() < 1e-10, "{:?}", ex[0]);
    for p in &ex[1..] {
        let far = if p.maximum { xr_k } else { xr_k - 2.0 * w / k };
        assert!((p.x - far).abs() < 1e-10, "{p:?}");
    }
    // the stiff element's reversal is the Coulomb one to O(1/k)
    assert!((xr_k - xr).abs() < 2.0 * w / k && (tr_k - tr).abs() < 2.0 / om);
}
