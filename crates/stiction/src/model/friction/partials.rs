//! Partial derivatives of a friction model, for analytic Jacobians of the systems it sits in.
//!
//! Layout (row-major, `(1 + nz) × (2 + nz)`): rows `[F, ż₀, …, ż_{nz−1}]`, columns
//! `[x, v, z₀, …, z_{nz−1}]` of the contact position, the relative velocity and the internal
//! states. [`partials_fd`] is the reference every analytic form is tested against (and what
//! a caller may use where a model has none); it differences `force_and_derivatives`.

use super::{Contact, FrictionModel};

/// Number of entries of the partials of a model with `nz` internal states.
pub fn len(nz: usize) -> usize {
    (1 + nz) * (2 + nz)
}

/// Central differences of `force_and_derivatives` in `x`, `v` and each `z`, into `p`
/// (layout of the module docs). Steps `rel · max(|·|, scale)` with `scale` the variable's
/// typical size (so a zero velocity is stepped by `rel · scale`); `rel = ε^{1/3}` balances
/// truncation and rounding for smooth models. At a kink of the model (`v = 0` in `|v|`,
/// `sgn v`) the difference is the mean of the two one-sided slopes; where only the second
/// derivative jumps (elasto-plastic's band edges) a smaller `rel` resolves it.
pub fn partials_fd(m: &dyn FrictionModel, c: &Contact, z: &[f64], scale: [f64; 3], rel: f64, p: &mut [f64]) {
    let nz = m.n_states();
    let cols = 2 + nz;
    let (mut zp, mut zm) = (z.to_vec(), z.to_vec());
    let (mut dp, mut dm) = (vec![0.0; nz], vec![0.0; nz]);
    let step = |val: f64, s: f64| rel * val.abs().max(s);
    for j in 0..cols {
        let (mut cp, mut cm) = (*c, *c);
        zp.copy_from_slice(z);
        zm.copy_from_slice(z);
        let h = match j {
            0 => {
                let h = step(c.x, scale[0]);
                (cp.x, cm.x) = (c.x + h, c.x - h);
                h
            }
            1 => {
                let h = step(c.v, scale[1]);
                (cp.v, cm.v) = (c.v + h, c.v - h);
                h
            }
            _ => {
                let h = step(z[j - 2], scale[2]);
                (zp[j - 2], zm[j - 2]) = (z[j - 2] + h, z[j - 2] - h);
                h
            }
        };
        let fp = m.force_and_derivatives(&cp, &zp, &mut dp);
        let fm = m.force_and_derivatives(&cm, &zm, &mut dm);
        p[j] = (fp - fm) / (2.0 * h);
        for r in 0..nz {
            p[(1 + r) * cols + j] = (dp[r] - dm[r]) / (2.0 * h);
        }
    }
}
