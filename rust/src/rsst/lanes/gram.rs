//! The Gram matrices of consecutive Hankel blocks, one per lane.

use super::Lane;

/// Fills lanes `0..count` of `g` (n × n, full) with the Gram matrices of `count` consecutive
/// Hankel blocks of `x`: lane j, entry (a, b) is Σ_{c < len} x[k+j+a+c]·x[k+j+b+c], summed
/// in order of c (the same sum for every lane, whatever the batch). Lanes ≥ count are zero.
/// `x` must hold x[k + count - 1 + n - 1 + len - 1]; `lag` is scratch.
///
/// A full batch reads its entries from lag products: entry (a, b) of block k+j is
/// C_{k+j+a}(b−a) with C_m(d) = Σ_c x[m+c]·x[m+c+d] (the same products in the same order, so
/// the same bits), (W+n)·n·len flops instead of W·n²·len/2.
pub(crate) fn hankel_grams<const W: usize>(
    g: &mut [Lane<W>],
    n: usize,
    len: usize,
    x: &[f64],
    k: usize,
    count: usize,
    lag: &mut Vec<f64>,
) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: the CPU has AVX-512F (checked on the line above).
            return unsafe { grams_avx512(g, n, len, x, k, count, lag) };
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2 (checked on the line above).
            return unsafe { grams_avx2(g, n, len, x, k, count, lag) };
        }
    }
    grams(g, n, len, x, k, count, lag)
}

/// [`grams`] compiled for AVX-512F: the same products and sums in the same order (no fused
/// multiply-adds), more of them at once, so the same bits.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn grams_avx512<const W: usize>(
    g: &mut [Lane<W>],
    n: usize,
    len: usize,
    x: &[f64],
    k: usize,
    count: usize,
    lag: &mut Vec<f64>,
) {
    grams(g, n, len, x, k, count, lag)
}

/// [`grams`] compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn grams_avx2<const W: usize>(
    g: &mut [Lane<W>],
    n: usize,
    len: usize,
    x: &[f64],
    k: usize,
    count: usize,
    lag: &mut Vec<f64>,
) {
    grams(g, n, len, x, k, count, lag)
}

/// [`hankel_grams`]' body.
#[inline(always)]
fn grams<const W: usize>(
    g: &mut [Lane<W>],
    n: usize,
    len: usize,
    x: &[f64],
    k: usize,
    count: usize,
    lag: &mut Vec<f64>,
) {
    if count == W {
        let stride = W + n - 1;
        lag.resize(n * stride, 0.0);
        for d in 0..n {
            // Row d: C_{k+i}(d) for i < W + n - 1 - d (the largest i an entry needs), eight
            // entries at a time with their sums over c in registers (each entry's sum still
            // runs over c in order: the same bits as one at a time).
            let width = stride - d;
            let row = &mut lag[d * stride..d * stride + width];
            let mut i = 0;
            while i + 8 <= width {
                let mut acc = [0.0f64; 8];
                for c in 0..len {
                    let xa = &x[k + c + i..k + c + i + 8];
                    let xb = &x[k + c + d + i..k + c + d + i + 8];
                    for t in 0..8 {
                        acc[t] += xa[t] * xb[t];
                    }
                }
                row[i..i + 8].copy_from_slice(&acc);
                i += 8;
            }
            for (r, slot) in row.iter_mut().enumerate().skip(i) {
                let mut acc = 0.0;
                for c in 0..len {
                    acc += x[k + c + r] * x[k + c + d + r];
                }
                *slot = acc;
            }
        }
        for a in 0..n {
            for b in a..n {
                let start = (b - a) * stride + a;
                let mut v = Lane::splat(0.0);
                v.copy_from_slice(&lag[start..start + W]);
                g[a * n + b] = v;
                g[b * n + a] = v;
            }
        }
        return;
    }
    for a in 0..n {
        for b in a..n {
            let mut acc = Lane::splat(0.0);
            for (j, v) in acc.iter_mut().enumerate().take(count) {
                let mut s = 0.0;
                for c in 0..len {
                    s += x[k + j + a + c] * x[k + j + b + c];
                }
                *v = s;
            }
            g[a * n + b] = acc;
            g[b * n + a] = acc;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::LANES;
    use super::*;

    #[test]
    fn hankel_grams_of_a_full_and_a_partial_batch_agree() {
        let x: Vec<f64> = (0..40)
            .map(|i| ((i * 7919) % 31) as f64 / 31.0 - 0.4)
            .collect();
        let (n, len) = (5, 6);
        let mut full = vec![Lane::<LANES>::splat(0.0); n * n];
        let mut part = vec![Lane::<LANES>::splat(0.0); n * n];
        hankel_grams(&mut full, n, len, &x, 3, LANES, &mut Vec::new());
        hankel_grams(&mut part, n, len, &x, 3, 3, &mut Vec::new());
        for (f, p) in full.iter().zip(&part) {
            assert_eq!(f[..3], p[..3]);
            assert!(p[3..].iter().all(|&v| v == 0.0));
        }
        let direct: f64 = (0..len).map(|c| x[3 + 2 + 1 + c] * x[3 + 2 + 4 + c]).sum();
        assert_eq!(full[n + 4][2], direct);
    }
}
