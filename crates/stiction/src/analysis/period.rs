//! Period of a (stick-slip, hunting) oscillation from exactly located crossing times.

use serde::Serialize;

/// Period estimate: mean and standard deviation of the intervals between consecutive
/// crossings after discarding the first `skip` intervals.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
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
    let (mean, std) = mean_std(&iv);
    Some(Period { mean, std, cycles: iv.len() })
}

fn mean_std(iv: &[f64]) -> (f64, f64) {
    let n = iv.len() as f64;
    let mean = iv.iter().sum::<f64>() / n;
    let var =
        if iv.len() > 1 { iv.iter().map(|d| (d - mean) * (d - mean)).sum::<f64>() / (n - 1.0) } else { 0.0 };
    (mean, var.sqrt())
}

/// The steady part of an oscillation: the trailing run of crossing intervals that agree with
/// the last one to a relative tolerance, so start-up transients are not averaged in.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SteadyCycle {
    /// Mean period of the steady intervals [s].
    pub period_s: f64,
    /// Standard deviation of the steady intervals [s] (0 for one interval).
    pub std_s: f64,
    /// Steady intervals used.
    pub cycles: usize,
    /// Leading intervals discarded as transient.
    pub discarded: usize,
    /// At least `min_cycles` intervals agree: the cycle has settled.
    pub converged: bool,
    /// Start of the steady window (a crossing time) [s].
    pub t_start: f64,
    /// End of the steady window (the last crossing) [s].
    pub t_end: f64,
}

/// The steady cycle of the crossing times `times`: walking back from the last interval `T_N`,
/// every interval with `|T_i − T_N| ≤ rtol·T_N` belongs to it, up to the first that does not.
/// `None` with fewer than two crossings.
pub fn steady_cycle(times: &[f64], rtol: f64, min_cycles: usize) -> Option<SteadyCycle> {
    let iv: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
    let last = *iv.last()?;
    let used = iv.iter().rev().take_while(|&&d| (d - last).abs() <= rtol * last).count();
    let first = iv.len() - used;
    let (mean, std) = mean_std(&iv[first..]);
    Some(SteadyCycle {
        period_s: mean,
        std_s: std,
        cycles: used,
        discarded: first,
        converged: used >= min_cycles.max(1),
        t_start: times[first],
        t_end: times[times.len() - 1],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steady_cycle_discards_a_decaying_transient() {
        // intervals 10 + 2^-k converge to 10; the first ones differ by more than 1e-6
        let mut t = vec![0.0];
        for k in 0..30 {
            let last = *t.last().unwrap();
            t.push(last + 10.0 + 0.5f64.powi(k));
        }
        let s = steady_cycle(&t, 1e-6, 2).unwrap();
        assert!(s.converged && s.discarded > 5 && s.cycles >= 2, "{s:?}");
        assert!((s.period_s - 10.0).abs() < 1e-5, "{s:?}");
        assert_eq!(s.cycles + s.discarded, 30);
        // a plain mean over all intervals is biased by the transient
        let p = from_crossings(&t, 0).unwrap();
        assert!((p.mean - 10.0).abs() > 0.05);
    }

    #[test]
    fn steady_cycle_says_when_not_converged() {
        let t = [0.0, 1.0, 3.0, 6.0, 10.0];
        let s = steady_cycle(&t, 1e-6, 2).unwrap();
        assert!(!s.converged && s.cycles == 1 && s.discarded == 3, "{s:?}");
        assert!(steady_cycle(&[1.0], 1e-6, 2).is_none());
    }
}
