//! [`LANES`] symmetric eigenproblems of one size solved together, one per SIMD lane.
//!
//! A scan decomposes thousands of 4×4 … 30×30 Gram matrices. One at a time, each step of a
//! small eigensolver is a short dependent chain (a square root, a division, a few flops):
//! latency, not arithmetic, bounds it. Here lane j of every array belongs to matrix j, so
//! each step is one vector instruction for [`LANES`] matrices (one AVX-512 register, two AVX2
//! ones), and the control flow is shared:
//! 1. Householder reduction to tridiagonal form T = Qᵀ G Q (LAPACK `dsytd2`), Q formed,
//! 2. implicit QL with Wilkinson shifts and accumulated rotations (EISPACK `tql2`), run in
//!    lockstep: every lane sweeps the same rows; a lane whose block of T has already split
//!    off (or converged) gets the identity rotation, which leaves its numbers untouched.
//!
//! Each lane therefore gets exactly the arithmetic it would get alone — the result of a
//! matrix does not depend on its neighbours, on the batch it was in or on the instruction
//! set (no fused multiply-adds: Rust never contracts `a * b + c`, and division and square
//! roots are correctly rounded everywhere). A lane that meets a zero rotation or does not
//! converge is reported as failed; the caller solves it another way.

/// Matrices solved together in a batch (two AVX-512 registers of f64). A lone block is
/// solved with width 1 — the same arithmetic, so the same bits.
pub(crate) const LANES: usize = 16;

/// One f64 per lane, aligned to a cache line so that no vector load or store straddles two.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(64))]
pub(crate) struct Lane<const W: usize>(pub(crate) [f64; W]);

impl<const W: usize> Lane<W> {
    /// Every lane `v`.
    pub(crate) const fn splat(v: f64) -> Self {
        Lane([v; W])
    }
}

impl<const W: usize> std::ops::Deref for Lane<W> {
    type Target = [f64; W];
    fn deref(&self) -> &[f64; W] {
        &self.0
    }
}

impl<const W: usize> std::ops::DerefMut for Lane<W> {
    fn deref_mut(&mut self) -> &mut [f64; W] {
        &mut self.0
    }
}

/// QL sweeps allowed per eigenvalue before a lane counts as failed (EISPACK's 30).
const MAX_SWEEPS: usize = 30;

/// Below this, the norm of a rotation's (f, g) counts as zero (the lane is failed): the
/// inputs are scaled to max|x| ∈ [1, 2), so such values only arise from exact cancellation.
const TINY_ROTATION: f64 = 1e-150;

#[cfg(target_arch = "x86_64")]
use super::simd::{Avx2, Avx512};
use super::simd::{Bits, Portable, Simd};

/// Workspace for W problems of size n × n (W ≤ 16).
pub(crate) struct LaneEigen<const W: usize> {
    n: usize,
    /// The matrices, row-major, full (both triangles): entry (r, c) is `a[r * n + c]`.
    /// Destroyed by [`LaneEigen::solve`].
    pub(crate) a: Vec<Lane<W>>,
    d: Vec<Lane<W>>,
    e: Vec<Lane<W>>,
    tau: Vec<Lane<W>>,
    /// Householder vectors: reflector k is `hv[k * n + k + 1 .. k * n + n]` (leading 1).
    hv: Vec<Lane<W>>,
    /// Eigenvector matrices, transposed: entry (r, c) of Z is `z[c * n + r]`.
    z: Vec<Lane<W>>,
    w: Vec<Lane<W>>,
    /// Per lane: eigenvalues descending and the column of Z holding each one's vector.
    values: Vec<f64>,
    columns: Vec<usize>,
    /// Per lane: the solve succeeded.
    ok: [bool; W],
}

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
            values: vec![0.0; n * W],
            columns: vec![0; n * W],
            ok: [false; W],
        }
    }

    /// Matrix size n.
    pub(crate) fn n(&self) -> usize {
        self.n
    }

    #[inline(always)]
    /// Householder, Q, QL and the per-lane sort with the instruction set of `s`.
    fn run<S: Simd<W>>(&mut self, s: S) {
        self.tridiagonalize(s);
        self.form_q(s);
        let failed = self.ql(s);
        self.sort(failed);
    }

    /// Householder reduction of `a` to (d, e); reflectors into `hv`, `tau`.
    #[inline(always)]
    fn tridiagonalize<S: Simd<W>>(&mut self, s: S) {
        let n = self.n;
        let a = &mut self.a;
        let w = &mut self.w;
        let (zero, one, negz) = (s.splat(0.0), s.splat(1.0), s.splat(-0.0));
        for k in 0..n.saturating_sub(2) {
            let m = n - k - 1;
            let alpha = s.load(&a[(k + 1) * n + k]);
            let mut xnorm2 = zero;
            for i in k + 2..n {
                let x = s.load(&a[i * n + k]);
                xnorm2 = s.mul_add(x, x, xnorm2);
            }
            // A lane whose column is already reduced gets H = I (tau = 0, v = e_1).
            let reduced = s.eq(xnorm2, zero);
            let norm = s.sqrt(s.add(s.mul(alpha, alpha), xnorm2));
            let b = s.select(s.gt(alpha, zero), s.sub(s.splat(-0.0), norm), norm);
            let tau = s.select(reduced, zero, s.div(s.sub(b, alpha), s.select(reduced, one, b)));
            let den = s.select(reduced, one, s.sub(alpha, b));
            let scale = s.select(reduced, zero, s.div(one, den));
            s.store(&mut self.tau[k], tau);
            s.store(&mut self.e[k], s.select(reduced, alpha, b));
            let hv = &mut self.hv[k * n + k + 1..k * n + n];
            hv[0] = Lane::splat(1.0);
            for i in 1..m {
                let slot = &mut a[(k + 1 + i) * n + k];
                let x = s.mul(s.load(slot), scale);
                s.store(slot, x);
                s.store(&mut hv[i], x);
            }
            // w = tau·A22·v, then w += -(tau/2)(wᵀv)·v, A22 = a[k+1.., k+1..].
            let mut wv = zero;
            for i in 0..m {
                let row = &a[(k + 1 + i) * n + k + 1..(k + 1 + i) * n + n];
                let mut acc = zero;
                for (r, v) in row.iter().zip(hv.iter()) {
                    acc = s.mul_add(s.load(r), s.load(v), acc);
                }
                let acc = s.mul(acc, tau);
                wv = s.mul_add(acc, s.load(&hv[i]), wv);
                s.store(&mut w[i], acc);
            }
            let alpha2 = s.mul(s.mul(s.splat(-0.5), tau), wv);
            for i in 0..m {
                let wi = s.mul_add(alpha2, s.load(&hv[i]), s.load(&w[i]));
                s.store(&mut w[i], wi);
            }
            // A22 -= v wᵀ + w vᵀ.
            for i in 0..m {
                let (nvi, nwi) = (s.sub(negz, s.load(&hv[i])), s.sub(negz, s.load(&w[i])));
                let row = &mut a[(k + 1 + i) * n + k + 1..(k + 1 + i) * n + n];
                for ((r, vc), wc) in row.iter_mut().zip(hv.iter()).zip(w.iter()) {
                    // r - v_i w_c - w_i v_c as two fused steps on the negated factors.
                    let r1 = s.mul_add(nvi, s.load(wc), s.load(r));
                    s.store(r, s.mul_add(nwi, s.load(vc), r1));
                }
            }
        }
        for k in 0..n {
            self.d[k] = a[k * n + k];
        }
        if n >= 2 {
            self.e[n - 2] = a[(n - 1) * n + n - 2];
        }
        self.e[n - 1] = Lane::splat(0.0);
    }

    /// Z = Q = H_0 H_1 ⋯ H_{n-3}, accumulated backwards (LAPACK `dorg2l`'s order).
    #[inline(always)]
    fn form_q<S: Simd<W>>(&mut self, s: S) {
        let n = self.n;
        let z = &mut self.z;
        for c in 0..n {
            for r in 0..n {
                z[c * n + r] = Lane::splat(if r == c { 1.0 } else { 0.0 });
            }
        }
        for k in (0..n.saturating_sub(2)).rev() {
            let tau = s.load(&self.tau[k]);
            let hv = &self.hv[k * n + k + 1..k * n + n];
            // Columns ≤ k are untouched by H_k (their rows k+1.. are zero).
            for c in k + 1..n {
                let col = &mut z[c * n + k + 1..c * n + n];
                let mut acc = s.splat(0.0);
                for (q, v) in col.iter().zip(hv) {
                    acc = s.mul_add(s.load(v), s.load(q), acc);
                }
                let nacc = s.sub(s.splat(-0.0), s.mul(acc, tau));
                for (q, v) in col.iter_mut().zip(hv) {
                    s.store(q, s.mul_add(nacc, s.load(v), s.load(q)));
                }
            }
        }
    }

    /// Implicit QL on (d, e) with rotations accumulated into Z, all lanes in lockstep.
    /// Each lane deflates at its own pace (its own l); a sweep covers the union of the
    /// lanes' row ranges. Returns the lanes that failed.
    #[inline(always)]
    fn ql<S: Simd<W>>(&mut self, s: S) -> [bool; W] {
        let n = self.n;
        let (d, e, z) = (&mut self.d, &mut self.e, &mut self.z);
        let (zero, one, two) = (s.splat(0.0), s.splat(1.0), s.splat(2.0));
        let (tiny2, eps, negz) = (s.splat(TINY_ROTATION * TINY_ROTATION), s.splat(f64::EPSILON), s.splat(-0.0));
        let all: Bits = if W >= 16 { Bits::MAX } else { (1 << W) - 1 };
        let last = (n - 1) as f64;
        let mut failed: Bits = 0;
        // Lanes whose rows are all deflated; l_v: each lane's current top row l.
        let mut done: Bits = if n <= 1 { all } else { 0 };
        let mut l_v = zero;
        let mut sweeps = [0usize; W];
        // negligible[i]: bit j set where lane j's e[i] is negligible.
        let mut negligible: [Bits; 64] = [0; 64];
        let (mut l_buf, mut m_buf) = (Lane::splat(0.0), Lane::splat(0.0));
        // An off-diagonal is negligible below ε·‖T‖ (‖T‖ ≥ max_i |d_i| + |e_i|; EISPACK
        // tql2's test): the Householder step already left every eigenvalue an absolute error
        // of that order, so iterating further on tiny ones (as a relative test does, many
        // sweeps on graded spectra) buys no accuracy.
        let mut norm = zero;
        for i in 0..n {
            let row = s.add(s.abs(s.load(&d[i])), s.abs(s.load(&e[i])));
            norm = s.select(s.gt(row, norm), row, norm);
        }
        let tol = s.mul(eps, norm);
        let mut l_of = [0usize; W];
        let mut m_of = [0usize; W];
        loop {
            let mut live = all & !(done | failed);
            if live == 0 {
                break;
            }
            s.store(&mut l_buf, l_v);
            let l_min = each_bit(live).map(|j| l_buf[j] as usize).min().unwrap_or(0);
            for i in l_min..n - 1 {
                negligible[i] = !s.bits(s.gt(s.abs(s.load(&e[i])), tol));
            }
            // m = the first row ≥ l with a negligible e[m] (row n-1 if none); a lane with
            // m = l has found an eigenvalue: its l moves down (as often as it must).
            let mut m_v;
            loop {
                m_v = s.splat(last);
                for i in (l_min..n - 1).rev() {
                    let at_or_below_l = s.bits(s.gt(s.splat(i as f64 + 0.5), l_v));
                    m_v = s.select(s.mask(negligible[i] & at_or_below_l), s.splat(i as f64), m_v);
                }
                let deflated = live & s.bits(s.eq(m_v, l_v));
                if deflated == 0 {
                    break;
                }
                l_v = s.select(s.mask(deflated), s.add(l_v, one), l_v);
                for j in each_bit(deflated) {
                    sweeps[j] = 0;
                }
                let finished = deflated & s.bits(s.gt(l_v, s.splat(last - 0.5)));
                done |= finished;
                live &= !finished;
                if live == 0 {
                    break;
                }
            }
            for j in each_bit(live) {
                sweeps[j] += 1;
                if sweeps[j] > MAX_SWEEPS {
                    failed |= 1 << j;
                    live &= !(1 << j);
                }
            }
            if live == 0 {
                continue;
            }
            s.store(&mut l_buf, l_v);
            s.store(&mut m_buf, m_v);
            let (mut lo_row, mut hi_row) = (n, 0);
            for j in 0..W {
                // Clamped: dead lanes hold stale rows, read (never used) by the gathers.
                l_of[j] = (l_buf[j] as usize).min(n - 1);
                m_of[j] = (m_buf[j] as usize).min(n - 1);
                if live >> j & 1 == 1 {
                    lo_row = lo_row.min(l_of[j]);
                    hi_row = hi_row.max(m_of[j]);
                }
            }
            // Wilkinson shift of each live lane from its own rows (others: a harmless 0).
            let act = s.mask(live);
            let gather = |v: &[Lane<W>], row: &[usize; W], add: usize| -> Lane<W> {
                Lane(std::array::from_fn(|j| v[(row[j] + add).min(n - 1)][j]))
            };
            let dl = s.load(&gather(d, &l_of, 0));
            let dl1 = s.load(&gather(d, &l_of, 1));
            let el = s.select(act, s.load(&gather(e, &l_of, 0)), one);
            let dm = s.load(&gather(d, &m_of, 0));
            let h = s.div(s.sub(dl1, dl), s.mul(two, el));
            let r = s.sqrt(s.add(s.mul(h, h), one));
            let shifted = s.add(s.sub(dm, dl), s.div(el, s.add(h, s.copysign(r, h))));
            let mut g = s.select(act, shifted, zero);
            let (mut sv, mut cv, mut p) = (one, one, zero);
            // "l ≤ i < m" is two vector compares per row.
            let l_lo = s.sub(l_v, s.splat(0.5));
            let m_hi = m_v;
            for i in (lo_row..hi_row).rev() {
                let row = s.splat(i as f64);
                let here = live & s.bits(s.gt(row, l_lo)) & s.bits(s.gt(m_hi, row));
                if here == 0 {
                    continue;
                }
                let (di, di1, ei) = (s.load(&d[i]), s.load(&d[i + 1]), s.load(&e[i]));
                let f = s.mul(sv, ei);
                let b = s.mul(cv, ei);
                let r2 = s.mul_add(f, f, s.mul(g, g));
                // A (near) zero rotation: this lane is solved another way.
                let broken = here & !s.bits(s.gt(r2, tiny2));
                failed |= broken;
                live &= !broken;
                let go = s.mask(here & !broken);
                // One division per rotation (the divider is this loop's bottleneck).
                let r = s.sqrt(r2);
                let inv = s.div(one, s.select(go, r, one));
                let sn = s.mul(f, inv);
                let cn = s.mul(g, inv);
                let gn = s.sub(di1, p);
                let rn = s.add(s.mul(s.sub(di, gn), sn), s.mul(s.mul(two, cn), b));
                let pn = s.mul(sn, rn);
                let ei1 = s.load(&e[i + 1]);
                s.store(&mut e[i + 1], s.select(go, r, ei1));
                s.store(&mut d[i + 1], s.select(go, s.add(gn, pn), di1));
                g = s.select(go, s.sub(s.mul(cn, rn), b), g);
                sv = s.select(go, sn, sv);
                cv = s.select(go, cn, cv);
                p = s.select(go, pn, p);
                let zs = s.select(go, sn, zero);
                let zc = s.select(go, cn, one);
                // Columns i, i+1 of Z (rows i, i+1 of the transposed store).
                let (lo, hi) = z.split_at_mut((i + 1) * n);
                let nzs = s.sub(negz, zs);
                for (za, zb) in lo[i * n..].iter_mut().zip(hi[..n].iter_mut()) {
                    let (x, y) = (s.load(za), s.load(zb));
                    s.store(zb, s.mul_add(zs, x, s.mul(zc, y)));
                    s.store(za, s.mul_add(zc, x, s.mul(nzs, y)));
                }
            }
            let (mut pl, mut gl) = (Lane::splat(0.0), Lane::splat(0.0));
            s.store(&mut pl, p);
            s.store(&mut gl, g);
            for j in 0..W {
                if live >> j & 1 == 1 {
                    let l = l_of[j];
                    d[l][j] -= pl[j];
                    e[l][j] = gl[j];
                    e[m_of[j]][j] = 0.0;
                }
            }
        }
        std::array::from_fn(|j| failed >> j & 1 == 1)
    }

    /// Per lane: eigenvalues descending, ties in index order (a stable insertion sort).
    #[inline(always)]
    fn sort(&mut self, failed: [bool; W]) {
        let n = self.n;
        for j in 0..W {
            self.ok[j] = !failed[j];
            let vals = &mut self.values[j * n..(j + 1) * n];
            let cols = &mut self.columns[j * n..(j + 1) * n];
            for i in 0..n {
                let v = self.d[i][j];
                let mut p = i;
                while p > 0 && vals[p - 1] < v {
                    vals[p] = vals[p - 1];
                    cols[p] = cols[p - 1];
                    p -= 1;
                }
                vals[p] = v;
                cols[p] = i;
            }
        }
    }
}

/// The results of a solved [`LaneEigen`], whatever its width.
pub(crate) trait LaneView {
    /// Lane j converged.
    fn ok(&self, j: usize) -> bool;
    /// Eigenvalues of lane j, descending.
    fn values(&self, j: usize) -> &[f64];
    /// The unit eigenvector of lane j's i-th largest eigenvalue into `out` (len n).
    fn vector(&self, j: usize, i: usize, out: &mut [f64]);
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
        let c = self.columns[j * n + i];
        for (o, z) in out.iter_mut().zip(&self.z[c * n..(c + 1) * n]) {
            *o = z[j];
        }
    }

}

impl LaneEigen<LANES> {
    /// Eigenvalues and vectors of the [`LANES`] matrices in `a`. Afterwards `ok(j)` tells
    /// whether lane j converged, `values(j)` gives its eigenvalues descending (ties in
    /// index order) and `vector(j, i)` the unit vector of the i-th.
    pub(crate) fn solve(&mut self) {
        #[cfg(target_arch = "x86_64")]
        {
            if let Some(s) = Avx512::detect() {
                // SAFETY: the token exists only if the CPU has AVX-512F.
                return unsafe { self.solve_avx512(s) };
            }
            if let Some(s) = Avx2::detect() {
                // SAFETY: the token exists only if the CPU has AVX2 and FMA.
                return unsafe { self.solve_avx2(s) };
            }
        }
        self.run(Portable)
    }

    /// [`LaneEigen::run`] compiled for AVX-512F.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    fn solve_avx512(&mut self, s: Avx512) {
        self.run(s)
    }

    /// [`LaneEigen::run`] compiled for AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn solve_avx2(&mut self, s: Avx2) {
        self.run(s)
    }

}

impl LaneEigen<1> {
    /// [`LaneEigen::solve`] of one matrix: the same arithmetic as its lane in a batch.
    pub(crate) fn solve(&mut self) {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("fma") {
                // SAFETY: the CPU has FMA (checked on the line above).
                return unsafe { self.solve_fma() };
            }
        }
        self.run(Portable)
    }

    /// The portable code with hardware fused multiply-adds (`f64::mul_add` is otherwise a
    /// library call).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "fma")]
    fn solve_fma(&mut self) {
        self.run(Portable)
    }
}

/// The indices of the set bits of `b`, ascending.
fn each_bit(mut b: Bits) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        (b != 0).then(|| {
            let j = b.trailing_zeros() as usize;
            b &= b - 1;
            j
        })
    })
}

/// Fills lanes `0..count` of `g` (n × n, full) with the Gram matrices of `count` consecutive
/// Hankel blocks of `x`: lane j, entry (a, b) is Σ_{c < len} x[k+j+a+c]·x[k+j+b+c], summed
/// in order of c (the same sum for every lane, whatever the batch). Lanes ≥ count are zero.
/// `x` must hold x[k + count - 1 + n - 1 + len - 1].
pub(crate) fn hankel_grams<const W: usize>(
    g: &mut [Lane<W>],
    n: usize,
    len: usize,
    x: &[f64],
    k: usize,
    count: usize,
) {
    if count == W {
        for a in 0..n {
            for b in a..n {
                let mut acc = Lane::splat(0.0);
                for c in 0..len {
                    let xa = &x[k + a + c..k + a + c + W];
                    let xb = &x[k + b + c..k + b + c + W];
                    for j in 0..W {
                        acc[j] += xa[j] * xb[j];
                    }
                }
                g[a * n + b] = acc;
                g[b * n + a] = acc;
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
    use super::*;

    fn sym(n: usize, seed: u64) -> Vec<f64> {
        let mut s = seed;
        let mut next = || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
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
            let mats: Vec<Vec<f64>> = (0..LANES).map(|j| sym(n, 7 + j as u64 + 100 * n as u64)).collect();
            let mut eig = LaneEigen::<LANES>::new(n);
            for (j, m) in mats.iter().enumerate() {
                load(&mut eig, j, m);
            }
            eig.solve();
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

    /// A matrix gets the same bits alone (width 1, as the stream solves it), in lane 0 of an
    /// otherwise empty batch, and among other matrices.
    #[test]
    fn a_lane_does_not_depend_on_its_neighbours_or_the_width() {
        for n in [4usize, 9, 30] {
            let m = sym(n, 3 + n as u64);
            let mut alone = LaneEigen::<1>::new(n);
            load(&mut alone, 0, &m);
            alone.solve();
            let mut lonely = LaneEigen::<LANES>::new(n);
            load(&mut lonely, 0, &m);
            lonely.solve();
            let mut crowd = LaneEigen::<LANES>::new(n);
            for j in 0..LANES {
                load(&mut crowd, j, &sym(n, 50 + j as u64));
            }
            load(&mut crowd, 5, &m);
            crowd.solve();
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
        portable.run(Portable);
        let mut fast = LaneEigen::<LANES>::new(n);
        fill(&mut fast);
        fast.solve();
        #[cfg(target_arch = "x86_64")]
        if let Some(avx2) = super::super::simd::Avx2::detect() {
            let mut other = LaneEigen::<LANES>::new(n);
            fill(&mut other);
            // SAFETY: the token proves AVX2 and FMA.
            unsafe { other.solve_avx2(avx2) };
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
                assert!((dot.abs() - 1.0).abs() < 1e-10, "lane {j} vector {i}: {dot}");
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
        eig.solve();
        assert!(eig.ok(0) && eig.ok(1));
        assert_eq!(eig.values(0), &[5.0, 5.0, 2.0, 1.0]);
        let mut v = vec![0.0; n];
        eig.vector(0, 0, &mut v);
        assert_eq!(v, [0.0, 1.0, 0.0, 0.0]);
        eig.vector(0, 1, &mut v);
        assert_eq!(v, [0.0, 0.0, 1.0, 0.0]);
        assert_eq!(eig.values(1), &[0.0; 4]);
    }

    #[test]
    fn hankel_grams_of_a_full_and_a_partial_batch_agree() {
        let x: Vec<f64> = (0..40).map(|i| ((i * 7919) % 31) as f64 / 31.0 - 0.4).collect();
        let (n, len) = (5, 6);
        let mut full = vec![Lane::<LANES>::splat(0.0); n * n];
        let mut part = vec![Lane::<LANES>::splat(0.0); n * n];
        hankel_grams(&mut full, n, len, &x, 3, LANES);
        hankel_grams(&mut part, n, len, &x, 3, 3);
        for (f, p) in full.iter().zip(&part) {
            assert_eq!(f[..3], p[..3]);
            assert!(p[3..].iter().all(|&v| v == 0.0));
        }
        let direct: f64 = (0..len).map(|c| x[3 + 2 + 1 + c] * x[3 + 2 + 4 + c]).sum();
        assert_eq!(full[n + 4][2], direct);
    }
}
