//! Longest common subsequence of symbol sequences (paper eqs. 1–3, 11).
//!
//! Lengths use the bit-parallel algorithm of Allison–Dix / Hyyrö (2004): one pass over `b`
//! with the match masks of `a` packed in 64-bit words, O(⌈|a|/64⌉·|b|). A 50-symbol PTS is one
//! word. The subsequence itself comes from the textbook dynamic programme (eq. 3).

use crate::error::{Error, Result};
use crate::lcs_blocks::{lcs_len_bytes, lcs_len_u32, Pattern};
pub use crate::lcs_matrix::{lcs_matrix, lcs_matrix_bytes};
use crate::lcs_short::{lcs_le64_bytes, OneWord};

/// Largest DP table (cells) [`lcs`] builds; beyond it the caller is told to use [`lcs_len`].
pub const MAX_TRACEBACK_CELLS: usize = 200_000_000;

/// |LCS(a, b)|.
pub fn lcs_len(a: &[u32], b: &[u32]) -> usize {
    lcs_len_u32(a, b)
}

/// |LCS(a, b)| of byte sequences.
pub fn lcs_len_u8(a: &[u8], b: &[u8]) -> usize {
    lcs_len_bytes(a, b)
}

/// |LCS(a, b)| of two strings, one symbol per `char`; a short string of byte symbols (the case
/// of a single PTS comparison) takes the allocation-free short kernels.
pub fn lcs_len_str(a: &str, b: &str) -> usize {
    let (a, b) = if a.len() <= b.len() { (a, b) } else { (b, a) };
    // ASCII: bytes are chars, and skipping UTF-8 decoding is a tenth of the call.
    // An ASCII symbol never matches a byte of a multi-byte UTF-8 character (all ≥ 0x80), and
    // symbols that match nothing leave the bit vector unchanged: b may be walked by bytes.
    if a.is_ascii() {
        if a.len() <= 64 {
            return if a.is_empty() {
                0
            } else {
                lcs_le64_bytes(a.as_bytes(), b.as_bytes())
            };
        }
        return lcs_len_bytes(a.as_bytes(), b.as_bytes());
    }
    let mut w = OneWord::<256>::empty();
    if w.fill(a.chars().map(u32::from)) {
        return w.lcs(b.chars().map(u32::from));
    }
    let a: Vec<u32> = a.chars().map(u32::from).collect();
    let b: Vec<u32> = b.chars().map(u32::from).collect();
    lcs_len_u32(&a, &b)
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

/// |LCS(a, b_k)| for every `b_k` in `seqs`.
pub fn lcs_many(a: &[u32], seqs: &[&[u32]]) -> Vec<usize> {
    let mut out = vec![0; seqs.len()];
    lcs_many_into(a, seqs, &mut out);
    out
}

/// |LCS(a, b_k)| for every `b_k` in `seqs`, into `out`.
pub(crate) fn lcs_many_into(a: &[u32], seqs: &[&[u32]], out: &mut [usize]) {
    if a.is_empty() {
        out.iter_mut().for_each(|v| *v = 0);
        return;
    }
    if let Some(w) = OneWord::<256>::new(a.iter().copied()) {
        w.row(seqs, out);
        return;
    }
    let p = Pattern::new(a);
    let (mut v, mut slots) = (Vec::new(), Vec::new());
    for (b, ov) in seqs.iter().zip(out.iter_mut()) {
        *ov = p.lcs(b, &mut v, &mut slots);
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
        let p = Pattern::new(seqs[i]);
        let (mut buf, mut slots) = (Vec::new(), Vec::new());
        for j in i + 1..k {
            let v = p.lcs(seqs[j], &mut buf, &mut slots);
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
pub(crate) mod tests {
    use super::*;
    use crate::lcs_matrix::MultiWord;

    /// |LCS| by the plain dynamic programme: the reference every LCS kernel is tested against.
    pub(crate) fn dp_len<T: PartialEq>(a: &[T], b: &[T]) -> usize {
        let mut prev = vec![0usize; b.len() + 1];
        for x in a {
            let mut cur = vec![0usize; b.len() + 1];
            for (j, y) in b.iter().enumerate() {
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

    /// A 31-bit linear congruential generator for test inputs.
    pub(crate) fn lcg(seed: &mut u64) -> u64 {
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
            (9, 4, 7, 1100),   // lanes kernel beyond 16 words
            (7, 5, 3000, 300), // more symbols than the interleaved tables hold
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
    fn threaded_matrix_equals_the_serial_one() {
        // Enough work for threads (rows of 1–6 words, shares of unequal cost).
        let mut seed = 21u64;
        let seqs: Vec<Vec<u32>> = (0..200)
            .map(|_| {
                let n = (lcg(&mut seed) % 380) as usize;
                (0..n).map(|_| (lcg(&mut seed) % 5) as u32).collect()
            })
            .collect();
        let a: Vec<&[u32]> = seqs.iter().map(|v| v.as_slice()).collect();
        let b = &a[50..];
        let serial = lcs_matrix(&a, b, Some(1)).expect("no hook");
        for threads in [Some(2), Some(3), None] {
            assert_eq!(lcs_matrix(&a, b, threads).expect("no hook"), serial);
        }
        for (i, j) in [(0, 0), (17, 33), (199, 149), (120, 7)] {
            assert_eq!(serial[i * b.len() + j], dp_len(a[i], b[j]));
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
        let mw = MultiWord::new(&ar, 13).expect("fits");
        let mut want = vec![0; 8 * 9];
        mw.fill_portable(&br, 0, &mut want.chunks_mut(9).collect::<Vec<_>>());
        let mut got = vec![0; 8 * 9];
        mw.fill(&br, 0, &mut got.chunks_mut(9).collect::<Vec<_>>());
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
                    for got in crate::lcs_short::x86::kernels(a.as_bytes(), b.as_bytes()) {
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
