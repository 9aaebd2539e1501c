//! The joint cost of a segment of a few channels under a Gaussian model with a full covariance
//! of the channels' AR(p) innovations, in O(d²·p²) per segment from prefix sums.
//!
//! Each channel `i` is fitted on its own by least squares,
//! `x_{i,t} = c_i + Σ_k φ_{ik} x_{i,t-k} + e_{i,t}` (as in [`ArCost`](super::ar_cost::ArCost));
//! the segment then costs
//! `m · ln det Σ̂` with `Σ̂ = EᵀE / (m − p − 1)` the covariance of the innovations over the
//! `m` residual times. With one channel this is the AR cost. A change of the channels'
//! correlation alone (same marginals) changes `det Σ̂` and is seen; the per-channel sum of costs
//! is blind to it.

use super::ar_cost::{cholesky_forward, CHECK_EVERY};
use crate::error::Result;
use crate::interrupt::Checker;

/// Prefix sums of `z_{i,t} z_{j,t}ᵀ` for every pair of channels `i ≤ j`, where
/// `z_{i,t} = (1, x_{i,t-1}, …, x_{i,t-p}, x_{i,t})`.
#[derive(Debug, Clone)]
pub(crate) struct FullCost {
    d: usize,
    order: usize,
    /// Values per time step: pairs · k², k = p + 2.
    stride: usize,
    sums: Vec<f64>,
    /// Smallest innovation variance of each channel (conditional variances are floored there).
    floors: Vec<f64>,
}

/// Index of the pair `i ≤ j` of `d` channels in row-major upper-triangle order.
fn pair(i: usize, j: usize, d: usize) -> usize {
    i * d - i * (i + 1) / 2 + j
}

impl FullCost {
    /// [`FullCost::checked`] without interruption (tests).
    #[cfg(test)]
    pub(crate) fn new(x: &[Vec<f64>], order: usize) -> Self {
        Self::checked(x, order, &mut Checker::default()).expect("no interrupt hook in tests")
    }

    /// Prefix sums of the equal-length channels `x` (1 ..= 4 of them) for AR order `order`.
    /// O(n·d²·p²) time and memory; `interrupt` is checked every [`CHECK_EVERY`] samples.
    pub(crate) fn checked(x: &[Vec<f64>], order: usize, interrupt: &mut Checker) -> Result<Self> {
        let d = x.len();
        let n = x.first().map_or(0, Vec::len);
        let k = order + 2;
        let pairs = d * (d + 1) / 2;
        let stride = pairs * k * k;
        let mut sums = vec![0.0; (n + 1) * stride];
        let mut z = vec![0.0; d * k];
        for t in 0..n {
            if t % CHECK_EVERY == 0 {
                interrupt.check()?;
            }
            let (head, tail) = sums.split_at_mut((t + 1) * stride);
            let prev = &head[t * stride..];
            let row = &mut tail[..stride];
            if t < order {
                row.copy_from_slice(prev);
                continue;
            }
            for (i, xi) in x.iter().enumerate() {
                let zi = &mut z[i * k..(i + 1) * k];
                zi[0] = 1.0;
                for l in 1..=order {
                    zi[l] = xi[t - l];
                }
                zi[k - 1] = xi[t];
            }
            for i in 0..d {
                for j in i..d {
                    let base = pair(i, j, d) * k * k;
                    for a in 0..k {
                        let za = z[i * k + a];
                        for b in 0..k {
                            let idx = base + a * k + b;
                            row[idx] = prev[idx] + za * z[j * k + b];
                        }
                    }
                }
            }
        }
        let floors = x
            .iter()
            .map(|xi| {
                let msd = if xi.len() > 1 {
                    xi.windows(2).map(|w| (w[1] - w[0]).powi(2)).sum::<f64>()
                        / (xi.len() - 1) as f64
                } else {
                    0.0
                };
                (1e-12 * msd).max(1e-300)
            })
            .collect();
        Ok(FullCost {
            d,
            order,
            stride,
            sums,
            floors,
        })
    }

    /// Cost of the segment `[a, b)` (`a < b ≤ n`): `m · ln det Σ̂`; 0 for a segment with no
    /// residual beyond the p + 1 coefficients.
    pub(crate) fn cost(&self, a: usize, b: usize) -> f64 {
        self.cost_plus(a, b, &[0.0; MAX_CHANNELS])
    }

    /// `m · ln det(Σ̂ + diag(add))`: the cost with each channel's innovation variance raised
    /// by `add[i]` ≥ 0.
    pub(crate) fn cost_plus(&self, a: usize, b: usize, add: &[f64; MAX_CHANNELS]) -> f64 {
        let p = self.order;
        let k = p + 2;
        let q = p + 1;
        let d = self.d;
        let start = (a + p).min(b);
        let lo = &self.sums[start * self.stride..(start + 1) * self.stride];
        let hi = &self.sums[b * self.stride..(b + 1) * self.stride];
        let m = hi[0] - lo[0];
        if m <= q as f64 {
            return 0.0;
        }
        let block = |i: usize, j: usize, r: usize, c: usize| {
            let idx = pair(i, j, d) * k * k + r * k + c;
            hi[idx] - lo[idx]
        };
        // Coefficients of each channel's own regression.
        let mut coef = [[0.0f64; 8]; 4];
        for (i, ci) in coef.iter_mut().enumerate().take(d) {
            let mut s = [0.0f64; 64];
            for r in 0..k {
                for c in 0..k {
                    s[r * k + c] = block(i, i, r, c);
                }
            }
            solve(&mut s, k, q, ci);
        }
        // Innovation covariance E_ij = Σ (y_i − X_i b_i)(y_j − X_j b_j).
        let mut cov = [0.0f64; 16];
        for i in 0..d {
            for j in i..d {
                let (bi, bj) = (&coef[i], &coef[j]);
                let mut v = block(i, j, q, q);
                for r in 0..q {
                    v -= bi[r] * block(i, j, r, q) + bj[r] * block(i, j, q, r);
                    for c in 0..q {
                        v += bi[r] * block(i, j, r, c) * bj[c];
                    }
                }
                let v = v / (m - q as f64) + if i == j { add[i] } else { 0.0 };
                cov[i * d + j] = v;
                cov[j * d + i] = v;
            }
        }
        // ln det by Cholesky, each conditional variance floored at its channel's floor.
        let mut logdet = 0.0;
        for j in 0..d {
            let mut piv = cov[j * d + j];
            for l in 0..j {
                piv -= cov[j * d + l] * cov[j * d + l];
            }
            let piv = piv.max(self.floors[j]);
            let sq = piv.sqrt();
            logdet += piv.ln();
            cov[j * d + j] = sq;
            for i in j + 1..d {
                let mut v = cov[i * d + j];
                for l in 0..j {
                    v -= cov[i * d + l] * cov[j * d + l];
                }
                cov[i * d + j] = v / sq;
            }
        }
        m * logdet
    }
}

/// Least-squares coefficients `A⁻¹ c` (A the leading q×q block of the k×k matrix `s`, c its
/// column q) into `out`, by Cholesky with a relative ridge; a numerically dependent regressor
/// (e.g. the lag of a constant segment) gets coefficient 0.
fn solve(s: &mut [f64; 64], k: usize, q: usize, out: &mut [f64; 8]) {
    // L w = c (shared with the AR cost), then Lᵀ b = w.
    let w = cholesky_forward(s, k, q);
    for i in (0..q).rev() {
        let d = s[i * k + i];
        if d == 0.0 {
            out[i] = 0.0;
            continue;
        }
        let mut v = w[i];
        for l in i + 1..q {
            v -= s[l * k + i] * out[l];
        }
        out[i] = v / d;
    }
}

/// Most channels the full-covariance cost takes.
pub(crate) const MAX_CHANNELS: usize = 4;

#[cfg(test)]
mod tests {
    use super::super::ar_cost::tests::noise;
    use super::super::ar_cost::ArCost;
    use super::*;

    #[test]
    fn one_channel_is_the_ar_cost() {
        let x: Vec<f64> = noise(300, 5)
            .iter()
            .enumerate()
            .map(|(i, v)| v + (i as f64 * 0.03).cos())
            .collect();
        for p in 0..=3 {
            let f = FullCost::new(std::slice::from_ref(&x), p);
            let c = ArCost::new(&x, p);
            for &(a, b) in &[(0, 300), (17, 90), (100, 131)] {
                let (got, want) = (f.cost(a, b), c.cost(a, b));
                assert!((got - want).abs() < 1e-8 * want.abs().max(1.0), "{got} {want}");
            }
        }
    }

    #[test]
    fn matches_the_log_determinant_of_the_residual_covariance() {
        let x0 = noise(200, 1);
        let x1: Vec<f64> = noise(200, 2)
            .iter()
            .zip(&x0)
            .map(|(e, v)| 0.8 * v + e)
            .collect();
        let f = FullCost::new(&[x0.clone(), x1.clone()], 1);
        // Residuals of each channel's AR(1) fit on [20, 150), by the AR cost's own variance.
        let resid = |x: &[f64]| -> Vec<f64> {
            let (a, b) = (20usize, 150usize);
            let ts: Vec<usize> = (a + 1..b).collect();
            let m = ts.len() as f64;
            let (sx, sy) = (
                ts.iter().map(|&t| x[t - 1]).sum::<f64>(),
                ts.iter().map(|&t| x[t]).sum::<f64>(),
            );
            let sxx: f64 = ts.iter().map(|&t| x[t - 1] * x[t - 1]).sum();
            let sxy: f64 = ts.iter().map(|&t| x[t - 1] * x[t]).sum();
            let phi = (m * sxy - sx * sy) / (m * sxx - sx * sx);
            let c = (sy - phi * sx) / m;
            ts.iter().map(|&t| x[t] - c - phi * x[t - 1]).collect()
        };
        let (e0, e1) = (resid(&x0), resid(&x1));
        let m = e0.len() as f64;
        let s = |u: &[f64], v: &[f64]| u.iter().zip(v).map(|(a, b)| a * b).sum::<f64>() / (m - 2.0);
        let det = s(&e0, &e0) * s(&e1, &e1) - s(&e0, &e1).powi(2);
        let want = m * det.ln();
        let got = f.cost(20, 150);
        assert!((got - want).abs() < 1e-8 * want.abs(), "{got} {want}");
    }

    #[test]
    fn a_correlation_flip_is_cheaper_split() {
        let a = noise(400, 3);
        let e = noise(400, 4);
        let b: Vec<f64> = (0..400)
            .map(|t| {
                let s = if t < 200 { 1.0 } else { -1.0 };
                s * a[t] + 0.3 * e[t]
            })
            .collect();
        let f = FullCost::new(&[a, b], 1);
        assert!(f.cost(0, 200) + f.cost(200, 400) + 100.0 < f.cost(0, 400));
        let flat = FullCost::new(&[vec![1.0; 50], vec![2.0; 50]], 1);
        assert!(flat.cost(0, 50).is_finite());
    }
}
