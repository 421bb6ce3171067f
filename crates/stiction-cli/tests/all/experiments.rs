//! Every shipped experiment, run from the CLI, with its outputs checked against the physics.

use crate::common;
use common::*;
use std::f64::consts::PI;

#[test]
fn every_shipped_experiment_has_a_test() {
    let tested = [
        "asymmetric_coulomb_oscillator",
        "coulomb_oscillator",
        "dc_motor_p_zoh",
        "first_order_drive_frf",
        "first_order_drive_sine",
        "first_order_drive_step",
        "friction_observer_tracking",
        "karnopp_ramp",
        "lugre_breakaway",
        "lugre_hysteresis",
        "lugre_observer_compensation",
        "lugre_pid_hunting",
        "lugre_presliding",
        "lugre_stick_slip",
        "pd_coulomb",
        "pi_velocity_viscous",
        "pid_antiwindup",
        "pid_coulomb_df_cycle",
        "pid_coulomb_stick_slip",
        "prandtl_free_motion",
        "reset_integral_coulomb",
        "reset_integral_vs_pid",
        "sampled_p_asymmetric_coulomb",
        "sampled_p_coulomb",
        "sampled_p_coulomb_cycle",
        "smc_continuous",
        "solver_dependence",
        "tsmc_time_optimal",
    ];
    let dir = format!("{}/../../experiments", env!("CARGO_MANIFEST_DIR"));
    let mut shipped: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok()?.path().file_stem()?.to_str().map(String::from))
        .collect();
    shipped.sort();
    assert_eq!(shipped, tested);
}

#[test]
fn asymmetric_coulomb_oscillator_rests_on_the_weak_side() {
    // closed form in the file's header (and tests/all/asymmetric_coulomb.rs of the library)
    let d = run_experiment("asymmetric_coulomb_oscillator");
    let s = summary(&d, "asymmetric_coulomb_oscillator");
    assert_eq!(s["status"]["name"], "success");
    let ex = s["analysis"]["extrema"].as_array().unwrap();
    let xs: Vec<f64> = ex.iter().map(|p| p["x"].as_f64().unwrap()).collect();
    for (x, want) in xs.iter().zip([-1.1625, 0.9125, -0.7625, 0.5125, -0.3625, 0.1125]) {
        assert!((x - want).abs() < 1e-9, "{xs:?}");
    }
    assert!((s["final_state"][0].as_f64().unwrap() - 0.0375).abs() < 1e-9);
    assert_eq!(s["friction"]["model"], "coulomb_asymmetric");
    assert_png(&d, "asymmetric_coulomb_oscillator-timeseries.png");
}

#[test]
fn pid_coulomb_df_cycle_reports_the_describing_function_beside_the_simulated_swing() {
    let d = run_experiment("pid_coulomb_df_cycle");
    let s = summary(&d, "pid_coulomb_df_cycle");
    assert_eq!(s["status"]["name"], "success");
    let h = &s["analysis"]["hunting"];
    let p = &h["predicted"][0];
    // ω = sqrt(Kp/m), A = 4Fc/(π (Ki m/Kp − Kd)), swing A/ω; unstable (N falls with A)
    let a = 4.0 / (PI * (4.0 / 3.0 - 0.5));
    assert!((p["omega"].as_f64().unwrap() - 3f64.sqrt()).abs() < 1e-12);
    assert!((p["position_amplitude"].as_f64().unwrap() - a / 3f64.sqrt()).abs() < 1e-10);
    assert_eq!(p["stable"], false);
    assert_eq!(h["linear_loop_stable"], false);
    // near the basin boundary the simulated swing and period are within 15 % and 5 %
    let (ea, ep) = (h["amplitude_error"].as_f64().unwrap(), h["period_error"].as_f64().unwrap());
    assert!(ea.abs() < 0.15 && ep.abs() < 0.05, "{h}");
    assert_png(&d, "pid_coulomb_df_cycle-timeseries.png");
    // the Nyquist curve, the −1/N locus and their intersection
    assert_png(&d, "pid_coulomb_df_cycle-describing-function.png");
    assert!(s["files"]
        .as_array()
        .unwrap()
        .iter()
        .any(|f| f.as_str().unwrap().ends_with("-describing-function.png")));
}

#[test]
fn prandtl_free_motion_reverses_where_the_closed_form_says_and_oscillates() {
    // closed form in the file's header (and tests/all/prandtl.rs of the library)
    let d = run_experiment("prandtl_free_motion");
    let s = summary(&d, "prandtl_free_motion");
    assert_eq!(s["status"]["name"], "success");
    let ex = s["analysis"]["extrema"].as_array().unwrap();
    assert!((ex[0]["t"].as_f64().unwrap() - 1.005_004_179_2).abs() < 1e-9, "{}", ex[0]);
    assert!((ex[0]["x"].as_f64().unwrap() - 0.505).abs() < 1e-10);
    assert!((ex[1]["x"].as_f64().unwrap() - 0.485).abs() < 1e-10);
    assert!(s["analysis"]["energy"]["relative_residual"].as_f64().unwrap() < 1e-10);
    let m = summary(&d, "prandtl_free_motion-masing3");
    assert_eq!(m["status"]["name"], "success");
    assert_png(&d, "prandtl_free_motion-timeseries-compare.png");
}

#[test]
fn lugre_stick_slip_has_the_period_of_the_library_and_plots() {
    let d = run_experiment("lugre_stick_slip");
    let s = summary(&d, "lugre_stick_slip");
    assert_eq!(s["status"]["name"], "success");
    let p = s["analysis"]["period"]["period_s"].as_f64().unwrap();
    assert!((p - 6.3627198).abs() < 1e-5, "period {p}");
    assert_eq!(s["analysis"]["period"]["converged"], true);
    assert_eq!(s["friction"]["parameters"]["sigma0"]["value"], 1e5);
    assert!(s["warnings"][0].as_str().unwrap().contains("passivity"));
    let t = csv(&d, "lugre_stick_slip");
    // the header carries the units; the mode code is an integer
    assert_eq!(
        t.header,
        ["t [s]", "x [m]", "v [m/s]", "z [m]", "u [N]", "friction [N]", "f_applied [N]", "mode [-]"]
    );
    let text = std::fs::read_to_string(d.join("lugre_stick_slip.csv")).unwrap();
    let modes: Vec<&str> = text.lines().skip(1).map(|l| l.rsplit(',').next().unwrap()).collect();
    assert!(modes.iter().all(|m| ["-1", "0", "1"].contains(m)), "{:?}", &modes[..5]);
    assert_eq!(t.rows.len(), 6001);
    assert_png(&d, "lugre_stick_slip-timeseries.png");
    assert_png(&d, "lugre_stick_slip-phase.png");
}

#[test]
fn lugre_presliding_is_a_small_hysteretic_displacement() {
    let d = run_experiment("lugre_presliding");
    let t = csv(&d, "lugre_presliding");
    let (time, x) = (t.col("t"), t.col("x"));
    let xmax = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(xmax < 1e-4 && xmax > 1e-5, "presliding, not sliding: max |x| = {xmax}");
    let at = |tt: f64| x[time.iter().position(|&s| (s - tt).abs() < 1e-9).unwrap()];
    // u = 0 on the way down (t = 2) and on the way up (t = 4): different positions.
    assert!(at(2.0) - at(4.0) > 2e-5, "hysteresis: {} vs {}", at(2.0), at(4.0));
    assert_png(&d, "lugre_presliding-displacement.png");
}

#[test]
fn lugre_hysteresis_is_lower_for_decreasing_velocity_and_widens_with_frequency() {
    let d = run_experiment("lugre_hysteresis");
    let mut widths = Vec::new();
    for (label, w) in
        [("lugre_hysteresis", 1.0), ("lugre_hysteresis-w10", 10.0), ("lugre_hysteresis-w25", 25.0)]
    {
        let t = csv(&d, label);
        let (time, f) = (t.col("t"), t.col("friction"));
        // the start-up period is not written: the rows (and the loops drawn) are the steady ones
        // (the first output instant at or after one period: one output interval, wt = 1e-3, at most)
        let first = time[0] * w - 2.0 * PI;
        assert!((-1e-9..1.001e-3).contains(&first), "{label}: first row at wt = 2 pi + {first}");
        // v = 1e-3 (cos wt + 1.5) = 1.5e-3 at wt = 7pi/2 (increasing) and 9pi/2 (decreasing)
        let at = |wt: f64| {
            let k = time.iter().position(|&s| s * w >= wt).unwrap();
            f[k]
        };
        let (inc, dec) = (at(3.5 * PI), at(4.5 * PI));
        assert!(inc > dec, "{label}: F increasing {inc} should exceed decreasing {dec}");
        widths.push(inc - dec);
    }
    assert!(widths[0] < widths[1] && widths[1] < widths[2], "loop widens with frequency: {widths:?}");
    assert_png(&d, "lugre_hysteresis-hysteresis-compare.png");
}

#[test]
fn lugre_breakaway_force_falls_with_the_force_rate() {
    let d = run_experiment("lugre_breakaway");
    let mut last = f64::INFINITY;
    for (label, rate) in [
        ("lugre_breakaway", 1.0),
        ("lugre_breakaway-rate5", 5.0),
        ("lugre_breakaway-rate20", 20.0),
        ("lugre_breakaway-rate50", 50.0),
    ] {
        let s = summary(&d, label);
        let b = &s["analysis"]["breakaway"];
        let (t, fa, fr) = (
            b["t"].as_f64().unwrap(),
            b["applied_force"].as_f64().unwrap(),
            b["friction_force"].as_f64().unwrap(),
        );
        assert!((fa - rate * t).abs() < 1e-9, "{label}: applied force is the ramp");
        assert!(fr < last && fr > 0.5 && fr < 1.5, "{label}: friction at break-away {fr}");
        last = fr;
    }
}

#[test]
fn coulomb_oscillator_matches_the_closed_form() {
    let d = run_experiment("coulomb_oscillator");
    let s = summary(&d, "coulomb_oscillator");
    let kinds: Vec<&str> =
        s["events"]["list"].as_array().unwrap().iter().map(|e| e["kind"].as_str().unwrap()).collect();
    assert_eq!(kinds, ["slip", "reversal", "reversal", "reversal", "reversal", "stick"]);
    let half = PI * (2.0f64 / 8.0).sqrt();
    let t_stick = s["events"]["list"][5]["t"].as_f64().unwrap();
    assert!((t_stick - 5.0 * half).abs() < 1e-9);
    let xf = s["final_state"][0].as_f64().unwrap();
    assert!((xf + 0.5 / 8.0).abs() < 1e-9, "rest at {xf}");
}

#[test]
fn karnopp_ramp_rests_until_the_force_reaches_fs() {
    let d = run_experiment("karnopp_ramp");
    let s = summary(&d, "karnopp_ramp");
    let t = s["analysis"]["breakaway"]["t"].as_f64().unwrap();
    let want = 3.0 + (2.0f64 * 1e-6 / 0.5).sqrt(); // v = r (t − tb)²/2 reaches 1e-6 m/s
    assert!((t - want).abs() < 1e-6, "break-away {t} vs {want}");
    let c = csv(&d, "karnopp_ramp");
    // At rest up to tolerance level: the law has a kink (no event) at u = Fs, and the dense
    // output of the step that straddles it is accurate to the tolerance, not exactly 0.
    for (tt, v) in c.col("t").iter().zip(c.col("v")) {
        if *tt <= 3.0 {
            assert!(v.abs() < 1e-9, "t = {tt}: v = {v}");
        }
    }
}

#[test]
fn first_order_drive_step_reaches_the_linear_and_coulomb_steady_states() {
    let d = run_experiment("first_order_drive_step");
    for (label, w_inf) in [("first_order_drive_step-i_no_friction", 2.0), ("first_order_drive_step", 1.0)] {
        let c = csv(&d, label);
        for (t, w) in c.col("t").iter().zip(c.col("w")) {
            let want = if *t <= 0.5 { 0.0 } else { w_inf * (1.0 - (-(t - 0.5)).exp()) };
            assert!((w - want).abs() < 1e-6, "{label} t={t}: {w} vs {want}");
        }
    }
    // (iii) LuGre: close to (ii) with the viscous part, w -> (u - Fc)/(D + sigma2)
    let c = csv(&d, "first_order_drive_step-iii_lugre");
    let w = *c.col("w").last().unwrap();
    assert!((w - 1.0 / 1.4).abs() < 0.02, "{w}");
}

#[test]
fn first_order_drive_sine_sticks_with_sign_friction_and_is_linear_without() {
    let d = run_experiment("first_order_drive_sine");
    let s = summary(&d, "first_order_drive_sine");
    let kinds: Vec<&str> =
        s["events"]["list"].as_array().unwrap().iter().map(|e| e["kind"].as_str().unwrap()).collect();
    assert!(kinds.contains(&"stick") && kinds.contains(&"slip"), "{kinds:?}");
    let c = csv(&d, "first_order_drive_sine-i_no_friction");
    // w' + w = 1.5 sin t: w = 0.75 (sin t − cos t) + 0.75 e^{−t}
    for (t, w) in c.col("t").iter().zip(c.col("w")) {
        let want = 0.75 * (t.sin() - t.cos()) + 0.75 * (-t).exp();
        assert!((w - want).abs() < 1e-6, "t={t}: {w} vs {want}");
    }
}

#[test]
fn solver_dependence_shows_three_answers() {
    let d = run_experiment("solver_dependence");
    let x = |label: &str| {
        summary(&d, label)["final_state"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect::<Vec<_>>()
    };
    let (exact, euler, tanh) =
        (x("solver_dependence"), x("solver_dependence-euler"), x("solver_dependence-tanh"));
    assert!((exact[0] + 0.4).abs() < 1e-9 && exact[1] == 0.0, "exact sticks at x = -0.4: {exact:?}");
    assert!((euler[0] - exact[0]).abs() > 0.1, "naive Euler: {euler:?}");
    assert!((tanh[0] - exact[0]).abs() > 0.1, "tanh creeps: {tanh:?}");
    assert_png(&d, "solver_dependence-timeseries-compare.png");
}
