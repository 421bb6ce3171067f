//! Parameter specifications (name, unit, bounds, meaning) and their validation.
//!
//! Every model exposes its parameters as a flat `f64` vector described by a list of
//! [`ParamSpec`]; identification and sweeps work on that vector. Validation is written once
//! here ([`validate`]); models add only their cross-parameter relations (e.g. `Fs >= Fc`).

use std::fmt;

/// One scalar parameter: its name, unit, allowed interval and meaning.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamSpec {
    /// Name as used in files and error messages, e.g. `sigma0`.
    pub name: String,
    /// Unit, e.g. `N/m`.
    pub unit: &'static str,
    /// Lower bound.
    pub min: f64,
    /// Whether the lower bound itself is excluded.
    pub min_open: bool,
    /// Upper bound (`f64::INFINITY` for none).
    pub max: f64,
    /// Whether the upper bound itself is excluded.
    pub max_open: bool,
    /// One-line meaning.
    pub doc: &'static str,
    /// Only whole numbers (counts: samples, levels).
    pub integer: bool,
}

impl ParamSpec {
    /// `value >= 0` (closed at zero, no upper bound).
    pub fn non_negative(name: &str, unit: &'static str, doc: &'static str) -> Self {
        Self::range(name, unit, 0.0, false, f64::INFINITY, doc)
    }
    /// `value > 0`.
    pub fn positive(name: &str, unit: &'static str, doc: &'static str) -> Self {
        Self::range(name, unit, 0.0, true, f64::INFINITY, doc)
    }
    /// `min (<|<=) value <= max` (upper bound closed unless infinite).
    pub fn range(
        name: &str,
        unit: &'static str,
        min: f64,
        min_open: bool,
        max: f64,
        doc: &'static str,
    ) -> Self {
        ParamSpec {
            name: name.to_string(),
            unit,
            min,
            min_open,
            max,
            max_open: max.is_infinite(),
            doc,
            integer: false,
        }
    }
    /// Same spec with an open upper bound.
    pub fn below(mut self, max: f64) -> Self {
        self.max = max;
        self.max_open = true;
        self
    }
    /// Does `value` lie in the allowed interval?
    pub fn contains(&self, value: f64) -> bool {
        let lo = if self.min_open { value > self.min } else { value >= self.min };
        let hi = if self.max_open { value < self.max } else { value <= self.max };
        value.is_finite() && lo && hi && (!self.integer || value.fract() == 0.0)
    }
    /// The allowed interval in interval notation, e.g. `(0, inf)` (`integers in [0, 10]`).
    pub fn interval(&self) -> String {
        format!(
            "{}{}{}, {}{}",
            if self.integer { "integers in " } else { "" },
            if self.min_open { "(" } else { "[" },
            fmt_bound(self.min),
            fmt_bound(self.max),
            if self.max_open { ")" } else { "]" }
        )
    }
}

fn fmt_bound(v: f64) -> String {
    if v.is_infinite() {
        if v > 0.0 {
            "inf".into()
        } else {
            "-inf".into()
        }
    } else {
        format!("{v}")
    }
}

/// A refused parameter set. Every variant names the parameter, the value and the bound.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParamError {
    /// A value outside its interval (including NaN and infinities).
    #[error("parameter `{name}` = {value} is out of range: allowed {allowed} [{unit}]")]
    OutOfRange {
        /// Parameter name.
        name: String,
        /// The value given.
        value: f64,
        /// The allowed interval.
        allowed: String,
        /// Unit.
        unit: &'static str,
    },
    /// A relation between parameters fails, e.g. `fs >= fc`.
    #[error("parameter `{name}` = {value} violates `{relation}` (bound {bound})")]
    Relation {
        /// Parameter name.
        name: String,
        /// The value given.
        value: f64,
        /// The relation, e.g. `fs >= fc`.
        relation: String,
        /// The bound it violates.
        bound: f64,
    },
    /// A required parameter was not given.
    #[error("parameter `{name}` is required [{unit}] ({doc})")]
    Missing {
        /// Parameter name.
        name: String,
        /// Unit.
        unit: &'static str,
        /// Meaning.
        doc: &'static str,
    },
    /// The flat vector has the wrong length.
    #[error("{model}: expected {expected} parameters, got {got}")]
    WrongLength {
        /// Model or table.
        model: &'static str,
        /// Expected count.
        expected: usize,
        /// Count given.
        got: usize,
    },
}

/// A non-fatal remark on a parameter set, e.g. LuGre's passivity condition failing above
/// some velocity. Carried into results, never a refusal.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamWarning(pub String);

impl fmt::Display for ParamWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

/// Check a flat parameter vector against its specs: length, finiteness, bounds.
pub fn validate(model: &'static str, specs: &[ParamSpec], values: &[f64]) -> Result<(), ParamError> {
    if specs.len() != values.len() {
        return Err(ParamError::WrongLength { model, expected: specs.len(), got: values.len() });
    }
    for (s, &v) in specs.iter().zip(values) {
        if !s.contains(v) {
            return Err(ParamError::OutOfRange {
                name: s.name.clone(),
                value: v,
                allowed: s.interval(),
                unit: s.unit,
            });
        }
    }
    Ok(())
}

/// An inequality between a model's parameters, written as a ratio in a range:
/// `p[target] / Π_a p[a]^e_a ∈ [lo, hi]` — `fs >= fc` is `fs / fc ∈ [1, ∞)`, the
/// elasto-plastic `z_ba < fc/σ0` is `z_ba σ0 / fc ∈ [0, 1)`. Identification fits the ratio in
/// place of the target, so that no trial point can break the inequality (`identify::reparam`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Relation {
    /// The parameter the inequality bounds.
    pub target: &'static str,
    /// The parameters it is relative to, with their exponents.
    pub scale: &'static [(&'static str, f64)],
    /// Smallest ratio.
    pub lo: f64,
    /// Largest ratio (below 1 for a strict `< 1`).
    pub hi: f64,
    /// The inequality as users read it.
    pub text: &'static str,
}

/// `fs >= fc` as a [`Relation`].
pub const FS_GE_FC: Relation =
    Relation { target: "fs", scale: &[("fc", 1.0)], lo: 1.0, hi: f64::INFINITY, text: "fs >= fc" };

/// Require `value >= bound` for the relation named `relation` (e.g. `"fs >= fc"`).
pub fn require_ge(name: &str, value: f64, relation: &str, bound: f64) -> Result<(), ParamError> {
    if value >= bound {
        Ok(())
    } else {
        Err(ParamError::Relation { name: name.into(), value, relation: relation.into(), bound })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_nan_infinite_and_out_of_bounds_naming_the_parameter() {
        let specs = vec![ParamSpec::positive("vs", "m/s", "Stribeck velocity")];
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let e = validate("test", &specs, &[bad]).unwrap_err();
            let msg = e.to_string();
            assert!(msg.contains("`vs`") && msg.contains("(0, inf)"), "{msg}");
        }
        assert!(validate("test", &specs, &[1e-3]).is_ok());
        assert!(matches!(
            validate("test", &specs, &[1.0, 2.0]),
            Err(ParamError::WrongLength { expected: 1, got: 2, .. })
        ));
    }
}
