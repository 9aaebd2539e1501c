//! The |A| × |B| matrix of LCS lengths: up to [`LANES`] rows of A at a time through one
//! interleaved bit-parallel table ([`MultiWord`]), rows on threads, interruptible between
//! column chunks.

use std::sync::atomic::{AtomicBool, Ordering};

use crate::error::{Error, Result};
use crate::interrupt::Checker;
use crate::lcs::{as_bytes, lcs_many_into};

/// Sequences of A whose match masks share one table in [`MultiWord`]: the bit-parallel
/// update then runs on LANES independent words at once (plain `[u64; LANES]` arithmetic that
/// the compiler turns into SIMD), one table load per symbol of B for all of them.
pub(crate) const LANES: usize = 16;

/// Largest symbol bound [`MultiWord`] tabulates (its table has this many rows of LANES words).
const MULTI_ALPHABET: usize = 1024;

/// Match masks of up to [`LANES`] sequences of at most 64 symbols, interleaved:
/// `table[c][l]` is bit i set iff `a_l[i] == c`. Row `rows` stays zero: every symbol of B at
/// or beyond it (absent from all of A's lanes) maps there.
pub(crate) struct MultiWord {
    rows: usize,
    table: Vec<[u64; LANES]>,
    valid: [u64; LANES],
    used: usize,
}

impl MultiWord {
    pub(crate) fn new(seqs: &[&[u32]]) -> Option<Self> {
        if seqs.len() > LANES || seqs.iter().any(|s| s.len() > 64) {
            return None;
        }
        let max = seqs.iter().flat_map(|s| s.iter()).copied().max();
        let rows = match max {
            Some(m) if (m as usize) < MULTI_ALPHABET => m as usize + 1,
            Some(_) => return None,
            None => 0,
        };
        let mut table = vec![[0u64; LANES]; rows + 1];
        let mut valid = [0u64; LANES];
        for (l, a) in seqs.iter().enumerate() {
            for (i, &c) in a.iter().enumerate() {
                table[c as usize][l] |= 1u64 << i;
            }
            valid[l] = if a.len() == 64 {
                !0
            } else {
                (1u64 << a.len()) - 1
            };
        }
        Some(MultiWord {
            rows,
            table,
            valid,
            used: seqs.len(),
        })
    }

    /// |LCS(a_l, b)| for every lane l.
    #[inline(always)]
    fn lcs<S: Copy + Into<u32>>(&self, b: &[S]) -> [u32; LANES] {
        let mut v = [!0u64; LANES];
        for &c in b {
            let idx = (c.into() as usize).min(self.rows);
            let m = &self.table[idx];
            for l in 0..LANES {
                let u = v[l] & m[l];
                v[l] = v[l].wrapping_add(u) | (v[l] & !m[l]);
            }
        }
        let mut out = [0u32; LANES];
        for l in 0..LANES {
            out[l] = (!v[l] & self.valid[l]).count_ones();
        }
        out
    }

    /// Fills `block` (`used` rows of `nb` = `seqs_b.len()` entries) with the lengths against B,
    /// with the widest vectors the CPU has: the LANES words are one AVX-512 register or two
    /// AVX2 ones (the portable build has SSE2's two words per register).
    pub(crate) fn fill<S: Copy + Into<u32>>(&self, seqs_b: &[&[S]], block: &mut [usize]) {
        #[cfg(target_arch = "x86_64")]
        {
            if crate::cpu::avx512() {
                // SAFETY: the CPU has AVX-512F (`cpu::avx512` implies it).
                return unsafe { self.fill_avx512(seqs_b, block) };
            }
            if crate::cpu::avx2() {
                // SAFETY: the CPU has AVX2 (`cpu::avx2` implies it).
                return unsafe { self.fill_avx2(seqs_b, block) };
            }
        }
        self.fill_portable(seqs_b, block)
    }

    /// [`MultiWord::fill_portable`] compiled for AVX-512F (integer ops: same results).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    fn fill_avx512<S: Copy + Into<u32>>(&self, seqs_b: &[&[S]], block: &mut [usize]) {
        self.fill_portable(seqs_b, block)
    }

    /// [`MultiWord::fill_portable`] compiled for AVX2 (integer ops: same results).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn fill_avx2<S: Copy + Into<u32>>(&self, seqs_b: &[&[S]], block: &mut [usize]) {
        self.fill_portable(seqs_b, block)
    }

    #[inline(always)]
    pub(crate) fn fill_portable<S: Copy + Into<u32>>(&self, seqs_b: &[&[S]], block: &mut [usize]) {
        let nb = seqs_b.len();
        for (j, b) in seqs_b.iter().enumerate() {
            let v = self.lcs(b);
            for l in 0..self.used {
                block[l * nb + j] = v[l] as usize;
            }
        }
    }
}

/// Columns of B per step of [`lcs_matrix`] between interrupt checks.
const COLUMNS: usize = 512;

/// The |A| × |B| matrix of LCS lengths, row-major, computed on up to `threads` threads
/// (`None`: every available core; small matrices run on one). Interruptible
/// ([`crate::interrupt`]): Err(Interrupted) then.
pub fn lcs_matrix(
    seqs_a: &[&[u32]],
    seqs_b: &[&[u32]],
    threads: Option<usize>,
) -> Result<Vec<usize>> {
    let (na, nb) = (seqs_a.len(), seqs_b.len());
    let mut out = vec![0usize; na * nb];
    if nb == 0 {
        return Ok(out);
    }
    // Threads only pay beyond ~10k pairs (spawning costs tens of µs); asking the OS for the
    // core count only when the caller did not say.
    let threads = if na * nb < 10_000 {
        1
    } else {
        threads
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
            .clamp(1, na.div_ceil(LANES))
    };
    // PTS codes are small channel indices: byte copies of B, made once, quarter the traffic.
    let bytes_b = as_bytes(seqs_b);
    let byte_refs: Option<Vec<&[u8]>> = bytes_b
        .as_ref()
        .map(|bb| bb.iter().map(|v| v.as_slice()).collect());
    // LANES rows of A at a time through one interleaved table; rows it cannot hold (over 64
    // symbols, huge symbols) one by one.
    // Columns of B in chunks of COLUMNS, `go()` asked between them, so that an interrupt is
    // seen within one chunk's work however wide B is. Returns false if `go()` said stop.
    let group = |rows_a: &[&[u32]], block: &mut [usize], go: &mut dyn FnMut() -> bool| -> bool {
        let mw = MultiWord::new(rows_a);
        let mut tmp = Vec::new();
        for c0 in (0..nb).step_by(COLUMNS) {
            if c0 > 0 && !go() {
                return false;
            }
            let c1 = (c0 + COLUMNS).min(nb);
            match &mw {
                Some(mw) => {
                    tmp.clear();
                    tmp.resize(rows_a.len() * (c1 - c0), 0);
                    match &byte_refs {
                        Some(bb) => mw.fill(&bb[c0..c1], &mut tmp),
                        None => mw.fill(&seqs_b[c0..c1], &mut tmp),
                    }
                    for (r, row) in tmp.chunks(c1 - c0).enumerate() {
                        block[r * nb + c0..r * nb + c1].copy_from_slice(row);
                    }
                }
                None => {
                    for (r, a) in rows_a.iter().enumerate() {
                        lcs_many_into(a, &seqs_b[c0..c1], &mut block[r * nb + c0..r * nb + c1]);
                    }
                }
            }
        }
        true
    };
    let mut interrupt = Checker::default();
    if threads == 1 {
        let mut stopped = false;
        let mut go = || {
            stopped = interrupt.check().is_err();
            !stopped
        };
        for (rows_a, block) in seqs_a.chunks(LANES).zip(out.chunks_mut(LANES * nb)) {
            if !go() || !group(rows_a, block, &mut go) {
                return Err(Error::Interrupted);
            }
        }
        return Ok(out);
    }
    let rows_per = na.div_ceil(threads).div_ceil(LANES) * LANES;
    let group = &group;
    // The calling thread takes the first share and checks for interrupts between its groups
    // (only it sees signals); the workers stop at their next group once it raises `stop`.
    let stop = AtomicBool::new(false);
    let stop = &stop;
    let mut shares = seqs_a.chunks(rows_per).zip(out.chunks_mut(rows_per * nb));
    let first = shares.next();
    let interrupted = std::thread::scope(|scope| {
        for (rows_a, block) in shares {
            scope.spawn(move || {
                let mut go = || !stop.load(Ordering::Relaxed);
                for (ra, bl) in rows_a.chunks(LANES).zip(block.chunks_mut(LANES * nb)) {
                    if !go() || !group(ra, bl, &mut go) {
                        return;
                    }
                }
            });
        }
        if let Some((rows_a, block)) = first {
            let mut go = || {
                let ok = interrupt.check().is_ok();
                if !ok {
                    stop.store(true, Ordering::Relaxed);
                }
                ok
            };
            for (ra, bl) in rows_a.chunks(LANES).zip(block.chunks_mut(LANES * nb)) {
                if !go() || !group(ra, bl, &mut go) {
                    return true;
                }
            }
        }
        false
    });
    if interrupted {
        return Err(Error::Interrupted);
    }
    Ok(out)
}
