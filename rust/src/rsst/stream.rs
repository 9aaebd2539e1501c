//! RSST on a stream: push samples, get the scores that have become final.
//!
//! The score at t needs the future block `B_{t+g}`, i.e. samples up to `x[t+g+n_r+n_c-2]`;
//! the noise filter and local normalisation add their own look-ahead. Each block is
//! decomposed once, as it completes, and kept in a ring buffer while it is still a past; old
//! samples are dropped. The values equal the offline [`rsst`](super::rsst) exactly: offline
//! scaling is by a power of two, which IEEE arithmetic carries through without rounding.
//!
//! Global normalisation needs the whole series and is refused; use `Normalize::Local` (for
//! peaks) or `Normalize::None` (raw filtered scores).

use std::collections::VecDeque;

use super::block::{BlockFeatures, BlockSolver, BATCH};
use super::filter::{log_filtered_at, ratio};
use super::params::{NoiseFilter, Normalize, RsstParams};
use super::score_pair;
use crate::error::{Error, Result};

/// A growing series indexed by absolute sample number, of which only a recent tail is kept.
#[derive(Debug, Default)]
struct Tail {
    base: usize,
    data: VecDeque<f64>,
}

impl Tail {
    fn end(&self) -> usize {
        self.base + self.data.len()
    }
    fn get(&self, i: usize) -> f64 {
        self.data[i - self.base]
    }
    fn push(&mut self, v: f64) {
        self.data.push_back(v);
    }
    /// Drops everything before absolute index `keep_from`.
    fn trim(&mut self, keep_from: usize) {
        while self.base < keep_from && !self.data.is_empty() {
            self.data.pop_front();
            self.base += 1;
        }
    }
    /// Copies samples from..to into `buf` (reused: no allocation per block or step).
    fn copy_into(&self, from: usize, to: usize, buf: &mut Vec<f64>) {
        buf.clear();
        buf.extend((from..to).map(|i| self.get(i)));
    }
}

/// Streaming RSST state.
pub struct RsstStream {
    p: RsstParams,
    x: Tail,
    xhat: Tail,
    logs: Tail,
    ring: Vec<BlockFeatures>,
    solver: BlockSolver,
    /// Blocks decomposed so far (block k covers x[k ..= k+span-1]).
    blocks: usize,
    /// Next t of each stage.
    next_xhat: usize,
    next_log: usize,
    next_out: usize,
    /// Local-normalisation window: monotone deque of absolute indices into `logs`.
    dq: VecDeque<usize>,
    dq_next: usize,
    finished: bool,
    /// Scratch buffers: the block being decomposed, the filter's past and future windows.
    seg: Vec<f64>,
    past: Vec<f64>,
    future: Vec<f64>,
}

impl RsstStream {
    /// A stream with the given (validated) parameters; `normalize` must not be global.
    pub fn new(p: RsstParams) -> Result<Self> {
        p.validate()?;
        if p.normalize == Normalize::Global {
            return Err(Error::invalid(
                "a stream cannot normalise globally (the maximum is not known yet); use normalize='local' or 'none'",
            ));
        }
        let dist = (p.block_span() as isize + p.g) as usize;
        let ring_bytes = (dist + BATCH)
            .saturating_mul(p.n_r)
            .saturating_mul(p.n_r.min(p.n_c))
            .saturating_mul(8);
        if ring_bytes > super::RING_BYTES_LIMIT {
            return Err(Error::invalid(format!(
                "g = {} makes the stream keep {dist} blocks ({} MiB); use a smaller gap",
                p.g,
                ring_bytes >> 20
            )));
        }
        Ok(RsstStream {
            // A (past, future) pair spans dist + 1 blocks; a batch decomposes up to BATCH - 1
            // beyond the newest one needed.
            ring: vec![BlockFeatures::default(); dist + BATCH],
            solver: BlockSolver::for_params(&p),
            p,
            x: Tail::default(),
            xhat: Tail::default(),
            logs: Tail::default(),
            blocks: 0,
            next_xhat: 0,
            next_log: 0,
            next_out: 0,
            dq: VecDeque::new(),
            dq_next: 0,
            finished: false,
            seg: Vec::new(),
            past: Vec::new(),
            future: Vec::new(),
        })
    }

    /// Samples after which the score at t is final: the RSST window alone, g + n_r + n_c − 2.
    pub fn rsst_latency(&self) -> usize {
        (self.p.g + self.p.n_r as isize + self.p.n_c as isize - 2).max(0) as usize
    }

    /// Total look-ahead of an emitted score (RSST window, noise filter, local normalisation):
    /// the score at t is emitted once x[t + latency] has been pushed.
    pub fn latency(&self) -> usize {
        let p = &self.p;
        let filter = match p.noise_filter {
            NoiseFilter::Signal => p.n_r.saturating_sub(1).max(self.rsst_latency()),
            NoiseFilter::Score => self.rsst_latency() + p.n_r.div_ceil(2) + 1,
            NoiseFilter::None => self.rsst_latency(),
        };
        filter
            + match p.normalize {
                Normalize::Local => p.n_r + p.n_c,
                _ => 0,
            }
    }

    /// Samples pushed so far.
    pub fn len(&self) -> usize {
        self.x.end()
    }

    /// True before the first sample.
    pub fn is_empty(&self) -> bool {
        self.x.end() == 0
    }

    /// Appends samples; returns the scores that became final, in time order, continuing
    /// where the previous call stopped (the first call's scores start at t = 0).
    pub fn push(&mut self, samples: &[f64]) -> Result<Vec<f64>> {
        if self.finished {
            return Err(Error::invalid("the stream is finished; make a new one"));
        }
        crate::error::ensure_finite(samples, "the samples")?;
        let mut out = Vec::new();
        for &v in samples {
            self.x.push(v);
        }
        self.advance(false, &mut out)?;
        Ok(out)
    }

    /// Ends the stream: returns every remaining score, so that all outputs together equal
    /// the offline scores of the whole series.
    pub fn finish(&mut self) -> Result<Vec<f64>> {
        let mut out = Vec::new();
        if !self.finished {
            self.finished = true;
            self.advance(true, &mut out)?;
        }
        Ok(out)
    }

    /// Runs the stages as far as the samples allow: blocks are decomposed up to [`BATCH`]
    /// at a time (a push of many samples completes many), each batch followed by the stages
    /// that consume it, so the ring never holds more than a batch beyond what is needed.
    fn advance(&mut self, at_end: bool, out: &mut Vec<f64>) -> Result<()> {
        let span = self.p.block_span();
        loop {
            let decomposed = self.decompose_completed()?;
            // The data has ended only for scores whose future block can no longer come.
            let no_more_blocks = self.blocks + span > self.x.end();
            self.score(at_end && no_more_blocks, out)?;
            if decomposed == 0 {
                return Ok(());
            }
        }
    }

    /// Stage 0: decomposes up to [`BATCH`] completed blocks as one batch (the lane solver
    /// gives each the bits it would get alone, so batching changes nothing in the values).
    fn decompose_completed(&mut self) -> Result<usize> {
        let span = self.p.block_span();
        let k = self.blocks;
        let count = BATCH.min((self.x.end() + 1).saturating_sub(k + span));
        if count == 0 {
            return Ok(0);
        }
        // Blocks k … k+count-1 as their own buffer.
        self.x.copy_into(k, k + count - 1 + span, &mut self.seg);
        let ring_len = self.ring.len();
        let mut batch: [BlockFeatures; BATCH] = std::array::from_fn(|_| BlockFeatures::default());
        for (j, f) in batch.iter_mut().take(count).enumerate() {
            *f = std::mem::take(&mut self.ring[(k + j) % ring_len]);
        }
        // `k` tells a shift-updating solver (fast mode, faer) that block k follows k − 1.
        self.solver
            .decompose_batch_at(&self.seg, 0, k, 1.0, &self.p, &mut batch[..count])?;
        for (j, f) in batch.into_iter().take(count).enumerate() {
            self.ring[(k + j) % ring_len] = f;
        }
        self.blocks += count;
        Ok(count)
    }

    /// Stages 1–3 as far as the decomposed blocks allow.
    fn score(&mut self, at_end: bool, out: &mut Vec<f64>) -> Result<()> {
        let p = self.p.clone();
        let span = p.block_span();
        let n = self.x.end();
        // Stage 1: x̂(t) is final once its future block exists (or the data has ended).
        let dist = (span as isize + p.g) as usize;
        while self.next_xhat < n {
            let t = self.next_xhat;
            let v = if t < span {
                0.0
            } else {
                let kf = (t as isize + p.g) as usize;
                if kf < self.blocks {
                    let ring_len = self.ring.len();
                    score_pair(
                        &self.ring[(kf - dist) % ring_len],
                        &self.ring[kf % ring_len],
                        &p,
                    )
                } else if at_end {
                    0.0
                } else {
                    break;
                }
            };
            self.xhat.push(v);
            self.next_xhat += 1;
        }
        // Stage 2: ln x̃(t).
        loop {
            let t = self.next_log;
            if t >= self.next_xhat {
                break;
            }
            let v = match p.noise_filter {
                NoiseFilter::None => ln_pos(self.xhat.get(t)),
                NoiseFilter::Signal => {
                    let w = p.n_r;
                    if t + w > n {
                        if !at_end {
                            break;
                        }
                        f64::NEG_INFINITY
                    } else if t < w || self.xhat.get(t) <= 0.0 {
                        f64::NEG_INFINITY
                    } else {
                        self.x.copy_into(t - w, t, &mut self.past);
                        self.x.copy_into(t, t + w, &mut self.future);
                        log_filtered_at(self.xhat.get(t), &self.past, &self.future, &p)
                    }
                }
                NoiseFilter::Score => {
                    let h = p.n_r.div_ceil(2);
                    if t + 1 + h > self.next_xhat {
                        if !at_end {
                            break;
                        }
                        f64::NEG_INFINITY
                    } else if t < h || self.xhat.get(t) <= 0.0 {
                        f64::NEG_INFINITY
                    } else {
                        self.xhat.copy_into(t - h, t, &mut self.past);
                        self.xhat.copy_into(t + 1, t + 1 + h, &mut self.future);
                        log_filtered_at(self.xhat.get(t), &self.past, &self.future, &p)
                    }
                }
            };
            self.logs.push(v);
            self.next_log += 1;
        }
        // Stage 3: normalisation.
        loop {
            let t = self.next_out;
            if t >= self.next_log {
                break;
            }
            let y = match p.normalize {
                Normalize::None | Normalize::Global => self.logs.get(t).exp().min(f64::MAX),
                Normalize::Local => {
                    let h = p.n_r + p.n_c;
                    let hi = t + h;
                    if hi >= self.next_log && !(at_end && self.next_log == self.next_xhat) {
                        break;
                    }
                    let hi = hi.min(self.next_log - 1);
                    while self.dq_next <= hi {
                        let v = self.logs.get(self.dq_next);
                        while self.dq.back().is_some_and(|&b| self.logs.get(b) <= v) {
                            self.dq.pop_back();
                        }
                        self.dq.push_back(self.dq_next);
                        self.dq_next += 1;
                    }
                    let lo = t.saturating_sub(h);
                    while self.dq.front().is_some_and(|&f| f < lo) {
                        self.dq.pop_front();
                    }
                    let m = self
                        .dq
                        .front()
                        .map_or(f64::NEG_INFINITY, |&f| self.logs.get(f));
                    if m == f64::NEG_INFINITY {
                        0.0
                    } else {
                        ratio(self.logs.get(t), m)
                    }
                }
            };
            out.push(y);
            self.next_out += 1;
        }
        // Forget what no stage will read again.
        self.x
            .trim(self.blocks.min(self.next_log.saturating_sub(p.n_r)));
        let h = p.n_r.div_ceil(2);
        self.xhat.trim(self.next_log.saturating_sub(h + 1));
        self.logs
            .trim(self.next_out.saturating_sub(p.n_r + p.n_c + 1));
        Ok(())
    }
}

fn ln_pos(v: f64) -> f64 {
    if v > 0.0 {
        v.ln()
    } else {
        f64::NEG_INFINITY
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rsst::{rsst, LRule, ScoreKind};

    fn signal(n: usize) -> Vec<f64> {
        let mut s = 5u64;
        (0..n)
            .map(|i| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let noise = (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
                let t = i as f64;
                let base = if (i / 70) % 2 == 0 {
                    (0.3 * t).sin()
                } else {
                    2.0 * (0.9 * t).cos() + 1.0
                };
                37.0 * (base + 0.2 * noise)
            })
            .collect()
    }

    fn run_stream(x: &[f64], p: &RsstParams, chunk: usize) -> Vec<f64> {
        let mut s = RsstStream::new(p.clone()).expect("valid");
        let mut out = Vec::new();
        for c in x.chunks(chunk) {
            out.extend(s.push(c).expect("finite"));
            // Everything emitted is final: at most `latency` samples behind.
            assert!(out.len() + s.latency() >= s.len());
        }
        out.extend(s.finish().expect("once"));
        out
    }

    #[test]
    fn stream_equals_offline_exactly() {
        let x = signal(400);
        let mut cases = Vec::new();
        for (n_r, n_c) in [(6usize, 6usize), (10, 4), (5, 9)] {
            for nf in [NoiseFilter::Signal, NoiseFilter::Score, NoiseFilter::None] {
                for norm in [Normalize::None, Normalize::Local] {
                    let mut p = RsstParams::new(n_r, n_c).with_noise_filter(nf);
                    p.normalize = norm;
                    cases.push(p);
                }
            }
        }
        let mut p = RsstParams::new(7, 5);
        p.g = 3;
        p.l_rule = LRule::Energy;
        p.score = ScoreKind::Angle;
        p.normalize = Normalize::Local;
        cases.push(p.clone());
        p.g = -8;
        cases.push(p);
        for p in cases {
            let want = rsst(&x, &p).expect("valid");
            for chunk in [1, 7, 400] {
                let got = run_stream(&x, &p, chunk);
                assert_eq!(got.len(), want.len(), "{p:?}");
                for (t, (a, b)) in got.iter().zip(&want).enumerate() {
                    assert!(a == b, "t={t} stream {a} offline {b} {p:?} chunk {chunk}");
                }
            }
        }
    }

    #[test]
    fn refuses_global_normalisation_and_pushes_after_finish() {
        assert!(RsstStream::new(RsstParams::new(5, 5)).is_err());
        let mut p = RsstParams::new(5, 5);
        p.normalize = Normalize::None;
        let mut s = RsstStream::new(p).expect("valid");
        assert_eq!(s.rsst_latency(), 8);
        assert!(s.push(&[f64::NAN]).is_err());
        s.finish().expect("once");
        assert!(s.push(&[1.0]).is_err());
    }
}
