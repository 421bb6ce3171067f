//! Failed evaluations of a fit, counted by reason: a trial point whose model cannot be run
//! (a refused parameter set, a simulation that ends in a failure status) is rejected by the
//! optimiser and counted here, so that the report says what failed and how often.

use super::lm;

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

/// Failed evaluations over every start and stage, by reason.
#[derive(Debug, Clone, Default)]
pub(super) struct Failures {
    pub count: usize,
    pub by_reason: std::collections::BTreeMap<String, usize>,
}

impl Failures {
    pub fn add(&mut self, o: &lm::Outcome) {
        self.count += o.failed_evaluations;
        for (r, n) in &o.failures {
            *self.by_reason.entry(r.clone()).or_insert(0) += n;
        }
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
