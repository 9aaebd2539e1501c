//! Up to [`LANES`] sequences longer than 64 symbols against one sequence at once: the
//! multi-word bit vector ([`crate::lcs_blocks::step`], carry without flags) run on LANES
//! independent words side by side — one AVX-512 register per word, or two AVX2 ones — with
//! the masks interleaved so that one table row serves all lanes.

use crate::lcs_blocks::{step, Symbol};

/// Sequences of A per [`Lanes`] table.
pub(crate) const LANES: usize = 8;

/// Word counts up to this keep the whole bit vector in registers (1,024 symbols).
const MAX_FIXED: usize = 16;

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

    /// [`Lanes::fill_portable`] compiled for AVX-512F.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    fn fill_avx512<S: Symbol>(&self, seqs_b: &[&[S]], c0: usize, outs: &mut [&mut [usize]]) {
        self.fill_portable(seqs_b, c0, outs)
    }

    /// [`Lanes::fill_portable`] compiled for AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn fill_avx2<S: Symbol>(&self, seqs_b: &[&[S]], c0: usize, outs: &mut [&mut [usize]]) {
        self.fill_portable(seqs_b, c0, outs)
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
        debug_assert!(self.words > MAX_FIXED);
        let mut v = vec![[!0u64; LANES]; self.words];
        for (j, b) in seqs_b.iter().enumerate() {
            let r = self.lcs_dynamic(b, &mut v);
            for (l, row) in outs.iter_mut().take(self.used).enumerate() {
                row[c0 + j] = r[l] as usize;
            }
        }
    }
}
