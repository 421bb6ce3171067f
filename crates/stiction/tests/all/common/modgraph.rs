//! The module graph of a crate's sources, for the architecture test: which file module names
//! an item of which other, read from the `use` trees and the `crate::`/`super::`/`self::`
//! paths in the code (comments and string literals skipped).
//!
//! Rules (ARCHITECTURE.md, "No loops"): a node is a file (`a/b.rs` and `a/b/mod.rs` are `a::b`);
//! an edge A → B is a path in A that names B or an item of B, resolved to the deepest module it
//! passes through (`crate::scenario::spec::ScenarioSpec` is an edge to `scenario::spec`); a
//! `pub use` of an item from below the module (a `mod.rs` naming its children's items) is a
//! name, followed to the module that defines it, and a `pub use` from beside or above is an
//! edge like any other import; a `mod` declaration is not an edge. Inline modules
//! (`mod tests { … }`) belong to their file, and `super` inside them counts from them.
//! Why our own reader: it is 200 lines over `use` syntax, where `cargo-modules` or `syn` would add
//! a tool or a dependency to every CI build for one test.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Module path (`["scenario", "build"]`) to the file modules it names, each with the first
/// path that names it (for the message).
pub type Graph = BTreeMap<Vec<String>, BTreeMap<Vec<String>, String>>;

/// Read every `.rs` file under `src` and build the graph.
pub fn read(src: &Path) -> Graph {
    let mut files = Vec::new();
    walk(src, src, &mut files);
    let modules: BTreeSet<Vec<String>> = files.iter().map(|(m, _)| m.clone()).collect();
    // every path of every file, made absolute; and each file's re-exports (name -> path)
    let mut uses = Vec::new();
    let mut exports: BTreeMap<Vec<String>, BTreeMap<String, Vec<String>>> = BTreeMap::new();
    for (m, text) in &files {
        let mut list = Vec::new();
        for p in paths(&strip(text)) {
            let mut here = m.clone();
            here.extend(p.inline);
            let Some(abs) = absolute(&here, &p.path) else { continue };
            match p.export {
                Some(name) => {
                    // a facade name where it re-exports from below itself (a `mod.rs` naming
                    // its children's items); a re-export from beside or above is an import too
                    if !abs.starts_with(m) {
                        list.push(abs.clone());
                    }
                    exports.entry(m.clone()).or_default().insert(name, abs);
                }
                None => list.push(abs),
            }
        }
        uses.push((m.clone(), list));
    }
    let mut g = Graph::new();
    for (m, list) in uses {
        let mut out = BTreeMap::new();
        for abs in &list {
            let t = follow(&modules, &exports, abs);
            if !t.is_empty() && t != m {
                out.entry(t).or_insert_with(|| abs.join("::"));
            }
        }
        g.insert(m, out);
    }
    g
}

/// The file module that defines what `abs` names: the deepest module it passes through, and
/// where the next segment is that module's re-export, the re-export's source instead.
fn follow(
    modules: &BTreeSet<Vec<String>>,
    exports: &BTreeMap<Vec<String>, BTreeMap<String, Vec<String>>>,
    abs: &[String],
) -> Vec<String> {
    let mut abs = abs.to_vec();
    for _ in 0..16 {
        let target = deepest(modules, &abs);
        let next = abs.get(target.len());
        match next.and_then(|n| exports.get(&target)?.get(n)) {
            Some(src) => {
                let mut a = src.clone();
                a.extend_from_slice(&abs[target.len() + 1..]);
                abs = a;
            }
            None => return target,
        }
    }
    deepest(modules, &abs)
}

fn walk(root: &Path, dir: &Path, out: &mut Vec<(Vec<String>, String)>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            walk(root, &p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            let rel = p.strip_prefix(root).unwrap().with_extension("");
            let mut m: Vec<String> = rel.iter().map(|s| s.to_string_lossy().into_owned()).collect();
            if matches!(m.last().map(String::as_str), Some("mod" | "lib" | "main")) {
                m.pop();
            }
            out.push((m, std::fs::read_to_string(&p).unwrap()));
        }
    }
}

/// The text with comments, string and char literals blanked (kept as spaces, so that
/// positions and line structure stay).
fn strip(s: &str) -> String {
    let b: Vec<char> = s.chars().collect();
    let mut out = String::with_capacity(s.len());
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        let next = b.get(i + 1).copied();
        if c == '/' && next == Some('/') {
            while i < b.len() && b[i] != '\n' {
                i += 1;
            }
        } else if c == '/' && next == Some('*') {
            let mut depth = 0;
            while i < b.len() {
                if b[i] == '/' && b.get(i + 1) == Some(&'*') {
                    depth += 1;
                    i += 2;
                } else if b[i] == '*' && b.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
            out.push(' ');
        } else if c == 'r' && (next == Some('"') || (next == Some('#') && !ident(b.get(i.wrapping_sub(1))))) {
            // raw string r"…" / r#"…"#
            let mut j = i + 1;
            let mut hashes = 0;
            while b.get(j) == Some(&'#') {
                hashes += 1;
                j += 1;
            }
            if b.get(j) != Some(&'"') || ident(b.get(i.wrapping_sub(1))) {
                out.push(c);
                i += 1;
                continue;
            }
            j += 1;
            loop {
                if j >= b.len() {
                    break;
                }
                if b[j] == '"' && (0..hashes).all(|h| b.get(j + 1 + h) == Some(&'#')) {
                    j += 1 + hashes;
                    break;
                }
                j += 1;
            }
            out.push_str("\"\"");
            i = j;
        } else if c == '"' {
            i += 1;
            while i < b.len() && b[i] != '"' {
                i += if b[i] == '\\' { 2 } else { 1 };
            }
            i += 1;
            out.push_str("\"\"");
        } else if c == '\'' {
            // a char literal ('a', '\n', '\u{..}') or a lifetime ('a)
            let close = if next == Some('\\') {
                (i + 2..b.len().min(i + 12)).find(|&j| b[j] == '\'')
            } else if b.get(i + 2) == Some(&'\'') {
                Some(i + 2)
            } else {
                None
            };
            match close {
                Some(j) => {
                    out.push_str("' '");
                    i = j + 1;
                }
                None => {
                    out.push(c);
                    i += 1;
                }
            }
        } else {
            out.push(c);
            i += 1;
        }
    }
    out
}

fn ident(c: Option<&char>) -> bool {
    c.is_some_and(|c| c.is_alphanumeric() || *c == '_')
}

/// A path in a file: the inline modules it sits in, its segments, and for a `pub use`, the
/// name it is re-exported as.
struct PathUse {
    inline: Vec<String>,
    path: Vec<String>,
    export: Option<String>,
}

/// Every path that starts with `crate`, `super`, `self` or a child module declared in the
/// file, with the inline modules it sits in: `use` trees expanded (`use crate::a::{b, c::d}`
/// gives `crate::a::b` and `crate::a::c::d`).
fn paths(code: &str) -> Vec<PathUse> {
    let toks = tokens(code);
    // child modules declared here (`mod spec;`): a path may start with one (`spec::X`)
    let children: BTreeSet<&str> =
        toks.windows(3).filter(|w| w[0] == "mod" && w[2] == ";").map(|w| w[1].as_str()).collect();
    let mut out = Vec::new();
    let mut inline: Vec<(String, usize)> = Vec::new(); // inline module and its brace depth
    let mut depth = 0usize;
    let mut i = 0;
    while i < toks.len() {
        let t = toks[i].as_str();
        match t {
            "{" => depth += 1,
            "}" => {
                depth = depth.saturating_sub(1);
                if inline.last().is_some_and(|(_, d)| *d == depth) {
                    inline.pop();
                }
            }
            "mod" if toks.get(i + 2).is_some_and(|s| s == "{") => {
                inline.push((toks[i + 1].clone(), depth));
                depth += 1;
                i += 3;
                continue;
            }
            "use" => {
                let end = (i..toks.len()).find(|&j| toks[j] == ";").unwrap_or(toks.len());
                let here: Vec<String> = inline.iter().map(|(n, _)| n.clone()).collect();
                // `pub use` / `pub(crate) use` / `pub(super) use`: a re-export
                let public = (1..=4).any(|k| {
                    i >= k
                        && toks[i - k] == "pub"
                        && toks[i - k + 1..i]
                            .iter()
                            .all(|t| matches!(t.as_str(), "(" | ")" | "crate" | "super" | "self" | "in"))
                });
                let mut trees = Vec::new();
                let tree = &toks[i + 1..end];
                let mut prefix = Vec::new();
                if tree.first().is_some_and(|s| children.contains(s.as_str())) {
                    prefix.push("self".to_string());
                }
                use_tree(tree, &mut prefix, &mut trees);
                out.extend(trees.into_iter().map(|(path, alias)| {
                    let export =
                        public.then(|| alias.unwrap_or_else(|| path.last().cloned().unwrap_or_default()));
                    PathUse { inline: here.clone(), path, export }
                }));
                i = end + 1;
                continue;
            }
            _ if toks.get(i + 1).is_some_and(|s| s == "::")
                && (matches!(t, "crate" | "super" | "self") || children.contains(t))
                && (i == 0 || toks[i - 1] != "::") =>
            {
                let mut p = if children.contains(t) {
                    vec!["self".to_string(), t.to_string()]
                } else {
                    vec![t.to_string()]
                };
                let mut j = i + 1;
                while toks.get(j).is_some_and(|s| s == "::") && toks.get(j + 1).is_some_and(|s| is_name(s)) {
                    p.push(toks[j + 1].clone());
                    j += 2;
                }
                out.push(PathUse {
                    inline: inline.iter().map(|(n, _)| n.clone()).collect(),
                    path: p,
                    export: None,
                });
                i = j;
                continue;
            }
            _ => {}
        }
        i += 1;
    }
    out
}

fn is_name(s: &str) -> bool {
    s.chars().next().is_some_and(|c| c.is_alphabetic() || c == '_')
}

/// Identifiers, `::` and single punctuation characters.
fn tokens(code: &str) -> Vec<String> {
    let c: Vec<char> = code.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < c.len() {
        if c[i].is_alphanumeric() || c[i] == '_' {
            let s = i;
            while i < c.len() && (c[i].is_alphanumeric() || c[i] == '_') {
                i += 1;
            }
            out.push(c[s..i].iter().collect());
        } else if c[i] == ':' && c.get(i + 1) == Some(&':') {
            out.push("::".into());
            i += 2;
        } else {
            if !c[i].is_whitespace() {
                out.push(c[i].to_string());
            }
            i += 1;
        }
    }
    out
}

/// Expand a use tree (the tokens between `use` and `;`) onto `prefix`: each path with its
/// alias (`as NAME`).
fn use_tree(t: &[String], prefix: &mut Vec<String>, out: &mut Vec<(Vec<String>, Option<String>)>) {
    let mut p = prefix.clone();
    let mut alias = None;
    let mut i = 0;
    while i < t.len() {
        match t[i].as_str() {
            "::" => i += 1,
            "{" => {
                // split the group at top-level commas
                let mut d = 0;
                let mut start = i + 1;
                for j in i..t.len() {
                    match t[j].as_str() {
                        "{" => d += 1,
                        "}" => {
                            d -= 1;
                            if d == 0 {
                                use_tree(&t[start..j], &mut p.clone(), out);
                                return;
                            }
                        }
                        "," if d == 1 => {
                            use_tree(&t[start..j], &mut p.clone(), out);
                            start = j + 1;
                        }
                        _ => {}
                    }
                }
                return;
            }
            "as" => {
                alias = t.get(i + 1).cloned();
                break;
            }
            "*" => break,
            s if is_name(s) => {
                p.push(s.to_string());
                i += 1;
            }
            _ => i += 1,
        }
    }
    if !p.is_empty() {
        // `use a::{self}` names `a`
        if p.last().is_some_and(|s| s == "self") {
            p.pop();
        }
        out.push((p, alias));
    }
}

/// The absolute module path of `path` seen from module `here` (None: an external crate).
fn absolute(here: &[String], path: &[String]) -> Option<Vec<String>> {
    let mut abs: Vec<String> = match path.first().map(String::as_str) {
        Some("crate") => Vec::new(),
        Some("super" | "self") => here.to_vec(),
        _ => return None,
    };
    let mut rest = path.iter();
    if path.first().is_some_and(|s| s == "crate") {
        rest.next();
    }
    for s in rest {
        match s.as_str() {
            "super" => {
                abs.pop();
            }
            "self" => {}
            _ => abs.push(s.clone()),
        }
    }
    Some(abs)
}

/// The deepest file module `abs` passes through.
fn deepest(modules: &BTreeSet<Vec<String>>, abs: &[String]) -> Vec<String> {
    (0..=abs.len()).rev().map(|n| abs[..n].to_vec()).find(|p| modules.contains(p)).unwrap_or_default()
}

/// Every cycle's strongly connected component (more than one module), by Tarjan's algorithm.
pub fn cycles(g: &Graph) -> Vec<Vec<Vec<String>>> {
    struct T<'a> {
        g: &'a Graph,
        index: BTreeMap<&'a Vec<String>, usize>,
        low: BTreeMap<&'a Vec<String>, usize>,
        stack: Vec<&'a Vec<String>>,
        on: BTreeSet<&'a Vec<String>>,
        out: Vec<Vec<Vec<String>>>,
    }
    fn visit<'a>(t: &mut T<'a>, v: &'a Vec<String>) {
        let n = t.index.len();
        t.index.insert(v, n);
        t.low.insert(v, n);
        t.stack.push(v);
        t.on.insert(v);
        for w in t.g.get(v).into_iter().flat_map(|e| e.keys()) {
            let Some((w, _)) = t.g.get_key_value(w) else { continue };
            if !t.index.contains_key(w) {
                visit(t, w);
                let l = t.low[w].min(t.low[v]);
                t.low.insert(v, l);
            } else if t.on.contains(w) {
                let l = t.index[w].min(t.low[v]);
                t.low.insert(v, l);
            }
        }
        if t.low[v] == t.index[v] {
            let mut comp = Vec::new();
            while let Some(w) = t.stack.pop() {
                t.on.remove(w);
                comp.push(w.clone());
                if w == v {
                    break;
                }
            }
            if comp.len() > 1 {
                comp.sort();
                t.out.push(comp);
            }
        }
    }
    let mut t = T {
        g,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: vec![],
        on: BTreeSet::new(),
        out: vec![],
    };
    for v in g.keys() {
        if !t.index.contains_key(v) {
            visit(&mut t, v);
        }
    }
    t.out
}
