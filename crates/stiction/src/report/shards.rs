//! Shard files of charts and studies: their names, finding all of one sweep, and checking each
//! against the sweep it claims to belong to (the hash of its file and its shard number).

use super::{io, ReportError};
use crate::analysis::sweep::Shard;
use std::path::{Path, PathBuf};

/// File stem of a sweep's output: `name`, or `name.shard-k-of-n`.
pub(crate) fn stem(name: &str, shard: Option<Shard>) -> String {
    shard.map_or(name.to_string(), |s| format!("{name}.shard-{}-of-{}", s.k + 1, s.n))
}

/// The shard CSV files of sweep `name` in `out` as `(k, n, path)` (1-based `k`): all `n` of
/// them, of one count, or an error saying which are missing.
pub(crate) fn find(out: &Path, name: &str) -> Result<Vec<(usize, usize, PathBuf)>, ReportError> {
    let prefix = format!("{name}.shard-");
    let mut shards = Vec::new();
    for e in std::fs::read_dir(out).map_err(io(out))? {
        let p = e.map_err(io(out))?.path();
        let f = p.file_name().and_then(|f| f.to_str()).unwrap_or("").to_string();
        let kn =
            f.strip_prefix(&prefix).and_then(|r| r.strip_suffix(".csv")).and_then(|r| r.split_once("-of-"));
        if let Some((Ok(k), Ok(n))) = kn.map(|(k, n)| (k.parse(), n.parse())) {
            shards.push((k, n, p));
        }
    }
    let n = shards.first().map(|s| s.1).ok_or_else(|| {
        ReportError::Unsupported(format!("no shard files {prefix}*.csv in {}", out.display()))
    })?;
    if shards.iter().any(|s| s.1 != n) || shards.len() != n {
        return Err(ReportError::Unsupported(format!(
            "found {} shard files with mixed or missing counts (need {n} of {n})",
            shards.len()
        )));
    }
    Ok(shards)
}

/// The summary beside shard `csv` (`k` of `n`), refused unless it was written for the sweep
/// with `hash` (`what`: `chart`, `study`) and for that shard.
pub(crate) fn summary(
    csv: &Path,
    k: usize,
    n: usize,
    hash: &str,
    what: &str,
) -> Result<serde_json::Value, ReportError> {
    let meta = csv.with_extension("json");
    let s: serde_json::Value =
        std::fs::read_to_string(&meta).ok().and_then(|t| serde_json::from_str(&t).ok()).ok_or_else(|| {
            ReportError::Unsupported(format!("{}: shard summary missing or unreadable", meta.display()))
        })?;
    if s["hash"] != hash || s["shard"] != format!("{k}/{n}").as_str() {
        return Err(ReportError::Unsupported(format!(
            "{}: computed for another {what}, base or grid, or another shard (hash {}, shard {}; here {hash}, {k}/{n})",
            csv.display(),
            s["hash"],
            s["shard"]
        )));
    }
    Ok(s)
}
