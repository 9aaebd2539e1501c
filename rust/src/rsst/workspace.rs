//! Scan workspaces kept per thread between calls. A learning loop encodes thousands of short
//! episodes; allocating a block solver and a ring of block features for every channel of
//! every episode cost about a quarter of an 11-channel, 240-sample episode (malloc and free
//! were 27 % of its profile). Each thread keeps a few solvers (by block shape) and one ring;
//! a reused solver is reset to the state of a fresh one, so results do not depend on what the
//! thread computed before.

use std::cell::RefCell;

use super::block::{BlockFeatures, BlockSolver};
use super::params::RsstParams;

/// Solvers kept per thread (the most recently used).
const SOLVERS_KEPT: usize = 8;

/// Gram sizes above this are not kept (their lane workspaces run to megabytes).
const KEPT_UP_TO: usize = 32;

/// Ring slots' vectors kept per thread, in f64 (4 MiB).
const RING_KEPT_F64: usize = 1 << 19;

#[derive(Default)]
struct Kept {
    solvers: Vec<((usize, usize), BlockSolver)>,
    ring: Vec<BlockFeatures>,
}

thread_local! {
    static KEPT: RefCell<Kept> = RefCell::new(Kept::default());
}

/// A solver for `p`'s blocks: one this thread kept, reset, or a new one.
pub(crate) fn take_solver(p: &RsstParams) -> BlockSolver {
    let key = (p.n_r, p.n_c);
    let kept = KEPT.with(|k| {
        let mut k = k.borrow_mut();
        let at = k.solvers.iter().position(|(s, _)| *s == key)?;
        Some(k.solvers.remove(at).1)
    });
    match kept {
        Some(mut solver) => {
            solver.reset();
            solver
        }
        None => BlockSolver::for_params(p),
    }
}

/// Hands `solver` (made by [`take_solver`] for `p`) back for the thread's next scan.
pub(crate) fn keep_solver(p: &RsstParams, solver: BlockSolver) {
    if p.n_r.min(p.n_c) > KEPT_UP_TO {
        return;
    }
    KEPT.with(|k| {
        let mut k = k.borrow_mut();
        k.solvers.insert(0, ((p.n_r, p.n_c), solver));
        k.solvers.truncate(SOLVERS_KEPT);
    });
}

/// A ring of `len` block-feature slots (their vectors' storage reused from earlier scans).
pub(crate) fn take_ring(len: usize) -> Vec<BlockFeatures> {
    let mut ring = KEPT.with(|k| std::mem::take(&mut k.borrow_mut().ring));
    ring.resize_with(len, BlockFeatures::default);
    ring
}

/// Hands a ring back (kept unless its vectors hold more than [`RING_KEPT_F64`] values).
pub(crate) fn keep_ring(ring: Vec<BlockFeatures>) {
    let held: usize = ring
        .iter()
        .map(|f| f.u.capacity() + f.sigma.capacity())
        .sum();
    if held <= RING_KEPT_F64 {
        KEPT.with(|k| k.borrow_mut().ring = ring);
    }
}
