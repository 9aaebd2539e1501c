//! The few largest eigenvalues of each lane's tridiagonal T by Laguerre's iteration on its
//! characteristic polynomial, for [`super::Want::Top`].
//!
//! p(τ) = det(τI − T) and its first two derivatives come from the three-term recurrence
//! p_{i+1} = (τ − a_i)·p_i − b_{i−1}²·p_{i−1} (Givens; Wilkinson shows the computed values
//! are exact for a T with tiny relative perturbations): multiplications and additions only,
//! so a row costs a few fused multiply-adds where a QL rotation waits on a division. With
//! G = p′/p = Σ 1/(τ − λ) and H = G² − p″/p = Σ 1/(τ − λ)², Laguerre's step
//! τ ← τ − m / (G + √((m − 1)(m·H − G²))) for a real-rooted polynomial of degree m converges
//! monotonically and cubically to the largest root from any start above it. The j-th
//! eigenvalue is found on p deflated by the j found ones (G −= Σ 1/(τ − λ̂), H −= Σ 1/(τ − λ̂)²),
//! started above it: at the tail's Σλ or √Σλ² (T is positive semidefinite), or just below
//! the last one found, and the start is checked by the Sturm count (the sign changes of
//! p_0 … p_n: the eigenvalues above τ), which must be j. A lane that fails a check is left
//! to the caller.

use super::super::simd::{Bits, Simd};
use super::{all_lanes, Lane, LaneEigen};

/// Laguerre steps allowed per eigenvalue (from these starts 3–8 are typical).
const MAX_STEPS: usize = 24;

/// The start for the next eigenvalue lies at least this far (relatively) below the last one
/// found: nearer, the deflation's 1/(τ − λ̂)² cancels too many digits of H (its error grows
/// like ε/δ³; at 1e-6 the first step overshot on ≈ 1 % of 10×10 blocks, caught by the Sturm
/// count). An eigenvalue within it of the last one fails the start's count: the lane is left
/// to the caller.
const BELOW_FOUND: f64 = 1e-3;

/// |p(τ)| below this (in the scaled units, ‖T‖ ∈ [½, 1)) is too close to underflow to trust.
const TINY_P: f64 = 1e-270;

impl<const W: usize> LaneEigen<W> {
    /// The `k` (≤ n) largest eigenvalues of each lane's T (`td`, `te`), descending, into
    /// `topv[0..k]` (the first `known` of them already there, from an earlier solve of the
    /// same T); each lane's trace and Σλ² (from T's entries) into `trace`, `frob2`; its ‖T‖
    /// (the largest row sum) into `tnorm`. Returns the lanes that failed.
    #[inline(always)]
    pub(super) fn top_values<S: Simd<W>>(&mut self, s: S, k: usize) -> Bits {
        let n = self.n;
        let k = k.min(n);
        let all = all_lanes::<W>();
        let (zero, one, two) = (s.splat(0.0), s.splat(1.0), s.splat(2.0));
        let eps = f64::EPSILON;
        self.sa.resize(n, Lane::splat(0.0));
        self.nb2.resize(n, Lane::splat(0.0));
        let known = std::mem::take(&mut self.known).min(k);
        self.topv.resize(k.max(known), Lane::splat(0.0));
        // ‖T‖ and the Gershgorin upper bound on λ_1, per lane.
        let (mut norm, mut upper) = (zero, s.splat(f64::NEG_INFINITY));
        let mut prev_b = zero;
        for i in 0..n {
            let a = s.load(&self.td[i]);
            let b = if i + 1 < n {
                s.abs(s.load(&self.te[i]))
            } else {
                zero
            };
            let off = s.add(prev_b, b);
            let row = s.add(s.abs(a), off);
            norm = s.select(s.gt(row, norm), row, norm);
            let hi = s.add(a, off);
            upper = s.select(s.gt(hi, upper), hi, upper);
            prev_b = b;
        }
        s.store(&mut self.tnorm, norm);
        // An exact power-of-two scale per lane, ‖T‖·scale ∈ [½, 1): p's values stay in range.
        let mut failed: Bits = 0;
        let mut scale_l = Lane::splat(1.0);
        for j in 0..W {
            match pow2_scale(self.tnorm[j]) {
                Some(c) => scale_l[j] = c,
                None => failed |= 1 << j,
            }
        }
        let scale = s.load(&scale_l);
        let (mut trace, mut frob2) = (zero, zero);
        for i in 0..n {
            let a = s.mul(s.load(&self.td[i]), scale);
            s.store(&mut self.sa[i], a);
            trace = s.add(trace, a);
            frob2 = s.mul_add(a, a, frob2);
            if i + 1 < n {
                let b = s.mul(s.load(&self.te[i]), scale);
                let b2 = s.mul(b, b);
                s.store(&mut self.nb2[i], s.sub(s.splat(-0.0), b2));
                frob2 = s.mul_add(two, b2, frob2);
            }
        }
        let upper = s.mul(upper, scale);
        for v in &mut self.topv[..known] {
            let x = s.mul(s.load(v), scale);
            s.store(v, x);
        }
        let nf = n as f64;
        // Rounding in the trace and Σλ² (of T, and of the tail after the values found): the
        // margin the bounds on λ_{j+1} from them get.
        // (Independent of k, so that values carried over to a solve for more are the bits
        // that solve would find itself.)
        let margin = s.splat(16.0 * nf * eps);
        for j in known..k {
            let m = s.splat((n - j) as f64);
            let m1 = s.splat((n - j - 1) as f64);
            let mut tau = if j == 0 {
                // λ_1 ≤ Gershgorin's bound, and (T ⪰ 0) ≤ the trace and ≤ √Σλ².
                let gersh = s.mul_add(upper, s.splat(1.0 + 4.0 * eps), s.splat(4.0 * eps));
                let root = s.sqrt(frob2);
                let psd = s.add(s.select(s.gt(trace, root), root, trace), margin);
                s.select(s.gt(gersh, psd), psd, gersh)
            } else {
                let (mut s1, mut s2) = (trace, frob2);
                for f in &self.topv[..j] {
                    let f = s.load(f);
                    s1 = s.sub(s1, f);
                    s2 = s.sub(s2, s.mul(f, f));
                }
                let s2 = s.select(s.gt(s2, zero), s2, zero);
                let bound = s.add(s.select(s.gt(s1, s.sqrt(s2)), s.sqrt(s2), s1), margin);
                let last = s.load(&self.topv[j - 1]);
                let below = s.mul(last, s.splat(1.0 - BELOW_FOUND));
                s.select(s.gt(bound, below), below, bound)
            };
            let mut live = all & !failed;
            let mut first = true;
            for _ in 0..MAX_STEPS {
                if live == 0 {
                    break;
                }
                // p, p′, p″ at τ and the sign changes of p_0 … p_n.
                let (mut p0, mut p1) = (one, s.sub(tau, s.load(&self.sa[0])));
                let (mut d0, mut d1) = (zero, one);
                let (mut dd0, mut dd1) = (zero, zero);
                let mut neg = s.bits(s.gt(zero, p1));
                let mut changes = s.select(s.mask(neg), one, zero);
                for i in 1..n {
                    let c = s.sub(tau, s.load(&self.sa[i]));
                    let nb = s.load(&self.nb2[i - 1]);
                    let p2 = s.mul_add(c, p1, s.mul(nb, p0));
                    let d2 = s.mul_add(c, d1, s.mul_add(nb, d0, p1));
                    let dd2 = s.mul_add(c, dd1, s.mul_add(nb, dd0, s.add(d1, d1)));
                    let neg2 = s.bits(s.gt(zero, p2));
                    changes = s.select(s.mask(neg ^ neg2), s.add(changes, one), changes);
                    (p0, p1, d0, d1, dd0, dd1, neg) = (p1, p2, d1, d2, dd1, dd2, neg2);
                }
                let usable = s.bits(s.gt(s.abs(p1), s.splat(TINY_P)));
                let inv = s.div(one, s.select(s.mask(usable), p1, one));
                let mut g = s.mul(d1, inv);
                let mut h = s.sub(s.mul(g, g), s.mul(dd1, inv));
                for f in &self.topv[..j] {
                    let t = s.div(one, s.sub(tau, s.load(f)));
                    g = s.sub(g, t);
                    h = s.sub(h, s.mul(t, t));
                }
                let disc = s.mul(m1, s.sub(s.mul(m, h), s.mul(g, g)));
                let disc = s.select(s.gt(disc, zero), disc, zero);
                // The root's sign follows G's (negative only just below the root, by rounding:
                // then the step is tiny and upward instead of a cancellation).
                let step = s.div(m, s.add(g, s.copysign(s.sqrt(disc), g)));
                let tol = s.mul(s.splat(eps), s.add(s.mul(s.splat(4.0), s.abs(tau)), one));
                let finite = s.bits(s.gt(s.splat(f64::INFINITY), s.abs(step)));
                let small = !s.bits(s.gt(step, tol)) & finite;
                let right_count = s.bits(s.eq(changes, s.splat(j as f64)));
                // A lane is done when its step is within rounding (after a checked start);
                // it fails on a wrong count before that, or on a non-finite step.
                let done = live & small & usable & (right_count | if first { 0 } else { all });
                let bad = live & !done & (!right_count | !finite | !usable);
                failed |= bad;
                let moving = live & !done & !bad;
                let stepped = s.sub(tau, s.select(s.gt(step, zero), step, zero));
                tau = s.select(s.mask(done | moving), stepped, tau);
                live = moving;
                first = false;
            }
            failed |= live;
            s.store(&mut self.topv[j], tau);
        }
        // Back to T's units (exact: the scale is a power of two).
        for v in &mut self.topv[..k] {
            let x = s.div(s.load(v), scale);
            s.store(v, x);
        }
        s.store(&mut self.trace, s.div(trace, scale));
        s.store(&mut self.frob2, s.div(s.div(frob2, scale), scale));
        failed
    }
}

/// The power of two c with ‖T‖·c ∈ [½, 1), or None for a zero, subnormal or non-finite ‖T‖.
fn pow2_scale(norm: f64) -> Option<f64> {
    if !(norm.is_normal() && norm > 0.0) {
        return None;
    }
    let biased = ((norm.to_bits() >> 52) & 0x7ff) as i64; // norm ∈ [2^(biased−1023), ·2)
    let exp = 1022 - (biased - 1023); // c = 2^(−(biased − 1023) − 1)
    (1..=2046)
        .contains(&exp)
        .then(|| f64::from_bits((exp as u64) << 52))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pow2_scale_lands_in_half_to_one() {
        for v in [1e-300, 3e-9, 0.5, 0.75, 1.0, 7.0, 1e250] {
            let c = pow2_scale(v).unwrap();
            assert!((0.5..1.0).contains(&(v * c)), "{v}");
            assert_eq!(c.to_bits() & ((1 << 52) - 1), 0);
        }
        assert!(pow2_scale(0.0).is_none() && pow2_scale(f64::NAN).is_none());
        assert!(pow2_scale(f64::INFINITY).is_none() && pow2_scale(1e-310).is_none());
    }
}
