//! A small symmetric eigensolver tuned for RSST blocks: all eigenvalues, leading vectors only.
//!
//! faer (like LAPACK) is built for large matrices; for the thousands of 10×10 … 30×30 Gram
//! matrices of a scan its per-call overhead dominates. This solver reuses one workspace and
//! computes only what RSST needs:
//! 1. Householder reduction to tridiagonal form T = Qᵀ G Q (LAPACK `dsytd2`, lower),
//! 2. every eigenvalue of T by implicit QL with Wilkinson shifts (EISPACK `tql1`) — the l rule
//!    needs the whole spectrum,
//! 3. the top `k` eigenvectors of T by inverse iteration on a pivoted tridiagonal LU
//!    (LAPACK `dgttrf`/`dstein`), re-orthogonalised against each other,
//! 4. back-transformation by the stored reflectors, z = Q y.
//!
//! Cost ≈ (4/3)n³ + O(n²)·(iterations + k) flop, against ≈ 9n³ for a full decomposition.

/// An eigenvalue counts as isolated (its vector comes from the twisted factorisation) when every
/// other eigenvalue of its block of T is farther than this times ‖T‖: the vector's error angle
/// is then ≲ ε/1e-4 ≈ 2e-12.
const ISOLATED_GAP: f64 = 1e-4;
/// A twisted vector is accepted when |γ_r| ≤ this · m · ε‖T‖ · ‖z‖ (a backward-stable residual).
const TWISTED_RESIDUAL: f64 = 64.0;

/// Reusable workspace for n × n symmetric problems.
pub(crate) struct SmallEigen {
    n: usize,
    /// The matrix (row-major); overwritten by the reflectors below the subdiagonal.
    pub(crate) a: Vec<f64>,
    tau: Vec<f64>,
    d: Vec<f64>,
    e: Vec<f64>,
    /// Eigenvalues, descending (valid after [`SmallEigen::solve`]).
    pub(crate) values: Vec<f64>,
    // Inverse-iteration scratch.
    dd: Vec<f64>,
    du: Vec<f64>,
    du2: Vec<f64>,
    mult: Vec<f64>,
    piv: Vec<bool>,
    y: Vec<f64>,
    w: Vec<f64>,
    /// Eigenvectors of T found so far (tridiagonal coordinates), n per vector.
    ty: Vec<f64>,
    /// (eigenvalue, first row, end row) of the unreduced block of T each value belongs to,
    /// sorted by value descending (ties in block order).
    owner: Vec<(f64, usize, usize)>,
    scratch_d: Vec<f64>,
    scratch_e: Vec<f64>,
    /// Householder vectors, contiguous: reflector k is `hv[k*n + k+1 .. k*n + n]` (leading 1).
    hv: Vec<f64>,
    /// Twisted-factorisation scratch: forward and backward multipliers and pivots.
    lp: Vec<f64>,
    dp: Vec<f64>,
    um: Vec<f64>,
    dm: Vec<f64>,
}

impl SmallEigen {
    /// A workspace for `n × n` matrices (n ≥ 1).
    pub(crate) fn new(n: usize) -> Self {
        SmallEigen {
            n,
            a: vec![0.0; n * n],
            tau: vec![0.0; n],
            d: vec![0.0; n],
            e: vec![0.0; n],
            values: vec![0.0; n],
            dd: vec![0.0; n],
            du: vec![0.0; n],
            du2: vec![0.0; n],
            mult: vec![0.0; n],
            piv: vec![false; n],
            y: vec![0.0; n],
            w: vec![0.0; n],
            ty: Vec::with_capacity(n * n),
            owner: Vec::with_capacity(n),
            scratch_d: vec![0.0; n],
            scratch_e: vec![0.0; n],
            hv: vec![0.0; n * n],
            lp: vec![0.0; n],
            dp: vec![0.0; n],
            um: vec![0.0; n],
            dm: vec![0.0; n],
        }
    }

    /// Eigenvalues of the symmetric matrix in `self.a` (lower triangle read), into
    /// `self.values` descending. Returns false if QL did not converge.
    pub(crate) fn solve(&mut self) -> bool {
        self.tridiagonalize();
        self.eigenvalues()
    }

    fn negligible(&self, i: usize) -> bool {
        self.e[i].abs() <= f64::EPSILON * (self.d[i].abs() + self.d[i + 1].abs())
    }

    /// Eigenvalues of the tridiagonal (d, e) into `values` and `owner`.
    ///
    /// T is first split where an off-diagonal is negligible (as LAPACK does); each unreduced
    /// block is solved alone, and its eigenvectors live on its rows only. So an already
    /// diagonal or block-diagonal matrix gets the same, axis-aligned basis as LAPACK, also for
    /// repeated eigenvalues (where the basis is otherwise arbitrary).
    fn eigenvalues(&mut self) -> bool {
        self.ty.clear();
        self.owner.clear();
        let n = self.n;
        let mut start = 0;
        for i in 0..n {
            let split = i + 1 == n || self.negligible(i);
            if !split {
                continue;
            }
            if i + 1 < n {
                self.e[i] = 0.0;
            }
            let end = i + 1;
            let m = end - start;
            self.scratch_d[..m].copy_from_slice(&self.d[start..end]);
            self.scratch_e[..m].copy_from_slice(&self.e[start..end]);
            orient(&mut self.scratch_d[..m], &mut self.scratch_e[..m]);
            if !tql1(&mut self.scratch_d[..m], &mut self.scratch_e[..m]) {
                return false;
            }
            for &v in &self.scratch_d[..m] {
                self.owner.push((v, start, end));
            }
            start = end;
        }
        self.finish_values();
        true
    }

    fn finish_values(&mut self) {
        self.owner.sort_by(|a, b| b.0.total_cmp(&a.0));
        for (v, o) in self.values.iter_mut().zip(&self.owner) {
            *v = o.0;
        }
    }

    /// Householder reduction of `a` to (d, e), reflectors stored in `a` and `tau`.
    ///
    /// Works on the full symmetric matrix (the lower triangle is mirrored first) so that
    /// A22·v is a sequence of contiguous row dots and the rank-2 update a contiguous axpy.
    fn tridiagonalize(&mut self) {
        let n = self.n;
        let a = &mut self.a;
        for i in 0..n {
            for j in 0..i {
                a[j * n + i] = a[i * n + j];
            }
        }
        let v = &mut self.y; // reflector scratch (y is free until `vector`)
        let w = &mut self.w;
        for k in 0..n.saturating_sub(2) {
            // Reflector annihilating a[k+2.., k].
            let alpha = a[(k + 1) * n + k];
            let mut xnorm2 = 0.0;
            for i in k + 2..n {
                xnorm2 += a[i * n + k] * a[i * n + k];
            }
            if xnorm2 == 0.0 {
                self.tau[k] = 0.0;
                self.e[k] = alpha;
                continue;
            }
            let norm = (alpha * alpha + xnorm2).sqrt();
            let beta = if alpha > 0.0 { -norm } else { norm };
            let tau = (beta - alpha) / beta;
            let scale = 1.0 / (alpha - beta);
            let m = n - k - 1;
            v[0] = 1.0;
            for i in 1..m {
                let x = a[(k + 1 + i) * n + k] * scale;
                a[(k + 1 + i) * n + k] = x;
                v[i] = x;
            }
            self.hv[k * n + k + 1..k * n + n].copy_from_slice(&v[..m]);
            self.tau[k] = tau;
            self.e[k] = beta;
            // w = tau·A22·v, A22 = a[k+1.., k+1..].
            let vv = &v[..m];
            for i in 0..m {
                let row = &a[(k + 1 + i) * n + k + 1..(k + 1 + i) * n + n];
                w[i] = tau * super::dot::dot(row, vv);
            }
            let wv: f64 = w[..m].iter().zip(vv).map(|(p, q)| p * q).sum();
            let alpha2 = -0.5 * tau * wv;
            for i in 0..m {
                w[i] += alpha2 * vv[i];
            }
            // A22 -= v wᵀ + w vᵀ (full matrix).
            let ww = &w[..m];
            for i in 0..m {
                let (vi, wi) = (vv[i], ww[i]);
                let row = &mut a[(k + 1 + i) * n + k + 1..(k + 1 + i) * n + n];
                for ((r, &vj), &wj) in row.iter_mut().zip(vv).zip(ww) {
                    *r -= vi * wj + wi * vj;
                }
            }
        }
        for k in 0..n {
            self.d[k] = a[k * n + k];
        }
        if n >= 2 {
            self.e[n - 2] = a[(n - 1) * n + n - 2];
        }
        if n >= 1 {
            self.e[n - 1] = 0.0;
        }
    }

    /// The unit eigenvector of the `index`-th largest eigenvalue into `out` (len n). Call
    /// for index 0, 1, … in order after [`SmallEigen::solve`]; each vector is made orthogonal
    /// to the earlier ones, which `previous` holds (n per vector, original coordinates).
    ///
    /// An eigenvalue well separated from the others of its block of T gets its vector in one
    /// shot from a twisted factorisation (Dhillon–Parlett; O(m), no iteration); a clustered
    /// one, or one whose twisted vector fails its residual check, goes through inverse
    /// iteration with orthogonalisation against the vectors already found (LAPACK `dstein`).
    pub(crate) fn vector(&mut self, index: usize, previous: &[f64], out: &mut [f64]) {
        let n = self.n;
        let (lambda, b0, b1) = self.owner[index];
        let m = b1 - b0;
        self.y.iter_mut().for_each(|v| *v = 0.0);
        if m == 1 {
            self.y[b0] = 1.0;
        } else {
            let norm_t = (b0..b1)
                .map(|i| self.d[i].abs() + 2.0 * self.e[i].abs())
                .fold(0.0_f64, f64::max)
                .max(f64::MIN_POSITIVE);
            let isolated = self
                .owner
                .iter()
                .enumerate()
                .filter(|&(j, o)| j != index && o.1 == b0)
                .all(|(_, o)| (o.0 - lambda).abs() > ISOLATED_GAP * norm_t);
            if !(isolated && self.twisted(lambda, b0, b1, norm_t)) {
                self.inverse_iteration(index, lambda, b0, b1, norm_t);
            }
        }
        self.ty.extend_from_slice(&self.y);
        // z = Q y = H_0 (H_1 (… H_{n-3} y)), reflectors stored contiguously.
        out.copy_from_slice(&self.y);
        for k in (0..n.saturating_sub(2)).rev() {
            let tau = self.tau[k];
            if tau == 0.0 {
                continue;
            }
            let h = &self.hv[k * n + k + 1..k * n + n];
            let o = &mut out[k + 1..n];
            let s = tau * super::dot::dot(h, o);
            for (oi, hi) in o.iter_mut().zip(h) {
                *oi -= s * hi;
            }
        }
        // Q is orthogonal only to rounding; one more pass keeps ‖Uᵀχ‖ ≤ 1 honest.
        orthogonalize(out, previous, n);
        let nrm = out.iter().map(|v| v * v).sum::<f64>().sqrt();
        out.iter_mut().for_each(|v| *v /= nrm);
    }

    /// The eigenvector of the unreduced block rows b0..b1 of T for the (accurate) eigenvalue
    /// `lambda`, by the twisted factorisation T − λI = N_r Δ N_rᵀ with the twist r where |γ_r|
    /// is smallest: z_r = 1, z_i = −L_i z_{i+1} above, z_{i+1} = −U_i z_i below, so that
    /// (T − λI) z = γ_r e_r. Writes the unit vector to `self.y[b0..b1]`; false (y unusable)
    /// if the residual |γ_r|/‖z‖ is not at rounding level.
    fn twisted(&mut self, lambda: f64, b0: usize, b1: usize, norm_t: f64) -> bool {
        let m = b1 - b0;
        let d = &self.d[b0..b1];
        let e = &self.e[b0..b1];
        let tiny = norm_t * f64::EPSILON;
        let guard = |p: f64| if p == 0.0 { tiny } else { p };
        let (lp, dp) = (&mut self.lp[..m], &mut self.dp[..m]);
        dp[0] = d[0] - lambda;
        for i in 0..m - 1 {
            let l = e[i] / guard(dp[i]);
            lp[i] = l;
            dp[i + 1] = (d[i + 1] - lambda) - l * e[i];
        }
        let (um, dm) = (&mut self.um[..m], &mut self.dm[..m]);
        dm[m - 1] = d[m - 1] - lambda;
        for i in (0..m - 1).rev() {
            let u = e[i] / guard(dm[i + 1]);
            um[i] = u;
            dm[i] = (d[i] - lambda) - u * e[i];
        }
        let mut r = 0;
        let mut best = f64::INFINITY;
        for i in 0..m {
            let gamma = (dp[i] + dm[i] - (d[i] - lambda)).abs();
            if gamma < best {
                best = gamma;
                r = i;
            }
        }
        let y = &mut self.y[b0..b1];
        y[r] = 1.0;
        for i in (0..r).rev() {
            y[i] = -lp[i] * y[i + 1];
        }
        for i in r..m - 1 {
            y[i + 1] = -um[i] * y[i];
        }
        let nrm = y.iter().map(|v| v * v).sum::<f64>().sqrt();
        // Written so that a NaN residual also fails.
        let residual_ok = best <= TWISTED_RESIDUAL * m as f64 * tiny * nrm;
        if !nrm.is_finite() || !residual_ok {
            return false;
        }
        y.iter_mut().for_each(|v| *v /= nrm);
        true
    }

    /// Inverse iteration on the block rows b0..b1 of T for `lambda`, orthogonalised against
    /// the vectors found so far; the unit result is left in `self.y`.
    fn inverse_iteration(&mut self, index: usize, lambda: f64, b0: usize, b1: usize, norm_t: f64) {
        let n = self.n;
        self.y.iter_mut().for_each(|v| *v = 0.0);
        let tiny = norm_t * f64::EPSILON;
        self.factor(lambda, tiny, b0, b1);
        // Deterministic pseudo-random starts, different per vector and per restart, so no
        // start is (nearly) inside the span of the vectors already found.
        let fill = |y: &mut [f64], restart: u64| {
            for (i, v) in y[b0..b1].iter_mut().enumerate() {
                let h = splitmix64(((index as u64) << 32) ^ (i as u64) ^ (restart << 48));
                *v = (h >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            }
        };
        let mut restart = 0u64;
        fill(&mut self.y, restart);
        let mut iterations = 0;
        while iterations < 3 {
            self.lu_solve(b0, b1);
            orthogonalize(&mut self.y, &self.ty, n);
            orthogonalize(&mut self.y, &self.ty, n); // twice is enough (Kahan–Parlett)
            let nrm = self.y.iter().map(|v| v * v).sum::<f64>().sqrt();
            if nrm == 0.0 || !nrm.is_finite() {
                restart += 1;
                if restart > 8 {
                    break;
                }
                fill(&mut self.y, restart);
                continue;
            }
            self.y.iter_mut().for_each(|v| *v /= nrm);
            iterations += 1;
        }
    }

    /// Pivoted LU of the block rows b0..b1 of T − λI (LAPACK `dgttrf`); pivots below `tiny`
    /// are replaced by `tiny` (λ is an eigenvalue: the matrix is singular on purpose).
    fn factor(&mut self, lambda: f64, tiny: f64, b0: usize, b1: usize) {
        let m = b1 - b0;
        for i in 0..m {
            self.dd[i] = self.d[b0 + i] - lambda;
            self.du[i] = self.e[b0 + i];
            self.du2[i] = 0.0;
        }
        for i in 0..m - 1 {
            let sub = self.e[b0 + i]; // M[i+1][i]
            if self.dd[i].abs() >= sub.abs() {
                if self.dd[i] == 0.0 {
                    self.dd[i] = tiny;
                }
                let l = sub / self.dd[i];
                self.mult[i] = l;
                self.piv[i] = false;
                self.dd[i + 1] -= l * self.du[i];
            } else {
                let l = self.dd[i] / sub;
                self.mult[i] = l;
                self.piv[i] = true;
                self.dd[i] = sub;
                let tmp = self.du[i];
                self.du[i] = self.dd[i + 1];
                self.dd[i + 1] = tmp - l * self.dd[i + 1];
                if i + 1 < m - 1 {
                    self.du2[i] = self.du[i + 1];
                    self.du[i + 1] *= -l;
                }
            }
        }
        for v in self.dd[..m].iter_mut() {
            if v.abs() < tiny {
                *v = if *v < 0.0 { -tiny } else { tiny };
            }
        }
    }

    /// Solves (T − λI) y ← y on rows b0..b1 with the factorisation of [`SmallEigen::factor`].
    fn lu_solve(&mut self, b0: usize, b1: usize) {
        let m = b1 - b0;
        let y = &mut self.y[b0..b1];
        for i in 0..m - 1 {
            if self.piv[i] {
                y.swap(i, i + 1);
            }
            y[i + 1] -= self.mult[i] * y[i];
        }
        y[m - 1] /= self.dd[m - 1];
        y[m - 2] = (y[m - 2] - self.du[m - 2] * y[m - 1]) / self.dd[m - 2];
        for i in (0..m.saturating_sub(2)).rev() {
            y[i] = (y[i] - self.du[i] * y[i + 1] - self.du2[i] * y[i + 2]) / self.dd[i];
        }
    }
}

/// A well-mixed 64-bit hash (SplitMix64's finaliser).
fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Removes from `v` its components along the unit vectors in `previous` (n per vector).
fn orthogonalize(v: &mut [f64], previous: &[f64], n: usize) {
    for p in previous.chunks_exact(n) {
        let dot: f64 = p.iter().zip(v.iter()).map(|(a, b)| a * b).sum();
        for (vi, pi) in v.iter_mut().zip(p) {
            *vi -= dot * pi;
        }
    }
}

/// Puts the larger end of the tridiagonal (d, e[..n-1]) last, reversing it if needed (a
/// permutation similarity: same eigenvalues). QL deflates at the top; on the graded matrices
/// Householder leaves (large entries first) it converges faster from the small end, the
/// choice LAPACK `dsteqr` makes between QL and QR (−23 % rotations at 10×10, −14 % at 30×30).
fn orient(d: &mut [f64], e: &mut [f64]) {
    let n = d.len();
    if n < 2 || d[n - 1].abs() >= d[0].abs() {
        return;
    }
    d.reverse();
    e[..n - 1].reverse();
}

/// Eigenvalues of the symmetric tridiagonal (d, e[..n-1]) by implicit QL (EISPACK `tql1`,
/// as in JAMA). Overwrites `d` with the eigenvalues (unordered) and destroys `e`.
fn tql1(d: &mut [f64], e: &mut [f64]) -> bool {
    let n = d.len();
    if n <= 1 {
        return true;
    }
    e[n - 1] = 0.0; // e[i] couples d[i] and d[i+1]
    let eps = f64::EPSILON;
    let (mut f, mut tst1) = (0.0_f64, 0.0_f64);
    for l in 0..n {
        tst1 = tst1.max(d[l].abs() + e[l].abs());
        let mut m = l;
        while m < n && e[m].abs() > eps * tst1 {
            m += 1;
        }
        // m = l: d[l] is already an eigenvalue; otherwise iterate until e[l] is negligible.
        let mut iter = 0;
        if m == l {
            d[l] += f;
            e[l] = 0.0;
            continue;
        }
        loop {
            iter += 1;
            if iter > 60 {
                return false;
            }
            // Shift from the leading 2×2, then one sweep of rotations from row m up to l.
            let g = d[l];
            let mut p = (d[l + 1] - g) / (2.0 * e[l]);
            let mut r = (p * p + 1.0).sqrt();
            if p < 0.0 {
                r = -r;
            }
            d[l] = e[l] / (p + r);
            d[l + 1] = e[l] * (p + r);
            let dl1 = d[l + 1];
            let h = g - d[l];
            for di in d[l + 2..n].iter_mut() {
                *di -= h;
            }
            f += h;
            p = d[m];
            let (mut c, mut c2, mut c3) = (1.0, 1.0, 1.0);
            let el1 = e[l + 1];
            let (mut s, mut s2) = (0.0, 0.0);
            for i in (l..m).rev() {
                c3 = c2;
                c2 = c;
                s2 = s;
                let (ei, di) = (e[i], d[i]);
                let g = c * ei;
                let h = c * p;
                let rr = (p * p + ei * ei).sqrt();
                e[i + 1] = s * rr;
                s = ei / rr;
                c = p / rr;
                p = c * di - s * g;
                d[i + 1] = h + s * (c * g + s * di);
            }
            p = -s * s2 * c3 * el1 * e[l] / dl1;
            e[l] = s * p;
            d[l] = c * p;
            if e[l].abs() <= eps * tst1 {
                break;
            }
        }
        d[l] += f;
        e[l] = 0.0;
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sym(n: usize, seed: u64) -> Vec<f64> {
        let mut s = seed;
        let mut b = vec![0.0; n * (n + 3)];
        for v in b.iter_mut() {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            *v = ((s >> 11) as f64 / (1u64 << 53) as f64) - 0.5;
        }
        // Gram matrix of an n × (n+3) random matrix: positive semi-definite, like RSST blocks.
        let m = n + 3;
        let mut g = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                g[i * n + j] = (0..m).map(|c| b[i * m + c] * b[j * m + c]).sum();
            }
        }
        g
    }

    #[test]
    fn eigenpairs_satisfy_g_v_equals_lambda_v() {
        for &n in &[1usize, 2, 3, 5, 10, 17, 30] {
            let g = sym(n, n as u64 + 3);
            let mut s = SmallEigen::new(n);
            s.a.copy_from_slice(&g);
            assert!(s.solve());
            let trace: f64 = (0..n).map(|i| g[i * n + i]).sum();
            let sum: f64 = s.values.iter().sum();
            assert!((trace - sum).abs() < 1e-10 * trace.abs().max(1.0));
            let k = n.min(4);
            let mut vecs = vec![0.0; n * k];
            for i in 0..k {
                let lam = s.values[i];
                let (done, rest) = vecs.split_at_mut(i * n);
                s.vector(i, done, &mut rest[..n]);
                let v = &rest[..n];
                for r in 0..n {
                    let gv: f64 = (0..n).map(|c| g[r * n + c] * v[c]).sum();
                    assert!(
                        (gv - lam * v[r]).abs() < 1e-9 * s.values[0].max(1.0),
                        "n={n} i={i}"
                    );
                }
            }
            for i in 0..k {
                for j in 0..k {
                    let dot: f64 = (0..n).map(|r| vecs[i * n + r] * vecs[j * n + r]).sum();
                    let want = if i == j { 1.0 } else { 0.0 };
                    assert!((dot - want).abs() < 1e-10);
                }
            }
        }
    }

    #[test]
    fn repeated_eigenvalues_give_orthonormal_vectors() {
        // diag(2, 2, 2, 1): the top three vectors must span e0..e2 orthonormally.
        let n = 4;
        let mut s = SmallEigen::new(n);
        s.a.iter_mut().for_each(|v| *v = 0.0);
        for (i, v) in [2.0, 2.0, 2.0, 1.0].iter().enumerate() {
            s.a[i * n + i] = *v;
        }
        assert!(s.solve());
        let mut vecs = vec![0.0; n * 3];
        for i in 0..3 {
            let (done, rest) = vecs.split_at_mut(i * n);
            s.vector(i, done, &mut rest[..n]);
        }
        for i in 0..3 {
            assert!(vecs[i * n + 3].abs() < 1e-12);
            for j in 0..3 {
                let dot: f64 = (0..n).map(|r| vecs[i * n + r] * vecs[j * n + r]).sum();
                assert!((dot - if i == j { 1.0 } else { 0.0 }).abs() < 1e-12);
            }
        }
    }
}
