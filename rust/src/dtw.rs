//! Dynamic time warping (the TW baseline of paper eq. 10).
//!
//! Classic DTW with steps (1,0), (0,1), (1,1), an optional Sakoe–Chiba band |i − j| ≤ window,
//! and two metrics: `Abs` (Σ|a−b| along the best path) and `Euclidean`
//! (sqrt of the minimal Σ(a−b)², the value `dtaidistance.dtw.distance` returns).
//! Time O(|a|·|b|) or O(|a|·window); one pair runs along anti-diagonals
//! ([`crate::dtw_wave`]), a matrix of pairs in SIMD lanes ([`crate::dtw_matrix`]).

use crate::error::{ensure_finite, Error, Result};
use crate::interrupt::Checker;

pub use crate::dtw_matrix::dtw_matrix;

pub use crate::dtw_metric::Metric;

/// Checks a pair of series and a window for [`dtw`].
pub fn check(a: &[f64], b: &[f64], window: Option<usize>) -> Result<()> {
    if a.is_empty() || b.is_empty() {
        return Err(Error::invalid(format!(
            "dtw needs non-empty series, got lengths {} and {}",
            a.len(),
            b.len()
        )));
    }
    ensure_finite(a, "the first series")?;
    ensure_finite(b, "the second series")?;
    if let Some(w) = window {
        let diff = a.len().abs_diff(b.len());
        if w < diff {
            return Err(Error::invalid(format!(
                "window {w} is narrower than the length difference {diff}; no warping path fits"
            )));
        }
    }
    Ok(())
}

/// The DTW distance between `a` and `b`. Interruptible ([`crate::interrupt`]):
/// Err(Interrupted) then.
pub fn dtw(a: &[f64], b: &[f64], window: Option<usize>, metric: Metric) -> Result<f64> {
    check(a, b, window)?;
    let mut interrupt = Checker::default();
    let mut go = || interrupt.check().is_ok();
    crate::dtw_wave::dtw_wave(a, b, window, metric, &mut go).ok_or(Error::Interrupted)
}

/// [`dtw`] for checked input, to the end: the anti-diagonal kernel ([`crate::dtw_wave`]).
pub(crate) fn dtw_unchecked(a: &[f64], b: &[f64], window: Option<usize>, metric: Metric) -> f64 {
    let d = crate::dtw_wave::dtw_wave(a, b, window, metric, &mut || true);
    d.unwrap_or(f64::NAN) // never None: `go` never says stop
}

/// The row-major DP the faster kernels are checked against: two rows, one cell after the
/// other along each row.
#[cfg(test)]
pub(crate) fn dtw_rows(a: &[f64], b: &[f64], window: Option<usize>, metric: Metric) -> f64 {
    let (n, m) = (a.len(), b.len());
    let w = window.unwrap_or(n.max(m));
    let inf = f64::INFINITY;
    // prev[j] / cur[j]: cost of the best path to (i, j-1), with column 0 the virtual origin.
    let mut prev = vec![inf; m + 1];
    let mut cur = vec![inf; m + 1];
    prev[0] = 0.0;
    for i in 1..=n {
        let lo = i.saturating_sub(w).max(1);
        let hi = (i + w).min(m);
        cur.iter_mut().for_each(|v| *v = inf);
        let ai = a[i - 1];
        for j in lo..=hi {
            let d = ai - b[j - 1];
            let cost = match metric {
                Metric::Euclidean => d * d,
                Metric::Abs => d.abs(),
            };
            let best = prev[j - 1].min(prev[j]).min(cur[j - 1]);
            cur[j] = cost + best;
        }
        std::mem::swap(&mut prev, &mut cur);
        if i == 1 {
            // The origin only feeds row 1.
            prev[0] = inf;
        }
    }
    let total = prev[m];
    match metric {
        Metric::Euclidean => total.sqrt(),
        Metric::Abs => total,
    }
}

/// Lanes of [`dtw_lanes`]: channels warped side by side. Three AVX2 registers of f64: the
/// recurrence is latency-bound along j, so independent chains in flight are what pay.
pub(crate) const LANES: usize = 12;

#[inline(always)]
fn min_lanes(a: [f64; LANES], b: [f64; LANES]) -> [f64; LANES] {
    let mut o = [0.0; LANES];
    for l in 0..LANES {
        o[l] = if a[l] < b[l] { a[l] } else { b[l] };
    }
    o
}

/// DTW of up to [`LANES`] channel pairs of equal shapes at once: `a[l]` against `b[l]`,
/// every `a[l]` of length n and every `b[l]` of length m. The lanes run the same recurrence
/// in lock step, which the compiler turns into vector instructions; values equal [`dtw`]'s.
pub(crate) fn dtw_lanes(
    a: &[&[f64]],
    b: &[&[f64]],
    window: Option<usize>,
    metric: Metric,
) -> Vec<f64> {
    let k = a.len();
    let (n, m) = (a[0].len(), b[0].len());
    let w = window.unwrap_or(n.max(m));
    let inf = f64::INFINITY;
    let mut bl = vec![[0.0; LANES]; m];
    for j in 0..m {
        for l in 0..k {
            bl[j][l] = b[l][j];
        }
    }
    let mut prev = vec![[inf; LANES]; m + 1];
    let mut cur = vec![[inf; LANES]; m + 1];
    prev[0] = [0.0; LANES];
    for i in 1..=n {
        let mut ai = [0.0; LANES];
        for l in 0..k {
            ai[l] = a[l][i - 1];
        }
        let lo = i.saturating_sub(w).max(1);
        let hi = (i + w).min(m);
        cur.iter_mut().for_each(|v| *v = [inf; LANES]);
        for j in lo..=hi {
            let bj = bl[j - 1];
            let mut cost = [0.0; LANES];
            for l in 0..LANES {
                let d = ai[l] - bj[l];
                cost[l] = match metric {
                    Metric::Euclidean => d * d,
                    Metric::Abs => d.abs(),
                };
            }
            let best = min_lanes(min_lanes(prev[j - 1], prev[j]), cur[j - 1]);
            let mut c = [0.0; LANES];
            for l in 0..LANES {
                c[l] = cost[l] + best[l];
            }
            cur[j] = c;
        }
        std::mem::swap(&mut prev, &mut cur);
        if i == 1 {
            prev[0] = [inf; LANES];
        }
    }
    (0..k)
        .map(|l| match metric {
            Metric::Euclidean => prev[m][l].sqrt(),
            Metric::Abs => prev[m][l],
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute(a: &[f64], b: &[f64], w: Option<usize>, metric: Metric) -> f64 {
        let (n, m) = (a.len(), b.len());
        let w = w.unwrap_or(usize::MAX);
        let mut d = vec![vec![f64::INFINITY; m + 1]; n + 1];
        d[0][0] = 0.0;
        for i in 1..=n {
            for j in 1..=m {
                if i.abs_diff(j) > w {
                    continue;
                }
                let c = match metric {
                    Metric::Euclidean => (a[i - 1] - b[j - 1]).powi(2),
                    Metric::Abs => (a[i - 1] - b[j - 1]).abs(),
                };
                d[i][j] = c + d[i - 1][j - 1].min(d[i - 1][j]).min(d[i][j - 1]);
            }
        }
        match metric {
            Metric::Euclidean => d[n][m].sqrt(),
            Metric::Abs => d[n][m],
        }
    }

    #[test]
    fn equals_the_full_table() {
        let a: Vec<f64> = (0..23).map(|i| (i as f64 * 0.4).sin()).collect();
        let b: Vec<f64> = (0..31).map(|i| (i as f64 * 0.3).sin() * 1.3).collect();
        for metric in [Metric::Euclidean, Metric::Abs] {
            for w in [None, Some(8), Some(12), Some(40)] {
                let got = dtw(&a, &b, w, metric).expect("valid");
                assert!((got - brute(&a, &b, w, metric)).abs() < 1e-12);
            }
        }
        assert_eq!(dtw(&a, &a, Some(0), Metric::Abs).expect("valid"), 0.0);
        let c: Vec<f64> = a.iter().map(|v| v * 2.0 - 0.3).collect();
        for metric in [Metric::Euclidean, Metric::Abs] {
            for w in [None, Some(9)] {
                let lanes = dtw_lanes(&[&a, &c, &a], &[&b, &b, &b], w, metric);
                assert_eq!(lanes[0], dtw_rows(&a, &b, w, metric));
                assert_eq!(lanes[1], dtw_rows(&c, &b, w, metric));
                assert_eq!(lanes[1], dtw_unchecked(&c, &b, w, metric));
            }
        }
        assert!(dtw(&a, &b, Some(7), Metric::Abs).is_err());
        assert!(dtw(&[], &b, None, Metric::Abs).is_err());
    }
}
