//! Jumps along a straight stretch of the optimiser's path ([`super::lm::Options::jumps`]).
//!
//! Why: in a narrow valley of the cost Levenberg–Marquardt can take hundreds of short steps
//! in one direction. On the simulated LuGre benchmark (docs/identification.md) the break-away
//! timing ties σ0, σ1, Fs and vs together; the residuals bend quadratically along the
//! Gauss–Newton direction, so the linear model holds for a sliver of that step, λ settles
//! where each step gains about half of what it predicts, and the fit walks about 300
//! iterations at constant speed, consecutive steps parallel to four digits. The valley floor
//! is far narrower than the walk is long: the point 32 steps further along the path costs
//! 10 to 10⁵ times the current point (a deviation of 3e-6 in ln σ0 costs 10⁵ σ²), so taking
//! it is no use (tried: linear and quadratic extrapolation, with and without corrector steps
//! on the current Jacobian). But one damped step *from there, with its own Jacobian*, lands
//! back on the floor, further on.
//!
//! So a jump, tried after an accepted iteration when the last `2·SPAN` accepted steps agree in
//! direction (cosine of the two halves above `COS_MIN`), do not shrink much (the newer half
//! at least `LENGTH_MIN` of the older) and gain slowly (the cost fell by more than `GAIN_MIN`
//! and less than `GAIN_MAX` over them): the point `ahead` mean steps further
//! (each coordinate's move capped as a step's is, keeping the direction), its own run and
//! Jacobian, and one damped step with the current λ. The result replaces the current point
//! only where its cost is lower — the fit stays a descent, and the optimum is one of
//! Levenberg–Marquardt's own points. `ahead` doubles after a taken jump and halves (not below
//! `AHEAD_MIN`) after a refused one; a refused jump costs `k + 3` runs (`k` parameters: the run, the base
//! replay of its grid, the `k` columns and the trial).

/// Steps per half of the stretch whose direction is checked.
const SPAN: usize = 2;
/// Least cosine between the two halves' directions.
const COS_MIN: f64 = 0.98;
/// Least relative decrease of the cost over the stretch: a fit that has all but converged
/// (the benchmark's last iterations: 5e-6 over four steps, below the difference between two
/// step grids' costs) is not worth a jump's runs. (1e-3 stopped the jumps too early there:
/// at 9.90e-9 against 9.88e-9 at the optimum the parameters are still 2 % off along the valley.)
const GAIN_MIN: f64 = 1e-4;
/// Most relative decrease over the stretch: while the steps still gain this much they are
/// doing well, and a jump only risks another basin (the tribometer's Maxwell-slip fit, jumping
/// after a fall from 656 to 162, ended in a worse local minimum).
const GAIN_MAX: f64 = 0.5;
/// Least length of the newer half relative to the older: steps that shrink faster (a
/// converging Gauss–Newton sequence, as in the benchmark's inverse-dynamics stage: 0.01–0.02)
/// are left alone.
const LENGTH_MIN: f64 = 0.5;
/// First jump length, in mean steps; the shortest and the longest.
const AHEAD_START: f64 = 32.0;
const AHEAD_MIN: f64 = 8.0;
const AHEAD_MAX: f64 = 1024.0;
/// Accepted iterations between a refused jump and the next try.
const RETRY: usize = 2;

/// The path's recent points and the jump length.
pub(super) struct Jumps {
    /// Accepted points since the start or the last jump, the newest last (at most `2·SPAN+1`),
    /// with their costs.
    path: Vec<(Vec<f64>, f64)>,
    ahead: f64,
    /// Accepted iterations until the next try may be made.
    wait: usize,
    /// Jumps proposed (and so tried).
    pub tried: usize,
    /// Jumps taken.
    pub taken: usize,
}

impl Jumps {
    /// A path that starts at `q` with cost `c`.
    pub fn new(q: &[f64], c: f64) -> Self {
        Jumps { path: vec![(q.to_vec(), c)], ahead: AHEAD_START, wait: 0, tried: 0, taken: 0 }
    }

    /// Record the point an iteration accepted and its cost.
    pub fn record(&mut self, q: &[f64], c: f64) {
        self.path.push((q.to_vec(), c));
        if self.path.len() > 2 * SPAN + 1 {
            self.path.remove(0);
        }
        self.wait = self.wait.saturating_sub(1);
    }

    /// The point to jump to, where the recent path is straight: `ahead` mean steps on from the
    /// newest point, the move shrunk as a whole until no coordinate `i` moves more than
    /// `cap(i)`, clipped into `bounds`.
    pub fn propose(&mut self, bounds: &[(f64, f64)], cap: impl Fn(usize) -> f64) -> Option<Vec<f64>> {
        if self.wait > 0 || self.path.len() < 2 * SPAN + 1 {
            return None;
        }
        let ((new, c_new), (mid, _), (old, c_old)) = (&self.path[2 * SPAN], &self.path[SPAN], &self.path[0]);
        if !(c_old - c_new > GAIN_MIN * c_old && c_old - c_new < GAIN_MAX * c_old) {
            return None;
        }
        let d1: Vec<f64> = new.iter().zip(mid).map(|(a, b)| a - b).collect();
        let d2: Vec<f64> = mid.iter().zip(old).map(|(a, b)| a - b).collect();
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        let cos = dot(&d1, &d2) / (dot(&d1, &d1) * dot(&d2, &d2)).sqrt();
        // one direction (false for a zero-length half: the cosine is NaN), and a walk, not a
        // convergence: the newer half at least LENGTH_MIN of the older one
        let straight = cos > COS_MIN;
        if !straight || dot(&d1, &d1) < LENGTH_MIN * LENGTH_MIN * dot(&d2, &d2) {
            return None;
        }
        let per_step = self.ahead / (2 * SPAN) as f64;
        let mv: Vec<f64> = new.iter().zip(old).map(|(a, b)| per_step * (a - b)).collect();
        let shrink = mv.iter().enumerate().map(|(i, m)| (cap(i) / m.abs()).min(1.0)).fold(1.0, f64::min);
        self.tried += 1;
        Some(
            new.iter()
                .zip(&mv)
                .zip(bounds)
                .map(|((q, m), (lo, hi))| (q + shrink * m).clamp(*lo, *hi))
                .collect(),
        )
    }

    /// What came of the proposal: taken (the path restarts at `q`, the next jump is longer)
    /// or refused (shorter, and not before `RETRY` more iterations).
    pub fn outcome(&mut self, taken: bool, q: &[f64], c: f64) {
        if taken {
            self.taken += 1;
            self.ahead = (2.0 * self.ahead).min(AHEAD_MAX);
            self.path = vec![(q.to_vec(), c)];
        } else {
            self.ahead = (0.5 * self.ahead).max(AHEAD_MIN);
            self.wait = RETRY;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A path of points `(x, y)` whose cost falls by a tenth per step.
    fn walk(j: &mut Jumps, points: &[[f64; 2]], c: &mut f64) {
        for q in points {
            *c *= 0.9;
            j.record(q, *c);
        }
    }

    #[test]
    fn proposes_only_along_a_straight_gaining_walk_and_adapts_its_length() {
        let open = [(f64::NEG_INFINITY, f64::INFINITY); 2];
        let mut c = 1.0;
        let mut j = Jumps::new(&[0.0, 0.0], c);
        for k in 1..=3 {
            walk(&mut j, &[[k as f64 * 0.01, 0.0]], &mut c);
            assert!(j.propose(&open, |_| 10.0).is_none(), "too short a path after {k} steps");
        }
        walk(&mut j, &[[0.04, 0.0]], &mut c);
        // 32 mean steps (0.01) on from 0.04
        let p = j.propose(&open, |_| 10.0).unwrap();
        assert!((p[0] - 0.36).abs() < 1e-12 && p[1] == 0.0, "{p:?}");
        // the move is capped per coordinate, keeping its direction
        let p = j.propose(&open, |_| 0.1).unwrap();
        assert!((p[0] - 0.14).abs() < 1e-12, "{p:?}");
        // a refusal halves the length and waits two iterations
        j.outcome(false, &[0.04, 0.0], c);
        walk(&mut j, &[[0.05, 0.0]], &mut c);
        assert!(j.propose(&open, |_| 10.0).is_none());
        walk(&mut j, &[[0.06, 0.0]], &mut c);
        let p = j.propose(&open, |_| 10.0).unwrap();
        assert!((p[0] - (0.06 + 16.0 * 0.01)).abs() < 1e-12, "{p:?}");
        // a taken jump restarts the path and doubles the length
        j.outcome(true, &[0.5, 0.0], c);
        assert_eq!((j.tried, j.taken), (3, 1));
        assert!(j.propose(&open, |_| 10.0).is_none());
        // a turn (the second half at right angles to the first) proposes nothing
        walk(&mut j, &[[0.5, 0.01], [0.5, 0.02], [0.51, 0.02], [0.52, 0.02]], &mut c);
        assert!(j.propose(&open, |_| 10.0).is_none());
        // bounds clip the jump point
        walk(&mut j, &[[0.53, 0.02], [0.54, 0.02], [0.55, 0.02], [0.56, 0.02]], &mut c);
        let p = j.propose(&[(0.0, 0.6), (0.0, 1.0)], |_| 10.0).unwrap();
        assert_eq!(p, vec![0.6, 0.02]);
        // steps that shrink fast (a converging sequence) propose nothing
        walk(&mut j, &[[0.6, 0.02], [0.61, 0.02], [0.615, 0.02], [0.616, 0.02]], &mut c);
        assert!(j.propose(&open, |_| 10.0).is_none());
        // nor does a straight walk that no longer gains
        for k in 1..=4 {
            j.record(&[0.616 + k as f64 * 0.01, 0.02], c * (1.0 - 1e-5 * k as f64));
        }
        assert!(j.propose(&open, |_| 10.0).is_none());
        walk(&mut j, &[[0.7, 0.02]], &mut c);
        assert!(j.propose(&open, |_| 10.0).is_some(), "the same walk, gaining again");
    }
}
