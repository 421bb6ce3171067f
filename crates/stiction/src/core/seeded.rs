//! Seeded pseudo-random streams for tests and designs: a 64-bit linear congruential generator
//! (Knuth's MMIX constants) and Box–Muller for normals. Not for statistics that need a good
//! generator — for repeatable noise in a test, the same on every machine.

/// `n` standard normal numbers from `seed`.
pub fn normals(n: usize, seed: u64) -> Vec<f64> {
    let mut s = seed;
    let mut u = || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((s >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    (0..n).map(|_| (-2.0 * u().ln()).sqrt() * (std::f64::consts::TAU * u()).cos()).collect()
}

#[cfg(test)]
mod tests {
    #[test]
    fn normals_have_unit_variance_and_repeat() {
        let e = super::normals(20_000, 1);
        let mean = e.iter().sum::<f64>() / e.len() as f64;
        let var = e.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / e.len() as f64;
        assert!(mean.abs() < 0.03 && (var - 1.0).abs() < 0.03, "{mean} {var}");
        assert_eq!(e[..5], super::normals(5, 1)[..]);
    }
}
