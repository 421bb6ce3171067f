//! Explicit Runge–Kutta methods as data (Butcher tableaus).

/// An explicit Butcher tableau: `c`, strictly lower-triangular `a` (row-major, `s×s`), weights
/// `b`, optional embedded weights `b_hat`, FSAL flag, optional DOPRI-type dense weights.
#[derive(Debug, Clone, Copy)]
pub struct Tableau {
    /// Method name (messages of the tableau tests).
    #[cfg_attr(not(test), allow(dead_code))]
    pub name: &'static str,
    /// Stage count `s`.
    pub stages: usize,
    /// Nodes `c_i`.
    pub c: &'static [f64],
    /// Coefficients `a_ij`, row-major `s×s` (only `j < i` used).
    pub a: &'static [f64],
    /// Weights `b_i`.
    pub b: &'static [f64],
    /// Embedded weights `b̂_i` (adaptive methods).
    pub b_hat: Option<&'static [f64]>,
    /// Order of `b`.
    pub order: u32,
    /// Order of `b̂`.
    pub embedded_order: u32,
    /// First stage of the next step equals the last stage of this one (`c_s = 1`, `a_s = b`).
    pub fsal: bool,
    /// Dense-output weights `d_i` of the DOPRI5 continuous extension (Hairer, Nørsett,
    /// Wanner I, II.6), `None` for cubic Hermite.
    pub dense: Option<&'static [f64]>,
}

/// Explicit Euler.
pub static EULER: Tableau = Tableau {
    name: "euler",
    stages: 1,
    c: &[0.0],
    a: &[0.0],
    b: &[1.0],
    b_hat: None,
    order: 1,
    embedded_order: 0,
    fsal: false,
    dense: None,
};

/// Heun's method (explicit trapezoid).
pub static HEUN: Tableau = Tableau {
    name: "heun",
    stages: 2,
    c: &[0.0, 1.0],
    a: &[0.0, 0.0, 1.0, 0.0],
    b: &[0.5, 0.5],
    b_hat: None,
    order: 2,
    embedded_order: 0,
    fsal: false,
    dense: None,
};

/// Classical fourth-order Runge–Kutta.
pub static RK4: Tableau = Tableau {
    name: "rk4",
    stages: 4,
    c: &[0.0, 0.5, 0.5, 1.0],
    #[rustfmt::skip]
    a: &[0.0, 0.0, 0.0, 0.0,
         0.5, 0.0, 0.0, 0.0,
         0.0, 0.5, 0.0, 0.0,
         0.0, 0.0, 1.0, 0.0],
    b: &[1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0],
    b_hat: None,
    order: 4,
    embedded_order: 0,
    fsal: false,
    dense: None,
};

/// Bogacki–Shampine 3(2) (Appl. Math. Lett. 2(4), 1989), FSAL.
pub static BS3: Tableau = Tableau {
    name: "bs3",
    stages: 4,
    c: &[0.0, 0.5, 0.75, 1.0],
    #[rustfmt::skip]
    a: &[0.0, 0.0, 0.0, 0.0,
         0.5, 0.0, 0.0, 0.0,
         0.0, 0.75, 0.0, 0.0,
         2.0 / 9.0, 1.0 / 3.0, 4.0 / 9.0, 0.0],
    b: &[2.0 / 9.0, 1.0 / 3.0, 4.0 / 9.0, 0.0],
    b_hat: Some(&[7.0 / 24.0, 0.25, 1.0 / 3.0, 0.125]),
    order: 3,
    embedded_order: 2,
    fsal: true,
    dense: None,
};

/// Dormand–Prince 5(4) (J. Comput. Appl. Math. 6, 1980), FSAL, with the continuous
/// extension of DOPRI5.
pub static DP5: Tableau = Tableau {
    name: "dp5",
    stages: 7,
    c: &[0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0],
    #[rustfmt::skip]
    a: &[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
         0.2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
         3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0, 0.0,
         44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0, 0.0,
         19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0, 0.0,
         9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0, 0.0,
         35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0, 0.0],
    b: &[35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0, 0.0],
    b_hat: Some(&[
        5179.0 / 57600.0,
        0.0,
        7571.0 / 16695.0,
        393.0 / 640.0,
        -92097.0 / 339200.0,
        187.0 / 2100.0,
        1.0 / 40.0,
    ]),
    order: 5,
    embedded_order: 4,
    fsal: true,
    dense: Some(&[
        -12715105075.0 / 11282082432.0,
        0.0,
        87487479700.0 / 32700410799.0,
        -10690763975.0 / 1880347072.0,
        701980252875.0 / 199316789632.0,
        -1453857185.0 / 822651844.0,
        69997945.0 / 29380423.0,
    ]),
};

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn tableaus_are_consistent() {
        for t in [&EULER, &HEUN, &RK4, &BS3, &DP5] {
            let s = t.stages;
            assert!((t.b.iter().sum::<f64>() - 1.0).abs() < 1e-14, "{}", t.name);
            if let Some(bh) = t.b_hat {
                assert!((bh.iter().sum::<f64>() - 1.0).abs() < 1e-14, "{}", t.name);
            }
            for i in 0..s {
                let row: f64 = t.a[i * s..i * s + i].iter().sum();
                assert!((row - t.c[i]).abs() < 1e-14, "{} row {i}", t.name);
            }
            // second-order condition sum b_i c_i = 1/2 for order >= 2
            if t.order >= 2 {
                let bc: f64 = (0..s).map(|i| t.b[i] * t.c[i]).sum();
                assert!((bc - 0.5).abs() < 1e-14, "{}", t.name);
            }
        }
    }
}
