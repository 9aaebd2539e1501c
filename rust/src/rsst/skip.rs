//! Fast mode's bounded skipping: the scores that cannot reach `tol` of the maximum are not
//! computed.
//!
//! Under the signal filter x̃(t) = x̂(t)·f(t), with f(t) = |Δμ|^e_μ·|Δs|^e_σ known from the
//! input alone and x̂(t) ∈ [0, 1]; global normalisation divides by M = max x̃. So x̃(t) ≤ f(t):
//! wherever f(t) ≤ tol·M_lo for some M_lo ≤ M, the normalised score is at most tol whatever
//! x̂(t) is, and neither of its blocks needs decomposing. M_lo comes from x̂ at the [`PROBES`]
//! t with the largest f (a cheap first pass); the scan then decomposes only the blocks that
//! the other t read.
//!
//! The result: at every t scanned, the exact mode's score bit for bit (the blocks take the
//! same route whatever their neighbours, and the maximum is among the scanned t, since
//! f(t) ≥ x̃(t) = M there); elsewhere 0, where the exact score is at most tol. A peak above
//! a threshold > tol is therefore found at the same sample as in exact mode.

use super::filter;
use super::params::{Method, NoiseFilter, Normalize, RsstParams};
use super::preliminary_where;
use crate::error::Result;

/// Largest amount by which fast mode's normalised score may differ from the exact one.
pub(crate) const FAST_TOL: f64 = 0.01;

/// How many of the largest filter factors the first pass evaluates for M_lo.
const PROBES: usize = 32;

/// True where skipping is sound: fast mode, the signal filter, global normalisation and a
/// tolerance in (0, 1).
pub(crate) fn applies(p: &RsstParams, tol: f64) -> bool {
    matches!(p.method, Method::Fast { .. })
        && p.noise_filter == NoiseFilter::Signal
        && p.normalize == Normalize::Global
        && tol > 0.0
        && tol < 1.0
}

/// x̂ (len N) at the t whose score may exceed `tol` (see the module doc), 0 elsewhere.
/// `x` must be valid input for [`super::preliminary`].
pub(crate) fn preliminary_bounded(x: &[f64], p: &RsstParams, tol: f64) -> Result<Vec<f64>> {
    let n = x.len();
    let Some((t_min, t_max)) = p.scored_range(n) else {
        return Ok(vec![0.0; n]);
    };
    // ln f(t): the filter of x̂ = 1 over the scored range.
    let mut ones = vec![0.0; n];
    ones[t_min..=t_max].fill(1.0);
    let ln_f = filter::log_filtered(&ones, x, p);
    let mut order: Vec<usize> = (t_min..=t_max)
        .filter(|&t| ln_f[t] > f64::NEG_INFINITY)
        .collect();
    if order.is_empty() {
        return Ok(vec![0.0; n]); // x̃ = 0 everywhere, as in exact mode
    }
    let probes = PROBES.min(order.len());
    order.select_nth_unstable_by(probes - 1, |&a, &b| ln_f[b].total_cmp(&ln_f[a]));
    let mut needed = vec![false; n];
    for &t in &order[..probes] {
        needed[t] = true;
    }
    let probed = preliminary_where(x, p, Some(&needed))?;
    let ln_m_lo = order[..probes]
        .iter()
        .filter(|&&t| probed[t] > 0.0)
        .map(|&t| probed[t].ln() + ln_f[t])
        .fold(f64::NEG_INFINITY, f64::max);
    // A relative margin for the rounding of ln x̂ + ln f against the filter's own ln x̃.
    let cut = ln_m_lo + tol.ln() - 1e-9 * ln_m_lo.abs().max(1.0);
    for t in t_min..=t_max {
        needed[t] = ln_f[t] > cut;
    }
    preliminary_where(x, p, Some(&needed))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rsst::{rsst, scores};

    /// Sine, a step in level and spread, then noise-like ripple: regions of large and of
    /// tiny filter factors.
    fn signal(n: usize) -> Vec<f64> {
        (0..n)
            .map(|i| {
                let t = i as f64;
                let ripple = 0.05 * ((t * 12.9898).sin() * 43758.5453).fract();
                match (i / 300) % 3 {
                    0 => (0.05 * t).sin() + ripple,
                    1 => 2.0 * (0.2 * t).sin() + 1.0 + ripple,
                    _ => 0.5 * (0.01 * t).cos() - 0.5 + ripple,
                }
            })
            .collect()
    }

    #[test]
    fn skipped_scores_are_below_tol_and_the_rest_are_exact_bit_for_bit() {
        let x = signal(3000);
        for (n_r, n_c) in [(10, 10), (30, 30), (12, 8)] {
            let exact = rsst(&x, &RsstParams::new(n_r, n_c)).expect("valid");
            let mut p = RsstParams::new(n_r, n_c);
            p.method = Method::Fast { rank: 4 };
            for tol in [0.3, 0.01, 1e-4] {
                let fast = scores(&x, &p, tol).expect("valid");
                let mut skipped = 0;
                for (t, (&e, &f)) in exact.iter().zip(&fast).enumerate() {
                    if f != e {
                        assert_eq!(f, 0.0, "{n_r}x{n_c} tol {tol} t {t}");
                        assert!(e <= tol, "{n_r}x{n_c} tol {tol} t {t}: exact {e}");
                        skipped += 1;
                    }
                }
                // The large tolerance must actually skip something on this signal.
                if tol == 0.3 {
                    assert!(skipped > 0, "{n_r}x{n_c}");
                }
            }
        }
    }

    #[test]
    fn skipping_applies_only_where_the_bound_holds() {
        let mut p = RsstParams::new(10, 10);
        assert!(!applies(&p, 0.01)); // exact mode
        p.method = Method::Fast { rank: 4 };
        assert!(applies(&p, 0.01));
        assert!(!applies(&p, 0.0) && !applies(&p, 1.0));
        p.normalize = Normalize::Local;
        assert!(!applies(&p, 0.01));
        p.normalize = Normalize::Global;
        p.noise_filter = NoiseFilter::Score;
        assert!(!applies(&p, 0.01));
    }
}
