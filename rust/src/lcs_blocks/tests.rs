//! The multi-word kernels against the plain dynamic programme, on every path.

use super::*;
use crate::lcs::tests::{dp_len, lcg};

#[test]
fn every_word_count_equals_the_dp() {
    let mut seed = 17u64;
    for &n in &[
        63usize, 64, 65, 127, 128, 129, 200, 511, 512, 513, 600, 1000,
    ] {
        for &alpha in &[2u64, 5, 30, 256, 5000, 1 << 31] {
            let m = n + (lcg(&mut seed) % 40) as usize;
            let a: Vec<u32> = (0..n).map(|_| (lcg(&mut seed) % alpha) as u32).collect();
            let mut b: Vec<u32> = (0..m).map(|_| (lcg(&mut seed) % alpha) as u32).collect();
            b[0] = a[0]; // a common prefix to strip
            let want = dp_len(&a, &b);
            assert_eq!(lcs_len_u32(&a, &b), want, "{n} {alpha}");
            assert_eq!(lcs_len_u32(&b, &a), want, "{n} {alpha}");
            assert_eq!(Pattern::new(&a).lcs_once(&b), want);
            if alpha <= 256 {
                let ab: Vec<u8> = a.iter().map(|&c| c as u8).collect();
                let bb: Vec<u8> = b.iter().map(|&c| c as u8).collect();
                assert_eq!(lcs_len_bytes(&ab, &bb), want, "{n} {alpha}");
                assert_eq!(lcs_len_bytes(&bb, &ab), want, "{n} {alpha}");
            }
        }
    }
}

/// Every path of the byte pass the CPU has (portable, AVX2, AVX-512) equals the DP, at
/// every word count of the one-register kernel and around it.
#[test]
fn every_byte_path_equals_the_dp() {
    #[cfg(not(target_arch = "x86_64"))]
    let tiers = [0u8];
    #[cfg(target_arch = "x86_64")]
    let tiers = {
        use crate::lcs_short::x86::{tier, AVX2, AVX512};
        let mut t = vec![0u8];
        if tier() >= AVX2 {
            t.push(AVX2);
        }
        if tier() == AVX512 {
            t.push(AVX512);
        }
        t
    };
    let mut seed = 29u64;
    for &n in &[
        65usize, 100, 128, 200, 257, 300, 448, 449, 500, 511, 512, 513, 700,
    ] {
        for &alpha in &[2u64, 11, 71, 97, 256] {
            let m = n + (lcg(&mut seed) % 90) as usize;
            let a: Vec<u8> = (0..n).map(|_| (lcg(&mut seed) % alpha) as u8).collect();
            let b: Vec<u8> = (0..m).map(|_| (lcg(&mut seed) % alpha) as u8).collect();
            let want = dp_len(&a, &b);
            for &t in &tiers {
                let (mut tab, mut v) = (Vec::new(), Vec::new());
                assert_eq!(
                    bytes_pass_on(t, &a, &b, &mut tab, &mut v),
                    want,
                    "{n} {alpha} {t}"
                );
            }
        }
    }
}

#[test]
fn ten_thousand_symbols() {
    let mut seed = 3u64;
    let a: Vec<u8> = (0..10_000).map(|_| (lcg(&mut seed) % 20) as u8).collect();
    let b: Vec<u8> = (0..9_000).map(|_| (lcg(&mut seed) % 20) as u8).collect();
    let want = dp_len(&a, &b);
    assert_eq!(lcs_len_bytes(&a, &b), want);
    let a32: Vec<u32> = a.iter().map(|&c| u32::from(c) * 70_001).collect();
    let b32: Vec<u32> = b.iter().map(|&c| u32::from(c) * 70_001).collect();
    assert_eq!(lcs_len_u32(&a32, &b32), want);
}

#[test]
fn affixes_and_edge_cases() {
    assert_eq!(
        strip_affix(b"abcxyz".as_slice(), b"abqz".as_slice()),
        (3, &b"cxy"[..], &b"q"[..])
    );
    assert_eq!(strip_affix(b"aaa".as_slice(), b"aa".as_slice()).0, 2);
    let a: Vec<u8> = (0..300).map(|i| (i % 7) as u8).collect();
    assert_eq!(lcs_len_bytes(&a, &a), 300);
    assert_eq!(lcs_len_bytes(&a, &[]), 0);
    assert_eq!(lcs_len_bytes(&a, &a[5..]), 295);
    let mut m = SymbolMap::default();
    assert_eq!(m.get(5), 0);
    m.reset(3);
    let mut next = 0;
    assert_eq!(m.get_or_insert(u32::MAX, &mut next), 1);
    assert_eq!(m.get_or_insert(0, &mut next), 2);
    assert_eq!(m.get_or_insert(u32::MAX, &mut next), 1);
    assert_eq!((m.get(0), m.get(7)), (2, 0));
}
