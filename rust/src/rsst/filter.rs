//! The noise filter (paper eq. 16) and the normalisation that follow the preliminary score.
//!
//! Both work on ln x̃ = ln x̂ + e_μ·ln|Δμ| + e_σ·ln|Δs|: the factor |Δμ|^e_μ·|Δs|^e_σ of a large
//! signal or a large exponent overflows f64 (1e155² already does), while its logarithm does
//! not, and global or local normalisation only needs differences of logarithms.

use super::contrast::{scaled_contrast, signal_contrasts, Contrast, CHUNK};
use super::params::{NoiseFilter, Normalize, RsstParams, Spread};

/// ln|μ_f − μ_p| and ln|s_f − s_p| of two windows (−inf where the difference is 0).
#[cfg(test)]
fn log_contrast(past: &[f64], future: &[f64], spread: Spread) -> (f64, f64) {
    log_contrast_of(scaled_contrast(past, future, spread), spread)
}

/// The logarithms of [`scaled_contrast`]'s differences, scaled back (−inf for a zero
/// difference or all-zero windows).
fn log_contrast_of(contrast: Contrast, spread: Spread) -> (f64, f64) {
    let Some((dmu, ds, k)) = contrast else {
        return (f64::NEG_INFINITY, f64::NEG_INFINITY);
    };
    let ln_scale = k as f64 * std::f64::consts::LN_2;
    let spread_scale = match spread {
        Spread::Std => ln_scale,
        Spread::Var => 2.0 * ln_scale,
    };
    (dmu.ln() + ln_scale, ds.ln() + spread_scale)
}

/// `e·ln v`, with the convention v^0 = 1 (also for v = 0).
fn pow_log(e: f64, ln_v: f64) -> f64 {
    if e == 0.0 {
        0.0
    } else {
        e * ln_v
    }
}

/// `e` as a small whole exponent (0 … 3), where `v^e` is a few exact-enough multiplications.
fn small_whole(e: f64) -> Option<i32> {
    (e.fract() == 0.0 && (0.0..=3.0).contains(&e)).then_some(e as i32)
}

/// ln x̃ at one t from x̂(t) > 0 and the filter's past and future windows; −inf for x̃ = 0.
///
/// With whole exponents (the defaults are 1 and 1) the factor x̂·|Δμ|^e_μ·|Δs|^e_σ of the
/// scaled windows is formed directly and takes one logarithm; only where that product leaves
/// the normal range (or for fractional exponents) are the three logarithms summed.
pub(crate) fn log_filtered_at(xhat_t: f64, past: &[f64], future: &[f64], p: &RsstParams) -> f64 {
    log_filtered_from(xhat_t, scaled_contrast(past, future, p.spread), p)
}

/// [`log_filtered_at`] from the windows' contrast.
fn log_filtered_from(xhat_t: f64, contrast: Contrast, p: &RsstParams) -> f64 {
    if let (Some(a), Some(b), Some((dmu, ds, k))) =
        (small_whole(p.e_mu), small_whole(p.e_sigma), contrast)
    {
        let prod = xhat_t * dmu.powi(a) * ds.powi(b);
        if prod.is_normal() {
            let spread_k = match p.spread {
                Spread::Std => k,
                Spread::Var => 2 * k,
            };
            let k_total = a * k + b * spread_k;
            return prod.ln() + k_total as f64 * std::f64::consts::LN_2;
        }
    }
    let (ln_dmu, ln_ds) = log_contrast_of(contrast, p.spread);
    let v = xhat_t.ln() + pow_log(p.e_mu, ln_dmu) + pow_log(p.e_sigma, ln_ds);
    if v.is_nan() {
        f64::NEG_INFINITY
    } else {
        v
    }
}

/// ln x̃ for every t: the noise filter applied to the preliminary score `xhat` (len N) of
/// input `x` (len N); −inf where x̃ = 0.
pub(crate) fn log_filtered(xhat: &[f64], x: &[f64], p: &RsstParams) -> Vec<f64> {
    let n = xhat.len();
    let mut out = vec![f64::NEG_INFINITY; n];
    match p.noise_filter {
        NoiseFilter::None => {
            for t in 0..n {
                if xhat[t] > 0.0 {
                    out[t] = xhat[t].ln();
                }
            }
        }
        NoiseFilter::Signal => {
            // Past x[t-n_r..t], future x[t..t+n_r]; 0 where they do not fit.
            // CHUNK t at a time (the same bits as one at a time), the rest one by one.
            let w = p.n_r;
            let end = n.saturating_sub(w) + 1; // t < end
            let mut t = w;
            let mut contrasts = [None; CHUNK];
            while t + CHUNK <= end {
                if xhat[t..t + CHUNK].iter().any(|&v| v > 0.0) {
                    signal_contrasts(x, w, t, p.spread, &mut contrasts);
                    for (j, &c) in contrasts.iter().enumerate() {
                        if xhat[t + j] > 0.0 {
                            out[t + j] = log_filtered_from(xhat[t + j], c, p);
                        }
                    }
                }
                t += CHUNK;
            }
            for t in t..end {
                if xhat[t] > 0.0 {
                    out[t] = log_filtered_at(xhat[t], &x[t - w..t], &x[t..t + w], p);
                }
            }
        }
        NoiseFilter::Score => {
            // MC2 rsstpost.m: half width round(n_r/2) (MATLAB rounds halves up),
            // past xhat[t-h..t], future xhat[t+1..t+1+h].
            let h = p.n_r.div_ceil(2);
            for t in h..n.saturating_sub(h) {
                if xhat[t] > 0.0 {
                    out[t] = log_filtered_at(xhat[t], &xhat[t - h..t], &xhat[t + 1..t + 1 + h], p);
                }
            }
        }
    }
    out
}

/// The normalised score from ln x̃.
pub(crate) fn normalize_log(logs: &[f64], p: &RsstParams) -> Vec<f64> {
    match p.normalize {
        // Saturated at the largest finite double: a score is never inf (|x| near 1e300 and
        // the filter's |Δμ|·|Δs| can exceed the range).
        Normalize::None => logs.iter().map(|v| v.exp().min(f64::MAX)).collect(),
        Normalize::Global => {
            let m = logs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            if m == f64::NEG_INFINITY {
                return vec![0.0; logs.len()];
            }
            logs.iter().map(|&v| ratio(v, m)).collect()
        }
        Normalize::Local => {
            let maxima = running_max(logs, p.n_r + p.n_c);
            logs.iter()
                .zip(maxima)
                .map(|(&v, m)| {
                    if m == f64::NEG_INFINITY {
                        0.0
                    } else {
                        ratio(v, m)
                    }
                })
                .collect()
        }
    }
}

/// exp(v − m) for ln-values v ≤ m; 1 where both are +inf (an exponent so large that the
/// factor is infinite: those samples share the maximum).
pub(crate) fn ratio(v: f64, m: f64) -> f64 {
    if v == m {
        1.0
    } else {
        (v - m).exp()
    }
}

/// `out[t] = max(y[t-h ..= t+h])` clipped to the array, in O(N) (monotone deque).
pub(crate) fn running_max(y: &[f64], h: usize) -> Vec<f64> {
    let n = y.len();
    let mut out = vec![0.0; n];
    let mut dq: std::collections::VecDeque<usize> = std::collections::VecDeque::new();
    let mut next = 0usize; // next index to push
    for (t, o) in out.iter_mut().enumerate() {
        let hi = (t + h).min(n - 1);
        while next <= hi {
            while dq.back().is_some_and(|&b| y[b] <= y[next]) {
                dq.pop_back();
            }
            dq.push_back(next);
            next += 1;
        }
        let lo = t.saturating_sub(h);
        while dq.front().is_some_and(|&f| f < lo) {
            dq.pop_front();
        }
        *o = dq.front().map_or(0.0, |&f| y[f]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn running_max_matches_brute_force() {
        let y: Vec<f64> = (0..50).map(|i| ((i * 37 % 17) as f64) - 3.0).collect();
        for h in [0, 1, 3, 10, 60] {
            let fast = running_max(&y, h);
            for t in 0..y.len() {
                let lo = t.saturating_sub(h);
                let hi = (t + h).min(y.len() - 1);
                let brute = y[lo..=hi].iter().copied().fold(f64::NEG_INFINITY, f64::max);
                assert_eq!(fast[t], brute);
            }
        }
    }

    #[test]
    fn log_contrast_matches_the_direct_formula_and_survives_huge_inputs() {
        let past = [1.0, 2.0, 4.0, 3.0];
        let future = [6.0, 9.0, 5.0, 8.0];
        let (a, b) = log_contrast(&past, &future, Spread::Std);
        // μ_p = 2.5, μ_f = 7; s_p = sqrt(1.25), s_f = sqrt(2.5)
        assert!((a.exp() - 4.5).abs() < 1e-12);
        assert!((b.exp() - (2.5f64.sqrt() - 1.25f64.sqrt())).abs() < 1e-12);
        let big: Vec<f64> = past.iter().map(|v| v * 1e200).collect();
        let bigf: Vec<f64> = future.iter().map(|v| v * 1e200).collect();
        let (c, _) = log_contrast(&big, &bigf, Spread::Var);
        assert!((c - (4.5f64.ln() + 200.0 * 10f64.ln())).abs() < 1e-9);
    }

    /// ln|Δμ| and ln|Δs| by the plain formula (for windows of moderate magnitude).
    fn log_contrast_unscaled(past: &[f64], future: &[f64], spread: Spread) -> (f64, f64) {
        let stats = |w: &[f64]| {
            let n = w.len() as f64;
            let mean = w.iter().sum::<f64>() / n;
            let var = w.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
            (mean, var)
        };
        let (mp, vp) = stats(past);
        let (mf, vf) = stats(future);
        let ds = match spread {
            Spread::Std => (vf.sqrt() - vp.sqrt()).abs(),
            Spread::Var => (vf - vp).abs(),
        };
        ((mf - mp).abs().ln(), ds.ln())
    }

    /// The one-logarithm path equals the sum of three logarithms, at ordinary, huge and tiny
    /// magnitudes, for every spread and whole exponent (and falls back where it must).
    #[test]
    fn one_logarithm_path_matches_three_logarithms() {
        let past = [1.0, 2.0, 4.0, 3.0];
        let future = [6.0, 9.0, 5.0, 8.5];
        for scale in [1.0, 3.7e-3, 1e200, 1e-200, 1e-310] {
            let (pa, fu): (Vec<f64>, Vec<f64>) = (
                past.iter().map(|v| v * scale).collect(),
                future.iter().map(|v| v * scale).collect(),
            );
            for spread in [Spread::Std, Spread::Var] {
                for (e_mu, e_sigma) in [(1.0, 1.0), (0.0, 1.0), (2.0, 0.0), (3.0, 3.0), (1.5, 0.0)]
                {
                    let mut p = RsstParams::new(4, 4);
                    p.spread = spread;
                    p.e_mu = e_mu;
                    p.e_sigma = e_sigma;
                    let got = log_filtered_at(0.3, &pa, &fu, &p);
                    // At scale 1 by the plain formula, then ln|Δμ| and ln|Δs| grow by ln(scale)
                    // (ln|Δv| by 2·ln(scale)).
                    let (a, b) = log_contrast_unscaled(&past, &future, spread);
                    let ls = scale.ln();
                    let b = b + if matches!(spread, Spread::Var) {
                        2.0 * ls
                    } else {
                        ls
                    };
                    let want = 0.3f64.ln() + pow_log(e_mu, a + ls) + pow_log(e_sigma, b);
                    let tol = 1e-9 * want.abs().max(1.0);
                    assert!(
                        (got - want).abs() < tol,
                        "scale {scale} e ({e_mu}, {e_sigma}): {got} vs {want}"
                    );
                }
            }
        }
        let p = RsstParams::new(4, 4);
        assert_eq!(
            log_filtered_at(0.5, &[1.0; 4], &[1.0; 4], &p),
            f64::NEG_INFINITY
        );
        assert_eq!(
            log_filtered_at(0.5, &[0.0; 4], &[0.0; 4], &p),
            f64::NEG_INFINITY
        );
    }

    #[test]
    fn zero_to_the_zero_is_one() {
        assert_eq!(pow_log(0.0, f64::NEG_INFINITY), 0.0);
        assert_eq!(pow_log(2.0, f64::NEG_INFINITY), f64::NEG_INFINITY);
    }
}
