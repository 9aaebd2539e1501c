//! [`LANES`] symmetric eigenproblems of one size solved together, one per SIMD lane.
//!
//! A scan decomposes thousands of 4×4 … 64×64 Gram matrices. One at a time, each step of a
//! small eigensolver is a short dependent chain (a square root, a division, a few flops):
//! latency, not arithmetic, bounds it. Here lane j of every array belongs to matrix j, so
//! each step is one vector instruction for [`LANES`] matrices (two AVX-512 registers, four
//! AVX2 ones; `simd.rs`), and the control flow is shared:
//! 1. Householder reduction to tridiagonal form T = Qᵀ G Q (`householder.rs`),
//! 2. implicit QL with Wilkinson shifts in lockstep (`ql.rs`; root-free when only the values
//!    are wanted): every lane sweeps the union of the lanes' active rows; a lane not active at
//!    a row gets the identity rotation, which leaves its numbers untouched; then the values
//!    are sorted by a sorting network, all lanes at once,
//! 3. the vectors: every one by accumulating the QL rotations into Q ([`Want::All`]), or the
//!    leading ones by twisted factorisations (`twisted.rs`, [`Want::Leading`]).
//!
//! Each lane therefore gets exactly the arithmetic it would get alone — the result of a
//! matrix depends neither on its neighbours, nor on the batch, nor on the width W (a lone
//! block is solved at W = 1), nor on the instruction set: every operation is correctly
//! rounded (fused multiply-adds included). A lane that meets a zero rotation, does not
//! converge or (leading vectors) has a split T or clustered wanted eigenvalues is reported as
//! failed; the caller solves it another way. `gram.rs` builds the batch's Gram matrices.
//!
//! `sort.rs` orders each lane's values (a sorting network), `dispatch.rs` runs a solve with
//! the CPU's instructions; `tests.rs` checks whole solves.

mod decide;
mod dispatch;
mod gram;
mod householder;
mod laguerre;
mod ql;
mod sort;
#[cfg(test)]
mod tests;
mod twisted;

pub(crate) use gram::hankel_grams;

pub(crate) use super::simd::{Lane, LANES};
use sort::sorting_network;

/// QL sweeps allowed per eigenvalue before a lane counts as failed (EISPACK's 30).
const MAX_SWEEPS: usize = 30;

/// Below this, the norm of a rotation's (f, g) counts as zero (the lane is failed): the
/// inputs are scaled to max|x| ∈ [1, 2), so such values only arise from exact cancellation.
const TINY_ROTATION: f64 = 1e-150;

use super::simd::{Bits, Simd};

/// Every lane's bit (W ≤ 16).
pub(super) const fn all_lanes<const W: usize>() -> Bits {
    if W >= 16 {
        Bits::MAX
    } else {
        (1 << W) - 1
    }
}

/// Workspace for W problems of size n × n (W ≤ 16).
pub(crate) struct LaneEigen<const W: usize> {
    n: usize,
    /// The matrices, row-major: entry (r, c) is `a[r * n + c]`; only the lower triangle
    /// (c ≤ r) is read. Destroyed by [`LaneEigen::solve`].
    pub(crate) a: Vec<Lane<W>>,
    d: Vec<Lane<W>>,
    e: Vec<Lane<W>>,
    tau: Vec<Lane<W>>,
    /// Householder vectors: reflector k is `hv[k * n + k + 1 .. k * n + n]` (leading 1).
    hv: Vec<Lane<W>>,
    /// Eigenvector matrices, transposed: entry (r, c) of Z is `z[c * n + r]`.
    z: Vec<Lane<W>>,
    /// Householder scratch: the pending update's w and the next product A22·v (n each).
    w: Vec<Lane<W>>,
    p: Vec<Lane<W>>,
    /// Per lane: eigenvalues descending and the column of Z holding each one's vector.
    values: Vec<f64>,
    columns: Vec<usize>,
    /// Per lane: the solve succeeded.
    ok: [bool; W],
    /// The sort's comparators ([`sorting_network`]) and its index scratch (n).
    network: Vec<(u8, u8)>,
    order: Vec<Lane<W>>,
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
    /// [`Want::Top`]: T scaled by a power of two per lane (diagonal, −(off-diagonal)²), the
    /// largest eigenvalues found (`topv[i]`: the i-th of every lane), and per lane T's trace,
    /// Σλ² and norm.
    sa: Vec<Lane<W>>,
    nb2: Vec<Lane<W>>,
    topv: Vec<Lane<W>>,
    trace: Lane<W>,
    frob2: Lane<W>,
    tnorm: Lane<W>,
    /// The next solve skips the Householder step ([`LaneEigen::keep_reduction`]).
    reduced: bool,
    /// [`Want::Top`]: how many of `topv` the next solve may take as found (loaded with the
    /// tridiagonal forms); after a solve, the lanes whose values were found but did not
    /// decide the count (more values may).
    known: usize,
    undecided: Bits,
    /// [`Want::Top`]: only the first k values of a lane are eigenvalues (the rest are an
    /// upper bound on the next one).
    partial: bool,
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
    /// The leading vectors as for [`Want::Leading`], but from only the `usize` (≤ [`MAX_TOP`])
    /// largest eigenvalues (Laguerre's iteration, `laguerre.rs`, instead of the whole spectrum by QL),
    /// their count by the rule where these decide it (`decide.rs`). A lane they do not
    /// decide, or that fails, is not `ok`: the caller solves it by another route.
    Top(usize, TopRule),
}

/// How [`Want::Top`] counts a lane's vectors (the matrices' rank is n).
#[derive(Clone, Copy, Debug)]
pub(crate) enum TopRule {
    /// The tangent rule, capped at `l_max`, decided from bounds on the rest of the spectrum.
    Tangent { l_max: Option<usize> },
    /// This many (already capped), decided where it is within the values found.
    Fixed(usize),
    /// Never decided (tests: the values alone).
    #[cfg(test)]
    Never,
}

/// Eigenvalues' absolute error bound in [`Want::Top`], in units of ε‖T‖ (the QL solver's
/// deflation threshold is one, the Householder step leaves a few).
pub(super) const TOP_ERROR: f64 = 64.0;

/// Most values a [`Want::Top`] solve finds (more are left to the full route).
pub(crate) const MAX_TOP: usize = 8;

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
            p: lanes(n),
            values: vec![0.0; n * W],
            columns: vec![0; n * W],
            ok: [false; W],
            network: sorting_network(n),
            order: lanes(n),
            td: Vec::new(),
            te: Vec::new(),
            top: Vec::new(),
            count: [0; W],
            leading: false,
            lp: Vec::new(),
            dp: Vec::new(),
            um: Vec::new(),
            dm: Vec::new(),
            sa: Vec::new(),
            nb2: Vec::new(),
            topv: Vec::new(),
            trace: Lane::splat(0.0),
            frob2: Lane::splat(0.0),
            tnorm: Lane::splat(0.0),
            partial: false,
            reduced: false,
            known: 0,
            undecided: 0,
        }
    }

    /// Matrix size n.
    pub(crate) fn n(&self) -> usize {
        self.n
    }

    /// Lane `j` takes lane `i` of `from`'s tridiagonal form (T and its reflectors, as a
    /// [`Want::Top`] solve leaves them) and its first `known` top values, or a zero T with
    /// `None`; then [`LaneEigen::keep_reduction`] before the solve.
    pub(crate) fn load_reduced_lane<const V: usize>(
        &mut self,
        j: usize,
        from: Option<(&LaneEigen<V>, usize)>,
        known: usize,
    ) {
        let n = self.n;
        self.topv
            .resize(self.topv.len().max(known), Lane::splat(0.0));
        for (t, v) in self.topv.iter_mut().take(known).enumerate() {
            v[j] = from.map_or(0.0, |(f, i)| f.topv[t][i]);
        }
        let pairs = [
            (&mut self.d, from.map(|(f, _)| &f.td)),
            (&mut self.e, from.map(|(f, _)| &f.te)),
            (&mut self.tau, from.map(|(f, _)| &f.tau)),
        ];
        for (dst, src) in pairs {
            match (src, from) {
                (Some(src), Some((_, i))) => {
                    for (d, s) in dst.iter_mut().zip(src) {
                        d[j] = s[i];
                    }
                }
                _ => dst.iter_mut().for_each(|d| d[j] = 0.0),
            }
        }
        // Reflector r: hv[r·n + r + 1 .. r·n + n] (the rest is never read).
        for r in 0..n.saturating_sub(2) {
            let span = r * n + r + 1..r * n + n;
            match from {
                Some((f, i)) => {
                    for (d, s) in self.hv[span.clone()].iter_mut().zip(&f.hv[span]) {
                        d[j] = s[i];
                    }
                }
                None => self.hv[span].iter_mut().for_each(|d| d[j] = 0.0),
            }
        }
    }

    /// The next solve starts from the tridiagonal forms already in place
    /// ([`LaneEigen::load_reduced_lane`]'s, or the last [`Want::Top`] solve's own, which
    /// leaves T untouched) and, if it is a [`Want::Top`], from the first `known` top values
    /// found there: the same steps after the reduction and those values, so each lane gets
    /// the bits a solve from its matrix gives.
    pub(crate) fn keep_reduction(&mut self, known: usize) {
        self.reduced = true;
        self.known = known;
    }

    /// After a [`Want::Top`] solve: lane j's values were found but did not decide its count.
    pub(crate) fn undecided(&self, j: usize) -> bool {
        self.undecided >> j & 1 == 1
    }

    /// Householder, QL, the per-lane sort and the wanted vectors with the instructions of `s`.
    #[inline(always)]
    fn run<S: Simd<W>>(&mut self, s: S, want: Want<'_>) {
        if !std::mem::take(&mut self.reduced) {
            self.tridiagonalize(s);
        }
        self.partial = false;
        match want {
            Want::All => {
                self.leading = false;
                self.form_q(s);
                let failed = self.ql::<S, true>(s);
                self.sort(s, failed);
            }
            Want::Leading(count) => {
                self.leading = true;
                self.td.clone_from(&self.d);
                self.te.clone_from(&self.e);
                let failed = self.ql::<S, false>(s);
                self.sort(s, failed);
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
            Want::Top(k, rule) => {
                self.leading = true;
                self.partial = true;
                self.td.clone_from(&self.d);
                self.te.clone_from(&self.e);
                let n = self.n;
                let k = k.clamp(1, MAX_TOP).min(n);
                let failed = self.top_values(s, k);
                let decision = self.top_counts(s, k, rule);
                self.undecided = !failed & !decision.decided;
                for j in 0..W {
                    let solved = (!failed & decision.decided) >> j & 1 == 1;
                    self.ok[j] = solved;
                    self.count[j] = 0;
                    if !solved {
                        continue;
                    }
                    // The values past the ones found: the bound on the next (the gap test).
                    let vals = &mut self.values[j * n..(j + 1) * n];
                    for (v, t) in vals.iter_mut().zip(&self.topv[..k]) {
                        *v = t[j];
                    }
                    vals[k..].fill(decision.next[j]);
                    self.count[j] = (decision.count[j] as usize).min(k);
                }
                self.leading_vectors(s);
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
    /// [`Want::Leading`]: the count lane j's vectors were computed for (the l rule's
    /// answer, so the caller need not run it again); `None` when every vector is there.
    fn count(&self, j: usize) -> Option<usize>;
    /// Only the first few values are eigenvalues ([`Want::Top`]; at least `count(j)` of
    /// them): the rest bound the next one from above.
    fn partial(&self) -> bool;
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

    fn count(&self, j: usize) -> Option<usize> {
        self.leading.then_some(self.count[j])
    }

    fn partial(&self) -> bool {
        self.partial
    }
}
