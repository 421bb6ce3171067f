//! The Rosenbrock(-W) methods as data: ROS34PW2 (Rang & Angermann 2005) and RODASP
//! (Steinebach 1995), in the `(α, γ, b, b̂)` form the stepper (`rosenbrock.rs`) reads.

/// Coefficients of a Rosenbrock(-W) method in the standard `(α, γ, b, b̂)` form.
#[derive(Debug, Clone, Copy)]
pub struct RosenbrockTableau {
    /// Stage count.
    pub stages: usize,
    /// Diagonal `γ`.
    pub gamma: f64,
    /// `α_ij`, row-major `s×s`, strictly lower.
    pub alpha: &'static [f64],
    /// `γ_ij`, row-major `s×s`, strictly lower (diagonal is `gamma`).
    pub gamma_ij: &'static [f64],
    /// Weights `b_i`.
    pub b: &'static [f64],
    /// Embedded weights `b̂_i`.
    pub b_hat: &'static [f64],
    /// Order of `b`.
    pub order: u32,
    /// Order of `b̂`.
    pub embedded_order: u32,
    /// A W-method keeps its order with any Jacobian approximation, so a Jacobian may be
    /// carried over a few steps; otherwise it is evaluated at every step.
    pub w_method: bool,
}

/// ROS34PW2 (Rang & Angermann 2005, Table 4.1).
#[rustfmt::skip]
#[allow(clippy::excessive_precision)] // the digits as published
pub static ROS34PW2: RosenbrockTableau = RosenbrockTableau {
    stages: 4,
    gamma: 4.3586652150845900e-01,
    alpha: &[0.0, 0.0, 0.0, 0.0,
             8.7173304301691801e-01, 0.0, 0.0, 0.0,
             8.4457060015369423e-01, -1.1299064236484185e-01, 0.0, 0.0,
             0.0, 0.0, 1.0, 0.0],
    gamma_ij: &[0.0, 0.0, 0.0, 0.0,
                -8.7173304301691801e-01, 0.0, 0.0, 0.0,
                -9.0338057013044082e-01, 5.4180672388095326e-02, 0.0, 0.0,
                2.4212380706095346e-01, -1.2232505839045147e+00, 5.4526025533510214e-01, 0.0],
    b: &[2.4212380706095346e-01, -1.2232505839045147e+00, 1.5452602553351020e+00, 4.3586652150845900e-01],
    b_hat: &[3.7810903145819369e-01, -9.6042292212423178e-02, 5.0e-01, 2.1793326075422950e-01],
    order: 3,
    embedded_order: 2,
    w_method: true,
};

/// RODASP (G. Steinebach, "Order-reduction of ROW-methods for DAEs and method of lines
/// applications", Preprint 1741, TH Darmstadt, 1995): 6 stages, order 4 with an embedded
/// order-3 solution, L-stable and stiffly accurate (`b` is the last row of `β = α + Γ`, `b̂`
/// the fifth), built to keep its order on stiff problems where RODAS4 loses it. Not a
/// W-method: it needs the Jacobian at every step. Coefficients as published in the
/// `(α, β)` form; `γ_ij = β_ij − α_ij`.
#[rustfmt::skip]
pub static RODASP: RosenbrockTableau = RosenbrockTableau {
    stages: 6,
    gamma: RODASP_G,
    alpha: &RODASP_ALPHA,
    gamma_ij: &RODASP_GAMMA,
    b: &beta_row(5),
    b_hat: &beta_row(4),
    order: 4,
    embedded_order: 3,
    w_method: false,
};

/// RODASP's `β_ij` (strictly lower), from which `γ_ij = β_ij − α_ij`.
#[rustfmt::skip]
#[allow(clippy::excessive_precision)] // the digits as published
const RODASP_BETA: [f64; 36] = [
    0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    -0.049392, -0.014112, 0.0, 0.0, 0.0, 0.0,
    -0.4820494693877561, -0.1008795555555556, 0.9267290249433117, 0.0, 0.0, 0.0,
    -1.764437648774483, -0.4747565572063027, 2.369691846915802, 0.6195023590649829, 0.0, 0.0,
    -8.0368370789113464e-2, -5.6490613592447572e-2, 0.4882856300427991, 0.5057162114816189, -0.1071428571428569, 0.0,
];

/// Row `i` of RODASP's `β` with `γ` on the diagonal: `b` is the last row (stiffly accurate),
/// `b̂` the one before, as published.
const fn beta_row(i: usize) -> [f64; 6] {
    let mut r = [0.0; 6];
    let mut j = 0;
    while j < i {
        r[j] = RODASP_BETA[i * 6 + j];
        j += 1;
    }
    r[i] = RODASP_G;
    r
}

/// RODASP's diagonal `γ`.
const RODASP_G: f64 = 0.25;

/// `γ_ij = β_ij − α_ij` of RODASP, computed at compile time.
const RODASP_GAMMA: [f64; 36] = {
    let mut g = [0.0; 36];
    let a = RODASP_ALPHA;
    let mut i = 0;
    while i < 36 {
        g[i] = RODASP_BETA[i] - a[i];
        i += 1;
    }
    g
};

#[rustfmt::skip]
#[allow(clippy::excessive_precision)] // the digits as published
const RODASP_ALPHA: [f64; 36] = [
    0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    0.75, 0.0, 0.0, 0.0, 0.0, 0.0,
    8.6120400814152190e-2, 0.1238795991858478, 0.0, 0.0, 0.0, 0.0,
    0.7749345355073236, 0.1492651549508680, -0.2941996904581916, 0.0, 0.0, 0.0,
    5.308746682646142, 1.330892140037269, -5.374137811655562, -0.2655010110278497, 0.0, 0.0,
    -1.764437648774483, -0.4747565572063027, 2.369691846915802, 0.6195023590649829, 0.25, 0.0,
];
