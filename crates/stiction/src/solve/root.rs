//! Bracketed root finding (Illinois variant of regula falsi) for event location.

/// Locate the zero of `g` in `[a, b]` where `g(a) >= 0 > g(b)`. Returns the point `b*` at the
/// guard-violating side of a bracket no wider than `4 ε max(|a|, |b|, 1)`; `g` is assumed
/// continuous (it is evaluated on the stepper's dense output).
pub fn locate(mut g: impl FnMut(f64) -> f64, mut a: f64, mut b: f64, mut ga: f64, mut gb: f64) -> f64 {
    debug_assert!(ga >= 0.0 && gb < 0.0);
    let tol = 4.0 * f64::EPSILON * a.abs().max(b.abs()).max(1.0);
    let mut side = 0i8;
    for _ in 0..200 {
        if (b - a).abs() <= tol {
            break;
        }
        // secant point; an exact zero at `a` (ga = 0) falls back to bisection towards it
        let mut c = b - gb * (b - a) / (gb - ga);
        if !(c > a.min(b) && c < a.max(b)) {
            c = 0.5 * (a + b);
        }
        let gc = g(c);
        if gc >= 0.0 {
            a = c;
            ga = gc;
            if side == -1 {
                gb *= 0.5;
            }
            side = -1;
        } else {
            b = c;
            gb = gc;
            if side == 1 {
                ga *= 0.5;
            }
            side = 1;
        }
    }
    b
}

#[cfg(test)]
mod tests {
    #[test]
    fn finds_cosine_zero_to_machine_precision() {
        let r = super::locate(|t: f64| t.cos(), 0.0, 3.0, 1.0, 3f64.cos());
        assert!((r - std::f64::consts::FRAC_PI_2).abs() < 1e-14, "{r}");
        assert!(r.cos() <= 0.0);
    }
}
