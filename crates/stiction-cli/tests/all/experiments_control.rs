//! The shipped experiments with a controller (and the FRF and `--no-plots` runs), run from the
//! CLI, with their outputs checked against the physics (the rest: `experiments.rs`).

use crate::common;
use common::*;

#[test]
fn lugre_pid_hunting_cycles_and_fs_eq_fc_does_not() {
    let d = run_experiment("lugre_pid_hunting");
    let s = summary(&d, "lugre_pid_hunting");
    // the steady limit cycle (reference 24.437 s), start-up cycles discarded, not averaged in
    let p = &s["analysis"]["period"];
    let period = p["period_s"].as_f64().unwrap();
    assert!((period - 24.437).abs() < 1e-3, "hunting period {p}");
    assert!(p["converged"] == true && p["discarded"].as_u64().unwrap() >= 2, "{p}");
    let amp = p["amplitude"].as_f64().unwrap();
    assert!(amp > 0.03 && amp < 0.1, "amplitude {amp}");
    let x = csv(&d, "lugre_pid_hunting").col("x");
    let late_err = x[x.len() * 3 / 4..].iter().fold(0.0f64, |m, v| m.max((v - 1.0).abs()));
    assert!(late_err > 0.03, "the limit cycle persists: {late_err}");
    let x2 = csv(&d, "lugre_pid_hunting-fs_eq_fc").col("x");
    let late_err2 = x2[x2.len() * 3 / 4..].iter().fold(0.0f64, |m, v| m.max((v - 1.0).abs()));
    assert!(late_err2 < 0.02, "Fs = Fc converges slowly without hunting: {late_err2}");
    assert_png(&d, "lugre_pid_hunting-timeseries-compare.png");
}

#[test]
fn lugre_observer_compensation_drives_the_error_to_zero() {
    let d = run_experiment("lugre_observer_compensation");
    let x = csv(&d, "lugre_observer_compensation").col("x");
    assert!(x[x.len() / 4..].iter().all(|v| (v - 1.0).abs() < 1e-6), "compensated: e -> 0");
    let xn = csv(&d, "lugre_observer_compensation-no_compensation").col("x");
    assert!(xn[xn.len() / 2..].iter().any(|v| (v - 1.0).abs() > 0.03), "uncompensated: hunting");
    assert_png(&d, "lugre_observer_compensation-timeseries.png");
}

#[test]
fn pid_coulomb_rest_errors_shrink_by_a_constant_ratio() {
    let d = run_experiment("pid_coulomb_stick_slip");
    let s = summary(&d, "pid_coulomb_stick_slip");
    let sticks: Vec<f64> = s["events"]["list"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["kind"] == "stick")
        .map(|e| e["t"].as_f64().unwrap())
        .collect();
    assert!(sticks.len() >= 6);
    let c = csv(&d, "pid_coulomb_stick_slip");
    let (t, x) = (c.col("t"), c.col("x"));
    let rest: Vec<f64> = sticks.iter().map(|ts| 1.0 - x[t.iter().position(|v| v == ts).unwrap()]).collect();
    let q: Vec<f64> = rest.windows(2).map(|r| r[1] / r[0]).collect();
    assert!(q[..4].iter().all(|v| (v / q[0] - 1.0).abs() < 1e-6), "{q:?}");
    // the analysis' rest errors are the same rests (x - r: the opposite sign), and the figure
    // of them on a log axis is written
    let e: Vec<f64> = s["analysis"]["stuck"]["rest_errors"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    for r in &rest {
        assert!(e.iter().any(|ek| (ek + r).abs() < 1e-12), "rest error {r} not among {e:?}");
    }
    assert_png(&d, "pid_coulomb_stick_slip-rest-errors.png");
}

#[test]
fn pd_coulomb_rests_in_the_equilibrium_set_from_both_starts() {
    let d = run_experiment("pd_coulomb");
    for label in ["pd_coulomb", "pd_coulomb-from_far"] {
        let f = summary(&d, label)["final_state"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect::<Vec<_>>();
        assert!((1.0 - f[0]).abs() <= 0.15 + 1e-12 && f[1] == 0.0, "{label}: {f:?}");
    }
}

#[test]
fn tsmc_converges_near_the_closed_form_time_exactly_and_with_euler() {
    let d = run_experiment("tsmc_time_optimal");
    let t_conv = 2.0 * (1.1f64 * 0.1).sqrt();
    for label in ["tsmc_time_optimal", "tsmc_time_optimal-euler", "tsmc_time_optimal-coulomb"] {
        let c = csv(&d, label);
        let (t, x) = (c.col("t"), c.col("x"));
        let first = t[x.iter().position(|v| v.abs() < 1e-3).unwrap()];
        let tol = if label.ends_with("coulomb") { 0.1 } else { 0.03 };
        assert!((first - t_conv).abs() < tol, "{label}: reaches the origin at {first}, T = {t_conv}");
        assert!(x.last().unwrap().abs() < 1e-4, "{label}");
    }
}

#[test]
fn pi_velocity_damping_follows_kp_plus_sigma() {
    let d = run_experiment("pi_velocity_viscous");
    let peak = |label: &str| csv(&d, label).col("v").iter().fold(0.0f64, |m, v| m.max(*v));
    assert!(peak("pi_velocity_viscous-under_damped") > 1.02);
    assert!(peak("pi_velocity_viscous-over_damped") < peak("pi_velocity_viscous"));
}

#[test]
fn dc_motor_settles_in_the_dead_zone_with_and_without_delay() {
    let d = run_experiment("dc_motor_p_zoh");
    let dead_zone = 1.4844e-3 * 4.0 / (10.0 * 0.02);
    for label in ["dc_motor_p_zoh", "dc_motor_p_zoh-delay1"] {
        let s = summary(&d, label);
        let f: Vec<f64> = s["final_state"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        assert!(f[0].abs() <= dead_zone && f[1] == 0.0, "{label}: {f:?}");
        let cols = s["columns"].as_array().unwrap();
        let unit = |n: &str| cols.iter().find(|c| c["name"] == n).unwrap()["unit"].clone();
        assert_eq!(unit("u"), "V", "the input is the armature voltage");
        assert_eq!(unit("friction"), "N*m");
        let u = csv(&d, label).col("u");
        // PWM: every applied voltage is a multiple of 12 V / 794
        assert!(u.iter().all(|v| ((v / (12.0 / 794.0)).round() - v / (12.0 / 794.0)).abs() < 1e-9));
    }
}

#[test]
fn friction_observer_tracks_the_friction_and_cuts_the_error() {
    let d = run_experiment("friction_observer_tracking");
    let err = |label: &str| {
        let c = csv(&d, label);
        let (t, x, r) = (c.col("t"), c.col("x"), c.col("r"));
        (0..t.len()).filter(|&k| t[k] > 8.0).map(|k| (x[k] - r[k]).abs()).fold(0.0, f64::max)
    };
    let (obs, none) = (err("friction_observer_tracking"), err("friction_observer_tracking-no_compensation"));
    assert!(obs < none / 5.0, "observer {obs} vs none {none}");
    let c = csv(&d, "friction_observer_tracking");
    let (v, f, fv, fc) = (c.col("v"), c.col("friction"), c.col("fv_hat"), c.col("fc_hat"));
    let sliding: Vec<usize> = (c.rows.len() / 2..c.rows.len()).filter(|&k| v[k].abs() > 0.2).collect();
    assert!(sliding.len() > 100 && sliding.iter().all(|&k| (fv[k] + fc[k] - f[k]).abs() < 0.05));
}

#[test]
fn reset_integral_settles_where_plain_pid_hunts() {
    let d = run_experiment("reset_integral_vs_pid");
    let late = |label: &str| {
        let c = csv(&d, label);
        let (t, x) = (c.col("t"), c.col("x"));
        (0..t.len()).filter(|&k| t[k] > 60.0).map(|k| (x[k] - 1.0).abs()).fold(0.0, f64::max)
    };
    let (reset, plain) = (late("reset_integral_vs_pid"), late("reset_integral_vs_pid-plain_pid"));
    assert!(reset < 0.01, "reset settles: {reset}");
    assert!(plain > 0.03, "plain PID hunts: {plain}");
}

#[test]
fn reset_integral_on_coulomb_cuts_the_overshoot_and_the_stick_slip_tail() {
    let d = run_experiment("reset_integral_coulomb");
    let c = csv(&d, "reset_integral_coulomb");
    let (t, z) = (c.col("t"), c.col("integral_e"));
    let stats = |label: &str| {
        let c = csv(&d, label);
        let (t, x) = (c.col("t"), c.col("x"));
        let over = x.iter().fold(f64::MIN, |m, x| m.max(x - 1.0));
        let late = |from: f64| {
            (0..t.len()).filter(|&k| t[k] >= from).map(|k| (x[k] - 1.0).abs()).fold(0.0, f64::max)
        };
        (over, late(10.0), late(50.0))
    };
    let (reset, plain) = (stats("reset_integral_coulomb"), stats("reset_integral_coulomb-plain_pid"));
    assert!(reset.0 < 0.06 && plain.0 > 0.45, "overshoot {} vs {}", reset.0, plain.0);
    assert!(reset.1 < 1e-3, "reset settled from 10 s on: {}", reset.1);
    assert!(plain.2 > 1e-2, "plain PID still creeping after 50 s: {}", plain.2);
    // the resets are events in the summary, and the integrator is zero right after each
    let s = summary(&d, "reset_integral_coulomb");
    let resets: Vec<f64> = s["events"]["list"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["kind"] == "integrator_reset")
        .map(|e| e["t"].as_f64().unwrap())
        .collect();
    assert_eq!(resets.len(), 2, "{}", s["events"]);
    let k = (0..t.len()).find(|&k| t[k] > resets[0]).unwrap();
    assert!(z[k - 1] > 1.0 && z[k].abs() < 1e-3, "z = {} before, {} just after the reset", z[k - 1], z[k]);
    // from zero initial state the integrator always carries the sign it was charged with,
    // so the sign condition holds at every crossing: Clegg's rule gives the same run
    assert_eq!(csv(&d, "reset_integral_coulomb-clegg").rows, c.rows);
}

#[test]
fn continuous_sliding_mode_runs_exactly_and_the_sampled_law_chatters() {
    let d = run_experiment("smc_continuous");
    let events = |label: &str| {
        let s = summary(&d, label);
        assert_eq!(s["status"]["name"], "success", "{label}");
        let list = s["events"]["list"].as_array().unwrap().clone();
        (s["stats"]["accepted_steps"].as_u64().unwrap(), list)
    };
    let at = |list: &[serde_json::Value], kind: &str| {
        list.iter().find(|e| e["kind"] == kind).and_then(|e| e["t"].as_f64()).unwrap_or(f64::NAN)
    };
    let (steps, list) = events("smc_continuous");
    assert!((at(&list, "sliding") - 1.0 / 11f64.sqrt()).abs() < 1e-9);
    assert!((at(&list, "target_reached") - 2.0 * 0.11f64.sqrt()).abs() < 1e-9);
    assert!(steps < 200, "{steps} steps");
    let (_, list) = events("smc_continuous-coulomb");
    // (U - Fc)/m = 7 m/s^2 towards the surface, U/(2 alpha m) = 1/0.12 m/s^2 along it
    let t1 = 1.0 / (3.5f64 + 0.06 * 49.0).sqrt();
    assert!((at(&list, "stick") - (t1 + 7.0 * t1 * 0.12)).abs() < 1e-9, "{list:?}");
    let (_, list) = events("smc_continuous-twisting");
    assert!((at(&list, "target_reached") - 1.0).abs() < 1e-9);
    let by_kind = &summary(&d, "smc_continuous-twisting")["events"]["by_kind"];
    assert_eq!(by_kind["target_reached"], 1);
    assert_eq!(
        by_kind["relay_switch"].as_u64().unwrap() as usize,
        list.iter().filter(|e| e["kind"] == "relay_switch").count()
    );
    assert!(list.iter().filter(|e| e["kind"] == "relay_switch").count() > 20);
    // the 1 kHz law switches nearly every sample once near the surface
    let c = csv(&d, "smc_continuous-sampled_1khz");
    let u = c.col("u");
    let flips = u.windows(2).filter(|w| w[0] * w[1] < 0.0).count();
    assert!(flips > 300, "{flips} sign changes");
    assert_png(&d, "smc_continuous-timeseries-compare.png");
}

#[test]
fn anti_windup_cuts_the_overshoot_of_a_saturated_pid_and_clamping_holds_the_limit() {
    let d = run_experiment("pid_antiwindup");
    let over = |label: &str| {
        let c = csv(&d, label);
        let (x, u) = (c.col("x"), c.col("u"));
        assert!(u.iter().all(|u| u.abs() <= 1.0), "{label}: the actuator limit holds");
        x.iter().fold(f64::MIN, |m, x| m.max(x - 1.0))
    };
    let (clamp, none, back) =
        (over("pid_antiwindup"), over("pid_antiwindup-none"), over("pid_antiwindup-back_calculation"));
    assert!(clamp < 0.5 && back < 0.8 && none > 2.0, "overshoot: clamping {clamp}, back {back}, none {none}");
    let s = summary(&d, "pid_antiwindup");
    let held = s["events"]["list"].as_array().unwrap().iter().filter(|e| e["kind"] == "output_held").count();
    assert!(held >= 2, "{}", s["events"]);
    assert!(s["stats"]["accepted_steps"].as_u64().unwrap() < 100_000);
}

#[test]
fn first_order_drive_frf_is_first_order_without_friction_and_lower_with_it() {
    let d = run_experiment("first_order_drive_frf");
    let frf = |label: &str| {
        let text = std::fs::read_to_string(d.join(format!("{label}-frf.csv"))).unwrap();
        text.lines()
            .skip(1)
            .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect::<Vec<_>>())
            .collect::<Vec<_>>()
    };
    let (lin, sgn) = (frf("first_order_drive_frf-i_no_friction"), frf("first_order_drive_frf"));
    assert_eq!(lin.len(), 25);
    for (l, s) in lin.iter().zip(&sgn) {
        let w = l[0];
        assert!((l[1] - 1.0 / (w * w + 1.0).sqrt()).abs() < 1e-3, "linear gain at {w}: {}", l[1]);
        assert!((l[3] + w.atan()).abs() < 2e-3, "linear phase at {w}: {} rad", l[3]);
        assert!((l[4] - l[3].to_degrees()).abs() < 1e-9, "phase_deg is phase_rad in degrees");
        assert!(l[5] < 1e-3 && s[5] > 0.1, "distortion: linear {}, sign {}", l[5], s[5]);
        assert!(s[1] < l[1], "friction lowers the gain at {w}");
        assert_eq!((l[6], s[6]), (1.0, 1.0));
    }
    // the CSV's phase is the JSON's (`phase_rad`, same unit)
    let head = std::fs::read_to_string(d.join("first_order_drive_frf-frf.csv")).unwrap();
    assert!(
        head.starts_with("omega [rad/s],gain [-],gain_db [dB],phase_rad [rad],phase_deg [deg]"),
        "{head}"
    );
    let json = summary(&d, "first_order_drive_frf");
    let p0 = json["analysis"]["frf"]["points"][0]["phase_rad"].as_f64().unwrap();
    assert!((p0 - sgn[0][3]).abs() <= 1e-12 * p0.abs().max(1.0), "{p0} vs {}", sgn[0][3]);
    assert_png(&d, "first_order_drive_frf-bode-compare.png");
}

/// `--no-plots` writes the data and the JSON and no figure (the file asks for PNGs); the
/// CSV is the same as with plots.
#[test]
fn no_plots_writes_data_and_summary_only() {
    let (a, b) = (temp_dir("noplots-a"), temp_dir("noplots-b"));
    for (d, extra) in [(&a, Some("--no-plots")), (&b, None)] {
        let mut args =
            vec!["run", "../../experiments/karnopp_ramp.toml", "--out", d.to_str().unwrap(), "--quiet"];
        args.extend(extra);
        let o = stiction(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let names = |d: &std::path::Path| -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    };
    assert!(names(&a).iter().all(|n| !n.ends_with(".png") && !n.ends_with(".svg")), "{:?}", names(&a));
    assert!(names(&b).iter().any(|n| n.ends_with(".png")));
    let read = |d: &std::path::Path| std::fs::read(d.join("karnopp_ramp.csv")).unwrap();
    assert_eq!(read(&a), read(&b));
    let o = stiction(&["run", "../../experiments/karnopp_ramp.toml", "--no-plots", "--plot", "png"]);
    assert_eq!(o.status.code(), Some(2), "--no-plots with --plot is refused");
}
