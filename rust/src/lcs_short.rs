//! Short-sequence LCS kernels: a sequence of at most 64 symbols is one machine word of match
//! masks. [`OneWord`] holds them in a stack table (symbols below `N`); [`lcs_short_ascii`]
//! offsets the table by the smallest byte; the x86 kernels ([`x86`]) compare the bytes of `a`
//! in vector registers instead of building any table.

/// |LCS(a, b)| for an ASCII `a` of at most 64 bytes spanning fewer than 64 byte values (a
/// PTS string): a 64-entry table offset by a's smallest byte, so that building it touches
/// half a kilobyte. Bytes of `b` outside the span, or not in `a`, match nothing.
pub(crate) fn lcs_short_ascii(a: &[u8], b: &[u8]) -> Option<usize> {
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
pub(crate) mod x86 {
    use std::arch::x86_64::*;
    use std::sync::atomic::{AtomicU8, Ordering};

    const UNKNOWN: u8 = 0;
    const NONE: u8 = 1;
    /// The AVX2 (+ POPCNT) tier.
    pub(crate) const AVX2: u8 = 2;
    /// The AVX-512 BW/VL (+ POPCNT) tier.
    pub(crate) const AVX512: u8 = 3;

    /// The CPU's tier ([`crate::cpu`]'s path), found once (each feature check costs a load).
    static TIER: AtomicU8 = AtomicU8::new(UNKNOWN);

    pub(crate) fn tier() -> u8 {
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
    pub(crate) fn lcs_short_ascii(a: &[u8], b: &[u8]) -> Option<usize> {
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
    pub(crate) fn kernels(a: &[u8], b: &[u8]) -> Vec<usize> {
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

/// Match masks of a sequence of at most 64 symbols, all below 256, in one stack table: the
/// PTS case (channel indices), where one LCS is a handful of word operations per symbol and
/// needs no allocation. Symbols of the other sequence beyond 255 simply never match.
/// `N` is the symbol bound (256; 128 for ASCII text, half the table to clear per call).
pub(crate) struct OneWord<const N: usize = 256> {
    len: usize,
    table: [u64; N],
}

impl<const N: usize> OneWord<N> {
    /// The table of `a`, or `None` if `a` has more than 64 symbols or one ≥ N.
    pub(crate) fn new(a: impl IntoIterator<Item = u32>) -> Option<Self> {
        let mut w = Self::empty();
        w.fill(a).then_some(w)
    }

    /// No symbols yet. Callers on the one-call path build in place (`empty` + `fill`): an
    /// `Option<Self>` return would copy the 1–2 KB table.
    #[inline(always)]
    pub(crate) fn empty() -> Self {
        OneWord {
            len: 0,
            table: [0u64; N],
        }
    }

    /// Adds the symbols of `a`; false if there are more than 64 or one is ≥ N.
    #[inline(always)]
    pub(crate) fn fill(&mut self, a: impl IntoIterator<Item = u32>) -> bool {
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

    /// The match mask of symbol `c` (0 for symbols not in the table).
    #[inline]
    fn mask(&self, c: u32) -> u64 {
        if (c as usize) < N {
            self.table[c as usize]
        } else {
            0
        }
    }

    /// |LCS| from the final bit vector `v`.
    fn finish(&self, v: u64) -> usize {
        let valid = if self.len == 64 {
            !0
        } else {
            (1u64 << self.len) - 1
        };
        (!v & valid).count_ones() as usize
    }

    /// |LCS(a, b)|.
    pub(crate) fn lcs(&self, b: impl IntoIterator<Item = u32>) -> usize {
        let mut v = !0u64;
        for c in b {
            let m = self.mask(c);
            v = v.wrapping_add(v & m) | (v & !m);
        }
        self.finish(v)
    }

    /// |LCS| against four sequences at once: four independent dependency chains in flight.
    pub(crate) fn lcs4<S: Copy + Into<u32>>(&self, b: [&[S]; 4]) -> [usize; 4] {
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
    pub(crate) fn row<S: Copy + Into<u32>>(&self, seqs: &[&[S]], out: &mut [usize]) {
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

/// |LCS(a, b)| for `a` of 1..=64 byte symbols (any byte values), `b` any bytes: the vector
/// kernels where the CPU has them, else the span table, else the 256-entry [`OneWord`].
pub(crate) fn lcs_le64_bytes(a: &[u8], b: &[u8]) -> usize {
    #[cfg(target_arch = "x86_64")]
    if let Some(n) = x86::lcs_short_ascii(a, b) {
        return n;
    }
    if let Some(n) = lcs_short_ascii(a, b) {
        return n;
    }
    let mut w = OneWord::<256>::empty();
    // Every caller passes 1..=64 bytes, each below 256: the table always takes them.
    let filled = w.fill(a.iter().map(|&c| u32::from(c)));
    debug_assert!(
        filled,
        "lcs_le64_bytes takes 1..=64 symbols, got {}",
        a.len()
    );
    w.lcs(b.iter().map(|&c| u32::from(c)))
}
