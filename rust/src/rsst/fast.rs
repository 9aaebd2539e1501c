//! RSST `fast` mode above 40 × 40 (`block::solver::FAST_EXACT_UP_TO`): leading subspaces by
//! warm-started subspace iteration, checked per block. (Below, the exact lane route is the
//! faster one.)
//!
//! Consecutive Hankel blocks differ by one sample at each end, so the leading eigenvectors of
//! their Gram matrices G_k barely move. Instead of a full eigendecomposition per block, the
//! basis Q carried over from the previous block gets a power step (`Q ← orth(G_k Q)`) and a
//! Rayleigh–Ritz step (`W = G_k Q`, `H = Qᵀ W = S Θ Sᵀ` by Jacobi, Ritz vectors `Y = Q S` with
//! `G_k Y = W S`); Y is the next block's basis: ≈ 4·n²·q flop instead of ≈ 12·n³.
//!
//! What a block's score needs is then checked, not assumed ([`FastSubspace::certify`]):
//! - each kept Ritz vector's residual ‖G y − θ y‖ is small against its gap to the
//!   neighbouring Ritz values (a bound on its angle to the true eigenvector, [`ANGLE_TOL`],
//!   as long as the basis has not missed an eigenvalue between them: a heuristic, see
//!   docs/speed.md);
//! - the l rule gives one answer over every spectrum consistent with what is known: the q
//!   Ritz values, and the tail's Σλ (the trace) and Σλ² (the squared Frobenius norm), which
//!   bound the tail's Σσ between Σλ^{3/2}/(Σλ²)^{1/2} (Hölder) and (m·Σλ)^{1/2}
//!   (Cauchy–Schwarz; m tail values, each taken to be at most the last Ritz value).
//!
//! A block that fails either check takes another step and then, if still unsure, the exact
//! route (block/fast_mode.rs, the unsure blocks of a batch together in the lanes): the scores stay
//! within ≈ 1e-3 of the exact mode's on the signals measured, and where the signal changes
//! fast (regime changes, where the scores peak) they are the exact mode's.

use super::bounds::{decided_l, tail_sigma_bounds};
use super::eigen::SmallEigen;
use super::params::LRule;

/// A kept Ritz vector is trusted when residual / gap (a bound on the sine of its angle to the
/// true eigenvector) is below this: the score error it causes is of the same order.
const ANGLE_TOL: f64 = 2e-3;

/// What [`FastSubspace::certify`] makes of the last step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Verdict {
    /// The l rule's answer is pinned down and its vectors are accurate.
    Certified(usize),
    /// Not yet: another step may settle it.
    Unsure,
    /// No step will: the rule keeps more vectors than the basis can vouch for
    /// (noise-dominated blocks under the tangent rule). Only the exact solver can answer.
    Exact,
}

/// Warm-started subspace-iteration state for one scan.
pub(crate) struct FastSubspace {
    n: usize,
    q: usize,
    /// Basis for the next block, column-major n × q (vector i at [i*n..]); orthonormal.
    basis: Vec<f64>,
    /// G·Q, the Ritz vectors Y and G·Y (n × q each).
    w: Vec<f64>,
    y: Vec<f64>,
    gy: Vec<f64>,
    /// The q × q projection H (row-major), its eigenvectors (column-major, by Jacobi) and a
    /// permutation that orders them by descending eigenvalue.
    h: Vec<f64>,
    hv: Vec<f64>,
    order: Vec<usize>,
    /// Ritz vectors of the q × q projection, column-major, descending (reused every step).
    ritz: Vec<f64>,
    /// Ritz values, descending, and each Ritz pair's residual norm.
    theta: Vec<f64>,
    resid: Vec<f64>,
    /// Full n × n solver for seeding.
    seeder: SmallEigen,
    started: bool,
}

impl FastSubspace {
    /// State for n × n Gram matrices, keeping q vectors (2 ≤ q ≤ n where n ≥ 2).
    pub(crate) fn new(n: usize, q: usize) -> Self {
        let q = q.clamp(2.min(n), n);
        FastSubspace {
            n,
            q,
            basis: vec![0.0; n * q],
            w: vec![0.0; n * q],
            y: vec![0.0; n * q],
            gy: vec![0.0; n * q],
            h: vec![0.0; q * q],
            hv: vec![0.0; q * q],
            order: (0..q).collect(),
            ritz: vec![0.0; q * q],
            theta: vec![0.0; q],
            resid: vec![0.0; q],
            seeder: SmallEigen::new(n),
            started: false,
        }
    }

    /// Ritz vector i of the last step.
    pub(crate) fn vector(&self, i: usize) -> &[f64] {
        &self.y[i * self.n..(i + 1) * self.n]
    }

    /// True once seeded.
    pub(crate) fn started(&self) -> bool {
        self.started
    }

    /// Seeds the basis with the top q exact eigenvectors of `g` (n × n, row-major). False if
    /// the exact solver failed.
    pub(crate) fn seed(&mut self, g: &[f64]) -> bool {
        let n = self.n;
        self.seeder.a.copy_from_slice(g);
        if !self.seeder.solve() {
            return false;
        }
        for i in 0..self.q {
            let (done, rest) = self.basis.split_at_mut(i * n);
            self.seeder.vector(i, done, &mut rest[..n]);
        }
        self.started = true;
        true
    }

    /// W = G·Q for `g` (n × n, row-major, symmetric: column c of G is row c).
    #[inline(always)]
    fn multiply(&mut self, g: &[f64]) {
        let (n, q) = (self.n, self.q);
        self.w.fill(0.0);
        for c in 0..n {
            let row = &g[c * n..(c + 1) * n];
            for i in 0..q {
                axpy(&mut self.w[i * n..(i + 1) * n], self.basis[i * n + c], row);
            }
        }
    }

    /// One step on `g` (n × n, row-major, symmetric): a power step from the current basis
    /// (`Q ← orth(G Q)`), then Rayleigh–Ritz in it; the Ritz vectors are the next basis.
    /// False if the projection's eigenproblem failed or the basis collapsed (the caller
    /// reseeds).
    pub(crate) fn step(&mut self, g: &[f64]) -> bool {
        #[cfg(target_arch = "x86_64")]
        {
            if crate::cpu::avx512() {
                // SAFETY: the CPU has AVX-512F (`cpu::avx512` implies it).
                return unsafe { self.step_avx512(g) };
            }
            if crate::cpu::avx2() {
                // SAFETY: the CPU has AVX2 (`cpu::avx2` implies it).
                return unsafe { self.step_avx2(g) };
            }
        }
        self.step_any(g)
    }

    /// [`FastSubspace::step`] compiled for AVX-512F (the loops vectorise; no operation is
    /// reordered, so the values are those of every other build).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    fn step_avx512(&mut self, g: &[f64]) -> bool {
        self.step_any(g)
    }

    /// [`FastSubspace::step`] compiled for AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn step_avx2(&mut self, g: &[f64]) -> bool {
        self.step_any(g)
    }

    #[inline(always)]
    fn step_any(&mut self, g: &[f64]) -> bool {
        let (n, q) = (self.n, self.q);
        self.multiply(g);
        // Q ← orth(W), modified Gram–Schmidt with one re-orthogonalisation.
        self.basis.copy_from_slice(&self.w);
        for i in 0..q {
            let (done, rest) = self.basis.split_at_mut(i * n);
            if !orthonormalize_against(&mut rest[..n], done, n) {
                self.started = false;
                return false;
            }
        }
        self.multiply(g);
        // H = Qᵀ W, nearly diagonal (Q is close to the previous Ritz vectors): Jacobi.
        for i in 0..q {
            for j in 0..=i {
                let h =
                    super::dot::dot(&self.basis[i * n..(i + 1) * n], &self.w[j * n..(j + 1) * n]);
                self.h[i * q + j] = h;
                self.h[j * q + i] = h;
            }
        }
        if !jacobi(&mut self.h, &mut self.hv, q) {
            return false;
        }
        let h = &self.h;
        self.order
            .sort_by(|&a, &b| h[b * q + b].total_cmp(&h[a * q + a]));
        for (i, &c) in self.order.iter().enumerate() {
            self.theta[i] = h[c * q + c];
            self.ritz[i * q..(i + 1) * q].copy_from_slice(&self.hv[c * q..(c + 1) * q]);
        }
        // Y = Q·S and G·Y = W·S; the residual of each pair.
        self.y.fill(0.0);
        self.gy.fill(0.0);
        for i in 0..q {
            for j in 0..q {
                let sij = self.ritz[i * q + j];
                axpy(
                    &mut self.y[i * n..(i + 1) * n],
                    sij,
                    &self.basis[j * n..(j + 1) * n],
                );
                axpy(
                    &mut self.gy[i * n..(i + 1) * n],
                    sij,
                    &self.w[j * n..(j + 1) * n],
                );
            }
            let (yi, gyi) = (&self.y[i * n..(i + 1) * n], &self.gy[i * n..(i + 1) * n]);
            let th = self.theta[i];
            self.resid[i] = gyi
                .iter()
                .zip(yi)
                .map(|(a, b)| (a - th * b) * (a - th * b))
                .sum::<f64>()
                .sqrt();
        }
        self.basis.copy_from_slice(&self.y);
        true
    }

    /// The l to keep if the last step's Ritz pairs pin it down and its vectors are accurate:
    /// `sigma` receives the q Ritz singular values (descending); `trace` and `frob2` are Σλ and
    /// Σλ² of the whole Gram matrix, `rank` = min(n_r, n_c) its number of nonzero eigenvalues.
    pub(crate) fn certify(
        &self,
        rule: LRule,
        l_max: Option<usize>,
        trace: f64,
        frob2: f64,
        rank: usize,
        sigma: &mut [f64],
    ) -> Verdict {
        let q = self.q.min(rank);
        for (s, t) in sigma.iter_mut().zip(&self.theta[..q]) {
            *s = t.max(0.0).sqrt();
        }
        let sigma = &sigma[..q];
        let m = rank - q;
        let l = if m == 0 {
            super::l_rule::choose_l(sigma, rule, None)
        } else {
            let top1: f64 = self.theta[..q].iter().map(|t| t.max(0.0)).sum();
            let top2: f64 = self.theta[..q].iter().map(|t| t.max(0.0).powi(2)).sum();
            let s1 = (trace - top1).max(0.0);
            let s2 = (frob2 - top2).max(0.0);
            let cap = self.theta[q - 1].max(0.0);
            let (lo, hi) = tail_sigma_bounds(s1, s2, cap, m);
            let top: f64 = sigma.iter().sum();
            // A little slack for the Ritz values' own (second-order) error.
            let slack = 1e-9 * (top + hi);
            match decided_l(rule, sigma, top + lo - slack, top + hi + slack, rank) {
                Some(l) => l,
                None => return Verdict::Unsure,
            }
        };
        let l = l.clamp(1, q);
        // Every kept vector needs a neighbour below it in the basis to measure its gap. (The
        // gap is between Ritz values: a heuristic where the basis has missed an eigenvalue in
        // it; the second step per block keeps the basis converged enough for that not to
        // happen on the signals measured — docs/speed.md.)
        if l >= q {
            return Verdict::Exact;
        }
        let l = l_max.map_or(l, |c| l.min(c.max(1)));
        for i in 0..l {
            let above = if i > 0 {
                self.theta[i - 1] - self.theta[i]
            } else {
                f64::INFINITY
            };
            let below = self.theta[i] - self.theta[i + 1];
            let gap = above.min(below);
            // Written so that a NaN residual is not trusted either.
            let trusted = self.resid[i] <= ANGLE_TOL * gap;
            if !trusted {
                return Verdict::Unsure;
            }
        }
        Verdict::Certified(l)
    }
}

/// Cyclic Jacobi on the symmetric q × q matrix `a` (row-major; left holding the eigenvalues on
/// its diagonal), eigenvectors into `v` (column-major). Converges in a sweep or two on the
/// nearly diagonal projections fast mode makes. False if it did not converge.
#[inline(always)]
fn jacobi(a: &mut [f64], v: &mut [f64], q: usize) -> bool {
    v.fill(0.0);
    for i in 0..q {
        v[i * q + i] = 1.0;
    }
    for _sweep in 0..30 {
        let mut off = 0.0;
        let mut diag = 0.0;
        for i in 0..q {
            diag += a[i * q + i] * a[i * q + i];
            for j in i + 1..q {
                off += a[i * q + j] * a[i * q + j];
            }
        }
        if off <= (f64::EPSILON * f64::EPSILON) * diag {
            return true;
        }
        for p in 0..q {
            for r in p + 1..q {
                let apr = a[p * q + r];
                if apr == 0.0 {
                    continue;
                }
                // Rutishauser's rotation: t = tan φ, the smaller root.
                let theta = (a[r * q + r] - a[p * q + p]) / (2.0 * apr);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..q {
                    let (akp, akr) = (a[k * q + p], a[k * q + r]);
                    a[k * q + p] = c * akp - s * akr;
                    a[k * q + r] = s * akp + c * akr;
                }
                for k in 0..q {
                    let (apk, ark) = (a[p * q + k], a[r * q + k]);
                    a[p * q + k] = c * apk - s * ark;
                    a[r * q + k] = s * apk + c * ark;
                }
                for k in 0..q {
                    let (vkp, vkr) = (v[p * q + k], v[r * q + k]);
                    v[p * q + k] = c * vkp - s * vkr;
                    v[r * q + k] = s * vkp + c * vkr;
                }
            }
        }
    }
    false
}

/// y += a·x.
#[inline(always)]
fn axpy(y: &mut [f64], a: f64, x: &[f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += a * xi;
    }
}

/// Makes `v` orthogonal to the unit vectors in `done` and normalises it (two MGS passes).
/// False if nothing of `v` is left.
#[inline(always)]
fn orthonormalize_against(v: &mut [f64], done: &[f64], n: usize) -> bool {
    let before = super::dot::dot(v, v).sqrt();
    for _ in 0..2 {
        for p in done.chunks_exact(n) {
            let d = super::dot::dot(p, v);
            axpy(v, -d, p);
        }
    }
    let nrm = super::dot::dot(v, v).sqrt();
    let kept = nrm > 1e-12 * before && nrm > 0.0;
    if !kept {
        return false;
    }
    let inv = 1.0 / nrm;
    v.iter_mut().for_each(|x| *x *= inv);
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    /// G = H·diag·H for a Householder H (row-major, n × n).
    fn rotated(diag: &[f64]) -> (Vec<f64>, impl Fn(usize, usize) -> f64) {
        let n = diag.len();
        let mut h = vec![0.0; n];
        for (i, v) in h.iter_mut().enumerate() {
            *v = (i as f64 + 1.0).sin();
        }
        let hn: f64 = h.iter().map(|v| v * v).sum::<f64>().sqrt();
        h.iter_mut().for_each(|v| *v /= hn);
        let qm = move |i: usize, j: usize| (if i == j { 1.0 } else { 0.0 }) - 2.0 * h[i] * h[j];
        let mut g = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                g[i * n + j] = (0..n).map(|k| qm(i, k) * diag[k] * qm(j, k)).sum();
            }
        }
        (g, qm)
    }

    /// A rank-4 subspace seeded with a poor start: the identity's last columns.
    fn poorly_started(n: usize) -> FastSubspace {
        let mut f = FastSubspace::new(n, 4);
        let mut start = vec![0.0; n * n];
        for i in 0..n {
            start[i * n + (n - 1 - i)] = 1.0;
        }
        assert!(f.seed(&start));
        f
    }

    #[test]
    fn steps_converge_to_the_top_eigenvectors_and_certify_them() {
        let diag = [10.0, 7.0, 5.0, 1.0, 0.5, 0.3, 0.2, 0.1];
        let n = diag.len();
        let (g, qm) = rotated(&diag);
        let mut f = poorly_started(n);
        for _ in 0..80 {
            assert!(f.step(&g));
        }
        for (i, want) in [10.0, 7.0, 5.0].iter().enumerate() {
            assert!((f.theta[i] - want).abs() < 1e-9, "{:?}", f.theta);
            let dot: f64 = (0..n).map(|r| f.vector(i)[r] * qm(r, i)).sum();
            assert!((dot.abs() - 1.0).abs() < 1e-9);
        }
        let trace: f64 = diag.iter().sum();
        let frob2: f64 = diag.iter().map(|v| v * v).sum();
        let mut sigma = vec![0.0; n];
        // σ = √10, √7, √5, 1, … mean σ ≈ 1.21: the tangent rule keeps 3.
        assert_eq!(
            f.certify(LRule::Tangent, None, trace, frob2, n, &mut sigma),
            Verdict::Certified(3)
        );
        assert_eq!(
            f.certify(LRule::Fixed(2), None, trace, frob2, n, &mut sigma),
            Verdict::Certified(2)
        );
        // l = q is never certified (no gap below the last vector).
        assert_eq!(
            f.certify(LRule::Fixed(4), None, trace, frob2, n, &mut sigma),
            Verdict::Exact
        );
    }

    #[test]
    fn an_unconverged_basis_is_not_certified() {
        let diag = [10.0, 9.99, 5.0, 1.0, 0.5, 0.3, 0.2, 0.1];
        let n = diag.len();
        let (g, _) = rotated(&diag);
        let mut f = poorly_started(n);
        assert!(f.step(&g));
        let mut sigma = vec![0.0; n];
        let trace: f64 = diag.iter().sum();
        let frob2: f64 = diag.iter().map(|v| v * v).sum();
        let verdict = f.certify(LRule::Fixed(2), None, trace, frob2, n, &mut sigma);
        assert!(!matches!(verdict, Verdict::Certified(_)), "{verdict:?}");
    }
}
