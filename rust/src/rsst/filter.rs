//! The noise filter (paper eq. 16) and the normalisation that follow the preliminary score.

use super::params::{NoiseFilter, Normalize, RsstParams, Spread};

/// Mean and spread (ddof 0) of a window.
fn mean_spread(w: &[f64], spread: Spread) -> (f64, f64) {
    let n = w.len() as f64;
    let mean = w.iter().sum::<f64>() / n;
    let var = w.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n;
    match spread {
        Spread::Std => (mean, var.sqrt()),
        Spread::Var => (mean, var),
    }
}

/// `|μ_f − μ_p|^e_μ · |s_f − s_p|^e_σ` for a past and a future window (0^0 = 1).
fn contrast(past: &[f64], future: &[f64], p: &RsstParams) -> f64 {
    let (mp, sp) = mean_spread(past, p.spread);
    let (mf, sf) = mean_spread(future, p.spread);
    (mf - mp).abs().powf(p.e_mu) * (sf - sp).abs().powf(p.e_sigma)
}

/// Applies the noise filter to the preliminary score `xhat` (len N) of input `x` (len N).
pub(crate) fn noise_filter(xhat: &[f64], x: &[f64], p: &RsstParams) -> Vec<f64> {
    let n = xhat.len();
    let mut out = vec![0.0; n];
    match p.noise_filter {
        NoiseFilter::None => out.copy_from_slice(xhat),
        NoiseFilter::Signal => {
            // Past x[t-n_r..t], future x[t..t+n_r]; 0 where they do not fit.
            let w = p.n_r;
            for t in w..=n.saturating_sub(w) {
                if xhat[t] != 0.0 {
                    out[t] = xhat[t] * contrast(&x[t - w..t], &x[t..t + w], p);
                }
            }
        }
        NoiseFilter::Score => {
            // MC2 rsstpost.m: half width round(n_r/2) (MATLAB rounds halves up),
            // past xhat[t-h..t], future xhat[t+1..t+1+h].
            let h = p.n_r.div_ceil(2);
            for t in h..n.saturating_sub(h) {
                if xhat[t] != 0.0 {
                    out[t] = xhat[t] * contrast(&xhat[t - h..t], &xhat[t + 1..t + 1 + h], p);
                }
            }
        }
    }
    out
}

/// Normalises the filtered score in place.
pub(crate) fn normalize(y: &mut [f64], p: &RsstParams) {
    match p.normalize {
        Normalize::None => {}
        Normalize::Global => {
            let m = y.iter().copied().fold(0.0_f64, f64::max);
            if m > 0.0 {
                y.iter_mut().for_each(|v| *v /= m);
            } else {
                y.iter_mut().for_each(|v| *v = 0.0);
            }
        }
        Normalize::Local => {
            let h = p.n_r + p.n_c;
            let maxima = running_max(y, h);
            for (v, m) in y.iter_mut().zip(maxima) {
                *v = if m > 0.0 { *v / m } else { 0.0 };
            }
        }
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
    fn global_normalisation_of_zeros_stays_zero() {
        let mut y = vec![0.0; 5];
        normalize(&mut y, &RsstParams::new(2, 2));
        assert!(y.iter().all(|&v| v == 0.0));
    }
}
