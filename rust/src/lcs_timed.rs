//! Time-aware LCS: symbols match only when they are equal and close in (normalised) time.
//!
//! For PTSs `a`, `b` with event times `ta`, `tb` (each normalised to its motion's duration, so
//! in [0, 1]), `|LCS_τ(a, b)|` is the longest common subsequence where `a[i]` may pair with
//! `b[j]` only if `a[i] == b[j]` and `|ta[i] − tb[j]| ≤ τ`. The order of the events still
//! matters, as in the paper's LCS; τ = ∞ gives the plain LCS. O(|a|·|b|) time, O(|b|) memory.

use crate::error::{Error, Result};

/// `|LCS_τ(a, b)|`; `ta`, `tb` as long as `a`, `b`; `tol` ≥ 0 (may be infinite), not NaN.
pub fn lcs_len_timed(a: &[u32], ta: &[f64], b: &[u32], tb: &[f64], tol: f64) -> Result<usize> {
    if a.len() != ta.len() || b.len() != tb.len() {
        return Err(Error::invalid(format!(
            "each sequence needs one time per symbol: got {} symbols with {} times and {} with {}",
            a.len(),
            ta.len(),
            b.len(),
            tb.len()
        )));
    }
    if tol.is_nan() || tol < 0.0 {
        return Err(Error::invalid(format!(
            "the time tolerance must be >= 0, got {tol}"
        )));
    }
    if ta.iter().chain(tb).any(|t| t.is_nan()) {
        return Err(Error::invalid("event times must not be NaN"));
    }
    Ok(lcs_len_timed_unchecked(a, ta, b, tb, tol))
}

/// [`lcs_len_timed`] for checked input.
pub(crate) fn lcs_len_timed_unchecked(
    a: &[u32],
    ta: &[f64],
    b: &[u32],
    tb: &[f64],
    tol: f64,
) -> usize {
    let m = b.len();
    let mut prev = vec![0u32; m + 1];
    let mut cur = vec![0u32; m + 1];
    for i in 0..a.len() {
        let (ai, ti) = (a[i], ta[i]);
        for j in 0..m {
            cur[j + 1] = if b[j] == ai && (ti - tb[j]).abs() <= tol {
                prev[j] + 1
            } else {
                prev[j + 1].max(cur[j])
            };
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[m] as usize
}

/// `|LCS_τ|` of every pair of `seqs_a` × `seqs_b` (row-major, len(a)·len(b)).
pub fn lcs_timed_matrix(
    seqs_a: &[(&[u32], &[f64])],
    seqs_b: &[(&[u32], &[f64])],
    tol: f64,
) -> Result<Vec<usize>> {
    let mut out = Vec::with_capacity(seqs_a.len() * seqs_b.len());
    for (a, ta) in seqs_a {
        for (b, tb) in seqs_b {
            out.push(lcs_len_timed(a, ta, b, tb, tol)?);
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn infinite_tolerance_is_the_plain_lcs_and_tolerance_restricts_it() {
        let a = [0u32, 1, 1, 0];
        let b = [1u32, 0, 0, 1];
        let ta = [0.1, 0.2, 0.3, 0.4];
        let tb = [0.1, 0.2, 0.3, 0.9];
        assert_eq!(
            lcs_len_timed(&a, &ta, &b, &tb, f64::INFINITY).expect("ok"),
            2
        );
        // 1@0.2 ~ 1@0.1 and 0@0.4 ~ 0@0.3 (within 0.15); the last 1@0.9 is too late for any.
        assert_eq!(lcs_len_timed(&a, &ta, &b, &tb, 0.15).expect("ok"), 2);
        assert_eq!(
            lcs_len_timed(&a[..3], &ta[..3], &b, &tb, 0.15).expect("ok"),
            1
        );
        assert_eq!(lcs_len_timed(&a, &ta, &b, &tb, 0.0).expect("ok"), 0);
        assert!(lcs_len_timed(&a, &ta[..3], &b, &tb, 0.1).is_err());
        assert!(lcs_len_timed(&a, &ta, &b, &tb, -1.0).is_err());
        assert_eq!(lcs_len_timed(&[], &[], &b, &tb, 0.5).expect("ok"), 0);
    }
}
