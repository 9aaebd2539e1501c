//! Change points without tuning: multi-scale RSST proposes, a penalised AR likelihood decides.
//!
//! For each channel (standardised), RSST at a ladder of scales proposes candidates
//! ([`candidates`]); the segmentation among them of least total AR(p) cost plus a BIC-style
//! penalty `β·(p + 2)·d·ln n` per change is kept ([`select`], costs by [`ar_cost`]). The
//! penalty makes the test one of significance against the series' own noise: white noise,
//! random walks and AR processes are one AR process each and get no change points, at the
//! rate measured in docs/detect.md. With 2 to 4 channels, the products of standardised channel
//! pairs propose candidates and the joint test is the likelihood with a full covariance of the
//! channels' innovations, so that a change of correlation alone is seen. Each change point is
//! finally placed under a likelihood whose segment variances are shrunk toward the channel's
//! own ([`DetectParams::shrink`]): the end of a gradual motion is not put where its last trace
//! has died out.

mod ar_cost;
mod candidates;
mod full_cost;
mod select;

use crate::error::{ensure_finite, Error, Result};
use crate::interrupt::Checker;
use ar_cost::{ArCost, MAX_ORDER};
use full_cost::{FullCost, MAX_CHANNELS};

/// Options of [`detect`]; [`DetectParams::default`] is what `pts.detect` uses.
#[derive(Debug, Clone, PartialEq)]
pub struct DetectParams {
    /// RSST n_r (and the filter's window) at the finest level of the ladder (≥ 2).
    pub window: usize,
    /// RSST n_c (≥ 1); `None`: window / 2 (half the work of n_c = n_r, measured no worse).
    pub columns: Option<usize>,
    /// Fewest samples in a segment (≥ 2·(order + 2)); `None`: 2·window.
    pub min_size: Option<usize>,
    /// AR order of the segment model (0 ..= 6).
    pub order: usize,
    /// Penalty factor β (> 0): a change must gain β·(order + 2)·d·ln n in −2·log-likelihood.
    pub beta: f64,
    /// With 2 to 4 channels: products of standardised channel pairs propose candidates, and
    /// the joint test is the full-covariance likelihood (a change of correlation alone is seen).
    pub products: bool,
    /// Localisation prior (≥ 0): while a change point is placed, each segment's innovation
    /// variance is raised by this fraction of its channel's variance over the whole series.
    pub shrink: f64,
}

impl Default for DetectParams {
    fn default() -> Self {
        DetectParams {
            window: 8,
            columns: None,
            min_size: None,
            order: 1,
            beta: 1.5,
            products: true,
            shrink: 0.05,
        }
    }
}

impl DetectParams {
    /// The RSST n_c in effect.
    pub fn columns(&self) -> usize {
        self.columns.unwrap_or((self.window / 2).max(1))
    }

    /// The segment length floor in effect.
    pub fn min_size(&self) -> usize {
        self.min_size.unwrap_or(2 * self.window)
    }

    /// Checks every option; the message says what is allowed.
    pub fn validate(&self) -> Result<()> {
        if self.window < 2 {
            return Err(Error::invalid(format!(
                "window must be >= 2, got {}",
                self.window
            )));
        }
        if self.columns() < 1 {
            return Err(Error::invalid("columns must be >= 1"));
        }
        if self.order > MAX_ORDER {
            return Err(Error::invalid(format!(
                "order must be in 0..={MAX_ORDER}, got {}",
                self.order
            )));
        }
        let floor = 2 * (self.order + 2);
        if self.min_size() < floor {
            return Err(Error::invalid(format!(
                "min_size must be >= {floor} (2·(order + 2)) for order {}, got {}",
                self.order,
                self.min_size()
            )));
        }
        if !(self.beta.is_finite() && self.beta > 0.0) {
            return Err(Error::invalid(format!(
                "beta must be a finite number > 0, got {}",
                self.beta
            )));
        }
        if !(self.shrink.is_finite() && self.shrink >= 0.0) {
            return Err(Error::invalid(format!(
                "shrink must be a finite number >= 0, got {}",
                self.shrink
            )));
        }
        Ok(())
    }
}

/// What [`detect`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct Detection {
    /// Change points of all channels together: the first sample of each new segment, sorted,
    /// never 0 or n.
    pub change_points: Vec<usize>,
    /// The same test on each input channel alone.
    pub per_channel: Vec<Vec<usize>>,
    /// Multi-scale RSST score of each input channel, in [0, 1], length n each.
    pub scores: Vec<Vec<f64>>,
}

/// Change points of the equal-length channels `columns` (at least one, each finite).
///
/// A series shorter than 2·min_size has none (it cannot hold two segments).
pub fn detect(columns: &[Vec<f64>], params: &DetectParams) -> Result<Detection> {
    params.validate()?;
    let Some(first) = columns.first() else {
        return Err(Error::invalid("detect needs at least one channel"));
    };
    let n = first.len();
    if n == 0 {
        return Err(Error::invalid("the series is empty"));
    }
    for (j, c) in columns.iter().enumerate() {
        if c.len() != n {
            return Err(Error::invalid(format!(
                "channel {j} has {} samples, channel 0 has {n}",
                c.len()
            )));
        }
        ensure_finite(c, &format!("channel {j}"))?;
    }
    let d_in = columns.len();
    let correlated = params.products && (2..=MAX_CHANNELS).contains(&d_in);
    let mut chans: Vec<Vec<f64>> = columns
        .iter()
        .map(|c| candidates::standardised(c))
        .collect();
    if correlated {
        for i in 0..d_in {
            for j in i + 1..d_in {
                let prod = chans[i].iter().zip(&chans[j]).map(|(a, b)| a * b).collect();
                chans.push(prod);
            }
        }
    }
    let min_size = params.min_size();
    // One throttled Ctrl-C check for the whole call: every phase below is O(n) or more.
    let mut interrupt = Checker::default();
    let costs: Vec<ArCost> = chans
        .iter()
        .map(|c| ArCost::checked(c, params.order, &mut interrupt))
        .collect::<Result<_>>()?;
    let mut scores = Vec::with_capacity(d_in);
    let mut cands = Vec::with_capacity(chans.len());
    for (j, (x, c)) in chans.iter().zip(&costs).enumerate() {
        if n >= 2 * min_size && n >= 8 * params.window {
            let (s, cs) = candidates::propose(
                x,
                c,
                params.window,
                params.columns(),
                min_size,
                &mut interrupt,
            )?;
            if j < d_in {
                scores.push(s);
            }
            cands.push(cs);
        } else {
            if j < d_in {
                scores.push(vec![0.0; n]);
            }
            cands.push(Vec::new());
        }
    }
    let penalty = |d: usize| params.beta * (params.order + 2) as f64 * d as f64 * (n as f64).ln();
    // Screening: a candidate stays if its own channel's neighbourhood gains half of one
    // channel's penalty (a change in one channel of many must not need the joint penalty).
    let kept: Vec<Vec<usize>> = cands
        .iter()
        .zip(&costs)
        .map(|(cs, c)| select::screen(&[c], cs, params.window, n, penalty(1), 0.5))
        .collect();
    // Localisation prior: each channel's innovation variance over the whole series, scaled.
    let adds: Vec<f64> = costs
        .iter()
        .map(|c| params.shrink * c.variance(0, n))
        .collect();
    let mut union: Vec<usize> = kept.iter().flatten().copied().collect();
    union.sort_unstable();
    union.dedup();
    let change_points = if correlated {
        // The products only propose; the joint test is the full-covariance likelihood, whose
        // parameters are d·(p + 1) coefficients and d·(d + 1)/2 covariances.
        let joint = FullCost::checked(&chans[..d_in], params.order, &mut interrupt)?;
        let k = (d_in * (params.order + 1) + d_in * (d_in + 1) / 2) as f64;
        let pen = params.beta * k * (n as f64).ln();
        let mut add = [0.0; MAX_CHANNELS];
        add[..d_in].copy_from_slice(&adds[..d_in]);
        select::segment(
            &|a, b| joint.cost(a, b),
            &|a, b| joint.cost_plus(a, b, &add),
            &union,
            n,
            min_size,
            pen,
            &mut interrupt,
        )?
    } else {
        let all: Vec<&ArCost> = costs.iter().collect();
        select::segment(
            &|a, b| select::cost(&all, a, b),
            &|a, b| all.iter().zip(&adds).map(|(c, &v)| c.cost_plus(a, b, v)).sum(),
            &union,
            n,
            min_size,
            penalty(all.len()),
            &mut interrupt,
        )?
    };
    // One channel alone is the joint test: the same segmentation, not computed twice.
    let per_channel = if chans.len() == 1 {
        vec![change_points.clone()]
    } else {
        (0..d_in)
            .map(|j| {
                let (c, v) = (&costs[j], adds[j]);
                select::segment(
                    &|a, b| c.cost(a, b),
                    &|a, b| c.cost_plus(a, b, v),
                    &kept[j],
                    n,
                    min_size,
                    penalty(1),
                    &mut interrupt,
                )
            })
            .collect::<Result<_>>()?
    };
    Ok(Detection {
        change_points,
        per_channel,
        scores,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gauss(n: usize, seed: u64) -> Vec<f64> {
        let mut s = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut u = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        (0..n)
            .map(|_| (-2.0 * u().ln()).sqrt() * (2.0 * std::f64::consts::PI * u()).cos())
            .collect()
    }

    #[test]
    fn finds_level_and_spread_steps_near_where_they_are() {
        let mut x = gauss(1200, 1);
        for v in &mut x[400..800] {
            *v += 2.0;
        }
        for v in &mut x[800..] {
            *v *= 4.0;
        }
        let d = detect(&[x], &DetectParams::default()).expect("valid");
        assert_eq!(d.change_points.len(), 2, "{:?}", d.change_points);
        assert!(d.change_points[0].abs_diff(400) <= 5 && d.change_points[1].abs_diff(800) <= 5);
        assert_eq!(d.per_channel[0], d.change_points);
    }

    #[test]
    fn white_noise_and_a_random_walk_have_none() {
        let w = gauss(5000, 2);
        let mut acc = 0.0;
        let rw: Vec<f64> = gauss(5000, 3)
            .iter()
            .map(|e| {
                acc += e;
                acc
            })
            .collect();
        for x in [w, rw] {
            assert!(detect(&[x], &DetectParams::default())
                .expect("valid")
                .change_points
                .is_empty());
        }
    }

    #[test]
    fn bad_input_is_an_error_and_short_input_has_no_change() {
        let p = DetectParams::default();
        assert!(detect(&[], &p).is_err());
        assert!(detect(&[vec![]], &p).is_err());
        assert!(detect(&[vec![1.0, f64::NAN]], &p).is_err());
        assert!(detect(&[vec![0.0; 10], vec![0.0; 11]], &p).is_err());
        for bad in [
            DetectParams {
                window: 1,
                ..p.clone()
            },
            DetectParams {
                beta: 0.0,
                ..p.clone()
            },
            DetectParams {
                min_size: Some(3),
                ..p.clone()
            },
            DetectParams {
                shrink: -0.1,
                ..p.clone()
            },
        ] {
            assert!(detect(&[vec![0.0; 10]], &bad).is_err(), "{bad:?}");
        }
        assert!(detect(&[vec![1.0; 20]], &p)
            .expect("valid")
            .change_points
            .is_empty());
        assert!(detect(&[vec![0.0; 3000]], &p)
            .expect("valid")
            .change_points
            .is_empty());
    }
}
