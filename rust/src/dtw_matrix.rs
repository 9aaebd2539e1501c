//! The |A| × |B| matrix of DTW distances: [`LANES`] pairs at a time in SIMD lanes, groups of
//! pairs on threads, interruptible between groups.
//!
//! Each lane warps its own pair with the row recurrence; the lanes share the loop over rows
//! and columns, so one vector instruction advances [`LANES`] independent cells and the chain
//! along a row (left neighbour → min → add) has [`LANES`] / 8 vectors in flight. Pairs of a
//! group are padded to the group's largest lengths: a lane's distance is read at its own
//! corner (n, m) when its last row is done, which cells beyond its table never reach. Series
//! are taken in order of length, so a group's lengths differ little.
//!
//! Per cell the formula is the single-pair DP's (cost + min(diag, up, left), no fused
//! multiply-add): every entry equals [`crate::dtw::dtw`] of its pair bit for bit, on every
//! instruction-set path.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use crate::dtw_metric::Metric;
use crate::error::{ensure_finite, Error, Result};
use crate::interrupt::Checker;

/// Pairs per group: four AVX-512 registers (eight AVX2 ones), enough independent chains
/// along a row to hide the min + add latency.
pub(crate) const LANES: usize = 32;

/// Matrices of fewer cells than this (summed over pairs) run on one thread.
const THREAD_CELLS: u128 = 4_000_000;

/// A lane's values: one per pair of the group.
type Lanes = [f64; LANES];

/// Checks every series of `seqs` (named `name[i]` in messages): non-empty and finite.
fn check_series(seqs: &[&[f64]], name: &str) -> Result<()> {
    for (i, s) in seqs.iter().enumerate() {
        if s.is_empty() {
            return Err(Error::invalid(format!("{name}[{i}] is empty")));
        }
        ensure_finite(s, &format!("{name}[{i}]"))?;
    }
    Ok(())
}

/// Fails if `window` is narrower than the length difference of some pair (naming the pair
/// with the largest difference).
fn check_window(a: &[&[f64]], b: &[&[f64]], names: [&str; 2], window: Option<usize>) -> Result<()> {
    let Some(w) = window else { return Ok(()) };
    let arg = |s: &[&[f64]], max: bool| {
        let it = s.iter().enumerate().map(|(i, v)| (v.len(), i));
        if max {
            it.max()
        } else {
            it.min()
        }
    };
    let (Some(amax), Some(amin), Some(bmax), Some(bmin)) =
        (arg(a, true), arg(a, false), arg(b, true), arg(b, false))
    else {
        return Ok(());
    };
    // The pair with the largest length difference.
    let ((n, i), (m, j)) = if amax.0.abs_diff(bmin.0) >= amin.0.abs_diff(bmax.0) {
        (amax, bmin)
    } else {
        (amin, bmax)
    };
    if w < n.abs_diff(m) {
        return Err(Error::invalid(format!(
            "window {w} is narrower than the length difference {} of {}[{i}] ({n} samples) \
             and {}[{j}] ({m} samples); no warping path fits",
            n.abs_diff(m),
            names[0],
            names[1]
        )));
    }
    Ok(())
}

/// The len(A) × len(B) matrix of DTW distances, row-major; `seqs_b = None` pairs A with
/// itself (each pair computed once, the diagonal 0). `threads`: `None` = every core (small
/// matrices run on one). Interruptible ([`crate::interrupt`]): Err(Interrupted) then.
pub fn dtw_matrix(
    seqs_a: &[&[f64]],
    seqs_b: Option<&[&[f64]]>,
    window: Option<usize>,
    metric: Metric,
    threads: Option<usize>,
) -> Result<Vec<f64>> {
    let symmetric = seqs_b.is_none();
    let (b, names) = match seqs_b {
        Some(b) => (b, ["A", "B"]),
        None => (seqs_a, ["A", "A"]),
    };
    check_series(seqs_a, "A")?;
    if !symmetric {
        check_series(b, "B")?;
    }
    check_window(seqs_a, b, names, window)?;
    let (na, nb) = (seqs_a.len(), b.len());
    let mut out = vec![0.0; na * nb];
    // Series in order of length: neighbouring pairs have similar shapes.
    let order = |s: &[&[f64]]| {
        let mut o: Vec<usize> = (0..s.len()).collect();
        o.sort_by_key(|&i| s[i].len());
        o
    };
    let (oa, ob) = (order(seqs_a), order(b));
    let mut pairs: Vec<(u32, u32)> = Vec::new();
    for (x, &i) in oa.iter().enumerate() {
        let cols = if symmetric { &oa[x + 1..] } else { &ob[..] };
        pairs.extend(cols.iter().map(|&j| (i as u32, j as u32)));
    }
    let cells: u128 = pairs
        .iter()
        .map(|&(i, j)| seqs_a[i as usize].len() as u128 * b[j as usize].len() as u128)
        .sum();
    let groups = pairs.len().div_ceil(LANES);
    let threads = if cells < THREAD_CELLS {
        1
    } else {
        threads
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
            .clamp(1, groups.max(1))
    };
    let next = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    // Takes groups off the shared counter until none is left or `go()` says stop; returns
    // (group, distances) for each group done.
    let work = |go: &mut dyn FnMut() -> bool| -> Vec<(usize, Lanes)> {
        let mut scratch = Scratch::default();
        let mut done = Vec::new();
        loop {
            if !go() {
                break;
            }
            let g = next.fetch_add(1, Ordering::Relaxed);
            if g >= groups {
                break;
            }
            let chunk = &pairs[g * LANES..((g + 1) * LANES).min(pairs.len())];
            let ra: Vec<&[f64]> = chunk.iter().map(|&(i, _)| seqs_a[i as usize]).collect();
            let rb: Vec<&[f64]> = chunk.iter().map(|&(_, j)| b[j as usize]).collect();
            match scratch.group(&ra, &rb, window, metric, go) {
                Some(d) => done.push((g, d)),
                None => break,
            }
        }
        done
    };
    let mut interrupt = Checker::default();
    let mut main_go = || {
        let ok = interrupt.check().is_ok();
        if !ok {
            stop.store(true, Ordering::Relaxed);
        }
        ok
    };
    let results: Vec<Vec<(usize, Lanes)>> = if threads == 1 {
        vec![work(&mut main_go)]
    } else {
        std::thread::scope(|scope| {
            let work = &work;
            let stop = &stop;
            let handles: Vec<_> = (1..threads)
                .map(|_| scope.spawn(move || work(&mut || !stop.load(Ordering::Relaxed))))
                .collect();
            // Only the calling thread sees signals: it checks, the workers follow `stop`.
            let mut all = vec![work(&mut main_go)];
            for h in handles {
                all.push(h.join().unwrap_or_default());
            }
            all
        })
    };
    if stop.load(Ordering::Relaxed) {
        return Err(Error::Interrupted);
    }
    let mut filled = 0;
    for (g, d) in results.into_iter().flatten() {
        let chunk = &pairs[g * LANES..((g + 1) * LANES).min(pairs.len())];
        for (&(i, j), &v) in chunk.iter().zip(&d) {
            let (i, j) = (i as usize, j as usize);
            out[i * nb + j] = v;
            if symmetric {
                out[j * nb + i] = v;
            }
        }
        filled += 1;
    }
    if filled != groups {
        // A worker ended early (it cannot panic on checked input; a stop is reported above).
        return Err(Error::Interrupted);
    }
    Ok(out)
}

/// Reusable buffers of one thread: the interleaved series of a group and two DP rows.
#[derive(Default)]
struct Scratch {
    al: Vec<Lanes>,
    bl: Vec<Lanes>,
    prev: Vec<Lanes>,
    cur: Vec<Lanes>,
}

impl Scratch {
    /// DTW of up to [`LANES`] pairs (`a[l]`, `b[l]`) of checked input, any lengths; `go`
    /// is asked every [`CHECK_ROWS`] rows, `None` if it said stop.
    fn group(
        &mut self,
        a: &[&[f64]],
        b: &[&[f64]],
        window: Option<usize>,
        metric: Metric,
        go: &mut dyn FnMut() -> bool,
    ) -> Option<Lanes> {
        let n = a.iter().map(|s| s.len()).max().unwrap_or(0);
        let m = b.iter().map(|s| s.len()).max().unwrap_or(0);
        let fill = |dst: &mut Vec<Lanes>, src: &[&[f64]], len: usize| {
            dst.clear();
            dst.resize(len, [0.0; LANES]);
            for (l, s) in src.iter().enumerate() {
                for (row, &v) in dst.iter_mut().zip(s.iter()) {
                    row[l] = v;
                }
            }
        };
        fill(&mut self.al, a, n);
        fill(&mut self.bl, b, m);
        self.prev.resize(m + 1, [0.0; LANES]);
        self.cur.resize(m + 1, [0.0; LANES]);
        // Lanes by their last row: each distance is read once its row is done.
        let mut ends: Vec<(usize, usize, usize)> =
            (0..a.len()).map(|l| (a[l].len(), b[l].len(), l)).collect();
        ends.sort_unstable();
        let w = window.unwrap_or(n.max(m)).min(n.max(m));
        let mut out = [0.0; LANES];
        let total = Total {
            ends: &ends,
            out: &mut out,
            go,
        };
        let done = rows(
            &self.al,
            &self.bl,
            w,
            metric,
            &mut self.prev,
            &mut self.cur,
            total,
        );
        if !done {
            return None;
        }
        if metric == Metric::Euclidean {
            out.iter_mut().for_each(|v| *v = v.sqrt());
        }
        Some(out)
    }
}

/// Rows of a group between two calls of its stop check.
const CHECK_ROWS: usize = 64;

/// Where the lanes' results go: `ends` = (n, m, lane) sorted by n, `out[lane]` = D[n][m];
/// `go` is asked every [`CHECK_ROWS`] rows.
struct Total<'a> {
    ends: &'a [(usize, usize, usize)],
    out: &'a mut Lanes,
    go: &'a mut dyn FnMut() -> bool,
}

/// The row sweep of a group with the widest vectors the CPU has; false if `t.go` said stop.
fn rows(
    al: &[Lanes],
    bl: &[Lanes],
    w: usize,
    metric: Metric,
    prev: &mut [Lanes],
    cur: &mut [Lanes],
    t: Total<'_>,
) -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        if crate::cpu::avx512() {
            // SAFETY: the CPU has AVX-512F (`cpu::avx512` implies it).
            return unsafe { rows_avx512(al, bl, w, metric, prev, cur, t) };
        }
        if crate::cpu::avx2() {
            // SAFETY: the CPU has AVX2 (`cpu::avx2` implies it).
            return unsafe { rows_avx2(al, bl, w, metric, prev, cur, t) };
        }
    }
    rows_portable(al, bl, w, metric, prev, cur, t)
}

/// [`rows_portable`] compiled for AVX-512F (the same operations per cell: the same bits).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn rows_avx512(
    al: &[Lanes],
    bl: &[Lanes],
    w: usize,
    metric: Metric,
    prev: &mut [Lanes],
    cur: &mut [Lanes],
    t: Total<'_>,
) -> bool {
    rows_portable(al, bl, w, metric, prev, cur, t)
}

/// [`rows_portable`] compiled for AVX2 (the same operations per cell: the same bits).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn rows_avx2(
    al: &[Lanes],
    bl: &[Lanes],
    w: usize,
    metric: Metric,
    prev: &mut [Lanes],
    cur: &mut [Lanes],
    t: Total<'_>,
) -> bool {
    rows_portable(al, bl, w, metric, prev, cur, t)
}

#[inline(always)]
fn rows_portable(
    al: &[Lanes],
    bl: &[Lanes],
    w: usize,
    metric: Metric,
    prev: &mut [Lanes],
    cur: &mut [Lanes],
    t: Total<'_>,
) -> bool {
    match metric {
        Metric::Euclidean => sweep::<true>(al, bl, w, prev, cur, t),
        Metric::Abs => sweep::<false>(al, bl, w, prev, cur, t),
    }
}

/// `x < y ? x : y` lane by lane (no NaN can occur: costs are finite or +∞).
#[inline(always)]
fn min(x: &Lanes, y: &Lanes) -> Lanes {
    let mut o = [0.0; LANES];
    for l in 0..LANES {
        o[l] = if x[l] < y[l] { x[l] } else { y[l] };
    }
    o
}

/// Rows 1..=n of the band |i − j| ≤ w over columns 1..=m (n = `al.len()`, m = `bl.len()`),
/// D[0][0] = 0 and +∞ on the rest of row and column 0.
#[inline(always)]
fn sweep<'a, const EUCLID: bool>(
    al: &[Lanes],
    bl: &[Lanes],
    w: usize,
    mut prev: &'a mut [Lanes],
    mut cur: &'a mut [Lanes],
    t: Total<'_>,
) -> bool {
    let (n, m) = (al.len(), bl.len());
    let inf = [f64::INFINITY; LANES];
    prev[..=m].fill(inf);
    prev[0] = [0.0; LANES];
    let mut next_end = 0;
    for i in 1..=n {
        if i % CHECK_ROWS == 0 && !(t.go)() {
            return false;
        }
        let lo = 1.max(i.saturating_sub(w));
        let hi = m.min(i + w);
        let ai = al[i - 1];
        // Carried in registers: the left neighbour and the previous row's diagonal one.
        let mut left = inf;
        let mut diag = prev[lo - 1];
        cur[lo - 1] = inf;
        for j in lo..=hi {
            let up = prev[j];
            let bj = bl[j - 1];
            let best = min(&min(&diag, &up), &left);
            let mut c = [0.0; LANES];
            for l in 0..LANES {
                let d = ai[l] - bj[l];
                let cost = if EUCLID { d * d } else { d.abs() };
                c[l] = cost + best[l];
            }
            cur[j] = c;
            left = c;
            diag = up;
        }
        if hi < m {
            cur[hi + 1] = inf;
        }
        while next_end < t.ends.len() && t.ends[next_end].0 == i {
            let (_, mj, lane) = t.ends[next_end];
            t.out[lane] = cur[mj][lane];
            next_end += 1;
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dtw::dtw_rows;

    fn series(n: usize, seed: u64) -> Vec<f64> {
        let mut s = seed.wrapping_mul(0x9E3779B97F4A7C15).wrapping_add(7);
        (0..n)
            .map(|_| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((s >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 3.0
            })
            .collect()
    }

    #[test]
    fn every_entry_equals_the_pair_dp_bit_for_bit() {
        let lens_a = [1, 2, 3, 17, 64, 65, 40, 41, 39, 5, 3];
        let lens_b = [2, 1, 64, 17, 33, 65, 40, 9];
        let a: Vec<Vec<f64>> = lens_a
            .iter()
            .enumerate()
            .map(|(i, &n)| series(n, i as u64))
            .collect();
        let b: Vec<Vec<f64>> = lens_b
            .iter()
            .enumerate()
            .map(|(i, &n)| series(n, 50 + i as u64))
            .collect();
        let ra: Vec<&[f64]> = a.iter().map(|v| v.as_slice()).collect();
        let rb: Vec<&[f64]> = b.iter().map(|v| v.as_slice()).collect();
        for metric in [Metric::Euclidean, Metric::Abs] {
            for threads in [Some(1), Some(3)] {
                let got = dtw_matrix(&ra, Some(&rb), None, metric, threads).expect("valid");
                for (i, x) in ra.iter().enumerate() {
                    for (j, y) in rb.iter().enumerate() {
                        let want = dtw_rows(x, y, None, metric);
                        assert_eq!(got[i * rb.len() + j].to_bits(), want.to_bits(), "{i} {j}");
                    }
                }
                let sq = dtw_matrix(&ra, None, None, metric, threads).expect("valid");
                for (i, x) in ra.iter().enumerate() {
                    for (j, y) in ra.iter().enumerate() {
                        let want = dtw_rows(x, y, None, metric);
                        assert_eq!(sq[i * ra.len() + j].to_bits(), want.to_bits(), "{i} {j}");
                    }
                }
            }
        }
    }

    #[test]
    fn windows_and_many_groups() {
        let a: Vec<Vec<f64>> = (0..70).map(|i| series(20 + i % 7, i as u64)).collect();
        let ra: Vec<&[f64]> = a.iter().map(|v| v.as_slice()).collect();
        for w in [6, 7, 10, 100] {
            for metric in [Metric::Euclidean, Metric::Abs] {
                let got = dtw_matrix(&ra, None, Some(w), metric, Some(2)).expect("valid");
                for (i, x) in ra.iter().enumerate() {
                    for (j, y) in ra.iter().enumerate() {
                        let want = dtw_rows(x, y, Some(w), metric);
                        assert_eq!(got[i * ra.len() + j].to_bits(), want.to_bits());
                    }
                }
            }
        }
        let e = dtw_matrix(&ra, None, Some(5), Metric::Abs, None).expect_err("too narrow");
        assert!(
            e.to_string().contains("A[") && e.to_string().contains("window 5"),
            "{e}"
        );
    }

    #[test]
    fn refuses_bad_series_by_name() {
        let good = [1.0, 2.0];
        let bad = [1.0, f64::NAN];
        let e =
            dtw_matrix(&[&good], Some(&[&good, &bad]), None, Metric::Abs, None).expect_err("nan");
        assert!(e.to_string().contains("B[1]"), "{e}");
        let e = dtw_matrix(&[&good, &[]], None, None, Metric::Abs, None).expect_err("empty");
        assert!(e.to_string().contains("A[1] is empty"), "{e}");
        assert!(dtw_matrix(&[], None, None, Metric::Abs, None)
            .expect("empty")
            .is_empty());
        assert_eq!(
            dtw_matrix(&[&good], Some(&[]), None, Metric::Abs, None)
                .expect("ok")
                .len(),
            0
        );
    }
}
