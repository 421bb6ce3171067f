//! The closed-form stability boundaries a chart's figure draws over its cells.

use super::chart::Chart;
use crate::analysis::sampled_stability::{p_flip, p_neimark_sacker};

impl Chart {
    /// The closed-form stability boundaries of the linear sampled P loop over the chart's
    /// horizontal axis, in the chart's axes: the Neimark–Sacker and flip curves `P(θ)`
    /// (`analysis::sampled_stability`), 400 points across the axis, for a `(ts, kp)` or
    /// `(theta, P)` chart without delay or `kd` and with `c > 0`; none otherwise.
    pub fn boundaries(&self) -> Vec<(&'static str, Vec<(f64, f64)>)> {
        let chart = self;
        let d = &chart.spec.drive;
        let (xn, yn) = (chart.x.name.as_str(), chart.y.name.as_str());
        let ok =
            d.delay == 0 && d.kd == 0.0 && d.c > 0.0 && matches!((xn, yn), ("ts", "kp") | ("theta", "P"));
        if !ok {
            return Vec::new();
        }
        let (m, c) = (d.m, d.c);
        let to_theta = |x: f64| if xn == "ts" { c * x / m } else { x };
        let from_p = |p: f64| if yn == "kp" { p * c * c / m } else { p };
        let xs: Vec<f64> = (0..400)
            .map(|k| {
                let (a, b) = (chart.x.values[0], *chart.x.values.last().unwrap());
                a + (b - a) * k as f64 / 399.0
            })
            .filter(|&x| to_theta(x) > 0.0)
            .collect();
        vec![
            ("Neimark-Sacker", xs.iter().map(|&x| (x, from_p(p_neimark_sacker(to_theta(x))))).collect()),
            ("flip", xs.iter().map(|&x| (x, from_p(p_flip(to_theta(x))))).collect()),
        ]
    }
}
