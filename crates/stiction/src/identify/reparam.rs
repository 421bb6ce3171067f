//! Model inequalities as coordinates: a fit frees the ratio, not the raw parameter.
//!
//! A friction model states its inequalities as [`Relation`]s, `p_t / S(p) ∈ [lo, hi]` with
//! `S = Π_a p_a^{e_a}` (`fs/fc ≥ 1`; elasto-plastic `z_ba σ0/fc < 1`). Where the target is
//! free (and the user set no bounds on it), the optimiser works on the ratio `ρ = p_t/S`
//! inside `[lo, hi]` — log coordinates where `lo > 0` — and every trial point satisfies the
//! inequality by construction, whatever the other parameters do: freeing `fc` and `fs`
//! together from `fc = fs` works (the ratio starts on its bound, 1). A start that breaks the
//! inequality starts on its boundary, and the report says so ([`Reparam::repair`]).
//!
//! At the optimum the Jacobian is turned back to the natural parameters by the chain rule,
//! `J_p = J_ρ ∂ρ/∂p` (`∂ρ/∂p_t = 1/S`, `∂ρ/∂p_a = −e_a ρ/p_a`), so the statistics are those of
//! the parameters the user named.

use super::free::Free;
use super::lm::{Coordinate, Gridded, Problem};
use crate::core::params::Relation;
use crate::sim::StepGrid;
use nalgebra::DMatrix;

/// Where a scale parameter's value comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Part {
    /// A free coordinate (index).
    Free(usize),
    /// A fixed value.
    Fixed(f64),
}

/// One free target fitted as a ratio.
#[derive(Debug, Clone, PartialEq)]
struct Ratio {
    target: usize,
    parts: Vec<(Part, f64)>,
    lo: f64,
    hi: f64,
    text: &'static str,
}

/// The map between the natural free parameters and the optimiser's (identity where no
/// relation applies).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Reparam {
    ratios: Vec<Ratio>,
}

impl Reparam {
    /// The ratios of `relations` (parameter names of the model, found at `prefix + name` among
    /// the free paths or in `table`) whose target is free without user bounds, and whose scale
    /// parameters cannot turn negative (fixed > 0, or free with a lower bound ≥ 0 and a positive
    /// start).
    pub fn new(
        free: &Free,
        table: &[(String, crate::core::ParamSpec, f64)],
        relations: &[Relation],
        prefix: &str,
        user_bounded: &dyn Fn(&str) -> bool,
    ) -> Self {
        let free_at = |name: &str| free.paths.iter().position(|p| *p == format!("{prefix}{name}"));
        let fixed = |name: &str| table.iter().find(|r| r.0 == format!("{prefix}{name}")).map(|r| r.2);
        let targets: Vec<&str> = relations.iter().map(|r| r.target).collect();
        let mut ratios = Vec::new();
        'rel: for rel in relations {
            let Some(target) = free_at(rel.target) else { continue };
            if user_bounded(&free.paths[target]) {
                continue;
            }
            let mut parts = Vec::new();
            for &(name, e) in rel.scale {
                if targets.contains(&name) {
                    continue 'rel;
                }
                let part = match free_at(name) {
                    // a scale that cannot turn negative (fc >= 0, in log or linear coordinates)
                    Some(i) if free.coords[i].lo >= 0.0 && free.start[i] > 0.0 => Part::Free(i),
                    Some(_) => continue 'rel,
                    None => match fixed(name) {
                        Some(v) if v > 0.0 => Part::Fixed(v),
                        _ => continue 'rel,
                    },
                };
                parts.push((part, e));
            }
            ratios.push(Ratio { target, parts, lo: rel.lo, hi: rel.hi, text: rel.text });
        }
        Reparam { ratios }
    }

    /// No relation applies.
    pub fn is_identity(&self) -> bool {
        self.ratios.is_empty()
    }

    fn scale(r: &Ratio, p: &[f64]) -> f64 {
        r.parts
            .iter()
            .map(|&(part, e)| {
                match part {
                    Part::Free(i) => p[i],
                    Part::Fixed(v) => v,
                }
                .powf(e)
            })
            .product()
    }

    /// Natural parameters from the optimiser's.
    pub fn to_natural(&self, q: &[f64]) -> Vec<f64> {
        let mut p = q.to_vec();
        for r in &self.ratios {
            p[r.target] = q[r.target] * Self::scale(r, q);
        }
        p
    }

    /// The optimiser's parameters from natural ones.
    pub fn to_internal(&self, p: &[f64]) -> Vec<f64> {
        let mut q = p.to_vec();
        for r in &self.ratios {
            q[r.target] = p[r.target] / Self::scale(r, p);
        }
        q
    }

    /// The optimiser's coordinates: each ratio in its range (log where `lo > 0`).
    pub fn coords(&self, c: &[Coordinate]) -> Vec<Coordinate> {
        let mut c = c.to_vec();
        for r in &self.ratios {
            c[r.target] = Coordinate { lo: r.lo, hi: r.hi, log: r.lo > 0.0 };
        }
        c
    }

    /// Move a start that breaks an inequality onto its boundary; one note per move.
    pub fn repair(&self, free: &mut Free) -> Vec<String> {
        let mut notes = Vec::new();
        for r in &self.ratios {
            let s = Self::scale(r, &free.start);
            let rho = free.start[r.target] / s;
            let fixed = rho.clamp(r.lo, r.hi);
            if fixed != rho {
                let was = free.start[r.target];
                free.start[r.target] = fixed * s;
                notes.push(format!(
                    "the start `{}` = {was:.6e} breaks {}: started on its boundary, {:.6e}",
                    free.paths[r.target], r.text, free.start[r.target]
                ));
            }
        }
        notes
    }

    /// `J_p = J_ρ ∂ρ/∂p` at the natural parameters `p`.
    pub fn jacobian_to_natural(&self, j: &DMatrix<f64>, p: &[f64]) -> DMatrix<f64> {
        let k = p.len();
        let mut d = DMatrix::<f64>::identity(k, k);
        let q = self.to_internal(p);
        for r in &self.ratios {
            let t = r.target;
            d[(t, t)] = 1.0 / Self::scale(r, p);
            for &(part, e) in &r.parts {
                if let Part::Free(a) = part {
                    d[(t, a)] = -e * q[t] / p[a];
                }
            }
        }
        j * d
    }

    /// `inner` seen in the optimiser's parameters.
    pub fn wrap<'a>(&'a self, inner: &'a dyn Problem) -> Wrapped<'a> {
        Wrapped { map: self, inner }
    }
}

/// A problem in the optimiser's parameters ([`Reparam::wrap`]).
pub struct Wrapped<'a> {
    map: &'a Reparam,
    inner: &'a dyn Problem,
}

impl Problem for Wrapped<'_> {
    fn measured(&self) -> &[f64] {
        self.inner.measured()
    }
    fn predict(&self, q: &[f64]) -> Result<Vec<f64>, String> {
        self.inner.predict(&self.map.to_natural(q))
    }
    fn replays(&self) -> bool {
        self.inner.replays()
    }
    fn predict_grid(&self, q: &[f64], grid: &StepGrid) -> Result<Gridded, String> {
        self.inner.predict_grid(&self.map.to_natural(q), grid)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::params::FS_GE_FC;
    use crate::core::ParamSpec;

    fn free(paths: &[&str], start: &[f64]) -> Free {
        Free {
            paths: paths.iter().map(|s| s.to_string()).collect(),
            units: vec!["N"; paths.len()],
            start: start.to_vec(),
            coords: vec![Coordinate { lo: 0.0, hi: f64::INFINITY, log: true }; paths.len()],
            index: (0..paths.len()).collect(),
        }
    }

    #[test]
    fn fs_below_fc_starts_on_the_boundary_and_maps_round_trip() {
        let mut f = free(&["friction.fc", "friction.fs"], &[2.0, 1.5]);
        let table: Vec<(String, ParamSpec, f64)> = Vec::new();
        let rp = Reparam::new(&f, &table, &[FS_GE_FC], "friction.", &|_| false);
        assert!(!rp.is_identity());
        let notes = rp.repair(&mut f);
        assert_eq!(f.start, vec![2.0, 2.0]);
        assert!(notes[0].contains("fs >= fc"), "{notes:?}");
        let q = rp.to_internal(&[2.0, 3.0]);
        assert_eq!(q, vec![2.0, 1.5]);
        assert_eq!(rp.to_natural(&q), vec![2.0, 3.0]);
        assert_eq!(rp.coords(&f.coords)[1], Coordinate { lo: 1.0, hi: f64::INFINITY, log: true });
    }

    #[test]
    fn the_chain_rule_matches_differences() {
        // r(q) = [q0 + q1, q0 q1]; in natural p (q1 = p1/p0): r = [p0 + p1/p0, p1]
        let f = free(&["friction.fc", "friction.fs"], &[2.0, 3.0]);
        let rp = Reparam::new(&f, &[], &[FS_GE_FC], "friction.", &|_| false);
        let p = [2.0, 3.0];
        let q = rp.to_internal(&p);
        let jq = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, q[1], q[0]]);
        let jp = rp.jacobian_to_natural(&jq, &p);
        let want = DMatrix::from_row_slice(2, 2, &[1.0 - p[1] / (p[0] * p[0]), 1.0 / p[0], 0.0, 1.0]);
        assert!((jp - want).norm() < 1e-14);
    }

    #[test]
    fn a_user_bound_or_a_scale_that_may_turn_negative_keeps_the_natural_parameter() {
        let f = free(&["friction.fc", "friction.fs"], &[2.0, 3.0]);
        assert!(Reparam::new(&f, &[], &[FS_GE_FC], "friction.", &|p| p == "friction.fs").is_identity());
        let mut g = f.clone();
        g.coords[0] = Coordinate { lo: -1.0, hi: 5.0, log: false };
        assert!(Reparam::new(&g, &[], &[FS_GE_FC], "friction.", &|_| false).is_identity());
        // fc >= 0 in linear coordinates (Stribeck's) is a scale
        g.coords[0] = Coordinate { lo: 0.0, hi: f64::INFINITY, log: false };
        assert!(!Reparam::new(&g, &[], &[FS_GE_FC], "friction.", &|_| false).is_identity());
    }
}
