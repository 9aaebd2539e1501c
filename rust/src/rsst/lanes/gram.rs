//! The Gram matrices of consecutive Hankel blocks, one per lane.

use super::Lane;

/// Fills lanes `0..count` of `g`'s lower triangle (n × n, row-major; the Householder step
/// reads no other entry, and the upper one is left as it was) with the Gram matrices of
/// `count` consecutive Hankel blocks of `x`: lane j, entry (b, a), a ≤ b, is
/// Σ_{c < len} x[k+j+a+c]·x[k+j+b+c], summed in order of c (the same sum for every lane,
/// whatever the batch). Lanes ≥ count are zero.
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
        if crate::cpu::avx512() {
            // SAFETY: the CPU has AVX-512F (`cpu::avx512` implies it).
            return unsafe { grams_avx512(g, n, len, x, k, count, lag) };
        }
        if crate::cpu::avx2() {
            // SAFETY: the CPU has AVX2 (`cpu::avx2` implies it).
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

/// [`hankel_grams`]' body. Not recursive (a partial batch calls [`full_batch`]), so that it
/// inlines into the target-feature wrappers: a recursive function stays one portable copy.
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
        return full_batch(g, n, len, x, k, lag);
    }
    // A partial batch: the lag products of the samples it has, padded with zeros to a full
    // batch's reach (each entry's sum is the same, in the same order), the unused lanes then
    // cleared.
    let have = count + n - 1 + len - 1;
    let need = W + n - 1 + len - 1;
    let mut padded = std::mem::take(lag);
    padded.clear();
    padded.extend_from_slice(&x[k..k + have]);
    padded.resize(need, 0.0);
    let mut scratch = Vec::new();
    full_batch(g, n, len, &padded, 0, &mut scratch);
    for lane in g.iter_mut() {
        lane[count..].fill(0.0);
    }
    *lag = padded;
}

/// [`grams`] of a full batch (W blocks from `x[k..]`).
#[inline(always)]
fn full_batch<const W: usize>(
    g: &mut [Lane<W>],
    n: usize,
    len: usize,
    x: &[f64],
    k: usize,
    lag: &mut Vec<f64>,
) {
    let stride = W + n - 1;
    lag.resize(n * stride, 0.0);
    for d in 0..n {
        // Row d: C_{k+i}(d) for i < W + n - 1 - d (the largest i an entry needs), eight
        // entries at a time with their sums over c in registers (each entry's sum still
        // runs over c in order: the same bits as one at a time).
        let width = stride - d;
        let row = &mut lag[d * stride..d * stride + width];
        let mut i = 0;
        // Up to four groups of eight at once: independent sums, so the additions overlap.
        while i + 8 <= width {
            let groups = ((width - i) / 8).min(4);
            let base = k + i;
            match groups {
                4 => lag_groups::<4>(x, base, d, len, &mut row[i..i + 32]),
                3 => lag_groups::<3>(x, base, d, len, &mut row[i..i + 24]),
                2 => lag_groups::<2>(x, base, d, len, &mut row[i..i + 16]),
                _ => lag_groups::<1>(x, base, d, len, &mut row[i..i + 8]),
            }
            i += 8 * groups;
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
            g[b * n + a].copy_from_slice(&lag[start..start + W]);
        }
    }
}

/// Entries `out[t]` = Σ_{c < len} x[base+t+c]·x[base+t+c+d] for t < 8·G, each summed over c
/// in order (G·8 independent sums, kept in registers).
#[inline(always)]
fn lag_groups<const G: usize>(x: &[f64], base: usize, d: usize, len: usize, out: &mut [f64]) {
    let mut acc = [[0.0f64; 8]; G];
    for c in 0..len {
        let xa = &x[base + c..base + c + 8 * G];
        let xb = &x[base + c + d..base + c + d + 8 * G];
        for (g, a) in acc.iter_mut().enumerate() {
            for t in 0..8 {
                a[t] += xa[8 * g + t] * xb[8 * g + t];
            }
        }
    }
    for (g, a) in acc.iter().enumerate() {
        out[8 * g..8 * g + 8].copy_from_slice(a);
    }
}

#[cfg(test)]
mod tests {
    use super::super::LANES;
    use super::*;

    #[test]
    fn hankel_grams_of_a_full_and_a_partial_batch_agree() {
        let x: Vec<f64> = (0..120)
            .map(|i| ((i * 7919) % 31) as f64 / 31.0 - 0.4)
            .collect();
        // Widths W + n − 1 − d from 4 to 45: every group size of the lag products.
        for (n, len) in [(5, 6), (10, 10), (30, 9)] {
            let mut full = vec![Lane::<LANES>::splat(0.0); n * n];
            let mut part = vec![Lane::<LANES>::splat(0.0); n * n];
            hankel_grams(&mut full, n, len, &x, 3, LANES, &mut Vec::new());
            hankel_grams(&mut part, n, len, &x, 3, 3, &mut Vec::new());
            for (f, p) in full.iter().zip(&part) {
                assert_eq!(f[..3], p[..3]);
                assert!(p[3..].iter().all(|&v| v == 0.0));
            }
            // Lane 15 (the lag path's far end) against the plain sum, bit for bit.
            for (a, b) in [(0, n - 1), (2, 4), (n - 1, n - 1)] {
                let direct: f64 = (0..len)
                    .map(|c| x[3 + 15 + a + c] * x[3 + 15 + b + c])
                    .sum();
                assert_eq!(full[b * n + a][15], direct, "n={n} ({b}, {a})");
            }
        }
    }
}
