//! Errors in experiment files: the field path, the line, the offending value and what is
//! allowed, with a "did you mean" for misspelt names.

use crate::core::ParamError;
use std::fmt;

/// A refused experiment file.
#[derive(Debug, Clone, PartialEq)]
pub struct SpecError {
    /// Field path, e.g. `friction.sigma0` (empty for whole-file errors).
    pub path: String,
    /// 1-based line in the file, where known.
    pub line: Option<usize>,
    /// What is wrong and what is allowed.
    pub message: String,
}

impl SpecError {
    /// An error at `path` with a message.
    pub fn at(path: impl Into<String>, message: impl Into<String>) -> Self {
        SpecError { path: path.into(), line: None, message: message.into() }
    }
    /// Attach the line of `path` in `src` (best effort), unless already known.
    pub fn locate(mut self, src: Option<&str>) -> Self {
        if self.line.is_none() {
            if let Some(src) = src {
                self.line = line_of(src, &self.path);
            }
        }
        self
    }
}

impl fmt::Display for SpecError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.path.is_empty(), self.line) {
            (true, _) => write!(f, "{}", self.message),
            (false, Some(l)) => write!(f, "error in `{}` (line {l}): {}", self.path, self.message),
            (false, None) => write!(f, "error in `{}`: {}", self.path, self.message),
        }
    }
}

impl std::error::Error for SpecError {}

/// 1-based line of the dotted `path` (`section.key`) in `src`: the key's line inside its
/// `[section]`, or the section header when the key is not written. Best effort for the
/// usual one-key-per-line layout.
pub fn line_of(src: &str, path: &str) -> Option<usize> {
    let (section, key) = match path.rsplit_once('.') {
        Some((s, k)) => (s, k),
        None => ("", path),
    };
    let mut current = String::new();
    let mut header = None;
    for (i, raw) in src.lines().enumerate() {
        let line = raw.trim();
        if line.starts_with('[') {
            current = line.trim_matches(|c| c == '[' || c == ']').trim().to_string();
            if current == section && header.is_none() {
                header = Some(i + 1);
            }
            continue;
        }
        if current == section {
            if let Some(rest) = line.strip_prefix(key) {
                if rest.trim_start().starts_with('=') {
                    return Some(i + 1);
                }
            }
        }
    }
    header
}

/// The dotted path `section.key` of the key written on 1-based `line` of `src`, if that
/// line holds a `key = value` pair (used to name the field of a TOML type error).
pub fn path_at_line(src: &str, line: usize) -> Option<String> {
    let mut section = String::new();
    for (i, raw) in src.lines().enumerate() {
        let l = raw.trim();
        if l.starts_with('[') {
            section = l.trim_matches(|c| c == '[' || c == ']').trim().to_string();
        }
        if i + 1 == line {
            let (key, _) = l.split_once('=')?;
            let key = key.trim();
            if key.is_empty() || key.starts_with('#') || key.starts_with('[') {
                return None;
            }
            return Some(if section.is_empty() { key.to_string() } else { format!("{section}.{key}") });
        }
    }
    None
}

/// Levenshtein distance (for suggestions).
fn distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + usize::from(ca != *cb)).min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// The closest candidate to `word`, if it is close enough to be a plausible misspelling.
pub fn suggest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let limit = (word.chars().count() / 3).max(2);
    candidates.into_iter().map(|c| (distance(word, c), c)).filter(|(d, _)| *d <= limit).min().map(|(_, c)| c)
}

/// ` (did you mean `x`?)` or nothing.
pub fn did_you_mean<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> String {
    suggest(word, candidates).map(|s| format!("; did you mean `{s}`?")).unwrap_or_default()
}

/// The message of a TOML parse error of `src`: with a suggestion for a misspelt field
/// ([`with_suggestion`]) and, for a key or table defined twice, the key's name and the line
/// of its first definition (the parser says only "duplicate key").
pub fn toml_message(src: &str, e: &toml::de::Error) -> String {
    let message = with_suggestion(e.message());
    let Some(span) = e.span() else { return message };
    if !message.starts_with("duplicate key") || message.contains('`') {
        return message;
    }
    let Some(key) = src.get(span.clone()).map(str::trim).filter(|k| !k.is_empty()) else {
        return message;
    };
    let line_start = src[..span.start].rfind('\n').map_or(0, |p| p + 1);
    let line = src[line_start..].lines().next().unwrap_or("").trim();
    if line.starts_with('[') {
        let header = line.split('#').next().unwrap_or(line).trim();
        let first =
            src[..line_start].lines().position(|l| l.split('#').next().unwrap_or("").trim() == header);
        let at = first.map(|i| format!(" (first at line {})", i + 1)).unwrap_or_default();
        format!("duplicate table `{header}`{at}: each table may appear once; put all its keys in one")
    } else {
        format!("duplicate key `{key}`: it is set twice in the same table; keep one")
    }
}

/// Add a suggestion to serde's "unknown field/variant `x`, expected one of `a`, `b`" messages.
pub fn with_suggestion(message: &str) -> String {
    // serde's words for a friction parameter that is neither a number nor an array
    if message.contains("did not match any variant of untagged enum ParamValue") {
        return "expected a number or an array of numbers (one per element)".to_string();
    }
    for marker in ["unknown field `", "unknown variant `"] {
        if let Some(p) = message.find(marker) {
            let rest = &message[p + marker.len()..];
            let Some(end) = rest.find('`') else { continue };
            let word = &rest[..end];
            let expected: Vec<&str> = rest[end..].split('`').skip(2).step_by(2).collect();
            let hint = did_you_mean(word, expected);
            if !hint.is_empty() {
                let msg = message.trim_end();
                return format!("{msg}{hint}");
            }
        }
    }
    message.to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn duplicates_name_the_key_and_the_first_table() {
        let src = "[plant]\nm = 1\n[friction]\n[plant]\nm = 2\n";
        let e = src.parse::<toml::Table>().unwrap_err();
        let m = toml_message(src, &e);
        assert!(m.contains("`[plant]`") && m.contains("first at line 1"), "{m}");
        let src = "[plant]\nm = 1\nm = 2\n";
        let e = src.parse::<toml::Table>().unwrap_err();
        assert!(toml_message(src, &e).starts_with("duplicate key `m`"), "{}", toml_message(src, &e));
    }

    #[test]
    fn suggestions_and_lines() {
        assert_eq!(suggest("sigm0", ["sigma0", "sigma1", "fc"]), Some("sigma0"));
        assert_eq!(suggest("zzz", ["sigma0"]), None);
        let src = "[a]\nx = 1\n[friction]\nmodel = \"lugre\"\n  sigma0 = 3\n";
        assert_eq!(line_of(src, "friction.sigma0"), Some(5));
        assert_eq!(line_of(src, "friction.fs"), Some(3));
        assert_eq!(path_at_line(src, 5).as_deref(), Some("friction.sigma0"));
        assert_eq!(path_at_line(src, 3), None);
        let m = with_suggestion("unknown field `sigm0`, expected one of `sigma0`, `fc`");
        assert!(m.ends_with("did you mean `sigma0`?"), "{m}");
    }
}

/// A name that becomes a file stem (experiment, variant, chart, study): refused unless it is
/// a plain stem — no path separators, no `..`, no leading dot, no control characters, not
/// empty, at most 200 characters — so no file is written outside the output folder.
pub fn check_stem(path: &str, name: &str) -> Result<(), SpecError> {
    let bad = name.is_empty()
        || name.len() > 200
        || name.starts_with('.')
        || name.contains(['/', '\\', ':'])
        || name.contains("..")
        || name.chars().any(char::is_control);
    if bad {
        return Err(SpecError::at(
            path,
            format!(
                "`{}` is not a plain file name: use letters, digits, `_`, `-` (no separators, `..`, leading dot or control characters)",
                name.escape_debug()
            ),
        ));
    }
    Ok(())
}

/// A parameter error under `[prefix]`, as a spec error naming `prefix.name`.
pub(crate) fn param_err(prefix: &str, e: ParamError) -> SpecError {
    let (name, msg) = match &e {
        ParamError::OutOfRange { name, value, allowed, unit } => {
            (name.clone(), format!("value {value} is out of range: allowed {allowed} [{unit}]"))
        }
        ParamError::Relation { name, value, relation, bound } => {
            (name.clone(), format!("value {value} violates `{relation}` (bound {bound})"))
        }
        ParamError::Missing { name, unit, doc } => {
            (name.clone(), format!("missing: required [{unit}] ({doc})"))
        }
        ParamError::WrongLength { .. } => (String::new(), e.to_string()),
    };
    let name = name.strip_prefix(&format!("{prefix}.")).unwrap_or(&name).to_string();
    let path = if name.is_empty() { prefix.to_string() } else { format!("{prefix}.{name}") };
    SpecError::at(path, msg)
}

/// The 1-based line of byte `byte` of `src` (TOML errors give byte spans).
pub(crate) fn byte_to_line(src: &str, byte: usize) -> usize {
    src[..byte.min(src.len())].matches('\n').count() + 1
}
