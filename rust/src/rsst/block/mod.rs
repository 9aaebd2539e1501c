//! One Hankel block: its leading left singular vectors and singular values.
//!
//! The block `B_k` (n_r × n_c, `B_k[i][c] = x[k + c + i]`) is decomposed once, through the
//! eigendecomposition of its Gram matrix `B·Bᵀ` (λ = σ², same vectors as the thin SVD to ~1e-12;
//! signs never matter). Workspaces are allocated once per scan and reused for every block.
//!
//! Exact mode, small blocks (n_r ≤ [`SMALL_LIMIT`], every size RSST is used at): [`BATCH`]
//! Gram matrices at once through the SIMD-lane solver (lanes/; every vector up to
//! `ALL_VECTORS_LIMIT`, the l leading ones beyond), with [`SmallEigen`] for the rare block a
//! lane fails on; blocks with n_c < n_r through the smaller BᵀB ([`Lifted`]). Larger blocks, and
//! fast mode's exact start, through faer or [`SmallEigen`] one at a time. Fast mode takes the
//! exact route up to `FAST_EXACT_UP_TO`, the subspace iteration (rsst/fast.rs) above.
//! docs/speed.md has the measurements behind each choice.
//!
//! - `solver.rs`: the workspace ([`BlockSolver`]), its entry points, the rescaled retry and
//!   the one-at-a-time exact solvers;
//! - `lane_route.rs`: the exact lane route in stages, and its fallback;
//! - `waiting.rs`: the blocks waiting between the lane route's stages;
//! - `fast_mode.rs`: fast mode's subspace iteration per block;
//! - `lifted.rs`: blocks with fewer columns than rows, through BᵀB;
//! - `features.rs`: what the scan keeps of a block ([`BlockFeatures`]), read from a solved
//!   eigenproblem;
//! - `gram.rs`: the Gram matrix by the Hankel shift update.
//!
//! [`SMALL_LIMIT`]: solver::SMALL_LIMIT
//! [`SmallEigen`]: super::eigen::SmallEigen
//! [`Lifted`]: lifted::Lifted

mod fast_mode;
mod features;
mod gram;
mod lane_route;
mod lifted;
mod solver;
#[cfg(test)]
mod tests;
mod waiting;

pub(crate) use features::BlockFeatures;
pub(crate) use solver::{BlockSolver, BATCH};
