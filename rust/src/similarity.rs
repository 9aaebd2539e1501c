//! The ED and TW sub-goal indices of paper eqs. (9) and (10), over all channels.

use crate::dtw::{self, Metric};
use crate::error::{ensure_finite, Error, Result};

fn check_channels(reference: &[&[f64]], current: &[&[f64]]) -> Result<()> {
    if reference.is_empty() {
        return Err(Error::invalid("at least one channel is needed"));
    }
    if reference.len() != current.len() {
        return Err(Error::invalid(format!(
            "reference has {} channels, current has {}; they must match",
            reference.len(),
            current.len()
        )));
    }
    Ok(())
}

/// Σ_channels ‖cur_i[..T] − ref_i[..T]‖₂ over the common span T = min lengths (eq. 9's sum).
pub fn euclidean_sum(reference: &[&[f64]], current: &[&[f64]]) -> Result<f64> {
    check_channels(reference, current)?;
    let mut total = 0.0;
    for (i, (r, c)) in reference.iter().zip(current).enumerate() {
        if r.is_empty() || c.is_empty() {
            return Err(Error::invalid(format!("channel {i} is empty")));
        }
        ensure_finite(r, &format!("reference channel {i}"))?;
        ensure_finite(c, &format!("current channel {i}"))?;
        let t = r.len().min(c.len());
        total += r[..t]
            .iter()
            .zip(&c[..t])
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>()
            .sqrt();
    }
    Ok(total)
}

/// Σ_channels DTW(cur_i, ref_i) (eq. 10's sum).
pub fn dtw_sum(
    reference: &[&[f64]],
    current: &[&[f64]],
    window: Option<usize>,
    metric: Metric,
) -> Result<f64> {
    check_channels(reference, current)?;
    for (i, (r, c)) in reference.iter().zip(current).enumerate() {
        dtw::check(c, r, window).map_err(|e| Error::invalid(format!("channel {i}: {e}")))?;
    }
    // Channels of one recording share their lengths: warp them LANES at a time.
    let same = current.iter().all(|c| c.len() == current[0].len())
        && reference.iter().all(|r| r.len() == reference[0].len());
    if !same {
        return Ok(reference
            .iter()
            .zip(current)
            .map(|(r, c)| dtw::dtw_unchecked(c, r, window, metric))
            .sum());
    }
    let mut total = 0.0;
    for (cs, rs) in current.chunks(dtw::LANES).zip(reference.chunks(dtw::LANES)) {
        total += dtw::dtw_lanes(cs, rs, window, metric).iter().sum::<f64>();
    }
    Ok(total)
}

/// `1 / (1 + c·distance)`: eqs. (9) and (10) from a summed distance; `c` must be ≥ 0.
pub fn index_from_distance(distance: f64, c: f64) -> Result<f64> {
    if !(c.is_finite() && c >= 0.0) {
        return Err(Error::invalid(format!(
            "the scale constant must be finite and >= 0, got {c}"
        )));
    }
    Ok(1.0 / (1.0 + c * distance))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn euclidean_uses_the_common_span() {
        let r: Vec<f64> = vec![0.0, 0.0, 0.0, 9.0];
        let c: Vec<f64> = vec![3.0, 4.0, 0.0];
        let d = euclidean_sum(&[&r], &[&c]).expect("valid");
        assert!((d - 5.0).abs() < 1e-12);
        assert!((index_from_distance(d, 0.2).expect("valid") - 0.5).abs() < 1e-12);
        assert!(euclidean_sum(&[&r], &[]).is_err());
        assert!(index_from_distance(1.0, -1.0).is_err());
    }
}
