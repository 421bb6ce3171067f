//! Dense LU with partial pivoting for the small (n ≲ 30) Jacobian systems of the Rosenbrock
//! stepper. Our own rather than nalgebra's because it works in place on preallocated
//! buffers: the hot loop allocates nothing, and the crate stays out of the compile.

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
