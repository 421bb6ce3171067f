//! Elasto-slide elements shared by Maxwell-slip and Generalized Maxwell-slip (written once).
//!
//! `n` elements; internal state layout `z = [z_1 … z_n, m_1 … m_n]` with `z_i` the element
//! deflection [m] and `m_i` its mode flag: `0` stuck, `+1`/`−1` slipping forwards/backwards.
//! Flags change only in `on_switch` (event-located), never by integration (their rate is 0).
//!
//! * stuck: `dz_i/dt = v`; it starts to slip when its force `|k_i z_i|` reaches the element
//!   limit while moving outwards (guard `limit_i − |k_i z_i|`, not negative when moving in);
//! * slipping in direction `d`: `dz_i/dt` is the model's slip rate; it sticks again when the
//!   velocity reverses (guard `d·v`).

use super::sgn;

/// Mode flag of element `i` (rounded, so integration round-off cannot flip it).
#[inline]
pub(crate) fn mode(z: &[f64], n: usize, i: usize) -> f64 {
    z[n + i].round()
}

/// State names `z_1 … z_n, mode_1 … mode_n` with a model prefix.
pub(crate) fn names(prefix: &str, n: usize) -> Vec<String> {
    (1..=n).map(|i| format!("{prefix}_z{i}")).chain((1..=n).map(|i| format!("{prefix}_mode{i}"))).collect()
}

/// Element deflection rates; `slip_rate(i, z_i, d)` gives a slipping element's rate.
pub(crate) fn derivatives(
    n: usize,
    v: f64,
    z: &[f64],
    dz: &mut [f64],
    slip_rate: impl Fn(usize, f64, f64) -> f64,
) {
    for i in 0..n {
        let m = mode(z, n, i);
        dz[i] = if m == 0.0 { v } else { slip_rate(i, z[i], m) };
        dz[n + i] = 0.0;
    }
}

/// Guards for each element, given element stiffnesses `k` and limits `limit(i)` [N].
pub(crate) fn switches(n: usize, k: &[f64], v: f64, z: &[f64], g: &mut [f64], limit: impl Fn(usize) -> f64) {
    for i in 0..n {
        let m = mode(z, n, i);
        g[i] = if m == 0.0 {
            let room = limit(i) - (k[i] * z[i]).abs();
            // Moving inwards (or at rest) a stuck element cannot start to slip: an element
            // that has just stuck at its limit must not fire on round-off.
            if z[i] * v > 0.0 {
                room
            } else {
                room.max(0.0)
            }
        } else {
            m * v
        };
    }
}

/// Toggle element `i`: stuck → slipping (in the direction of motion), slipping → stuck.
/// With `snap`, a newly slipping element's deflection is set exactly onto its limit
/// (rate-independent Maxwell-slip, where a slipping element does not move).
pub(crate) fn toggle(n: usize, k: &[f64], i: usize, v: f64, z: &mut [f64], limit: f64, snap: bool) {
    if mode(z, n, i) == 0.0 {
        let d = if v != 0.0 { sgn(v) } else { sgn(z[i]) };
        z[n + i] = d;
        if snap && d != 0.0 {
            z[i] = d * limit / k[i];
        }
    } else {
        z[n + i] = 0.0;
    }
}

/// Initial modes: an element at (or beyond) its limit and moving outwards slips, the others
/// stick.
pub(crate) fn init(n: usize, k: &[f64], v: f64, z: &mut [f64], limit: impl Fn(usize) -> f64) {
    for i in 0..n {
        let at_limit = (k[i] * z[i]).abs() >= limit(i) && sgn(z[i]) == sgn(v) && v != 0.0;
        z[n + i] = if at_limit { sgn(v) } else { 0.0 };
    }
}

/// Sum of element spring forces `Σ k_i z_i` [N].
pub(crate) fn spring_force(n: usize, k: &[f64], z: &[f64]) -> f64 {
    (0..n).map(|i| k[i] * z[i]).sum()
}

/// Energy in the element springs, `Σ ½ k_i z_i²`.
pub(crate) fn stored_energy(n: usize, k: &[f64], z: &[f64]) -> f64 {
    (0..n).map(|i| 0.5 * k[i] * z[i] * z[i]).sum()
}
