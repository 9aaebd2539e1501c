//! Peaks of a change score → binary phase transitions (paper Algorithm 1, binarisation).
//!
//! The paper marks a transition where the locally normalised score equals 1, i.e. where the
//! score is the maximum of its neighbourhood. Here: `t` is a transition iff
//! `y[t] > 0`, `y[t] ≥ threshold·max(y)`, `y[t] ≥ y[s]` for `s ∈ (t, t+w]` and `y[t] > y[s]`
//! for `s ∈ [t−w, t)` (neighbourhoods clipped to the series), so a plateau counts once, at its
//! first sample. The threshold drops the small ripples that global normalisation leaves.

use crate::error::{ensure_finite, Error, Result};

/// Peak-picking parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeakParams {
    /// Half width of the neighbourhood in samples (≥ 1); pts uses the channel's n_r by default.
    pub window: usize,
    /// Minimum height relative to the series maximum, in [0, 1] (default 0.1).
    pub threshold: f64,
}

impl PeakParams {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<()> {
        if self.window < 1 {
            return Err(Error::invalid(format!(
                "the peak window must be >= 1 sample, got {}",
                self.window
            )));
        }
        if !(0.0..=1.0).contains(&self.threshold) {
            return Err(Error::invalid(format!(
                "threshold must be in [0, 1], got {}",
                self.threshold
            )));
        }
        Ok(())
    }
}

/// Sample indices of the transitions in `y`, ascending.
pub fn find_transitions(y: &[f64], params: &PeakParams) -> Result<Vec<usize>> {
    params.validate()?;
    ensure_finite(y, "the score")?;
    Ok(transitions_unchecked(y, params))
}

/// [`find_transitions`] for validated parameters and finite input.
pub(crate) fn transitions_unchecked(y: &[f64], params: &PeakParams) -> Vec<usize> {
    let n = y.len();
    let ymax = y.iter().copied().fold(0.0_f64, f64::max);
    if ymax <= 0.0 {
        return Vec::new();
    }
    let floor = params.threshold * ymax;
    let w = params.window;
    let mut out = Vec::new();
    for t in 0..n {
        let v = y[t];
        if v <= 0.0 || v < floor {
            continue;
        }
        let lo = t.saturating_sub(w);
        let hi = (t + w).min(n - 1);
        let left_ok = y[lo..t].iter().all(|&s| v > s);
        if left_ok && y[t + 1..=hi].iter().all(|&s| v >= s) {
            out.push(t);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(window: usize, threshold: f64) -> PeakParams {
        PeakParams { window, threshold }
    }

    #[test]
    fn local_maxima_above_threshold() {
        let y = [0.0, 0.2, 1.0, 0.3, 0.0, 0.05, 0.0, 0.6, 0.1];
        assert_eq!(find_transitions(&y, &p(2, 0.1)).expect("valid"), vec![2, 7]);
        assert_eq!(
            find_transitions(&y, &p(1, 0.0)).expect("valid"),
            vec![2, 5, 7]
        );
        assert_eq!(find_transitions(&y, &p(5, 0.1)).expect("valid"), vec![2]);
    }

    #[test]
    fn plateau_counts_once_at_its_first_sample() {
        let y = [0.0, 0.5, 0.5, 0.5, 0.0];
        assert_eq!(find_transitions(&y, &p(1, 0.1)).expect("valid"), vec![1]);
    }

    #[test]
    fn rejects_bad_parameters_and_zero_score_has_no_peaks() {
        assert!(find_transitions(&[0.0; 4], &p(0, 0.1)).is_err());
        assert!(find_transitions(&[0.0; 4], &p(1, 1.5)).is_err());
        assert!(find_transitions(&[f64::NAN], &p(1, 0.1)).is_err());
        assert!(find_transitions(&[0.0; 4], &p(1, 0.1))
            .expect("valid")
            .is_empty());
        assert!(find_transitions(&[], &p(1, 0.1)).expect("valid").is_empty());
    }
}
