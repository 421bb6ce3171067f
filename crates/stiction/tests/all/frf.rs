//! Numerical frequency response against closed forms: the linear first-order drive and the
//! describing function of Coulomb friction.

use std::f64::consts::PI;
use stiction::analysis::frf::{frequency_response, FrfSettings};
use stiction::model::friction::{Coulomb, Viscous};
use stiction::model::input::Input;
use stiction::model::kinematic::KinematicDrive;
use stiction::model::plant::FirstOrderDrive;
use stiction::model::stick_slip::Treatment;
use stiction::model::system::FrictionSystem;
use stiction::sim::Options;
use stiction::solve::Tolerance;

fn settings() -> FrfSettings {
    FrfSettings {
        amplitude: 0.7,
        settle: 30,
        settle_time: 0.0,
        settle_tol: 0.0,
        measure: 4,
        samples_per_period: 2000,
    }
}

#[test]
fn linear_first_order_drive_has_the_first_order_bode_curve() {
    // case (i): w' + D w = u  ⇒  G(jω) = 1/(jω + D)
    let d = 2.0;
    let omegas = [0.1, 0.5, 2.0, 7.0, 30.0];
    let opts = Options { tol: Tolerance { rtol: 1e-10, atol: 1e-12 }, ..Options::default() };
    let frf = frequency_response(&omegas, &settings(), &opts, 1, |w| {
        let sys = FrictionSystem::new(
            Box::new(FirstOrderDrive::new(1.0, d).unwrap()),
            Box::new(Viscous::new(0.0).unwrap()),
            Treatment::Exact,
            Input::Sine { offset: 0.0, amplitude: 0.7, omega: w, phase: 0.0 },
        );
        let x0 = sys.initial_state(&[0.0, 0.0]);
        Some((sys, x0))
    });
    for p in frf {
        assert!(p.ok);
        let gain = 1.0 / (p.omega * p.omega + d * d).sqrt();
        let phase = -(p.omega / d).atan();
        assert!((p.gain / gain - 1.0).abs() < 1e-4, "ω {}: gain {} vs {gain}", p.omega, p.gain);
        assert!((p.phase - phase).abs() < 1e-4, "ω {}: phase {} vs {phase}", p.omega, p.phase);
        assert!(p.distortion < 1e-4, "linear: {}", p.distortion);
    }
}

/// Settling ends once the period-start state repeats: at low frequency after a few periods
/// of the 30 allowed, with the same gain and phase to 1e-7 as the full 30 (Coulomb friction
/// with stick phases, where the position drifts at the solver's accuracy from period to
/// period); where the transient outlasts 30 periods, the bound is run out.
#[test]
fn settling_stops_when_the_period_start_state_repeats() {
    let omegas = [0.05, 0.5, 30.0];
    let opts = Options { tol: Tolerance { rtol: 1e-9, atol: 1e-12 }, ..Options::default() };
    let make = |w: f64| {
        let sys = FrictionSystem::new(
            Box::new(FirstOrderDrive::new(1.0, 1.0).unwrap()),
            Box::new(Coulomb::new(0.5, 0.5).unwrap()),
            Treatment::Exact,
            Input::Sine { offset: 0.0, amplitude: 0.7, omega: w, phase: 0.0 },
        );
        let x0 = sys.initial_state(&[0.0, 0.0]);
        Some((sys, x0))
    };
    let full = frequency_response(&omegas, &settings(), &opts, 1, make);
    let adaptive =
        frequency_response(&omegas, &FrfSettings { settle_tol: 1e-6, ..settings() }, &opts, 1, make);
    for (f, a) in full.iter().zip(&adaptive) {
        assert!(f.ok && a.ok);
        assert_eq!(f.settle_periods, 30);
        assert!((a.gain / f.gain - 1.0).abs() < 1e-7, "ω {}: gain {} vs {}", a.omega, a.gain, f.gain);
        assert!((a.phase - f.phase).abs() < 1e-7, "ω {}: phase {} vs {}", a.omega, a.phase, f.phase);
    }
    assert!(adaptive[0].settle_periods <= 4, "ω 0.05: {} periods", adaptive[0].settle_periods);
    // without friction the transient e^{-t} outlasts 30 periods of ω = 30 (6.3 s): the bound
    let linear =
        frequency_response(&[30.0], &FrfSettings { settle_tol: 1e-6, ..settings() }, &opts, 1, |w| {
            let sys = FrictionSystem::new(
                Box::new(FirstOrderDrive::new(1.0, 1.0).unwrap()),
                Box::new(Viscous::new(0.0).unwrap()),
                Treatment::Exact,
                Input::Sine { offset: 0.0, amplitude: 0.7, omega: w, phase: 0.0 },
            );
            let x0 = sys.initial_state(&[0.0, 0.0]);
            Some((sys, x0))
        });
    assert_eq!(linear[0].settle_periods, 30, "ω 30: the transient outlasts the bound");
}

#[test]
fn coulomb_friction_has_the_describing_function_4fc_over_pi_a() {
    let (fc, a) = (0.8, 0.7);
    let opts = Options::default();
    let s = FrfSettings { settle: 1, ..settings() };
    // friction force under v = A sin ωt: output 2 = states [x], outputs [v, friction]
    let frf = frequency_response(&[1.0, 5.0], &s, &opts, 2, |w| {
        let sys = KinematicDrive::new(
            Box::new(Coulomb::new(fc, fc).unwrap()),
            Input::Sine { offset: 0.0, amplitude: a, omega: w, phase: 0.0 },
        );
        Some((sys, vec![0.0]))
    });
    for p in frf {
        let df = 4.0 * fc / (PI * a);
        assert!((p.gain / df - 1.0).abs() < 2e-3, "ω {}: {} vs {df}", p.omega, p.gain);
        assert!(p.phase.abs() < 2e-3, "in phase with the velocity");
        assert!(p.distortion > 0.3, "a square wave is far from a sine: {}", p.distortion);
    }
}

mod describing_function {
    use stiction::analyses::FrfResult;
    use stiction::Experiment;

    fn frf(e: Experiment) -> FrfResult {
        let r = e.with("output.plots", toml::Value::Array(vec![])).unwrap().run().unwrap();
        r.analysis.get::<FrfResult>().expect("an frf").clone()
    }

    fn drive() -> Experiment {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../experiments/first_order_drive_frf.toml");
        Experiment::from_file(path).unwrap()
    }

    /// Relative gain error of the prediction at each frequency.
    fn errors(r: &FrfResult) -> Vec<f64> {
        let df = &r.describing_function.as_ref().expect("a prediction").points;
        r.points.iter().zip(df).map(|(p, q)| q.gain / p.gain - 1.0).collect()
    }

    #[test]
    fn without_friction_the_prediction_is_the_simulated_linear_response() {
        let r = frf(drive().variant(Some("i_no_friction")).unwrap());
        let df = &r.describing_function.as_ref().unwrap().points;
        for (p, q) in r.points.iter().zip(df) {
            assert!((q.gain / p.gain - 1.0).abs() < 1e-4, "ω {}: {} vs {}", p.omega, q.gain, p.gain);
            assert!((q.phase - p.phase).abs() < 1e-4, "ω {}: {} vs {}", p.omega, q.phase, p.phase);
        }
        // the position of a free mass with viscous friction: the velocity's prediction / ω, −90°
        let mass = Experiment::from_toml(
            "[experiment]\nname = \"m\"\nt_end = 1.0\n[plant]\ntype = \"mass\"\nm = 2.0\n\
             [friction]\nmodel = \"viscous\"\nsigma2 = 0.5\n[input]\ntype = \"sine\"\namplitude = 1.0\nomega = 1.0\n\
             [analysis.frf]\nfrom = 0.2\nto = 5.0\nn = 4\namplitude = 1.0\noutput = \"x\"\nsettle = 40\nsettle_time = 40.0\n",
        )
        .unwrap();
        let r = frf(mass);
        let d = r.describing_function.as_ref().unwrap();
        assert_eq!((d.j, d.d, d.fc), (2.0, 0.5, 0.0));
        for (p, q) in r.points.iter().zip(&d.points) {
            let gain = 1.0 / (p.omega * (0.25 + 4.0 * p.omega * p.omega).sqrt());
            assert!((q.gain / gain - 1.0).abs() < 1e-12 && (p.gain / gain - 1.0).abs() < 1e-4, "{p:?} {q:?}");
            assert!((q.phase - p.phase).abs() < 1e-4, "{p:?} {q:?}");
        }
    }

    #[test]
    fn the_prediction_is_right_when_friction_is_small_against_the_drive_and_wrong_when_it_sticks() {
        // shipped case (ii): A = 1.5 against Fc = Fs = 1: the drive sticks in every period and the
        // harmonic balance misses the gain by more than 20 % at both ends of the range
        let shipped = frf(drive());
        let e = errors(&shipped);
        assert!(e[0] < -0.2 && e[e.len() - 1] > 0.2, "{e:?}");
        // the error falls as A/Fc grows (brief stick phases): A = 5 within 3 %, A = 20 within 0.3 %
        let e5 = errors(&frf(drive().with("analysis.frf.amplitude", 5.0).unwrap()));
        let e20 = errors(&frf(drive().with("analysis.frf.amplitude", 20.0).unwrap()));
        assert!(e5.iter().all(|x| x.abs() < 0.03), "{e5:?}");
        assert!(e20.iter().all(|x| x.abs() < 0.003), "{e20:?}");
        let max = |e: &[f64]| e.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        assert!(max(&e20) < 0.2 * max(&e5), "{} vs {}", max(&e20), max(&e5));
        // LuGre is not a relay: no prediction
        assert!(frf(drive().variant(Some("iii_lugre")).unwrap()).describing_function.is_none());
    }
}
