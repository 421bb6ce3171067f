//! Frictionless stability of sampled P/PD control of `m ẍ + c ẋ = u_j` with zero-order
//! hold, from the exact one-step matrix, and the closed-form boundaries in the dimensionless
//! plane `θ = c ts/m`, `P = kp m/c²` (dissertation, seeds/001; Jury conditions).
//!
//! ZOH discretisation, `λ = c/m`, `E = e^{−θ}`:
//! `Φ = [[1, (1 − E)/λ], [0, E]]`, `Γ = [(ts − (1 − E)/λ)/c, (1 − E)/c]` (the `c → 0` limits
//! `[[1, ts], [0, 1]]`, `[ts²/2m, ts/m]`). P control, no delay: `A = Φ − Γ [kp, 0]` with
//! `tr A = 1 + E − P(θ − 1 + E)`, `det A = E + P(1 − E − θE)`. Jury: `det A < 1` gives the
//! Neimark–Sacker boundary `P_NS = (1 − E)/(1 − E − θE)`, `1 + tr A + det A > 0` the flip
//! boundary `P_flip = 2(1 + E)/(θ(1 + E) − 2(1 − E))`, `1 − tr A + det A = Pθ(1 − E) > 0`
//! holds for every `P > 0`. For small θ, `P_NS ≈ 2/θ`: stable iff `c − kp ts/2 > 0` (sampling
//! acts as negative damping). With `c = 0`, `det A = 1 + kp ts²/(2m) > 1`: unstable for all
//! `kp > 0`. With a one-sample delay the state is augmented by the pending force (3×3).

use super::sampled_map::SampledDrive;

/// A complex number `(re, im)`.
pub type Complex = (f64, f64);

fn cmul(a: Complex, b: Complex) -> Complex {
    (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0)
}
fn cdiv(a: Complex, b: Complex) -> Complex {
    let d = b.0 * b.0 + b.1 * b.1;
    ((a.0 * b.0 + a.1 * b.1) / d, (a.1 * b.0 - a.0 * b.1) / d)
}

/// Roots of the monic polynomial `z^n + a[0] z^{n−1} + … + a[n−1]` (n ≤ 3 here) by the
/// Durand–Kerner iteration.
pub fn roots(a: &[f64]) -> Vec<Complex> {
    let n = a.len();
    let eval = |z: Complex| {
        a.iter().fold((1.0, 0.0), |acc, &c| {
            let p = cmul(acc, z);
            (p.0 + c, p.1)
        })
    };
    let scale = 1.0 + a.iter().fold(0.0f64, |m, c| m.max(c.abs()));
    let mut z: Vec<Complex> = (0..n)
        .map(|k| {
            let ang = 0.4 + 2.0 * std::f64::consts::PI * k as f64 / n as f64;
            (0.9 * scale * ang.cos(), 0.9 * scale * ang.sin())
        })
        .collect();
    for _ in 0..500 {
        let mut delta = 0.0f64;
        for i in 0..n {
            let mut den = (1.0, 0.0);
            for j in 0..n {
                if i != j {
                    den = cmul(den, (z[i].0 - z[j].0, z[i].1 - z[j].1));
                }
            }
            let w = cdiv(eval(z[i]), den);
            z[i] = (z[i].0 - w.0, z[i].1 - w.1);
            delta = delta.max(w.0.abs() + w.1.abs());
        }
        if delta < 1e-15 * scale {
            break;
        }
    }
    z
}

/// ZOH matrices `(Φ, Γ)` of `m ẍ + c ẋ = u` over `ts`.
pub fn zoh(d: &SampledDrive) -> ([[f64; 2]; 2], [f64; 2]) {
    if d.c > 0.0 {
        let lam = d.c / d.m;
        let ome = -(-lam * d.ts).exp_m1(); // 1 − E
        ([[1.0, ome / lam], [0.0, 1.0 - ome]], [(d.ts - ome / lam) / d.c, ome / d.c])
    } else {
        ([[1.0, d.ts], [0.0, 1.0]], [d.ts * d.ts / (2.0 * d.m), d.ts / d.m])
    }
}

/// Characteristic polynomial coefficients (monic, highest first omitted) of the one-step
/// matrix of the frictionless loop.
pub fn characteristic(d: &SampledDrive) -> Vec<f64> {
    let (p, g) = zoh(d);
    let k = [d.kp, d.kd];
    if d.delay == 0 {
        let a =
            [[p[0][0] - g[0] * k[0], p[0][1] - g[0] * k[1]], [p[1][0] - g[1] * k[0], p[1][1] - g[1] * k[1]]];
        let tr = a[0][0] + a[1][1];
        let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
        vec![-tr, det]
    } else {
        // z = (x, v, u_pending): [[Φ, Γ], [−K, 0]]; det(zI − M) expanded.
        let (a, b, c, e) = (p[0][0], p[0][1], p[1][0], p[1][1]);
        let tr = a + e;
        let det_phi = a * e - b * c;
        // z³ − tr z² + (det Φ + K·Γ) z − (K·adj(Φ)·Γ)
        let kg = k[0] * g[0] + k[1] * g[1];
        let adj_g = [e * g[0] - b * g[1], -c * g[0] + a * g[1]];
        let k_adj_g = k[0] * adj_g[0] + k[1] * adj_g[1];
        vec![-tr, det_phi + kg, -k_adj_g]
    }
}

/// Eigenvalues of the one-step matrix.
pub fn eigenvalues(d: &SampledDrive) -> Vec<Complex> {
    let ch = characteristic(d);
    if ch.len() == 2 {
        let (b, c) = (ch[0], ch[1]);
        let disc = b * b - 4.0 * c;
        if disc >= 0.0 {
            let s = disc.sqrt();
            vec![((-b + s) / 2.0, 0.0), ((-b - s) / 2.0, 0.0)]
        } else {
            let s = (-disc).sqrt();
            vec![(-b / 2.0, s / 2.0), (-b / 2.0, -s / 2.0)]
        }
    } else {
        roots(&ch)
    }
}

/// Spectral radius of the one-step matrix (< 1: asymptotically stable without friction).
pub fn spectral_radius(d: &SampledDrive) -> f64 {
    eigenvalues(d).iter().map(|z| z.0.hypot(z.1)).fold(0.0, f64::max)
}

/// The dominant (largest-modulus) eigenvalue `(Re, Im)` of the one-step matrix; of a
/// conjugate pair, the one with `Im ≥ 0`.
pub fn dominant_eigenvalue(d: &SampledDrive) -> Complex {
    let z =
        eigenvalues(d)
            .iter()
            .copied()
            .fold((0.0, 0.0), |m: Complex, z| if z.0.hypot(z.1) > m.0.hypot(m.1) { z } else { m });
    (z.0, z.1.abs())
}

/// Damping ratio of the dominant (largest-modulus) eigenvalue, from `s = ln(z)/ts`:
/// `ζ = −Re s / |s|` (1 for a real positive eigenvalue inside the unit circle).
pub fn dominant_damping_ratio(d: &SampledDrive) -> f64 {
    let z = dominant_eigenvalue(d);
    let (r, phi) = (z.0.hypot(z.1), z.1.atan2(z.0));
    let s = (r.ln() / d.ts, phi / d.ts);
    let mag = s.0.hypot(s.1);
    if mag == 0.0 {
        0.0
    } else {
        -s.0 / mag
    }
}

/// Effective damping `c − kp ts/2` [N·s/m] (first-order effect of the hold).
pub fn effective_damping(d: &SampledDrive) -> f64 {
    d.c - d.kp * d.ts / 2.0
}

/// Neimark–Sacker boundary `P_NS(θ)` (P control, no delay, θ > 0).
pub fn p_neimark_sacker(theta: f64) -> f64 {
    let e = (-theta).exp();
    let ome = -(-theta).exp_m1();
    ome / (ome - theta * e)
}

/// Flip boundary `P_flip(θ)` (P control, no delay, θ > 0).
pub fn p_flip(theta: f64) -> f64 {
    let e = (-theta).exp();
    let ome = -(-theta).exp_m1();
    2.0 * (1.0 + e) / (theta * (1.0 + e) - 2.0 * ome)
}

/// Stable by the closed-form boundaries: `0 < P < min(P_NS, P_flip)`.
pub fn stable_closed_form(theta: f64, p: f64) -> bool {
    p > 0.0 && p < p_neimark_sacker(theta) && p < p_flip(theta)
}
