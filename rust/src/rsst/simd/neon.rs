//! NEON (aarch64: Apple Silicon, Graviton, Raspberry Pi 4/5) implementation of [`Simd`] for
//! the lane width: eight 2-lane registers per value.
//!
//! NEON is part of the aarch64 baseline, so the token needs no run-time check. Every
//! operation is the same correctly rounded IEEE operation as the portable and x86 ones (FMA
//! is `vfmaq_f64`, one rounding), so the results are those of every other path, bit for bit.

use std::arch::aarch64::*;

use super::{Bits, Lane, Simd};

/// The lane width.
const W: usize = super::LANES;
/// Registers per value.
const R: usize = W / 2;

/// NEON: always available on aarch64.
#[derive(Clone, Copy)]
pub(crate) struct Neon;

type D8 = [float64x2_t; R];
type U8 = [uint64x2_t; R];

// SAFETY (every block below): NEON is enabled on every aarch64 target, and the loads/stores go
// through `&Lane` / `&mut Lane` (W valid f64, read and written two at a time).
impl Simd<W> for Neon {
    type V = D8;
    type M = U8;
    #[inline(always)]
    fn splat(self, v: f64) -> D8 {
        unsafe { [vdupq_n_f64(v); R] }
    }
    #[inline(always)]
    fn load(self, l: &Lane<W>) -> D8 {
        std::array::from_fn(|q| unsafe { vld1q_f64(l.as_ptr().add(2 * q)) })
    }
    #[inline(always)]
    fn store(self, l: &mut Lane<W>, v: D8) {
        for (q, v) in v.iter().enumerate() {
            unsafe { vst1q_f64(l.as_mut_ptr().add(2 * q), *v) }
        }
    }
    #[inline(always)]
    fn add(self, a: D8, b: D8) -> D8 {
        std::array::from_fn(|q| unsafe { vaddq_f64(a[q], b[q]) })
    }
    #[inline(always)]
    fn sub(self, a: D8, b: D8) -> D8 {
        std::array::from_fn(|q| unsafe { vsubq_f64(a[q], b[q]) })
    }
    #[inline(always)]
    fn mul(self, a: D8, b: D8) -> D8 {
        std::array::from_fn(|q| unsafe { vmulq_f64(a[q], b[q]) })
    }
    #[inline(always)]
    fn mul_add(self, a: D8, b: D8, c: D8) -> D8 {
        // vfmaq_f64(c, a, b) = c + a·b with one rounding.
        std::array::from_fn(|q| unsafe { vfmaq_f64(c[q], a[q], b[q]) })
    }
    #[inline(always)]
    fn div(self, a: D8, b: D8) -> D8 {
        std::array::from_fn(|q| unsafe { vdivq_f64(a[q], b[q]) })
    }
    #[inline(always)]
    fn sqrt(self, a: D8) -> D8 {
        std::array::from_fn(|q| unsafe { vsqrtq_f64(a[q]) })
    }
    #[inline(always)]
    fn abs(self, a: D8) -> D8 {
        std::array::from_fn(|q| unsafe { vabsq_f64(a[q]) })
    }
    #[inline(always)]
    fn copysign(self, mag: D8, sign: D8) -> D8 {
        // The sign bit from `sign`, every other bit from `mag`.
        std::array::from_fn(|q| unsafe { vbslq_f64(vdupq_n_u64(1u64 << 63), sign[q], mag[q]) })
    }
    #[inline(always)]
    fn gt(self, a: D8, b: D8) -> U8 {
        std::array::from_fn(|q| unsafe { vcgtq_f64(a[q], b[q]) })
    }
    #[inline(always)]
    fn eq(self, a: D8, b: D8) -> U8 {
        std::array::from_fn(|q| unsafe { vceqq_f64(a[q], b[q]) })
    }
    #[inline(always)]
    fn select(self, m: U8, a: D8, b: D8) -> D8 {
        std::array::from_fn(|q| unsafe { vbslq_f64(m[q], a[q], b[q]) })
    }
    #[inline(always)]
    fn bits(self, m: U8) -> Bits {
        let mut out: Bits = 0;
        for (q, m) in m.iter().enumerate() {
            let (lo, hi) = unsafe { (vgetq_lane_u64::<0>(*m), vgetq_lane_u64::<1>(*m)) };
            out |= (((lo & 1) | ((hi & 1) << 1)) as Bits) << (2 * q);
        }
        out
    }
    #[inline(always)]
    fn mask(self, bits: Bits) -> U8 {
        let lane = |j: usize| if bits >> j & 1 == 1 { u64::MAX } else { 0 };
        let l: [u64; W] = std::array::from_fn(lane);
        std::array::from_fn(|q| unsafe { vld1q_u64(l.as_ptr().add(2 * q)) })
    }
}
