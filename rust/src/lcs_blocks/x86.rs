//! The AVX-512 and AVX2 parts of the byte pass ([`super::bytes_pass`]).

use std::arch::x86_64::*;

/// Fills the rows of slots 1..=σ of `t` (row s at `s * stride`, word w of it a's bytes
/// 64w..64w + 64 equal to `syms[s - 1]`); row 0 and words beyond a's stay as they are.
///
/// # Safety
/// The CPU has AVX-512F/BW/VL; `t` holds (σ + 1) × `stride` words, `stride` ≥ ⌈|a|/64⌉.
#[target_feature(enable = "avx512f,avx512bw,avx512vl")]
pub(super) unsafe fn fill_avx512(a: &[u8], syms: &[u8], stride: usize, t: &mut [u64]) {
    for (w, chunk) in a.chunks(64).enumerate() {
        let k: u64 = if chunk.len() == 64 {
            !0
        } else {
            (1u64 << chunk.len()) - 1
        };
        // SAFETY: a masked load reads only the bytes its mask selects, chunk[..len].
        let x = unsafe { _mm512_maskz_loadu_epi8(k, chunk.as_ptr().cast()) };
        for (s, &c) in syms.iter().enumerate() {
            t[(s + 1) * stride + w] =
                _mm512_mask_cmpeq_epi8_mask(k, x, _mm512_set1_epi8(c as i8));
        }
    }
}

/// [`fill_avx512`] with AVX2 compares (`stride` = ⌈|a|/64⌉); the last chunk is read from a
/// zero-padded copy and its masks cut to its length.
///
/// # Safety
/// The CPU has AVX2; `t` holds (σ + 1) × `stride` words.
#[target_feature(enable = "avx2")]
pub(super) unsafe fn fill_avx2(a: &[u8], syms: &[u8], stride: usize, t: &mut [u64]) {
    for (w, chunk) in a.chunks(64).enumerate() {
        let mut pad = [0u8; 64];
        pad[..chunk.len()].copy_from_slice(chunk);
        let valid: u64 = if chunk.len() == 64 {
            !0
        } else {
            (1u64 << chunk.len()) - 1
        };
        // SAFETY: `pad` is 64 bytes.
        let (lo, hi) = unsafe {
            (
                _mm256_loadu_si256(pad.as_ptr().cast()),
                _mm256_loadu_si256(pad.as_ptr().add(32).cast()),
            )
        };
        for (s, &c) in syms.iter().enumerate() {
            let x = _mm256_set1_epi8(c as i8);
            let m0 = u64::from(_mm256_movemask_epi8(_mm256_cmpeq_epi8(lo, x)) as u32);
            let m1 = u64::from(_mm256_movemask_epi8(_mm256_cmpeq_epi8(hi, x)) as u32);
            t[(s + 1) * stride + w] = (m0 | m1 << 32) & valid;
        }
    }
}

/// The bit-vector pass over 8 words (5–8 used, the rest all ones with zero masks) in one
/// AVX-512 register: the lane sums x + (x & m), the carries between lanes from the lanes
/// that overflow (g) and those that pass a carry on (p: the sum is all ones) as
/// ((g << 1) + p) ^ p, one add in a general register instead of eight dependent `adc`s
/// whose operands do not fit the sixteen registers.
///
/// # Safety
/// The CPU has AVX-512F and POPCNT; `t` holds 8 words per slot and has a row for every
/// slot in `b`.
#[target_feature(enable = "avx512f,popcnt")]
pub(super) unsafe fn run8(t: &[u64], b: impl Iterator<Item = usize>) -> usize {
    let ones = _mm512_set1_epi64(-1);
    let mut x = ones;
    for s in b {
        let row = &t[s * 8..s * 8 + 8];
        // SAFETY: `row` is 8 words.
        let m = unsafe { _mm512_loadu_si512(row.as_ptr().cast()) };
        let sum = _mm512_add_epi64(x, _mm512_and_si512(x, m));
        let g = u32::from(_mm512_cmplt_epu64_mask(sum, x));
        let p = u32::from(_mm512_cmpeq_epi64_mask(sum, ones));
        let c = ((g << 1).wrapping_add(p) ^ p) as u8;
        let sum = _mm512_mask_sub_epi64(sum, c, sum, ones);
        // sum | (x & !m)
        x = _mm512_ternarylogic_epi64::<0xF4>(sum, x, m);
    }
    let mut lanes = [0u64; 8];
    // SAFETY: `lanes` is 64 bytes.
    unsafe { _mm512_storeu_si512(lanes.as_mut_ptr().cast(), x) };
    lanes.iter().map(|w| w.count_zeros() as usize).sum()
}
