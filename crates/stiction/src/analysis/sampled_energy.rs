//! The energy the zero-order hold injects into a sampled P loop, sample by sample (the
//! dissertation's energetic view of stability, seeds/001 §3, eqs. 3.29-3.34).
//!
//! With `ξ = x − r` and the controller read as a fictitious spring of potential `U = ½ kp ξ²`,
//! the loop's energy is `E = ½ m v² + ½ kp ξ²`. Over sample `j` the held force `u_j` does the
//! work `u_j Δξ`, while the spring it stands for would have done `−ΔU`; the difference
//!
//! `ΔE_zoh,j = u_j (ξ_{j+1} − ξ_j) + ½ kp (ξ_{j+1}² − ξ_j²)`
//!
//! is what the hold injects. Without delay `u_j = −kp ξ_j` and it is `½ kp (ξ_{j+1} − ξ_j)²
//! ≥ 0`: the hold always feeds the loop, and the energy falls only while friction and viscous
//! damping dissipate more, `D_j = ΔE_zoh,j − (E_{j+1} − E_j)`. States come from the exact map
//! ([`SampledDrive::iterate`]), so the figures are exact to rounding.

use super::sampled_map::{MapState, SampledDrive};
use serde::Serialize;

/// The energy ledger of the first samples of a sampled P loop.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ZohEnergy {
    /// Samples booked.
    pub samples: usize,
    /// `E = ½ m v² + ½ kp ξ²` at the start [J].
    pub initial: f64,
    /// `E` after the last booked sample [J].
    #[serde(rename = "final")]
    pub final_: f64,
    /// Energy the hold injected over the booked samples [J].
    pub injected: f64,
    /// Energy friction and viscous damping dissipated over them [J].
    pub dissipated: f64,
    /// `ΔE_zoh,j` of the first samples (at most [`KEPT`]) [J].
    pub injected_per_sample: Vec<f64>,
    /// `D_j` of the first samples [J].
    pub dissipated_per_sample: Vec<f64>,
}

/// Samples whose values are listed (the totals cover all).
pub const KEPT: usize = 500;

/// The ledger of `n` samples from `(ξ0, v0)` at rest of the hold (no pending force); `None`
/// for PD control (`kd ≠ 0`), where the held force also stands for a damper and the split
/// into spring and damper work needs the velocity integral, not the samples.
pub fn zoh_energy(d: &SampledDrive, x0: f64, v0: f64, n: usize) -> Option<ZohEnergy> {
    if d.kd != 0.0 {
        return None;
    }
    let energy = |s: &MapState| 0.5 * d.m * s.v * s.v + 0.5 * d.kp * s.x * s.x;
    let mut s = MapState { x: x0, v: v0, pending: 0.0 };
    let initial = energy(&s);
    let (mut prev, mut e_prev) = (s, initial);
    let mut out = ZohEnergy {
        samples: 0,
        initial,
        final_: initial,
        injected: 0.0,
        dissipated: 0.0,
        injected_per_sample: Vec::new(),
        dissipated_per_sample: Vec::new(),
    };
    d.iterate(&mut s, n, |_, st, iv| {
        let dx = st.x - prev.x;
        let inj = iv.u * dx + 0.5 * d.kp * (st.x + prev.x) * dx;
        let e = energy(&st);
        let dis = inj - (e - e_prev);
        out.samples += 1;
        out.injected += inj;
        out.dissipated += dis;
        if out.injected_per_sample.len() < KEPT {
            out.injected_per_sample.push(inj);
            out.dissipated_per_sample.push(dis);
        }
        (prev, e_prev) = (st, e);
        true
    });
    out.final_ = e_prev;
    Some(out)
}
