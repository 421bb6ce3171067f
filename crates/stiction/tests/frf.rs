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
    FrfSettings { amplitude: 0.7, settle: 30, settle_time: 0.0, measure: 4, samples_per_period: 2000 }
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
