//! RSST `fast` mode: approximate leading subspaces by warm-started subspace iteration.
//!
//! Consecutive Hankel blocks differ by one sample at each end, so the leading eigenvectors of
//! their Gram matrices G_k barely move. Instead of a full eigendecomposition per block, the
//! previous block's top-q basis Q is refined by one power step and a Rayleigh–Ritz projection:
//! `Q ← orth(G_k Q)`, `H = Qᵀ G_k Q = S Θ Sᵀ`, `Q ← Q S`: ≈ 2·n²·q flop instead of ≈ 9·n³.
//!
//! Only the top q eigenvalues are known, but the number of vectors to keep (rsst.md's tangent
//! rule, l = #{σ_k ≥ mean σ}) needs Σσ over all r: the trace and the squared Frobenius norm
//! give the tail's Σλ and Σλ² exactly, and the tail is modelled as the geometric sequence with
//! those two moments (exact for flat and for geometric spectra; see [`geometric_tail`]).
//! Every l rule then runs on that spectrum; l ≤ q.
//!
//! Measured (closing notes): with a fixed l the scores match the exact mode to < 1e-3; with
//! the tangent rule the l estimate is the weak point at large windows unless q is large. Scores are approximate; the benches and tests measure how
//! far they are from the exact mode.

use super::eigen::SmallEigen;

/// Warm-started subspace-iteration state for one scan.
pub(crate) struct FastSubspace {
    n: usize,
    q: usize,
    /// Current basis, column-major n × q (vector i at [i*n..]); valid once `started`.
    basis: Vec<f64>,
    work: Vec<f64>,
    small: SmallEigen,
    /// Ritz vectors of the q × q projection, column-major (reused every step).
    ritz: Vec<f64>,
    /// Ritz values, descending.
    pub(crate) theta: Vec<f64>,
    started: bool,
}

impl FastSubspace {
    /// State for n × n Gram matrices, keeping q ≤ n vectors.
    pub(crate) fn new(n: usize, q: usize) -> Self {
        let q = q.clamp(1, n);
        FastSubspace {
            n,
            q,
            basis: vec![0.0; n * q],
            work: vec![0.0; n * q],
            small: SmallEigen::new(q),
            ritz: vec![0.0; q * q],
            theta: vec![0.0; q],
            started: false,
        }
    }

    /// The basis size q.
    pub(crate) fn rank(&self) -> usize {
        self.q
    }

    /// Vector i of the current basis.
    pub(crate) fn vector(&self, i: usize) -> &[f64] {
        &self.basis[i * self.n..(i + 1) * self.n]
    }

    /// Seeds the basis with exact vectors (the first block of a scan).
    pub(crate) fn seed(&mut self, vectors: &[f64]) {
        let k = (vectors.len() / self.n).min(self.q);
        self.basis[..k * self.n].copy_from_slice(&vectors[..k * self.n]);
        // Complete with unit vectors orthogonal to what is there.
        for i in k..self.q {
            let col = &mut self.work[..self.n];
            col.iter_mut().for_each(|v| *v = 0.0);
            col[i % self.n] = 1.0;
            let (done, rest) = self.basis.split_at_mut(i * self.n);
            rest[..self.n].copy_from_slice(col);
            orthonormalize_against(&mut rest[..self.n], done, self.n);
        }
        self.started = true;
    }

    /// True once seeded.
    pub(crate) fn started(&self) -> bool {
        self.started
    }

    /// One power step and a Rayleigh–Ritz projection on the n × n Gram matrix `g`
    /// (row-major, symmetric). Returns false if the small eigenproblem failed.
    pub(crate) fn refine(&mut self, g: &[f64]) -> bool {
        let (n, q) = (self.n, self.q);
        // work = G·Q, then orthonormalise (modified Gram–Schmidt, twice for safety).
        multiply(g, &self.basis, &mut self.work, n, q);
        for i in 0..q {
            let (done, rest) = self.work.split_at_mut(i * n);
            orthonormalize_against(&mut rest[..n], done, n);
        }
        std::mem::swap(&mut self.basis, &mut self.work);
        // H = Qᵀ G Q.
        multiply(g, &self.basis, &mut self.work, n, q);
        for i in 0..q {
            for j in 0..=i {
                let h = super::block::dot(
                    &self.basis[i * n..(i + 1) * n],
                    &self.work[j * n..(j + 1) * n],
                );
                self.small.a[i * q + j] = h;
                self.small.a[j * q + i] = h;
            }
        }
        if !self.small.solve() {
            return false;
        }
        // Q ← Q·S, S the Ritz vectors (descending).
        let s = &mut self.ritz;
        for i in 0..q {
            let (done, rest) = s.split_at_mut(i * q);
            self.small.vector(i, done, &mut rest[..q]);
        }
        for i in 0..q {
            let col = &mut self.work[i * n..(i + 1) * n];
            col.iter_mut().for_each(|v| *v = 0.0);
            for j in 0..q {
                let sj = s[i * q + j];
                for (c, b) in col.iter_mut().zip(&self.basis[j * n..(j + 1) * n]) {
                    *c += sj * b;
                }
            }
        }
        std::mem::swap(&mut self.basis, &mut self.work);
        self.theta.copy_from_slice(&self.small.values[..q]);
        true
    }
}

/// Singular values of a tail of `m` eigenvalues known only by their sum `s1` and sum of
/// squares `s2`: the geometric sequence λ_i = a·ρ^i (ρ ∈ (0, 1]) with those two moments,
/// capped at `cap` (the tail lies below the last Ritz value). Descending, into `out` (len m).
///
/// The moment ratio has a closed form, (Σρ^{2i})/(Σρ^i)² = (1−ρ^{2m})(1−ρ)/((1−ρ^m)²(1+ρ)),
/// so each bisection step is O(1); the tail only steers the l estimate, 1e-9 in ρ is plenty.
pub(crate) fn geometric_tail(s1: f64, s2: f64, cap: f64, out: &mut [f64]) {
    let m = out.len();
    if m == 0 {
        return;
    }
    if s1 <= 0.0 {
        out.iter_mut().for_each(|v| *v = 0.0);
        return;
    }
    // s2 / s1² ranges from 1/m (flat, ρ = 1) to 1 (one value, ρ → 0); it decreases in ρ.
    let target = (s2 / (s1 * s1)).clamp(1.0 / m as f64, 1.0);
    let ratio = |rho: f64| {
        if rho > 1.0 - 1e-6 {
            return 1.0 / m as f64;
        }
        let pm = rho.powi(m as i32);
        (1.0 - pm * pm) * (1.0 - rho) / ((1.0 - pm) * (1.0 - pm) * (1.0 + rho))
    };
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    for _ in 0..32 {
        let mid = 0.5 * (lo + hi);
        if ratio(mid) > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let rho = 0.5 * (lo + hi);
    let mut p = 1.0;
    let mut norm = 0.0;
    for _ in 0..m {
        norm += p;
        p *= rho;
    }
    let mut a = (s1 / norm).min(cap);
    for v in out.iter_mut() {
        *v = a.sqrt();
        a *= rho;
    }
}

/// out[:, i] = G · basis[:, i] for i < q (G row-major n × n, vectors column-major).
fn multiply(g: &[f64], basis: &[f64], out: &mut [f64], n: usize, q: usize) {
    for i in 0..q {
        let v = &basis[i * n..(i + 1) * n];
        for r in 0..n {
            out[i * n + r] = super::block::dot(&g[r * n..(r + 1) * n], v);
        }
    }
}

/// Makes `v` orthogonal to the unit vectors in `done` and normalises it (two MGS passes).
fn orthonormalize_against(v: &mut [f64], done: &[f64], n: usize) {
    for _ in 0..2 {
        for p in done.chunks_exact(n) {
            let d = super::block::dot(p, v);
            for (vi, pi) in v.iter_mut().zip(p) {
                *vi -= d * pi;
            }
        }
    }
    let nrm = super::block::dot(v, v).sqrt();
    if nrm > 0.0 {
        v.iter_mut().for_each(|x| *x /= nrm);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn geometric_tail_recovers_a_geometric_spectrum_and_a_flat_one() {
        let lam: Vec<f64> = (0..6).map(|i| 8.0 * 0.5f64.powi(i)).collect();
        let s1: f64 = lam.iter().sum();
        let s2: f64 = lam.iter().map(|v| v * v).sum();
        let mut t = [0.0; 6];
        geometric_tail(s1, s2, 100.0, &mut t);
        for (a, b) in t.iter().zip(&lam) {
            assert!((a - b.sqrt()).abs() < 1e-6, "{t:?}");
        }
        let mut flat = [0.0; 4];
        geometric_tail(4.0, 4.0, 100.0, &mut flat);
        assert!(flat.iter().all(|v| (v - 1.0).abs() < 1e-6));
    }

    #[test]
    fn refine_converges_to_the_top_eigenvectors() {
        let n = 8;
        // G = diag(10, 7, 5, 1, ...) rotated by a fixed orthogonal matrix (Householder).
        let mut h = vec![0.0; n];
        for (i, v) in h.iter_mut().enumerate() {
            *v = (i as f64 + 1.0).sin();
        }
        let hn: f64 = h.iter().map(|v| v * v).sum::<f64>().sqrt();
        h.iter_mut().for_each(|v| *v /= hn);
        let diag = [10.0, 7.0, 5.0, 1.0, 0.5, 0.3, 0.2, 0.1];
        let qm = |i: usize, j: usize| (if i == j { 1.0 } else { 0.0 }) - 2.0 * h[i] * h[j];
        let mut g = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                g[i * n + j] = (0..n).map(|k| qm(i, k) * diag[k] * qm(j, k)).sum();
            }
        }
        let mut f = FastSubspace::new(n, 3);
        let mut seed = vec![0.0; n * 3];
        for i in 0..3 {
            seed[i * n + (i + 2) % n] = 1.0; // a poor start
        }
        f.seed(&seed);
        for _ in 0..60 {
            assert!(f.refine(&g));
        }
        for (i, want) in [10.0, 7.0, 5.0].iter().enumerate() {
            assert!((f.theta[i] - want).abs() < 1e-9, "{:?}", f.theta);
            let dot: f64 = (0..n).map(|r| f.vector(i)[r] * qm(r, i)).sum();
            assert!((dot.abs() - 1.0).abs() < 1e-9);
        }
    }
}
