//! W f64 lanes as one value: for W = 16 AVX-512F (two registers) or AVX2 (four); plain
//! arrays for any W.
//!
//! The lane solver (lanes/) is written once against [`Simd`]; a zero-sized token picks the
//! instruction set. Every operation is a single correctly rounded IEEE operation (add, sub,
//! mul, div, sqrt, fused multiply-add) or exact bit manipulation, so the implementations, and
//! every width W, agree to the last bit: a block solved alone (W = 1, the stream) equals the
//! same block solved in a batch. The portable code calls `f64::mul_add` (a slow library call
//! on a CPU without FMA; callers compile it with FMA enabled where the CPU has it).
//!
//! LLVM's auto-vectoriser, given `[f64; 8]` loops, vectorised across the wrong dimension
//! (gathers over rows) and kept square roots and divisions scalar; explicit vectors fix that.
//! Two AVX-512 registers per value (not one) because the QL rotations are a dependent chain
//! of square roots and divisions: two independent chains per instruction hide its latency.

/// Matrices solved together in a batch (two AVX-512 registers of f64). A lone block is
/// solved with width 1 — the same arithmetic, so the same bits.
pub(crate) const LANES: usize = 16;

/// One f64 per lane, aligned to a cache line so that no vector load or store straddles two.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(64))]
pub(crate) struct Lane<const W: usize>(pub(crate) [f64; W]);

impl<const W: usize> Lane<W> {
    /// Every lane `v`.
    pub(crate) const fn splat(v: f64) -> Self {
        Lane([v; W])
    }
}

impl<const W: usize> std::ops::Deref for Lane<W> {
    type Target = [f64; W];
    fn deref(&self) -> &[f64; W] {
        &self.0
    }
}

impl<const W: usize> std::ops::DerefMut for Lane<W> {
    fn deref_mut(&mut self) -> &mut [f64; W] {
        &mut self.0
    }
}

/// One bit per lane.
pub(crate) type Bits = u16;

/// Operations on W f64 at once. The token (`self`) proves the CPU supports them.
pub(crate) trait Simd<const W: usize>: Copy {
    /// W f64.
    type V: Copy;
    /// W booleans.
    type M: Copy;
    fn splat(self, v: f64) -> Self::V;
    fn load(self, l: &Lane<W>) -> Self::V;
    fn store(self, l: &mut Lane<W>, v: Self::V);
    fn add(self, a: Self::V, b: Self::V) -> Self::V;
    fn sub(self, a: Self::V, b: Self::V) -> Self::V;
    fn mul(self, a: Self::V, b: Self::V) -> Self::V;
    /// a·b + c with one rounding (fused multiply-add).
    fn mul_add(self, a: Self::V, b: Self::V, c: Self::V) -> Self::V;
    fn div(self, a: Self::V, b: Self::V) -> Self::V;
    fn sqrt(self, a: Self::V) -> Self::V;
    fn abs(self, a: Self::V) -> Self::V;
    /// |mag| with the sign of `sign`.
    fn copysign(self, mag: Self::V, sign: Self::V) -> Self::V;
    /// a > b (false where either is NaN).
    fn gt(self, a: Self::V, b: Self::V) -> Self::M;
    /// a == b (false where either is NaN).
    fn eq(self, a: Self::V, b: Self::V) -> Self::M;
    /// m ? a : b per lane.
    fn select(self, m: Self::M, a: Self::V, b: Self::V) -> Self::V;
    /// Bit j set where lane j is true.
    fn bits(self, m: Self::M) -> Bits;
    /// The mask with lane j true where bit j is set.
    fn mask(self, bits: Bits) -> Self::M;
}

/// Plain arrays: any CPU.
#[derive(Clone, Copy)]
pub(crate) struct Portable;

impl<const W: usize> Simd<W> for Portable {
    type V = Lane<W>;
    type M = Bits;
    #[inline(always)]
    fn splat(self, v: f64) -> Lane<W> {
        Lane::splat(v)
    }
    #[inline(always)]
    fn load(self, l: &Lane<W>) -> Lane<W> {
        *l
    }
    #[inline(always)]
    fn store(self, l: &mut Lane<W>, v: Lane<W>) {
        *l = v;
    }
    #[inline(always)]
    fn add(self, a: Lane<W>, b: Lane<W>) -> Lane<W> {
        Lane(std::array::from_fn(|j| a[j] + b[j]))
    }
    #[inline(always)]
    fn sub(self, a: Lane<W>, b: Lane<W>) -> Lane<W> {
        Lane(std::array::from_fn(|j| a[j] - b[j]))
    }
    #[inline(always)]
    fn mul(self, a: Lane<W>, b: Lane<W>) -> Lane<W> {
        Lane(std::array::from_fn(|j| a[j] * b[j]))
    }
    #[inline(always)]
    fn mul_add(self, a: Lane<W>, b: Lane<W>, c: Lane<W>) -> Lane<W> {
        Lane(std::array::from_fn(|j| a[j].mul_add(b[j], c[j])))
    }
    #[inline(always)]
    fn div(self, a: Lane<W>, b: Lane<W>) -> Lane<W> {
        Lane(std::array::from_fn(|j| a[j] / b[j]))
    }
    #[inline(always)]
    fn sqrt(self, a: Lane<W>) -> Lane<W> {
        Lane(std::array::from_fn(|j| a[j].sqrt()))
    }

    #[inline(always)]
    fn abs(self, a: Lane<W>) -> Lane<W> {
        Lane(std::array::from_fn(|j| a[j].abs()))
    }
    #[inline(always)]
    fn copysign(self, mag: Lane<W>, sign: Lane<W>) -> Lane<W> {
        Lane(std::array::from_fn(|j| mag[j].copysign(sign[j])))
    }
    #[inline(always)]
    fn gt(self, a: Lane<W>, b: Lane<W>) -> Bits {
        (0..W).fold(0, |m, j| m | (Bits::from(a[j] > b[j]) << j))
    }
    #[inline(always)]
    fn eq(self, a: Lane<W>, b: Lane<W>) -> Bits {
        (0..W).fold(0, |m, j| m | (Bits::from(a[j] == b[j]) << j))
    }
    #[inline(always)]
    fn select(self, m: Bits, a: Lane<W>, b: Lane<W>) -> Lane<W> {
        Lane(std::array::from_fn(|j| {
            if m >> j & 1 == 1 {
                a[j]
            } else {
                b[j]
            }
        }))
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

#[cfg(target_arch = "x86_64")]
pub(crate) use x86::{Avx2, Avx512};

#[cfg(target_arch = "x86_64")]
mod x86;

#[cfg(target_arch = "aarch64")]
pub(crate) use neon::Neon;

#[cfg(target_arch = "aarch64")]
mod neon;
