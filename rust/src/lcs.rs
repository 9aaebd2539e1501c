//! Longest common subsequence of symbol sequences (paper eqs. 1–3, 11).
//!
//! Lengths use the bit-parallel algorithm of Allison–Dix / Hyyrö (2004): one pass over `b`
//! with the match masks of `a` packed in 64-bit words, O(⌈|a|/64⌉·|b|). A 50-symbol PTS is one
//! word. The subsequence itself comes from the textbook dynamic programme (eq. 3).

use std::collections::HashMap;

use crate::error::{Error, Result};
pub use crate::lcs_matrix::lcs_matrix;

/// Largest DP table (cells) [`lcs`] builds; beyond it the caller is told to use [`lcs_len`].
pub const MAX_TRACEBACK_CELLS: usize = 200_000_000;

/// Symbols up to this value index a dense table; larger ones go through a hash map.
const DENSE_LIMIT: u32 = 4096;

/// Match masks of one sequence: bit i of `mask(s)` is set iff `a[i] == s`.
pub struct Masks {
    len: usize,
    words: usize,
    dense: Vec<u32>, // symbol → slot + 1 (0 = absent), for symbols < DENSE_LIMIT
    sparse: HashMap<u32, usize>, // symbol → slot, for the rest
    bits: Vec<u64>,  // slot-major, `words` per slot
}

impl Masks {
    /// Builds the masks of `a`.
    pub fn new(a: &[u32]) -> Self {
        let words = a.len().div_ceil(64);
        let mut m = Masks {
            len: a.len(),
            words,
            dense: Vec::new(),
            sparse: HashMap::new(),
            bits: Vec::new(),
        };
        for (i, &s) in a.iter().enumerate() {
            let slot = m.slot_or_insert(s);
            m.bits[slot * words + i / 64] |= 1u64 << (i % 64);
        }
        m
    }

    fn slot_or_insert(&mut self, s: u32) -> usize {
        let next = self.bits.len() / self.words.max(1);
        let slot = if s < DENSE_LIMIT {
            let i = s as usize;
            if self.dense.len() <= i {
                self.dense.resize(i + 1, 0);
            }
            if self.dense[i] == 0 {
                self.dense[i] = next as u32 + 1;
            }
            self.dense[i] as usize - 1
        } else {
            *self.sparse.entry(s).or_insert(next)
        };
        if slot == next {
            self.bits.resize(self.bits.len() + self.words, 0);
        }
        slot
    }

    fn get(&self, s: u32) -> Option<&[u64]> {
        let slot = if s < DENSE_LIMIT {
            match self.dense.get(s as usize) {
                Some(&v) if v > 0 => v as usize - 1,
                _ => return None,
            }
        } else {
            *self.sparse.get(&s)?
        };
        Some(&self.bits[slot * self.words..(slot + 1) * self.words])
    }

    /// |LCS(a, b)| where `a` is the sequence these masks were built from.
    pub fn lcs_len(&self, b: &[u32]) -> usize {
        if self.len == 0 || b.is_empty() {
            return 0;
        }
        if self.words == 1 {
            let mut v: u64 = !0;
            for &c in b {
                if let Some(m) = self.get(c) {
                    let u = v & m[0];
                    v = v.wrapping_add(u) | (v & !m[0]);
                }
            }
            let valid = if self.len == 64 {
                !0
            } else {
                (1u64 << self.len) - 1
            };
            return (!v & valid).count_ones() as usize;
        }
        let mut v = vec![!0u64; self.words];
        for &c in b {
            let Some(m) = self.get(c) else { continue };
            let mut carry = false;
            for (vw, &mw) in v.iter_mut().zip(m) {
                let u = *vw & mw;
                let (s1, c1) = vw.overflowing_add(u);
                let (s2, c2) = s1.overflowing_add(carry as u64);
                carry = c1 || c2;
                *vw = s2 | (*vw & !mw);
            }
        }
        let mut zeros = 0usize;
        for (w, vw) in v.iter().enumerate() {
            let bits_here = (self.len - w * 64).min(64);
            let valid = if bits_here == 64 {
                !0
            } else {
                (1u64 << bits_here) - 1
            };
            zeros += (!vw & valid).count_ones() as usize;
        }
        zeros
    }
}

/// |LCS(a, b)|.
pub fn lcs_len(a: &[u32], b: &[u32]) -> usize {
    // Masks over the shorter sequence: fewer words per step.
    let (a, b) = if a.len() <= b.len() { (a, b) } else { (b, a) };
    let mut w = OneWord::<256>::empty();
    if w.fill(a.iter().copied()) {
        w.lcs(b.iter().copied())
    } else {
        Masks::new(a).lcs_len(b)
    }
}

/// |LCS(a, b)| of two strings, one symbol per `char`; a short string of byte symbols (the case
/// of a single PTS comparison) takes the allocation-free [`OneWord`] path.
pub fn lcs_len_str(a: &str, b: &str) -> usize {
    let (a, b) = if a.len() <= b.len() { (a, b) } else { (b, a) };
    // ASCII: bytes are chars, and skipping UTF-8 decoding is a tenth of the call.
    // An ASCII symbol never matches a byte of a multi-byte UTF-8 character (all ≥ 0x80), and
    // symbols that match nothing leave the bit vector unchanged: b may be walked by bytes.
    if a.is_ascii() {
        #[cfg(target_arch = "x86_64")]
        if let Some(n) = x86::lcs_short_ascii(a.as_bytes(), b.as_bytes()) {
            return n;
        }
        if let Some(n) = lcs_short_ascii(a.as_bytes(), b.as_bytes()) {
            return n;
        }
        let mut w = OneWord::<128>::empty();
        if w.fill(a.bytes().map(u32::from)) {
            return w.lcs(b.bytes().map(u32::from));
        }
    } else {
        let mut w = OneWord::<256>::empty();
        if w.fill(a.chars().map(u32::from)) {
            return w.lcs(b.chars().map(u32::from));
        }
    }
    let a: Vec<u32> = a.chars().map(u32::from).collect();
    let b: Vec<u32> = b.chars().map(u32::from).collect();
    lcs_len(&a, &b)
}

/// |LCS(a, b)| for an ASCII `a` of at most 64 bytes spanning fewer than 64 byte values (a
/// PTS string): a 64-entry table offset by a's smallest byte, so that building it touches
/// half a kilobyte. Bytes of `b` outside the span, or not in `a`, match nothing.
fn lcs_short_ascii(a: &[u8], b: &[u8]) -> Option<usize> {
    if a.len() > 64 {
        return None;
    }
    if a.is_empty() {
        return Some(0);
    }
    // Plain folds vectorise (the Option-returning min/max do not).
    let lo = a.iter().fold(u8::MAX, |m, &c| m.min(c));
    let hi = a.iter().fold(0u8, |m, &c| m.max(c));
    if hi - lo >= 64 {
        return None;
    }
    let mut table = [0u64; 64];
    for (i, &c) in a.iter().enumerate() {
        table[((c - lo) & 63) as usize] |= 1u64 << i;
    }
    let mut v = !0u64;
    for &c in b {
        let idx = c.wrapping_sub(lo) as usize;
        let m = if idx < 64 { table[idx] } else { 0 };
        v = v.wrapping_add(v & m) | (v & !m);
    }
    let valid = if a.len() == 64 {
        !0
    } else {
        (1u64 << a.len()) - 1
    };
    Some((!v & valid).count_ones() as usize)
}

/// Short ASCII strings with vector compares instead of a table: the match mask of each byte
/// of `b` is one compare of `a` (held in registers) against the byte broadcast, so a call
/// builds and clears nothing, and the mask work overlaps the bit-vector dependency chain
/// (three operations per byte), which is then all that is left: about half the time of the
/// table route for 50 × 50.
#[cfg(target_arch = "x86_64")]
mod x86 {
    use std::arch::x86_64::*;
    use std::sync::atomic::{AtomicU8, Ordering};

    const UNKNOWN: u8 = 0;
    const NONE: u8 = 1;
    const AVX2: u8 = 2;
    const AVX512: u8 = 3;

    /// The CPU's tier ([`crate::cpu`]'s path), found once (each feature check costs a load).
    static TIER: AtomicU8 = AtomicU8::new(UNKNOWN);

    fn tier() -> u8 {
        match TIER.load(Ordering::Relaxed) {
            UNKNOWN => {
                let t = if crate::cpu::avx512_bytes() {
                    AVX512
                } else if crate::cpu::avx2() && is_x86_feature_detected!("popcnt") {
                    AVX2
                } else {
                    NONE
                };
                TIER.store(t, Ordering::Relaxed);
                t
            }
            t => t,
        }
    }

    /// |LCS(a, b)| for an ASCII `a` of 1..=64 bytes (16..=64 without AVX-512), `b` walked by
    /// bytes (see `lcs_len_str`); `None` where the CPU or a's length does not suit.
    #[inline]
    pub(super) fn lcs_short_ascii(a: &[u8], b: &[u8]) -> Option<usize> {
        if a.is_empty() || a.len() > 64 {
            return None;
        }
        match tier() {
            // SAFETY: the CPU has AVX-512BW/VL and POPCNT (checked in `tier`).
            AVX512 => Some(unsafe { lcs_avx512(a, b) }),
            // SAFETY: the CPU has AVX2 and POPCNT (checked in `tier`).
            AVX2 if a.len() >= 16 => Some(unsafe { lcs_avx2(a, b) }),
            _ => None,
        }
    }

    /// The common tail: bit i of `v` is 0 where a[..=i] gained an LCS symbol.
    #[inline(always)]
    fn zeros(v: u64, n: usize) -> usize {
        let valid = if n == 64 { !0 } else { (1u64 << n) - 1 };
        (!v & valid).count_ones() as usize
    }

    /// `a`: 1..=64 bytes, loaded with byte masks (nothing read beyond it); the masked compares
    /// leave bits ≥ |a| clear.
    #[target_feature(enable = "avx512bw,avx512vl,popcnt")]
    fn lcs_avx512(a: &[u8], b: &[u8]) -> usize {
        let n = a.len();
        let k: u64 = if n == 64 { !0 } else { (1u64 << n) - 1 };
        let (k0, k1) = (k as u32, (k >> 32) as u32);
        // SAFETY: a masked load touches only the bytes its mask selects: a[..n.min(32)] and
        // a[32..n] (none when n ≤ 32; `wrapping_add` keeps the unused pointer arithmetic
        // defined).
        let (lo, hi) = unsafe {
            (
                _mm256_maskz_loadu_epi8(k0, a.as_ptr().cast()),
                _mm256_maskz_loadu_epi8(k1, a.as_ptr().wrapping_add(32).cast()),
            )
        };
        let mut v = !0u64;
        for &c in b {
            let x = _mm256_set1_epi8(c as i8);
            let m0 = u64::from(_mm256_mask_cmpeq_epi8_mask(k0, lo, x));
            let m1 = u64::from(_mm256_mask_cmpeq_epi8_mask(k1, hi, x));
            let m = m0 | (m1 << 32);
            v = v.wrapping_add(v & m) | (v & !m);
        }
        zeros(v, n)
    }

    /// `a`: 16..=64 bytes, as two overlapping 32- (or 16-) byte loads, its first and last
    /// bytes; the second's mask is shifted to its offset (overlapping bits agree).
    #[target_feature(enable = "avx2,popcnt")]
    fn lcs_avx2(a: &[u8], b: &[u8]) -> usize {
        let n = a.len();
        let mut v = !0u64;
        if n >= 32 {
            let sh = n - 32;
            // SAFETY: n ≥ 32, so a[..32] and a[n - 32..] are in bounds.
            let (lo, hi) = unsafe {
                (
                    _mm256_loadu_si256(a.as_ptr().cast()),
                    _mm256_loadu_si256(a.as_ptr().add(sh).cast()),
                )
            };
            for &c in b {
                let x = _mm256_set1_epi8(c as i8);
                let m0 = u64::from(_mm256_movemask_epi8(_mm256_cmpeq_epi8(lo, x)) as u32);
                let m1 = u64::from(_mm256_movemask_epi8(_mm256_cmpeq_epi8(hi, x)) as u32);
                let m = m0 | (m1 << sh);
                v = v.wrapping_add(v & m) | (v & !m);
            }
        } else {
            let sh = n - 16;
            // SAFETY: 16 ≤ n, so a[..16] and a[n - 16..] are in bounds.
            let (lo, hi) = unsafe {
                (
                    _mm_loadu_si128(a.as_ptr().cast()),
                    _mm_loadu_si128(a.as_ptr().add(sh).cast()),
                )
            };
            for &c in b {
                let x = _mm_set1_epi8(c as i8);
                let m0 = u64::from(_mm_movemask_epi8(_mm_cmpeq_epi8(lo, x)) as u32);
                let m1 = u64::from(_mm_movemask_epi8(_mm_cmpeq_epi8(hi, x)) as u32);
                let m = m0 | (m1 << sh);
                v = v.wrapping_add(v & m) | (v & !m);
            }
        }
        zeros(v, n)
    }

    #[cfg(test)]
    pub(super) fn kernels(a: &[u8], b: &[u8]) -> Vec<usize> {
        let mut out = Vec::new();
        if a.is_empty() || a.len() > 64 {
            return out;
        }
        let t = tier();
        if t == AVX512 {
            // SAFETY: as in `lcs_short_ascii`.
            out.push(unsafe { lcs_avx512(a, b) });
        }
        if t >= AVX2 && is_x86_feature_detected!("avx2") && a.len() >= 16 {
            // SAFETY: AVX2 and POPCNT: the AVX2 tier, or AVX-512 (which implies them, and
            // is_x86_feature_detected confirms AVX2).
            out.push(unsafe { lcs_avx2(a, b) });
        }
        out
    }
}

/// One longest common subsequence of `a` and `b` (the DP of eq. 3 with a traceback that
/// prefers matches, then moving up in `a`).
pub fn lcs(a: &[u32], b: &[u32]) -> Result<Vec<u32>> {
    let (n, m) = (a.len(), b.len());
    let cells = (n + 1).saturating_mul(m + 1);
    if cells > MAX_TRACEBACK_CELLS {
        return Err(Error::invalid(format!(
            "lcs of {n} × {m} symbols needs a {cells}-cell table (limit {MAX_TRACEBACK_CELLS}); use lcs_len for the length"
        )));
    }
    let w = m + 1;
    let mut l = vec![0u32; cells];
    for i in 1..=n {
        for j in 1..=m {
            l[i * w + j] = if a[i - 1] == b[j - 1] {
                l[(i - 1) * w + j - 1] + 1
            } else {
                l[(i - 1) * w + j].max(l[i * w + j - 1])
            };
        }
    }
    let mut out = Vec::with_capacity(l[n * w + m] as usize);
    let (mut i, mut j) = (n, m);
    while i > 0 && j > 0 {
        if a[i - 1] == b[j - 1] {
            out.push(a[i - 1]);
            i -= 1;
            j -= 1;
        } else if l[(i - 1) * w + j] >= l[i * w + j - 1] {
            i -= 1;
        } else {
            j -= 1;
        }
    }
    out.reverse();
    Ok(out)
}

/// Match masks of a sequence of at most 64 symbols, all below 256, in one stack table: the
/// PTS case (channel indices), where one LCS is a handful of word operations per symbol and
/// needs no allocation. Symbols of the other sequence beyond 255 simply never match.
/// `N` is the symbol bound (256; 128 for ASCII text, half the table to clear per call).
struct OneWord<const N: usize = 256> {
    len: usize,
    table: [u64; N],
}

impl<const N: usize> OneWord<N> {
    /// The table of `a`, or `None` if `a` has more than 64 symbols or one ≥ N.
    fn new(a: impl IntoIterator<Item = u32>) -> Option<Self> {
        let mut w = Self::empty();
        w.fill(a).then_some(w)
    }

    /// No symbols yet. Callers on the one-call path build in place (`empty` + `fill`): an
    /// `Option<Self>` return would copy the 1–2 KB table.
    #[inline(always)]
    fn empty() -> Self {
        OneWord {
            len: 0,
            table: [0u64; N],
        }
    }

    /// Adds the symbols of `a`; false if there are more than 64 or one is ≥ N.
    #[inline(always)]
    fn fill(&mut self, a: impl IntoIterator<Item = u32>) -> bool {
        // The count in a local: a field would be reloaded after every table store.
        let mut len = self.len;
        for c in a {
            if len == 64 || c as usize >= N {
                return false;
            }
            self.table[c as usize] |= 1u64 << len;
            len += 1;
        }
        self.len = len;
        true
    }

    #[inline]
    fn mask(&self, c: u32) -> u64 {
        if (c as usize) < N {
            self.table[c as usize]
        } else {
            0
        }
    }

    fn finish(&self, v: u64) -> usize {
        let valid = if self.len == 64 {
            !0
        } else {
            (1u64 << self.len) - 1
        };
        (!v & valid).count_ones() as usize
    }

    fn lcs(&self, b: impl IntoIterator<Item = u32>) -> usize {
        let mut v = !0u64;
        for c in b {
            let m = self.mask(c);
            v = v.wrapping_add(v & m) | (v & !m);
        }
        self.finish(v)
    }

    /// |LCS| against four sequences at once: four independent dependency chains in flight.
    fn lcs4<S: Copy + Into<u32>>(&self, b: [&[S]; 4]) -> [usize; 4] {
        let common = b.iter().map(|s| s.len()).min().unwrap_or(0);
        let mut v = [!0u64; 4];
        for i in 0..common {
            for l in 0..4 {
                let m = self.mask(b[l][i].into());
                v[l] = v[l].wrapping_add(v[l] & m) | (v[l] & !m);
            }
        }
        let mut out = [0; 4];
        for l in 0..4 {
            for &c in &b[l][common..] {
                let m = self.mask(c.into());
                v[l] = v[l].wrapping_add(v[l] & m) | (v[l] & !m);
            }
            out[l] = self.finish(v[l]);
        }
        out
    }

    /// |LCS| against every sequence of `seqs`, four at a time.
    fn row<S: Copy + Into<u32>>(&self, seqs: &[&[S]], out: &mut [usize]) {
        let mut chunks = seqs.chunks_exact(4);
        let mut o = out.chunks_exact_mut(4);
        for (c, oc) in (&mut chunks).zip(&mut o) {
            oc.copy_from_slice(&self.lcs4([c[0], c[1], c[2], c[3]]));
        }
        for (b, ov) in chunks.remainder().iter().zip(o.into_remainder()) {
            *ov = self.lcs(b.iter().map(|&c| c.into()));
        }
    }
}

/// |LCS(a, b_k)| for every `b_k` in `seqs`.
pub fn lcs_many(a: &[u32], seqs: &[&[u32]]) -> Vec<usize> {
    let mut out = vec![0; seqs.len()];
    lcs_many_into(a, seqs, &mut out);
    out
}

/// Byte copies of the sequences if every symbol is below 256.
pub(crate) fn as_bytes(seqs: &[&[u32]]) -> Option<Vec<Vec<u8>>> {
    seqs.iter()
        .map(|s| {
            s.iter()
                .map(|&c| u8::try_from(c).ok())
                .collect::<Option<Vec<u8>>>()
        })
        .collect()
}

pub(crate) fn lcs_many_into(a: &[u32], seqs: &[&[u32]], out: &mut [usize]) {
    if a.is_empty() {
        out.iter_mut().for_each(|v| *v = 0);
        return;
    }
    if let Some(w) = OneWord::<256>::new(a.iter().copied()) {
        w.row(seqs, out);
        return;
    }
    let masks = Masks::new(a);
    for (b, ov) in seqs.iter().zip(out.iter_mut()) {
        *ov = masks.lcs_len(b);
    }
}

/// g^P of eq. (11): |LCS(reference, current)| / |reference|.
pub fn similarity_pts(reference: &[u32], current: &[u32]) -> Result<f64> {
    if reference.is_empty() {
        return Err(Error::invalid(
            "the reference PTS is empty; similarity |LCS|/|o_r| is undefined",
        ));
    }
    Ok(lcs_len(reference, current) as f64 / reference.len() as f64)
}

/// Eq. (1): the index maximising Σ_{j≠i} |LCS(o_i, o_j)| (ties → lowest index), and the sums.
pub fn select_reference(seqs: &[&[u32]]) -> Result<(usize, Vec<usize>)> {
    if seqs.is_empty() {
        return Err(Error::invalid(
            "select_reference needs at least one sequence",
        ));
    }
    let k = seqs.len();
    let mut scores = vec![0usize; k];
    for i in 0..k {
        let masks = Masks::new(seqs[i]);
        for j in i + 1..k {
            let v = masks.lcs_len(seqs[j]);
            scores[i] += v;
            scores[j] += v;
        }
    }
    let mut best = 0;
    for (i, &s) in scores.iter().enumerate() {
        if s > scores[best] {
            best = i;
        }
    }
    Ok((best, scores))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lcs_matrix::MultiWord;

    fn dp_len(a: &[u32], b: &[u32]) -> usize {
        let mut prev = vec![0usize; b.len() + 1];
        for &x in a {
            let mut cur = vec![0usize; b.len() + 1];
            for (j, &y) in b.iter().enumerate() {
                cur[j + 1] = if x == y {
                    prev[j] + 1
                } else {
                    prev[j + 1].max(cur[j])
                };
            }
            prev = cur;
        }
        prev[b.len()]
    }

    fn lcg(seed: &mut u64) -> u64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        *seed >> 33
    }

    #[test]
    fn bit_parallel_equals_dp_across_word_boundaries() {
        let mut seed = 7u64;
        for &(n, m, alpha) in &[
            (5, 7, 3),
            (63, 64, 4),
            (64, 65, 2),
            (130, 100, 11),
            (200, 257, 5000),
        ] {
            for _ in 0..5 {
                let a: Vec<u32> = (0..n).map(|_| (lcg(&mut seed) % alpha) as u32).collect();
                let b: Vec<u32> = (0..m).map(|_| (lcg(&mut seed) % alpha) as u32).collect();
                let want = dp_len(&a, &b);
                assert_eq!(lcs_len(&a, &b), want);
                assert_eq!(lcs_len(&b, &a), want);
                let s = lcs(&a, &b).expect("small");
                assert_eq!(s.len(), want);
                let many = lcs_many(&a, &[&b, &a, &b, &b, &b]);
                assert_eq!(many, vec![want, a.len(), want, want, want]);
                let m = lcs_matrix(&[&a, &b], &[&b, &a, &b, &a, &b], Some(2)).expect("no hook");
                assert_eq!(m[0], want);
                assert_eq!(m[5], b.len());
                assert_eq!(m[6], want);
            }
        }
    }

    #[test]
    fn matrix_equals_pairwise_lengths() {
        let mut seed = 11u64;
        for &(na, nb, alpha, max_len) in &[
            (1, 1, 3, 5),
            (9, 7, 11, 50),
            (17, 5, 300, 64),
            (13, 4, 2000, 70),
            (20, 3, 5, 130),
            (121, 90, 11, 50), // enough pairs for threads
        ] {
            let gen = |seed: &mut u64| -> Vec<u32> {
                let n = (lcg(seed) % (max_len + 1)) as usize;
                (0..n).map(|_| (lcg(seed) % alpha) as u32).collect()
            };
            let a: Vec<Vec<u32>> = (0..na).map(|_| gen(&mut seed)).collect();
            let b: Vec<Vec<u32>> = (0..nb).map(|_| gen(&mut seed)).collect();
            let ar: Vec<&[u32]> = a.iter().map(|v| v.as_slice()).collect();
            let br: Vec<&[u32]> = b.iter().map(|v| v.as_slice()).collect();
            for threads in [Some(1), Some(3)] {
                let m = lcs_matrix(&ar, &br, threads).expect("no hook");
                for i in 0..na {
                    for j in 0..nb {
                        assert_eq!(m[i * nb + j], dp_len(&a[i], &b[j]), "{i} {j}");
                    }
                }
            }
        }
    }

    #[test]
    fn every_matrix_kernel_gives_the_same_lengths() {
        let mut seed = 5u64;
        let a: Vec<Vec<u32>> = (0..8)
            .map(|i| {
                (0..(i * 9) % 65)
                    .map(|_| (lcg(&mut seed) % 13) as u32)
                    .collect()
            })
            .collect();
        let b: Vec<Vec<u8>> = (0..9)
            .map(|j| {
                (0..(j * 11) % 70)
                    .map(|_| (lcg(&mut seed) % 15) as u8)
                    .collect()
            })
            .collect();
        let ar: Vec<&[u32]> = a.iter().map(|v| v.as_slice()).collect();
        let br: Vec<&[u8]> = b.iter().map(|v| v.as_slice()).collect();
        let mw = MultiWord::new(&ar).expect("fits");
        let mut want = vec![0; 8 * 9];
        mw.fill_portable(&br, &mut want);
        let mut got = vec![0; 8 * 9];
        mw.fill(&br, &mut got);
        assert_eq!(got, want);
        for i in 0..8 {
            for j in 0..9 {
                let bj: Vec<u32> = b[j].iter().map(|&c| u32::from(c)).collect();
                assert_eq!(want[i * 9 + j], dp_len(&a[i], &bj));
            }
        }
    }

    #[test]
    fn string_path_equals_the_integer_path() {
        let cases = [
            ("ABBA", "BAAB"),
            ("", "x"),
            ("abcde", "ace"),
            ("aé b", "éab"),
            ("x", ""),
            // ASCII a against multi-byte b (walked by bytes): spans near 0x7f and wide spans.
            ("abc", "aébΩc€"),
            ("\u{7f}~}|", "~\u{80}\u{7f}ÿ|}"),
            ("A~ ", "~ A\u{ff}~"),
            ("\u{0}\u{7f}", "\u{7f}\u{0}é"),
        ];
        for (a, b) in cases {
            let ia: Vec<u32> = a.chars().map(u32::from).collect();
            let ib: Vec<u32> = b.chars().map(u32::from).collect();
            assert_eq!(lcs_len_str(a, b), lcs_len(&ia, &ib), "{a} {b}");
        }
        let long: String = (0..64).map(|i| (b'a' + (i % 7) as u8) as char).collect();
        let other: String = (0..90).map(|i| (b'a' + (i % 5) as u8) as char).collect();
        let il: Vec<u32> = long.chars().map(u32::from).collect();
        let io: Vec<u32> = other.chars().map(u32::from).collect();
        assert_eq!(lcs_len_str(&long, &other), lcs_len(&il, &io));
    }

    /// Every ASCII length 1..=64 (and past the short paths), alphabets narrow and wide, against
    /// b with NULs and multi-byte characters: the string path and each vector kernel the CPU
    /// runs agree with the DP.
    #[test]
    fn short_ascii_kernels_equal_the_dp() {
        let mut seed = 3u64;
        let extra = ['\u{0}', 'é', '\u{7f}', '€', 'ÿ'];
        for n in 1..=70usize {
            for &alpha in &[2u64, 11, 60, 128] {
                let a: String = (0..n)
                    .map(|_| {
                        char::from(
                            (lcg(&mut seed) % alpha) as u8 + if alpha < 128 { 32 } else { 0 },
                        )
                    })
                    .collect();
                for m in [0usize, 1, n / 2, n, 2 * n + 3] {
                    let b: String = (0..m)
                        .map(|_| match lcg(&mut seed) % 8 {
                            0 => extra[(lcg(&mut seed) % 5) as usize],
                            _ => a
                                .chars()
                                .nth((lcg(&mut seed) % n as u64) as usize)
                                .unwrap_or('a'),
                        })
                        .collect();
                    let ia: Vec<u32> = a.chars().map(u32::from).collect();
                    let ib: Vec<u32> = b.chars().map(u32::from).collect();
                    let want = dp_len(&ia, &ib);
                    assert_eq!(lcs_len_str(&a, &b), want, "{a:?} {b:?}");
                    assert_eq!(lcs_len_str(&b, &a), want, "{b:?} {a:?}");
                    #[cfg(target_arch = "x86_64")]
                    for got in x86::kernels(a.as_bytes(), b.as_bytes()) {
                        assert_eq!(got, want, "{a:?} {b:?}");
                    }
                }
            }
        }
    }

    #[test]
    fn paper_example_and_edge_cases() {
        // ABBA vs BAAB → "AB" / "BA" / "BB"... length 2.
        assert_eq!(lcs_len(&[0, 1, 1, 0], &[1, 0, 0, 1]), 2);
        assert_eq!(lcs_len(&[], &[1, 2]), 0);
        assert!(similarity_pts(&[], &[1]).is_err());
        assert_eq!(
            similarity_pts(&[1, 2, 3, 4], &[1, 3]).expect("non-empty"),
            0.5
        );
    }

    #[test]
    fn reference_selection_prefers_lowest_index_on_ties() {
        let a = [0u32, 1, 2];
        let b = [0u32, 1, 2];
        let c = [2u32, 1, 0];
        let (best, scores) = select_reference(&[&a, &b, &c]).expect("non-empty");
        assert_eq!(best, 0);
        assert_eq!(scores, vec![4, 4, 2]);
        assert!(select_reference(&[]).is_err());
    }
}
