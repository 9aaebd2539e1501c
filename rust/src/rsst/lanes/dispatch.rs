//! A solve run with the CPU's instructions: [`LaneEigen::run`] compiled for AVX-512F, AVX2 and
//! FMA, the portable lanes with or without hardware fused multiply-adds, or NEON, chosen at
//! run time.

use super::super::simd::Portable;
#[cfg(target_arch = "x86_64")]
use super::super::simd::{Avx2, Avx512};
use super::{LaneEigen, Want, LANES};

impl LaneEigen<LANES> {
    /// Eigenvalues and vectors of the [`LANES`] matrices in `a`. Afterwards `ok(j)` tells
    /// whether lane j converged, `values(j)` gives its eigenvalues descending (ties in
    /// index order) and `vector(j, i)` the unit vector of the i-th.
    pub(crate) fn solve(&mut self, want: Want<'_>) {
        #[cfg(target_arch = "x86_64")]
        {
            if let Some(s) = Avx512::detect() {
                // SAFETY: the token exists only if the CPU has AVX-512F.
                return unsafe { self.solve_avx512(s, want) };
            }
            if let Some(s) = Avx2::detect() {
                // SAFETY: the token exists only if the CPU has AVX2 and FMA.
                return unsafe { self.solve_avx2(s, want) };
            }
            if crate::cpu::fma() {
                // SAFETY: the CPU has FMA (`cpu::fma` checks it).
                return unsafe { self.solve_portable_fma(want) };
            }
        }
        #[cfg(target_arch = "aarch64")]
        if crate::cpu::path() == crate::cpu::Path::Neon {
            return self.run(super::super::simd::Neon, want);
        }
        self.run(Portable, want)
    }

    /// The portable lanes with hardware fused multiply-adds: what `PTS_SIMD=portable` runs
    /// on an x86 CPU with FMA (`f64::mul_add` is otherwise a library call).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "fma")]
    fn solve_portable_fma(&mut self, want: Want<'_>) {
        self.run(Portable, want)
    }

    /// [`LaneEigen::run`] compiled for AVX-512F.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    fn solve_avx512(&mut self, s: Avx512, want: Want<'_>) {
        self.run(s, want)
    }

    /// [`LaneEigen::run`] compiled for AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn solve_avx2(&mut self, s: Avx2, want: Want<'_>) {
        self.run(s, want)
    }
}

impl LaneEigen<1> {
    /// [`LaneEigen::solve`] of one matrix: the same arithmetic as its lane in a batch.
    pub(crate) fn solve(&mut self, want: Want<'_>) {
        #[cfg(target_arch = "x86_64")]
        {
            if crate::cpu::fma() {
                // SAFETY: the CPU has FMA (`cpu::fma` checks it).
                return unsafe { self.solve_fma(want) };
            }
        }
        self.run(Portable, want)
    }

    /// The portable code with hardware fused multiply-adds (`f64::mul_add` is otherwise a
    /// library call).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "fma")]
    fn solve_fma(&mut self, want: Want<'_>) {
        self.run(Portable, want)
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::{load, sym};
    use super::super::LaneView;
    use super::*;

    #[test]
    fn instruction_sets_agree() {
        let n = 12;
        let fill = |eig: &mut LaneEigen<LANES>| {
            for j in 0..LANES {
                load(eig, j, &sym(n, 900 + j as u64));
            }
        };
        let mut portable = LaneEigen::<LANES>::new(n);
        fill(&mut portable);
        portable.run(Portable, Want::All);
        let mut fast = LaneEigen::<LANES>::new(n);
        fill(&mut fast);
        fast.solve(Want::All);
        #[cfg(target_arch = "x86_64")]
        if let Some(avx2) = super::super::super::simd::Avx2::detect() {
            let mut other = LaneEigen::<LANES>::new(n);
            fill(&mut other);
            // SAFETY: the token proves AVX2 and FMA.
            unsafe { other.solve_avx2(avx2, Want::All) };
            assert_eq!(other.values, portable.values);
            assert_eq!(other.z, portable.z);
        }
        #[cfg(target_arch = "aarch64")]
        {
            let mut other = LaneEigen::<LANES>::new(n);
            fill(&mut other);
            other.run(super::super::super::simd::Neon, Want::All);
            assert_eq!(other.values, portable.values);
            assert_eq!(other.z, portable.z);
        }
        let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
        for j in 0..LANES {
            assert!(portable.ok(j) && fast.ok(j));
            for (u, v) in portable.values(j).iter().zip(fast.values(j)) {
                assert!((u - v).abs() < 1e-13, "{u} vs {v}");
            }
            for i in 0..n {
                portable.vector(j, i, &mut a);
                fast.vector(j, i, &mut b);
                let dot: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
                assert!(
                    (dot.abs() - 1.0).abs() < 1e-10,
                    "lane {j} vector {i}: {dot}"
                );
            }
        }
    }
}
