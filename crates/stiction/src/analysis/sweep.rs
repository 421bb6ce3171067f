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
    let mut all = Vec::new();
    let done: Result<(), std::convert::Infallible> = run_chunked(x, y, shard, f, tick, CHUNK, |c| {
        all.extend(c);
        Ok(())
    });
    let Ok(()) = done;
    all
}

/// Points evaluated in parallel per chunk of [`run_chunked`]: enough to keep every core busy,
/// few enough that a chunk's results are small (a 10^7-point chart streams in ~160 chunks).
pub const CHUNK: usize = 1 << 16;

/// [`run`] in chunks of `chunk` points, in index order: `sink` gets each chunk's results
/// (sorted by index) before the next chunk is evaluated, so memory stays bounded by a chunk
/// however large the grid; the first error of `sink` stops the sweep.
pub fn run_chunked<T: Send, E>(
    x: &Axis,
    y: &Axis,
    shard: Option<Shard>,
    f: impl Fn(f64, f64) -> T + Sync,
    tick: impl Fn() + Sync,
    chunk: usize,
    mut sink: impl FnMut(Vec<(usize, T)>) -> Result<(), E>,
) -> Result<(), E> {
    let nx = x.values.len();
    let eval = |idx: &[usize]| -> Vec<(usize, T)> {
        idx.par_iter()
            .map(|&i| {
                let r = f(x.values[i % nx], y.values[i / nx]);
                tick();
                (i, r)
            })
            .collect()
    };
    let mut idx = Vec::with_capacity(chunk.min(1 << 20));
    for i in (0..nx * y.values.len()).filter(|&i| shard.is_none_or(|s| s.owns(i))) {
        idx.push(i);
        if idx.len() >= chunk.max(1) {
            sink(eval(&idx))?;
            idx.clear();
        }
    }
    if !idx.is_empty() {
        sink(eval(&idx))?;
    }
    Ok(())
}
