//! Describing functions `N(A)` (`analysis::nonlinearity_df`) against closed forms and
//! independent computations: the quadrature of memoryless laws against the Coulomb, viscous,
//! saturation and Gaussian-Stribeck closed forms (the last through the Dawson function,
//! integrated here by Simpson's rule); the relay with hysteresis against a direct Fourier
//! projection of its switched output; LuGre's `N(A, ω)` against its two limits — the linear
//! presliding spring-damper `σ1 + σ2 − j σ0/ω` at tiny amplitude, the static Stribeck curve's
//! describing function at large amplitude and low frequency.

use std::f64::consts::PI;
use stiction::analysis::frf::FrfSettings;
use stiction::analysis::nonlinearity_df::{self as df, Gain};
use stiction::model::friction::LuGre;
use stiction::model::friction::Stribeck;
use stiction::sim::Options;

fn close(a: Gain, b: Gain, tol: f64) -> bool {
    let scale = b.re.hypot(b.im).max(1e-300);
    (a.re - b.re).hypot(a.im - b.im) <= tol * scale
}

#[test]
fn quadrature_of_memoryless_laws_meets_the_closed_forms() {
    for a in [0.01, 0.3, 1.0, 7.5] {
        let q = df::memoryless(|v: f64| 0.7 * v.signum() * f64::from(u8::from(v != 0.0)), a);
        assert!(close(q, df::coulomb(0.7, a), 1e-12), "Coulomb at {a}: {q:?}");
        let q = df::memoryless(|v: f64| 0.7 * v.signum() + 0.2 * v, a);
        assert!(close(q, df::coulomb_viscous(0.7, 0.2, a), 1e-12), "viscous at {a}");
        // saturation: kinks inside the panels, the slowest case
        let q = df::memoryless(|v: f64| 2.0 * v.clamp(-0.5, 0.5), a);
        assert!(
            close(q, df::saturation(0.5, 2.0, a), 1e-8),
            "saturation at {a}: {q:?} vs {:?}",
            df::saturation(0.5, 2.0, a)
        );
    }
    // the textbook values: N = 4Fc/(πA); saturation below the limit is the slope
    assert!((df::coulomb(1.0, 2.0).re - 2.0 / PI).abs() < 1e-15);
    assert_eq!(df::saturation(1.0, 3.0, 0.5).re, 3.0);
}

/// Dawson's integral `D(x) = e^{−x²} ∫₀ˣ e^{t²} dt` by composite Simpson (independent of the
/// library's Gauss–Legendre in θ).
fn dawson(x: f64) -> f64 {
    // the integrand peaks at t = x with width 1/(2x): enough points across it at every x
    let n = 2 * (20_000.0 * x.max(1.0)).ceil() as usize;
    let h = x / n as f64;
    let f = |t: f64| (t * t - x * x).exp();
    let s: f64 = (0..=n)
        .map(|k| {
            let w = if k == 0 || k == n {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            };
            w * f(k as f64 * h)
        })
        .sum();
    s * h / 3.0
}

#[test]
fn the_gaussian_stribeck_curve_has_the_dawson_closed_form() {
    // F = sgn v (Fc + (Fs − Fc) e^{−(v/vs)²}) + σ2 v:
    // N(A) = 4/(πA) (Fc + (Fs − Fc) D(A/vs)/(A/vs)) + σ2
    let (fc, fs, vs, s2) = (1.0, 1.5, 1e-3, 0.4);
    let model = Stribeck::new(fc, fs, vs, 2.0, s2).unwrap();
    for a in [2e-4, 1e-3, 3e-3, 0.05] {
        let r = a / vs;
        let closed = 4.0 / (PI * a) * (fc + (fs - fc) * dawson(r) / r) + s2;
        let n = df::steady(&model, a);
        assert!((n.re - closed).abs() < 1e-9 * closed && n.im == 0.0, "A = {a}: {} vs {closed}", n.re);
    }
    // the Stribeck peak raises N above Coulomb's at small amplitude, not at large
    assert!(df::steady(&model, 5e-4).re > df::coulomb_viscous(fs, s2, 5e-4).re * 0.8);
    assert!((df::steady(&model, 10.0).re / df::coulomb_viscous(fc, s2, 10.0).re - 1.0).abs() < 1e-4);
}

#[test]
fn the_relay_with_hysteresis_lags_as_its_switched_output_does() {
    let (d, h) = (1.5, 0.4);
    for a in [0.41, 0.6, 1.0, 5.0] {
        // the relay's output over one period of A sin θ, switched by its own memory
        let n = 200_000;
        let (mut out, mut b1, mut a1) = (-d, 0.0, 0.0);
        for k in 0..2 * n {
            let th = 2.0 * PI * k as f64 / n as f64; // two periods: the first sets the memory
            let u = a * th.sin();
            if u >= h {
                out = d;
            } else if u <= -h {
                out = -d;
            }
            if k >= n {
                b1 += out * th.sin() * 2.0 / n as f64;
                a1 += out * th.cos() * 2.0 / n as f64;
            }
        }
        let direct = Gain { re: b1 / a, im: a1 / a };
        let n_ = df::relay_hysteresis(d, h, a);
        assert!(close(n_, direct, 1e-4), "A = {a}: {n_:?} vs {direct:?}");
        assert!(n_.im < 0.0, "a lag");
    }
    assert_eq!(df::relay_hysteresis(d, h, 0.3), Gain { re: 0.0, im: 0.0 });
}

fn lugre_df(a: f64, omegas: &[f64]) -> Vec<Gain> {
    let settings = FrfSettings {
        amplitude: a,
        settle: 40,
        settle_time: 0.0,
        settle_tol: 1e-7,
        measure: 2,
        samples_per_period: 4096,
    };
    let mut opts = Options::default();
    opts.tol.rtol = 1e-9;
    opts.tol.atol = 1e-14;
    let pts = df::dynamic(&LuGre::table1(), a, omegas, &settings, &opts);
    assert!(pts.iter().all(|p| p.ok), "{pts:?}");
    pts.iter().map(df::gain_of).collect()
}

#[test]
fn lugre_is_a_spring_and_damper_at_tiny_amplitude_and_the_stribeck_curve_at_large() {
    let l = LuGre::table1();
    // presliding: z ≈ x, F ≈ σ0 x + (σ1 + σ2) v, and x = −(A/ω) cos ωt + const
    let omegas = [0.5, 2.0, 10.0];
    for (g, w) in lugre_df(1e-9, &omegas).into_iter().zip(omegas) {
        let linear = Gain { re: l.sigma1 + l.sigma2, im: -l.sigma0 / w };
        assert!(close(g, linear, 1e-3), "ω = {w}: {g:?} vs {linear:?}");
    }
    // gross sliding at low frequency: the bristles follow the steady curve but for the short
    // presliding transient at each reversal
    let a = 0.1;
    let g = lugre_df(a, &[0.05, 0.0125]);
    let s = df::steady(&l, a);
    for gi in &g {
        assert!((gi.re - s.re).abs() < 1e-4 * s.re, "{gi:?} vs static {s:?}");
    }
    // what is left is the lag of the presliding transient at each reversal: a fixed distance
    // δ ~ Fc/σ0 (rate-independent), crossed from the reversal in t = sqrt(2δ/(Aω)) at the
    // acceleration Aω, so a phase ωt ∝ √ω
    assert!(g[0].im < 0.0 && g[0].im.abs() < 1e-2 * s.re, "{:?}", g[0]);
    let exponent = (g[1].im / g[0].im).ln() / 0.25f64.ln();
    assert!((0.35..0.65).contains(&exponent), "lag ∝ ω^{exponent}: {:?} vs {:?}", g[1], g[0]);
}

#[test]
fn undamped_lugre_lags_by_its_presliding_transient_in_closed_form() {
    // σ1 = σ2 = 0, Fs = Fc: the square wave less a Gaussian after each reversal
    let l = LuGre { sigma1: 0.0, sigma2: 0.0, fs: 1.0, ..LuGre::table1() };
    for (a, w) in [(1.5269, 1.7317), (0.1, 1.7317), (0.1, 0.05)] {
        let settings = FrfSettings {
            amplitude: a,
            settle: 40,
            settle_time: 0.0,
            settle_tol: 1e-7,
            measure: 2,
            samples_per_period: 4096,
        };
        let mut opts = Options::default();
        opts.tol.rtol = 1e-9;
        opts.tol.atol = 1e-14;
        let p = df::dynamic(&l, a, &[w], &settings, &opts);
        assert!(p[0].ok, "{p:?}");
        let g = df::gain_of(&p[0]);
        let c = df::lugre_undamped_sliding(l.fc, l.sigma0, a, w);
        assert!((g.re - c.re).abs() < 1e-5 * c.re, "A {a}, ω {w}: {g:?} vs {c:?}");
        assert!((g.im - c.im).abs() < 0.02 * c.im.abs(), "A {a}, ω {w}: {g:?} vs {c:?}");
    }
}
