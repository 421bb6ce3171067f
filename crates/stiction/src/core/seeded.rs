//! Seeded and deterministic, the same on every machine: pseudo-random streams for tests and
//! designs (a 64-bit linear congruential generator with Knuth's MMIX constants and Box–Muller
//! for normals; SplitMix64 for Latin hypercubes) and the FNV-1a hash that tells one study's
//! shards from another's. Not for statistics that need a good generator — for repeatable
//! noise in a test and repeatable designs.

/// `n` standard normal numbers from `seed`.
pub fn normals(n: usize, seed: u64) -> Vec<f64> {
    let mut s = seed;
    let mut u = || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((s >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    (0..n).map(|_| (-2.0 * u().ln()).sqrt() * (std::f64::consts::TAU * u()).cos()).collect()
}

/// FNV-1a, 64 bit: a hash that is the same on every platform and version (std's is not
/// promised to be), for telling shards of one study from another's.
pub fn fnv1a(parts: &[&[u8]]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for p in parts {
        for &b in p.iter().chain([0u8].iter()) {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    }
    format!("{h:016x}")
}

/// SplitMix64: a tiny deterministic generator, so a Latin hypercube is bit-identical on every
/// machine for a seed.
fn splitmix(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// `n` Latin-hypercube points in the boxes `(lo, hi, log)` (log-uniform where `log`): each
/// coordinate takes each of its `n` strata once, at a uniform offset inside it.
pub fn latin_hypercube(ranges: &[(f64, f64, bool)], n: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut state = seed;
    let cols: Vec<Vec<f64>> = ranges
        .iter()
        .map(|&(lo, hi, log)| {
            let t = |v: f64| if log { v.ln() } else { v };
            let mut strata: Vec<usize> = (0..n).collect();
            for i in (1..n).rev() {
                strata.swap(i, (splitmix(&mut state) % (i as u64 + 1)) as usize);
            }
            strata
                .into_iter()
                .map(|s| {
                    let u = (s as f64 + (splitmix(&mut state) >> 11) as f64 / (1u64 << 53) as f64) / n as f64;
                    let v = t(lo) + (t(hi) - t(lo)) * u;
                    if log {
                        v.exp()
                    } else {
                        v
                    }
                })
                .collect()
        })
        .collect();
    (0..n).map(|i| cols.iter().map(|c| c[i]).collect()).collect()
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
