//! A parallel sweep over a two-parameter grid (rayon): one outcome per point, a failed
//! point is a value, results in grid order whatever the thread count, and `--shard k/n`
//! slices (point `i` belongs to shard `i mod n`) that merge back into exactly the unsharded
//! result.

use rayon::prelude::*;

/// One grid axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// Parameter name.
    pub name: String,
    /// Values, in order.
    pub values: Vec<f64>,
}

impl Axis {
    /// `n` values from `from` to `to`, evenly spaced (`log = false`) or geometrically.
    pub fn new(name: &str, from: f64, to: f64, n: usize, log: bool) -> Self {
        let values = (0..n)
            .map(|k| {
                let s = if n == 1 { 0.0 } else { k as f64 / (n - 1) as f64 };
                if log {
                    from * (to / from).powf(s)
                } else {
                    from + (to - from) * s
                }
            })
            .collect();
        Axis { name: name.into(), values }
    }
}

/// A slice of a grid: shard `k` of `n` (0-based `k`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard.
    pub k: usize,
    /// Number of shards.
    pub n: usize,
}

impl Shard {
    /// Parse `k/n` with 1-based `k` as written on the command line (`1/4` … `4/4`).
    pub fn parse(s: &str) -> Result<Shard, String> {
        let err = || format!("shard `{s}`: expected k/n with 1 <= k <= n, e.g. 2/8");
        let (a, b) = s.split_once('/').ok_or_else(err)?;
        let (k, n): (usize, usize) =
            (a.trim().parse().map_err(|_| err())?, b.trim().parse().map_err(|_| err())?);
        if n == 0 || k == 0 || k > n {
            return Err(err());
        }
        Ok(Shard { k: k - 1, n })
    }
    /// Does point `i` belong to this shard?
    pub fn owns(&self, i: usize) -> bool {
        i % self.n == self.k
    }
}

/// Evaluate `f(x, y)` on every grid point (of the shard), in parallel. Point index
/// `i = iy·nx + ix`. Results come back sorted by index; `tick` is called once per point
/// (progress).
pub fn run<T: Send>(
    x: &Axis,
    y: &Axis,
    shard: Option<Shard>,
    f: impl Fn(f64, f64) -> T + Sync,
    tick: impl Fn() + Sync,
) -> Vec<(usize, T)> {
    let nx = x.values.len();
    let idx: Vec<usize> = (0..nx * y.values.len()).filter(|&i| shard.is_none_or(|s| s.owns(i))).collect();
    idx.into_par_iter()
        .map(|i| {
            let r = f(x.values[i % nx], y.values[i / nx]);
            tick();
            (i, r)
        })
        .collect()
}
