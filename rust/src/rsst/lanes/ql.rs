//! Implicit QL with Wilkinson shifts in lockstep: each lane deflates at its own pace; a lane not
//! active at a row gets the identity rotation. With vectors, the rotations of EISPACK `tql2`
//! (a square root and a division per rotation); eigenvalues only, the root-free
//! Pal–Walker–Kahan variant of LAPACK `dsterf` on the squared off-diagonals (two divisions
//! that do not wait for each other: a shorter dependent chain per rotation).

use super::super::simd::{Bits, Simd};
use super::{all_lanes, Lane, LaneEigen, MAX_SWEEPS, TINY_ROTATION};

impl<const W: usize> LaneEigen<W> {
    /// Implicit QL on (d, e), all lanes in lockstep: with `WITH_Z` the rotations are
    /// accumulated into Z, without it only the eigenvalues are found (root-free; e is left
    /// holding squares). Each lane deflates at its own pace (its own l); a sweep covers the
    /// union of the lanes' row ranges. Returns the lanes that failed.
    #[inline(always)]
    pub(super) fn ql<S: Simd<W>, const WITH_Z: bool>(&mut self, s: S) -> [bool; W] {
        let n = self.n;
        let (d, e, z) = (&mut self.d, &mut self.e, &mut self.z);
        let (zero, one, two) = (s.splat(0.0), s.splat(1.0), s.splat(2.0));
        let (tiny2, eps, negz) = (
            s.splat(TINY_ROTATION * TINY_ROTATION),
            s.splat(f64::EPSILON),
            s.splat(-0.0),
        );
        let all = all_lanes::<W>();
        let last = (n - 1) as f64;
        let mut failed: Bits = 0;
        // Lanes whose rows are all deflated; l_v: each lane's current top row l.
        let mut done: Bits = if n <= 1 { all } else { 0 };
        let mut l_v = zero;
        let mut sweeps = zero;
        // negligible[i]: bit j set where lane j's e[i] is negligible.
        let mut negligible: [Bits; 128] = [0; 128]; // n ≤ SMALL_LIMIT (block/solver.rs)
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
        // Root-free: the squared off-diagonals, compared with tol².
        let tol2 = s.mul(tol, tol);
        if !WITH_Z {
            for ei in e.iter_mut().take(n - 1) {
                let v = s.load(ei);
                s.store(ei, s.mul(v, v));
            }
        }
        let max_sweeps = s.splat(MAX_SWEEPS as f64 + 0.5);
        loop {
            let mut live = all & !(done | failed);
            if live == 0 {
                break;
            }
            s.store(&mut l_buf, l_v);
            let l_min = lane_min(&l_buf, live, n);
            for i in l_min..n - 1 {
                negligible[i] = if WITH_Z {
                    !s.bits(s.gt(s.abs(s.load(&e[i])), tol))
                } else {
                    !s.bits(s.gt(s.load(&e[i]), tol2))
                };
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
                let dm = s.mask(deflated);
                l_v = s.select(dm, s.add(l_v, one), l_v);
                sweeps = s.select(dm, zero, sweeps);
                let finished = deflated & s.bits(s.gt(l_v, s.splat(last - 0.5)));
                done |= finished;
                live &= !finished;
                if live == 0 {
                    break;
                }
            }
            // Sweep counters in vector form (a lane past MAX_SWEEPS has failed).
            sweeps = s.select(s.mask(live), s.add(sweeps, one), sweeps);
            let over = live & s.bits(s.gt(sweeps, max_sweeps));
            failed |= over;
            live &= !over;
            if live == 0 {
                continue;
            }
            s.store(&mut l_buf, l_v);
            s.store(&mut m_buf, m_v);
            let lo_row = lane_min(&l_buf, live, n);
            let hi_row = lane_max(&m_buf, live);
            // Each live lane's d[l], d[l+1], e[l] and d[m], by a masked scan of the rows
            // (dead lanes keep harmless values: the shift below stays finite).
            let (mut dl, mut dl1, mut el, mut dm) = (zero, zero, one, zero);
            for i in lo_row..=hi_row {
                let row = s.splat(i as f64);
                let at_l = s.mask(live & s.bits(s.eq(l_v, row)));
                let at_m = s.mask(live & s.bits(s.eq(m_v, row)));
                dl = s.select(at_l, s.load(&d[i]), dl);
                el = s.select(at_l, s.load(&e[i]), el);
                dm = s.select(at_m, s.load(&d[i]), dm);
                if i + 1 < n {
                    dl1 = s.select(at_l, s.load(&d[i + 1]), dl1);
                }
            }
            // Wilkinson shift of each live lane from its own rows (others: a harmless 0).
            let act = s.mask(live);
            let el = if WITH_Z { el } else { s.sqrt(el) };
            let h = s.div(s.sub(dl1, dl), s.mul(two, el));
            let r = s.sqrt(s.add(s.mul(h, h), one));
            let offset = s.div(el, s.add(h, s.copysign(r, h)));
            let shifted = s.add(s.sub(dm, dl), offset);
            let mut g = s.select(act, shifted, zero);
            let (mut sv, mut cv, mut p) = (one, one, zero);
            // Root-free state (dsterf): σ the shift, γ = g, p = γ², c and s squared.
            let sigma = s.sub(dl, offset);
            if !WITH_Z {
                p = s.mul(g, g);
                sv = zero;
            }
            // "l ≤ i < m" is two vector compares per row.
            let l_lo = s.sub(l_v, s.splat(0.5));
            let m_hi = m_v;
            for i in (lo_row..hi_row).rev() {
                let row = s.splat(i as f64);
                let here = live & s.bits(s.gt(row, l_lo)) & s.bits(s.gt(m_hi, row));
                if here == 0 {
                    continue;
                }
                if !WITH_Z {
                    // dsterf's rotation on squares: r = p + e², c = p/r, s = e²/r,
                    // γ' = c(α − σ) − s·γ, d[i+1] = γ + (α − γ'), p' = γ'²/c (= γ'²·r/p,
                    // whose division does not wait for 1/r), or c_old·e² where c = 0.
                    let (alpha, di1, bb) = (s.load(&d[i]), s.load(&d[i + 1]), s.load(&e[i]));
                    let r = s.add(p, bb);
                    let broken = here & !s.bits(s.gt(r, tiny2));
                    failed |= broken;
                    live &= !broken;
                    let go_bits = here & !broken;
                    let go = s.mask(go_bits);
                    let r_safe = s.select(go, r, one);
                    let p_nonzero = s.mask(go_bits & !s.bits(s.eq(p, zero)));
                    let inv = s.div(one, r_safe);
                    let r_over_p = s.div(r_safe, s.select(p_nonzero, p, one));
                    let cn = s.mul(p, inv);
                    let sn = s.mul(bb, inv);
                    let gn = s.sub(s.mul(cn, s.sub(alpha, sigma)), s.mul(sn, g));
                    let ei1 = s.load(&e[i + 1]);
                    s.store(&mut e[i + 1], s.select(go, s.mul(sv, r), ei1));
                    s.store(&mut d[i + 1], s.select(go, s.add(g, s.sub(alpha, gn)), di1));
                    let pn = s.select(
                        s.mask(go_bits & !s.bits(s.eq(cn, zero))),
                        s.mul(s.mul(gn, gn), r_over_p),
                        s.mul(cv, bb),
                    );
                    g = s.select(go, gn, g);
                    sv = s.select(go, sn, sv);
                    cv = s.select(go, cn, cv);
                    p = s.select(go, pn, p);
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
            // Each live lane's row l takes the sweep's end values (tql2: d[l] −= p, e[l] = g;
            // dsterf: e[l] = s·p, d[l] = σ + γ) and its e[m] becomes 0, by a masked scan.
            let (d_end, e_end) = if WITH_Z {
                (zero, g)
            } else {
                (s.add(sigma, g), s.mul(sv, p))
            };
            for i in lo_row..=hi_row {
                let row = s.splat(i as f64);
                let at_l = s.mask(live & s.bits(s.eq(l_v, row)));
                let at_m = s.mask(live & s.bits(s.eq(m_v, row)));
                let di = s.load(&d[i]);
                let d_new = if WITH_Z { s.sub(di, p) } else { d_end };
                s.store(&mut d[i], s.select(at_l, d_new, di));
                let ei = s.select(at_l, e_end, s.load(&e[i]));
                s.store(&mut e[i], s.select(at_m, zero, ei));
            }
        }
        std::array::from_fn(|j| failed >> j & 1 == 1)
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

/// The smallest row `rows[j]` over the lanes j of `live` (`none` if there are none).
#[inline(always)]
fn lane_min<const W: usize>(rows: &Lane<W>, live: Bits, none: usize) -> usize {
    let mut out = none;
    for j in 0..W {
        let r = if live >> j & 1 == 1 {
            rows[j] as usize
        } else {
            none
        };
        out = out.min(r);
    }
    out
}

/// The largest row `rows[j]` over the lanes j of `live` (0 if there are none).
#[inline(always)]
fn lane_max<const W: usize>(rows: &Lane<W>, live: Bits) -> usize {
    let mut out = 0;
    for j in 0..W {
        let r = if live >> j & 1 == 1 {
            rows[j] as usize
        } else {
            0
        };
        out = out.max(r);
    }
    out
}
