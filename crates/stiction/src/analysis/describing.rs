//! The describing-function prediction of a sine-driven inertia with Coulomb (plus viscous)
//! friction, `J ẇ + D w + Fc sgn w = A sin ωt` — the lecture's first-order drive (seeds/000,
//! Part I) and a free mass (`k = 0`) — for reading a simulated frequency response against.
//!
//! The describing function of the relay `Fc sgn w` for `w = W sin(ωt + φ)` is the real gain
//! `N(W) = 4 Fc / (π W)`. Balancing the first harmonic, `(jωJ + D + N(W)) W e^{jφ} = A`, so
//! `(D W + c)² + (ωJ W)² = A²` with `c = 4 Fc/π`, whose positive root is
//!
//! `W = (−D c + sqrt(D² c² − (D² + ω²J²)(c² − A²))) / (D² + ω²J²)`,
//!
//! and `φ = −atan2(ωJ W, D W + c)`. For `A ≤ c` there is no positive root: the harmonic
//! balance predicts no motion (the true response may still slip in short bursts, since the
//! peak force `A` exceeds `Fc` when `A > Fc`). The prediction ignores stiction (`Fs > Fc`)
//! and the stuck phases of the true response, which is where it goes wrong: at low
//! frequency the drive sticks for part of each period and the output is far from a sine.

/// One predicted frequency point of the velocity response.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct DfPoint {
    /// Angular frequency ω [rad/s].
    pub omega: f64,
    /// Predicted gain `W/A` (0 where no motion is predicted).
    pub gain: f64,
    /// Predicted phase of the velocity [rad].
    #[serde(rename = "phase_rad")]
    pub phase: f64,
    /// Whether the harmonic balance has a moving solution (`A > 4 Fc/π`).
    pub moving: bool,
}

/// A prediction over frequency, with the parameters it used.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DescribingFunction {
    /// Inertia `J` [kg or kg m²].
    pub j: f64,
    /// Linear damping `D` (plant damping plus viscous friction) [N s/m or N m s/rad].
    pub d: f64,
    /// Coulomb level `Fc` [N or N m].
    pub fc: f64,
    /// The predicted points.
    pub points: Vec<DfPoint>,
}

/// The predicted first-harmonic velocity amplitude `W` and phase of `J ẇ + D w + Fc sgn w =
/// A sin ωt`, or `None` where the balance has no moving solution.
pub fn coulomb_first_order(j: f64, d: f64, fc: f64, a: f64, omega: f64) -> Option<(f64, f64)> {
    let c = 4.0 * fc / std::f64::consts::PI;
    if a <= c {
        return None;
    }
    let q = d * d + omega * omega * j * j;
    let disc = d * d * c * c - q * (c * c - a * a);
    let w = (-d * c + disc.sqrt()) / q;
    Some((w, -(omega * j * w).atan2(d * w + c)))
}

/// The prediction at each frequency, as a gain relative to `a`.
pub fn coulomb_first_order_response(j: f64, d: f64, fc: f64, a: f64, omegas: &[f64]) -> Vec<DfPoint> {
    omegas
        .iter()
        .map(|&omega| match coulomb_first_order(j, d, fc, a, omega) {
            Some((w, phase)) => DfPoint { omega, gain: w / a, phase, moving: true },
            None => DfPoint { omega, gain: 0.0, phase: 0.0, moving: false },
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_amplitude_satisfies_the_harmonic_balance_and_its_limits() {
        let (j, d, fc, a) = (2.0, 0.5, 0.3, 1.7);
        for omega in [0.01, 0.3, 1.0, 7.0, 100.0] {
            let (w, phi) = coulomb_first_order(j, d, fc, a, omega).unwrap();
            // |(jωJ + D + N(W)) W| = A with N(W) = 4Fc/(πW)
            let n = 4.0 * fc / (std::f64::consts::PI * w);
            let lhs = w * ((d + n).powi(2) + (omega * j).powi(2)).sqrt();
            assert!((lhs - a).abs() < 1e-12 * a, "{omega}: {lhs} vs {a}");
            assert!((phi + (omega * j).atan2(d + n)).abs() < 1e-12);
        }
        // without friction: the linear first-order response A / |jωJ + D|
        let (w, phi) = coulomb_first_order(j, d, 0.0, a, 3.0).unwrap();
        assert!((w - a / (d * d + 9.0 * j * j).sqrt()).abs() < 1e-12);
        assert!((phi + (3.0 * j).atan2(d)).abs() < 1e-12);
        // at high frequency the relay's harmonic N(W) W = 4Fc/π stays in quadrature with the
        // inertia's: W -> sqrt(A² − (4Fc/π)²)/(ωJ), the phase -> −atan2(ωJW, c) -> −acos(c/A)
        let c = 4.0 * fc / std::f64::consts::PI;
        let (w, phi) = coulomb_first_order(j, d, fc, a, 1e6).unwrap();
        assert!((w * 1e6 * j / (a * a - c * c).sqrt() - 1.0).abs() < 1e-5);
        assert!((phi + (c / a).acos()).abs() < 1e-5);
        // below the relay's equivalent amplitude 4Fc/π there is no moving balance
        assert!(coulomb_first_order(j, d, 1.0, 4.0 / std::f64::consts::PI, 1.0).is_none());
        assert!(coulomb_first_order(j, d, 1.0, 1.28, 1.0).is_some());
    }
}
