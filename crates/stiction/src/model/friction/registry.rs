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
}

fn boxed<M: FrictionModel + Default + 'static>() -> Box<dyn FrictionModel> {
    Box::new(M::default())
}

/// Every friction model of the library.
pub static MODELS: &[Entry] = &[
    Entry { name: "coulomb", kind: Kind::Static, summary: "Coulomb with stiction: F = Fc sgn v, F in [-Fs, Fs] at rest", default: boxed::<Coulomb> },
    Entry { name: "viscous", kind: Kind::Static, summary: "linear viscous: F = sigma2 v", default: boxed::<Viscous> },
    Entry { name: "coulomb_viscous", kind: Kind::Static, summary: "Coulomb + viscous with stiction: F = Fc sgn v + sigma2 v", default: boxed::<CoulombViscous> },
    Entry { name: "stribeck", kind: Kind::Static, summary: "Stribeck: F = sgn v [Fc + (Fs-Fc) exp(-(|v|/vs)^delta)] + sigma2 v (delta 2 Gaussian, 1 Tustin)", default: boxed::<Stribeck> },
    Entry { name: "rational", kind: Kind::Static, summary: "rational Stribeck: F = sgn v [a1 + a2/(1 + (|v|/vs)^alpha)] + sigma2 v", default: boxed::<Rational> },
    Entry { name: "lorentzian", kind: Kind::Static, summary: "Lorentzian Stribeck: F = sgn v [Fc + (Fs-Fc)/(1 + (v/vs)^2)] + sigma2 v", default: boxed::<Lorentzian> },
    Entry { name: "karnopp", kind: Kind::Static, summary: "Karnopp band: |v| < dv holds up to Fs, else Fc sgn v + sigma2 v (Karnopp 1985)", default: boxed::<Karnopp> },
    Entry { name: "dahl", kind: Kind::Dynamic, summary: "Dahl: dF/dx = sigma |1 - F/Fc sgn v|^i sgn(1 - F/Fc sgn v) (Dahl 1975)", default: boxed::<Dahl> },
    Entry { name: "lugre", kind: Kind::Dynamic, summary: "LuGre: dz/dt = v - sigma0 |v| z/g(v), F = sigma0 z + sigma1 dz/dt + sigma2 v (Table I defaults)", default: boxed::<LuGre> },
    Entry { name: "elasto_plastic", kind: Kind::Dynamic, summary: "elasto-plastic: LuGre with purely elastic presliding below z_ba (Dupont et al. 2002)", default: boxed::<ElastoPlastic> },
    Entry { name: "maxwell_slip", kind: Kind::Dynamic, summary: "Maxwell-slip: N elasto-slide elements, rate-independent hysteresis with Masing's rule", default: boxed::<MaxwellSlip> },
    Entry { name: "gms", kind: Kind::Dynamic, summary: "Generalized Maxwell-slip: N elements, slip dF_i/dt = sgn v C (1 - F_i/(nu_i s(v))) (Al-Bender 2005)", default: boxed::<Gms> },
];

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
