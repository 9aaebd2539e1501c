//! [`LANES`] symmetric eigenproblems of one size solved together, one per SIMD lane.
//!
//! A scan decomposes thousands of 4×4 … 64×64 Gram matrices. One at a time, each step of a
//! small eigensolver is a short dependent chain (a square root, a division, a few flops):
//! latency, not arithmetic, bounds it. Here lane j of every array belongs to matrix j, so
//! each step is one vector instruction for [`LANES`] matrices (two AVX-512 registers, four
//! AVX2 ones; `simd.rs`), and the control flow is shared:
//! 1. Householder reduction to tridiagonal form T = Qᵀ G Q (`householder.rs`),
//! 2. implicit QL with Wilkinson shifts in lockstep (`ql.rs`; root-free when only the values
//!    are wanted): every lane sweeps the union of the lanes' active rows; a lane not active at
//!    a row gets the identity rotation, which leaves its numbers untouched; then the values
//!    are sorted by a sorting network, all lanes at once,
//! 3. the vectors: every one by accumulating the QL rotations into Q ([`Want::All`]), or the
//!    leading ones by twisted factorisations (`twisted.rs`, [`Want::Leading`]).
//!
//! Each lane therefore gets exactly the arithmetic it would get alone — the result of a
//! matrix depends neither on its neighbours, nor on the batch, nor on the width W (a lone
//! block is solved at W = 1), nor on the instruction set: every operation is correctly
//! rounded (fused multiply-adds included). A lane that meets a zero rotation, does not
//! converge or (leading vectors) has a split T or clustered wanted eigenvalues is reported as
//! failed; the caller solves it another way. `gram.rs` builds the batch's Gram matrices.

mod decide;
mod gram;
mod householder;
mod laguerre;
mod ql;
mod twisted;

pub(crate) use gram::hankel_grams;

pub(crate) use super::simd::{Lane, LANES};

/// QL sweeps allowed per eigenvalue before a lane counts as failed (EISPACK's 30).
const MAX_SWEEPS: usize = 30;

/// Below this, the norm of a rotation's (f, g) counts as zero (the lane is failed): the
/// inputs are scaled to max|x| ∈ [1, 2), so such values only arise from exact cancellation.
const TINY_ROTATION: f64 = 1e-150;

#[cfg(target_arch = "x86_64")]
use super::simd::{Avx2, Avx512};
use super::simd::{Bits, Portable, Simd};

/// Every lane's bit (W ≤ 16).
pub(super) const fn all_lanes<const W: usize>() -> Bits {
    if W >= 16 {
        Bits::MAX
    } else {
        (1 << W) - 1
    }
}

/// Workspace for W problems of size n × n (W ≤ 16).
pub(crate) struct LaneEigen<const W: usize> {
    n: usize,
    /// The matrices, row-major: entry (r, c) is `a[r * n + c]`; only the lower triangle
    /// (c ≤ r) is read. Destroyed by [`LaneEigen::solve`].
    pub(crate) a: Vec<Lane<W>>,
    d: Vec<Lane<W>>,
    e: Vec<Lane<W>>,
    tau: Vec<Lane<W>>,
    /// Householder vectors: reflector k is `hv[k * n + k + 1 .. k * n + n]` (leading 1).
    hv: Vec<Lane<W>>,
    /// Eigenvector matrices, transposed: entry (r, c) of Z is `z[c * n + r]`.
    z: Vec<Lane<W>>,
    /// Householder scratch: the pending update's w and the next product A22·v (n each).
    w: Vec<Lane<W>>,
    p: Vec<Lane<W>>,
    /// Per lane: eigenvalues descending and the column of Z holding each one's vector.
    values: Vec<f64>,
    columns: Vec<usize>,
    /// Per lane: the solve succeeded.
    ok: [bool; W],
    /// The sort's comparators ([`sorting_network`]) and its index scratch (n).
    network: Vec<(u8, u8)>,
    order: Vec<Lane<W>>,
    /// [`Want::Leading`]: the tridiagonal before QL, and the leading vectors found
    /// (vector i of every lane is `top[i * n .. (i + 1) * n]`), `count[j]` of them in lane j.
    td: Vec<Lane<W>>,
    te: Vec<Lane<W>>,
    top: Vec<Lane<W>>,
    count: [usize; W],
    leading: bool,
    /// Twisted-factorisation scratch (n each).
    lp: Vec<Lane<W>>,
    dp: Vec<Lane<W>>,
    um: Vec<Lane<W>>,
    dm: Vec<Lane<W>>,
    /// [`Want::Top`]: T scaled by a power of two per lane (diagonal, −(off-diagonal)²), the
    /// largest eigenvalues found (`topv[i]`: the i-th of every lane), and per lane T's trace,
    /// Σλ² and norm.
    sa: Vec<Lane<W>>,
    nb2: Vec<Lane<W>>,
    topv: Vec<Lane<W>>,
    trace: Lane<W>,
    frob2: Lane<W>,
    tnorm: Lane<W>,
    /// The next solve skips the Householder step ([`LaneEigen::keep_reduction`]).
    reduced: bool,
    /// [`Want::Top`]: how many of `topv` the next solve may take as found (loaded with the
    /// tridiagonal forms); after a solve, the lanes whose values were found but did not
    /// decide the count (more values may).
    known: usize,
    undecided: Bits,
    /// [`Want::Top`]: only the first k values of a lane are eigenvalues (the rest are an
    /// upper bound on the next one).
    partial: bool,
}

/// Which eigenvectors a solve computes.
#[derive(Clone, Copy)]
pub(crate) enum Want<'a> {
    /// Every one, by accumulating the QL rotations (cheapest for small n).
    All,
    /// The leading `count(values)` of each lane (values descending), each from a twisted
    /// factorisation of T − λI and the stored reflectors: O(n²) per vector instead of the
    /// O(n³) of accumulated rotations. A lane whose T splits, or whose wanted eigenvalues
    /// are not isolated (gap ≤ 1e-4·‖T‖), fails and is solved by the scalar solver.
    Leading(&'a dyn Fn(&[f64]) -> usize),
    /// The leading vectors as for [`Want::Leading`], but from only the `usize` (≤ [`MAX_TOP`])
    /// largest eigenvalues (Laguerre's iteration, `laguerre.rs`, instead of the whole spectrum by QL),
    /// their count by the rule where these decide it (`decide.rs`). A lane they do not
    /// decide, or that fails, is not `ok`: the caller solves it by another route.
    Top(usize, TopRule),
}

/// How [`Want::Top`] counts a lane's vectors (the matrices' rank is n).
#[derive(Clone, Copy, Debug)]
pub(crate) enum TopRule {
    /// The tangent rule, capped at `l_max`, decided from bounds on the rest of the spectrum.
    Tangent { l_max: Option<usize> },
    /// This many (already capped), decided where it is within the values found.
    Fixed(usize),
    /// Never decided (tests: the values alone).
    #[cfg(test)]
    Never,
}

/// Eigenvalues' absolute error bound in [`Want::Top`], in units of ε‖T‖ (the QL solver's
/// deflation threshold is one, the Householder step leaves a few).
pub(super) const TOP_ERROR: f64 = 64.0;

/// Most values a [`Want::Top`] solve finds (more are left to the full route).
pub(crate) const MAX_TOP: usize = 8;

impl<const W: usize> LaneEigen<W> {
    /// A workspace for n × n matrices (n ≥ 1).
    pub(crate) fn new(n: usize) -> Self {
        let lanes = |len: usize| vec![Lane::splat(0.0); len];
        LaneEigen {
            n,
            a: lanes(n * n),
            d: lanes(n),
            e: lanes(n),
            tau: lanes(n),
            hv: lanes(n * n),
            z: lanes(n * n),
            w: lanes(n),
            p: lanes(n),
            values: vec![0.0; n * W],
            columns: vec![0; n * W],
            ok: [false; W],
            network: sorting_network(n),
            order: lanes(n),
            td: Vec::new(),
            te: Vec::new(),
            top: Vec::new(),
            count: [0; W],
            leading: false,
            lp: Vec::new(),
            dp: Vec::new(),
            um: Vec::new(),
            dm: Vec::new(),
            sa: Vec::new(),
            nb2: Vec::new(),
            topv: Vec::new(),
            trace: Lane::splat(0.0),
            frob2: Lane::splat(0.0),
            tnorm: Lane::splat(0.0),
            partial: false,
            reduced: false,
            known: 0,
            undecided: 0,
        }
    }

    /// Matrix size n.
    pub(crate) fn n(&self) -> usize {
        self.n
    }

    /// Lane `j` takes lane `i` of `from`'s tridiagonal form (T and its reflectors, as a
    /// [`Want::Top`] solve leaves them) and its first `known` top values, or a zero T with
    /// `None`; then [`LaneEigen::keep_reduction`] before the solve.
    pub(crate) fn load_reduced_lane<const V: usize>(
        &mut self,
        j: usize,
        from: Option<(&LaneEigen<V>, usize)>,
        known: usize,
    ) {
        let n = self.n;
        self.topv
            .resize(self.topv.len().max(known), Lane::splat(0.0));
        for (t, v) in self.topv.iter_mut().take(known).enumerate() {
            v[j] = from.map_or(0.0, |(f, i)| f.topv[t][i]);
        }
        let pairs = [
            (&mut self.d, from.map(|(f, _)| &f.td)),
            (&mut self.e, from.map(|(f, _)| &f.te)),
            (&mut self.tau, from.map(|(f, _)| &f.tau)),
        ];
        for (dst, src) in pairs {
            match (src, from) {
                (Some(src), Some((_, i))) => {
                    for (d, s) in dst.iter_mut().zip(src) {
                        d[j] = s[i];
                    }
                }
                _ => dst.iter_mut().for_each(|d| d[j] = 0.0),
            }
        }
        // Reflector r: hv[r·n + r + 1 .. r·n + n] (the rest is never read).
        for r in 0..n.saturating_sub(2) {
            let span = r * n + r + 1..r * n + n;
            match from {
                Some((f, i)) => {
                    for (d, s) in self.hv[span.clone()].iter_mut().zip(&f.hv[span]) {
                        d[j] = s[i];
                    }
                }
                None => self.hv[span].iter_mut().for_each(|d| d[j] = 0.0),
            }
        }
    }

    /// The next solve starts from the tridiagonal forms already in place
    /// ([`LaneEigen::load_reduced_lane`]'s, or the last [`Want::Top`] solve's own, which
    /// leaves T untouched) and, if it is a [`Want::Top`], from the first `known` top values
    /// found there: the same steps after the reduction and those values, so each lane gets
    /// the bits a solve from its matrix gives.
    pub(crate) fn keep_reduction(&mut self, known: usize) {
        self.reduced = true;
        self.known = known;
    }

    /// After a [`Want::Top`] solve: lane j's values were found but did not decide its count.
    pub(crate) fn undecided(&self, j: usize) -> bool {
        self.undecided >> j & 1 == 1
    }

    /// Householder, QL, the per-lane sort and the wanted vectors with the instructions of `s`.
    #[inline(always)]
    fn run<S: Simd<W>>(&mut self, s: S, want: Want<'_>) {
        if !std::mem::take(&mut self.reduced) {
            self.tridiagonalize(s);
        }
        self.partial = false;
        match want {
            Want::All => {
                self.leading = false;
                self.form_q(s);
                let failed = self.ql::<S, true>(s);
                self.sort(s, failed);
            }
            Want::Leading(count) => {
                self.leading = true;
                self.td.clone_from(&self.d);
                self.te.clone_from(&self.e);
                let failed = self.ql::<S, false>(s);
                self.sort(s, failed);
                let n = self.n;
                for j in 0..W {
                    self.count[j] = if self.ok[j] {
                        count(&self.values[j * n..(j + 1) * n]).min(n)
                    } else {
                        0
                    };
                }
                self.leading_vectors(s);
            }
            Want::Top(k, rule) => {
                self.leading = true;
                self.partial = true;
                self.td.clone_from(&self.d);
                self.te.clone_from(&self.e);
                let n = self.n;
                let k = k.clamp(1, MAX_TOP).min(n);
                let failed = self.top_values(s, k);
                let decision = self.top_counts(s, k, rule);
                self.undecided = !failed & !decision.decided;
                for j in 0..W {
                    let solved = (!failed & decision.decided) >> j & 1 == 1;
                    self.ok[j] = solved;
                    self.count[j] = 0;
                    if !solved {
                        continue;
                    }
                    // The values past the ones found: the bound on the next (the gap test).
                    let vals = &mut self.values[j * n..(j + 1) * n];
                    for (v, t) in vals.iter_mut().zip(&self.topv[..k]) {
                        *v = t[j];
                    }
                    vals[k..].fill(decision.next[j]);
                    self.count[j] = (decision.count[j] as usize).min(k);
                }
                self.leading_vectors(s);
            }
        }
    }

    /// Per lane: eigenvalues descending, ties in index order — the order of a stable sort,
    /// here by a sorting network on (value, index) pairs, every lane at once.
    #[inline(always)]
    fn sort<S: Simd<W>>(&mut self, s: S, failed: [bool; W]) {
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
fn sorting_network(n: usize) -> Vec<(u8, u8)> {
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

/// The results of a solved [`LaneEigen`], whatever its width.
pub(crate) trait LaneView {
    /// Lane j converged.
    fn ok(&self, j: usize) -> bool;
    /// Eigenvalues of lane j, descending.
    fn values(&self, j: usize) -> &[f64];
    /// The unit eigenvector of lane j's i-th largest eigenvalue into `out` (len n).
    fn vector(&self, j: usize, i: usize, out: &mut [f64]);
    /// [`Want::Leading`]: the count lane j's vectors were computed for (the l rule's
    /// answer, so the caller need not run it again); `None` when every vector is there.
    fn count(&self, j: usize) -> Option<usize>;
    /// Only the first few values are eigenvalues ([`Want::Top`]; at least `count(j)` of
    /// them): the rest bound the next one from above.
    fn partial(&self) -> bool;
}

impl<const W: usize> LaneView for LaneEigen<W> {
    fn ok(&self, j: usize) -> bool {
        self.ok[j]
    }

    fn values(&self, j: usize) -> &[f64] {
        &self.values[j * self.n..(j + 1) * self.n]
    }

    fn vector(&self, j: usize, i: usize, out: &mut [f64]) {
        let n = self.n;
        if self.leading {
            debug_assert!(i < self.count[j]);
            for (o, z) in out.iter_mut().zip(&self.top[i * n..(i + 1) * n]) {
                *o = z[j];
            }
            return;
        }
        let c = self.columns[j * n + i];
        for (o, z) in out.iter_mut().zip(&self.z[c * n..(c + 1) * n]) {
            *o = z[j];
        }
    }

    fn count(&self, j: usize) -> Option<usize> {
        self.leading.then_some(self.count[j])
    }

    fn partial(&self) -> bool {
        self.partial
    }
}

impl LaneEigen<LANES> {
    /// Eigenvalues and vectors of the [`LANES`] matrices in `a`. Afterwards `ok(j)` tells
    /// whether lane j converged, `values(j)` gives its eigenvalues descending (ties in
    /// index order) and `vector(j, i)` the unit vector of the i-th.
    pub(crate) fn solve(&mut self, want: Want<'_>) {
        #[cfg(target_arch = "x86_64")]
        {
            if let Some(s) = Avx512::detect() {
                // SAFETY: the token exists only if the CPU has AVX-512F.
                return unsafe { self.solve_avx512(s, want) };
            }
            if let Some(s) = Avx2::detect() {
                // SAFETY: the token exists only if the CPU has AVX2 and FMA.
                return unsafe { self.solve_avx2(s, want) };
            }
            if crate::cpu::fma() {
                // SAFETY: the CPU has FMA (`cpu::fma` checks it).
                return unsafe { self.solve_portable_fma(want) };
            }
        }
        #[cfg(target_arch = "aarch64")]
        if crate::cpu::path() == crate::cpu::Path::Neon {
            return self.run(super::simd::Neon, want);
        }
        self.run(Portable, want)
    }

    /// The portable lanes with hardware fused multiply-adds: what `PTS_SIMD=portable` runs
    /// on an x86 CPU with FMA (`f64::mul_add` is otherwise a library call).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "fma")]
    fn solve_portable_fma(&mut self, want: Want<'_>) {
        self.run(Portable, want)
    }

    /// [`LaneEigen::run`] compiled for AVX-512F.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    fn solve_avx512(&mut self, s: Avx512, want: Want<'_>) {
        self.run(s, want)
    }

    /// [`LaneEigen::run`] compiled for AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn solve_avx2(&mut self, s: Avx2, want: Want<'_>) {
        self.run(s, want)
    }
}

impl LaneEigen<1> {
    /// [`LaneEigen::solve`] of one matrix: the same arithmetic as its lane in a batch.
    pub(crate) fn solve(&mut self, want: Want<'_>) {
        #[cfg(target_arch = "x86_64")]
        {
            if crate::cpu::fma() {
                // SAFETY: the CPU has FMA (`cpu::fma` checks it).
                return unsafe { self.solve_fma(want) };
            }
        }
        self.run(Portable, want)
    }

    /// The portable code with hardware fused multiply-adds (`f64::mul_add` is otherwise a
    /// library call).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "fma")]
    fn solve_fma(&mut self, want: Want<'_>) {
        self.run(Portable, want)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sym(n: usize, seed: u64) -> Vec<f64> {
        let mut s = seed;
        let mut next = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        let mut a = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..=i {
                let v = next();
                a[i * n + j] = v;
                a[j * n + i] = v;
            }
        }
        a
    }

    fn load<const W: usize>(eig: &mut LaneEigen<W>, j: usize, m: &[f64]) {
        for (slot, v) in eig.a.iter_mut().zip(m) {
            slot[j] = *v;
        }
    }

    #[test]
    fn eigenpairs_of_every_lane_satisfy_a_v_equals_lambda_v() {
        for n in [1usize, 2, 3, 5, 10, 17, 30] {
            let mats: Vec<Vec<f64>> = (0..LANES)
                .map(|j| sym(n, 7 + j as u64 + 100 * n as u64))
                .collect();
            let mut eig = LaneEigen::<LANES>::new(n);
            for (j, m) in mats.iter().enumerate() {
                load(&mut eig, j, m);
            }
            eig.solve(Want::All);
            let mut v = vec![0.0; n];
            for (j, m) in mats.iter().enumerate() {
                assert!(eig.ok(j));
                let vals = eig.values(j);
                assert!(vals.windows(2).all(|w| w[0] >= w[1]));
                let trace: f64 = (0..n).map(|i| m[i * n + i]).sum();
                assert!((vals.iter().sum::<f64>() - trace).abs() < 1e-12 * n as f64);
                for i in 0..n {
                    eig.vector(j, i, &mut v);
                    let norm: f64 = v.iter().map(|x| x * x).sum();
                    assert!((norm - 1.0).abs() < 1e-13);
                    for r in 0..n {
                        let av: f64 = (0..n).map(|c| m[r * n + c] * v[c]).sum();
                        assert!((av - vals[i] * v[r]).abs() < 1e-13, "n={n} lane={j} i={i}");
                    }
                }
            }
        }
    }

    /// Bᵀ·B of a random n × (n + 3) matrix with singular values spread over two decades.
    fn gram(n: usize, seed: u64) -> Vec<f64> {
        let b = sym(n + 3, seed);
        let mut g = vec![0.0; n * n];
        for r in 0..n {
            for c in 0..n {
                g[r * n + c] = (0..n + 3)
                    .map(|t| {
                        b[t * (n + 3) + r] * b[t * (n + 3) + c] * (0.8f64).powi(r as i32 + c as i32)
                    })
                    .sum();
            }
        }
        g
    }

    /// The top route's values are the QL route's to rounding; a second solve from the loaded
    /// tridiagonal forms with the first values carried over gives the same bits as from
    /// scratch, and as width 1.
    #[test]
    fn top_values_match_the_full_spectrum_and_carry_over() {
        for n in [4usize, 10, 30] {
            let mats: Vec<Vec<f64>> = (0..LANES).map(|j| gram(n, 40 + j as u64)).collect();
            let mut full = LaneEigen::<LANES>::new(n);
            let mut top = LaneEigen::<LANES>::new(n);
            for (j, m) in mats.iter().enumerate() {
                load(&mut full, j, m);
                load(&mut top, j, m);
            }
            full.solve(Want::All);
            let never = TopRule::Never;
            top.solve(Want::Top(3, never));
            let mut found = 0;
            for j in 0..LANES {
                assert!(!top.ok(j) && full.ok(j));
                if !top.undecided(j) {
                    continue; // a failed start: left to the full route
                }
                found += 1;
                let norm = full.values(j)[0];
                for i in 0..3 {
                    let (got, want) = (top.topv[i][j], full.values(j)[i]);
                    assert!(
                        (got - want).abs() < 1e-13 * norm,
                        "n={n} lane={j} i={i}: {got} vs {want}"
                    );
                }
            }
            assert!(found >= LANES - 2, "n={n}: {found}");
            // Two more values, from the forms and the three found, in another workspace …
            let mut later = LaneEigen::<LANES>::new(n);
            for j in 0..LANES {
                later.load_reduced_lane(LANES - 1 - j, Some((&top, j)), 3);
            }
            later.keep_reduction(3);
            later.solve(Want::Top(5, never));
            // … equal a from-scratch solve of five, and a lone one.
            let mut fresh = LaneEigen::<LANES>::new(n);
            for (j, m) in mats.iter().enumerate() {
                load(&mut fresh, j, m);
            }
            fresh.solve(Want::Top(5, never));
            let mut alone = LaneEigen::<1>::new(n);
            load(&mut alone, 0, &mats[2]);
            alone.solve(Want::Top(3, never));
            alone.keep_reduction(3);
            alone.solve(Want::Top(5, never));
            let five = 5.min(n);
            for j in (0..LANES).filter(|&j| top.undecided(j) && fresh.undecided(j)) {
                for i in 0..five {
                    assert_eq!(
                        later.topv[i][LANES - 1 - j].to_bits(),
                        fresh.topv[i][j].to_bits()
                    );
                    let norm = full.values(j)[0];
                    assert!((fresh.topv[i][j] - full.values(j)[i]).abs() < 1e-13 * norm);
                }
            }
            if top.undecided(2) && fresh.undecided(2) {
                for i in 0..five {
                    assert_eq!(alone.topv[i][0].to_bits(), fresh.topv[i][2].to_bits());
                }
            }
        }
    }

    /// A matrix gets the same bits alone (width 1, as the stream solves it), in lane 0 of an
    /// otherwise empty batch, and among other matrices.
    #[test]
    fn a_lane_does_not_depend_on_its_neighbours_or_the_width() {
        for n in [4usize, 9, 30] {
            let m = sym(n, 3 + n as u64);
            let mut alone = LaneEigen::<1>::new(n);
            load(&mut alone, 0, &m);
            alone.solve(Want::All);
            let mut lonely = LaneEigen::<LANES>::new(n);
            load(&mut lonely, 0, &m);
            lonely.solve(Want::All);
            let mut crowd = LaneEigen::<LANES>::new(n);
            for j in 0..LANES {
                load(&mut crowd, j, &sym(n, 50 + j as u64));
            }
            load(&mut crowd, 5, &m);
            crowd.solve(Want::All);
            assert_eq!(alone.values(0), crowd.values(5));
            assert_eq!(alone.values(0), lonely.values(0));
            let (mut a, mut b, mut c) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
            for i in 0..n {
                alone.vector(0, i, &mut a);
                crowd.vector(5, i, &mut b);
                lonely.vector(0, i, &mut c);
                assert_eq!(a, b);
                assert_eq!(a, c);
            }
        }
    }

    #[test]
    fn instruction_sets_agree() {
        let n = 12;
        let fill = |eig: &mut LaneEigen<LANES>| {
            for j in 0..LANES {
                load(eig, j, &sym(n, 900 + j as u64));
            }
        };
        let mut portable = LaneEigen::<LANES>::new(n);
        fill(&mut portable);
        portable.run(Portable, Want::All);
        let mut fast = LaneEigen::<LANES>::new(n);
        fill(&mut fast);
        fast.solve(Want::All);
        #[cfg(target_arch = "x86_64")]
        if let Some(avx2) = super::super::simd::Avx2::detect() {
            let mut other = LaneEigen::<LANES>::new(n);
            fill(&mut other);
            // SAFETY: the token proves AVX2 and FMA.
            unsafe { other.solve_avx2(avx2, Want::All) };
            assert_eq!(other.values, portable.values);
            assert_eq!(other.z, portable.z);
        }
        #[cfg(target_arch = "aarch64")]
        {
            let mut other = LaneEigen::<LANES>::new(n);
            fill(&mut other);
            other.run(super::super::simd::Neon, Want::All);
            assert_eq!(other.values, portable.values);
            assert_eq!(other.z, portable.z);
        }
        let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
        for j in 0..LANES {
            assert!(portable.ok(j) && fast.ok(j));
            for (u, v) in portable.values(j).iter().zip(fast.values(j)) {
                assert!((u - v).abs() < 1e-13, "{u} vs {v}");
            }
            for i in 0..n {
                portable.vector(j, i, &mut a);
                fast.vector(j, i, &mut b);
                let dot: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
                assert!(
                    (dot.abs() - 1.0).abs() < 1e-10,
                    "lane {j} vector {i}: {dot}"
                );
            }
        }
    }

    /// The leading vectors by twisted factorisations are those of the full accumulation (up
    /// to sign), alone and in a batch alike.
    #[test]
    fn leading_vectors_match_the_accumulated_ones() {
        for n in [17usize, 30] {
            let mats: Vec<Vec<f64>> = (0..LANES).map(|j| sym(n, 300 + j as u64)).collect();
            let mut all = LaneEigen::<LANES>::new(n);
            let mut top = LaneEigen::<LANES>::new(n);
            for (j, m) in mats.iter().enumerate() {
                load(&mut all, j, m);
                load(&mut top, j, m);
            }
            all.solve(Want::All);
            let three = |_: &[f64]| 3;
            top.solve(Want::Leading(&three));
            let mut alone = LaneEigen::<1>::new(n);
            load(&mut alone, 0, &mats[7]);
            alone.solve(Want::Leading(&three));
            let (mut a, mut b, mut c) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
            for j in 0..LANES {
                assert!(top.ok(j), "lane {j}");
                // Root-free QL (values only) and QL with rotations: the same values to rounding.
                for (u, v) in top.values(j).iter().zip(all.values(j)) {
                    assert!((u - v).abs() < 1e-13, "n={n} lane={j}: {u} vs {v}");
                }
                for i in 0..3 {
                    all.vector(j, i, &mut a);
                    top.vector(j, i, &mut b);
                    let dot: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
                    assert!(
                        (dot.abs() - 1.0).abs() < 1e-10,
                        "n={n} lane={j} i={i}: {dot}"
                    );
                    if j == 7 {
                        alone.vector(0, i, &mut c);
                        assert_eq!(b, c);
                    }
                }
            }
        }
    }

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

    #[test]
    fn diagonal_and_zero_matrices_keep_the_axis_basis() {
        let n = 4;
        let mut eig = LaneEigen::<LANES>::new(n);
        let diag = [2.0, 5.0, 5.0, 1.0];
        for i in 0..n {
            eig.a[i * n + i][0] = diag[i];
        }
        eig.solve(Want::All);
        assert!(eig.ok(0) && eig.ok(1));
        assert_eq!(eig.values(0), &[5.0, 5.0, 2.0, 1.0]);
        let mut v = vec![0.0; n];
        eig.vector(0, 0, &mut v);
        assert_eq!(v, [0.0, 1.0, 0.0, 0.0]);
        eig.vector(0, 1, &mut v);
        assert_eq!(v, [0.0, 0.0, 1.0, 0.0]);
        assert_eq!(eig.values(1), &[0.0; 4]);
    }
}
