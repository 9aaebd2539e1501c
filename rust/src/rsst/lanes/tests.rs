//! Whole solves: eigenpairs, the top route against the full spectrum, lanes independent of
//! their neighbours and of the width, leading vectors against accumulated ones.

use super::*;

/// A random symmetric n × n matrix (row-major) from `seed`.
pub(super) fn sym(n: usize, seed: u64) -> Vec<f64> {
    let mut s = seed;
    let mut next = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((s >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    };
    let mut a = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..=i {
            let v = next();
            a[i * n + j] = v;
            a[j * n + i] = v;
        }
    }
    a
}

/// Matrix `m` (row-major) into lane `j` of `eig`'s input.
pub(super) fn load<const W: usize>(eig: &mut LaneEigen<W>, j: usize, m: &[f64]) {
    for (slot, v) in eig.a.iter_mut().zip(m) {
        slot[j] = *v;
    }
}

#[test]
fn eigenpairs_of_every_lane_satisfy_a_v_equals_lambda_v() {
    for n in [1usize, 2, 3, 5, 10, 17, 30] {
        let mats: Vec<Vec<f64>> = (0..LANES)
            .map(|j| sym(n, 7 + j as u64 + 100 * n as u64))
            .collect();
        let mut eig = LaneEigen::<LANES>::new(n);
        for (j, m) in mats.iter().enumerate() {
            load(&mut eig, j, m);
        }
        eig.solve(Want::All);
        let mut v = vec![0.0; n];
        for (j, m) in mats.iter().enumerate() {
            assert!(eig.ok(j));
            let vals = eig.values(j);
            assert!(vals.windows(2).all(|w| w[0] >= w[1]));
            let trace: f64 = (0..n).map(|i| m[i * n + i]).sum();
            assert!((vals.iter().sum::<f64>() - trace).abs() < 1e-12 * n as f64);
            for i in 0..n {
                eig.vector(j, i, &mut v);
                let norm: f64 = v.iter().map(|x| x * x).sum();
                assert!((norm - 1.0).abs() < 1e-13);
                for r in 0..n {
                    let av: f64 = (0..n).map(|c| m[r * n + c] * v[c]).sum();
                    assert!((av - vals[i] * v[r]).abs() < 1e-13, "n={n} lane={j} i={i}");
                }
            }
        }
    }
}

/// Bᵀ·B of a random n × (n + 3) matrix with singular values spread over two decades.
fn gram(n: usize, seed: u64) -> Vec<f64> {
    let b = sym(n + 3, seed);
    let mut g = vec![0.0; n * n];
    for r in 0..n {
        for c in 0..n {
            g[r * n + c] = (0..n + 3)
                .map(|t| {
                    b[t * (n + 3) + r] * b[t * (n + 3) + c] * (0.8f64).powi(r as i32 + c as i32)
                })
                .sum();
        }
    }
    g
}

/// The top route's values are the QL route's to rounding; a second solve from the loaded
/// tridiagonal forms with the first values carried over gives the same bits as from
/// scratch, and as width 1.
#[test]
fn top_values_match_the_full_spectrum_and_carry_over() {
    for n in [4usize, 10, 30] {
        let mats: Vec<Vec<f64>> = (0..LANES).map(|j| gram(n, 40 + j as u64)).collect();
        let mut full = LaneEigen::<LANES>::new(n);
        let mut top = LaneEigen::<LANES>::new(n);
        for (j, m) in mats.iter().enumerate() {
            load(&mut full, j, m);
            load(&mut top, j, m);
        }
        full.solve(Want::All);
        let never = TopRule::Never;
        top.solve(Want::Top(3, never));
        let mut found = 0;
        for j in 0..LANES {
            assert!(!top.ok(j) && full.ok(j));
            if !top.undecided(j) {
                continue; // a failed start: left to the full route
            }
            found += 1;
            let norm = full.values(j)[0];
            for i in 0..3 {
                let (got, want) = (top.topv[i][j], full.values(j)[i]);
                assert!(
                    (got - want).abs() < 1e-13 * norm,
                    "n={n} lane={j} i={i}: {got} vs {want}"
                );
            }
        }
        assert!(found >= LANES - 2, "n={n}: {found}");
        // Two more values, from the forms and the three found, in another workspace …
        let mut later = LaneEigen::<LANES>::new(n);
        for j in 0..LANES {
            later.load_reduced_lane(LANES - 1 - j, Some((&top, j)), 3);
        }
        later.keep_reduction(3);
        later.solve(Want::Top(5, never));
        // … equal a from-scratch solve of five, and a lone one.
        let mut fresh = LaneEigen::<LANES>::new(n);
        for (j, m) in mats.iter().enumerate() {
            load(&mut fresh, j, m);
        }
        fresh.solve(Want::Top(5, never));
        let mut alone = LaneEigen::<1>::new(n);
        load(&mut alone, 0, &mats[2]);
        alone.solve(Want::Top(3, never));
        alone.keep_reduction(3);
        alone.solve(Want::Top(5, never));
        let five = 5.min(n);
        for j in (0..LANES).filter(|&j| top.undecided(j) && fresh.undecided(j)) {
            for i in 0..five {
                assert_eq!(
                    later.topv[i][LANES - 1 - j].to_bits(),
                    fresh.topv[i][j].to_bits()
                );
                let norm = full.values(j)[0];
                assert!((fresh.topv[i][j] - full.values(j)[i]).abs() < 1e-13 * norm);
            }
        }
        if top.undecided(2) && fresh.undecided(2) {
            for i in 0..five {
                assert_eq!(alone.topv[i][0].to_bits(), fresh.topv[i][2].to_bits());
            }
        }
    }
}

/// A matrix gets the same bits alone (width 1, as the stream solves it), in lane 0 of an
/// otherwise empty batch, and among other matrices.
#[test]
fn a_lane_does_not_depend_on_its_neighbours_or_the_width() {
    for n in [4usize, 9, 30] {
        let m = sym(n, 3 + n as u64);
        let mut alone = LaneEigen::<1>::new(n);
        load(&mut alone, 0, &m);
        alone.solve(Want::All);
        let mut lonely = LaneEigen::<LANES>::new(n);
        load(&mut lonely, 0, &m);
        lonely.solve(Want::All);
        let mut crowd = LaneEigen::<LANES>::new(n);
        for j in 0..LANES {
            load(&mut crowd, j, &sym(n, 50 + j as u64));
        }
        load(&mut crowd, 5, &m);
        crowd.solve(Want::All);
        assert_eq!(alone.values(0), crowd.values(5));
        assert_eq!(alone.values(0), lonely.values(0));
        let (mut a, mut b, mut c) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for i in 0..n {
            alone.vector(0, i, &mut a);
            crowd.vector(5, i, &mut b);
            lonely.vector(0, i, &mut c);
            assert_eq!(a, b);
            assert_eq!(a, c);
        }
    }
}

/// The leading vectors by twisted factorisations are those of the full accumulation (up
/// to sign), alone and in a batch alike.
#[test]
fn leading_vectors_match_the_accumulated_ones() {
    for n in [17usize, 30] {
        let mats: Vec<Vec<f64>> = (0..LANES).map(|j| sym(n, 300 + j as u64)).collect();
        let mut all = LaneEigen::<LANES>::new(n);
        let mut top = LaneEigen::<LANES>::new(n);
        for (j, m) in mats.iter().enumerate() {
            load(&mut all, j, m);
            load(&mut top, j, m);
        }
        all.solve(Want::All);
        let three = |_: &[f64]| 3;
        top.solve(Want::Leading(&three));
        let mut alone = LaneEigen::<1>::new(n);
        load(&mut alone, 0, &mats[7]);
        alone.solve(Want::Leading(&three));
        let (mut a, mut b, mut c) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for j in 0..LANES {
            assert!(top.ok(j), "lane {j}");
            // Root-free QL (values only) and QL with rotations: the same values to rounding.
            for (u, v) in top.values(j).iter().zip(all.values(j)) {
                assert!((u - v).abs() < 1e-13, "n={n} lane={j}: {u} vs {v}");
            }
            for i in 0..3 {
                all.vector(j, i, &mut a);
                top.vector(j, i, &mut b);
                let dot: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
                assert!(
                    (dot.abs() - 1.0).abs() < 1e-10,
                    "n={n} lane={j} i={i}: {dot}"
                );
                if j == 7 {
                    alone.vector(0, i, &mut c);
                    assert_eq!(b, c);
                }
            }
        }
    }
}

#[test]
fn diagonal_and_zero_matrices_keep_the_axis_basis() {
    let n = 4;
    let mut eig = LaneEigen::<LANES>::new(n);
    let diag = [2.0, 5.0, 5.0, 1.0];
    for i in 0..n {
        eig.a[i * n + i][0] = diag[i];
    }
    eig.solve(Want::All);
    assert!(eig.ok(0) && eig.ok(1));
    assert_eq!(eig.values(0), &[5.0, 5.0, 2.0, 1.0]);
    let mut v = vec![0.0; n];
    eig.vector(0, 0, &mut v);
    assert_eq!(v, [0.0, 1.0, 0.0, 0.0]);
    eig.vector(0, 1, &mut v);
    assert_eq!(v, [0.0, 0.0, 1.0, 0.0]);
    assert_eq!(eig.values(1), &[0.0; 4]);
}
