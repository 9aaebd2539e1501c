//! [`super::Want::Top`]'s count per lane, all lanes at once: the tangent rule decided from
//! the top values found, the trace and Σλ², as `bounds::tangent_l_from_top` decides it for
//! one (the same operations in the same order; tested against it).

use super::super::bounds::{DECISION_MARGIN, TANGENT_SLACK};
use super::super::simd::{Bits, Simd};
use super::all_lanes;
use super::{Lane, LaneEigen, TopRule, MAX_TOP, TOP_ERROR};

/// [`LaneEigen::top_counts`]' answer, per lane.
pub(super) struct TopCounts<const W: usize> {
    /// The count of vectors, where decided.
    pub(super) count: Lane<W>,
    /// An upper bound on the eigenvalue after the ones found (for the vectors' gap test): the
    /// least of the last one found and the rest's Σλ, each with its error bound, and ≥ 0.
    pub(super) next: Lane<W>,
    /// The lanes whose count these values decide.
    pub(super) decided: Bits,
}

impl<const W: usize> LaneEigen<W> {
    /// Per lane, from `topv[0..k]`, `trace`, `frob2` and `tnorm`: the count `rule` gives, the
    /// lanes where these decide it, and a bound on the next eigenvalue.
    #[inline(always)]
    pub(super) fn top_counts<S: Simd<W>>(&self, s: S, k: usize, rule: TopRule) -> TopCounts<W> {
        let all = all_lanes::<W>();
        let rank = self.n;
        let (zero, one) = (s.splat(0.0), s.splat(1.0));
        let max0 = |v: S::V| s.select(s.gt(v, zero), v, zero);
        let min = |a: S::V, b: S::V| s.select(s.gt(a, b), b, a);
        let err = s.mul(s.splat(TOP_ERROR * f64::EPSILON), s.load(&self.tnorm));
        let (mut sum1, mut sum2, mut top_lo, mut top_hi) = (zero, zero, zero, zero);
        let (mut lo_s, mut hi_s) = ([zero; MAX_TOP], [zero; MAX_TOP]);
        for i in 0..k {
            let v = s.load(&self.topv[i]);
            sum1 = s.add(sum1, v);
            sum2 = s.add(sum2, s.mul(v, v));
            lo_s[i] = s.sqrt(max0(s.sub(v, err)));
            hi_s[i] = s.sqrt(max0(s.add(v, err)));
            top_lo = s.add(top_lo, lo_s[i]);
            top_hi = s.add(top_hi, hi_s[i]);
        }
        let e1 = s.mul(s.splat((rank + k) as f64), err);
        let v0 = s.load(&self.topv[0]);
        let e2 = s.mul(s.mul(s.splat(2.0), e1), s.add(s.abs(v0), err));
        let s1 = s.sub(s.load(&self.trace), sum1);
        let s2 = s.sub(s.load(&self.frob2), sum2);
        let (s1_lo, s1_hi) = (max0(s.sub(s1, e1)), max0(s.add(s1, e1)));
        let s2_hi = max0(s.add(s2, e2));
        let last = s.load(&self.topv[k - 1]);
        let mut next = Lane::splat(0.0);
        s.store(&mut next, max0(min(s.add(last, err), s1_hi)));
        let l_max = match rule {
            TopRule::Fixed(l) => {
                let decided = if l <= k { all } else { 0 };
                let count = Lane::splat(l as f64);
                return TopCounts {
                    count,
                    next,
                    decided,
                };
            }
            #[cfg(test)]
            TopRule::Never => {
                let count = Lane::splat(0.0);
                return TopCounts {
                    count,
                    next,
                    decided: 0,
                };
            }
            TopRule::Tangent { l_max } => l_max,
        };
        let cap = max0(min(min(s.add(last, err), s1_hi), s.sqrt(s2_hi)));
        let root_cap = s.sqrt(cap);
        let m = rank - k;
        let (tail_lo, tail_hi) = if m == 0 {
            (zero, zero)
        } else {
            let mf = s.splat(m as f64);
            let hi = min(s.sqrt(s.mul(mf, s1_hi)), s.mul(mf, root_cap));
            let hi = s.select(s.gt(s1_hi, zero), hi, zero);
            let holder = s.mul(
                s1_lo,
                s.sqrt(s.div(s1_lo, s.select(s.gt(s2_hi, zero), s2_hi, one))),
            );
            let holder = s.select(s.gt(s2_hi, zero), holder, zero);
            let flat = s.div(s1_lo, s.select(s.gt(cap, zero), root_cap, one));
            let flat = s.select(s.gt(cap, zero), flat, zero);
            let lo = s.select(s.gt(flat, holder), flat, holder);
            let lo = s.select(s.gt(s1_lo, zero), lo, zero);
            (min(lo, hi), hi)
        };
        let r = s.splat(rank as f64);
        let slack = s.splat(1.0 - TANGENT_SLACK);
        let (down, up) = (
            s.splat(1.0 - DECISION_MARGIN),
            s.splat(1.0 + DECISION_MARGIN),
        );
        let low = s.mul(s.mul(s.div(s.add(top_lo, tail_lo), r), slack), down);
        let high = s.mul(s.mul(s.div(s.add(top_hi, tail_hi), r), slack), up);
        // Known σ: surely counted, surely not (the rest of the lane is then out too), or open.
        let mut l = zero;
        let (mut stopped, mut open): (Bits, Bits) = (0, 0);
        for i in 0..k {
            let sure_in = s.bits(s.gt(lo_s[i], high)) | s.bits(s.eq(lo_s[i], high));
            let sure_out = s.bits(s.gt(low, hi_s[i]));
            let active = all & !stopped & !open;
            l = s.select(s.mask(active & sure_in), s.add(l, one), l);
            stopped |= active & !sure_in & sure_out;
            open |= active & !sure_in & !sure_out;
        }
        let tail_out = s.bits(s.gt(low, root_cap));
        let every = s.bits(s.eq(l, s.splat(k as f64)));
        let beyond = if m > 0 { every & !tail_out } else { 0 };
        // l ≥ k with the tail open: decided only by a cap l_max ≤ k.
        let capped = match l_max {
            Some(c) if c.max(1) <= k => Some(c.max(1)),
            _ => None,
        };
        let l = s.select(s.gt(one, l), one, l);
        let l = match l_max {
            Some(c) => {
                let c = s.splat(c.max(1) as f64);
                s.select(s.gt(l, c), c, l)
            }
            None => l,
        };
        let (l, decided) = match capped {
            Some(c) => (s.select(s.mask(beyond), s.splat(c as f64), l), all & !open),
            None => (l, all & !open & !beyond),
        };
        let mut count = Lane::splat(0.0);
        s.store(&mut count, l);
        TopCounts {
            count,
            next,
            decided,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::super::bounds::tangent_l_from_top;
    use super::super::super::simd::Portable;
    use super::*;

    /// The lanes' decisions are the scalar reference's, lane by lane, on spectra from flat
    /// (noise) to one dominant value, with and without a cap.
    #[test]
    fn lane_decisions_match_the_scalar_reference() {
        let mut seed = 5u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut decided, mut open) = (0, 0);
        for n in [4usize, 6, 10, 30] {
            for k in [1usize, 2, 3] {
                for l_max in [None, Some(1), Some(2)] {
                    for _ in 0..8 {
                        let mut eig = LaneEigen::<16>::new(n);
                        eig.topv = vec![Lane::splat(0.0); k];
                        let mut spectra = Vec::new();
                        for j in 0..16 {
                            let power = 0.5 + 6.0 * next();
                            let mut lam: Vec<f64> = (0..n).map(|_| next().powf(power)).collect();
                            lam.sort_by(|a, b| b.total_cmp(a));
                            for (i, v) in lam.iter().take(k).enumerate() {
                                eig.topv[i][j] = *v;
                            }
                            eig.trace[j] = lam.iter().sum();
                            eig.frob2[j] = lam.iter().map(|v| v * v).sum();
                            eig.tnorm[j] = lam[0];
                            spectra.push(lam);
                        }
                        let got = eig.top_counts(Portable, k, TopRule::Tangent { l_max });
                        let (counts, yes) = (got.count, got.decided);
                        for (j, lam) in spectra.iter().enumerate() {
                            let err = TOP_ERROR * f64::EPSILON * eig.tnorm[j];
                            let want = tangent_l_from_top(
                                &lam[..k],
                                eig.trace[j],
                                eig.frob2[j],
                                n,
                                l_max,
                                err,
                            );
                            let got = (yes >> j & 1 == 1).then_some(counts[j] as usize);
                            assert_eq!(got, want, "n={n} k={k} l_max={l_max:?} {lam:?}");
                            if got.is_some() {
                                decided += 1;
                            } else {
                                open += 1;
                            }
                        }
                    }
                }
            }
        }
        assert!(
            decided > 500 && open > 100,
            "{decided} decided, {open} open"
        );
    }
}
