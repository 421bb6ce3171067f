//! [`Samples`]: the `(t_k, u_k)` table of a sampled signal (`Input::Pwl`, `Input::Zoh`) with a
//! cursor on the last interval looked up.
//!
//! Why a cursor: a stepper asks for the signal at its stage times, which stay in one sample
//! interval or move to the next; a binary search over a measured record of 20 000 samples
//! per call was most of an inverse-dynamics fit's time (perf: 21 % of `stiction fit` on the
//! LuGre benchmark in `Input::eval`'s search). The cursor answers from the interval it
//! holds or the next one and falls back to the search otherwise; it only remembers where to
//! look, so every answer is the search's answer.

use std::sync::atomic::{AtomicUsize, Ordering};

/// Sample table, times strictly increasing (checked where the signal is built).
#[derive(Debug, Default)]
pub struct Samples {
    points: Vec<(f64, f64)>,
    /// Last index returned by [`Samples::after`]; any value is safe.
    cursor: AtomicUsize,
}

impl Samples {
    /// The number of samples `t_k ≤ t`, i.e. the index of the first sample after `t`
    /// (`partition_point(|p| p.0 <= t)`).
    #[inline]
    pub fn after(&self, t: f64) -> usize {
        let p = &self.points;
        let holds = |k: usize| (k == 0 || p[k - 1].0 <= t) && (k == p.len() || t < p[k].0);
        let c = self.cursor.load(Ordering::Relaxed).min(p.len());
        if holds(c) {
            return c;
        }
        let k = if c < p.len() && holds(c + 1) { c + 1 } else { p.partition_point(|q| q.0 <= t) };
        self.cursor.store(k, Ordering::Relaxed);
        k
    }
}

impl From<Vec<(f64, f64)>> for Samples {
    fn from(points: Vec<(f64, f64)>) -> Self {
        Samples { points, cursor: AtomicUsize::new(0) }
    }
}

impl FromIterator<(f64, f64)> for Samples {
    fn from_iter<I: IntoIterator<Item = (f64, f64)>>(iter: I) -> Self {
        Samples::from(iter.into_iter().collect::<Vec<_>>())
    }
}

impl Clone for Samples {
    fn clone(&self) -> Self {
        Samples::from(self.points.clone())
    }
}

impl PartialEq for Samples {
    fn eq(&self, other: &Self) -> bool {
        self.points == other.points
    }
}

impl std::ops::Deref for Samples {
    type Target = [(f64, f64)];
    fn deref(&self) -> &[(f64, f64)] {
        &self.points
    }
}

#[cfg(test)]
mod tests {
    use super::Samples;

    #[test]
    fn the_cursor_gives_the_binary_search_answer_in_any_order_of_questions() {
        let s: Samples = (0..50).map(|k| (k as f64 * 0.1, k as f64)).collect();
        let search = |t: f64| s.partition_point(|q| q.0 <= t);
        // forward in small steps, exactly on samples, backwards, jumps, outside, NaN
        let mut ts: Vec<f64> = (0..600).map(|k| -0.3 + k as f64 * 0.009).collect();
        ts.extend((0..50).map(|k| k as f64 * 0.1));
        ts.extend((0..600).rev().map(|k| -0.3 + k as f64 * 0.0091));
        ts.extend([2.5, 0.05, 4.95, 1e9, -1e9, 0.0, f64::NAN, 3.0, f64::INFINITY, f64::NEG_INFINITY]);
        for &t in &ts {
            assert_eq!(s.after(t), search(t), "t = {t}");
        }
        let empty = Samples::from(Vec::new());
        assert_eq!(empty.after(1.0), 0);
    }
}
