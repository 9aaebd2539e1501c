//! RSST throughput (samples/s) on 100,000 samples, default options, for 10×10 and 30×30 (and
//! fast mode at 30×30); the PTS of one sit-up episode.
#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use pts::encode::{encode, ChannelSpec};
use pts::peaks::PeakParams;
use pts::rsst::{rsst, Method, RsstParams};

/// A reproducible piecewise signal: regime changes every 2,000 samples plus LCG noise.
pub fn bench_signal(n: usize) -> Vec<f64> {
    let mut seed = 12345u64;
    (0..n)
        .map(|i| {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let noise = ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5;
            let regime = (i / 2000) % 3;
            let t = i as f64;
            let base = match regime {
                0 => (0.05 * t).sin(),
                1 => 2.0 * (0.2 * t).sin() + 1.0,
                _ => 0.5 * (0.01 * t).cos() - 0.5,
            };
            base + 0.1 * noise
        })
        .collect()
}

fn rsst_throughput(c: &mut Criterion) {
    let n = 100_000;
    let x = bench_signal(n);
    let mut group = c.benchmark_group("rsst_100k");
    group.throughput(Throughput::Elements(n as u64));
    group.sample_size(10);
    for (n_r, n_c) in [(10usize, 10usize), (30, 30)] {
        let p = RsstParams::new(n_r, n_c);
        group.bench_function(format!("{n_r}x{n_c}"), |b| {
            b.iter(|| rsst(black_box(&x), &p).expect("valid input"))
        });
    }
    // Fast mode (approximate, checked per block; exact where unsure) at 30×30.
    let mut fast = RsstParams::new(30, 30);
    fast.method = Method::Fast { rank: 4 };
    group.bench_function("30x30_fast", |b| {
        b.iter(|| rsst(black_box(&x), &fast).expect("valid input"))
    });
    group.finish();
}

fn pts_episode(c: &mut Criterion) {
    // One 11-sensor, 240-sample episode with the sit-up specs of paper Table I (simulation).
    let table_i: [(usize, usize); 11] = [
        (8, 8),
        (6, 6),
        (8, 8),
        (8, 6),
        (10, 10),
        (10, 10),
        (10, 10),
        (10, 10),
        (10, 10),
        (8, 4),
        (16, 4),
    ];
    let x = bench_signal(240 * 11);
    let chans: Vec<&[f64]> = x.chunks(240).collect();
    let specs: Vec<ChannelSpec> = table_i
        .iter()
        .map(|&(n_r, n_c)| ChannelSpec {
            rsst: RsstParams::new(n_r, n_c),
            peaks: PeakParams {
                window: n_r,
                threshold: 0.1,
            },
        })
        .collect();
    let mut group = c.benchmark_group("pts_episode");
    group.throughput(Throughput::Elements(240 * 11));
    group.bench_function("situp_11x240", |b| {
        b.iter(|| encode(black_box(&chans), &specs).expect("valid input"))
    });
    group.finish();
}

criterion_group!(benches, rsst_throughput, pts_episode);
criterion_main!(benches);
