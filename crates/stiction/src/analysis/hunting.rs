//! Hunting predicted by harmonic balance: a mass `m` (spring `k` to ground) under continuous
//! PID control with friction `F(v)` in the loop,
//!
//! `m ẍ + k x = −Kp e − Ki ∫e − Kd ẋ − F`,  `e = x − r`,
//!
//! has, from the friction force to the velocity, the linear part `V = −G(s) F` with
//!
//! `G(s) = s² / (m s³ + Kd s² + (Kp + k) s + Ki)`,
//!
//! and a sustained oscillation `v = A sin ωt` balances its first harmonic where
//! `1 + G(jω) N(A, ω) = 0`, i.e. `G(jω) = −1/N` (the lecture's and python-control's
//! describing-function analysis). For a memoryless law `N` is real and positive, so `G(jω)`
//! must be real and negative: at `ω² = (Kp + k)/m`, where `G = −ω²/(Ki − Kd ω²)`, which needs
//! `Ki m > Kd (Kp + k)` — exactly Routh's condition for the linear loop to be unstable. The
//! amplitude solves `N(A) = Ki/ω² − Kd`. For a dynamic law (LuGre) `N` is complex and the two
//! real equations are solved by Newton in `(ln A, ln ω)` from the static solution.
//!
//! The prediction assumes a nearly sinusoidal velocity; a loop that sticks for part of each
//! period (stick-slip hunting with `Fs > Fc`, the LuGre paper's Figs. 7-8) is outside it: the
//! harmonic balance then finds no solution although the simulated loop hunts.

use super::nonlinearity_df::Gain;

/// The loop's linear part.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidLoop {
    /// Mass [kg].
    pub m: f64,
    /// Spring to ground [N/m].
    pub k: f64,
    /// Proportional gain [N/m].
    pub kp: f64,
    /// Integral gain [N/(m s)].
    pub ki: f64,
    /// Derivative (velocity) gain [N s/m].
    pub kd: f64,
}

/// A predicted hunting cycle.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Prediction {
    /// Angular frequency ω [rad/s].
    pub omega: f64,
    /// Period `2π/ω` [s].
    pub period_s: f64,
    /// Velocity amplitude `A` [m/s].
    pub velocity_amplitude: f64,
    /// Position amplitude `A/ω` [m].
    pub position_amplitude: f64,
    /// `N` at the solution.
    pub n: Gain,
    /// Loeb's criterion for the static balance: the cycle is stable where `N` grows with `A`
    /// (a larger swing then meets more friction than the loop's deficit of damping), unstable
    /// where it falls (Coulomb's `4Fc/(πA)`: the cycle bounds the basin of the rest states and
    /// larger swings grow). `None` for the dynamic balance.
    pub stable: Option<bool>,
}

impl Prediction {
    fn at(omega: f64, a: f64, n: Gain) -> Self {
        Prediction {
            omega,
            period_s: 2.0 * std::f64::consts::PI / omega,
            velocity_amplitude: a,
            position_amplitude: a / omega,
            n,
            stable: None,
        }
    }
}

/// The curves of [`PidLoop::balance_picture`].
#[derive(Debug, Clone, PartialEq)]
pub struct BalancePicture {
    /// Frequencies of `g` [rad/s].
    pub omegas: Vec<f64>,
    /// `G(jω)` at each frequency [s/kg].
    pub g: Vec<Gain>,
    /// `−1/N(A)` [s/kg].
    pub locus: Vec<Gain>,
    /// Largest `|G(jω)|` [s/kg].
    pub reach: f64,
}

impl PidLoop {
    /// `G(jω)`.
    pub fn g(&self, omega: f64) -> Gain {
        let w2 = omega * omega;
        // G = −ω² / (Ki − Kd ω² + j ω (Kp + k − m ω²))
        let (re, im) = (self.ki - self.kd * w2, omega * (self.kp + self.k - self.m * w2));
        let d = re * re + im * im;
        Gain { re: -w2 * re / d, im: w2 * im / d }
    }

    /// The picture of the balance: `G(jω)` at 601 frequencies over `ω0/30 .. 30 ω0` (`ω0² =
    /// (Kp + k)/m`, the phase crossover), and the locus `−1/N(A)` of a law's `n(A)` over
    /// `A = a_mid·10⁻³ .. a_mid·10³` where `|−1/N|` stays within twice the curve's reach.
    pub fn balance_picture(&self, n: impl Fn(f64) -> Gain, a_mid: f64) -> BalancePicture {
        let w0 = ((self.kp + self.k) / self.m).sqrt();
        let omegas: Vec<f64> = (0..=600).map(|k| w0 / 30.0 * 900f64.powf(k as f64 / 600.0)).collect();
        let g: Vec<Gain> = omegas.iter().map(|&w| self.g(w)).collect();
        let reach = g.iter().fold(0.0f64, |m, g| m.max(g.re.hypot(g.im)));
        let locus = (0..=600)
            .map(|k| {
                let nv = n(a_mid * 1e-3 * 1e6f64.powf(k as f64 / 600.0));
                let d = nv.re * nv.re + nv.im * nv.im;
                Gain { re: -nv.re / d, im: nv.im / d }
            })
            .filter(|p| p.re.hypot(p.im) <= 2.0 * reach)
            .collect();
        BalancePicture { omegas, g, locus, reach }
    }

    /// Whether the loop without friction is asymptotically stable (Routh for the cubic
    /// `m s³ + Kd s² + (Kp + k) s + Ki`).
    pub fn linear_stable(&self) -> bool {
        self.kd > 0.0
            && self.kp + self.k > 0.0
            && self.ki > 0.0
            && self.kd * (self.kp + self.k) > self.m * self.ki
            || self.ki == 0.0 && self.kd > 0.0 && self.kp + self.k > 0.0
    }

    /// The phase crossover `ω² = (Kp + k)/m` and the real `N` the balance needs there,
    /// `Ki/ω² − Kd`; `None` where no positive `N` balances (`Ki m ≤ Kd (Kp + k)`).
    pub fn static_target(&self) -> Option<(f64, f64)> {
        let w2 = (self.kp + self.k) / self.m;
        let n = self.ki / w2 - self.kd;
        (w2 > 0.0 && n > 0.0).then(|| (w2.sqrt(), n))
    }

    /// Every amplitude in `[a_lo, a_hi]` where a memoryless law's real `N(A)` balances the
    /// loop (sign changes on a logarithmic grid of 400 points, refined by bisection to 1e-13).
    pub fn predict_static(&self, n: impl Fn(f64) -> f64, a_lo: f64, a_hi: f64) -> Vec<Prediction> {
        self.predict_static_scanned(&n, &n, a_lo, a_hi)
    }

    /// [`Self::predict_static`] with the grid's signs from a cheaper `scan` of `N(A)` (e.g.
    /// [`crate::analysis::nonlinearity_df::memoryless_rough`]): where the scan's `N(A) − c` is
    /// within 1e-3 of `max(|c|, |N|)` of zero, `n` itself is evaluated, so a scan that errs by
    /// less than that (the rough quadrature: ~1e-6) gives the same signs, the same brackets,
    /// the same bisection and the same amplitudes as `n` alone. Why: the grid was 90 % of the
    /// `N(A)` evaluations of `pid_coulomb_df_cycle` (401 quadratures of 20 000 nodes).
    pub fn predict_static_scanned(
        &self,
        n: impl Fn(f64) -> f64,
        scan: impl Fn(f64) -> f64,
        a_lo: f64,
        a_hi: f64,
    ) -> Vec<Prediction> {
        let Some((omega, target)) = self.static_target() else { return Vec::new() };
        let f = |a: f64| n(a) - target;
        let grid: Vec<f64> = (0..=400).map(|k| a_lo * (a_hi / a_lo).powf(k as f64 / 400.0)).collect();
        // each grid point once (an `N(A)` is a 20 000-node quadrature)
        let values: Vec<f64> = grid
            .iter()
            .map(|&a| {
                let ns = scan(a);
                let r = ns - target;
                if r.abs() <= 1e-3 * target.abs().max(ns.abs()) || !r.is_finite() {
                    f(a)
                } else {
                    r
                }
            })
            .collect();
        let mut out = Vec::new();
        for (w, fw) in grid.windows(2).zip(values.windows(2)) {
            let (mut lo, mut hi) = (w[0], w[1]);
            let (flo, fhi) = (fw[0], fw[1]);
            if !(flo.is_finite() && fhi.is_finite()) || flo.signum() == fhi.signum() {
                continue;
            }
            for _ in 0..200 {
                let mid = (lo * hi).sqrt();
                if f(mid).signum() == flo.signum() {
                    lo = mid;
                } else {
                    hi = mid;
                }
                if hi - lo <= 1e-13 * hi {
                    break;
                }
            }
            let a = (lo * hi).sqrt();
            let stable = Some(f(a * (1.0 + 1e-6)) > f(a * (1.0 - 1e-6)));
            out.push(Prediction { stable, ..Prediction::at(omega, a, Gain { re: n(a), im: 0.0 }) });
        }
        out
    }

    /// Newton on `1 + G(jω) N(A, ω) = 0` in `(ln A, ln ω)` from `(a0, omega0)`, with `N` of a
    /// dynamic law (`None`: it could not be evaluated); forward differences of relative step
    /// `fd`. Converged when `|1 + G N| < tol`; `None` after `max_iter` or a failed evaluation.
    pub fn predict_dynamic(
        &self,
        n: impl Fn(f64, f64) -> Option<Gain>,
        (a0, omega0): (f64, f64),
        fd: f64,
        tol: f64,
        max_iter: usize,
    ) -> Option<Prediction> {
        let residual = |p: [f64; 2]| -> Option<(Gain, [f64; 2])> {
            let (a, w) = (p[0].exp(), p[1].exp());
            let nv = n(a, w)?;
            let g = self.g(w);
            Some((nv, [1.0 + g.re * nv.re - g.im * nv.im, g.re * nv.im + g.im * nv.re]))
        };
        let mut p = [a0.ln(), omega0.ln()];
        for _ in 0..max_iter {
            let (nv, r) = residual(p)?;
            if r[0].hypot(r[1]) < tol {
                return Some(Prediction::at(p[1].exp(), p[0].exp(), nv));
            }
            let mut jac = [[0.0; 2]; 2];
            for k in 0..2 {
                let mut q = p;
                q[k] += fd;
                let (_, rq) = residual(q)?;
                jac[0][k] = (rq[0] - r[0]) / fd;
                jac[1][k] = (rq[1] - r[1]) / fd;
            }
            let det = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0];
            if det == 0.0 || !det.is_finite() {
                return None;
            }
            let dx =
                [(r[0] * jac[1][1] - r[1] * jac[0][1]) / det, (r[1] * jac[0][0] - r[0] * jac[1][0]) / det];
            // damped: at most a factor e in A or ω per step
            let scale = 1.0f64.min(1.0 / dx[0].abs().max(dx[1].abs()).max(1e-300));
            p = [p[0] - scale * dx[0], p[1] - scale * dx[1]];
        }
        None
    }
}
