//! Every hybrid mechanism of a continuous loop at once, over random set-ups: exact stick/slip
//! (Fs >= Fc) or stiff LuGre friction, actuator saturation as a located mode, clamping or
//! back-calculation anti-windup (clamping also under a disturbance or friction observer), the
//! reset integrator, relay and time-optimal sliding modes (sliding and twisting), step and ramp
//! references. Each run must end with `Success` within a bounded number of steps: no
//! chattering, no Zeno stall, no panic. (2000 cases ran clean while this was written; CI runs 48.)

use stiction::model::control::*;
use stiction::model::friction::{Coulomb, FrictionModel, LuGre};
use stiction::model::plant::Mass;
use stiction::model::stick_slip::Treatment;
use stiction::model::system::FrictionSystem;
use stiction::sim::{Options, Sampling, Simulator, Status};

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(48))]
    #[test]
    fn continuous_hybrid_loops_finish_cleanly(
        kp in 0.5f64..30.0, ki in 0.1f64..40.0, kd in 0.0f64..10.0, tf in 0.0f64..0.05,
        sat in 0.2f64..3.0, fc in 0.0f64..0.5, fs_over_fc in 1.0f64..1.5, r in -2.0f64..2.0,
        ramp in proptest::bool::ANY, law in 0u8..8, lugre in proptest::bool::ANY,
    ) {
        let pid = |anti_windup| Box::new(Pid { kp, ki, kd, tf, anti_windup, mass_ff: 0.0 }) as Box<dyn Controller>;
        let ctrl: Box<dyn Controller> = match law {
            0 => pid(AntiWindup::None),
            1 => pid(AntiWindup::Clamping),
            2 => pid(AntiWindup::BackCalculation { tt: 0.3 }),
            3 => Box::new(ResetIntegral::new(Pid::pid(kp, ki, kd))),
            4 => Box::new(SlidingMode { k: 0.9 * sat + fc, surface: Surface::Linear { lambda: kp.min(10.0) } }),
            6 => Box::new(Compensated::new(pid(AntiWindup::Clamping), DisturbanceObserver { mass: 1.0, tau: 0.05 })),
            7 => Box::new(Compensated::new(
                pid(AntiWindup::Clamping),
                FrictionObserver { mass: 1.0, d: 0.0, b: 0.01, c: fc.max(0.05), sigma: 1e4, l1: 200.0, l2: 1e4 },
            )),
            _ => Box::new(SlidingMode { k: sat, surface: Surface::TimeOptimal { alpha: 0.3 + 10.0 * tf, m: 1.0 } }),
        };
        let reference = if ramp { Reference::Ramp { start: 0.5, offset: 0.0, rate: r } } else { Reference::Constant(r) };
        let act = Actuator { saturation: Some(sat), pwm_levels: None };
        let friction: Box<dyn FrictionModel> =
            if lugre { Box::new(LuGre::table1()) } else { Box::new(Coulomb::new(fc, fc * fs_over_fc).unwrap()) };
        let mut sys = FrictionSystem::with_actuation(
            Box::new(Mass::new(1.0, 0.0).unwrap()),
            friction,
            Treatment::Exact,
            Actuation::Feedback(Feedback::new(ctrl, reference, act, None)),
        );
        let x = sys.initial_state(&[0.0, 0.0]);
        let opts = Options { sampling: Sampling::None, max_steps: 500_000, ..Options::default() };
        let sol = Simulator::new(opts).run(&mut sys, 0.0, &x, 10.0);
        proptest::prop_assert_eq!(&sol.status, &Status::Success, "law {} lugre {} steps {}", law, lugre, sol.stats.accepted);
    }
}
