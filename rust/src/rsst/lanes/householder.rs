//! Householder reduction to tridiagonal form in lanes (LAPACK `dsytd2`), and Q formed from
//! the reflectors (`dorg2l`'s order) when every eigenvector is wanted.

use super::super::simd::Simd;
use super::{Lane, LaneEigen};

impl<const W: usize> LaneEigen<W> {
    /// Householder reduction of `a` (its lower triangle) to (d, e); reflectors into `hv`,
    /// `tau`.
    ///
    /// LAPACK `dsytd2`'s lower variant, with each step's rank-2 update A22 −= v wᵀ + w vᵀ
    /// deferred into the next step's pass over A22, which also forms that step's product
    /// A22·v from the lower triangle: one read and one write of half the matrix per step
    /// instead of two passes over all of it. (At 30 × 30 sixteen matrices fill 115 KB, more
    /// than L1: the passes were the cost.)
    #[inline(always)]
    pub(super) fn tridiagonalize<S: Simd<W>>(&mut self, s: S) {
        let n = self.n;
        let (a, hv, w, p) = (&mut self.a, &mut self.hv, &mut self.w, &mut self.p);
        let (zero, one, negz) = (s.splat(0.0), s.splat(1.0), s.splat(-0.0));
        let neg = |x| s.sub(negz, x);
        let steps = n.saturating_sub(2);
        for k in 0..steps {
            // Column k (rows k..) gets step k−1's update (its reflector is hv[(k−1)·n + r]).
            if k > 0 {
                let vp = &hv[(k - 1) * n..k * n];
                let (vk, wk) = (s.load(&vp[k]), s.load(&w[k]));
                for r in k..n {
                    let slot = &mut a[r * n + k];
                    let x = s.mul_add(neg(s.load(&vp[r])), wk, s.load(slot));
                    s.store(slot, s.mul_add(neg(s.load(&w[r])), vk, x));
                }
            }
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
            let (done, rest) = hv.split_at_mut(k * n);
            let v = &mut rest[..n]; // v[r], r in k+1..n
            v[k + 1] = Lane::splat(1.0);
            for i in k + 2..n {
                s.store(&mut v[i], s.mul(s.load(&a[i * n + k]), scale));
            }
            let v = &*v;
            // p = A22·v from the lower triangle, A22 brought up to date on the way.
            if k > 0 {
                fused_pass::<W, S, true>(s, a, n, k, v, &done[(k - 1) * n..], w, p);
            } else {
                fused_pass::<W, S, false>(s, a, n, k, v, v, w, p);
            }
            // w = tau·p − (tau/2)(tau·pᵀv)·v.
            let mut wv = zero;
            for i in k + 1..n {
                let pi = s.mul(s.load(&p[i]), tau);
                s.store(&mut p[i], pi);
                wv = s.mul_add(pi, s.load(&v[i]), wv);
            }
            let alpha2 = s.mul(s.mul(s.splat(-0.5), tau), wv);
            for i in k + 1..n {
                s.store(&mut w[i], s.mul_add(alpha2, s.load(&v[i]), s.load(&p[i])));
            }
        }
        // The last step's update reaches the trailing 2 × 2.
        if steps > 0 {
            let vp = &hv[(steps - 1) * n..steps * n];
            for r in steps..n {
                for c in steps..=r {
                    let slot = &mut a[r * n + c];
                    let x = s.mul_add(neg(s.load(&vp[r])), s.load(&w[c]), s.load(slot));
                    s.store(slot, s.mul_add(neg(s.load(&w[r])), s.load(&vp[c]), x));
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

/// One pass over the lower triangle of A22 = a[k+1.., k+1..]: if `UPDATE`, each entry first
/// gets the previous step's update (−v′ᵢw′ⱼ − w′ᵢv′ⱼ, with v′ = `vp`, w′ = `w`); then
/// p = A22·v (`p[i]`, i > k), each stored entry used twice (row i and, mirrored, row j).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn fused_pass<const W: usize, S: Simd<W>, const UPDATE: bool>(
    s: S,
    a: &mut [Lane<W>],
    n: usize,
    k: usize,
    v: &[Lane<W>],
    vp: &[Lane<W>],
    w: &[Lane<W>],
    p: &mut [Lane<W>],
) {
    let negz = s.splat(-0.0);
    for i in k + 1..n {
        let vi = s.load(&v[i]);
        let (nvpi, nwpi) = if UPDATE {
            (s.sub(negz, s.load(&vp[i])), s.sub(negz, s.load(&w[i])))
        } else {
            (negz, negz)
        };
        let row = &mut a[i * n + k + 1..i * n + i + 1];
        let (below, diag) = row.split_at_mut(i - k - 1);
        let mut acc = s.splat(0.0);
        for (jj, r) in below.iter_mut().enumerate() {
            let j = k + 1 + jj;
            let mut x = s.load(r);
            if UPDATE {
                x = s.mul_add(nvpi, s.load(&w[j]), x);
                x = s.mul_add(nwpi, s.load(&vp[j]), x);
                s.store(r, x);
            }
            acc = s.mul_add(x, s.load(&v[j]), acc);
            let pj = s.mul_add(x, vi, s.load(&p[j]));
            s.store(&mut p[j], pj);
        }
        let mut x = s.load(&diag[0]);
        if UPDATE {
            x = s.mul_add(nvpi, s.load(&w[i]), x);
            x = s.mul_add(nwpi, s.load(&vp[i]), x);
            s.store(&mut diag[0], x);
        }
        s.store(&mut p[i], s.mul_add(x, vi, acc));
    }
}
