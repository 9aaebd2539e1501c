//! AVX-512F and AVX2 implementations of [`Simd`] for the lane width.

use super::{Bits, Lane, Simd};

/// The width of the x86 implementations.
const W: usize = super::LANES;
use std::arch::x86_64::*;

/// AVX-512F: two registers per value. Made only by [`Avx512::detect`].
#[derive(Clone, Copy)]
pub(crate) struct Avx512(());

impl Avx512 {
    /// The token, if this CPU has AVX-512F and `PTS_SIMD` allows it ([`crate::cpu`]).
    pub(crate) fn detect() -> Option<Self> {
        crate::cpu::avx512().then_some(Avx512(()))
    }
}

type Z2 = [__m512d; 2];

/// |m| with the sign of s. A named `inline(always)` function, not a closure: a closure
/// is not forced inline, and an intrinsic cannot be inlined into code without its
/// target feature (it would stay a call).
#[inline(always)]
fn copysign512(m: __m512d, s: __m512d) -> __m512d {
    // SAFETY: only called by `Avx512` methods (the CPU has AVX-512F).
    unsafe {
        let bit = _mm512_set1_epi64(i64::MIN);
        let m = _mm512_andnot_si512(bit, _mm512_castpd_si512(m));
        let s = _mm512_and_si512(bit, _mm512_castpd_si512(s));
        _mm512_castsi512_pd(_mm512_or_si512(m, s))
    }
}

// SAFETY (every block below): an `Avx512` exists only if the CPU has AVX-512F, and the
// loads/stores go through `&Lane` / `&mut Lane` (16 valid f64).
impl Simd<W> for Avx512 {
    type V = Z2;
    type M = Bits;
    #[inline(always)]
    fn splat(self, v: f64) -> Z2 {
        unsafe { [_mm512_set1_pd(v); 2] }
    }
    #[inline(always)]
    fn load(self, l: &Lane<W>) -> Z2 {
        unsafe {
            [
                _mm512_loadu_pd(l.as_ptr()),
                _mm512_loadu_pd(l.as_ptr().add(8)),
            ]
        }
    }
    #[inline(always)]
    fn store(self, l: &mut Lane<W>, v: Z2) {
        unsafe {
            _mm512_storeu_pd(l.as_mut_ptr(), v[0]);
            _mm512_storeu_pd(l.as_mut_ptr().add(8), v[1]);
        }
    }
    #[inline(always)]
    fn add(self, a: Z2, b: Z2) -> Z2 {
        unsafe { [_mm512_add_pd(a[0], b[0]), _mm512_add_pd(a[1], b[1])] }
    }
    #[inline(always)]
    fn sub(self, a: Z2, b: Z2) -> Z2 {
        unsafe { [_mm512_sub_pd(a[0], b[0]), _mm512_sub_pd(a[1], b[1])] }
    }
    #[inline(always)]
    fn mul(self, a: Z2, b: Z2) -> Z2 {
        unsafe { [_mm512_mul_pd(a[0], b[0]), _mm512_mul_pd(a[1], b[1])] }
    }
    #[inline(always)]
    fn mul_add(self, a: Z2, b: Z2, c: Z2) -> Z2 {
        unsafe {
            [
                _mm512_fmadd_pd(a[0], b[0], c[0]),
                _mm512_fmadd_pd(a[1], b[1], c[1]),
            ]
        }
    }
    #[inline(always)]
    fn div(self, a: Z2, b: Z2) -> Z2 {
        unsafe { [_mm512_div_pd(a[0], b[0]), _mm512_div_pd(a[1], b[1])] }
    }
    #[inline(always)]
    fn sqrt(self, a: Z2) -> Z2 {
        unsafe { [_mm512_sqrt_pd(a[0]), _mm512_sqrt_pd(a[1])] }
    }

    #[inline(always)]
    fn abs(self, a: Z2) -> Z2 {
        unsafe { [_mm512_abs_pd(a[0]), _mm512_abs_pd(a[1])] }
    }
    #[inline(always)]
    fn copysign(self, mag: Z2, sign: Z2) -> Z2 {
        [copysign512(mag[0], sign[0]), copysign512(mag[1], sign[1])]
    }
    #[inline(always)]
    fn gt(self, a: Z2, b: Z2) -> Bits {
        unsafe {
            Bits::from(_mm512_cmp_pd_mask::<_CMP_GT_OQ>(a[0], b[0]))
                | (Bits::from(_mm512_cmp_pd_mask::<_CMP_GT_OQ>(a[1], b[1])) << 8)
        }
    }
    #[inline(always)]
    fn eq(self, a: Z2, b: Z2) -> Bits {
        unsafe {
            Bits::from(_mm512_cmp_pd_mask::<_CMP_EQ_OQ>(a[0], b[0]))
                | (Bits::from(_mm512_cmp_pd_mask::<_CMP_EQ_OQ>(a[1], b[1])) << 8)
        }
    }
    #[inline(always)]
    fn select(self, m: Bits, a: Z2, b: Z2) -> Z2 {
        unsafe {
            [
                _mm512_mask_blend_pd(m as u8, b[0], a[0]),
                _mm512_mask_blend_pd((m >> 8) as u8, b[1], a[1]),
            ]
        }
    }
    #[inline(always)]
    fn bits(self, m: Bits) -> Bits {
        m
    }
    #[inline(always)]
    fn mask(self, bits: Bits) -> Bits {
        bits
    }
}

/// AVX2 and FMA: four 4-lane registers per value. Made only by [`Avx2::detect`].
#[derive(Clone, Copy)]
pub(crate) struct Avx2(());

impl Avx2 {
    /// The token, if this CPU has AVX2 and FMA and `PTS_SIMD` allows it.
    pub(crate) fn detect() -> Option<Self> {
        crate::cpu::avx2().then_some(Avx2(()))
    }
}

type Y4 = [__m256d; 4];

// SAFETY (every block below): an `Avx2` exists only if the CPU has AVX2 (which implies
// AVX) and FMA, and the loads/stores go through `&Lane` / `&mut Lane` (16 valid f64).
impl Simd<W> for Avx2 {
    type V = Y4;
    type M = Y4;
    #[inline(always)]
    fn splat(self, v: f64) -> Y4 {
        unsafe { [_mm256_set1_pd(v); 4] }
    }
    #[inline(always)]
    fn load(self, l: &Lane<W>) -> Y4 {
        let p = l.as_ptr();
        unsafe {
            [
                _mm256_loadu_pd(p),
                _mm256_loadu_pd(p.add(4)),
                _mm256_loadu_pd(p.add(8)),
                _mm256_loadu_pd(p.add(12)),
            ]
        }
    }
    #[inline(always)]
    fn store(self, l: &mut Lane<W>, v: Y4) {
        for (q, v) in v.iter().enumerate() {
            unsafe { _mm256_storeu_pd(l.as_mut_ptr().add(4 * q), *v) }
        }
    }
    #[inline(always)]
    fn add(self, a: Y4, b: Y4) -> Y4 {
        unsafe {
            [
                _mm256_add_pd(a[0], b[0]),
                _mm256_add_pd(a[1], b[1]),
                _mm256_add_pd(a[2], b[2]),
                _mm256_add_pd(a[3], b[3]),
            ]
        }
    }
    #[inline(always)]
    fn sub(self, a: Y4, b: Y4) -> Y4 {
        unsafe {
            [
                _mm256_sub_pd(a[0], b[0]),
                _mm256_sub_pd(a[1], b[1]),
                _mm256_sub_pd(a[2], b[2]),
                _mm256_sub_pd(a[3], b[3]),
            ]
        }
    }
    #[inline(always)]
    fn mul(self, a: Y4, b: Y4) -> Y4 {
        unsafe {
            [
                _mm256_mul_pd(a[0], b[0]),
                _mm256_mul_pd(a[1], b[1]),
                _mm256_mul_pd(a[2], b[2]),
                _mm256_mul_pd(a[3], b[3]),
            ]
        }
    }
    #[inline(always)]
    fn mul_add(self, a: Y4, b: Y4, c: Y4) -> Y4 {
        unsafe {
            [
                _mm256_fmadd_pd(a[0], b[0], c[0]),
                _mm256_fmadd_pd(a[1], b[1], c[1]),
                _mm256_fmadd_pd(a[2], b[2], c[2]),
                _mm256_fmadd_pd(a[3], b[3], c[3]),
            ]
        }
    }
    #[inline(always)]
    fn div(self, a: Y4, b: Y4) -> Y4 {
        unsafe {
            [
                _mm256_div_pd(a[0], b[0]),
                _mm256_div_pd(a[1], b[1]),
                _mm256_div_pd(a[2], b[2]),
                _mm256_div_pd(a[3], b[3]),
            ]
        }
    }
    #[inline(always)]
    fn sqrt(self, a: Y4) -> Y4 {
        unsafe {
            [
                _mm256_sqrt_pd(a[0]),
                _mm256_sqrt_pd(a[1]),
                _mm256_sqrt_pd(a[2]),
                _mm256_sqrt_pd(a[3]),
            ]
        }
    }

    #[inline(always)]
    fn abs(self, a: Y4) -> Y4 {
        let bit = self.splat(-0.0);
        unsafe {
            [
                _mm256_andnot_pd(bit[0], a[0]),
                _mm256_andnot_pd(bit[1], a[1]),
                _mm256_andnot_pd(bit[2], a[2]),
                _mm256_andnot_pd(bit[3], a[3]),
            ]
        }
    }
    #[inline(always)]
    fn copysign(self, mag: Y4, sign: Y4) -> Y4 {
        let bit = self.splat(-0.0);
        let m = unsafe {
            [
                _mm256_andnot_pd(bit[0], mag[0]),
                _mm256_andnot_pd(bit[1], mag[1]),
                _mm256_andnot_pd(bit[2], mag[2]),
                _mm256_andnot_pd(bit[3], mag[3]),
            ]
        };
        let s = unsafe {
            [
                _mm256_and_pd(bit[0], sign[0]),
                _mm256_and_pd(bit[1], sign[1]),
                _mm256_and_pd(bit[2], sign[2]),
                _mm256_and_pd(bit[3], sign[3]),
            ]
        };
        unsafe {
            [
                _mm256_or_pd(m[0], s[0]),
                _mm256_or_pd(m[1], s[1]),
                _mm256_or_pd(m[2], s[2]),
                _mm256_or_pd(m[3], s[3]),
            ]
        }
    }
    #[inline(always)]
    fn gt(self, a: Y4, b: Y4) -> Y4 {
        unsafe {
            [
                _mm256_cmp_pd::<_CMP_GT_OQ>(a[0], b[0]),
                _mm256_cmp_pd::<_CMP_GT_OQ>(a[1], b[1]),
                _mm256_cmp_pd::<_CMP_GT_OQ>(a[2], b[2]),
                _mm256_cmp_pd::<_CMP_GT_OQ>(a[3], b[3]),
            ]
        }
    }
    #[inline(always)]
    fn eq(self, a: Y4, b: Y4) -> Y4 {
        unsafe {
            [
                _mm256_cmp_pd::<_CMP_EQ_OQ>(a[0], b[0]),
                _mm256_cmp_pd::<_CMP_EQ_OQ>(a[1], b[1]),
                _mm256_cmp_pd::<_CMP_EQ_OQ>(a[2], b[2]),
                _mm256_cmp_pd::<_CMP_EQ_OQ>(a[3], b[3]),
            ]
        }
    }
    #[inline(always)]
    fn select(self, m: Y4, a: Y4, b: Y4) -> Y4 {
        unsafe {
            [
                _mm256_blendv_pd(b[0], a[0], m[0]),
                _mm256_blendv_pd(b[1], a[1], m[1]),
                _mm256_blendv_pd(b[2], a[2], m[2]),
                _mm256_blendv_pd(b[3], a[3], m[3]),
            ]
        }
    }
    #[inline(always)]
    fn bits(self, m: Y4) -> Bits {
        unsafe {
            (_mm256_movemask_pd(m[0])
                | (_mm256_movemask_pd(m[1]) << 4)
                | (_mm256_movemask_pd(m[2]) << 8)
                | (_mm256_movemask_pd(m[3]) << 12)) as Bits
        }
    }
    #[inline(always)]
    fn mask(self, bits: Bits) -> Y4 {
        let lane = |j: usize| if bits >> j & 1 == 1 { -1i64 } else { 0 };
        let l: [i64; 16] = std::array::from_fn(lane);
        unsafe {
            [
                _mm256_castsi256_pd(_mm256_setr_epi64x(l[0], l[1], l[2], l[3])),
                _mm256_castsi256_pd(_mm256_setr_epi64x(l[4], l[5], l[6], l[7])),
                _mm256_castsi256_pd(_mm256_setr_epi64x(l[8], l[9], l[10], l[11])),
                _mm256_castsi256_pd(_mm256_setr_epi64x(l[12], l[13], l[14], l[15])),
            ]
        }
    }
}
