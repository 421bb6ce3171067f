//! `[analysis.energy]`: the balance closes to the tolerance on the shipped runs, and the
//! friction work of the Coulomb oscillator is the closed form `Fc` times the distance slid.

use stiction::analyses::EnergyResult;
use stiction::Experiment;

use crate::common;

fn booked(name: &str) -> Vec<(String, String, EnergyResult)> {
    let path = common::shipped(name);
    let e = Experiment::from_file(path)
        .and_then(|e| e.with("analysis.energy", toml::Table::new()))
        .and_then(|e| e.with("output.plots", toml::Value::Array(vec![])))
        .unwrap();
    e.run_all()
        .unwrap()
        .into_iter()
        .map(|r| {
            let en =
                r.analysis.get::<EnergyResult>().unwrap_or_else(|| panic!("{}: {:?}", r.run, r.analysis));
            (r.run.clone(), r.solver.method.to_string(), en.clone())
        })
        .collect()
}

#[test]
fn the_coulomb_oscillator_dissipates_fc_times_the_distance_slid() {
    // m 2, k 8, Fc 1, x0 = 10.5 Fc/k: the extremes 10.5, -8.5, 6.5, -4.5, 2.5, -0.5 (Fc/k)
    // are 55 Fc/k of sliding; it rests at -0.5 Fc/k
    let (_, _, en) = booked("coulomb_oscillator").remove(0);
    let (fc, k) = (1.0, 8.0);
    assert!((en.friction_work - 55.0 * fc * fc / k).abs() < 1e-9, "{en:?}");
    assert!((en.initial - 0.5 * k * (10.5 * fc / k).powi(2)).abs() < 1e-12);
    assert!((en.potential - 0.5 * k * (0.5 * fc / k).powi(2)).abs() < 1e-9, "{en:?}");
    assert!(en.kinetic.abs() < 1e-20 && en.input_work == 0.0);
    assert!(en.relative_residual < 1e-9, "{en:?}");
}

#[test]
fn the_balance_closes_to_the_tolerance_and_shows_a_naive_euler_run() {
    let names = [
        "lugre_stick_slip",
        "first_order_drive_sine",
        "pid_coulomb_stick_slip",
        "sampled_p_coulomb",
        "smc_continuous",
        "pd_coulomb",
        "solver_dependence",
    ];
    let mut euler = 0;
    for n in names {
        for (run, method, en) in booked(n) {
            assert!(en.throughput > 0.0, "{run}: nothing moved");
            if method == "euler" {
                // fixed-step Euler on sgn(v): the books do not close
                assert!(en.relative_residual > 1e-3, "{run}: {en:?}");
                euler += 1;
            } else {
                assert!(en.relative_residual < 1e-6, "{run} ({method}): {en:?}");
            }
        }
    }
    assert_eq!(euler, 1);
    // the rig is fed by its pulling point only and stores the rest in its spring
    let (_, _, rig) = booked("lugre_stick_slip").remove(0);
    assert!(rig.input_work == 0.0 && rig.pulling_work > rig.friction_work && rig.potential > 0.0, "{rig:?}");
}

#[test]
fn a_plant_without_mechanical_books_is_refused() {
    let path = format!("{}/../../experiments/dc_motor_p_zoh.toml", env!("CARGO_MANIFEST_DIR"));
    let e = Experiment::from_file(path).unwrap().with("analysis.energy", toml::Table::new()).unwrap();
    let err = e.run().unwrap_err();
    assert!(err.path == "analysis.energy" && err.message.contains("mechanical plant"), "{err}");
}
