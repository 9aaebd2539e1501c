//! The Gram matrix of a Hankel block (B·Bᵀ, or the lifted route's BᵀB), from the previous
//! block's by the shift structure where it follows it.

use super::super::dot::dot;

/// Brings the Gram matrix `g` (n × n, row-major) to block `k` of `x`, whose position in its
/// series is `id`: when `id` follows the previous block (`last`), the Hankel structure gives
/// G_k[i][j] = G_{k-1}[i+1][j+1], so only the last row is new (n dots instead of n²/2); the
/// entries are the same dot products either way.
pub(super) fn update_gram(
    g: &mut [f64],
    last: &mut Option<usize>,
    n: usize,
    n_c: usize,
    x: &[f64],
    k: usize,
    id: usize,
) {
    if last.is_some_and(|l| l + 1 == id) {
        for i in 0..n - 1 {
            for j in 0..n - 1 {
                g[i * n + j] = g[(i + 1) * n + j + 1];
            }
        }
        let row = &x[k + n - 1..k + n - 1 + n_c];
        for j in 0..n {
            let v = dot(row, &x[k + j..k + j + n_c]);
            g[(n - 1) * n + j] = v;
            g[j * n + n - 1] = v;
        }
    } else {
        for i in 0..n {
            for j in 0..=i {
                let v = dot(&x[k + i..k + i + n_c], &x[k + j..k + j + n_c]);
                g[i * n + j] = v;
                g[j * n + i] = v;
            }
        }
    }
    *last = Some(id);
}
