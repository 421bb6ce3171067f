//! Failed evaluations of a fit, counted by reason: a trial point whose model cannot be run
//! (a refused parameter set, a simulation that ends in a failure status) is rejected by the
//! optimiser and counted here, so that the report says what failed and how often.

use std::collections::BTreeMap;

/// A failure's reason as a counting key: the message with every number written `#`, so that
/// "value 2.04 violates `fs >= fc` (bound 3.18)" and the same with other values count
/// together.
pub fn reason(message: &str) -> String {
    let mut out = String::with_capacity(message.len());
    let mut chars = message.chars().peekable();
    let mut prev_alnum = false;
    while let Some(c) = chars.next() {
        let starts_number =
            c.is_ascii_digit() || (c == '-' && chars.peek().is_some_and(char::is_ascii_digit));
        if starts_number && !prev_alnum {
            let mut last = c;
            while let Some(&d) = chars.peek() {
                let exponent_sign = (d == '-' || d == '+') && (last == 'e' || last == 'E');
                if d.is_ascii_digit() || d == '.' || d == 'e' || d == 'E' || exponent_sign {
                    last = d;
                    chars.next();
                } else {
                    break;
                }
            }
            out.push('#');
            prev_alnum = false;
        } else {
            prev_alnum = c.is_alphanumeric() || c == '_';
            out.push(c);
        }
    }
    out
}

/// Failed evaluations, by reason (the total is their sum).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Failures {
    /// Count per [`reason`].
    pub by_reason: BTreeMap<String, usize>,
}

impl Failures {
    /// Count one failed evaluation with its message.
    pub fn record(&mut self, message: &str) {
        *self.by_reason.entry(reason(message)).or_insert(0) += 1;
    }
    /// Add another count (a start, a stage).
    pub fn merge(&mut self, other: &Failures) {
        for (r, n) in &other.by_reason {
            *self.by_reason.entry(r.clone()).or_insert(0) += n;
        }
    }
    /// All failed evaluations.
    pub fn count(&self) -> usize {
        self.by_reason.values().sum()
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn numbers_become_one_key() {
        let a = super::reason(
            "error in `friction.fs`: value 2.0450155235160463 violates `fs >= fc` (bound 3.1e-5)",
        );
        let b = super::reason("error in `friction.fs`: value 7 violates `fs >= fc` (bound -2.5E+3)");
        assert_eq!(a, b);
        assert_eq!(a, "error in `friction.fs`: value # violates `fs >= fc` (bound #)");
        assert_eq!(super::reason("case01 ended with status max_steps"), "case01 ended with status max_steps");
    }
}
