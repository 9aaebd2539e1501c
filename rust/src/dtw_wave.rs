//! DTW of one pair along anti-diagonals: the cells of a diagonal i + j = k depend only on the
//! two diagonals before it, so a whole diagonal is one vector loop (8 cells per AVX-512
//! instruction) instead of a row whose cells wait on each other.
//!
//! Each cell keeps the row recurrence's formula, cost + min(diag, up, left), with cost
//! (a − b)² or |a − b| and no fused multiply-add; min and a single add are exact, so the value
//! equals the row-major DP's bit for bit on every instruction-set path.
//!
//! Three diagonal buffers indexed by the row i (0..=n+1) rotate. A diagonal's cells form one
//! run [lo, hi] of rows (the band |i − j| ≤ w and the table's edges); the run moves by at most
//! one row per diagonal, so writing +∞ just outside it is all the border a later diagonal
//! reads. No buffer needs clearing, which keeps a small call free of setup.

use crate::dtw_metric::Metric;

/// Row counts (of the shorter series) up to this run on stack buffers, no allocation.
const STACK_ROWS: usize = 256;
/// Column counts (of the longer series) up to this run on a stack copy, no allocation.
const STACK_COLS: usize = 1024;

/// Diagonals between two calls of the stop check of [`dtw_wave`].
const CHECK_EVERY: usize = 256;

/// The DTW distance of checked input (non-empty, finite, window ≥ |len a − len b|); equals
/// the row-major DP bit for bit. `go` is asked every [`CHECK_EVERY`] diagonals (tables of
/// more than a stack's worth of cells only); `None` if it said stop.
pub(crate) fn dtw_wave(
    a: &[f64],
    b: &[f64],
    window: Option<usize>,
    metric: Metric,
    go: &mut dyn FnMut() -> bool,
) -> Option<f64> {
    // Diagonals are indexed by the shorter series (smaller buffers); DTW is symmetric bit for
    // bit ((x − y)² = (y − x)², and the three neighbours swap roles).
    let (a, b) = if a.len() <= b.len() { (a, b) } else { (b, a) };
    let (n, m) = (a.len(), b.len());
    let total = if n < STACK_ROWS && m <= STACK_COLS {
        let mut diag = [0.0f64; 3 * (STACK_ROWS + 1)];
        let mut rev = [0.0f64; STACK_COLS];
        let (diag, rev) = (&mut diag[..3 * (n + 2)], &mut rev[..m]);
        run(a, b, window, metric, diag, rev, &mut || true)
    } else {
        let mut diag = vec![0.0f64; 3 * (n + 2)];
        let mut rev = vec![0.0f64; m];
        run(a, b, window, metric, &mut diag, &mut rev, go)
    }?;
    Some(match metric {
        Metric::Euclidean => total.sqrt(),
        Metric::Abs => total,
    })
}

/// The path cost D[n][m] (before the square root), on scratch `diag` (3·(n + 2) values, any
/// content) and `rev` (m values, any content), with the widest vectors the CPU has; `None`
/// if `go` said stop.
fn run(
    a: &[f64],
    b: &[f64],
    window: Option<usize>,
    metric: Metric,
    diag: &mut [f64],
    rev: &mut [f64],
    go: &mut dyn FnMut() -> bool,
) -> Option<f64> {
    #[cfg(target_arch = "x86_64")]
    {
        if crate::cpu::avx512() {
            // SAFETY: the CPU has AVX-512F (`cpu::avx512` implies it).
            return unsafe { run_avx512(a, b, window, metric, diag, rev, go) };
        }
        if crate::cpu::avx2() {
            // SAFETY: the CPU has AVX2 (`cpu::avx2` implies it).
            return unsafe { run_avx2(a, b, window, metric, diag, rev, go) };
        }
    }
    run_portable(a, b, window, metric, diag, rev, go)
}

/// [`run_portable`] compiled for AVX-512F (the same operations per cell: the same bits).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn run_avx512(
    a: &[f64],
    b: &[f64],
    window: Option<usize>,
    metric: Metric,
    diag: &mut [f64],
    rev: &mut [f64],
    go: &mut dyn FnMut() -> bool,
) -> Option<f64> {
    run_portable(a, b, window, metric, diag, rev, go)
}

/// [`run_portable`] compiled for AVX2 (the same operations per cell: the same bits).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn run_avx2(
    a: &[f64],
    b: &[f64],
    window: Option<usize>,
    metric: Metric,
    diag: &mut [f64],
    rev: &mut [f64],
    go: &mut dyn FnMut() -> bool,
) -> Option<f64> {
    run_portable(a, b, window, metric, diag, rev, go)
}

/// `x < y ? x : y`: one `minpd` (no NaN can occur: costs are finite or +∞, never ∞ − ∞).
#[inline(always)]
fn min(x: f64, y: f64) -> f64 {
    if x < y {
        x
    } else {
        y
    }
}

/// One diagonal: `out[t] = cost(a[t], b[t]) + min(dg[t], up[t], lf[t])`.
#[inline(always)]
fn cells<const EUCLID: bool>(
    out: &mut [f64],
    av: &[f64],
    bv: &[f64],
    dg: &[f64],
    up: &[f64],
    lf: &[f64],
) {
    let len = out.len();
    let (av, bv, dg, up, lf) = (&av[..len], &bv[..len], &dg[..len], &up[..len], &lf[..len]);
    for t in 0..len {
        let d = av[t] - bv[t];
        let cost = if EUCLID { d * d } else { d.abs() };
        out[t] = cost + min(min(dg[t], up[t]), lf[t]);
    }
}

#[inline(always)]
fn run_portable(
    a: &[f64],
    b: &[f64],
    window: Option<usize>,
    metric: Metric,
    diag: &mut [f64],
    rev: &mut [f64],
    go: &mut dyn FnMut() -> bool,
) -> Option<f64> {
    match metric {
        Metric::Euclidean => sweep::<true>(a, b, window, diag, rev, go),
        Metric::Abs => sweep::<false>(a, b, window, diag, rev, go),
    }
}

/// The anti-diagonal sweep: D on diagonal k at row i is `buf[k % 3][i]`, the cell (i, k − i)
/// of the (n + 1) × (m + 1) table with origin D[0][0] = 0 and +∞ on the rest of row and
/// column 0. Requires n ≤ m, n ≥ 1.
#[inline(always)]
fn sweep<const EUCLID: bool>(
    a: &[f64],
    b: &[f64],
    window: Option<usize>,
    diag: &mut [f64],
    rev: &mut [f64],
    go: &mut dyn FnMut() -> bool,
) -> Option<f64> {
    let (n, m) = (a.len(), b.len());
    let w = window.unwrap_or(m).min(m);
    let inf = f64::INFINITY;
    // b reversed: on diagonal k, row i meets column j = k − i, i.e. b[k − i − 1] = rev[m − k + i],
    // contiguous and increasing in i.
    for (r, v) in rev.iter_mut().zip(b.iter().rev()) {
        *r = *v;
    }
    let stride = n + 2;
    let (d0, rest) = diag.split_at_mut(stride);
    let (d1, d2) = rest.split_at_mut(stride);
    let mut bufs = [d0, d1, &mut d2[..stride]];
    // Diagonal 0: the origin; diagonal 1: (0, 1) and (1, 0), both outside the table's cells.
    bufs[0][0] = 0.0;
    bufs[0][1] = inf;
    bufs[1][0] = inf;
    bufs[1][1] = inf;
    bufs[1][2] = inf;
    for k in 2..=n + m {
        if k % CHECK_EVERY == 0 && !go() {
            return None;
        }
        // Rows of diagonal k: 1 ≤ i ≤ n, 1 ≤ k − i ≤ m, |2i − k| ≤ w.
        let lo = 1
            .max(k.saturating_sub(m))
            .max(k.saturating_sub(w).div_ceil(2));
        let hi = n.min(k - 1).min((k + w) / 2);
        let [p2, p1, cur] = rotate(&mut bufs, k);
        if lo <= hi {
            let r0 = m + lo - k;
            cells::<EUCLID>(
                &mut cur[lo..=hi],
                &a[lo - 1..hi],
                &rev[r0..=r0 + hi - lo],
                &p2[lo - 1..hi],
                &p1[lo - 1..hi],
                &p1[lo..=hi],
            );
        }
        // The border later diagonals read: +∞ next to the run (an empty run, lo = hi + 1,
        // gets both of its neighbours).
        cur[lo - 1] = inf;
        if hi + 1 < stride {
            cur[hi + 1] = inf;
        }
    }
    Some(bufs[(n + m) % 3][n])
}

/// The buffers of diagonals k − 2, k − 1 and k (this one to be written).
#[inline(always)]
fn rotate<'a>(bufs: &'a mut [&mut [f64]; 3], k: usize) -> [&'a mut [f64]; 3] {
    let [x, y, z] = bufs;
    match k % 3 {
        0 => [&mut **y, &mut **z, &mut **x],
        1 => [&mut **z, &mut **x, &mut **y],
        _ => [&mut **x, &mut **y, &mut **z],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dtw::dtw_rows;

    fn series(n: usize, seed: u64) -> Vec<f64> {
        let mut s = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (0..n)
            .map(|_| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((s >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 4.0
            })
            .collect()
    }

    #[test]
    fn equals_the_row_recurrence_bit_for_bit() {
        let lens = [1, 2, 3, 5, 17, 64, 65, 240, 320];
        for (x, &n) in lens.iter().enumerate() {
            for (y, &m) in lens.iter().enumerate() {
                let (a, b) = (series(n, x as u64), series(m, 100 + y as u64));
                let d = n.abs_diff(m);
                for metric in [Metric::Euclidean, Metric::Abs] {
                    for w in [None, Some(d), Some(d + 1), Some(d + 7), Some(n.max(m) + 3)] {
                        let want = dtw_rows(&a, &b, w, metric);
                        let got = |x: &[f64], y: &[f64]| {
                            dtw_wave(x, y, w, metric, &mut || true).expect("not stopped")
                        };
                        assert_eq!(got(&a, &b).to_bits(), want.to_bits());
                        assert_eq!(got(&b, &a).to_bits(), want.to_bits());
                    }
                }
            }
        }
    }

    #[test]
    fn never_reads_a_cell_it_did_not_write() {
        // Scratch full of NaN: a stray read would turn the result into NaN or change it.
        for (n, m, w) in [
            (1, 1, None),
            (7, 9, Some(2)),
            (30, 30, Some(0)),
            (40, 90, Some(55)),
        ] {
            let (a, b) = (series(n, 1), series(m, 2));
            for metric in [Metric::Euclidean, Metric::Abs] {
                let mut diag = vec![f64::NAN; 3 * (n + 2)];
                let mut rev = vec![f64::NAN; m];
                let got = run_portable(&a, &b, w, metric, &mut diag, &mut rev, &mut || true)
                    .expect("not stopped");
                let want = dtw_rows(&a, &b, w, metric);
                let got = if metric == Metric::Euclidean {
                    got.sqrt()
                } else {
                    got
                };
                assert_eq!(got.to_bits(), want.to_bits(), "{n}x{m} {w:?}");
            }
        }
    }

    #[test]
    fn a_stop_ends_a_long_sweep() {
        let (a, b) = (series(600, 1), series(700, 2));
        let mut asked = 0;
        let mut go = || {
            asked += 1;
            asked < 3
        };
        assert_eq!(dtw_wave(&a, &b, None, Metric::Abs, &mut go), None);
        assert_eq!(asked, 3);
    }
}
