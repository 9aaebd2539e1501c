//! Up to [`LANES`] sequences longer than 64 symbols against one sequence at once: the
//! multi-word bit vector ([`crate::lcs_blocks::step`], carry without flags) run on LANES
//! independent words side by side — one AVX-512 register per word, or two AVX2 ones — with
//! the masks interleaved so that one table row serves all lanes.

use crate::lcs_blocks::{step, Symbol};

/// Sequences of A per [`Lanes`] table.
pub(crate) const LANES: usize = 8;

/// Match masks of up to [`LANES`] sequences of a compact alphabet (codes below `rows`),
/// interleaved: `table[c * words + w][l]` is word `w` of the mask of code `c` in lane `l`.
/// Row `rows` is zero: codes of B at or beyond it map there.
pub(crate) struct Lanes {
    /// Codes below this have rows of their own.
    rows: usize,
    /// Words per lane (those of the longest sequence).
    words: usize,
    /// (rows + 1) × words interleaved words.
    table: Vec<[u64; LANES]>,
    /// Lanes in use.
    used: usize,
}

impl Lanes {
    /// The table of `seqs` (at most [`LANES`], codes below `rows`); `None` if there are too
    /// many sequences or a code is out of range.
    pub(crate) fn new<S: Symbol>(seqs: &[&[S]], rows: usize) -> Option<Self> {
        if seqs.len() > LANES {
            return None;
        }
        let words = seqs
            .iter()
            .map(|s| s.len().div_ceil(64))
            .max()
            .unwrap_or(0)
            .max(1);
        let mut table = vec![[0u64; LANES]; (rows + 1) * words];
        for (l, a) in seqs.iter().enumerate() {
            for (i, &c) in a.iter().enumerate() {
                let c: u32 = c.into();
                if c as usize >= rows {
                    return None;
                }
                table[c as usize * words + i / 64][l] |= 1u64 << (i % 64);
            }
        }
        Some(Lanes {
            rows,
            words,
            table,
            used: seqs.len(),
        })
    }

    /// |LCS(a_l, b)| for every lane, `W` words in registers. A lane's words beyond its own
    /// length never match: they stay all ones and swallow any carry.
    #[inline(always)]
    fn lcs_fixed<const W: usize, S: Symbol>(&self, b: &[S]) -> [u32; LANES] {
        let rows: &[[[u64; LANES]; W]] = self.table.as_chunks::<W>().0;
        let mut v = [[!0u64; LANES]; W];
        for &c in b {
            let m = &rows[(c.into() as usize).min(self.rows)];
            let mut carry = [0u64; LANES];
            for w in 0..W {
                for l in 0..LANES {
                    (v[w][l], carry[l]) = step(v[w][l], m[w][l], carry[l]);
                }
            }
        }
        let mut out = [0u32; LANES];
        for vw in &v {
            for l in 0..LANES {
                out[l] += vw[l].count_zeros();
            }
        }
        out
    }

    /// As [`Lanes::lcs_fixed`] for any word count (the bit vector in `v`).
    #[inline(always)]
    fn lcs_dynamic<S: Symbol>(&self, b: &[S], v: &mut [[u64; LANES]]) -> [u32; LANES] {
        v.fill([!0u64; LANES]);
        let words = self.words;
        for &c in b {
            let idx = (c.into() as usize).min(self.rows);
            let m = &self.table[idx * words..(idx + 1) * words];
            let mut carry = [0u64; LANES];
            for (vw, mw) in v.iter_mut().zip(m) {
                for l in 0..LANES {
                    (vw[l], carry[l]) = step(vw[l], mw[l], carry[l]);
                }
            }
        }
        let mut out = [0u32; LANES];
        for vw in v.iter() {
            for l in 0..LANES {
                out[l] += vw[l].count_zeros();
            }
        }
        out
    }

    /// Writes |LCS(a_l, seqs_b[j])| to `outs[l][c0 + j]` for every lane l and column j, with
    /// the widest vectors the CPU has (integer operations: the same results on every path).
    /// The vector paths are written with intrinsics: left to the compiler, odd word counts
    /// (3 words: 24 lane-words) vectorised across the wrong dimension, several times slower.
    pub(crate) fn fill<S: Symbol>(&self, seqs_b: &[&[S]], c0: usize, outs: &mut [&mut [usize]]) {
        #[cfg(target_arch = "x86_64")]
        {
            macro_rules! dispatch {
                ($f:ident, $g:ident; $($w:literal)*) => {
                    match self.words {
                        // SAFETY: the CPU has the kernel's features (checked below).
                        $($w => unsafe { x86::$f::<$w, S>(self, seqs_b, c0, outs) },)*
                        // SAFETY: as above.
                        _ => unsafe { x86::$g(self, seqs_b, c0, outs) },
                    }
                };
            }
            if crate::cpu::avx512() {
                return dispatch!(fixed_avx512, dynamic_avx512; 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16);
            }
            if crate::cpu::avx2() {
                return dispatch!(fixed_avx2, dynamic_avx2; 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16);
            }
        }
        self.fill_portable(seqs_b, c0, outs)
    }

    /// Writes lane `l`'s count to `outs[l][col]` for the lanes in use.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    fn put(&self, counts: &[u32; LANES], col: usize, outs: &mut [&mut [usize]]) {
        for (l, row) in outs.iter_mut().take(self.used).enumerate() {
            row[col] = counts[l] as usize;
        }
    }

    /// The plain-Rust fill, dispatched on the word count once for all columns.
    #[inline(always)]
    pub(crate) fn fill_portable<S: Symbol>(
        &self,
        seqs_b: &[&[S]],
        c0: usize,
        outs: &mut [&mut [usize]],
    ) {
        macro_rules! fixed_words {
            ($($w:literal)*) => {
                match self.words {
                    $($w => {
                        for (j, b) in seqs_b.iter().enumerate() {
                            let v = self.lcs_fixed::<$w, S>(b);
                            for (l, row) in outs.iter_mut().take(self.used).enumerate() {
                                row[c0 + j] = v[l] as usize;
                            }
                        }
                        return;
                    })*
                    _ => {}
                }
            };
        }
        fixed_words!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16);
        let mut v = vec![[!0u64; LANES]; self.words];
        for (j, b) in seqs_b.iter().enumerate() {
            let r = self.lcs_dynamic(b, &mut v);
            for (l, row) in outs.iter_mut().take(self.used).enumerate() {
                row[c0 + j] = r[l] as usize;
            }
        }
    }
}

/// The AVX-512 and AVX2 lanes kernels: [`crate::lcs_blocks::step`] on vectors, the LANES
/// words of one word index in one AVX-512 register (two AVX2 ones).
#[cfg(target_arch = "x86_64")]
mod x86 {
    use std::arch::x86_64::*;

    use super::{Lanes, LANES};
    use crate::lcs_blocks::Symbol;

    /// `a | (b & !c)` as a `vpternlogq` truth table.
    const OR_ANDN: i32 = 0xF4;

    /// Zeros of each lane over the words of `v` (one `[u64; LANES]` per word).
    #[inline(always)]
    fn zeros(v: &[[u64; LANES]]) -> [u32; LANES] {
        let mut out = [0u32; LANES];
        for vw in v {
            for l in 0..LANES {
                out[l] += vw[l].count_zeros();
            }
        }
        out
    }

    /// One word of the step for 8 lanes: (new word, carry out) from word `x`, masks `m`, carry
    /// `c` (0 or 1 per lane).
    #[inline]
    #[target_feature(enable = "avx512f")]
    fn step512(x: __m512i, m: __m512i, c: __m512i) -> (__m512i, __m512i) {
        let u = _mm512_and_si512(x, m);
        let s = _mm512_add_epi64(_mm512_add_epi64(x, u), c);
        let c = _mm512_srli_epi64::<63>(_mm512_ternarylogic_epi64::<OR_ANDN>(u, x, s));
        (_mm512_ternarylogic_epi64::<OR_ANDN>(s, x, m), c)
    }

    /// Loads one interleaved word of masks.
    #[inline]
    #[target_feature(enable = "avx512f")]
    fn load512(m: &[u64; LANES]) -> __m512i {
        // SAFETY: `m` is 8 readable u64 (unaligned load).
        unsafe { _mm512_loadu_si512(m.as_ptr().cast()) }
    }

    /// The lanes kernel with `W` words in AVX-512 registers.
    #[target_feature(enable = "avx512f")]
    pub(super) fn fixed_avx512<const W: usize, S: Symbol>(
        lanes: &Lanes,
        seqs_b: &[&[S]],
        c0: usize,
        outs: &mut [&mut [usize]],
    ) {
        let rows: &[[[u64; LANES]; W]] = lanes.table.as_chunks::<W>().0;
        for (j, b) in seqs_b.iter().enumerate() {
            let mut v = [_mm512_set1_epi64(-1); W];
            for &c in b.iter() {
                let m = &rows[(c.into() as usize).min(lanes.rows)];
                let mut cy = _mm512_setzero_si512();
                for w in 0..W {
                    (v[w], cy) = step512(v[w], load512(&m[w]), cy);
                }
            }
            let mut words = [[0u64; LANES]; W];
            for w in 0..W {
                // SAFETY: `words[w]` is 8 writable u64.
                unsafe { _mm512_storeu_si512(words[w].as_mut_ptr().cast(), v[w]) };
            }
            lanes.put(&zeros(&words), c0 + j, outs);
        }
    }

    /// The AVX-512 lanes kernel for any word count (the bit vector in memory).
    #[target_feature(enable = "avx512f")]
    pub(super) fn dynamic_avx512<S: Symbol>(
        lanes: &Lanes,
        seqs_b: &[&[S]],
        c0: usize,
        outs: &mut [&mut [usize]],
    ) {
        let words = lanes.words;
        let mut v = vec![[0u64; LANES]; words];
        for (j, b) in seqs_b.iter().enumerate() {
            v.fill([!0u64; LANES]);
            for &c in b.iter() {
                let idx = (c.into() as usize).min(lanes.rows);
                let m = &lanes.table[idx * words..(idx + 1) * words];
                let mut cy = _mm512_setzero_si512();
                for (vw, mw) in v.iter_mut().zip(m) {
                    let x;
                    (x, cy) = step512(load512(vw), load512(mw), cy);
                    // SAFETY: `vw` is 8 writable u64.
                    unsafe { _mm512_storeu_si512(vw.as_mut_ptr().cast(), x) };
                }
            }
            lanes.put(&zeros(&v), c0 + j, outs);
        }
    }

    /// One word of the step for 4 lanes (AVX2: no ternary logic).
    #[inline]
    #[target_feature(enable = "avx2")]
    fn step256(x: __m256i, m: __m256i, c: __m256i) -> (__m256i, __m256i) {
        let u = _mm256_and_si256(x, m);
        let s = _mm256_add_epi64(_mm256_add_epi64(x, u), c);
        let c = _mm256_srli_epi64::<63>(_mm256_or_si256(u, _mm256_andnot_si256(s, x)));
        (_mm256_or_si256(s, _mm256_andnot_si256(m, x)), c)
    }

    /// Loads one interleaved word of masks as two halves.
    #[inline]
    #[target_feature(enable = "avx2")]
    fn load256(m: &[u64; LANES]) -> [__m256i; 2] {
        // SAFETY: `m` is 8 readable u64: two unaligned 4-word loads.
        unsafe {
            [
                _mm256_loadu_si256(m.as_ptr().cast()),
                _mm256_loadu_si256(m.as_ptr().add(4).cast()),
            ]
        }
    }

    /// Stores two halves into one interleaved word.
    #[inline]
    #[target_feature(enable = "avx2")]
    fn store256(out: &mut [u64; LANES], v: [__m256i; 2]) {
        // SAFETY: `out` is 8 writable u64: two unaligned 4-word stores.
        unsafe {
            _mm256_storeu_si256(out.as_mut_ptr().cast(), v[0]);
            _mm256_storeu_si256(out.as_mut_ptr().add(4).cast(), v[1]);
        }
    }

    /// The lanes kernel with `W` words in AVX2 registers.
    #[target_feature(enable = "avx2")]
    pub(super) fn fixed_avx2<const W: usize, S: Symbol>(
        lanes: &Lanes,
        seqs_b: &[&[S]],
        c0: usize,
        outs: &mut [&mut [usize]],
    ) {
        let rows: &[[[u64; LANES]; W]] = lanes.table.as_chunks::<W>().0;
        for (j, b) in seqs_b.iter().enumerate() {
            let mut v = [[_mm256_set1_epi64x(-1); 2]; W];
            for &c in b.iter() {
                let m = &rows[(c.into() as usize).min(lanes.rows)];
                let mut cy = [_mm256_setzero_si256(); 2];
                for w in 0..W {
                    let mw = load256(&m[w]);
                    for h in 0..2 {
                        (v[w][h], cy[h]) = step256(v[w][h], mw[h], cy[h]);
                    }
                }
            }
            let mut words = [[0u64; LANES]; W];
            for w in 0..W {
                store256(&mut words[w], v[w]);
            }
            lanes.put(&zeros(&words), c0 + j, outs);
        }
    }

    /// The AVX2 lanes kernel for any word count (the bit vector in memory).
    #[target_feature(enable = "avx2")]
    pub(super) fn dynamic_avx2<S: Symbol>(
        lanes: &Lanes,
        seqs_b: &[&[S]],
        c0: usize,
        outs: &mut [&mut [usize]],
    ) {
        let words = lanes.words;
        let mut v = vec![[0u64; LANES]; words];
        for (j, b) in seqs_b.iter().enumerate() {
            v.fill([!0u64; LANES]);
            for &c in b.iter() {
                let idx = (c.into() as usize).min(lanes.rows);
                let m = &lanes.table[idx * words..(idx + 1) * words];
                let mut cy = [_mm256_setzero_si256(); 2];
                for (vw, mw) in v.iter_mut().zip(m) {
                    let (x, mm) = (load256(vw), load256(mw));
                    let mut nv = x;
                    for h in 0..2 {
                        (nv[h], cy[h]) = step256(x[h], mm[h], cy[h]);
                    }
                    store256(vw, nv);
                }
            }
            lanes.put(&zeros(&v), c0 + j, outs);
        }
    }
}
