//! The plant and friction law of a [`super::FrictionSystem`], held as concrete types where
//! they are one of the pairs that dominate run time, else boxed.
//!
//! Why: a stiff run is a chain of dependent right-hand sides (each Rosenbrock stage needs the
//! last), and through `dyn Plant` / `dyn FrictionModel` every one of them passed the contact,
//! the friction force and the rates through memory between calls that could not be inlined.
//! With the parts as concrete types the hot bodies (`rhs`, the analytic Jacobian and time
//! derivative) are monomorphised for them and the parts' code is inlined into them. Measured
//! (medians, same machine, bit for bit the same results — `tests/all/system_parts.rs`): the LuGre
//! rig at Rodas5P/rtol 5e-9 607 → 579 µs (0.95×), `reset_integral_vs_pid` 0.97×,
//! `lugre_pid_hunting` 0.96× end to end. (A hand-written system with none of the
//! `FrictionSystem` branches ran the rig in 0.88×: the rest is the actuation and mode logic.)
//! The pairs are those of the stiff shipped runs: a mass or the stick-slip rig with LuGre.
//! Everything else is boxed and runs through the same bodies with `P = dyn Plant`,
//! `F = dyn FrictionModel`.

use crate::model::friction::{FrictionModel, LuGre};
use crate::model::plant::{Mass, Plant, StickSlipRig};

/// Plant and friction law (see the module docs).
#[derive(Debug, Clone)]
pub(super) enum Parts {
    /// A mass (with optional spring) on LuGre friction.
    MassLuGre(Mass, LuGre),
    /// The LuGre paper's stick-slip rig.
    RigLuGre(StickSlipRig, LuGre),
    /// Any other pair.
    Boxed(Box<dyn Plant>, Box<dyn FrictionModel>),
}

impl Parts {
    /// The concrete pair where the boxes hold one, else the boxes.
    pub(super) fn new(plant: Box<dyn Plant>, friction: Box<dyn FrictionModel>) -> Self {
        // through the trait objects (`as_ref`): on the boxes themselves the blanket `AsAny`
        // would answer for `Box<dyn …>`, and no downcast would ever match
        let (p, f) = (plant.as_ref().as_any(), friction.as_ref().as_any());
        if let Some(l) = f.downcast_ref::<LuGre>() {
            if let Some(m) = p.downcast_ref::<Mass>() {
                return Parts::MassLuGre(m.clone(), l.clone());
            }
            if let Some(r) = p.downcast_ref::<StickSlipRig>() {
                return Parts::RigLuGre(r.clone(), l.clone());
            }
        }
        Parts::Boxed(plant, friction)
    }

    /// The plant, for the paths that are not hot.
    pub(super) fn plant(&self) -> &dyn Plant {
        match self {
            Parts::MassLuGre(p, _) => p,
            Parts::RigLuGre(p, _) => p,
            Parts::Boxed(p, _) => p.as_ref(),
        }
    }

    /// The friction law, for the paths that are not hot.
    pub(super) fn friction(&self) -> &dyn FrictionModel {
        match self {
            Parts::MassLuGre(_, f) | Parts::RigLuGre(_, f) => f,
            Parts::Boxed(_, f) => f.as_ref(),
        }
    }
}

/// `with_parts!(parts, |p, f| body)`: `body` with `p`, `f` bound to the concrete plant and
/// friction law of each arm (one monomorphised copy per pair, the boxed pair through `dyn`).
macro_rules! with_parts {
    ($parts:expr, |$p:ident, $f:ident| $body:expr) => {
        match $parts {
            $crate::model::system::parts::Parts::MassLuGre($p, $f) => $body,
            $crate::model::system::parts::Parts::RigLuGre($p, $f) => $body,
            $crate::model::system::parts::Parts::Boxed($p, $f) => {
                let ($p, $f) = ($p.as_ref(), $f.as_ref());
                $body
            }
        }
    };
}
pub(super) use with_parts;

#[cfg(test)]
mod tests {
    use super::Parts;
    use crate::model::friction::{Coulomb, LuGre};
    use crate::model::plant::{FirstOrderDrive, Mass, StickSlipRig};

    #[test]
    fn the_common_pairs_are_recognised_and_the_rest_stays_boxed() {
        let mass = || Box::new(Mass::new(2.0, 0.5).unwrap());
        let lugre = || Box::new(LuGre { sigma0: 2e5, ..LuGre::table1() });
        match Parts::new(mass(), lugre()) {
            Parts::MassLuGre(m, l) => assert_eq!((m.m, m.k, l.sigma0), (2.0, 0.5, 2e5)),
            other => panic!("mass + LuGre: {other:?}"),
        }
        assert!(matches!(Parts::new(Box::new(StickSlipRig::paper()), lugre()), Parts::RigLuGre(..)));
        assert!(matches!(Parts::new(mass(), Box::new(Coulomb::new(1.0, 1.2).unwrap())), Parts::Boxed(..)));
        let drive = Box::new(FirstOrderDrive::new(1.0, 0.1).unwrap());
        assert!(matches!(Parts::new(drive, lugre()), Parts::Boxed(..)));
    }
}
