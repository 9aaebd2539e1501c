//! Which instruction-set path the kernels take: the one place that asks the CPU.
//!
//! On x86-64 the kernels have three paths: AVX-512, AVX2 (with FMA) and portable Rust; on
//! aarch64 two: NEON (the explicit lanes of the eigensolver; the other kernels are the
//! portable code, which the compiler vectorises for NEON anyway) and portable; every other
//! target runs portable Rust. Each dispatch site asks this module rather than the CPU, so one
//! setting forces a path for the whole core:
//!
//! `PTS_SIMD=avx512 | avx2 | neon | portable` (read once, at the first kernel call) caps the
//! path; unset, empty or `native` means the best the CPU has. A cap above the CPU's best gives
//! the CPU's best; another architecture's path gives portable. All paths give the same bits
//! (the kernels use the same operations in the same order), so the setting changes speed
//! only; it exists to measure and compare the paths.
//!
//! On x86 the portable path is still compiled with hardware FMA where the CPU has it (as
//! aarch64 always has), so it approximates what an aarch64 machine runs.

use std::sync::OnceLock;

/// An instruction-set path, ordered from the most portable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Path {
    /// Plain Rust, any CPU.
    Portable,
    /// NEON (aarch64).
    Neon,
    /// AVX2 and FMA (x86-64).
    Avx2,
    /// AVX-512F (x86-64).
    Avx512,
}

impl Path {
    /// The name `PTS_SIMD` takes.
    pub fn name(self) -> &'static str {
        match self {
            Path::Portable => "portable",
            Path::Neon => "neon",
            Path::Avx2 => "avx2",
            Path::Avx512 => "avx512",
        }
    }

    /// Parses a `PTS_SIMD` value; `None` means no cap (unset, empty or `native`).
    pub fn parse(s: &str) -> Result<Option<Path>, String> {
        match s.trim().to_ascii_lowercase().as_str() {
            "" | "native" => Ok(None),
            "portable" => Ok(Some(Path::Portable)),
            "neon" => Ok(Some(Path::Neon)),
            "avx2" => Ok(Some(Path::Avx2)),
            "avx512" => Ok(Some(Path::Avx512)),
            other => Err(format!(
                "PTS_SIMD={other:?} is not one of native, avx512, avx2, neon, portable"
            )),
        }
    }
}

/// The best path this CPU supports.
pub fn detected() -> Path {
    #[cfg(target_arch = "x86_64")]
    {
        // AVX-512 implies the AVX2 tier too, so a cap of avx2 on it is sound.
        let avx2 = std::arch::is_x86_feature_detected!("avx2")
            && std::arch::is_x86_feature_detected!("fma");
        if avx2 && std::arch::is_x86_feature_detected!("avx512f") {
            return Path::Avx512;
        }
        if avx2 {
            return Path::Avx2;
        }
    }
    #[cfg(target_arch = "aarch64")]
    return Path::Neon;
    #[allow(unreachable_code)]
    Path::Portable
}

/// The path a run with `cap` takes on a CPU whose best is `best`.
fn capped(best: Path, cap: Path) -> Path {
    let x86 = |p: Path| matches!(p, Path::Avx2 | Path::Avx512);
    match (best, cap) {
        (Path::Neon, c) if x86(c) => Path::Neon,
        (b, Path::Neon) if b != Path::Neon => Path::Portable,
        (b, c) => b.min(c),
    }
}

/// What `PTS_SIMD` asked for: `Ok(None)` for no cap, `Err` (with the message) for a value
/// that is not a path, which is then ignored.
pub fn requested() -> &'static Result<Option<Path>, String> {
    static REQUESTED: OnceLock<Result<Option<Path>, String>> = OnceLock::new();
    REQUESTED.get_or_init(|| match std::env::var("PTS_SIMD") {
        Ok(v) => Path::parse(&v),
        Err(std::env::VarError::NotPresent) => Ok(None),
        Err(std::env::VarError::NotUnicode(v)) => Err(format!("PTS_SIMD={v:?} is not UTF-8")),
    })
}

/// The path the kernels take: the CPU's best, capped by `PTS_SIMD`.
pub fn path() -> Path {
    static PATH: OnceLock<Path> = OnceLock::new();
    *PATH.get_or_init(|| match requested() {
        Ok(Some(cap)) => capped(detected(), *cap),
        _ => detected(),
    })
}

/// True where the AVX-512F kernels may run (the CPU has it and the cap allows it).
#[cfg(target_arch = "x86_64")]
#[inline]
pub(crate) fn avx512() -> bool {
    path() >= Path::Avx512
}

/// True where the AVX2 + FMA kernels may run.
#[cfg(target_arch = "x86_64")]
#[inline]
pub(crate) fn avx2() -> bool {
    path() >= Path::Avx2
}

/// True where the byte-compare AVX-512 kernels (BW, VL, POPCNT on top of AVX-512F) may run.
#[cfg(target_arch = "x86_64")]
#[inline]
pub(crate) fn avx512_bytes() -> bool {
    avx512()
        && std::arch::is_x86_feature_detected!("avx512bw")
        && std::arch::is_x86_feature_detected!("avx512vl")
        && std::arch::is_x86_feature_detected!("popcnt")
}

/// True where the portable code may be compiled with hardware FMA (x86 with FMA; on aarch64
/// FMA is always there).
#[cfg(target_arch = "x86_64")]
#[inline]
pub(crate) fn fma() -> bool {
    std::arch::is_x86_feature_detected!("fma")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_every_name_and_refuses_others() {
        assert_eq!(Path::parse("AVX2"), Ok(Some(Path::Avx2)));
        assert_eq!(Path::parse(" portable "), Ok(Some(Path::Portable)));
        assert_eq!(Path::parse("avx512"), Ok(Some(Path::Avx512)));
        assert_eq!(Path::parse("native"), Ok(None));
        assert_eq!(Path::parse(""), Ok(None));
        assert!(Path::parse("sse4").is_err());
        for p in [Path::Portable, Path::Neon, Path::Avx2, Path::Avx512] {
            assert_eq!(Path::parse(p.name()), Ok(Some(p)));
        }
    }

    #[test]
    fn the_path_never_exceeds_the_cpu() {
        assert!(path() <= detected());
        use Path::*;
        assert_eq!(capped(Avx512, Avx2), Avx2);
        assert_eq!(capped(Avx2, Avx512), Avx2);
        assert_eq!(capped(Avx512, Portable), Portable);
        assert_eq!(capped(Avx512, Neon), Portable);
        assert_eq!(capped(Neon, Avx512), Neon);
        assert_eq!(capped(Neon, Portable), Portable);
        assert_eq!(capped(Portable, Neon), Portable);
    }
}
