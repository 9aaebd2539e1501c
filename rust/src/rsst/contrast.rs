//! The noise filter's contrast: |μ_f − μ_p| and |s_f − s_p| of the windows either side of t.
//!
//! [`scaled_contrast`] is the definition, one t at a time (the stream's path). A scan's
//! [`signal_contrasts`] gives the same bits for [`CHUNK`] consecutive t at once: lane j of each
//! operation is the operation the scalar path does for t0 + j, in the same order, so the sums
//! run side by side in vector registers instead of one latency-bound chain per window.

use super::params::Spread;

/// Consecutive t whose contrasts [`signal_contrasts`] computes together.
pub(crate) const CHUNK: usize = 8;

/// A window pair's contrast, scaled: (|Δμ|, |Δs| or |Δv|, k), the windows having been
/// multiplied by 2^-k. `None` for all-zero windows.
pub(crate) type Contrast = Option<(f64, f64, i32)>;

/// |μ_f − μ_p| and |s_f − s_p| (or |v_f − v_p|) of two windows scaled by 2^-k, with k the
/// exponent of their largest magnitude (so the scaled values lie below 2 and no square
/// overflows; scaling by a power of two is exact, subnormal windows included).
pub(crate) fn scaled_contrast(past: &[f64], future: &[f64], spread: Spread) -> Contrast {
    let peak = |w: &[f64]| w.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let scale = peak(past).max(peak(future));
    if scale == 0.0 {
        return None;
    }
    // Subnormal windows are first lifted by 2^600 (exact), then scale = 1.m · 2^k.
    let (lift, k_lift) = if scale.is_normal() {
        (1.0, 0)
    } else {
        (2f64.powi(600), 600)
    };
    let (k, inv) = exponent_and_inverse(scale * lift);
    let ((mp, vp), (mf, vf)) = if past.len() == future.len() {
        window_stats_pair(past, future, lift, inv)
    } else {
        // (Every caller's windows have one length; the general case, should one not.)
        (
            window_stats_pair(past, past, lift, inv).0,
            window_stats_pair(future, future, lift, inv).0,
        )
    };
    Some((
        (mf - mp).abs(),
        spread_difference(vp, vf, spread),
        k - k_lift,
    ))
}

/// k and 2^-k for a normal `scale` = 1.m · 2^k.
#[inline(always)]
fn exponent_and_inverse(scale: f64) -> (i32, f64) {
    let k = ((scale.to_bits() >> 52) & 0x7ff) as i32 - 1023;
    (k, f64::from_bits(((1023 - k) as u64) << 52))
}

/// |s_f − s_p| or |v_f − v_p| from the two variances.
#[inline(always)]
fn spread_difference(vp: f64, vf: f64, spread: Spread) -> f64 {
    match spread {
        Spread::Std => (vf.sqrt() - vp.sqrt()).abs(),
        Spread::Var => (vf - vp).abs(),
    }
}

/// Means and variances (ddof 0) of two windows of one length, scaled by `lift` then `inv`
/// (powers of two, applied one after the other: their product may overflow), each sum in
/// order; the two windows' additions overlap.
fn window_stats_pair(a: &[f64], b: &[f64], lift: f64, inv: f64) -> ((f64, f64), (f64, f64)) {
    let n = a.len() as f64;
    let (mut sa, mut sb) = (0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        sa += x * lift * inv;
        sb += y * lift * inv;
    }
    let (ma, mb) = (sa / n, sb / n);
    let (mut qa, mut qb) = (0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        let (da, db) = (x * lift * inv - ma, y * lift * inv - mb);
        qa += da * da;
        qb += db * db;
    }
    ((ma, qa / n), (mb, qb / n))
}

/// The contrasts at t = t0 … t0 + CHUNK − 1 of the windows x[t−w..t] and x[t..t+w], into
/// `out`: bit for bit [`scaled_contrast`]'s. Needs w ≥ 1, t0 ≥ w and t0 + CHUNK − 1 + w ≤ x.len().
pub(crate) fn signal_contrasts(
    x: &[f64],
    w: usize,
    t0: usize,
    spread: Spread,
    out: &mut [Contrast; CHUNK],
) {
    #[cfg(target_arch = "x86_64")]
    {
        if crate::cpu::avx512() {
            // SAFETY: the CPU has AVX-512F (`cpu::avx512` implies it).
            return unsafe { contrasts_avx512(x, w, t0, spread, out) };
        }
        if crate::cpu::avx2() {
            // SAFETY: the CPU has AVX2 (`cpu::avx2` implies it).
            return unsafe { contrasts_avx2(x, w, t0, spread, out) };
        }
    }
    contrasts(x, w, t0, spread, out)
}

/// [`contrasts`] compiled for AVX-512F (the lane loops vectorise; no operation is reordered
/// or fused, so the bits are the portable build's).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn contrasts_avx512(x: &[f64], w: usize, t0: usize, spread: Spread, out: &mut [Contrast; CHUNK]) {
    contrasts(x, w, t0, spread, out)
}

/// [`contrasts`] compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn contrasts_avx2(x: &[f64], w: usize, t0: usize, spread: Spread, out: &mut [Contrast; CHUNK]) {
    contrasts(x, w, t0, spread, out)
}

/// [`signal_contrasts`]' body. Lane j's past window starts at x[t0 − w + j], its future one w
/// later. Lanes whose largest magnitude is zero or subnormal take the scalar path.
#[inline(always)]
fn contrasts(x: &[f64], w: usize, t0: usize, spread: Spread, out: &mut [Contrast; CHUNK]) {
    let base = t0 - w;
    let x = &x[base..base + 2 * w + CHUNK - 1];
    let shifted = |i: usize| -> &[f64; CHUNK] {
        let s = &x[i..i + CHUNK];
        s.try_into().unwrap_or(&[0.0; CHUNK]) // always CHUNK long
    };
    // Largest magnitude over both windows (max is exact in any order).
    let mut peak = [0.0_f64; CHUNK];
    for i in 0..2 * w {
        let v = shifted(i);
        for j in 0..CHUNK {
            peak[j] = peak[j].max(v[j].abs());
        }
    }
    let mut inv = [0.0; CHUNK];
    let mut k = [0; CHUNK];
    for j in 0..CHUNK {
        if peak[j].is_normal() {
            (k[j], inv[j]) = exponent_and_inverse(peak[j]);
        }
    }
    // The scalar path's `x * lift * inv` with lift = 1 is `x * inv`.
    let n = w as f64;
    let (mut sp, mut sf) = ([0.0; CHUNK], [0.0; CHUNK]);
    for i in 0..w {
        let (p, f) = (shifted(i), shifted(i + w));
        for j in 0..CHUNK {
            sp[j] += p[j] * inv[j];
            sf[j] += f[j] * inv[j];
        }
    }
    let (mut mp, mut mf) = ([0.0; CHUNK], [0.0; CHUNK]);
    for j in 0..CHUNK {
        mp[j] = sp[j] / n;
        mf[j] = sf[j] / n;
    }
    let (mut qp, mut qf) = ([0.0; CHUNK], [0.0; CHUNK]);
    for i in 0..w {
        let (p, f) = (shifted(i), shifted(i + w));
        for j in 0..CHUNK {
            let (dp, df) = (p[j] * inv[j] - mp[j], f[j] * inv[j] - mf[j]);
            qp[j] += dp * dp;
            qf[j] += df * df;
        }
    }
    for j in 0..CHUNK {
        out[j] = if peak[j].is_normal() {
            let (vp, vf) = (qp[j] / n, qf[j] / n);
            Some((
                (mf[j] - mp[j]).abs(),
                spread_difference(vp, vf, spread),
                k[j],
            ))
        } else {
            scaled_contrast(&x[j..j + w], &x[j + w..j + 2 * w], spread)
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The chunked contrasts equal the scalar ones bit for bit, over ordinary, huge, tiny,
    /// subnormal and zero windows, for both spreads and several widths.
    #[test]
    fn chunked_contrasts_are_the_scalar_ones() {
        let mut x: Vec<f64> = (0..400)
            .map(|i| ((i as f64) * 0.37).sin() * (1.0 + (i % 7) as f64) + 0.01 * (i % 13) as f64)
            .collect();
        for v in &mut x[100..140] {
            *v *= 1e250;
        }
        for v in &mut x[160..200] {
            *v *= 1e-310;
        }
        for v in &mut x[220..260] {
            *v = 0.0;
        }
        for w in [1, 2, 5, 10, 16] {
            for spread in [Spread::Std, Spread::Var] {
                let mut out = [None; CHUNK];
                for t0 in w..=x.len() - w - CHUNK + 1 {
                    signal_contrasts(&x, w, t0, spread, &mut out);
                    for (j, got) in out.iter().enumerate() {
                        let t = t0 + j;
                        let want = scaled_contrast(&x[t - w..t], &x[t..t + w], spread);
                        let bits = |c: Contrast| c.map(|(a, b, k)| (a.to_bits(), b.to_bits(), k));
                        assert_eq!(bits(*got), bits(want), "w {w} t {t} {spread:?}");
                    }
                }
            }
        }
    }
}
