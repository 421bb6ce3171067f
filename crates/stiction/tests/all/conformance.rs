//! Conformance suites for plants and controllers, as `friction_conformance.rs` is for friction
//! models: every plant type and every controller type listed in the parameter tables
//! (`scenario::tables`) must have a set-up here, so registering one runs the suite on it.

use stiction::model::plant::*;
use stiction::scenario::tables;
use stiction::Experiment;

fn kinds(section: &str) -> Vec<&'static str> {
    tables::all().into_iter().filter(|t| t.section == section).map(|t| t.kind).collect()
}

fn plant(kind: &str) -> Vec<Box<dyn Plant>> {
    match kind {
        "mass" => vec![Box::new(Mass::from_params(&MassParams { m: 2.0, k: 3.0 }).unwrap())],
        "stick_slip_rig" => {
            vec![Box::new(StickSlipRig::from_params(&StickSlipRigParams::default()).unwrap())]
        }
        "first_order_drive" => {
            vec![Box::new(FirstOrderDrive::from_params(&FirstOrderDriveParams { j: 0.5, d: 0.2 }).unwrap())]
        }
        "dc_motor" => [0.0, 1e-3]
            .map(|l| -> Box<dyn Plant> {
                Box::new(
                    DcMotor::from_params(&DcMotorParams { r: 4.0, l, km: 0.02, j: 1e-5, b: 1e-6 }).unwrap(),
                )
            })
            .into(),
        k => panic!("no conformance set-up for plant type `{k}`: add one here"),
    }
}

#[test]
fn every_plant_has_a_velocity_row_affine_in_friction_and_named_states() {
    let ks = kinds("plant");
    assert!(ks.len() >= 4);
    for kind in ks {
        for p in plant(kind) {
            let n = p.dim();
            let names = p.state_names();
            assert_eq!(names.len(), n, "{kind}");
            let mut sorted = names.clone();
            sorted.sort();
            sorted.dedup();
            assert_eq!(sorted.len(), n, "{kind}: state names unique {names:?}");
            let vi = p.velocity_index();
            assert!(vi < n && ["v", "w"].contains(&names[vi].as_str()), "{kind}: velocity state {names:?}");
            let mut dx = vec![0.0; n];
            for (k, t) in [0.0, 0.7, 3.1].into_iter().enumerate() {
                let x: Vec<f64> =
                    (0..n).map(|i| 0.3 * (i as f64 + 1.0) * if k % 2 == 0 { 1.0 } else { -1.5 }).collect();
                // the contact position is the first state (analyses read it there)
                assert_eq!(p.contact_position(&x), x[0], "{kind}");
                let u = 0.4 - 0.3 * k as f64;
                let mut row = |f: f64| {
                    p.rhs(t, &x, u, f, &mut dx);
                    dx.clone()
                };
                let (d0, d1) = (row(0.0), row(1.0));
                let slope = d1[vi] - d0[vi];
                assert!(slope < 0.0, "{kind}: friction decelerates ({slope})");
                for f in [-2.5, 0.3, 7.0, 1e3] {
                    let d = row(f);
                    let affine = d0[vi] + f * slope;
                    assert!(
                        (d[vi] - affine).abs() <= 1e-12 * (1.0 + affine.abs()),
                        "{kind}: v row at F = {f}"
                    );
                    for i in (0..n).filter(|&i| i != vi) {
                        assert!(
                            (d[i] - d0[i]).abs() <= 1e-15 * (1.0 + d0[i].abs()),
                            "{kind}: row {i} sees friction"
                        );
                    }
                }
            }
        }
    }
}

/// A closed loop for each controller type: `(table keys, reference value)` on a unit mass
/// with viscous friction.
fn controller(kind: &str) -> (&'static str, f64) {
    match kind {
        "pid" => ("kp = 4.0\nki = 2.0\nkd = 3.0\ntf = 0.05", 1.0),
        "reset_integral" => ("kp = 4.0\nki = 2.0\nkd = 3.0", 1.0),
        "pi_velocity" => ("kp = 2.0\nki = 3.0", 0.5),
        "relay_smc" => ("k = 3.0\nlambda = 2.0", 1.0),
        "terminal_smc" => ("k = 3.0\nbeta = 1.0\nq_over_p = 0.6", 1.0),
        "time_optimal_smc" => ("u_max = 3.0\nalpha = 0.8\nm = 1.0", 1.0),
        k => panic!("no conformance set-up for controller type `{k}`: add one here"),
    }
}

fn closed_loop(kind: &str) -> Experiment {
    let (keys, r) = controller(kind);
    let src = format!(
        "[experiment]\nname = \"{kind}\"\nt_end = 2.0\n[plant]\ntype = \"mass\"\n[friction]\nmodel = \"viscous\"\n\
         sigma2 = 0.5\n[controller]\ntype = \"{kind}\"\n{keys}\n[reference]\ntype = \"constant\"\nvalue = {r}\n\
         [solver]\nrtol = 1e-10\natol = 1e-12\n[output]\ntimes = [0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0]\n"
    );
    Experiment::from_toml(&src).unwrap()
}

#[test]
fn every_sampled_law_converges_on_its_continuous_law_at_first_order() {
    for kind in kinds("controller") {
        let e = closed_loop(kind);
        let exact = e.run().unwrap();
        assert!(exact.status.is_success(), "{kind}: {:?}", exact.status);
        let x = exact.column("x").unwrap().to_vec();
        let err = |ts: f64| {
            let r = e.clone().with("sampling.ts", ts).unwrap().run().unwrap();
            assert!(r.status.is_success(), "{kind} ts {ts}: {:?}", r.status);
            r.column("x").unwrap().iter().zip(&x).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max)
        };
        let e: Vec<f64> = [4e-3, 2e-3, 1e-3, 5e-4].map(err).into();
        assert!(e[3] < 5e-3, "{kind}: sampled at 0.5 ms is {:.2e} off", e[3]);
        let order = (e[0] / e[3]).log2() / 3.0;
        assert!((0.8..1.3).contains(&order), "{kind}: order {order:.2} from errors {e:?}");
    }
}

#[test]
fn every_controller_column_has_a_name_and_a_unit() {
    for kind in kinds("controller") {
        for ts in [None, Some(1e-3)] {
            let mut e = closed_loop(kind);
            if let Some(ts) = ts {
                e = e.with("sampling.ts", ts).unwrap();
            }
            let r = e.run().unwrap();
            let n_states = r.final_state.len();
            assert_eq!(
                r.columns.len(),
                1 + n_states + 5 + usize::from(r.columns.iter().any(|c| c.name == "relay_mode"))
            );
            for c in &r.columns {
                let flag = c.name.contains("mode") || c.name.contains("side");
                assert!(
                    !c.name.is_empty() && (flag || c.unit != "-"),
                    "{kind} {ts:?}: `{}` has no unit",
                    c.name
                );
                assert_eq!(c.values.len(), r.t().len(), "{kind}: {}", c.name);
            }
        }
    }
}
