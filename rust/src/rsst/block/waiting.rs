//! The queues of the staged lane route: blocks waiting, with their tridiagonal forms, for
//! lanes of their own at a later stage (`lane_route.rs`).

use super::super::lanes::{LaneEigen, LANES};

/// Blocks waiting in the lanes of a workspace for a later stage of the lane route.
pub(super) struct Waiting {
    pub(super) ws: Box<LaneEigen<LANES>>,
    /// Lane r holds block `blocks[r]` (an offset into the batch's outputs).
    pub(super) blocks: [usize; LANES],
    pub(super) len: usize,
}

impl Waiting {
    pub(super) fn new(n: usize) -> Self {
        Waiting {
            ws: Box::new(LaneEigen::new(n)),
            blocks: [0; LANES],
            len: 0,
        }
    }

    /// Queues lane `i` of `from` (block `j`) with its tridiagonal form and its first `known`
    /// top values; true when full.
    pub(super) fn push<const V: usize>(
        &mut self,
        from: &LaneEigen<V>,
        i: usize,
        j: usize,
        known: usize,
    ) -> bool {
        self.ws.load_reduced_lane(self.len, Some((from, i)), known);
        self.blocks[self.len] = j;
        self.len += 1;
        self.len == LANES
    }
}
