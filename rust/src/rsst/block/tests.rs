//! The routes of [`BlockSolver`] against each other: SmallEigen and faer, the lifted BᵀB and
//! B·Bᵀ, the staged lane route and the scalar solver, batched and single calls.

use super::super::lanes::LANES;
use super::super::params::{LRule, RsstParams};
use super::{BlockFeatures, BlockSolver, BATCH};

#[test]
fn small_solver_agrees_with_faer() {
    let x: Vec<f64> = (0..80)
        .map(|i| ((i * 13 % 7) as f64).cos() + 0.03 * i as f64)
        .collect();
    for (n_r, n_c) in [(2, 1), (3, 5), (8, 4), (10, 10), (16, 4), (30, 30)] {
        let mut p = RsstParams::new(n_r, n_c);
        p.l_rule = LRule::Fixed(n_r.min(n_c).min(4));
        let mut a = BlockSolver::with_solver(n_r, n_c, true);
        let mut b = BlockSolver::with_solver(n_r, n_c, false);
        let (mut fa, mut fb) = (BlockFeatures::default(), BlockFeatures::default());
        for k in [0, 5, 17] {
            a.decompose(&x, k, 1.0, &p, &mut fa).expect("small");
            b.decompose(&x, k, 1.0, &p, &mut fb).expect("faer");
            assert_eq!(fa.l, fb.l);
            for i in 0..fa.l {
                assert!((fa.sigma[i] - fb.sigma[i]).abs() < 1e-9 * fb.sigma[0]);
                let dot: f64 = (0..n_r)
                    .map(|r| fa.u[i * n_r + r] * fb.u[i * n_r + r])
                    .sum();
                assert!(
                    (dot.abs() - 1.0).abs() < 1e-8,
                    "{n_r}x{n_c} k={k} i={i}: {dot}"
                );
            }
        }
    }
}

#[test]
fn lifted_route_agrees_with_the_row_gram_matrix() {
    // Generic signal (lifted vectors) and a near-sinusoid (σ beyond the first two tiny:
    // the fixed-l blocks take the direct fallback), through single and batched calls.
    let generic: Vec<f64> = (0..90)
        .map(|i| ((i * 13 % 7) as f64).cos() + 0.03 * i as f64)
        .collect();
    let sine: Vec<f64> = (0..90)
        .map(|i| (0.3 * i as f64).sin() + 1e-9 * ((i * 7 % 5) as f64))
        .collect();
    for x in [&generic, &sine] {
        for (n_r, n_c) in [(6, 5), (8, 4), (16, 4), (10, 3)] {
            for rule in [LRule::Tangent, LRule::Fixed(n_c)] {
                let mut p = RsstParams::new(n_r, n_c);
                p.l_rule = rule;
                let mut lifted = BlockSolver::for_params(&p);
                assert!(lifted.lifted.is_some());
                let mut plain = BlockSolver::new(n_r, n_c);
                let mut batch: [BlockFeatures; LANES] =
                    std::array::from_fn(|_| BlockFeatures::default());
                lifted
                    .decompose_batch(x, 20, 1.0, &p, &mut batch)
                    .expect("batch");
                for k in [20, 21, 22, 23, 40] {
                    let (mut fa, mut fb) = (BlockFeatures::default(), BlockFeatures::default());
                    lifted.decompose(x, k, 1.0, &p, &mut fa).expect("lifted");
                    plain.decompose(x, k, 1.0, &p, &mut fb).expect("plain");
                    if k < 24 {
                        assert_eq!(batch[k - 20].u, fa.u, "batch = single");
                    }
                    assert_eq!(fa.l, fb.l);
                    for i in 0..fa.l {
                        assert!((fa.sigma[i] - fb.sigma[i]).abs() < 1e-9 * fb.sigma[0]);
                    }
                    // Same kept subspace: the projectors agree where σ is well above 0.
                    let well = (0..fa.l).all(|i| fb.sigma[i] > 1e-4 * fb.sigma[0]);
                    if well {
                        for r in 0..n_r {
                            for c in 0..n_r {
                                let pa: f64 = (0..fa.l)
                                    .map(|i| fa.u[i * n_r + r] * fa.u[i * n_r + c])
                                    .sum();
                                let pb: f64 = (0..fb.l)
                                    .map(|i| fb.u[i * n_r + r] * fb.u[i * n_r + c])
                                    .sum();
                                assert!((pa - pb).abs() < 1e-8, "{n_r}x{n_c} k={k}");
                            }
                        }
                    }
                }
            }
        }
    }
}

/// The staged lane route (top values, more values, the full route, each stage in lanes
/// of its own) gives what the scalar solver gives, block by block, on a signal whose
/// blocks reach every stage: clean sinusoids (decided from two values), noise (more
/// values or the whole spectrum) and a constant stretch (a zero Gram matrix).
#[test]
fn staged_lane_route_agrees_with_the_scalar_solver() {
    let mut seed = 99u64;
    let x: Vec<f64> = (0..400)
        .map(|i| {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let noise = ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5;
            match (i / 100) % 4 {
                0 => (0.3 * i as f64).sin() + 0.01 * noise,
                1 => noise,
                2 => 0.0,
                _ => 0.5 * (0.05 * i as f64).cos() + 0.2 * noise,
            }
        })
        .collect();
    for n in [4usize, 6, 10, 16] {
        let p = RsstParams::new(n, n);
        let mut lanes = BlockSolver::for_params(&p);
        let mut scalar = BlockSolver::new(n, n);
        let blocks = x.len() - 2 * n + 2;
        let mut k = 0;
        while k < blocks {
            let count = BATCH.min(blocks - k);
            let mut batch: [BlockFeatures; BATCH] =
                std::array::from_fn(|_| BlockFeatures::default());
            lanes
                .decompose_batch(&x, k, 1.0, &p, &mut batch[..count])
                .expect("batch");
            for (j, got) in batch[..count].iter().enumerate() {
                let mut want = BlockFeatures::default();
                scalar
                    .decompose(&x, k + j, 1.0, &p, &mut want)
                    .expect("scalar");
                assert_eq!(got.degenerate, want.degenerate, "n={n} block {}", k + j);
                if want.degenerate {
                    continue;
                }
                assert_eq!(got.l, want.l, "n={n} block {}", k + j);
                for i in 0..got.l {
                    assert!((got.sigma[i] - want.sigma[i]).abs() < 1e-10 * want.sigma[0]);
                }
                // The same kept subspace where σ_l is well clear of σ_{l+1} (always, here,
                // or the lane route would have declined): projectors agree.
                for r in 0..n {
                    for c in 0..n {
                        let proj = |f: &BlockFeatures| -> f64 {
                            (0..f.l).map(|i| f.u[i * n + r] * f.u[i * n + c]).sum()
                        };
                        assert!(
                            (proj(got) - proj(&want)).abs() < 1e-8,
                            "n={n} block {}",
                            k + j
                        );
                    }
                }
            }
            k += count;
        }
    }
}

#[test]
fn decomposition_reproduces_the_gram_matrix() {
    let x: Vec<f64> = (0..40)
        .map(|i| ((i * 7 % 11) as f64).sin() + 0.1 * i as f64)
        .collect();
    let mut p = RsstParams::new(5, 4);
    p.l_rule = LRule::Fixed(4);
    let mut solver = BlockSolver::new(5, 4);
    let mut f = BlockFeatures::default();
    solver
        .decompose(&x, 3, 1.0, &p, &mut f)
        .expect("decomposes");
    assert_eq!(f.l, 4);
    // B·Bᵀ = Σ σ_i² u_i u_iᵀ (rank 4 ≤ n_r = 5).
    for i in 0..5 {
        for j in 0..5 {
            let direct: f64 = (0..4).map(|c| x[3 + c + i] * x[3 + c + j]).sum();
            let recon: f64 = (0..4)
                .map(|q| f.sigma[q].powi(2) * f.u[q * 5 + i] * f.u[q * 5 + j])
                .sum();
            assert!((direct - recon).abs() < 1e-9, "{direct} vs {recon}");
        }
    }
}
