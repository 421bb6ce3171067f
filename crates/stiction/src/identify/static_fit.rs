//! Static mode: steady sliding pairs `(v, F)` against the model's steady curve `F_ss(v)`.
//!
//! Pairs are every sample of the window, or — with `[fit.segments]` — the means of the
//! constant-velocity segments of a time series (each long enough and steady enough).

use super::free::with_free;
use super::lm::Problem;
use super::spec::SegmentSpec;
use crate::FrictionModel;

/// Residuals `F_ss(v_i; p) − F_i`.
pub struct StaticProblem {
    /// The model whose values the free parameters replace.
    pub base: Box<dyn FrictionModel>,
    /// Its full parameter vector.
    pub values: Vec<f64>,
    /// Indices of the free parameters in it.
    pub index: Vec<usize>,
    /// Velocities [m/s].
    pub v: Vec<f64>,
    /// Measured forces [N].
    pub f: Vec<f64>,
}

impl Problem for StaticProblem {
    fn measured(&self) -> &[f64] {
        &self.f
    }
    fn predict(&self, p: &[f64]) -> Result<Vec<f64>, String> {
        let m = with_free(self.base.as_ref(), &self.values, &self.index, p)?;
        Ok(self.v.iter().map(|&v| m.steady_force(v)).collect())
    }
}

/// The mean `(t, v, F)` of each constant-velocity segment of `(t, v, f)`: maximal runs whose
/// velocities stay within `tolerance·|mean|` of their running mean, at least `min_duration`
/// long and faster than `min_speed`. The means are over each segment's second half: the
/// force of a dynamic contact settles after a change of speed (LuGre's bristles within a few
/// `g(v)/(σ0|v|)`), and the steady curve is what is left once it has.
pub fn segments(t: &[f64], v: &[f64], f: &[f64], s: &SegmentSpec) -> Vec<(f64, f64, f64)> {
    let mut out = Vec::new();
    let mut start = 0;
    while start < t.len() {
        let mut end = start + 1;
        let mut sum = v[start];
        while end < t.len() {
            let mean = sum / (end - start) as f64;
            if (v[end] - mean).abs() > s.tolerance * mean.abs() || mean.abs() <= s.min_speed {
                break;
            }
            sum += v[end];
            end += 1;
        }
        let mean_v = sum / (end - start) as f64;
        if end - start >= 2 && t[end - 1] - t[start] >= s.min_duration && mean_v.abs() > s.min_speed {
            let half = start + (end - start) / 2;
            let m = (end - half) as f64;
            let mean_f = f[half..end].iter().sum::<f64>() / m;
            let mean_v = v[half..end].iter().sum::<f64>() / m;
            out.push(((t[half] + t[end - 1]) / 2.0, mean_v, mean_f));
        }
        start = end;
    }
    out
}
