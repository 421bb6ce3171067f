//! The dissertation's peak-to-peak map of sampled P/PD control with Coulomb friction and its
//! "virtual sampling time" (seeds/001, "Critical initial conditions"; Budai et al.,
//! Nonlinear Dyn. 2017/2019), rebuilt from the exact one-step map.
//!
//! While the mass slides one way the friction force is a constant `F s`, so the sampled loop
//! `z_{j+1} = A z_j + Γ(−F s)`, `z = (x, ẋ)`, is affine with the fixed point
//! `z_c = (−s F/kp, 0)`: `z_j − z_c = A^j (z_0 − z_c)`. The frictionless one-step matrix
//! `A = Φ − Γ K` has the dominant pair `ρ e^{±iϑ}`, and every real 2×2 matrix with such a
//! pair is `A = ρ (cos ϑ I + sin ϑ J)`, `J² = −I`, so `A^n = −ρ^n I` exactly when `n ϑ = π`.
//! For such a sample period — the *virtual sampling time* `tv`, the one nearest `ts` with
//! `ϑ(tv) = π/n`, `n = round(π/ϑ(ts))` — a start at rest on a peak `X > F/kp` slides for
//! exactly `n` samples and comes to rest again on a sample instant at the mirrored peak
//! (its velocity keeps one sign in between: at the samples it is `ρ^j` times a sine of `jϑ`,
//! between them monotone), where
//!
//! `|X_{k+1}| = q (|X_k| − f) − f`,  `q = ρ^n`,  `f = F/kp`
//!
//! (while that is positive; else the next peak is on the same side, inside the dead zone),
//! and the contact sticks for good once `|X_k| ≤ f` (`|kp X_k| ≤ F`). With `q > 1` (the
//! frictionless loop unstable) the map has the unstable fixed point
//! `X* = f (q + 1)/(q − 1)`: starts below it decay into the dead zone, starts above it grow.
//! At `ts = tv` this is exact — `X*` is a periodic orbit of the exact map of period `2n`
//! samples — and it is the exact map's critical amplitude from rest. Its reversals fall on
//! sample instants, where the map is not smooth: along the rest line `ẋ = 0` the `2n`-sample
//! map grows deviations by `q²`, across it (a reversal just before or after the sample) it is
//! nearly neutral (tests/all/peak_map.rs: multiplier ≈ 1 from the stroboscopic shooting of the
//! general simulator, which still finds `X*` to 1e-10). At any other `ts` the peaks fall between samples and `q = ρ^{π/ϑ}` (the half-cycle
//! growth of the sampled oscillation, `π/ϑ` steps) gives the quasi-analytic amplitude that the
//! exact critical amplitude zigzags about (tests/all/peak_map.rs measures how far).

use super::sampled_map::SampledDrive;
use super::sampled_stability::characteristic;
use serde::Serialize;

/// The peak-to-peak map of a drive.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PeakMap {
    /// Sample period the map is for [s].
    pub ts: f64,
    /// Modulus `ρ` of the dominant eigenvalue of the one-step matrix.
    pub rho: f64,
    /// Its argument `ϑ` [rad per sample].
    pub theta: f64,
    /// Samples per half vibration, `π/ϑ` (an integer at the virtual sampling time).
    pub half_steps: f64,
    /// Growth of a peak's distance from the sliding equilibrium per half vibration, `q = ρ^{π/ϑ}`.
    pub q: f64,
    /// Half-width of the dead zone `f = F/kp` [m].
    pub dead_zone: f64,
    /// The unstable fixed point `X* = f (q + 1)/(q − 1)` [m] (`None` unless `q > 1`).
    pub critical: Option<f64>,
}

impl PeakMap {
    /// The next peak from a peak at `x` [m], signed: `x_c − q (x − x_c)` about the sliding
    /// equilibrium `x_c = f sgn x` (on the other side while `q (|x| − f) > f`; `None`: it sticks
    /// at `x`, `|x| ≤ f`).
    pub fn next_peak(&self, x: f64) -> Option<f64> {
        let xc = self.dead_zone.copysign(x);
        (x.abs() > self.dead_zone).then_some(xc - self.q * (x - xc))
    }
}

/// `(ρ, ϑ)` of the dominant pair of the one-step matrix, or why there is none.
fn rotation(d: &SampledDrive) -> Result<(f64, f64), String> {
    let ch = characteristic(d);
    let (tr, det) = (-ch[0], ch[1]);
    if tr * tr >= 4.0 * det {
        return Err(format!("the one-step matrix has real eigenvalues at ts = {} s: no vibration", d.ts));
    }
    let rho = det.sqrt();
    Ok((rho, (tr / (2.0 * rho)).clamp(-1.0, 1.0).acos()))
}

fn supported(d: &SampledDrive) -> Result<(), String> {
    d.validate().map_err(|e| e.to_string())?;
    if d.delay != 0 {
        return Err("the peak-to-peak map needs delay = 0 (with a delay the loop is third order)".into());
    }
    if d.asymmetric() {
        return Err("the peak-to-peak map needs symmetric friction (f_neg = f); shift the origin by \
                    -(f - f_neg)/2kp to map an asymmetric drive onto one"
            .into());
    }
    if d.kp <= 0.0 {
        return Err(format!("kp = {} N/m: the peak-to-peak map needs kp > 0", d.kp));
    }
    Ok(())
}

/// The map at the drive's own `ts`, with `q = ρ^{π/ϑ}` (quasi-analytic between samples).
pub fn peak_map(d: &SampledDrive) -> Result<PeakMap, String> {
    supported(d)?;
    let (rho, theta) = rotation(d)?;
    Ok(assemble(d, rho, theta, std::f64::consts::PI / theta))
}

fn assemble(d: &SampledDrive, rho: f64, theta: f64, half_steps: f64) -> PeakMap {
    let q = rho.powf(half_steps);
    let f = d.f / d.kp;
    PeakMap {
        ts: d.ts,
        rho,
        theta,
        half_steps,
        q,
        dead_zone: f,
        critical: (q > 1.0).then(|| f * (q + 1.0) / (q - 1.0)),
    }
}

/// The virtual sampling time: the drive with `ts` replaced by the `tv` nearest it at which a
/// half vibration takes a whole number `n = round(π/ϑ(ts))` of samples, and its map (exact:
/// `half_steps = n`, `q = ρ(tv)^n`). `ϑ` is found by bisection on `ts` (it grows with `ts`
/// while the eigenvalues stay complex; a bracket that does not is refused).
pub fn virtual_sampling(d: &SampledDrive) -> Result<(SampledDrive, PeakMap), String> {
    supported(d)?;
    let (_, theta) = rotation(d)?;
    let n = (std::f64::consts::PI / theta).round().max(2.0);
    let target = std::f64::consts::PI / n;
    let at = |ts: f64| rotation(&SampledDrive { ts, ..*d }).map(|r| r.1 - target);
    let (mut lo, mut hi) = (d.ts, d.ts);
    for _ in 0..200 {
        if at(lo)? <= 0.0 {
            break;
        }
        lo /= 1.05;
    }
    for _ in 0..200 {
        if at(hi)? >= 0.0 {
            break;
        }
        hi *= 1.05;
    }
    if at(lo)? > 0.0 || at(hi)? < 0.0 {
        return Err(format!("no sample period near {} s makes a half vibration {n} samples", d.ts));
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if at(mid)? < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let v = SampledDrive { ts: 0.5 * (lo + hi), ..*d };
    let (rho, theta) = rotation(&v)?;
    Ok((v, assemble(&v, rho, theta, n)))
}
