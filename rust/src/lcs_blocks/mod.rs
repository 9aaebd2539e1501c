//! Multi-word bit-parallel LCS of one pair (Allison–Dix / Hyyrö, the bit vector carried
//! across 64-bit words): sequences longer than 64 symbols.
//!
//! Three things keep a call cheap:
//! - the match masks live over a *compact* alphabet — slot 0 is the all-zero row of symbols
//!   absent from `a`, slots 1..=σ the symbols of `a` — so the table is (σ + 1) × ⌈|a|/64⌉
//!   words (a PTS of 30 symbols and 10,000 steps: 39 KB, against 320 KB for a 256-row table)
//!   and stays in the first-level cache;
//! - buffers are reused per thread ([`with_scratch`]): no allocation for a repeated size;
//! - common prefixes and suffixes are matched before the bit-parallel pass
//!   (|LCS(xa, xb)| = 1 + |LCS(a, b)|), and up to 8 words keep the bit vector in registers.

use std::cell::RefCell;

use crate::lcs_short::{lcs_le64_bytes, OneWord};

/// A symbol type of the kernels: `u8` (bytes, small codes) or `u32`.
pub(crate) trait Symbol: Copy + Into<u32> + Send + Sync {}

impl Symbol for u8 {}
impl Symbol for u16 {}
impl Symbol for u32 {}

/// Per-thread buffers of the single-pair kernels.
#[derive(Default)]
struct Scratch {
    /// The pattern of the current `a` (its table is reused between calls).
    pattern: Pattern,
    /// The bit vector, for more than 8 words.
    v: Vec<u64>,
    /// Slots of `b`, where `a` has symbols ≥ 256 (looked up once through the hash map).
    slots: Vec<u32>,
}

/// Buffers above this many elements are released after a call (8 MB of table is not worth
/// keeping per thread).
const KEEP: usize = 1 << 20;

impl Scratch {
    /// Releases buffers that grew beyond [`KEEP`].
    fn trim(&mut self) {
        if self.pattern.table.capacity() > KEEP {
            self.pattern.table = Vec::new();
        }
        if self.pattern.map.vals.capacity() > KEEP {
            self.pattern.map = SymbolMap::default();
        }
        if self.v.capacity() > KEEP {
            self.v = Vec::new();
        }
        if self.slots.capacity() > KEEP {
            self.slots = Vec::new();
        }
    }
}

thread_local! {
    /// This thread's [`Scratch`].
    static SCRATCH: RefCell<Scratch> = RefCell::new(Scratch::default());
}

/// `f` with this thread's scratch buffers (fresh ones if they are unavailable: re-entered, or
/// the thread is shutting down).
fn with_scratch<R>(f: impl FnOnce(&mut Scratch) -> R) -> R {
    let mut f = Some(f);
    let out = SCRATCH.try_with(|s| {
        let mut s = s.try_borrow_mut().ok()?;
        let f = f.take()?;
        let r = f(&mut s);
        s.trim();
        Some(r)
    });
    match (out, f) {
        (Ok(Some(r)), _) => r,
        (_, Some(f)) => f(&mut Scratch::default()),
        // `f` was taken only where a result came back.
        (_, None) => unreachable!("scratch closure consumed without a result"),
    }
}

/// Splits off the common prefix and suffix: (their total length, the rest of a, the rest of b).
#[inline]
pub(crate) fn strip_affix<'a, T: PartialEq>(a: &'a [T], b: &'a [T]) -> (usize, &'a [T], &'a [T]) {
    let p = a.iter().zip(b).take_while(|(x, y)| x == y).count();
    let (a, b) = (&a[p..], &b[p..]);
    let s = a
        .iter()
        .rev()
        .zip(b.iter().rev())
        .take_while(|(x, y)| x == y)
        .count();
    (p + s, &a[..a.len() - s], &b[..b.len() - s])
}

/// Open-addressing map from symbols to slots (1..; 0 means absent), at most half full.
#[derive(Default)]
pub(crate) struct SymbolMap {
    /// The key of each used cell.
    keys: Vec<u32>,
    /// The slot of each cell; 0 marks an empty cell.
    vals: Vec<u32>,
    /// 64 − log2(capacity): the multiplicative hash keeps the top bits.
    shift: u32,
}

impl SymbolMap {
    /// Empties the map, sized for up to `n` distinct keys.
    pub(crate) fn reset(&mut self, n: usize) {
        let cap = (2 * n).next_power_of_two().max(16);
        self.keys.clear();
        self.keys.resize(cap, 0);
        self.vals.clear();
        self.vals.resize(cap, 0);
        self.shift = 64 - cap.trailing_zeros();
    }

    /// The home cell of `k`.
    #[inline(always)]
    fn home(&self, k: u32) -> usize {
        ((u64::from(k) | 1u64 << 32).wrapping_mul(0x9E37_79B9_7F4A_7C15) >> self.shift) as usize
    }

    /// The slot of `k`, 0 if absent.
    #[inline]
    pub(crate) fn get(&self, k: u32) -> u32 {
        let mask = self.vals.len().wrapping_sub(1);
        if self.vals.is_empty() {
            return 0;
        }
        let mut i = self.home(k) & mask;
        loop {
            let v = self.vals[i];
            if v == 0 || self.keys[i] == k {
                return v;
            }
            i = (i + 1) & mask;
        }
    }

    /// The slot of `k`, given `next` (and `next` incremented) if it is new. The map must have
    /// been [`reset`](Self::reset) for at least as many keys as are inserted.
    #[inline]
    pub(crate) fn get_or_insert(&mut self, k: u32, next: &mut u32) -> u32 {
        let mask = self.vals.len() - 1;
        let mut i = self.home(k) & mask;
        loop {
            let v = self.vals[i];
            if v == 0 {
                *next += 1;
                self.keys[i] = k;
                self.vals[i] = *next;
                return *next;
            }
            if self.keys[i] == k {
                return v;
            }
            i = (i + 1) & mask;
        }
    }
}

/// One step of the bit vector over one word: `x` the word, `m` the match mask, `carry` the
/// carry from the word below (0 or 1). Returns the new word and the carry out.
///
/// x' = (x + u + carry) | (x & !m) with u = x & m; u ⊆ x, so the carry out of the sum is
/// u₆₃ | (x₆₃ & !s₆₃) — no flags, so the same code vectorises across lanes
/// ([`crate::lcs_lanes`]).
#[inline(always)]
pub(crate) fn step(x: u64, m: u64, carry: u64) -> (u64, u64) {
    let u = x & m;
    let s = x.wrapping_add(u).wrapping_add(carry);
    ((s | (x & !m)), (u | (x & !s)) >> 63)
}

/// [`step`] for the scalar kernels: the sum as an add-with-carry chain (`adc`), and
/// x & !m as x − u (u ⊆ x), one instruction without BMI.
#[inline(always)]
fn step_adc(x: u64, m: u64, carry: bool) -> (u64, bool) {
    let u = x & m;
    let (s1, c1) = x.overflowing_add(u);
    let (s2, c2) = s1.overflowing_add(u64::from(carry));
    (s2 | (x - u), c1 | c2)
}

/// [`step_adc`] through the `adc` intrinsic, for 5 words and more (the fixed passes of 5–8
/// words where the AVX-512 register kernel does not run, and the dynamic pass): LLVM then
/// keeps the chain in the flags and spills less (8 words: 5.3 against 6.1 ns per symbol of
/// `b`; 11–16 words ≈ 10 % faster); for fewer words the plain form is faster (2 words: 1.0
/// against 3.3 ns).
#[inline(always)]
fn step_adc_wide(x: u64, m: u64, carry: bool) -> (u64, bool) {
    #[cfg(target_arch = "x86_64")]
    {
        let u = x & m;
        let mut s = 0u64;
        // ADC: a plain integer instruction of every x86-64.
        let c = std::arch::x86_64::_addcarry_u64(u8::from(carry), x, u, &mut s);
        (s | (x - u), c != 0)
    }
    #[cfg(not(target_arch = "x86_64"))]
    step_adc(x, m, carry)
}

/// The bit-vector pass with `W` words held in registers; `rows[s]` is the mask of slot `s`.
#[inline(always)]
fn fixed<const W: usize>(rows: &[[u64; W]], b: impl Iterator<Item = usize>) -> usize {
    let mut v = [!0u64; W];
    for s in b {
        let m = &rows[s];
        let mut c = false;
        for w in 0..W {
            (v[w], c) = if W > 4 {
                step_adc_wide(v[w], m[w], c)
            } else {
                step_adc(v[w], m[w], c)
            };
        }
    }
    v.iter().map(|x| x.count_zeros() as usize).sum()
}

/// The bit-vector pass for any number of words (`v`: that many words, all ones), four words
/// per unrolled step so that the carry stays in the flags between them.
#[inline(always)]
fn dynamic(table: &[u64], words: usize, v: &mut [u64], b: impl Iterator<Item = usize>) -> usize {
    for s in b {
        let m = &table[s * words..(s + 1) * words];
        let mut c = false;
        let (v4, vr) = v.as_chunks_mut::<4>();
        let (m4, mr) = m.as_chunks::<4>();
        for (x, mw) in v4.iter_mut().zip(m4) {
            for k in 0..4 {
                (x[k], c) = step_adc_wide(x[k], mw[k], c);
            }
        }
        for (x, &mw) in vr.iter_mut().zip(mr) {
            (*x, c) = step_adc_wide(*x, mw, c);
        }
    }
    v.iter().map(|x| x.count_zeros() as usize).sum()
}

/// |LCS| of the sequence whose masks fill `table` (`words` per slot, slot-major) against the
/// slots `b`. Bits beyond |a| in the last word never match, so they stay 1 and the zeros of
/// the final vector count the LCS.
fn run(table: &[u64], words: usize, v: &mut Vec<u64>, b: impl Iterator<Item = usize>) -> usize {
    macro_rules! fixed_words {
        ($($w:literal)*) => {
            match words {
                $($w => return fixed::<$w>(table.as_chunks::<$w>().0, b),)*
                _ => {}
            }
        };
    }
    fixed_words!(1 2 3 4 5 6 7 8);
    v.clear();
    v.resize(words, !0);
    dynamic(table, words, v, b)
}

/// The match masks of one sequence over its compact alphabet: symbols below 256 through a
/// direct table, the others through a [`SymbolMap`].
#[derive(Default)]
pub(crate) struct Pattern {
    /// |a|.
    len: usize,
    /// ⌈|a| / 64⌉.
    words: usize,
    /// Slot of each symbol below 256 (0: absent).
    dense: Vec<u32>,
    /// Slots of the symbols ≥ 256 (empty when there are none).
    map: SymbolMap,
    /// True when `a` has a symbol ≥ 256.
    wide: bool,
    /// (σ + 1) × `words` masks, slot-major; slot 0 is all zero.
    table: Vec<u64>,
}

impl Pattern {
    /// The pattern of `a`.
    pub(crate) fn new(a: &[u32]) -> Self {
        let mut p = Pattern::default();
        p.build(a);
        p
    }

    /// Rebuilds the pattern for `a`, reusing the buffers.
    pub(crate) fn build(&mut self, a: &[u32]) {
        self.len = a.len();
        self.words = a.len().div_ceil(64);
        self.dense.clear();
        self.dense.resize(256, 0);
        self.wide = a.iter().any(|&c| c >= 256);
        if self.wide {
            self.map.reset(a.len());
        }
        let mut sigma = 0u32;
        for &c in a {
            if c < 256 {
                let e = &mut self.dense[c as usize];
                if *e == 0 {
                    sigma += 1;
                    *e = sigma;
                }
            } else {
                self.map.get_or_insert(c, &mut sigma);
            }
        }
        self.table.clear();
        self.table
            .resize((sigma as usize + 1) * self.words.max(1), 0);
        for (i, &c) in a.iter().enumerate() {
            let s = self.slot(c) as usize;
            self.table[s * self.words + i / 64] |= 1u64 << (i % 64);
        }
    }

    /// The slot of symbol `c` (0: not in `a`).
    #[inline(always)]
    fn slot(&self, c: u32) -> u32 {
        if c < 256 {
            self.dense[c as usize]
        } else if self.wide {
            self.map.get(c)
        } else {
            0
        }
    }

    /// |LCS(a, b)|; `v` and `slots` are work buffers.
    pub(crate) fn lcs<S: Symbol>(&self, b: &[S], v: &mut Vec<u64>, slots: &mut Vec<u32>) -> usize {
        if self.len == 0 || b.is_empty() {
            return 0;
        }
        if self.wide {
            // Hash look-ups once per symbol of b, out of the dependency chain.
            slots.clear();
            slots.extend(b.iter().map(|&c| self.slot(c.into())));
            return run(
                &self.table,
                self.words,
                v,
                slots.iter().map(|&s| s as usize),
            );
        }
        let dense = &self.dense[..256];
        let b = b.iter().map(|&c| {
            let c: u32 = c.into();
            if c < 256 {
                dense[c as usize] as usize
            } else {
                0
            }
        });
        run(&self.table, self.words, v, b)
    }

    /// |LCS(a, b)| with fresh work buffers (one-off calls take [`lcs_len_u32`]).
    #[cfg(test)]
    pub(crate) fn lcs_once<S: Symbol>(&self, b: &[S]) -> usize {
        self.lcs(b, &mut Vec::new(), &mut Vec::new())
    }
}

/// The shorter sequence first (fewer words per step).
#[inline(always)]
fn shorter_first<'a, T>(a: &'a [T], b: &'a [T]) -> (&'a [T], &'a [T]) {
    if a.len() <= b.len() {
        (a, b)
    } else {
        (b, a)
    }
}

/// |LCS(a, b)| of byte sequences (any byte values).
pub(crate) fn lcs_len_bytes(a: &[u8], b: &[u8]) -> usize {
    let (a0, b0) = shorter_first(a, b);
    if a0.len() <= 64 {
        return if a0.is_empty() {
            0
        } else {
            lcs_le64_bytes(a0, b0)
        };
    }
    let (k, a, b) = strip_affix(a, b);
    let (a, b) = shorter_first(a, b);
    if a.is_empty() {
        return k;
    }
    if a.len() <= 64 {
        return k + lcs_le64_bytes(a, b);
    }
    k + with_scratch(|s| bytes_pass(a, b, &mut s.pattern.table, &mut s.v))
}

/// The multi-word pass of byte sequences, |a| > 64: a's bytes get slots 1..=σ (`map`) and
/// their match masks a table. With AVX-512 or AVX2 the table is filled by vector compares,
/// one per slot and word, instead of a read-modify-write of the table per symbol of `a` (which
/// cost more than the pass itself below ≈ 500 symbols: 240 of 410 ns at 100 × 100), and 5–8
/// words run in one AVX-512 register ([`x86::run8`]).
fn bytes_pass(a: &[u8], b: &[u8], t: &mut Vec<u64>, v: &mut Vec<u64>) -> usize {
    #[cfg(target_arch = "x86_64")]
    let tier = crate::lcs_short::x86::tier();
    #[cfg(not(target_arch = "x86_64"))]
    let tier = 0;
    bytes_pass_on(tier, a, b, t, v)
}

/// [`bytes_pass`] on the path of `tier` (a [`crate::lcs_short::x86`] tier the CPU has; any
/// other value: portable).
fn bytes_pass_on(tier: u8, a: &[u8], b: &[u8], t: &mut Vec<u64>, v: &mut Vec<u64>) -> usize {
    #[cfg(target_arch = "x86_64")]
    let vector = tier >= crate::lcs_short::x86::AVX2;
    #[cfg(not(target_arch = "x86_64"))]
    let vector = false; // no vector fill off x86
    if !vector && a.len() > 320 {
        return bytes_pass_portable(a, b, t, v);
    }
    let mut map = [0u16; 256];
    let mut syms = [0u8; 256];
    let mut sigma = 0usize;
    for &c in a {
        let e = &mut map[c as usize];
        if *e == 0 {
            syms[sigma] = c;
            sigma += 1;
            *e = sigma as u16;
        }
    }
    let words = a.len().div_ceil(64);
    let slots = b.iter().map(|&c| map[c as usize] as usize);
    #[cfg(not(target_arch = "x86_64"))]
    let _ = (tier, syms);
    #[cfg(target_arch = "x86_64")]
    {
        use crate::lcs_short::x86::{AVX2, AVX512};
        let syms = &syms[..sigma];
        match tier {
            AVX512 => {
                let stride = if (5..=8).contains(&words) { 8 } else { words };
                t.clear();
                t.resize((sigma + 1) * stride, 0);
                // SAFETY: the AVX-512 tier has AVX-512F/BW/VL and POPCNT.
                unsafe { x86::fill_avx512(a, syms, stride, t) };
                if stride == 8 {
                    // SAFETY: as above; every slot of `slots` is ≤ σ, a row of `t`.
                    return unsafe { x86::run8(t, slots) };
                }
                return run(t, words, v, slots);
            }
            AVX2 if sigma <= 96 => {
                t.clear();
                t.resize((sigma + 1) * words, 0);
                // SAFETY: the AVX2 tier has AVX2.
                unsafe { x86::fill_avx2(a, syms, words, t) };
                return run(t, words, v, slots);
            }
            _ => {}
        }
    }
    t.clear();
    t.resize((sigma + 1) * words, 0);
    for (i, &c) in a.iter().enumerate() {
        t[map[c as usize] as usize * words + i / 64] |= 1u64 << (i % 64);
    }
    run(t, words, v, slots)
}

/// [`bytes_pass`] without vector compares, for more than five words: slots assigned and masks
/// set in one pass over `a`, the table growing by a row per new symbol (500 × 500 over 11
/// symbols: 3.25 against 3.4 µs for a pass to assign the slots and one to set the masks; for
/// fewer words the two passes are faster: 282 against 305 ns at 100 × 100, and 256 symbols of
/// text, 71 symbols, lose a fifth).
fn bytes_pass_portable(a: &[u8], b: &[u8], t: &mut Vec<u64>, v: &mut Vec<u64>) -> usize {
    let mut map = [0u16; 256];
    let words = a.len().div_ceil(64);
    t.clear();
    t.resize(words, 0);
    let mut sigma = 0u16;
    for (i, &c) in a.iter().enumerate() {
        let mut e = map[c as usize];
        if e == 0 {
            sigma += 1;
            e = sigma;
            map[c as usize] = e;
            t.resize((usize::from(sigma) + 1) * words, 0);
        }
        t[usize::from(e) * words + i / 64] |= 1u64 << (i % 64);
    }
    run(t, words, v, b.iter().map(|&c| usize::from(map[c as usize])))
}

/// The AVX-512 and AVX2 parts of [`bytes_pass`].
#[cfg(target_arch = "x86_64")]
mod x86;

/// |LCS(a, b)| of `u32` symbol sequences.
pub(crate) fn lcs_len_u32(a: &[u32], b: &[u32]) -> usize {
    let (a0, b0) = shorter_first(a, b);
    if a0.len() <= 64 {
        let mut w = OneWord::<256>::empty();
        if w.fill(a0.iter().copied()) {
            return w.lcs(b0.iter().copied());
        }
    }
    let (k, a, b) = strip_affix(a, b);
    let (a, b) = shorter_first(a, b);
    if a.is_empty() {
        return k;
    }
    k + with_scratch(|s| {
        s.pattern.build(a);
        s.pattern.lcs(b, &mut s.v, &mut s.slots)
    })
}

#[cfg(test)]
mod tests;
