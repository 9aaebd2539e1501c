//! The per-lane sort of a solve's eigenvalues: descending, ties in index order, by a sorting
//! network on (value, index) pairs, every lane at once.

use super::super::simd::Simd;
use super::{Lane, LaneEigen};

impl<const W: usize> LaneEigen<W> {
    /// Per lane: eigenvalues descending, ties in index order — the order of a stable sort,
    /// here by a sorting network on (value, index) pairs, every lane at once.
    #[inline(always)]
    pub(super) fn sort<S: Simd<W>>(&mut self, s: S, failed: [bool; W]) {
        let n = self.n;
        self.ok = std::array::from_fn(|j| !failed[j]);
        let (d, order) = (&mut self.d, &mut self.order);
        for (i, o) in order.iter_mut().enumerate() {
            *o = Lane::splat(i as f64);
        }
        for &(a, b) in &self.network {
            let (a, b) = (usize::from(a), usize::from(b));
            let (va, vb) = (s.load(&d[a]), s.load(&d[b]));
            let (ia, ib) = (s.load(&order[a]), s.load(&order[b]));
            // (value, index) pairs are distinct, so the network's result is the stable one.
            let swap = s.bits(s.gt(vb, va)) | (s.bits(s.eq(vb, va)) & s.bits(s.gt(ia, ib)));
            if swap == 0 {
                continue;
            }
            let m = s.mask(swap);
            s.store(&mut d[a], s.select(m, vb, va));
            s.store(&mut d[b], s.select(m, va, vb));
            s.store(&mut order[a], s.select(m, ib, ia));
            s.store(&mut order[b], s.select(m, ia, ib));
        }
        for i in 0..n {
            for j in 0..W {
                self.values[j * n + i] = d[i][j];
                self.columns[j * n + i] = order[i][j] as usize;
            }
        }
    }
}

/// The comparators (a, b), a < b, of Batcher's odd–even merge sort for the next power of two
/// ≥ n, keeping those with both ends below n. Sorting descending, the missing elements
/// would be −∞ at the end, which no comparator moves, so the kept ones sort n elements.
pub(super) fn sorting_network(n: usize) -> Vec<(u8, u8)> {
    debug_assert!(n <= 256);
    let size = n.next_power_of_two();
    let mut out = Vec::new();
    let mut p = 1;
    while p < size {
        let mut k = p;
        while k >= 1 {
            let mut j = k % p;
            while j + k < size {
                for i in 0..k.min(size - j - k) {
                    let (a, b) = (i + j, i + j + k);
                    if a / (2 * p) == b / (2 * p) && b < n {
                        out.push((a as u8, b as u8));
                    }
                }
                j += 2 * k;
            }
            k /= 2;
        }
        p *= 2;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::super::super::simd::Portable;
    use super::super::{LaneView, LANES};
    use super::*;

    /// The network sorts every input of sizes 1 … 64 (random, with ties and repeats) into the
    /// order of a stable descending sort.
    #[test]
    fn the_sorting_network_gives_the_stable_order() {
        let mut state = 11u64;
        for n in 1..=64usize {
            for trial in 0..20 {
                let mut eig = LaneEigen::<LANES>::new(n);
                let mut want: Vec<Vec<(f64, usize)>> = Vec::new();
                for j in 0..LANES {
                    let mut col = Vec::new();
                    for i in 0..n {
                        state = state
                            .wrapping_mul(6364136223846793005)
                            .wrapping_add(1442695040888963407);
                        // Few distinct values on odd trials: many ties.
                        let levels = if trial % 2 == 1 { 3 } else { 1 << 20 };
                        let v = ((state >> 33) % levels) as f64 - 1.0;
                        eig.d[i][j] = v;
                        col.push((v, i));
                    }
                    let mut stable = col.clone();
                    stable.sort_by(|x, y| y.0.partial_cmp(&x.0).expect("finite"));
                    want.push(stable);
                }
                eig.sort(Portable, [false; LANES]);
                for (j, w) in want.iter().enumerate() {
                    let vals: Vec<f64> = w.iter().map(|p| p.0).collect();
                    let cols: Vec<usize> = w.iter().map(|p| p.1).collect();
                    assert_eq!(eig.values(j), &vals[..], "n={n} lane={j}");
                    assert_eq!(
                        &eig.columns[j * n..(j + 1) * n],
                        &cols[..],
                        "n={n} lane={j}"
                    );
                }
            }
        }
    }
}
