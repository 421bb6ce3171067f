//! Hunting by harmonic balance (`analysis::hunting`, `[analysis.hunting]`) against closed forms
//! and against the simulated loop: the Coulomb PID loop's describing-function cycle is the
//! unstable one that bounds the basin of the rest states (steps below it settle, above it
//! grow), and the LuGre paper's stick-slip hunting is the case it cannot see.

use std::f64::consts::PI;
use stiction::analyses::HuntingResult;
use stiction::analysis::hunting::PidLoop;
use stiction::analysis::nonlinearity_df as df;
use stiction::Experiment;

const LOOP: PidLoop = PidLoop { m: 1.0, k: 0.0, kp: 3.0, ki: 4.0, kd: 0.5 };

#[test]
fn the_loop_gain_and_the_static_balance_have_their_closed_forms() {
    // G(jω) = s²/(m s³ + Kd s² + Kp s + Ki) at s = jω, written out in complex arithmetic
    for w in [0.3, 1.0, 1.7320508, 4.0] {
        let (sr, si) = (0.0, w);
        let mul = |a: (f64, f64), b: (f64, f64)| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
        let s2 = mul((sr, si), (sr, si));
        let s3 = mul(s2, (sr, si));
        let den = (
            LOOP.m * s3.0 + LOOP.kd * s2.0 + LOOP.kp * sr + LOOP.ki,
            LOOP.m * s3.1 + LOOP.kd * s2.1 + LOOP.kp * si,
        );
        let d = den.0 * den.0 + den.1 * den.1;
        let g = ((s2.0 * den.0 + s2.1 * den.1) / d, (s2.1 * den.0 - s2.0 * den.1) / d);
        let ours = LOOP.g(w);
        assert!((ours.re - g.0).abs() < 1e-14 && (ours.im - g.1).abs() < 1e-14, "{w}");
    }
    // Coulomb: ω² = Kp/m, 4Fc/(πA) = Ki m/Kp − Kd; with viscous σ2 the target drops by σ2
    let target = LOOP.ki * LOOP.m / LOOP.kp - LOOP.kd;
    let p = LOOP.predict_static(|a| df::coulomb(1.0, a).re, 1e-6, 1e3);
    assert_eq!(p.len(), 1);
    assert!((p[0].omega - 3f64.sqrt()).abs() < 1e-15);
    assert!((p[0].velocity_amplitude - 4.0 / (PI * target)).abs() < 1e-11);
    assert_eq!(p[0].stable, Some(false), "N falls with A: the cycle is unstable");
    let p = LOOP.predict_static(|a| df::coulomb_viscous(1.0, 0.2, a).re, 1e-6, 1e3);
    assert!((p[0].velocity_amplitude - 4.0 / (PI * (target - 0.2))).abs() < 1e-11);
    // a stable linear loop (Routh) has no balance for N > 0
    let stable = PidLoop { kd: 6.0, ..LOOP };
    assert!(stable.linear_stable() && !LOOP.linear_stable());
    assert!(stable.predict_static(|a| df::coulomb(1.0, a).re, 1e-9, 1e3).is_empty());
    // the dynamic Newton, fed the static N, lands on the static solution
    let d = LOOP.predict_dynamic(|a, _| Some(df::coulomb(1.0, a)), (1.0, 1.5), 1e-6, 1e-12, 50).unwrap();
    let c = LOOP.predict_static(|a| df::coulomb(1.0, a).re, 1e-6, 1e3)[0];
    assert!((d.velocity_amplitude - c.velocity_amplitude).abs() < 1e-9 && (d.omega - c.omega).abs() < 1e-9);
}

fn coulomb_loop(r: f64, t_end: f64) -> stiction::RunResult {
    let src = "[experiment]\nname = \"h\"\nt_end = 100.0\n[plant]\ntype = \"mass\"\nm = 1.0\n\
               [friction]\nmodel = \"coulomb\"\nfc = 1.0\nfs = 1.0\n\
               [controller]\ntype = \"pid\"\nkp = 3.0\nki = 4.0\nkd = 0.5\n\
               [reference]\ntype = \"constant\"\nvalue = 1.0\n[solver]\nrtol = 1e-10\natol = 1e-12\n\
               [analysis.hunting]\n";
    Experiment::from_toml(src)
        .and_then(|e| e.with("reference.value", r))
        .and_then(|e| e.with("experiment.t_end", t_end))
        .unwrap()
        .run()
        .unwrap()
}

#[test]
fn the_coulomb_cycle_bounds_the_basin_of_the_rest_states() {
    let h = coulomb_loop(0.1, 50.0);
    let p = h.analysis.get::<HuntingResult>().unwrap().predicted[0];
    // steps well inside the predicted swing settle (the mass sticks for good near r) ...
    let r = coulomb_loop(0.8 * p.position_amplitude, 100.0);
    assert!((r.final_state[0] - 0.8 * p.position_amplitude).abs() < 1.0 / 3.0 + 1e-9, "{:?}", r.final_state);
    assert!(r.final_state[1].abs() < 1e-12, "at rest: {:?}", r.final_state);
    // ... and steps well outside it grow without bound
    let r = coulomb_loop(1.2 * p.position_amplitude, 100.0);
    assert!(r.final_state[0].abs() > 1e3, "{:?}", r.final_state);
    // at the simulated boundary (bisection on the step) the swing stays near the prediction
    let (mut lo, mut hi) = (0.8 * p.position_amplitude, 1.2 * p.position_amplitude);
    for _ in 0..14 {
        let mid = 0.5 * (lo + hi);
        if coulomb_loop(mid, 60.0).final_state[0].abs() > 10.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let near = coulomb_loop(lo, 30.0);
    let h = near.analysis.get::<HuntingResult>().unwrap();
    let s = h.simulated.expect("it swings near the unstable cycle");
    eprintln!(
        "critical step {lo:.6} m; DF swing {:.6} m, period {:.6} s; simulated swing {:.6} m, period {:.6} s",
        p.position_amplitude, p.period_s, s.position_amplitude, s.period_s
    );
    // the describing function is a first-harmonic estimate: within 20 % of the swing and
    // 10 % of the period here (17 % and 5 % measured), and the reported errors are those
    let (ea, ep) = (h.amplitude_error.unwrap(), h.period_error.unwrap());
    assert!(ea.abs() < 0.2 && ep.abs() < 0.1, "{ea} {ep}");
    assert!((ea - (p.position_amplitude / s.position_amplitude - 1.0)).abs() < 1e-12);
}

#[test]
fn the_lugre_papers_stick_slip_hunting_is_outside_the_describing_function() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../experiments/lugre_pid_hunting.toml");
    let r = Experiment::from_file(path)
        .and_then(|e| e.with("output.plots", toml::Value::Array(vec![])))
        .and_then(|e| e.with("analysis.hunting", toml::Value::Table(toml::Table::new())))
        .unwrap()
        .run()
        .unwrap();
    let h = r.analysis.get::<HuntingResult>().unwrap();
    assert!(h.linear_loop_stable && h.predicted.is_empty(), "{h:?}");
    assert!(h.reason.as_deref().unwrap().contains("linear loop is stable"));
    // while the simulated loop hunts with the paper's period
    let s = h.simulated.unwrap();
    assert!((s.period_s - 24.437).abs() < 0.01, "{s:?}");
}

#[test]
fn the_dynamic_balance_of_undamped_lugre_shifts_the_frequency_as_its_closed_form_lag_says() {
    use stiction::analysis::frf::FrfSettings;
    use stiction::model::friction::LuGre;
    use stiction::sim::Options;
    let l = LuGre { sigma1: 0.0, sigma2: 0.0, fs: 1.0, ..LuGre::table1() };
    let n = |a: f64, w: f64| {
        let settings = FrfSettings {
            amplitude: a,
            settle: 40,
            settle_time: 0.0,
            settle_tol: 1e-7,
            measure: 2,
            samples_per_period: 4096,
        };
        let mut opts = Options::default();
        opts.tol.rtol = 1e-9;
        opts.tol.atol = 1e-14;
        let p = df::dynamic(&l, a, &[w], &settings, &opts);
        p[0].ok.then(|| df::gain_of(&p[0]))
    };
    let s = LOOP.predict_static(|a| df::coulomb(l.fc, a).re, 1e-6, 1e3)[0];
    let d = LOOP.predict_dynamic(n, (s.velocity_amplitude, s.omega), 1e-5, 1e-8, 40).unwrap();
    // the balance in closed form: Re: N_r(A) = Ki/ω² − Kd; Im: m ω² + N_i ω − Kp = 0
    let (mut a, mut w) = (s.velocity_amplitude, s.omega);
    for _ in 0..50 {
        let c = df::lugre_undamped_sliding(l.fc, l.sigma0, a, w);
        w = (-c.im + (c.im * c.im + 4.0 * LOOP.m * LOOP.kp).sqrt()) / (2.0 * LOOP.m);
        // N_r ∝ 1/A (its (ωτ)² correction held at the last A)
        a *= c.re / (LOOP.ki / (w * w) - LOOP.kd);
    }
    let shift = d.omega / s.omega - 1.0;
    // the lag raises the frequency by about 1e-3 (static: √3); closed form and simulated N agree
    assert!(shift > 5e-4 && shift < 2e-3, "shift {shift}");
    assert!(
        (d.omega - w).abs() < 1e-2 * (w - s.omega),
        "dynamic ω {} vs closed form {w} (static {})",
        d.omega,
        s.omega
    );
    assert!((d.velocity_amplitude - a).abs() < 1e-6 * a, "A {} vs {a}", d.velocity_amplitude);
}

/// The grid scanned with the rough quadrature (200 panels) finds the same brackets, so the
/// same amplitudes to the bit, as the full one — for a discontinuous law (Coulomb + viscous,
/// the Stribeck dip) and for one with kinks inside the panels (a saturated viscous law, where
/// the rough quadrature is ~1e-6 off), while the rough values do differ from the full ones.
#[test]
fn a_rough_scan_of_n_gives_the_same_balance_as_the_full_quadrature() {
    let stribeck = stiction::model::friction::Stribeck::new(1.0, 1.5, 0.3, 2.0, 0.2).unwrap();
    let laws: Vec<Box<dyn Fn(f64) -> f64>> = vec![
        Box::new(|v: f64| v.signum() + 0.2 * v),
        Box::new(move |v: f64| stiction::model::friction::FrictionModel::steady_force(&stribeck, v)),
        Box::new(|v: f64| (3.0 * v).clamp(-1.0, 1.0)),
    ];
    for (k, law) in laws.iter().enumerate() {
        let full = |a: f64| df::memoryless(law, a).re;
        let rough = |a: f64| df::memoryless_rough(law, a).re;
        let want = LOOP.predict_static(full, 1e-4, 1e3);
        assert!(!want.is_empty(), "law {k}: no balance");
        assert_eq!(LOOP.predict_static_scanned(full, rough, 1e-4, 1e3), want, "law {k}");
    }
    // the kinked law's rough N(A) is not the full one: the test is not vacuous
    let sat = |v: f64| (3.0 * v).clamp(-1.0, 1.0);
    let (f, r) = (df::memoryless(sat, 0.77).re, df::memoryless_rough(sat, 0.77).re);
    assert!(f != r && (f - r).abs() < 1e-5 * f.abs(), "{f} vs {r}");
}
