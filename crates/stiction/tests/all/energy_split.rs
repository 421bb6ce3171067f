//! The energy ledgers beyond the balance: the split of friction work into what the model's
//! states store and what is dissipated (against the LuGre dissipation rate integrated
//! independently, and the Prandtl operator's closed form), and the energy the zero-order hold
//! injects per sample of a sampled P loop (against `½ kp Δx²` and the simulator's booked
//! input and friction work).

use stiction::analyses::{EnergyResult, SampledMapResult};
use stiction::Experiment;

use crate::common;

fn experiment(name: &str) -> Experiment {
    let path = common::shipped(name);
    Experiment::from_file(path).and_then(|e| e.with("output.plots", toml::Value::Array(vec![]))).unwrap()
}

#[test]
fn lugre_friction_work_splits_into_bristle_energy_and_the_dissipation_rate_integral() {
    let (s0, s1, s2, fc, fs, vs) = (1e5f64, 1e5f64.sqrt(), 0.4, 1.0, 1.5, 1e-3);
    let r = experiment("lugre_stick_slip")
        .with("analysis.energy", toml::Value::Table(toml::Table::new()))
        .and_then(|e| e.with("output.interval", 1e-5))
        .and_then(|e| e.with("experiment.t_end", 12.0))
        .unwrap()
        .run()
        .unwrap();
    let en = r.analysis.get::<EnergyResult>().expect("energy");
    let stored = en.friction_stored.expect("LuGre stores energy in its bristles");
    let dissipated = en.friction_dissipated.unwrap();
    // the stored change is ½ σ0 (z_end² − z_0²), z_0 = 0
    let z = r.column("z").unwrap();
    assert!((stored - 0.5 * s0 * z[z.len() - 1].powi(2)).abs() < 1e-12, "{stored}");
    // dissipation rate F v − d/dt(½ σ0 z²) = σ0² |v| z² / g + σ1 ż v + σ2 v², integrated from
    // the samples by the trapezoid rule: an independent route to the same number
    let (t, v) = (r.column("t").unwrap(), r.column("v").unwrap());
    let g = |v: f64| fc + (fs - fc) * (-(v / vs).powi(2)).exp();
    let rate = |k: usize| {
        let zd = v[k] - s0 * v[k].abs() * z[k] / g(v[k]);
        s0 * s0 * v[k].abs() * z[k] * z[k] / g(v[k]) + s1 * zd * v[k] + s2 * v[k] * v[k]
    };
    let d: f64 = (1..t.len()).map(|k| 0.5 * (rate(k) + rate(k - 1)) * (t[k] - t[k - 1])).sum();
    assert!(dissipated > 0.0 && (dissipated - d).abs() < 2e-4 * d, "booked {dissipated} vs integrated {d}");
    assert!((en.friction_work - stored - dissipated).abs() < 1e-12 * en.friction_work);
}

#[test]
fn the_prandtl_element_dissipates_w_times_the_distance_slid_and_keeps_the_rest() {
    let (m, k, w, v0) = (1.0f64, 100.0f64, 1.0f64, 1.0f64);
    let r = experiment("prandtl_free_motion")
        .with("analysis.energy", toml::Value::Table(toml::Table::new()))
        .unwrap()
        .run()
        .unwrap();
    let en = r.analysis.get::<EnergyResult>().unwrap();
    // the element slides from x = w/k to x_r: dissipation w (x_r − w/k) = ½ m v_a²
    let va2 = v0 * v0 - w * w / (k * m);
    let dissipated = en.friction_dissipated.unwrap();
    assert!((dissipated - 0.5 * m * va2).abs() < 1e-9, "{dissipated} vs {}", 0.5 * m * va2);
    // what is left oscillates between the mass and the element spring: w²/(2k) in all
    let stored_end = en.friction_stored.unwrap();
    assert!((stored_end + en.kinetic - w * w / (2.0 * k)).abs() < 1e-9, "{stored_end} + {}", en.kinetic);
    // Coulomb friction stores nothing: its work is all dissipated
    let c = experiment("prandtl_free_motion").variant(Some("coulomb")).unwrap();
    let c = c.with("analysis.energy", toml::Value::Table(toml::Table::new())).unwrap().run().unwrap();
    let ce = c.analysis.get::<EnergyResult>().unwrap();
    assert_eq!(ce.friction_stored, Some(0.0));
    assert!((ce.friction_dissipated.unwrap() - 0.5 * m * v0 * v0).abs() < 1e-9);
}

#[test]
fn dahl_has_no_stored_energy_to_split_by() {
    let r = experiment("coulomb_oscillator")
        .with(
            "friction",
            toml::Value::Table(
                toml::from_str::<toml::Table>("model = \"dahl\"\nsigma = 1e4\nfc = 1.0\ni = 1.0").unwrap(),
            ),
        )
        .and_then(|e| e.with("analysis.energy", toml::Value::Table(toml::Table::new())))
        .unwrap()
        .run()
        .unwrap();
    let en = r.analysis.get::<EnergyResult>().unwrap();
    assert_eq!((en.friction_stored, en.friction_dissipated), (None, None));
    assert!(en.relative_residual < 1e-6, "{en:?}");
}

#[test]
fn the_hold_injects_half_kp_dx_squared_per_sample_as_the_simulator_books_it() {
    let e = experiment("sampled_p_coulomb")
        .with("analysis.energy", toml::Value::Table(toml::Table::new()))
        .and_then(|e| e.with("experiment.t_end", 20.0))
        .unwrap();
    let r = e.run().unwrap();
    let sm = r.analysis.get::<SampledMapResult>().expect("sampled map");
    let z = sm.zoh_energy.as_ref().expect("P control books the hold's energy");
    assert_eq!(z.samples, 400);
    // without delay the injection is ½ kp (x_{j+1} − x_j)² ≥ 0, from the samples of the run
    let (t, x) = (r.column("t").unwrap(), r.column("x").unwrap());
    let at = |tj: f64| x[t.iter().position(|&s| (s - tj).abs() < 1e-9).expect("a sample instant row")];
    for j in 0..50 {
        let (a, b) = (at(0.05 * j as f64), at(0.05 * (j + 1) as f64));
        let closed = 0.5 * 10.0 * (b - a) * (b - a);
        assert!(z.injected_per_sample[j] >= 0.0);
        assert!((z.injected_per_sample[j] - closed).abs() < 1e-9 * closed.max(1e-6), "sample {j}");
    }
    // the map's totals are the simulator's booked integrals: injected = W_u + ΔU, and the
    // dissipated energy is the friction work (Coulomb and viscous together)
    let en = r.analysis.get::<EnergyResult>().unwrap();
    let (x0, x1) = (x[0], r.final_state[0]);
    let w_spring = en.input_work + 0.5 * 10.0 * (x1 * x1 - x0 * x0);
    assert!((z.injected - w_spring).abs() < 1e-7 * z.injected, "{} vs {w_spring}", z.injected);
    assert!(
        (z.dissipated - en.friction_work).abs() < 1e-7 * en.friction_work,
        "{} vs {}",
        z.dissipated,
        en.friction_work
    );
    assert!((z.initial + z.injected - z.dissipated - z.final_).abs() < 1e-12 * z.initial);
    // PD control: the held force also stands for a damper, not booked
    let pd = e.with("controller.kd", 0.5).unwrap().run().unwrap();
    assert!(pd.analysis.get::<SampledMapResult>().unwrap().zoh_energy.is_none());
}
