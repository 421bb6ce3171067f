//! Analytic Jacobians against central differences: every registered friction model's
//! partials (`FrictionModel::partials` vs `partials::partials_fd`) and the assembled system
//! Jacobian of every shipped experiment where it is offered (`OdeSystem::jacobian` vs
//! differences of `rhs`), at states taken from the runs themselves, to 1e-6 in the scaled
//! norm `D J D⁻¹` (D the states' typical sizes).

use stiction::core::OdeSystem;
use stiction::model::friction::{partials, registry, Contact, FrictionModel};
use stiction::model::input::Input;
use stiction::model::plant::Mass;
use stiction::model::stick_slip::Treatment;
use stiction::model::system::FrictionSystem;
use stiction::sim::{Options, Sampling, Simulator};

/// Models that have no analytic form and fall back to differences of the whole system:
/// Karnopp (its force reads the applied force) and the element models (mode flags in `z`).
const FALLBACK: &[&str] = &["karnopp", "maxwell_slip", "gms"];

/// Scaled comparison of two `rows × cols` matrices: `|A − B|_ij s_j ≤ tol · max_k |B_ik s_k|`;
/// the first entry that is not, described.
fn mismatch(a: &[f64], b: &[f64], rows: usize, s: &[f64], tol: f64) -> Option<String> {
    let cols = s.len();
    for i in 0..rows {
        let scale = (0..cols).map(|k| (b[i * cols + k] * s[k]).abs()).fold(0.0, f64::max);
        for j in 0..cols {
            let d = ((a[i * cols + j] - b[i * cols + j]) * s[j]).abs();
            if d > tol * scale + 1e-300 {
                return Some(format!(
                    "entry ({i},{j}) analytic {} vs differences {} (scaled error {:e} of {scale:e})",
                    a[i * cols + j],
                    b[i * cols + j],
                    d / scale.max(1e-300)
                ));
            }
        }
    }
    None
}

fn agree(a: &[f64], b: &[f64], rows: usize, s: &[f64], tol: f64, what: &str) {
    if let Some(m) = mismatch(a, b, rows, s, tol) {
        panic!("{what}: {m}");
    }
}

/// Recorded states `[x, v, z…]` of a mass on a spring under a sine force with this model.
fn trajectory(m: &dyn FrictionModel) -> Vec<Vec<f64>> {
    let plant = Mass::new(1.0, 50.0).unwrap();
    let input = Input::Sine {
        amplitude: 4.0 * m.steady_force(1.0).abs().max(1.0),
        omega: 3.0,
        phase: 0.0,
        offset: 0.0,
    };
    let mut sys = FrictionSystem::new(Box::new(plant), m.clone_box(), Treatment::Exact, input);
    let x0 = sys.initial_state(&[0.0, 0.0]);
    let opts = Options { sampling: Sampling::Interval(0.05), ..Options::default() };
    let sol = Simulator::new(opts).run(&mut sys, 0.0, &x0, 4.0);
    (0..sol.t.len()).map(|k| sol.x.iter().map(|c| c[k]).collect()).collect()
}

#[test]
fn every_registered_models_partials_agree_with_central_differences() {
    let mut fallback = Vec::new();
    for e in registry::MODELS {
        let m = (e.default)();
        let nz = m.n_states();
        let mut p = vec![0.0; partials::len(nz)];
        if !m.partials(&Contact::moving(0.0, 1e-3), &vec![0.0; nz], &mut p) {
            fallback.push(e.name);
            continue;
        }
        let states = trajectory(m.as_ref());
        let typical: Vec<f64> =
            (0..2 + nz).map(|j| states.iter().map(|s| s[j].abs()).fold(0.0, f64::max).max(1e-12)).collect();
        let mut checked = 0;
        for s in states.iter().filter(|s| s[1].abs() > 1e-3 * typical[1]) {
            let c = Contact::moving(s[0], s[1]);
            let z = &s[2..];
            assert!(m.partials(&c, z, &mut p), "{}", e.name);
            let sc = [typical[0] * 1e-3, typical[1] * 1e-3, typical.get(2).copied().unwrap_or(1.0) * 1e-3];
            // the ε^{1/3} quotient, or where the model's second derivative jumps (a steady
            // elasto-plastic state sits on its band edge |z| = g/σ0) the ε^{1/2} one
            let what = format!("{} at v = {:e}, z = {z:?}", e.name, s[1]);
            let fd = |rel: f64| {
                let mut fd = vec![0.0; p.len()];
                partials::partials_fd(m.as_ref(), &c, z, sc, rel, &mut fd);
                fd
            };
            let (coarse, fine) = (fd(f64::EPSILON.cbrt()), fd(f64::EPSILON.sqrt()));
            if mismatch(&p, &coarse, 1 + nz, &typical, 1e-6).is_some() {
                agree(&p, &fine, 1 + nz, &typical, 1e-6, &what);
            }
            checked += 1;
        }
        assert!(checked >= 20, "{}: only {checked} sliding states", e.name);
    }
    assert_eq!(fallback, FALLBACK, "models without analytic partials");
}

#[test]
fn elasto_plastic_partials_hold_inside_the_transition_band() {
    // states the trajectory may not visit: z between z_ba and g(v)/σ0, same sign as v
    let m = registry::find("elasto_plastic").unwrap();
    let m = (m.default)();
    let (zba, zmax) = (5e-6, 1.0 / 1e5);
    let typical = [1e-3, 1e-3, 1e-5];
    for (v, z) in [(2e-3, 0.5 * (zba + zmax)), (-4e-4, -0.3 * zba - 0.7 * zmax), (1e-2, 0.9 * zmax)] {
        let (c, z) = (Contact::moving(0.0, v), [z]);
        let (mut p, mut fd) = ([0.0; 6], [0.0; 6]);
        assert!(m.partials(&c, &z, &mut p));
        partials::partials_fd(m.as_ref(), &c, &z, [1e-6, 1e-6, 1e-8], f64::EPSILON.cbrt(), &mut fd);
        assert!(p[5] != -1e5 * v.abs(), "the band term is in play");
        agree(&p, &fd, 2, &typical, 1e-6, &format!("elasto_plastic at v = {v}, z = {z:?}"));
    }
}

/// Central differences of `rhs` column by column.
fn rhs_differences(sys: &dyn OdeSystem, t: f64, x: &[f64], typical: &[f64]) -> Vec<f64> {
    rhs_differences_sided(sys, t, x, typical, 0.0)
}

/// Central (`side` 0), forward (+1) or backward (−1) differences of `rhs`, step as above.
fn rhs_differences_sided(sys: &dyn OdeSystem, t: f64, x: &[f64], typical: &[f64], side: f64) -> Vec<f64> {
    let n = x.len();
    let mut jac = vec![0.0; n * n];
    let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
    for j in 0..n {
        let h = f64::EPSILON.cbrt() * x[j].abs().max(1e-3 * typical[j]);
        let (mut xp, mut xm) = (x.to_vec(), x.to_vec());
        xp[j] += if side < 0.0 { 0.0 } else { h };
        xm[j] -= if side > 0.0 { 0.0 } else { h };
        let h = if side == 0.0 { h } else { h / 2.0 };
        sys.rhs(t, &xp, &mut fp);
        sys.rhs(t, &xm, &mut fm);
        for i in 0..n {
            jac[i * n + j] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    jac
}

/// `∂f/∂t` against the central difference in `t` (or the forward one: the analytic value is
/// the one from `t` on, where `t` is an input's breakpoint), each row to 1e-6 of its scale
/// `max(|∂f/∂t|, |f| / T)` with `T` the run's time scale.
fn time_derivative_agrees(sys: &dyn OdeSystem, t: f64, x: &[f64], ft: &[f64], typical: &[f64], name: &str) {
    let n = x.len();
    let h = f64::EPSILON.cbrt() * t.abs().max(1.0);
    let (mut fp, mut fm, mut f0) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    sys.rhs(t + h, x, &mut fp);
    sys.rhs(t - h, x, &mut fm);
    sys.rhs(t, x, &mut f0);
    for i in 0..n {
        let central = (fp[i] - fm[i]) / (2.0 * h);
        let forward = (fp[i] - f0[i]) / h;
        let scale = central.abs().max(f0[i].abs()).max(1e-9 * typical[i]);
        let ok = (ft[i] - central).abs() <= 1e-6 * scale || (ft[i] - forward).abs() <= 1e-5 * scale;
        assert!(ok, "{name} at t = {t}: ∂f{i}/∂t analytic {} vs differences {central} / {forward}", ft[i]);
    }
}

#[test]
fn the_system_jacobian_of_every_shipped_experiment_that_offers_one_agrees_with_differences() {
    let dir = format!("{}/../../experiments", env!("CARGO_MANIFEST_DIR"));
    let mut offered = Vec::new();
    let mut names: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    names.sort();
    for path in names.iter().filter(|p| p.extension().is_some_and(|e| e == "toml")) {
        let text = std::fs::read_to_string(path).unwrap();
        let name = path.file_stem().unwrap().to_string_lossy().to_string();
        let mut sc = stiction::scenario::run_specs(&text).unwrap()[0].build(Some(&text)).unwrap();
        let n = sc.x0.len();
        let mut jac = vec![0.0; n * n];
        let span = (sc.t_end - sc.t0).min(5.0);
        let opts =
            Options { sampling: Sampling::Interval(span / 40.0), max_steps: 2_000_000, ..sc.options.clone() };
        let sol = Simulator::new(opts).run(&mut sc.system, sc.t0, &sc.x0, sc.t0 + span);
        let typical: Vec<f64> =
            sol.x.iter().map(|c| c.iter().map(|v| v.abs()).fold(0.0, f64::max).max(1e-12)).collect();
        let mut any = false;
        for k in (0..sol.t.len()).step_by(4) {
            let x: Vec<f64> = sol.x.iter().map(|c| c[k]).collect();
            if !sc.system.jacobian(sol.t[k], &x, &mut jac) {
                continue;
            }
            any = true;
            let fd = rhs_differences(sc.system.as_ref(), sol.t[k], &x, &typical);
            // at a kink of the rhs (an exact map's velocity at zero: the sliding force on
            // the mode's side only) the analytic value is a one-sided difference
            let sided = |s| rhs_differences_sided(sc.system.as_ref(), sol.t[k], &x, &typical, s);
            if mismatch(&jac, &fd, n, &typical, 1e-6).is_some()
                && [1.0, -1.0].iter().any(|&s| mismatch(&jac, &sided(s), n, &typical, 1e-5).is_none())
            {
                continue;
            }
            agree(&jac, &fd, n, &typical, 1e-6, &format!("{name} at t = {}", sol.t[k]));
            let mut ft = vec![0.0; n];
            assert!(sc.system.time_derivative(sol.t[k], &x, &mut ft), "{name}: a Jacobian but no ∂f/∂t");
            time_derivative_agrees(sc.system.as_ref(), sol.t[k], &x, &ft, &typical, &name);
        }
        if any {
            offered.push(name);
        }
    }
    // the stiff dynamic-friction runs are the ones it is for
    // and, since the exact set-valued maps have theirs, the Coulomb drives
    for must in [
        "lugre_stick_slip",
        "lugre_hysteresis",
        "lugre_presliding",
        "lugre_breakaway",
        "coulomb_oscillator",
        "pd_coulomb",
        "sampled_p_coulomb_cycle",
    ] {
        assert!(
            offered.iter().any(|o| o == must),
            "{must} offers no analytic Jacobian; offered: {offered:?}"
        );
    }
}
