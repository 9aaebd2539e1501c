//! Householder reduction to tridiagonal form in lanes (LAPACK `dsytd2`), and Q formed from
//! the reflectors (`dorg2l`'s order) when every eigenvector is wanted.

use super::super::simd::Simd;
use super::{Lane, LaneEigen};

impl<const W: usize> LaneEigen<W> {
    /// Householder reduction of `a` to (d, e); reflectors into `hv`, `tau`.
    #[inline(always)]
    pub(super) fn tridiagonalize<S: Simd<W>>(&mut self, s: S) {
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
    pub(super) fn form_q<S: Simd<W>>(&mut self, s: S) {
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
}
