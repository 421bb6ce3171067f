//! Variants: each `[[variant]]` overrides sections of the base document before parsing.
//!
//! Rule: a variant's section is merged key by key into the base section — unless it changes
//! the section's kind (`model` of `[friction]`, `type` of a tagged section), in which case
//! it replaces the section whole (the old model's parameters would not fit the new one).

use toml::{Table, Value};

/// The base document with `variant`'s sections applied; the `variant` list itself removed.
pub fn apply(base: &Table, variant: &Table) -> Table {
    let mut doc = base.clone();
    doc.remove("variant");
    for (section, value) in variant {
        if section == "name" {
            continue;
        }
        match (doc.get_mut(section), value) {
            (Some(Value::Table(b)), Value::Table(v)) => {
                let kind_changes =
                    ["model", "type"].iter().any(|k| v.get(*k).is_some_and(|nv| b.get(*k) != Some(nv)));
                if kind_changes {
                    *b = v.clone();
                } else {
                    for (k, nv) in v {
                        b.insert(k.clone(), nv.clone());
                    }
                }
            }
            _ => {
                doc.insert(section.clone(), value.clone());
            }
        }
    }
    doc
}
