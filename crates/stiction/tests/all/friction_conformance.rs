//! Conformance suite for every friction model of the registry: adding a model to
//! `registry::MODELS` runs the whole suite on it. Property tests repeat the checks over
//! random valid parameter sets.

use proptest::prelude::*;
use stiction::core::ParamError;
use stiction::model::friction::registry::{Kind, MODELS};
use stiction::model::friction::{Contact, FrictionModel};
use stiction::model::input::Input;
use stiction::model::kinematic::KinematicDrive;
use stiction::sim::{Options, Sampling, Simulator, Status};
use stiction::solve::Tolerance;

fn velocities() -> Vec<f64> {
    let mut v: Vec<f64> = (-60..=20).map(|k| 10f64.powf(k as f64 / 10.0)).collect();
    v.extend([1e-300, 0.37, 3.0, 1e3]);
    v
}

/// The law with the direction reversed: itself for a symmetric law; for asymmetric Coulomb
/// the levels of the two directions swapped (`[fc_pos, fc_neg, fs_pos, fs_neg]`).
fn mirrored(m: &dyn FrictionModel) -> Box<dyn FrictionModel> {
    if m.name() == "coulomb_asymmetric" {
        let p = m.values();
        m.with_values(&[p[1], p[0], p[3], p[2]]).unwrap()
    } else {
        m.clone_box()
    }
}

/// Steady sliding dissipates (F·v >= 0) and the sliding curve is odd (for an asymmetric law:
/// the mirrored law's curve reversed, `F(v) = −F̃(−v)`; its static bounds swap likewise).
fn check_steady(m: &dyn FrictionModel) {
    let mm = mirrored(m);
    for v in velocities() {
        let f = m.steady_force(v);
        assert!(f.is_finite(), "{}: F_ss({v}) = {f}", m.name());
        assert!(f * v >= 0.0, "{}: F_ss({v}) * v = {} < 0", m.name(), f * v);
        let g = mm.steady_force(-v);
        assert!((f + g).abs() <= 1e-14 * f.abs().max(1.0), "{}: F_ss not odd at {v}: {f} vs {g}", m.name());
    }
    let b = m.static_bounds();
    assert_eq!(b.map(|(n, p)| (p, n)), mm.static_bounds(), "{}: static bounds mirror", m.name());
    assert_eq!(b.map(|(n, p)| n.max(p)), m.static_limit(), "{}: static_limit is the larger bound", m.name());
    assert_eq!(m.steady_force(0.0), 0.0, "{}: F_ss(0) must be 0", m.name());
}

/// Force and internal dynamics are odd under (x, v, z) -> (-x, -v, -z).
fn check_odd_dynamics(m: &dyn FrictionModel) {
    let n = m.n_states();
    let mut z = vec![0.0; n];
    for (k, v) in [3e-4, -0.02, 0.5].into_iter().enumerate() {
        for (i, zi) in z.iter_mut().enumerate() {
            // small deflections; mode flags of element models stay within {-1, 0, 1}
            let name = &m.state_names()[i];
            *zi = if name.contains("mode") {
                [0.0, 1.0, -1.0][(i + k) % 3]
            } else {
                1e-6 * ((i + k) as f64 * 0.7).sin()
            };
        }
        let c = Contact { x: 1e-3, v, f_app: 0.3 };
        let cm = Contact { x: -1e-3, v: -v, f_app: -0.3 };
        let zm: Vec<f64> = z.iter().map(|a| -a).collect();
        let (f, fm) = (m.force(&c, &z), m.force(&cm, &zm));
        assert!((f + fm).abs() <= 1e-12 * f.abs().max(1.0), "{}: force not odd: {f} vs {fm}", m.name());
        let (mut d, mut dm) = (vec![0.0; n], vec![0.0; n]);
        m.derivatives(&c, &z, &mut d);
        m.derivatives(&cm, &zm, &mut dm);
        for i in 0..n {
            assert!((d[i] + dm[i]).abs() <= 1e-12 * d[i].abs().max(1e-12), "{}: dz[{i}] not odd", m.name());
        }
    }
}

/// Parameter vector round trip; defaults lie inside their bounds.
fn check_round_trip(m: &dyn FrictionModel) {
    let (specs, vals) = (m.params(), m.values());
    assert_eq!(specs.len(), vals.len(), "{}", m.name());
    for (s, v) in specs.iter().zip(&vals) {
        assert!(s.contains(*v), "{}: default {} = {v} outside {}", m.name(), s.name, s.interval());
        assert!(!s.unit.is_empty() && !s.doc.is_empty(), "{}: {} lacks unit or doc", m.name(), s.name);
    }
    let back = m.with_values(&vals).expect("defaults must validate");
    assert_eq!(back.values(), vals, "{}", m.name());
    assert_eq!(back.name(), m.name());
}

/// Every parameter refuses NaN, infinity and values below its lower bound, naming itself.
fn check_refusals(m: &dyn FrictionModel) {
    let (specs, vals) = (m.params(), m.values());
    for (i, s) in specs.iter().enumerate() {
        let below = if s.min_open { s.min } else { s.min - 1.0_f64.max(s.min.abs()) };
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, below] {
            let mut p = vals.clone();
            p[i] = bad;
            match m.with_values(&p) {
                Err(ParamError::OutOfRange { name, .. }) => {
                    assert_eq!(name, s.name, "{}", m.name())
                }
                other => panic!("{}: {} = {bad} not refused by name: {other:?}", m.name(), s.name),
            }
        }
        let e = m.with_values(&vals[..vals.len() - 1]).unwrap_err();
        assert!(matches!(e, ParamError::WrongLength { .. }));
    }
}

/// Driven at constant velocity, a dynamic model settles onto its sliding curve.
fn check_steady_state_of_dynamics(m: &dyn FrictionModel) {
    for v in [2e-4, -3e-3, 0.05] {
        let mut sys = KinematicDrive::new(m.clone_box(), Input::Constant(v));
        let x0 = vec![0.0; 1 + m.n_states()];
        let t_end = 0.05 / v.abs() + 1.0;
        let opts = Options {
            tol: Tolerance { rtol: 1e-10, atol: 1e-14 },
            sampling: Sampling::None,
            ..Options::default()
        };
        let sol = Simulator::new(opts).run(&mut sys, 0.0, &x0, t_end);
        assert_eq!(sol.status, Status::Success, "{} at v = {v}", m.name());
        let f = sys.force(t_end, &sol.last_state());
        let fss = m.steady_force(v);
        assert!((f - fss).abs() < 1e-6 * fss.abs(), "{} at v = {v}: F = {f}, F_ss = {fss}", m.name());
    }
}

#[test]
fn every_registered_model_passes_the_conformance_suite() {
    assert_eq!(MODELS.len(), 13);
    for e in MODELS {
        let m = (e.default)();
        assert_eq!(m.name(), e.name);
        check_steady(m.as_ref());
        check_round_trip(m.as_ref());
        check_refusals(m.as_ref());
        if e.kind == Kind::Dynamic {
            assert!(m.n_states() > 0);
            assert_eq!(m.state_names().len(), m.n_states());
            check_odd_dynamics(m.as_ref());
            check_steady_state_of_dynamics(m.as_ref());
        } else {
            assert_eq!(m.n_states(), 0);
        }
    }
}

/// A random valid parameter vector near a model's defaults (None if a relation refuses it).
fn perturbed(m: &dyn FrictionModel, seeds: &[f64]) -> Option<Box<dyn FrictionModel>> {
    let specs = m.params();
    let p: Vec<f64> = m
        .values()
        .iter()
        .zip(&specs)
        .enumerate()
        .map(|(i, (v, s))| {
            let r = seeds[i % seeds.len()];
            if s.name.starts_with("nu") {
                *v // the weights must keep summing to one
            } else if *v == 0.0 {
                r.abs() * if s.max.is_finite() { s.max } else { 1.0 }
            } else {
                let x = v * (2.0 * r).exp();
                if s.contains(x) {
                    x
                } else {
                    *v
                }
            }
        })
        .collect();
    m.with_values(&p).ok()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn random_valid_parameters_keep_dissipation_symmetry_and_round_trip(
        seeds in proptest::collection::vec(-1.0f64..1.0, 8)
    ) {
        for e in MODELS {
            let m = (e.default)();
            if let Some(r) = perturbed(m.as_ref(), &seeds) {
                check_steady(r.as_ref());
                check_round_trip(r.as_ref());
                if e.kind == Kind::Dynamic {
                    check_odd_dynamics(r.as_ref());
                }
            }
        }
    }
}

#[test]
fn relations_between_parameters_are_refused_with_the_bound() {
    use stiction::model::friction::{ElastoPlastic, Gms, Stribeck};
    let e = Stribeck::new(1.5, 1.0, 1e-3, 2.0, 0.0).unwrap_err();
    assert!(
        matches!(&e, ParamError::Relation { name, value, bound, .. } if name == "fs" && *value == 1.0 && *bound == 1.5),
        "{e}"
    );
    assert!(e.to_string().contains("fs >= fc"));
    let mut p = Gms::default().values();
    p[8] = 0.5; // nu1: weights now sum to 1.4
    let e = Gms::default().with_values(&p).unwrap_err();
    assert!(matches!(&e, ParamError::Relation { name, .. } if name == "sum(nu)"), "{e}");
    assert!(e.to_string().contains("1.4"), "{e}");
    let mut p = ElastoPlastic::default().values();
    p[6] = 2e-5; // z_ba beyond fc/sigma0 = 1e-5
    let e = ElastoPlastic::default().with_values(&p).unwrap_err();
    assert!(matches!(&e, ParamError::Relation { name, .. } if name == "z_ba"), "{e}");
    let e =
        stiction::model::friction::LuGre::from_values(&[1e5, -1.0, 0.4, 1.0, 1.5, 1e-3, 0.0]).unwrap_err();
    assert!(e.to_string().contains("`sigma1` = -1"), "{e}");
}

#[test]
fn every_declared_relation_holds_at_the_defaults_and_its_breach_is_refused() {
    for e in MODELS {
        let m = (e.default)();
        let names: Vec<String> = m.params().iter().map(|s| s.name.clone()).collect();
        for rel in m.relations() {
            let at = |n: &str| names.iter().position(|x| x == n).unwrap_or_else(|| panic!("{}: {n}", e.name));
            let values = m.values();
            let scale: f64 = rel.scale.iter().map(|&(n, ex)| values[at(n)].powf(ex)).product();
            let ratio = values[at(rel.target)] / scale;
            assert!(ratio >= rel.lo && ratio <= rel.hi, "{}: {} at its default ({ratio})", e.name, rel.text);
            // a ratio below the range is refused by the model itself
            let mut bad = values.clone();
            bad[at(rel.target)] = if rel.lo > 0.0 { 0.5 * rel.lo * scale } else { -scale };
            assert!(m.with_values(&bad).is_err(), "{}: {} broken but accepted", e.name, rel.text);
        }
    }
}
