//! Friction models behind one trait, one model per file.
//!
//! Convention: `F` opposes the relative velocity `v` (`m ẍ = u − F`); maps are odd in `v`
//! and dissipative (`F·v ≥ 0`) in steady sliding.

/// The two trait methods every model writes the same way (`with_values`, `clone_box`).
macro_rules! plumbing {
    () => {
        fn with_values(
            &self,
            values: &[f64],
        ) -> Result<Box<dyn $crate::model::friction::FrictionModel>, $crate::core::ParamError> {
            Ok(Box::new(Self::from_values(values)?))
        }
        fn clone_box(&self) -> Box<dyn $crate::model::friction::FrictionModel> {
            Box::new(self.clone())
        }
    };
}
pub(crate) use plumbing;

mod coulomb;
mod coulomb_asymmetric;
mod coulomb_viscous;
mod dahl;
mod elasto_plastic;
mod gms;
pub(crate) mod karnopp;
mod lorentzian;
mod lugre;
mod maxwell_slip;
pub mod partials;
mod rational;
pub mod registry;
mod shapes;
mod slip_elements;
mod stribeck;
mod viscous;

pub use coulomb::Coulomb;
pub use coulomb_asymmetric::CoulombAsymmetric;
pub use coulomb_viscous::CoulombViscous;
pub use dahl::Dahl;
pub use elasto_plastic::ElastoPlastic;
pub use gms::Gms;
pub use karnopp::Karnopp;
pub use lorentzian::Lorentzian;
pub use lugre::LuGre;
pub use maxwell_slip::MaxwellSlip;
pub use rational::Rational;
pub use stribeck::Stribeck;
pub use viscous::Viscous;

pub use crate::core::params::{ParamError, ParamSpec, ParamWarning};

/// Kinematics and loading of one contact, as the friction model sees it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Contact {
    /// Relative position `x` [m or rad].
    pub x: f64,
    /// Relative velocity `v = ẋ` [m/s or rad/s].
    pub v: f64,
    /// Applied (non-friction) force at the contact [N or N·m]: the force friction would
    /// have to balance to hold the contact at rest. Used by Karnopp-type laws only.
    pub f_app: f64,
}

impl Contact {
    /// A contact moving at velocity `v` with no applied-force information.
    pub fn moving(x: f64, v: f64) -> Self {
        Contact { x, v, f_app: 0.0 }
    }
}

/// A friction law: a static map (no internal state) or a dynamic model with internal states.
///
/// Set-valued maps (Coulomb-type with `Fs >= Fc`) report their break-away bound through
/// [`FrictionModel::static_limit`]; the simulator's mode machine then holds a true stick and
/// takes the stuck force from the force balance. Their `force` at `v = 0` returns the
/// single-valued `sgn(0) = 0` value, which only a naive treatment uses.
pub trait FrictionModel: super::AsAny + Send + Sync + std::fmt::Debug {
    /// Registry name, e.g. `"lugre"`.
    fn name(&self) -> &'static str;

    /// Number of internal states (0 for maps, 1 for Dahl/LuGre, 2N for GMS).
    fn n_states(&self) -> usize {
        0
    }

    /// Names of the internal states, e.g. `["z"]`.
    fn state_names(&self) -> Vec<String> {
        Vec::new()
    }

    /// Friction force [N] from the contact and the internal states `z`.
    fn force(&self, c: &Contact, z: &[f64]) -> f64;

    /// Internal-state derivatives `dz/dt` (nothing for maps).
    fn derivatives(&self, _c: &Contact, _z: &[f64], _dz: &mut [f64]) {}

    /// Force and internal-state derivatives in one call (the simulator's hot path); models
    /// override it to share work between the two (LuGre evaluates `g(v)` once).
    fn force_and_derivatives(&self, c: &Contact, z: &[f64], dz: &mut [f64]) -> f64 {
        self.derivatives(c, z, dz);
        self.force(c, z)
    }

    /// Analytic partial derivatives of the force and the internal-state rates with respect to
    /// the contact position, the velocity and the internal states, written into `p` in the
    /// layout of [`partials`] (`(1 + nz) × (2 + nz)`, rows `[F, ż…]`, columns `[x, v, z…]`).
    /// Returns `false` (the default) where the model has no analytic form; the simulator then
    /// differences the whole system. Where `|v|` or `sgn v` has a kink (`v = 0`) the value is
    /// the one `sgn(0) = 0` gives.
    fn partials(&self, _c: &Contact, _z: &[f64], _p: &mut [f64]) -> bool {
        false
    }

    /// Steady-state (constant-velocity sliding) friction force `F_ss(v)` [N].
    fn steady_force(&self, v: f64) -> f64;

    /// Break-away bound `Fs` [N] of a set-valued map: at `v = 0` the force may take any value
    /// in `[-Fs, Fs]`. `None` for laws that are single-valued at rest.
    fn static_limit(&self) -> Option<f64> {
        None
    }

    /// The static bounds `(Fs⁻, Fs⁺)` of a set-valued map, `F ∈ [−Fs⁻, Fs⁺]` at rest: the
    /// symmetric `(Fs, Fs)` unless the law's levels differ by direction (asymmetric Coulomb).
    fn static_bounds(&self) -> Option<(f64, f64)> {
        self.static_limit().map(|f| (f, f))
    }

    /// Energy [J] held in the internal states `z` (the bristles' `½ σ0 z²`, the elements'
    /// `Σ ½ k_i z_i²`), so that the friction work splits into what is stored and what is
    /// dissipated. `Some(0)` for memoryless laws; `None` where the model has no such potential
    /// (Dahl: its state is the force, with no spring behind it).
    fn stored_energy(&self, _z: &[f64]) -> Option<f64> {
        (self.n_states() == 0).then_some(0.0)
    }

    /// Parameter specifications, in the order of [`FrictionModel::values`].
    fn params(&self) -> Vec<ParamSpec>;

    /// The flat parameter vector.
    fn values(&self) -> Vec<f64>;

    /// A model of the same kind built from a flat parameter vector (validated).
    fn with_values(&self, values: &[f64]) -> Result<Box<dyn FrictionModel>, ParamError>;

    /// Whether `force` reads `Contact::f_app` (Karnopp-type laws); the system skips computing
    /// the applied force otherwise.
    fn needs_applied_force(&self) -> bool {
        false
    }

    /// The inequalities between parameters that [`FrictionModel::with_values`] enforces
    /// (e.g. `fs >= fc`), as ratios a fit can optimise in their place.
    fn relations(&self) -> Vec<crate::core::params::Relation> {
        Vec::new()
    }

    /// Non-fatal remarks on the parameter set (e.g. LuGre passivity).
    fn warnings(&self) -> Vec<ParamWarning> {
        Vec::new()
    }

    /// Number of internal switching functions (element stick/slip in Maxwell-slip and GMS).
    fn n_switches(&self) -> usize {
        0
    }

    /// Internal guard functions: `> 0` while each internal mode holds.
    fn switches(&self, _c: &Contact, _z: &[f64], _g: &mut [f64]) {}

    /// Internal guard `index` crossed zero: update the internal mode flags held in `z`.
    fn on_switch(&self, _index: usize, _c: &Contact, _z: &mut [f64]) {}

    /// Settle internal mode flags for the start state (called once before integration).
    fn init_modes(&self, _c: &Contact, _z: &mut [f64]) {}

    /// Boxed clone.
    fn clone_box(&self) -> Box<dyn FrictionModel>;
}

impl Clone for Box<dyn FrictionModel> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}

/// `sgn(v)` with `sgn(0) = 0`.
#[inline]
pub fn sgn(v: f64) -> f64 {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    }
}
