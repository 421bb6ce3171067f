//! Parameter tables of components (plants, controllers, compensators, inputs, sampling,
//! actuators): one declaration gives the section's serde struct (unknown keys refused,
//! defaults filled), its [`ParamSpec`] table (name, unit, bounds, meaning) and the check
//! through the one [`validate`](super::params::validate). Friction models keep their own
//! tables (`FrictionModel::params`, per-element arrays).

use super::params::{validate, ParamError, ParamSpec};

/// Allowed values of a table entry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bound {
    /// Any finite number.
    Finite,
    /// `> 0`.
    Positive,
    /// `>= 0`.
    NonNegative,
    /// The open interval `(min, max)`.
    Open(f64, f64),
    /// An integer in `[min, max]`.
    Count(u64, u64),
}

impl Bound {
    /// The spec of entry `name`.
    pub fn spec(self, name: &str, unit: &'static str, doc: &'static str) -> ParamSpec {
        match self {
            Bound::Finite => ParamSpec::range(name, unit, f64::NEG_INFINITY, true, f64::INFINITY, doc),
            Bound::Positive => ParamSpec::positive(name, unit, doc),
            Bound::NonNegative => ParamSpec::non_negative(name, unit, doc),
            Bound::Open(lo, hi) => ParamSpec::range(name, unit, lo, true, hi, doc).below(hi),
            Bound::Count(lo, hi) => {
                ParamSpec { integer: true, ..ParamSpec::range(name, unit, lo as f64, false, hi as f64, doc) }
            }
        }
    }
}

/// A value of a table entry: a number, an integer, or an optional one.
pub trait TableValue {
    /// The value as a number (`NaN` when absent).
    fn number(&self) -> f64;
    /// Given (an optional entry left out is not).
    fn present(&self) -> bool {
        true
    }
}

impl TableValue for f64 {
    fn number(&self) -> f64 {
        *self
    }
}
impl TableValue for usize {
    fn number(&self) -> f64 {
        *self as f64
    }
}
impl TableValue for u32 {
    fn number(&self) -> f64 {
        f64::from(*self)
    }
}
impl<T: TableValue> TableValue for Option<T> {
    fn number(&self) -> f64 {
        self.as_ref().map_or(f64::NAN, T::number)
    }
    fn present(&self) -> bool {
        self.is_some()
    }
}

/// The default of a required entry: a file must give it.
pub const REQUIRED: f64 = f64::NAN;

/// A section whose numeric keys are a parameter table.
pub trait ParamTable {
    /// Name of the table for messages (e.g. `mass`).
    const NAME: &'static str;
    /// The entries in order.
    fn specs() -> Vec<ParamSpec>;
    /// The defaults in table order (`NaN`: required; absent optional entries `NaN` too).
    fn defaults() -> Vec<f64>;
    /// The values in table order (`NaN` for an optional entry left out).
    fn values(&self) -> Vec<f64>;
    /// Which entries are given.
    fn present(&self) -> Vec<bool>;
    /// Check every given value against its bounds; a required entry left out is `Missing`.
    fn check(&self) -> Result<(), ParamError> {
        let (specs, values, present) = (Self::specs(), self.values(), self.present());
        let required =
            Self::defaults().iter().zip(Self::optional()).map(|(d, o)| d.is_nan() && !o).collect::<Vec<_>>();
        for (k, s) in specs.iter().enumerate() {
            if required[k] && values[k].is_nan() {
                return Err(ParamError::Missing { name: s.name.clone(), unit: s.unit, doc: s.doc });
            }
        }
        let given: Vec<usize> = (0..specs.len()).filter(|&k| present[k]).collect();
        let s: Vec<ParamSpec> = given.iter().map(|&k| specs[k].clone()).collect();
        let v: Vec<f64> = given.iter().map(|&k| values[k]).collect();
        validate(Self::NAME, &s, &v)
    }
    /// Which entries are optional (may be left out).
    fn optional() -> Vec<bool>;
    /// The given entries with their specs and values.
    fn rows(&self) -> Vec<(ParamSpec, f64)>
    where
        Self: Sized,
    {
        let present = self.present();
        Self::specs()
            .into_iter()
            .zip(self.values())
            .zip(present)
            .filter(|(_, p)| *p)
            .map(|(r, _)| r)
            .collect()
    }
    /// The table with its defaults, for listings: `(spec, default)` with `None` for required
    /// or optional entries.
    fn listing_rows() -> Vec<(ParamSpec, Option<f64>)>
    where
        Self: Sized,
    {
        Self::specs()
            .into_iter()
            .zip(Self::defaults())
            .map(|(s, d)| (s, (!d.is_nan()).then_some(d)))
            .collect()
    }
}

/// One line per entry: `name = default [unit] meaning, allowed …`.
pub fn format_rows(rows: &[(ParamSpec, Option<f64>)], optional: &[bool]) -> String {
    rows.iter()
        .zip(optional)
        .map(|((s, d), opt)| {
            let d = match (d, opt) {
                (Some(v), _) => format!("{v}"),
                (None, true) => "(optional)".into(),
                (None, false) => "(required)".into(),
            };
            format!("    {:<16} = {:<12} [{}] {}, allowed {}\n", s.name, d, s.unit, s.doc, s.interval())
        })
        .collect()
}

/// Declare a parameter table: the serde struct (`deny_unknown_fields`, defaults) and its
/// [`ParamTable`] impl. Each entry: `name: type = default; bound, "unit", "meaning";` with
/// `type` `f64`, an integer, or `Option<…>` (optional); `REQUIRED` as the default of an entry
/// a file must give. Non-numeric keys (choices) follow in `choices { name: Type = default; }`.
#[macro_export]
macro_rules! param_table {
    (
        $(#[$meta:meta])*
        $vis:vis struct $name:ident ($table:literal) {
            $( $field:ident : $ty:ty = $default:expr ; $bound:expr, $unit:literal, $doc:literal; )*
        }
        $( choices { $( $(#[$cmeta:meta])* $cfield:ident : $cty:ty = $cdefault:expr ; )* } )?
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
        #[serde(deny_unknown_fields, default)]
        $vis struct $name {
            $( #[doc = concat!($doc, " [", $unit, "]")] pub $field: $ty, )*
            $( $( $(#[$cmeta])* pub $cfield: $cty, )* )?
        }
        impl Default for $name {
            #[allow(clippy::default_trait_access)]
            fn default() -> Self {
                $name { $( $field: $default, )* $( $( $cfield: $cdefault, )* )? }
            }
        }
        impl $crate::core::table::ParamTable for $name {
            const NAME: &'static str = $table;
            fn specs() -> Vec<$crate::core::ParamSpec> {
                #[allow(unused_imports)]
                use $crate::core::table::Bound::*;
                vec![$( ($bound).spec(stringify!($field), $unit, $doc), )*]
            }
            fn defaults() -> Vec<f64> {
                let d = <$name as Default>::default();
                vec![$( $crate::core::table::TableValue::number(&d.$field), )*]
            }
            fn values(&self) -> Vec<f64> {
                vec![$( $crate::core::table::TableValue::number(&self.$field), )*]
            }
            fn present(&self) -> Vec<bool> {
                vec![$( $crate::core::table::TableValue::present(&self.$field), )*]
            }
            fn optional() -> Vec<bool> {
                let d = <$name as Default>::default();
                vec![$( !$crate::core::table::TableValue::present(&d.$field), )*]
            }
        }
    };
}
