//! The leading eigenvectors of each lane from twisted factorisations of T − λI (Dhillon–Parlett)
//! and the stored reflectors: O(n²) per vector, for [`super::Want::Leading`].

use super::super::simd::{Bits, Simd};
use super::{Lane, LaneEigen};

/// A wanted eigenvalue counts as isolated when its neighbours are farther than this times ‖T‖:
/// the twisted vector's error angle (≈ ε‖T‖/gap) is then ≲ 2e-10, far inside the 1e-9 the
/// scores are held to. (The scalar solver's 1e-4 sent 2.8 % of the blocks at 30 × 30, the
/// noise-dominated ones whose rule keeps close eigenvalues, to the scalar fallback: 111 →
/// 88 ms on 20,000 samples with 1e-6, and the same scores to 1e-13 against numpy.)
const ISOLATED_GAP: f64 = 1e-6;
/// A twisted vector is accepted when |γ_r| ≤ this · n · ε‖T‖ · ‖z‖.
const TWISTED_RESIDUAL: f64 = 64.0;

impl<const W: usize> LaneEigen<W> {
    /// The leading `count[j]` eigenvectors of each lane (see [`Want::Leading`]) into `top`;
    /// lanes where they cannot be trusted are marked failed.
    #[inline(always)]
    pub(super) fn leading_vectors<S: Simd<W>>(&mut self, s: S) {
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
}
