//! The static registry of friction models: one row per model with a one-line description and
//! a constructor for its default parameter set. `stiction models` prints this; the CLI keeps
//! no list of its own.

use super::*;

/// Static map or dynamic model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// No internal state; may be set-valued at rest.
    Static,
    /// Internal states with their own dynamics.
    Dynamic,
}

/// One registry row.
pub struct Entry {
    /// Registry name (also the `model` key in experiment files).
    pub name: &'static str,
    /// Static or dynamic.
    pub kind: Kind,
    /// One-line description with the equation.
    pub summary: &'static str,
    /// The default parameter set.
    pub default: fn() -> Box<dyn FrictionModel>,
    /// Parameter specs for `n` elements (`n` ignored by models without elements).
    pub spec: fn(usize) -> Vec<ParamSpec>,
    /// Build from a flat parameter vector for `n` elements (validated).
    pub build: fn(usize, &[f64]) -> Result<Box<dyn FrictionModel>, ParamError>,
    /// Whether the model has a variable number of elements (Maxwell-slip, GMS).
    pub has_elements: bool,
}

fn boxed<M: FrictionModel + Default + 'static>() -> Box<dyn FrictionModel> {
    Box::new(M::default())
}

/// Every friction model of the library.
pub static MODELS: &[Entry] = &[
    Entry { name: "coulomb", kind: Kind::Static, summary: "Coulomb with stiction: F = Fc sgn v, F in [-Fs, Fs] at rest", default: boxed::<Coulomb>, spec: |_| Coulomb::spec(), build: |_, p| Ok(Box::new(Coulomb::from_values(p)?)), has_elements: false },
    Entry { name: "coulomb_asymmetric", kind: Kind::Static, summary: "asymmetric Coulomb with stiction: F = fc_pos (v > 0), -fc_neg (v < 0), F in [-fs_neg, fs_pos] at rest", default: boxed::<CoulombAsymmetric>, spec: |_| CoulombAsymmetric::spec(), build: |_, p| Ok(Box::new(CoulombAsymmetric::from_values(p)?)), has_elements: false },
    Entry { name: "viscous", kind: Kind::Static, summary: "linear viscous: F = sigma2 v", default: boxed::<Viscous>, spec: |_| Viscous::spec(), build: |_, p| Ok(Box::new(Viscous::from_values(p)?)), has_elements: false },
    Entry { name: "coulomb_viscous", kind: Kind::Static, summary: "Coulomb + viscous with stiction: F = Fc sgn v + sigma2 v", default: boxed::<CoulombViscous>, spec: |_| CoulombViscous::spec(), build: |_, p| Ok(Box::new(CoulombViscous::from_values(p)?)), has_elements: false },
    Entry { name: "stribeck", kind: Kind::Static, summary: "Stribeck: F = sgn v [Fc + (Fs-Fc) exp(-(|v|/vs)^delta)] + sigma2 v (delta 2 Gaussian, 1 Tustin)", default: boxed::<Stribeck>, spec: |_| Stribeck::spec(), build: |_, p| Ok(Box::new(Stribeck::from_values(p)?)), has_elements: false },
    Entry { name: "rational", kind: Kind::Static, summary: "rational Stribeck: F = sgn v [a1 + a2/(1 + (|v|/vs)^alpha)] + sigma2 v", default: boxed::<Rational>, spec: |_| Rational::spec(), build: |_, p| Ok(Box::new(Rational::from_values(p)?)), has_elements: false },
    Entry { name: "lorentzian", kind: Kind::Static, summary: "Lorentzian Stribeck: F = sgn v [Fc + (Fs-Fc)/(1 + (v/vs)^2)] + sigma2 v", default: boxed::<Lorentzian>, spec: |_| Lorentzian::spec(), build: |_, p| Ok(Box::new(Lorentzian::from_values(p)?)), has_elements: false },
    Entry { name: "karnopp", kind: Kind::Static, summary: "Karnopp band: |v| < dv holds up to Fs, else Fc sgn v + sigma2 v (Karnopp 1985)", default: boxed::<Karnopp>, spec: |_| Karnopp::spec(), build: |_, p| Ok(Box::new(Karnopp::from_values(p)?)), has_elements: false },
    Entry { name: "dahl", kind: Kind::Dynamic, summary: "Dahl: dF/dx = sigma |1 - F/Fc sgn v|^i sgn(1 - F/Fc sgn v) (Dahl 1975)", default: boxed::<Dahl>, spec: |_| Dahl::spec(), build: |_, p| Ok(Box::new(Dahl::from_values(p)?)), has_elements: false },
    Entry { name: "lugre", kind: Kind::Dynamic, summary: "LuGre: dz/dt = v - sigma0 |v| z/g(v), F = sigma0 z + sigma1 dz/dt + sigma2 v (Table I defaults)", default: boxed::<LuGre>, spec: |_| LuGre::spec(), build: |_, p| Ok(Box::new(LuGre::from_values(p)?)), has_elements: false },
    Entry { name: "elasto_plastic", kind: Kind::Dynamic, summary: "elasto-plastic: LuGre with purely elastic presliding below z_ba (Dupont et al. 2002)", default: boxed::<ElastoPlastic>, spec: |_| ElastoPlastic::spec(), build: |_, p| Ok(Box::new(ElastoPlastic::from_values(p)?)), has_elements: false },
    Entry { name: "maxwell_slip", kind: Kind::Dynamic, summary: "Maxwell-slip: N elasto-slide elements, rate-independent hysteresis with Masing's rule", default: boxed::<MaxwellSlip>, spec: MaxwellSlip::spec, build: |n, p| Ok(Box::new(MaxwellSlip::from_values(n, p)?)), has_elements: true },
    Entry { name: "gms", kind: Kind::Dynamic, summary: "Generalized Maxwell-slip: N elements, slip dF_i/dt = sgn v C (1 - F_i/(nu_i s(v))) (Al-Bender 2005)", default: boxed::<Gms>, spec: Gms::spec, build: |n, p| Ok(Box::new(Gms::from_values(n, p)?)), has_elements: true },
];

/// Registry names, for error messages.
pub fn names() -> Vec<&'static str> {
    MODELS.iter().map(|e| e.name).collect()
}

/// Look a model up by name.
pub fn find(name: &str) -> Option<&'static Entry> {
    MODELS.iter().find(|e| e.name == name)
}

/// Human-readable listing: each model with its description and default parameters.
pub fn listing() -> String {
    let mut s = String::new();
    for e in MODELS {
        let m = (e.default)();
        let kind = match e.kind {
            Kind::Static => "static",
            Kind::Dynamic => "dynamic",
        };
        s += &format!("{:<16} [{kind}] {}\n", e.name, e.summary);
        for (p, v) in m.params().iter().zip(m.values()) {
            s += &format!("    {:<8} = {:<12} [{}] {} {}\n", p.name, v, p.unit, p.doc, p.interval());
        }
    }
    s
}
