//! The |A| × |B| matrix of LCS lengths.
//!
//! Every sequence is first recoded over the alphabet of A (code 0: a symbol absent from A),
//! in bytes when A has fewer than 256 symbols, so the match tables are small and B is read
//! once per group at a quarter of the width. Rows of A are sorted by length and grouped:
//! up to [`MW_LANES`] rows of at most 64 symbols share one interleaved table
//! ([`MultiWord`]), longer rows go [`LANES`] at a time through the multi-word lanes kernel
//! ([`Lanes`]). Groups are spread over threads by their work; the computation is
//! interruptible between column chunks.

use std::sync::atomic::{AtomicBool, Ordering};

use crate::error::{Error, Result};
use crate::interrupt::Checker;
use crate::lcs_blocks::{Pattern, Symbol, SymbolMap};
use crate::lcs_lanes::{Lanes, LANES};

/// Sequences of A whose match masks share one table in [`MultiWord`]: the bit-parallel
/// update then runs on MW_LANES independent words at once (plain `[u64; MW_LANES]`
/// arithmetic that the compiler turns into SIMD), one table load per symbol of B for all.
pub(crate) const MW_LANES: usize = 16;

/// Largest code bound the interleaved tables take (rows of the [`MultiWord`] and [`Lanes`]
/// tables); beyond it rows go one by one through a [`Pattern`].
const MULTI_ALPHABET: usize = 1024;

/// Match masks of up to [`MW_LANES`] sequences of at most 64 symbols, interleaved:
/// `table[c][l]` is bit i set iff `a_l[i] == c`. Row `rows` stays zero: every code of B at
/// or beyond it (absent from all of A's lanes) maps there.
pub(crate) struct MultiWord {
    /// Codes below this have rows of their own.
    rows: usize,
    /// rows + 1 interleaved masks.
    table: Vec<[u64; MW_LANES]>,
    /// Bits that belong to each lane's sequence.
    valid: [u64; MW_LANES],
    /// Lanes in use.
    used: usize,
}

impl MultiWord {
    /// The table of `seqs` (codes below `rows`), or `None` if they do not fit.
    pub(crate) fn new<S: Symbol>(seqs: &[&[S]], rows: usize) -> Option<Self> {
        if seqs.len() > MW_LANES || seqs.iter().any(|s| s.len() > 64) || rows > MULTI_ALPHABET {
            return None;
        }
        let mut table = vec![[0u64; MW_LANES]; rows + 1];
        let mut valid = [0u64; MW_LANES];
        for (l, a) in seqs.iter().enumerate() {
            for (i, &c) in a.iter().enumerate() {
                let c: u32 = c.into();
                if c as usize >= rows {
                    return None;
                }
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
    fn lcs<S: Symbol>(&self, b: &[S]) -> [u32; MW_LANES] {
        let mut v = [!0u64; MW_LANES];
        for &c in b {
            let idx = (c.into() as usize).min(self.rows);
            let m = &self.table[idx];
            for l in 0..MW_LANES {
                let u = v[l] & m[l];
                v[l] = v[l].wrapping_add(u) | (v[l] & !m[l]);
            }
        }
        let mut out = [0u32; MW_LANES];
        for l in 0..MW_LANES {
            out[l] = (!v[l] & self.valid[l]).count_ones();
        }
        out
    }

    /// Writes |LCS(a_l, seqs_b[j])| to `outs[l][c0 + j]`, with the widest vectors the CPU has:
    /// the MW_LANES words are two AVX-512 registers or four AVX2 ones (the portable build has
    /// SSE2's two words per register).
    pub(crate) fn fill<S: Symbol>(&self, seqs_b: &[&[S]], c0: usize, outs: &mut [&mut [usize]]) {
        #[cfg(target_arch = "x86_64")]
        {
            if crate::cpu::avx512() {
                // SAFETY: the CPU has AVX-512F (`cpu::avx512` implies it).
                return unsafe { self.fill_avx512(seqs_b, c0, outs) };
            }
            if crate::cpu::avx2() {
                // SAFETY: the CPU has AVX2 (`cpu::avx2` implies it).
                return unsafe { self.fill_avx2(seqs_b, c0, outs) };
            }
        }
        self.fill_portable(seqs_b, c0, outs)
    }

    /// [`MultiWord::fill_portable`] compiled for AVX-512F (integer ops: same results).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    fn fill_avx512<S: Symbol>(&self, seqs_b: &[&[S]], c0: usize, outs: &mut [&mut [usize]]) {
        self.fill_portable(seqs_b, c0, outs)
    }

    /// [`MultiWord::fill_portable`] compiled for AVX2 (integer ops: same results).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn fill_avx2<S: Symbol>(&self, seqs_b: &[&[S]], c0: usize, outs: &mut [&mut [usize]]) {
        self.fill_portable(seqs_b, c0, outs)
    }

    /// The plain-Rust fill.
    #[inline(always)]
    pub(crate) fn fill_portable<S: Symbol>(
        &self,
        seqs_b: &[&[S]],
        c0: usize,
        outs: &mut [&mut [usize]],
    ) {
        for (j, b) in seqs_b.iter().enumerate() {
            let v = self.lcs(b);
            for (l, row) in outs.iter_mut().take(self.used).enumerate() {
                row[c0 + j] = v[l] as usize;
            }
        }
    }
}

/// A code type of the recoded sequences.
trait Code: Symbol {
    /// The code `c` (below the type's bound by construction).
    fn from_code(c: u32) -> Self;
}

impl Code for u8 {
    #[inline(always)]
    fn from_code(c: u32) -> Self {
        c as u8
    }
}

impl Code for u32 {
    #[inline(always)]
    fn from_code(c: u32) -> Self {
        c
    }
}

/// Symbols of A → codes 1..=σ (0: absent from A).
enum CodeMap {
    /// A direct table over 0..=max(A) (max below 2¹⁶).
    Dense(Vec<u32>),
    /// A hash map, for larger symbols.
    Hash(SymbolMap),
}

impl CodeMap {
    /// The codes of A's symbols, and σ.
    fn of<S: Symbol>(seqs_a: &[&[S]]) -> (Self, u32) {
        let max = seqs_a
            .iter()
            .flat_map(|s| s.iter())
            .fold(0u32, |m, &c| m.max(c.into()));
        let mut sigma = 0u32;
        if max < 1 << 16 {
            let mut d = vec![0u32; max as usize + 1];
            for &c in seqs_a.iter().flat_map(|s| s.iter()) {
                let e = &mut d[c.into() as usize];
                if *e == 0 {
                    sigma += 1;
                    *e = sigma;
                }
            }
            (CodeMap::Dense(d), sigma)
        } else {
            let mut h = SymbolMap::default();
            h.reset(seqs_a.iter().map(|s| s.len()).sum());
            for &c in seqs_a.iter().flat_map(|s| s.iter()) {
                h.get_or_insert(c.into(), &mut sigma);
            }
            (CodeMap::Hash(h), sigma)
        }
    }

    /// The sequences recoded, end to end, with their end offsets.
    fn encode<S: Symbol, T: Code>(&self, seqs: &[&[S]]) -> (Vec<T>, Vec<usize>) {
        let mut flat = Vec::with_capacity(seqs.iter().map(|s| s.len()).sum());
        let mut ends = Vec::with_capacity(seqs.len());
        for s in seqs {
            match self {
                CodeMap::Dense(d) => flat.extend(
                    s.iter()
                        .map(|&c| T::from_code(d.get(c.into() as usize).copied().unwrap_or(0))),
                ),
                CodeMap::Hash(h) => flat.extend(s.iter().map(|&c| T::from_code(h.get(c.into())))),
            }
            ends.push(flat.len());
        }
        (flat, ends)
    }
}

/// Slices of `flat` ending at `ends`.
fn slices<'a, T>(flat: &'a [T], ends: &[usize]) -> Vec<&'a [T]> {
    let mut start = 0;
    ends.iter()
        .map(|&e| {
            let s = &flat[start..e];
            start = e;
            s
        })
        .collect()
}

/// Work (see [`coded_matrix`]) below which a matrix runs on one thread: about 0.3 ms.
const SERIAL_UNITS: usize = 1 << 20;

/// Columns of B per step between interrupt checks.
const COLUMNS: usize = 512;

/// The |A| × |B| matrix of LCS lengths, row-major, computed on up to `threads` threads
/// (`None`: every available core; matrices under 10,000 pairs or about 0.3 ms of work run
/// on one). Interruptible
/// ([`crate::interrupt`]): Err(Interrupted) then.
pub fn lcs_matrix(
    seqs_a: &[&[u32]],
    seqs_b: &[&[u32]],
    threads: Option<usize>,
) -> Result<Vec<usize>> {
    matrix(seqs_a, seqs_b, threads)
}

/// [`lcs_matrix`] of byte sequences (ASCII text, small codes).
pub fn lcs_matrix_bytes(
    seqs_a: &[&[u8]],
    seqs_b: &[&[u8]],
    threads: Option<usize>,
) -> Result<Vec<usize>> {
    matrix(seqs_a, seqs_b, threads)
}

/// Recodes over A's alphabet (bytes where σ < 256), then [`coded_matrix`].
fn matrix<S: Symbol>(
    seqs_a: &[&[S]],
    seqs_b: &[&[S]],
    threads: Option<usize>,
) -> Result<Vec<usize>> {
    if seqs_a.is_empty() || seqs_b.is_empty() {
        return Ok(vec![0; seqs_a.len() * seqs_b.len()]);
    }
    let (map, sigma) = CodeMap::of(seqs_a);
    let rows = sigma as usize + 1;
    if sigma < 256 {
        let (fa, ea) = map.encode::<S, u8>(seqs_a);
        let (fb, eb) = map.encode::<S, u8>(seqs_b);
        coded_matrix(&slices(&fa, &ea), &slices(&fb, &eb), rows, threads)
    } else {
        let (fa, ea) = map.encode::<S, u32>(seqs_a);
        let (fb, eb) = map.encode::<S, u32>(seqs_b);
        coded_matrix(&slices(&fa, &ea), &slices(&fb, &eb), rows, threads)
    }
}

/// Rows of A computed together, and their rows of the output.
struct Group<'o> {
    /// Indices into A.
    rows: Vec<usize>,
    /// The output row of each.
    outs: Vec<&'o mut [usize]>,
    /// Relative work per column of B.
    cost: usize,
}

/// The kernel one group runs.
enum Kernel {
    /// Up to 16 rows of at most 64 symbols.
    One(MultiWord),
    /// Up to 8 longer rows.
    Lanes(Lanes),
    /// One row at a time (alphabets beyond [`MULTI_ALPHABET`]).
    Rows(Vec<Pattern>),
}

/// Computes one group against every column of B, asking `go()` between column chunks;
/// false if it said stop.
fn run_group<T: Code>(
    g: &mut Group<'_>,
    seqs_a: &[&[T]],
    seqs_b: &[&[T]],
    rows: usize,
    go: &mut dyn FnMut() -> bool,
) -> bool {
    let a: Vec<&[T]> = g.rows.iter().map(|&i| seqs_a[i]).collect();
    let kernel = match MultiWord::new(&a, rows) {
        Some(mw) => Kernel::One(mw),
        None => match (rows <= MULTI_ALPHABET)
            .then(|| Lanes::new(&a, rows))
            .flatten()
        {
            Some(l) => Kernel::Lanes(l),
            None => Kernel::Rows(
                a.iter()
                    .map(|s| Pattern::new(&s.iter().map(|&c| c.into()).collect::<Vec<u32>>()))
                    .collect(),
            ),
        },
    };
    let nb = seqs_b.len();
    let (mut v, mut slots) = (Vec::new(), Vec::new());
    for c0 in (0..nb).step_by(COLUMNS) {
        if c0 > 0 && !go() {
            return false;
        }
        let cols = &seqs_b[c0..(c0 + COLUMNS).min(nb)];
        match &kernel {
            Kernel::One(mw) => mw.fill(cols, c0, &mut g.outs),
            Kernel::Lanes(l) => l.fill(cols, c0, &mut g.outs),
            Kernel::Rows(ps) => {
                for (p, row) in ps.iter().zip(g.outs.iter_mut()) {
                    for (j, b) in cols.iter().enumerate() {
                        row[c0 + j] = p.lcs(b, &mut v, &mut slots);
                    }
                }
            }
        }
    }
    true
}

/// The matrix of recoded sequences (codes below `rows`).
fn coded_matrix<T: Code>(
    seqs_a: &[&[T]],
    seqs_b: &[&[T]],
    rows: usize,
    threads: Option<usize>,
) -> Result<Vec<usize>> {
    let (na, nb) = (seqs_a.len(), seqs_b.len());
    let mut out = vec![0usize; na * nb];
    let words = |i: usize| seqs_a[i].len().div_ceil(64).max(1);
    // Rows of equal word counts together, so that a group's rows cost alike.
    let mut order: Vec<usize> = (0..na).collect();
    order.sort_by_key(|&i| words(i));
    let mut row_outs: Vec<Option<&mut [usize]>> = out.chunks_mut(nb).map(Some).collect();
    let mut groups = Vec::new();
    let mut k = 0;
    while k < na {
        let w = words(order[k]);
        let cap = if w == 1 { MW_LANES } else { LANES };
        let mut end = (k + cap).min(na);
        if w == 1 {
            end = k + order[k..end].iter().take_while(|&&i| words(i) == 1).count();
        }
        let rows_g: Vec<usize> = order[k..end].to_vec();
        let outs = rows_g.iter().filter_map(|&i| row_outs[i].take()).collect();
        let cost = if w == 1 { 2 } else { words(order[end - 1]) };
        groups.push(Group {
            rows: rows_g,
            outs,
            cost,
        });
        k = end;
    }
    // Threads only pay for a few hundred µs of work (spawning and joining costs tens of µs,
    // far more on a loaded machine); asking the OS for the core count only when the caller
    // did not say.
    // Work units: per group its cost per symbol of B, times all of B (≈ 0.3 ns each).
    let b_len: usize = seqs_b.iter().map(|b| b.len()).sum();
    let units: usize = groups.iter().map(|g| g.cost).sum::<usize>() * b_len;
    let threads = if na * nb < 10_000 || units < SERIAL_UNITS {
        1
    } else {
        threads
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
            .clamp(1, groups.len())
    };
    let mut interrupt = Checker::default();
    if threads == 1 {
        let mut stopped = false;
        let mut go = || {
            stopped = interrupt.check().is_err();
            !stopped
        };
        for g in groups.iter_mut() {
            if !go() || !run_group(g, seqs_a, seqs_b, rows, &mut go) {
                return Err(Error::Interrupted);
            }
        }
        return Ok(out);
    }
    // Contiguous shares of about equal work.
    let total: usize = groups.iter().map(|g| g.cost * g.rows.len()).sum();
    let mut shares: Vec<&mut [Group<'_>]> = Vec::with_capacity(threads);
    let mut rest: &mut [Group<'_>] = &mut groups;
    let mut done = 0;
    for t in 0..threads {
        let target = total * (t + 1) / threads;
        let mut n = 0;
        while n < rest.len() && (done < target || t + 1 == threads) {
            done += rest[n].cost * rest[n].rows.len();
            n += 1;
        }
        let (head, tail) = std::mem::take(&mut rest).split_at_mut(n);
        shares.push(head);
        rest = tail;
    }
    // The calling thread takes the first share and checks for interrupts between its groups
    // (only it sees signals); the workers stop at their next group once it raises `stop`.
    let stop = AtomicBool::new(false);
    let stop = &stop;
    let mut shares = shares.into_iter();
    let first = shares.next();
    let interrupted = std::thread::scope(|scope| {
        for share in shares {
            scope.spawn(move || {
                let mut go = || !stop.load(Ordering::Relaxed);
                for g in share.iter_mut() {
                    if !go() || !run_group(g, seqs_a, seqs_b, rows, &mut go) {
                        return;
                    }
                }
            });
        }
        if let Some(share) = first {
            let mut go = || {
                let ok = interrupt.check().is_ok();
                if !ok {
                    stop.store(true, Ordering::Relaxed);
                }
                ok
            };
            for g in share.iter_mut() {
                if !go() || !run_group(g, seqs_a, seqs_b, rows, &mut go) {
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
