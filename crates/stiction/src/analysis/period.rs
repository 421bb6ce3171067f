//! Period of a (stick-slip) oscillation from exactly located crossing times.

/// Period estimate: mean and standard deviation of the intervals between consecutive
/// crossings after discarding the first `skip` intervals (the start-up transient).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Period {
    /// Mean period [s].
    pub mean: f64,
    /// Standard deviation of the intervals [s].
    pub std: f64,
    /// Number of intervals used.
    pub cycles: usize,
}

/// Period from crossing times, skipping the first `skip` intervals. `None` if fewer than
/// two intervals remain.
pub fn from_crossings(times: &[f64], skip: usize) -> Option<Period> {
    let iv: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).skip(skip).collect();
    if iv.len() < 2 {
        return None;
    }
    let n = iv.len() as f64;
    let mean = iv.iter().sum::<f64>() / n;
    let var = iv.iter().map(|d| (d - mean) * (d - mean)).sum::<f64>() / (n - 1.0);
    Some(Period { mean, std: var.sqrt(), cycles: iv.len() })
}
