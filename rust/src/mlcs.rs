//! Longest common subsequence of k sequences (MLCS), for sub-goals shared by many motions
//! (paper Sec. IV-2).
//!
//! Dominant-point search (Hakata & Imai; Chen et al.'s FAST-MLCS): a point is a tuple of
//! positions, one per sequence, at which a common subsequence can end; level l holds the
//! *dominant* points (those with no other point at or before them in every sequence) reachable
//! by common subsequences of length l. Each level's points extend by every symbol through
//! per-sequence successor tables; the MLCS length is the last non-empty level, and parent
//! links give one MLCS and where it lies in each sequence. Exact as long as every level holds
//! at most `max_front` points (thousands suffice for k ≈ 10 sequences of ≈ 50 symbols); past
//! that the level keeps the `max_front` points with the smallest position sums — a beam
//! search whose result is a common subsequence, possibly shorter, flagged `exact = false`.

use std::collections::HashMap;
use std::time::{Duration, Instant};

use crate::interrupt::Checker;

use crate::error::{Error, Result};

/// Largest successor table (entries) and candidate set per level the search will build.
const MAX_TABLE: usize = 50_000_000;
const MAX_CANDIDATES: usize = 20_000_000;

/// One MLCS and where its symbols lie.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Mlcs {
    /// The common subsequence.
    pub symbols: Vec<u32>,
    /// `positions[j][i]`: index in sequence i of the j-th symbol.
    pub positions: Vec<Vec<usize>>,
    /// False when a level had to be truncated (then `symbols` is common but maybe not longest).
    pub exact: bool,
}

/// Successor tables: `next[i][p * sigma + c]` = first index ≥ p of symbol c in sequence i,
/// or `len_i` (none); symbols are remapped to 0..sigma.
struct Successors {
    sigma: usize,
    next: Vec<Vec<u32>>,
    lens: Vec<usize>,
}

impl Successors {
    fn new(seqs: &[Vec<usize>], sigma: usize) -> Self {
        let next = seqs
            .iter()
            .map(|s| {
                let n = s.len();
                let mut t = vec![n as u32; (n + 1) * sigma];
                for p in (0..n).rev() {
                    let (head, tail) = t.split_at_mut((p + 1) * sigma);
                    head[p * sigma..].copy_from_slice(&tail[..sigma]);
                    head[p * sigma + s[p]] = p as u32;
                }
                t
            })
            .collect();
        Successors {
            sigma,
            next,
            lens: seqs.iter().map(|s| s.len()).collect(),
        }
    }

    /// The point after `from` (positions just past the last match, one per sequence) for
    /// symbol c, as match positions; None if some sequence has no c left.
    fn step(&self, from: &[u32], c: usize, out: &mut Vec<u32>) -> bool {
        out.clear();
        for (i, &p) in from.iter().enumerate() {
            let q = self.next[i][p as usize * self.sigma + c];
            if q as usize == self.lens[i] {
                return false;
            }
            out.push(q);
        }
        true
    }
}

/// Points (positions per sequence) with a payload each.
type Points<T> = Vec<(Vec<u32>, T)>;

/// The earliest `limit` points not dominated by another (≤ in every coordinate; duplicates
/// once), sorted by position sum, and whether more than `limit` exist. Checks for interrupts
/// every 1024 points.
fn minima<T>(
    points: Vec<(Vec<u32>, T)>,
    limit: usize,
    interrupt: &mut Checker,
) -> Result<(Points<T>, bool)> {
    let mut pts = points;
    // Sorting by sum puts every dominator before what it dominates (stable: ties keep order).
    pts.sort_by_key(|(p, _)| p.iter().map(|&v| v as u64).sum::<u64>());
    let mut keep: Vec<(Vec<u32>, T)> = Vec::with_capacity(pts.len().min(limit));
    'next: for (i, (p, parent)) in pts.into_iter().enumerate() {
        if i % 1024 == 0 {
            interrupt.check()?;
        }
        for (q, _) in &keep {
            if q.iter().zip(&p).all(|(a, b)| a <= b) {
                continue 'next;
            }
        }
        if keep.len() == limit {
            return Ok((keep, true)); // a dominant point beyond the limit: the level is cut
        }
        keep.push((p, parent));
    }
    Ok((keep, false))
}

/// Points per level once the time bound of [`mlcs_bounded`] has passed.
pub const BEAM_AFTER_DEADLINE: usize = 64;

/// The MLCS of `seqs` (at least one sequence), with at most `max_front` points per level.
pub fn mlcs(seqs: &[&[u32]], max_front: usize) -> Result<Mlcs> {
    mlcs_bounded(seqs, max_front, None)
}

/// [`mlcs`] within a time bound: once `deadline` has passed since the start, every further
/// level keeps at most [`BEAM_AFTER_DEADLINE`] points (a narrow beam search, `exact = false`),
/// so the search ends in about the time of that many levels more. Interruptible (see
/// [`crate::interrupt`]).
pub fn mlcs_bounded(seqs: &[&[u32]], max_front: usize, deadline: Option<Duration>) -> Result<Mlcs> {
    let started = Instant::now();
    let mut interrupt = Checker::default();
    if seqs.is_empty() {
        return Err(Error::invalid("mlcs needs at least one sequence"));
    }
    if max_front == 0 {
        return Err(Error::invalid("max_front must be >= 1"));
    }
    // Dense symbol ids over the union; a symbol missing from any sequence can never match.
    let mut ids: HashMap<u32, usize> = HashMap::new();
    let mut inverse = Vec::new();
    let dense: Vec<Vec<usize>> = seqs
        .iter()
        .map(|s| {
            s.iter()
                .map(|&c| {
                    *ids.entry(c).or_insert_with(|| {
                        inverse.push(c);
                        inverse.len() - 1
                    })
                })
                .collect()
        })
        .collect();
    let sigma = inverse.len().max(1);
    let table: usize = dense
        .iter()
        .map(|s| (s.len() + 1).saturating_mul(sigma))
        .sum();
    if table > MAX_TABLE || max_front.saturating_mul(sigma) > MAX_CANDIDATES {
        return Err(Error::invalid(format!(
            "mlcs of {} sequences over {sigma} symbols is too large for this search (successor \
             table {table} entries, up to {} candidates per level); lower max_front or shorten the \
             sequences",
            seqs.len(),
            max_front.saturating_mul(sigma)
        )));
    }
    let succ = Successors::new(&dense, sigma);
    let k = seqs.len();

    // All points ever kept: (match positions, symbol, parent node or usize::MAX).
    let mut nodes: Vec<(Vec<u32>, usize, usize)> = Vec::new();
    let mut exact = true;
    let mut scratch = Vec::with_capacity(k);
    let mut from = vec![0u32; k];
    // Candidates of the next level: (point, (symbol, parent)). Level 1: first occurrences.
    let mut cand: Vec<(Vec<u32>, (usize, usize))> = Vec::new();
    for c in 0..sigma {
        if succ.step(&from, c, &mut scratch) {
            cand.push((scratch.clone(), (c, usize::MAX)));
        }
    }
    let mut last_level: Vec<usize> = Vec::new();
    while !cand.is_empty() {
        let late = deadline.is_some_and(|d| started.elapsed() >= d);
        let limit = if late {
            max_front.min(BEAM_AFTER_DEADLINE)
        } else {
            max_front
        };
        // Sorted by position sum: a cut level keeps its earliest points.
        let (kept, cut) = minima(std::mem::take(&mut cand), limit, &mut interrupt)?;
        if cut {
            exact = false;
        }
        last_level.clear();
        for (p, (c, parent)) in kept {
            nodes.push((p, c, parent));
            last_level.push(nodes.len() - 1);
        }
        for &n in &last_level {
            for (f, &q) in from.iter_mut().zip(&nodes[n].0) {
                *f = q + 1;
            }
            for c in 0..sigma {
                if succ.step(&from, c, &mut scratch) {
                    cand.push((scratch.clone(), (c, n)));
                }
            }
        }
    }
    let Some(&end) = last_level.first() else {
        return Ok(Mlcs {
            symbols: Vec::new(),
            positions: Vec::new(),
            exact,
        });
    };
    let mut symbols = Vec::new();
    let mut positions = Vec::new();
    let mut n = end;
    loop {
        let (p, c, par) = &nodes[n];
        symbols.push(inverse[*c]);
        positions.push(p.iter().map(|&v| v as usize).collect());
        if *par == usize::MAX {
            break;
        }
        n = *par;
    }
    symbols.reverse();
    positions.reverse();
    Ok(Mlcs {
        symbols,
        positions,
        exact,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Longest subsequence of the shortest sequence that is common to all (2^n search).
    fn brute(seqs: &[&[u32]]) -> usize {
        let short = seqs.iter().min_by_key(|s| s.len()).expect("non-empty");
        let n = short.len();
        let is_sub = |sub: &[u32], s: &[u32]| {
            let mut it = s.iter();
            sub.iter().all(|c| it.any(|d| d == c))
        };
        let mut best = 0;
        for mask in 0u32..(1 << n) {
            let sub: Vec<u32> = (0..n)
                .filter(|i| mask >> i & 1 == 1)
                .map(|i| short[i])
                .collect();
            if sub.len() > best && seqs.iter().all(|s| is_sub(&sub, s)) {
                best = sub.len();
            }
        }
        best
    }

    fn lcg(seed: &mut u64) -> u64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        *seed >> 33
    }

    fn check(m: &Mlcs, seqs: &[&[u32]]) {
        for (j, &c) in m.symbols.iter().enumerate() {
            for (i, s) in seqs.iter().enumerate() {
                assert_eq!(s[m.positions[j][i]], c);
                if j > 0 {
                    assert!(m.positions[j][i] > m.positions[j - 1][i]);
                }
            }
        }
    }

    #[test]
    fn equals_brute_force_on_small_inputs() {
        let mut seed = 3u64;
        for trial in 0..60 {
            let k = 2 + trial % 5;
            let alpha = 2 + (trial % 4) as u64;
            let seqs: Vec<Vec<u32>> = (0..k)
                .map(|_| {
                    let n = 4 + (lcg(&mut seed) % 9) as usize;
                    (0..n).map(|_| (lcg(&mut seed) % alpha) as u32).collect()
                })
                .collect();
            let refs: Vec<&[u32]> = seqs.iter().map(|s| s.as_slice()).collect();
            let m = mlcs(&refs, 100_000).expect("valid");
            assert!(m.exact);
            assert_eq!(m.symbols.len(), brute(&refs), "{seqs:?}");
            check(&m, &refs);
        }
    }

    #[test]
    fn two_sequences_agree_with_lcs_and_beam_is_common() {
        let a = [0u32, 1, 1, 0, 2, 1, 0, 2, 2, 1];
        let b = [1u32, 0, 0, 1, 2, 2, 0, 1];
        let m = mlcs(&[&a, &b], 1000).expect("valid");
        assert_eq!(m.symbols.len(), crate::lcs::lcs_len(&a, &b));
        let narrow = mlcs(&[&a, &b, &a], 1).expect("valid");
        assert!(narrow.symbols.len() <= m.symbols.len());
        check(&narrow, &[&a, &b, &a]);
        assert!(mlcs(&[], 10).is_err());
        assert!(mlcs(&[&a], 0).is_err());
        assert_eq!(
            mlcs(&[&a, &[]], 10).expect("valid").symbols,
            Vec::<u32>::new()
        );
        assert_eq!(mlcs(&[&a], 10).expect("valid").symbols, a.to_vec());
    }
}
