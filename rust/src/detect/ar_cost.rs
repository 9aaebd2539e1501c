//! The cost of a segment under a Gaussian AR(p) model with an intercept, in O(p³) per segment
//! from prefix sums.
//!
//! A segment `[a, b)` of a series is fitted by least squares, `x_t = c + Σ_k φ_k x_{t-k} + e_t`
//! for the residual times `t ∈ [a+p, b)` (the lags stay inside the segment), and costs
//! `m · ln σ̂²` with `m = b − a − p` residuals and `σ̂² = RSS / (m − p − 1)`: −2·log-likelihood
//! up to a constant. A split at `t` lowers the total cost by the log-likelihood ratio of "two
//! AR processes" against "one": a change of level, of spread or of dynamics, judged against the
//! series' own autocorrelation (a random walk or an AR(1) is one process, not many steps).

use crate::error::Result;
use crate::interrupt::Checker;

/// Samples between two interrupt checks while prefix sums are built (a few ms of work).
pub(crate) const CHECK_EVERY: usize = 1 << 16;

/// Prefix sums of the outer products of `z_t = (1, x_{t-1}, …, x_{t-p}, x_t)` over residual
/// times, so that any segment's normal equations cost O(p²) to read.
#[derive(Debug, Clone)]
pub(crate) struct ArCost {
    order: usize,
    /// Number of distinct products (the upper triangle of a (p+2)×(p+2) matrix).
    width: usize,
    /// `sums[b·width + i]`: product `i` summed over residual times `t < b`; length (n+1)·width.
    sums: Vec<f64>,
    /// Smallest residual variance (a constant segment would otherwise cost −∞).
    floor: f64,
}

impl ArCost {
    /// [`ArCost::checked`] without interruption (tests).
    #[cfg(test)]
    pub(crate) fn new(x: &[f64], order: usize) -> Self {
        Self::checked(x, order, &mut Checker::default()).expect("no interrupt hook in tests")
    }

    /// Prefix sums of `x` for AR order `order` (≥ 0). O(n·p²) time and memory; `interrupt`
    /// is checked every [`CHECK_EVERY`] samples.
    pub(crate) fn checked(x: &[f64], order: usize, interrupt: &mut Checker) -> Result<Self> {
        let n = x.len();
        let k = order + 2;
        let width = k * (k + 1) / 2;
        let mut sums = vec![0.0; (n + 1) * width];
        let mut z = vec![0.0; k];
        for t in 0..n {
            if t % CHECK_EVERY == 0 {
                interrupt.check()?;
            }
            let (head, tail) = sums.split_at_mut((t + 1) * width);
            let prev = &head[t * width..];
            let row = &mut tail[..width];
            if t < order {
                row.copy_from_slice(prev);
                continue;
            }
            z[0] = 1.0;
            for l in 1..=order {
                z[l] = x[t - l];
            }
            z[k - 1] = x[t];
            let mut idx = 0;
            for i in 0..k {
                for j in i..k {
                    row[idx] = prev[idx] + z[i] * z[j];
                    idx += 1;
                }
            }
        }
        let mean_sq_diff = if n > 1 {
            x.windows(2).map(|w| (w[1] - w[0]).powi(2)).sum::<f64>() / (n - 1) as f64
        } else {
            0.0
        };
        Ok(ArCost {
            order,
            width,
            sums,
            floor: (1e-12 * mean_sq_diff).max(1e-300),
        })
    }

    /// Cost of the segment `[a, b)` (`a < b ≤ n`): `m · ln σ̂²`; 0 for a segment with no
    /// residual beyond the p + 1 coefficients.
    pub(crate) fn cost(&self, a: usize, b: usize) -> f64 {
        self.cost_plus(a, b, 0.0)
    }

    /// The innovation variance σ̂² of the segment `[a, b)` (that of the whole series for
    /// `[0, n)`); 0 for a segment with no residual beyond the p + 1 coefficients.
    pub(crate) fn variance(&self, a: usize, b: usize) -> f64 {
        self.fit(a, b).map_or(0.0, |(_, v)| v)
    }

    /// `m · ln(σ̂² + add)`: the cost with the segment's variance raised by `add` ≥ 0.
    pub(crate) fn cost_plus(&self, a: usize, b: usize, add: f64) -> f64 {
        self.fit(a, b).map_or(0.0, |(m, v)| m * (v + add).ln())
    }

    /// The number of residuals m and the floored innovation variance of `[a, b)`.
    fn fit(&self, a: usize, b: usize) -> Option<(f64, f64)> {
        let p = self.order;
        let k = p + 2;
        let start = (a + p).min(b);
        let lo = &self.sums[start * self.width..(start + 1) * self.width];
        let hi = &self.sums[b * self.width..(b + 1) * self.width];
        let m = hi[0] - lo[0];
        let q = p + 1; // coefficients
        if m <= q as f64 {
            return None;
        }
        // Unpack S (k×k symmetric) = hi − lo; A = S[..q, ..q], c = S[..q, q], yy = S[q, q].
        let mut s = [0.0f64; 64];
        let mut idx = 0;
        for i in 0..k {
            for j in i..k {
                let v = hi[idx] - lo[idx];
                s[i * k + j] = v;
                s[j * k + i] = v;
                idx += 1;
            }
        }
        let yy = s[q * k + q];
        let rss = yy - explained(&mut s, k, q);
        let var = (rss.max(0.0) / (m - q as f64)).max(self.floor);
        Some((m, var))
    }
}

/// `cᵀ A⁻¹ c` for the leading q×q block A of the k×k matrix `s` (row-major) and c its column q:
/// |w|² for the w of [`cholesky_forward`].
fn explained(s: &mut [f64; 64], k: usize, q: usize) -> f64 {
    let w = cholesky_forward(s, k, q);
    w[..q].iter().map(|v| v * v).fold(0.0, |total, v2| total + v2)
}

/// The Cholesky factor L of A + ridge·I (A the leading q×q block of the k×k matrix `s`,
/// row-major; the factor overwrites its lower triangle) and the solution w of L w = c, c the
/// block's column q. The ridge is relative (1e-10 of A's trace): collinear regressors, e.g. the
/// lag of a constant segment, make A singular; a numerically dependent column gets a zero
/// column of L and w = 0 there, so it contributes nothing.
pub(super) fn cholesky_forward(s: &mut [f64; 64], k: usize, q: usize) -> [f64; 8] {
    let trace: f64 = (0..q).map(|i| s[i * k + i]).sum();
    let ridge = 1e-10 * trace.max(1e-300);
    for j in 0..q {
        let mut d = s[j * k + j] + ridge;
        for l in 0..j {
            d -= s[j * k + l] * s[j * k + l];
        }
        if d <= ridge * 1e-6 {
            for i in j..q {
                s[i * k + j] = 0.0;
            }
            continue;
        }
        let d = d.sqrt();
        s[j * k + j] = d;
        for i in j + 1..q {
            let mut v = s[i * k + j];
            for l in 0..j {
                v -= s[i * k + l] * s[j * k + l];
            }
            s[i * k + j] = v / d;
        }
    }
    let mut w = [0.0f64; 8];
    for i in 0..q {
        let d = s[i * k + i];
        if d == 0.0 {
            continue;
        }
        let mut v = s[i * k + q];
        for l in 0..i {
            v -= s[i * k + l] * w[l];
        }
        w[i] = v / d;
    }
    w
}

/// Largest supported AR order (the stack buffers above hold (p+2)² ≤ 64 entries).
pub(crate) const MAX_ORDER: usize = 6;

#[cfg(test)]
pub(super) mod tests {
    use super::*;

    /// Least squares by the normal equations on the segment, written out directly.
    fn reference_cost(x: &[f64], a: usize, b: usize, p: usize) -> f64 {
        let rows: Vec<Vec<f64>> = (a + p..b)
            .map(|t| {
                let mut r = vec![1.0];
                r.extend((1..=p).map(|l| x[t - l]));
                r
            })
            .collect();
        let y: Vec<f64> = (a + p..b).map(|t| x[t]).collect();
        let q = p + 1;
        let mut ata = vec![vec![0.0; q]; q];
        let mut aty = vec![0.0; q];
        for (r, &yv) in rows.iter().zip(&y) {
            for i in 0..q {
                aty[i] += r[i] * yv;
                for j in 0..q {
                    ata[i][j] += r[i] * r[j];
                }
            }
        }
        // Gaussian elimination.
        for i in 0..q {
            let piv = ata[i][i];
            for j in i + 1..q {
                let f = ata[j][i] / piv;
                for l in i..q {
                    ata[j][l] -= f * ata[i][l];
                }
                aty[j] -= f * aty[i];
            }
        }
        let mut beta = vec![0.0; q];
        for i in (0..q).rev() {
            let mut v = aty[i];
            for l in i + 1..q {
                v -= ata[i][l] * beta[l];
            }
            beta[i] = v / ata[i][i];
        }
        let rss: f64 = rows
            .iter()
            .zip(&y)
            .map(|(r, &yv)| (yv - r.iter().zip(&beta).map(|(a, b)| a * b).sum::<f64>()).powi(2))
            .sum();
        let m = (b - a - p) as f64;
        m * (rss / (m - q as f64)).ln()
    }

    /// Uniform noise in [−0.5, 0.5) from a 64-bit LCG (also the full-covariance cost's tests').
    pub(in crate::detect) fn noise(n: usize, seed: u64) -> Vec<f64> {
        let mut s = seed;
        (0..n)
            .map(|_| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((s >> 11) as f64 / (1u64 << 53) as f64) - 0.5
            })
            .collect()
    }

    #[test]
    fn matches_least_squares_on_every_order() {
        let x: Vec<f64> = noise(300, 3)
            .iter()
            .enumerate()
            .map(|(i, v)| v + (i as f64 * 0.05).sin())
            .collect();
        for p in 0..=3 {
            let c = ArCost::new(&x, p);
            for &(a, b) in &[(0, 300), (17, 90), (100, 131), (250, 300)] {
                let got = c.cost(a, b);
                let want = reference_cost(&x, a, b, p);
                assert!(
                    (got - want).abs() < 1e-8 * want.abs().max(1.0),
                    "p={p} [{a},{b}): {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn a_step_is_cheaper_split_and_a_constant_is_finite() {
        let mut x = noise(200, 7);
        for v in &mut x[100..] {
            *v += 3.0;
        }
        let c = ArCost::new(&x, 1);
        assert!(c.cost(0, 100) + c.cost(100, 200) + 50.0 < c.cost(0, 200));
        let flat = vec![2.5; 50];
        let c = ArCost::new(&flat, 1);
        assert!(c.cost(0, 50).is_finite());
    }
}
