//! The shipped sampled-data experiments from the CLI: the general simulator and the exact
//! sampled map (`[analysis.sampled_map]`) side by side in one result.

use crate::common;
use common::*;

#[test]
fn sampled_p_coulomb_settles_where_the_exact_map_does_although_unstable_without_friction() {
    let d = run_experiment("sampled_p_coulomb");
    let s = summary(&d, "sampled_p_coulomb");
    let m = &s["analysis"]["sampled_map"];
    assert_eq!(m["class"], "settled", "{m}");
    // kp ts / 2 = 0.25 > c = 0.1: the frictionless loop is unstable
    assert!(
        m["spectral_radius"].as_f64().unwrap() > 1.0 && m["effective_damping"].as_f64().unwrap() < 0.0,
        "{m}"
    );
    let (rest, sim) = (m["rest_x"].as_f64().unwrap(), m["simulated_x"].as_f64().unwrap());
    assert!(rest.abs() <= 0.05 / 10.0 + 1e-12, "inside the dead zone |x| <= F/kp: {rest}");
    assert!((rest - sim).abs() < 1e-9, "map {rest} vs simulator {sim}");
    // the start lies below the critical amplitude; the peak-to-peak map's X* is the exact one
    let crit = m["critical_amplitude"].as_f64().unwrap();
    let pm = &m["peak_map"];
    let (quasi, exact_tv) =
        (pm["at_ts"]["critical"].as_f64().unwrap(), pm["virtual_ts"]["critical"].as_f64().unwrap());
    assert!(0.1 < crit && (crit - quasi).abs() < 1e-4 * crit, "{crit} vs {quasi}");
    assert_eq!(pm["virtual_ts"]["half_steps"], 20.0);
    assert!((exact_tv - quasi).abs() < 0.02 * quasi, "tv {exact_tv} vs ts {quasi}");
    let x = csv(&d, "sampled_p_coulomb").col("x");
    assert!((x.last().unwrap() - sim).abs() < 1e-12);
    assert_png(&d, "sampled_p_coulomb-timeseries.png");
}

#[test]
fn sampled_p_asymmetric_coulomb_rests_off_centre_where_the_exact_map_does() {
    let d = run_experiment("sampled_p_asymmetric_coulomb");
    let s = summary(&d, "sampled_p_asymmetric_coulomb");
    let m = &s["analysis"]["sampled_map"];
    assert_eq!(m["class"], "settled", "{m}");
    assert_eq!(s["friction"]["model"], "coulomb_asymmetric");
    // undamped: the frictionless loop is unstable for every gain
    assert!(m["spectral_radius"].as_f64().unwrap() > 1.0, "{m}");
    let (rest, sim) = (m["rest_x"].as_f64().unwrap(), m["simulated_x"].as_f64().unwrap());
    // the rest set -Fc+/kp <= x <= Fc-/kp = [-5, 2] mm
    assert!((-0.005 - 1e-12..=0.002 + 1e-12).contains(&rest), "{rest}");
    assert!((rest - sim).abs() < 1e-9, "map {rest} vs simulator {sim}");
    assert!(m["settles_within_run"].as_bool().unwrap());
    let t = csv(&d, "sampled_p_asymmetric_coulomb");
    let (x, v, f) = (t.col("x"), t.col("v"), t.col("friction"));
    assert!((x.last().unwrap() - sim).abs() < 1e-12 && *v.last().unwrap() == 0.0);
    // the friction force takes the forward level sliding forwards, the backward one backwards
    for (vi, fi) in v.iter().zip(&f) {
        if *vi > 1e-9 {
            assert!((fi - 0.05).abs() < 1e-12, "v {vi}: F {fi}");
        } else if *vi < -1e-9 {
            assert!((fi + 0.02).abs() < 1e-12, "v {vi}: F {fi}");
        }
    }
    assert_png(&d, "sampled_p_asymmetric_coulomb-timeseries.png");
}

#[test]
fn sampled_p_coulomb_cycle_is_the_peak_maps_fixed_point_found_by_stroboscopic_shooting() {
    let d = run_experiment("sampled_p_coulomb_cycle");
    let s = summary(&d, "sampled_p_coulomb_cycle");
    let lc = &s["analysis"]["limit_cycle"];
    assert_eq!(lc["section"], "stroboscopic");
    assert_eq!(lc["converged"], true, "{lc}");
    assert_eq!(lc["stability"], "unstable");
    let pm = &s["analysis"]["sampled_map"]["peak_map"]["virtual_ts"];
    assert_eq!(pm["half_steps"], 20.0);
    let (xs, q) = (pm["critical"].as_f64().unwrap(), pm["q"].as_f64().unwrap());
    // the shot fixed point of the general simulator is X* of the peak-to-peak map, at rest
    let x = lc["state"][0][1].as_f64().unwrap();
    assert!((x - xs).abs() < 1e-9 * xs, "{x} vs X* {xs}");
    assert!(lc["state"][1][1].as_f64().unwrap().abs() < 1e-6, "{lc}");
    // period: 40 samples; leading multiplier q² per period
    let ts = 0.04978885409748254; // the file's [sampling] ts
    assert!((lc["period_s"].as_f64().unwrap() - 40.0 * ts).abs() < 1e-12);
    let m = lc["max_abs_multiplier"].as_f64().unwrap();
    assert!((m - q * q).abs() < 1e-4 * q * q, "{m} vs q^2 = {}", q * q);
    // started on the cycle, the exact map neither settles nor diverges within its budget
    assert_eq!(s["analysis"]["sampled_map"]["class"], "bounded");
    assert_png(&d, "sampled_p_coulomb_cycle-timeseries.png");
}
