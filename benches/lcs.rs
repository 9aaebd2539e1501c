//! LCS throughput: one 50×50 pair, and a 200 × 200 many-vs-many matrix of 50-symbol PTS.
#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use pts::lcs::{lcs_len, lcs_len_str, lcs_matrix};

fn random_pts(count: usize, len: usize, alphabet: u32, seed: u64) -> Vec<Vec<u32>> {
    let mut s = seed;
    (0..count)
        .map(|_| {
            (0..len)
                .map(|_| {
                    s = s
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    ((s >> 33) % alphabet as u64) as u32
                })
                .collect()
        })
        .collect()
}

fn lcs_benches(c: &mut Criterion) {
    let seqs = random_pts(200, 50, 11, 1);
    let refs: Vec<&[u32]> = seqs.iter().map(|v| v.as_slice()).collect();
    let mut group = c.benchmark_group("lcs");
    group.throughput(Throughput::Elements(1));
    group.bench_function("pair_50x50", |b| {
        b.iter(|| lcs_len(black_box(refs[0]), black_box(refs[1])))
    });
    // The `pts.lcs_len(str, str)` case: 50 ASCII letters each.
    let strs: Vec<String> = seqs
        .iter()
        .map(|s| s.iter().map(|&c| char::from(b'a' + c as u8)).collect())
        .collect();
    group.bench_function("pair_50x50_str", |b| {
        b.iter(|| lcs_len_str(black_box(&strs[0]), black_box(&strs[1])))
    });
    group.throughput(Throughput::Elements((refs.len() * refs.len()) as u64));
    group.bench_function("matrix_200x200_len50", |b| {
        b.iter(|| lcs_matrix(black_box(&refs), black_box(&refs), Some(1)).expect("no hook"))
    });
    group.finish();
}

criterion_group!(benches, lcs_benches);
criterion_main!(benches);
