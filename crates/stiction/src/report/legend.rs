//! What tells the runs of one file apart, for legends and summary figures: the parameters
//! whose values differ between the runs (`ω = 10 rad/s`, `rate = 5 N/s`, `friction: lugre`),
//! not the file or variant names. Run length, output and analysis settings are left out: they
//! are how a run is looked at, not what it is.

use crate::scenario::Scenario;
use std::collections::BTreeMap;

/// Sections whose values describe the drive, its input, its friction and its solver.
const SECTIONS: [&str; 11] = [
    "plant",
    "friction",
    "treatment",
    "input",
    "controller",
    "compensation",
    "reference",
    "sampling",
    "actuator",
    "initial",
    "solver",
];

/// Keys whose change replaces a whole section (its other keys then differ as a matter of course).
const KINDS: [&str; 3] = ["type", "model", "method"];

/// A leaf value of a run's spec.
#[derive(Debug, Clone, PartialEq)]
enum Leaf {
    Num(f64),
    Text(String),
}

fn flatten(prefix: &str, v: &serde_json::Value, out: &mut BTreeMap<String, Leaf>) {
    match v {
        serde_json::Value::Object(m) => {
            for (k, x) in m {
                flatten(&format!("{prefix}.{k}"), x, out);
            }
        }
        serde_json::Value::Number(n) => {
            out.insert(prefix.to_string(), Leaf::Num(n.as_f64().unwrap_or(f64::NAN)));
        }
        serde_json::Value::Null => {}
        other => {
            out.insert(prefix.to_string(), Leaf::Text(other.to_string().trim_matches('"').to_string()));
        }
    }
}

fn leaves(sc: &Scenario) -> BTreeMap<String, Leaf> {
    let mut out = BTreeMap::new();
    if let Ok(serde_json::Value::Object(spec)) = serde_json::to_value(&sc.spec) {
        for s in SECTIONS {
            if let Some(v) = spec.get(s) {
                flatten(s, v, &mut out);
            }
        }
    }
    // the friction model's resolved parameters (defaults included)
    for (name, value, _) in &sc.friction_params {
        out.insert(format!("friction.{name}"), Leaf::Num(*value));
    }
    out.insert("friction.model".into(), Leaf::Text(sc.friction_name.clone()));
    out
}

/// One parameter that differs between runs: path, unit, and each run's value (`None` where
/// a run has no such key).
#[derive(Debug, Clone)]
pub struct Varying {
    /// Path, e.g. `input.rate`.
    pub path: String,
    /// Unit (`-` or empty when it has none).
    pub unit: String,
    /// Numeric values per run (`None`: not a number or absent in that run).
    pub values: Vec<Option<f64>>,
    texts: Vec<Option<String>>,
}

fn unit_of(sc: &Scenario, path: &str) -> String {
    if let Some(name) = path.strip_prefix("friction.") {
        if let Some((_, _, u)) = sc.friction_params.iter().find(|(n, _, _)| n == name) {
            return u.to_string();
        }
    }
    let unit = crate::scenario::tables::parameters(&sc.spec)
        .into_iter()
        .find(|p| p.path == path)
        .map_or_else(String::new, |p| p.spec.unit.to_string());
    // signal tables write `u` for the signal's own unit: the input's (a force or torque, a
    // voltage, the velocity of a kinematic drive) or the reference's (a position)
    use crate::core::units::unit_of as column_unit;
    let signal = if path.starts_with("reference.") {
        column_unit("r", sc.units)
    } else if matches!(sc.spec.plant, crate::scenario::spec::PlantSpec::Kinematic {}) {
        column_unit("v", sc.units)
    } else {
        column_unit("u", sc.units)
    };
    unit.split_inclusive(['/', '*', '^'])
        .map(|part| {
            let (name, sep) = part.split_at(part.trim_end_matches(['/', '*', '^']).len());
            if name == "u" && (path.starts_with("input.") || path.starts_with("reference.")) {
                format!("{signal}{sep}")
            } else {
                part.to_string()
            }
        })
        .collect()
}

/// The parameters that differ between the runs, in path order; a changed `type`, `model`
/// or `method` stands for its whole section.
pub fn varying(runs: &[&Scenario]) -> Vec<Varying> {
    if runs.len() < 2 {
        return Vec::new();
    }
    let all: Vec<BTreeMap<String, Leaf>> = runs.iter().map(|s| leaves(s)).collect();
    let mut keys: Vec<&String> = all.iter().flat_map(|m| m.keys()).collect();
    keys.sort();
    keys.dedup();
    let differs = |k: &str| {
        let first = all[0].get(k);
        all.iter().any(|m| m.get(k) != first)
    };
    let replaced: Vec<String> = keys
        .iter()
        .filter(|k| KINDS.iter().any(|kind| k.ends_with(&format!(".{kind}"))) && differs(k))
        .map(|k| k.rsplit_once('.').map_or(String::new(), |(s, _)| format!("{s}.")))
        .collect();
    keys.into_iter()
        .filter(|k| differs(k))
        .filter(|k| {
            let own_kind = KINDS.iter().any(|kind| k.ends_with(&format!(".{kind}")));
            own_kind || !replaced.iter().any(|s| k.starts_with(s.as_str()))
        })
        .map(|k| Varying {
            path: k.clone(),
            unit: unit_of(runs[0], k),
            values: all
                .iter()
                .map(|m| if let Some(Leaf::Num(v)) = m.get(k) { Some(*v) } else { None })
                .collect(),
            texts: all
                .iter()
                .map(|m| if let Some(Leaf::Text(t)) = m.get(k) { Some(t.clone()) } else { None })
                .collect(),
        })
        .collect()
}

/// The usual symbol of a parameter name (`omega` → `ω`, `fc` → `Fc`).
pub fn symbol(name: &str) -> String {
    const GREEK: [(&str, &str); 12] = [
        ("omega", "ω"),
        ("sigma", "σ"),
        ("alpha", "α"),
        ("beta", "β"),
        ("lambda", "λ"),
        ("tau", "τ"),
        ("zeta", "ζ"),
        ("delta", "δ"),
        ("theta", "θ"),
        ("mu", "μ"),
        ("fc", "Fc"),
        ("fs", "Fs"),
    ];
    for (word, sym) in GREEK {
        if let Some(rest) = name.strip_prefix(word) {
            if rest.is_empty() || rest.chars().all(|c| c.is_ascii_digit()) {
                return format!("{sym}{rest}");
            }
        }
    }
    name.to_string()
}

fn item(v: &Varying, run: usize) -> Option<String> {
    let (section, key) = v.path.rsplit_once('.').unwrap_or(("", v.path.as_str()));
    if KINDS.contains(&key) {
        return v.texts[run].as_ref().map(|t| format!("{section}: {t}"));
    }
    let name = symbol(key);
    match (v.values[run], &v.texts[run]) {
        (Some(x), _) => {
            let unit =
                if v.unit.is_empty() || v.unit == "-" { String::new() } else { format!(" {}", v.unit) };
            Some(format!("{name} = {x}{unit}"))
        }
        (None, Some(t)) => Some(format!("{name} = {t}")),
        (None, None) => None,
    }
}

/// A legend label per run naming what differs (at most three items; the run labels where
/// nothing differs).
pub fn labels(runs: &[&Scenario]) -> Vec<String> {
    let vary = varying(runs);
    runs.iter()
        .enumerate()
        .map(|(r, sc)| {
            let items: Vec<String> = vary.iter().filter_map(|v| item(v, r)).collect();
            if items.is_empty() {
                sc.label.clone()
            } else if items.len() > 3 {
                format!("{}, …", items[..3].join(", "))
            } else {
                items.join(", ")
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scenarios(text: &str) -> Vec<Scenario> {
        crate::scenario::parse(text).unwrap()
    }

    const BASE: &str = r#"
[experiment]
name = "legend"
t_end = 1.0
[plant]
type = "mass"
m = 1.0
[friction]
model = "coulomb"
fc = 1.0
[input]
type = "sine"
amplitude = 2.0
omega = 10.0
"#;

    #[test]
    fn legends_name_the_parameter_that_varies_with_its_unit() {
        let text = format!(
            "{BASE}\n[[variant]]\nname = \"w25\"\nexperiment = {{ t_end = 0.5 }}\ninput = {{ omega = 25.0 }}\n"
        );
        let s = scenarios(&text);
        let refs: Vec<&Scenario> = s.iter().collect();
        // the run length differs too, but it is not what the curves are about
        assert_eq!(labels(&refs), vec!["ω = 10 rad/s", "ω = 25 rad/s"]);
        let v = varying(&refs);
        assert_eq!(v.len(), 1);
        assert_eq!(v[0].values, vec![Some(10.0), Some(25.0)]);
    }

    #[test]
    fn a_changed_model_stands_for_its_parameters() {
        let text = format!("{BASE}\n[[variant]]\nname = \"lu\"\nfriction = {{ model = \"lugre\" }}\n");
        let s = scenarios(&text);
        let refs: Vec<&Scenario> = s.iter().collect();
        let l = labels(&refs);
        assert_eq!(l[0], "friction: coulomb");
        assert_eq!(l[1], "friction: lugre");
    }

    #[test]
    fn symbols_are_the_usual_ones() {
        assert_eq!(symbol("sigma0"), "σ0");
        assert_eq!(symbol("omega"), "ω");
        assert_eq!(symbol("fs"), "Fs");
        assert_eq!(symbol("fsx"), "fsx");
        assert_eq!(symbol("rate"), "rate");
    }

    #[test]
    fn signal_units_are_the_signals_own() {
        let text = format!("{BASE}\n[[variant]]\nname = \"a3\"\ninput = {{ amplitude = 3.0 }}\n");
        let s = scenarios(&text);
        assert_eq!(unit_of(&s[0], "input.amplitude"), "N");
        let ramp =
            BASE.replace("type = \"sine\"\namplitude = 2.0\nomega = 10.0", "type = \"ramp\"\nrate = 2.0");
        assert_eq!(unit_of(&scenarios(&ramp)[0], "input.rate"), "N/s");
    }
}
