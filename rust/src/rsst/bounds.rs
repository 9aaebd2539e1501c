//! What the top of a spectrum decides about the l rule. From the few largest Gram eigenvalues
//! and the whole spectrum's Σλ (the trace) and Σλ² (the squared Frobenius norm), the tail's
//! Σσ is bounded (Hölder below, Cauchy–Schwarz above), and so is the mean σ that the
//! tangent rule compares with; where every spectrum within the bounds gives one l, that is
//! the rule's answer without the rest of the spectrum. Fast mode certifies its Ritz values
//! this way; the exact lane route (`lanes::Want::Top`) its few largest eigenvalues.

use super::params::LRule;

/// The tangent rule's comparison slack (rsst.md: σ_k ≥ mean σ·(1 − 1e-12)).
pub(crate) const TANGENT_SLACK: f64 = 1e-12;

/// Relative room the exact route keeps between a known σ and the tangent threshold: within
/// it, solvers that agree to rounding (and the numpy reference) could answer differently,
/// so the block is left to the full spectrum.
pub(crate) const DECISION_MARGIN: f64 = 1e-9;

/// Bounds on Σ√λ over m tail eigenvalues with Σλ = `s1`, Σλ² = `s2`, each in [0, `cap`]:
/// at least s1^{3/2}/s2^{1/2} (Hölder: Σλ ≤ (Σ√λ)^{2/3}(Σλ²)^{1/3}) and s1/√cap (√λ ≥ λ/√cap),
/// at most √(m·s1) (Cauchy–Schwarz) and m·√cap.
pub(crate) fn tail_sigma_bounds(s1: f64, s2: f64, cap: f64, m: usize) -> (f64, f64) {
    if s1 <= 0.0 {
        return (0.0, 0.0);
    }
    let m = m as f64;
    let hi = (m * s1).sqrt().min(m * cap.sqrt());
    let mut lo = 0.0_f64;
    if s2 > 0.0 {
        lo = lo.max(s1 * (s1 / s2).sqrt());
    }
    if cap > 0.0 {
        lo = lo.max(s1 / cap.sqrt());
    }
    (lo.min(hi), hi)
}

/// The l of `rule` when the top singular values `sigma` (all but a tail below the last one)
/// are known and Σσ over all `rank` lies in [total_lo, total_hi]; `None` if that range allows
/// two answers. Matches [`super::l_rule::choose_l`] on the full spectrum.
pub(crate) fn decided_l(
    rule: LRule,
    sigma: &[f64],
    total_lo: f64,
    total_hi: f64,
    rank: usize,
) -> Option<usize> {
    let q = sigma.len();
    let last = sigma[q - 1];
    match rule {
        LRule::Fixed(l) => Some(l.min(rank)),
        LRule::Tangent => {
            // l = #{σ_k ≥ mean·(1 − slack)}; the tail (≤ the last Ritz σ) must not count.
            let count = |mean: f64| {
                let thr = mean * (1.0 - TANGENT_SLACK);
                sigma.iter().take_while(|&&s| s >= thr).count()
            };
            let (few, many) = (count(total_hi / rank as f64), count(total_lo / rank as f64));
            if few == q {
                return Some(q); // every known σ counts: beyond the basis
            }
            (few == many && last < total_lo / rank as f64 * (1.0 - TANGENT_SLACK)).then_some(few)
        }
        LRule::Energy => {
            // The first k with cumsum(σ)/Σσ > 0.95, for both ends of Σσ.
            let first = |total: f64| {
                let mut acc = 0.0;
                sigma.iter().position(|s| {
                    acc += s;
                    acc / total > 0.95
                })
            };
            let (a, b) = (first(total_lo)?, first(total_hi)?);
            (a == b).then_some(a + 1)
        }
        LRule::Gap => {
            // Drops inside the tail, and from the last known σ into it, are at most `last`.
            let l = super::l_rule::choose_l(sigma, LRule::Gap, None);
            let drop = if l < q { sigma[l - 1] - sigma[l] } else { 0.0 };
            (l < q && drop > last).then_some(l)
        }
    }
}

/// (The reference for `lanes/decide.rs`, which decides all lanes at once the same way.)
#[cfg(test)]
/// The tangent rule's l (then capped by `l_max`) for a Gram matrix of `rank` eigenvalues whose
/// largest are `top` (descending, each within `err` of the truth) and whose trace and Σλ² are
/// `trace` and `frob2` (the sums of the top's and the tail's, each within `err`·`rank` and
/// `err`·`rank`·`top[0]`·2): `Some(l)` when every spectrum consistent with them gives l ≤
/// `top.len()`, with [`DECISION_MARGIN`] to spare; `None` otherwise.
pub(crate) fn tangent_l_from_top(
    top: &[f64],
    trace: f64,
    frob2: f64,
    rank: usize,
    l_max: Option<usize>,
    err: f64,
) -> Option<usize> {
    let q = top.len();
    if q == 0 || q > rank || q > 64 || err.is_nan() || err < 0.0 {
        return None;
    }
    // Each known σ between √(λ − err) and √(λ + err).
    let (mut lo_s, mut hi_s) = ([0.0; 64], [0.0; 64]);
    let (mut sum1, mut sum2, mut top_lo, mut top_hi) = (0.0, 0.0, 0.0, 0.0);
    for (i, &v) in top.iter().enumerate() {
        sum1 += v;
        sum2 += v * v;
        lo_s[i] = (v - err).max(0.0).sqrt();
        hi_s[i] = (v + err).max(0.0).sqrt();
        top_lo += lo_s[i];
        top_hi += hi_s[i];
    }
    // The tail's Σλ and Σλ², widened by their rounding (each term and the trace carry `err`).
    let e1 = (rank + q) as f64 * err;
    let e2 = 2.0 * e1 * (top[0].abs() + err);
    let (s1, s2) = (trace - sum1, frob2 - sum2);
    let (s1_lo, s1_hi) = ((s1 - e1).max(0.0), (s1 + e1).max(0.0));
    let s2_hi = (s2 + e2).max(0.0);
    // Every tail eigenvalue is at most the last known one, the tail's sum and √(Σλ²).
    let cap = (top[q - 1] + err).min(s1_hi).min(s2_hi.sqrt()).max(0.0);
    let root_cap = cap.sqrt();
    let m = rank - q;
    // tail_sigma_bounds(s1_lo, s2_hi, cap, m).0 and (s1_hi, ·, cap, m).1, sharing √cap.
    let (tail_lo, tail_hi) = if m == 0 {
        (0.0, 0.0)
    } else {
        let mf = m as f64;
        let hi = if s1_hi > 0.0 {
            (mf * s1_hi).sqrt().min(mf * root_cap)
        } else {
            0.0
        };
        let mut lo = 0.0_f64;
        if s1_lo > 0.0 {
            if s2_hi > 0.0 {
                lo = lo.max(s1_lo * (s1_lo / s2_hi).sqrt());
            }
            if cap > 0.0 {
                lo = lo.max(s1_lo / root_cap);
            }
        }
        (lo.min(hi), hi)
    };
    let r = rank as f64;
    let low = (top_lo + tail_lo) / r * (1.0 - TANGENT_SLACK) * (1.0 - DECISION_MARGIN);
    let high = (top_hi + tail_hi) / r * (1.0 - TANGENT_SLACK) * (1.0 + DECISION_MARGIN);
    // Known σ: surely counted (≥ the highest threshold) or surely not (< the lowest).
    let mut l = 0;
    for i in 0..q {
        if lo_s[i] >= high {
            l += 1;
        } else if hi_s[i] < low {
            break;
        } else {
            return None;
        }
    }
    // If every known σ counts, the tail (each σ ≤ √cap) must surely not.
    let tail_out = root_cap < low; // false for NaN too
    if l == q && m > 0 && !tail_out {
        return match l_max {
            Some(c) if c.max(1) <= q => Some(c.max(1)),
            _ => None,
        };
    }
    let l = l.clamp(1, rank);
    Some(l_max.map_or(l, |c| l.min(c).max(1)))
}

#[cfg(test)]
mod tests {
    use super::super::l_rule::choose_l;
    use super::*;

    #[test]
    fn tail_bounds_hold_and_are_tight_for_a_flat_tail() {
        // Flat: every bound equals m·√λ.
        let (lo, hi) = tail_sigma_bounds(4.0 * 0.25, 4.0 * 0.0625, 0.25, 4);
        assert!((lo - 2.0).abs() < 1e-12 && (hi - 2.0).abs() < 1e-12);
        // Graded tails: the true Σ√λ lies between the bounds.
        for tail in [
            [0.5, 0.2, 0.05, 0.01],
            [0.3, 0.3, 0.0, 0.0],
            [0.4, 0.1, 0.1, 0.1],
        ] {
            let s1: f64 = tail.iter().sum();
            let s2: f64 = tail.iter().map(|v| v * v).sum();
            let truth: f64 = tail.iter().map(|v| v.sqrt()).sum();
            let (lo, hi) = tail_sigma_bounds(s1, s2, 0.5, 4);
            assert!(
                lo <= truth + 1e-12 && truth <= hi + 1e-12,
                "{tail:?}: {lo} {truth} {hi}"
            );
        }
    }

    #[test]
    fn decided_l_matches_choose_l_when_the_tail_is_known() {
        let full = [8.0, 3.0, 0.2, 0.1, 0.1, 0.1];
        let total: f64 = full.iter().sum();
        for rule in [LRule::Tangent, LRule::Energy, LRule::Gap, LRule::Fixed(2)] {
            let want = super::super::l_rule::choose_l(&full, rule, None);
            let got = decided_l(rule, &full[..3], total, total, full.len());
            assert_eq!(got, Some(want), "{rule:?}");
        }
    }

    #[test]
    fn tangent_from_the_top_matches_the_full_spectrum_or_declines() {
        // (spectrum, how many are known); the full-spectrum answer must come back or None.
        let spectra: [&[f64]; 5] = [
            &[9.0, 4.0, 0.04, 0.04, 0.01, 0.01],
            &[9.0, 8.9, 0.5, 0.4, 0.3, 0.2],
            &[1.0, 0.9, 0.8, 0.7, 0.6, 0.5],
            &[4.0, 0.0, 0.0, 0.0],
            &[5.0, 1.0, 1.0, 0.9, 0.01, 0.0],
        ];
        let mut decided = 0;
        for lam in spectra {
            let trace: f64 = lam.iter().sum();
            let frob2: f64 = lam.iter().map(|v| v * v).sum();
            let sigma: Vec<f64> = lam.iter().map(|v| v.sqrt()).collect();
            for q in 1..=lam.len() {
                for l_max in [None, Some(1), Some(2)] {
                    let want = choose_l(&sigma, LRule::Tangent, l_max);
                    let got = tangent_l_from_top(&lam[..q], trace, frob2, lam.len(), l_max, 1e-15);
                    if let Some(l) = got {
                        decided += 1;
                        assert_eq!(l, want, "{lam:?} q={q} l_max={l_max:?}");
                        assert!(l <= q);
                    }
                }
            }
        }
        assert!(decided > 20, "{decided}");
        // A spectrum with one dominant value is decided from its top one alone.
        let lam = [9.0, 0.01, 0.01, 0.01];
        assert_eq!(
            tangent_l_from_top(&lam[..1], 9.03, 81.0003, 4, None, 1e-15),
            Some(1)
        );
        // σ at the mean (1, 1, 1, 1): too close to call, never guessed.
        assert_eq!(
            tangent_l_from_top(&[1.0, 1.0], 4.0, 4.0, 4, None, 1e-15),
            None
        );
    }
}
