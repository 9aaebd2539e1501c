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
}

/// A wanted eigenvalue counts as isolated when its neighbours are farther than this times ‖T‖
/// (the scalar solver's threshold): the twisted vector's error angle is then ≲ 2e-12.
const ISOLATED_GAP: f64 = 1e-4;
/// A twisted vector is accepted when |γ_r| ≤ this · n · ε‖T‖ · ‖z‖.
const TWISTED_RESIDUAL: f64 = 64.0;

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
            td: Vec::new(),
            te: Vec::new(),
            top: Vec::new(),
            count: [0; W],
            leading: false,
            lp: Vec::new(),
            dp: Vec::new(),
            um: Vec::new(),
            dm: Vec::new(),
        }
    }

    /// Matrix size n.
    pub(crate) fn n(&self) -> usize {
        self.n
    }

    /// Householder, QL, the per-lane sort and the wanted vectors with the instructions of `s`.
    #[inline(always)]
    fn run<S: Simd<W>>(&mut self, s: S, want: Want<'_>) {
        self.tridiagonalize(s);
        match want {
            Want::All => {
                self.leading = false;
                self.form_q(s);
                let failed = self.ql::<S, true>(s);
                self.sort(failed);
            }
            Want::Leading(count) => {
                self.leading = true;
                self.td.clone_from(&self.d);
                self.te.clone_from(&self.e);
                let failed = self.ql::<S, false>(s);
                self.sort(failed);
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
        }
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
            let tau = s.select(
                reduced,
                zero,
                s.div(s.sub(b, alpha), s.select(reduced, one, b)),
            );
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
    fn ql<S: Simd<W>, const WITH_Z: bool>(&mut self, s: S) -> [bool; W] {
        let n = self.n;
        let (d, e, z) = (&mut self.d, &mut self.e, &mut self.z);
        let (zero, one, two) = (s.splat(0.0), s.splat(1.0), s.splat(2.0));
        let (tiny2, eps, negz) = (
            s.splat(TINY_ROTATION * TINY_ROTATION),
            s.splat(f64::EPSILON),
            s.splat(-0.0),
        );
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
        // Orientation (LAPACK dsteqr's choice): QL deflates at the top, so an unreduced lane
        // whose first diagonal entry is the larger one is reversed — T' = P T P, Z' = Z P —
        // which saves about a fifth of the rotations on these spectra. A lane that already
        // splits keeps its order (and so, for repeated eigenvalues, LAPACK's basis).
        let mut unreduced = all;
        for i in 0..n.saturating_sub(1) {
            unreduced &= s.bits(s.gt(s.abs(s.load(&e[i])), tol));
        }
        let flip = unreduced & s.bits(s.gt(s.abs(s.load(&d[0])), s.abs(s.load(&d[n - 1]))));
        if flip != 0 && n >= 2 {
            let m = s.mask(flip);
            for i in 0..n / 2 {
                masked_swap(s, m, d, i, n - 1 - i);
            }
            for i in 0..(n - 1) / 2 {
                masked_swap(s, m, e, i, n - 2 - i);
            }
            if WITH_Z {
                for c in 0..n / 2 {
                    for r in 0..n {
                        masked_swap(s, m, z, c * n + r, (n - 1 - c) * n + r);
                    }
                }
            }
        }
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
                    m_v = s.select(
                        s.mask(negligible[i] & at_or_below_l),
                        s.splat(i as f64),
                        m_v,
                    );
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
                if !WITH_Z {
                    continue;
                }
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

    /// The leading `count[j]` eigenvectors of each lane (see [`Want::Leading`]) into `top`;
    /// lanes where they cannot be trusted are marked failed.
    #[inline(always)]
    fn leading_vectors<S: Simd<W>>(&mut self, s: S) {
        let n = self.n;
        let (zero, one) = (s.splat(0.0), s.splat(1.0));
        let (td, te) = (&self.td, &self.te);
        for buf in [&mut self.lp, &mut self.dp, &mut self.um, &mut self.dm] {
            buf.resize(n, Lane::splat(0.0));
        }
        let kmax = self.count.iter().copied().max().unwrap_or(0);
        self.top.resize(kmax * n, Lane::splat(0.0));
        // ‖T‖ (rows' |d| + 2|e|, as the scalar solver) and the split test.
        let mut norm = s.splat(f64::MIN_POSITIVE);
        for i in 0..n {
            let row = s.add(
                s.abs(s.load(&td[i])),
                s.mul(s.splat(2.0), s.abs(s.load(&te[i]))),
            );
            norm = s.select(s.gt(row, norm), row, norm);
        }
        let tiny = s.mul(s.splat(f64::EPSILON), norm);
        let mut failed: Bits = 0;
        for i in 0..n - 1 {
            failed |= !s.bits(s.gt(s.abs(s.load(&te[i])), tiny));
        }
        let residual_factor = s.splat(TWISTED_RESIDUAL * n as f64);
        let gap_needed = s.mul(s.splat(ISOLATED_GAP), norm);
        let vals = &self.values;

        for i in 0..kmax {
            let need =
                (0..W).fold(0 as Bits, |b, j| b | (Bits::from(i < self.count[j]) << j)) & !failed;
            if need == 0 {
                break;
            }
            let (mut lam_l, mut gap) = (Lane::splat(0.0), Lane::splat(0.0));
            for j in 0..W {
                let v = &vals[j * n..(j + 1) * n];
                lam_l[j] = v[i];
                let above = if i > 0 {
                    v[i - 1] - v[i]
                } else {
                    f64::INFINITY
                };
                let below = if i + 1 < n {
                    v[i] - v[i + 1]
                } else {
                    f64::INFINITY
                };
                gap[j] = above.min(below);
            }
            let lam = s.load(&lam_l);
            failed |= need & !s.bits(s.gt(s.load(&gap), gap_needed));
            // T − λI = L D⁺ Lᵀ (top down) and U D⁻ Uᵀ (bottom up); a zero pivot becomes ε‖T‖.
            let (lp, dp, um, dm) = (&mut self.lp, &mut self.dp, &mut self.um, &mut self.dm);
            let mut piv = s.sub(s.load(&td[0]), lam);
            s.store(&mut dp[0], piv);
            for r in 0..n - 1 {
                let ter = s.load(&te[r]);
                let l = s.div(ter, s.select(s.eq(piv, zero), tiny, piv));
                s.store(&mut lp[r], l);
                piv = s.sub(s.sub(s.load(&td[r + 1]), lam), s.mul(l, ter));
                s.store(&mut dp[r + 1], piv);
            }
            let mut piv = s.sub(s.load(&td[n - 1]), lam);
            s.store(&mut dm[n - 1], piv);
            for r in (0..n - 1).rev() {
                let ter = s.load(&te[r]);
                let u = s.div(ter, s.select(s.eq(piv, zero), tiny, piv));
                s.store(&mut um[r], u);
                piv = s.sub(s.sub(s.load(&td[r]), lam), s.mul(u, ter));
                s.store(&mut dm[r], piv);
            }
            // The twist r* = the first row with the smallest |γ_r| = |D⁺_r + D⁻_r − (d_r − λ)|.
            let (mut best, mut twist) = (s.splat(f64::INFINITY), zero);
            for r in 0..n {
                let shifted = s.sub(s.load(&td[r]), lam);
                let gamma = s.abs(s.sub(s.add(s.load(&dp[r]), s.load(&dm[r])), shifted));
                let better = s.mask(s.bits(s.gt(best, gamma)));
                best = s.select(better, gamma, best);
                twist = s.select(better, s.splat(r as f64), twist);
            }
            // z_r* = 1, z_{r+1} = −U_r z_r below the twist, z_r = −L_r z_{r+1} above it.
            let out = &mut self.top[i * n..(i + 1) * n];
            let mut prev = zero;
            for r in 0..n {
                let rr = s.splat(r as f64);
                let below = if r > 0 {
                    s.sub(zero, s.mul(s.load(&um[r - 1]), prev))
                } else {
                    zero
                };
                let v = s.select(s.eq(rr, twist), one, s.select(s.gt(rr, twist), below, zero));
                s.store(&mut out[r], v);
                prev = v;
            }
            for r in (0..n - 1).rev() {
                let above = s.sub(zero, s.mul(s.load(&lp[r]), s.load(&out[r + 1])));
                let v = s.select(s.gt(twist, s.splat(r as f64)), above, s.load(&out[r]));
                s.store(&mut out[r], v);
            }
            let mut nrm2 = zero;
            for v in out.iter() {
                let v = s.load(v);
                nrm2 = s.mul_add(v, v, nrm2);
            }
            let nrm = s.sqrt(nrm2);
            // Accepted when |γ| ≤ 64·n·ε‖T‖·‖z‖ and ‖z‖ is finite (written so NaN fails).
            let limit = s.mul(s.mul(residual_factor, tiny), nrm);
            let small = s.bits(s.gt(limit, best)) | s.bits(s.eq(limit, best));
            let finite = s.bits(s.gt(s.splat(f64::INFINITY), nrm));
            failed |= need & !(small & finite);
            let inv = s.div(one, s.select(s.mask(need & !failed), nrm, one));
            for v in out.iter_mut() {
                s.store(v, s.mul(s.load(v), inv));
            }
            // z = Q y = H_0 (H_1 (… H_{n-3} y)).
            for k in (0..n.saturating_sub(2)).rev() {
                let tau = s.load(&self.tau[k]);
                let h = &self.hv[k * n + k + 1..k * n + n];
                let o = &mut out[k + 1..n];
                let mut acc = zero;
                for (hv, ov) in h.iter().zip(o.iter()) {
                    acc = s.mul_add(s.load(hv), s.load(ov), acc);
                }
                let nacc = s.sub(s.splat(-0.0), s.mul(tau, acc));
                for (hv, ov) in h.iter().zip(o.iter_mut()) {
                    s.store(ov, s.mul_add(nacc, s.load(hv), s.load(ov)));
                }
            }
            // Q is orthogonal only to rounding: one Gram–Schmidt pass against the earlier
            // vectors keeps ‖Uᵀχ‖ ≤ 1 honest, then normalise.
            let (done, rest) = self.top.split_at_mut(i * n);
            let out = &mut rest[..n];
            for prev in done.chunks_exact(n) {
                let mut dot = zero;
                for (p, o) in prev.iter().zip(out.iter()) {
                    dot = s.mul_add(s.load(p), s.load(o), dot);
                }
                let ndot = s.sub(s.splat(-0.0), dot);
                for (p, o) in prev.iter().zip(out.iter_mut()) {
                    s.store(o, s.mul_add(ndot, s.load(p), s.load(o)));
                }
            }
            let mut nrm2 = zero;
            for v in out.iter() {
                let v = s.load(v);
                nrm2 = s.mul_add(v, v, nrm2);
            }
            let inv = s.div(one, s.select(s.mask(need & !failed), s.sqrt(nrm2), one));
            for v in out.iter_mut() {
                s.store(v, s.mul(s.load(v), inv));
            }
        }
        for j in 0..W {
            self.ok[j] &= failed >> j & 1 == 0 || self.count[j] == 0;
        }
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
        }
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
            if std::arch::is_x86_feature_detected!("fma") {
                // SAFETY: the CPU has FMA (checked on the line above).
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

/// Swaps `v[a]` and `v[b]` in the lanes of `m`. (Helpers, not closures: a closure is not
/// forced inline, and an intrinsic in it would stay a call.)
#[inline(always)]
fn masked_swap<const W: usize, S: Simd<W>>(s: S, m: S::M, v: &mut [Lane<W>], a: usize, b: usize) {
    let (x, y) = (s.load(&v[a]), s.load(&v[b]));
    s.store(&mut v[a], s.select(m, y, x));
    s.store(&mut v[b], s.select(m, x, y));
}

/// Lane j of `v[row[j] + add]` (rows clamped to the array), for every j.
#[inline(always)]
fn gather<const W: usize>(v: &[Lane<W>], row: &[usize; W], add: usize) -> Lane<W> {
    let last = v.len() - 1;
    let mut out = Lane::splat(0.0);
    for j in 0..W {
        out[j] = v[(row[j] + add).min(last)][j];
    }
    out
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
    if count == W {
        let stride = W + n - 1;
        lag.resize(n * stride, 0.0);
        for d in 0..n {
            // Row d: C_{k+i}(d) for i < W + n - 1 - d (the largest i an entry needs).
            let width = stride - d;
            let row = &mut lag[d * stride..d * stride + width];
            row.fill(0.0);
            for c in 0..len {
                let xa = &x[k + c..k + c + width];
                let xb = &x[k + c + d..k + c + d + width];
                for ((r, p), q) in row.iter_mut().zip(xa).zip(xb) {
                    *r += p * q;
                }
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
                assert_eq!(top.values(j), all.values(j));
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
