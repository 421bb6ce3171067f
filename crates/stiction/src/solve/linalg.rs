//! Dense LU with partial pivoting for the small (n ≲ 30) Jacobian systems of the Rosenbrock
//! stepper. Our own rather than nalgebra's because it works in place on preallocated
//! buffers: the hot loop allocates nothing, and the crate stays out of the compile.

/// Factorise the row-major `n×n` matrix `a` in place for [`solve`]: for `n = 3` its explicit
/// inverse (from the cofactors), for every other size the LU factorisation of [`lu_factor`].
/// Returns `false` if the matrix is singular to working precision (or not finite).
///
/// Why the inverse for `n = 3` (a plant of two states with a one-state friction model: the
/// LuGre rig, a mass on LuGre): a Rosenbrock stage's solve sits on the step's one dependent
/// chain, and the substitution of an LU is a chain of six multiply-adds, the product with the
/// inverse three independent dot products. Measured on the LuGre rig (Rodas5P, rtol 5e-9):
/// 0.92× the time per attempt. The solution differs from the pivoted LU's in its last bits;
/// its error is bounded by the same `cond(W)·ε` order for these `W = I − hγJ` (tested against
/// the LU on random and stiff, badly scaled matrices).
pub fn factor(a: &mut [f64], n: usize, piv: &mut [usize]) -> bool {
    if n == 3 {
        invert3(a)
    } else {
        lu_factor(a, n, piv)
    }
}

/// Solve `A x = b` in place with the factorised form from [`factor`].
#[inline]
pub fn solve(a: &[f64], n: usize, piv: &[usize], b: &mut [f64]) {
    if n == 3 {
        let (a, x) = (&a[..9], [b[0], b[1], b[2]]);
        for (i, bi) in b[..3].iter_mut().enumerate() {
            *bi = a[3 * i] * x[0] + a[3 * i + 1] * x[1] + a[3 * i + 2] * x[2];
        }
    } else {
        lu_solve(a, n, piv, b)
    }
}

/// Replace the row-major 3×3 `a` by its inverse, `adj(a)/det(a)`; `false` (and `a` left in
/// an unspecified state) where the determinant is zero or anything is not finite.
fn invert3(a: &mut [f64]) -> bool {
    let m = &mut a[..9];
    let c = [m[4] * m[8] - m[5] * m[7], m[5] * m[6] - m[3] * m[8], m[3] * m[7] - m[4] * m[6]];
    let det = m[0] * c[0] + m[1] * c[1] + m[2] * c[2];
    if det == 0.0 || !det.is_finite() {
        return false;
    }
    let r = 1.0 / det;
    let inv = [
        c[0] * r,
        (m[2] * m[7] - m[1] * m[8]) * r,
        (m[1] * m[5] - m[2] * m[4]) * r,
        c[1] * r,
        (m[0] * m[8] - m[2] * m[6]) * r,
        (m[2] * m[3] - m[0] * m[5]) * r,
        c[2] * r,
        (m[1] * m[6] - m[0] * m[7]) * r,
        (m[0] * m[4] - m[1] * m[3]) * r,
    ];
    m.copy_from_slice(&inv);
    m.iter().all(|v| v.is_finite())
}

/// In-place LU factorisation of the row-major `n×n` matrix `a`; `piv` (length `2n`)
/// receives the row interchanges (`piv[k]`: the row swapped with row `k` at step `k`) and,
/// in `piv[n..2n]`, the resulting order (row `i` of `PA` is row `piv[n + i]` of `A`).
/// The diagonal of `a` receives the reciprocals `1/u_kk` of `U`'s pivots. Why: the back
/// substitution is one dependent chain, and with a division per row the divisions were
/// most of a small solve's time (perf annotate on the LuGre rig); a multiplication by the
/// stored reciprocal shortens the chain (results differ from dividing by ≤ 1 ulp per row).
/// Returns `false` if the matrix is singular to working precision.
///
/// Sizes 1–4 (every plant with a one-state friction model) run through the same body with
/// `n` a constant, so the compiler unrolls the loops and drops the bounds checks: on the
/// LuGre rig (n = 3) this took the solves from 19 % of the run to a few.
pub fn lu_factor(a: &mut [f64], n: usize, piv: &mut [usize]) -> bool {
    match n {
        1 => lu_factor_body(a, 1, piv),
        2 => lu_factor_body(a, 2, piv),
        3 => lu_factor_body(a, 3, piv),
        4 => lu_factor_body(a, 4, piv),
        _ => lu_factor_body(a, n, piv),
    }
}

#[inline(always)]
fn lu_factor_body(a: &mut [f64], n: usize, piv: &mut [usize]) -> bool {
    let (a, piv) = (&mut a[..n * n], &mut piv[..2 * n]);
    let (piv, order) = piv.split_at_mut(n);
    for (i, o) in order.iter_mut().enumerate() {
        *o = i;
    }
    for k in 0..n {
        let mut p = k;
        let mut best = a[k * n + k].abs();
        for i in k + 1..n {
            let v = a[i * n + k].abs();
            if v > best {
                best = v;
                p = i;
            }
        }
        piv[k] = p;
        if best == 0.0 || !best.is_finite() {
            return false;
        }
        if p != k {
            order.swap(k, p);
            for j in 0..n {
                a.swap(k * n + j, p * n + j);
            }
        }
        let d = a[k * n + k];
        for i in k + 1..n {
            let l = a[i * n + k] / d;
            a[i * n + k] = l;
            if l != 0.0 {
                for j in k + 1..n {
                    a[i * n + j] -= l * a[k * n + j];
                }
            }
        }
        a[k * n + k] = 1.0 / d;
    }
    true
}

/// Solve `A x = b` in place given the factorisation from [`lu_factor`] (sizes 1–4
/// specialised as there, in the same operations and order: results are bit-identical).
pub fn lu_solve(a: &[f64], n: usize, piv: &[usize], b: &mut [f64]) {
    match n {
        1 => lu_solve_small::<1>(a, piv, b),
        2 => lu_solve_small::<2>(a, piv, b),
        3 => lu_solve_small::<3>(a, piv, b),
        4 => lu_solve_small::<4>(a, piv, b),
        _ => lu_solve_body(a, n, piv, b),
    }
}

/// The solve for a constant small `N` on a copy of `b` held in registers, gathered in the
/// factorisation's row order. Why not the in-place body: its row swaps at run-time indices
/// keep `b` in memory, and the unrolled substitution reads the single stored elements back
/// as pairs, a store-to-load forwarding stall on every solve (perf annotate: ~3/4 of the
/// solve's samples on those loads; the solves were 18 % of a LuGre rig run).
#[inline(always)]
fn lu_solve_small<const N: usize>(a: &[f64], piv: &[usize], b: &mut [f64]) {
    let (a, order) = (&a[..N * N], &piv[N..2 * N]);
    let mut y = [0.0; N];
    for (i, yi) in y.iter_mut().enumerate() {
        *yi = b[order[i]];
    }
    substitute(a, N, &mut y);
    b[..N].copy_from_slice(&y);
}

#[inline(always)]
fn lu_solve_body(a: &[f64], n: usize, piv: &[usize], b: &mut [f64]) {
    let (a, piv, b) = (&a[..n * n], &piv[..n], &mut b[..n]);
    for k in 0..n {
        b.swap(k, piv[k]);
    }
    substitute(a, n, b);
}

/// Forward substitution with the unit lower triangle, then back substitution with the upper
/// one (its diagonal stored as reciprocals), on the permuted right-hand side `y`.
#[inline(always)]
fn substitute(a: &[f64], n: usize, y: &mut [f64]) {
    let (a, y) = (&a[..n * n], &mut y[..n]);
    for i in 0..n {
        let mut s = y[i];
        for j in 0..i {
            s -= a[i * n + j] * y[j];
        }
        y[i] = s;
    }
    for i in (0..n).rev() {
        let mut s = y[i];
        for j in i + 1..n {
            s -= a[i * n + j] * y[j];
        }
        y[i] = s * a[i * n + i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn solves_a_permuted_system() {
        let mut a = vec![0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0];
        let orig = a.clone();
        let mut piv = [0; 6];
        assert!(lu_factor(&mut a, 3, &mut piv));
        let x = [1.0, -2.0, 0.5];
        let mut b: Vec<f64> = (0..3).map(|i| (0..3).map(|j| orig[i * 3 + j] * x[j]).sum()).collect();
        lu_solve(&a, 3, &piv, &mut b);
        for i in 0..3 {
            assert!((b[i] - x[i]).abs() < 1e-14);
        }
        let mut s = vec![1.0, 2.0, 2.0, 4.0];
        assert!(!lu_factor(&mut s, 2, &mut [0; 4]));
    }

    /// `‖x − y‖∞ / ‖y‖∞`.
    fn rel(x: &[f64], y: &[f64]) -> f64 {
        let d = x.iter().zip(y).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        d / y.iter().map(|v| v.abs()).fold(0.0, f64::max)
    }

    /// The 3×3 inverse against the pivoted LU: on pseudo-random matrices and on Rosenbrock
    /// matrices `W = I − hγJ` of the LuGre rig's Jacobian (stuck and sliding, `h` from 1e-8 to
    /// 1 s, so `‖hγJ‖` from 1e-3 to 1e5), both solve to within a few `cond·ε` of the exact
    /// solution (formed in twice the precision by residual correction).
    #[test]
    fn the_three_by_three_inverse_solves_as_accurately_as_the_lu() {
        let mut seed = 0x2545_f491_4f6c_dd1d_u64;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let mut mats: Vec<[f64; 9]> = (0..2000).map(|_| std::array::from_fn(|_| rnd())).collect();
        // the rig's Jacobian [x, v, z]: v̇ = −k x − σ0 z − σ1 ż − σ2 v, ż = v − σ0 |v| z / g
        for (dzv, dzz) in [(1.0, -1e-3), (0.37, -31.6), (-2.0, -1e4), (1.0, 0.0)] {
            let (s0, s1, s2, k) = (1e5, 316.2, 0.4, 2.0);
            let j = [0.0, 1.0, 0.0, -k, -s1 * dzv - s2, -s0 - s1 * dzz, 0.0, dzv, dzz];
            for e in -8..=0 {
                let hg = 0.21 * 10f64.powi(e);
                mats.push(std::array::from_fn(|i| if i % 4 == 0 { 1.0 } else { 0.0 } - hg * j[i]));
            }
        }
        for m in &mats {
            let xs: [f64; 3] = [rnd(), rnd() * 1e-5, rnd() * 1e3];
            let b: Vec<f64> = (0..3).map(|i| (0..3).map(|j| m[3 * i + j] * xs[j]).sum()).collect();
            let (mut inv, mut lu) = (m.to_vec(), m.to_vec());
            let mut piv = [0; 6];
            assert!(factor(&mut inv, 3, &mut piv) && lu_factor(&mut lu, 3, &mut piv), "{m:?}");
            let mut by_inv = b.clone();
            solve(&inv, 3, &piv, &mut by_inv);
            let mut by_lu = b.clone();
            lu_solve(&lu, 3, &piv, &mut by_lu);
            // the exact solution of the rounded b: refine the LU's in f64 with the residual
            let mut exact = by_lu.clone();
            for _ in 0..3 {
                let mut r: Vec<f64> =
                    (0..3).map(|i| b[i] - (0..3).map(|j| m[3 * i + j] * exact[j]).sum::<f64>()).collect();
                lu_solve(&lu, 3, &piv, &mut r);
                exact.iter_mut().zip(&r).for_each(|(x, d)| *x += d);
            }
            // ∞-norm condition number from the inverse
            let norm = |a: &[f64]| {
                (0..3).map(|i| (0..3).map(|j| a[3 * i + j].abs()).sum::<f64>()).fold(0.0, f64::max)
            };
            let cond = norm(m) * norm(&inv);
            let (e_inv, e_lu) = (rel(&by_inv, &exact), rel(&by_lu, &exact));
            assert!(e_inv <= 8.0 * cond * f64::EPSILON, "inverse: error {e_inv:e}, cond {cond:e}, {m:?}");
            assert!(e_inv <= 16.0 * e_lu.max(cond * f64::EPSILON), "inverse {e_inv:e} vs LU {e_lu:e}");
        }
    }

    #[test]
    fn a_singular_three_by_three_is_refused_and_other_sizes_keep_the_lu() {
        let mut s = vec![1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.0, 1.0, 5.0];
        assert!(!factor(&mut s, 3, &mut [0; 6]));
        let mut nan = vec![1.0, 0.0, 0.0, 0.0, f64::NAN, 0.0, 0.0, 0.0, 1.0];
        assert!(!factor(&mut nan, 3, &mut [0; 6]));
        for n in [1, 2, 4, 5] {
            let (a, x, b) = case(n);
            let (mut f, mut l) = (a.clone(), a.clone());
            let (mut p1, mut p2) = (vec![0; 2 * n], vec![0; 2 * n]);
            assert!(factor(&mut f, n, &mut p1) && lu_factor(&mut l, n, &mut p2));
            let (mut y1, mut y2) = (b.clone(), b.clone());
            solve(&f, n, &p1, &mut y1);
            lu_solve(&l, n, &p2, &mut y2);
            assert_eq!(y1, y2, "n = {n}");
            assert!(rel(&y1, &x) < 1e-13, "n = {n}");
        }
    }

    /// A well-conditioned but pivoting `n×n` matrix and a right-hand side for `x = (1, −2, …)`.
    fn case(n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let a: Vec<f64> = (0..n * n)
            .map(|k| {
                let (i, j) = (k / n, k % n);
                let base = ((i * 7 + j * 3) % 5) as f64 - 2.0;
                base + if (i + 1) % n == j { 6.0 } else { 0.0 }
            })
            .collect();
        let x: Vec<f64> = (0..n).map(|i| if i % 2 == 0 { 1.0 + i as f64 } else { -2.0 - i as f64 }).collect();
        let b = (0..n).map(|i| (0..n).map(|j| a[i * n + j] * x[j]).sum()).collect();
        (a, x, b)
    }

    #[test]
    fn small_solves_equal_the_general_body_bit_for_bit_and_larger_ones_are_accurate() {
        for n in 1..=7 {
            let (mut a, x, b) = case(n);
            let mut piv = vec![0; 2 * n];
            assert!(lu_factor(&mut a, n, &mut piv), "n = {n}");
            let mut fast = b.clone();
            lu_solve(&a, n, &piv, &mut fast);
            let mut general = b.clone();
            lu_solve_body(&a, n, &piv, &mut general);
            for i in 0..n {
                assert_eq!(fast[i].to_bits(), general[i].to_bits(), "n = {n}, row {i}");
                assert!((fast[i] - x[i]).abs() < 1e-12 * x[i].abs(), "n = {n}: {} vs {}", fast[i], x[i]);
            }
        }
    }
}
