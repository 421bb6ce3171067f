//! A chart evaluated: each grid point's row (the linear loop's stability numbers and, for a
//! friction chart, the outcome from `x(0) = x0`), whole or by shard, streamed in index order.

use super::chart::Chart;
use crate::analysis::sampled_friction::{classify_from, classify_with_envelope, critical_amplitude, Outcome};
use crate::analysis::sampled_stability::{
    dominant_damping_ratio, dominant_eigenvalue, effective_damping, spectral_radius,
};

impl Chart {
    /// Evaluate the chart (or one shard of it) in parallel: one row `[index, values…]` per
    /// point, in grid order whatever the threads (`index = iy·nx + ix`); `tick` is called once
    /// per point (progress).
    pub fn sweep(
        &self,
        shard: Option<crate::analysis::sweep::Shard>,
        tick: impl Fn() + Sync,
    ) -> Vec<Vec<f64>> {
        let mut rows = Vec::new();
        let done: Result<(), std::convert::Infallible> = self.sweep_chunked(shard, tick, |c| {
            rows.extend(c);
            Ok(())
        });
        let Ok(()) = done;
        rows
    }

    /// [`Chart::sweep`] streamed: `sink` gets the rows chunk by chunk, in index order
    /// ([`crate::analysis::sweep::run_chunked`]); memory is bounded by a chunk.
    pub fn sweep_chunked<E>(
        &self,
        shard: Option<crate::analysis::sweep::Shard>,
        tick: impl Fn() + Sync,
        mut sink: impl FnMut(Vec<Vec<f64>>) -> Result<(), E>,
    ) -> Result<(), E> {
        use crate::analysis::sweep::{run_chunked, CHUNK};
        run_chunked(
            &self.x,
            &self.y,
            shard,
            |x, y| self.evaluate(x, y),
            tick,
            CHUNK,
            |c| {
                sink(c.into_iter().map(|(i, vals)| std::iter::once(i as f64).chain(vals).collect()).collect())
            },
        )
    }

    /// Evaluate point `(x, y)` into the values of one row (after `index`).
    pub fn evaluate(&self, x: f64, y: f64) -> Vec<f64> {
        let d = self.drive(x, y);
        let [ts, kp] = self.derived();
        let mut row = vec![x, y];
        if ts {
            row.push(d.ts);
        }
        if kp {
            row.push(d.kp);
        }
        let eig = dominant_eigenvalue(&d);
        row.extend([spectral_radius(&d), dominant_damping_ratio(&d), eig.0, eig.1, effective_damping(&d)]);
        if self.friction {
            let c = &self.spec.classify;
            let x0 = self.x0(x, y);
            let v0 = self.v0(x, y);
            // from a moving start: the outcome; the envelope and the critical amplitude are
            // defined from rest
            let (o, concave) = if v0 == 0.0 {
                classify_with_envelope(&d, x0, c.samples, c.blowup)
            } else {
                (classify_from(&d, x0, v0, c.samples, c.blowup), None)
            };
            let (samples, last) = match o {
                Outcome::Settled { samples, x } => (samples as f64, x),
                Outcome::Diverged { samples } => (samples as f64, f64::NAN),
                Outcome::Bounded { amplitude } => (c.samples as f64, amplitude),
            };
            let crit = if c.critical && v0 == 0.0 {
                // a start at x0 > 0 rests where −kp x0 ≥ −F⁻
                let lo = (d.f_backward() / d.kp.max(f64::MIN_POSITIVE)).min(x0) * 0.999;
                critical_amplitude(&d, lo.max(1e-12), c.critical_hi, c.samples, c.blowup, 40)
                    .unwrap_or(f64::NAN)
            } else {
                f64::NAN
            };
            // envelope of the settling decay: 1 concave, 0 not, NaN when it does not settle
            let concave = concave.map_or(f64::NAN, |c| f64::from(u8::from(c)));
            row.extend([o.code() as f64, samples, last, crit, concave]);
        }
        row
    }
}
