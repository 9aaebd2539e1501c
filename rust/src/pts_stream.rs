//! The online PTS encoder (the paper's "online approach", Sec. II-C): push frames of all
//! channels, get the symbols whose transitions are confirmed.
//!
//! Each channel runs an [`RsstStream`] with local normalisation, under which the maximum of
//! the normalised score is exactly 1 whenever any score is positive, so the relative peak
//! threshold is known before the series ends. A transition at t is confirmed when the score
//! up to t + w is known; a symbol is released once every channel has confirmed all its
//! transitions up to that time, so the released sequence is always a prefix of the offline
//! PTS, and after [`PtsStream::finish`] it is the whole offline PTS.

use std::collections::VecDeque;

use crate::encode::ChannelSpec;
use crate::error::{ensure_finite, Error, Result};
use crate::rsst::{Normalize, RsstStream};

struct Channel {
    rsst: RsstStream,
    window: usize,
    floor: f64,
    /// Normalised scores from absolute index `base` on.
    y: VecDeque<f64>,
    base: usize,
    /// Next t to test as a peak; every t before it is decided.
    next: usize,
    /// Confirmed transition times not yet released.
    pending: VecDeque<usize>,
}

impl Channel {
    fn get(&self, t: usize) -> f64 {
        self.y[t - self.base]
    }

    fn end(&self) -> usize {
        self.base + self.y.len()
    }

    /// Decides every t whose neighbourhood is known (all of them once the series has ended).
    fn decide(&mut self, at_end: bool) {
        let end = self.end();
        while self.next < end && (at_end || self.next + self.window < end) {
            let t = self.next;
            let v = self.get(t);
            if v > 0.0 && v >= self.floor {
                let lo = t.saturating_sub(self.window).max(self.base);
                let hi = (t + self.window).min(end - 1);
                let left = (lo..t).all(|s| v > self.get(s));
                if left && (t + 1..=hi).all(|s| v >= self.get(s)) {
                    self.pending.push_back(t);
                }
            }
            self.next += 1;
        }
        // Keep the w samples before `next` for the left neighbourhood of later peaks.
        while self.base + self.window < self.next && !self.y.is_empty() {
            self.y.pop_front();
            self.base += 1;
        }
    }
}

/// Online PTS encoder over several channels.
pub struct PtsStream {
    channels: Vec<Channel>,
    released: usize,
    finished: bool,
}

impl PtsStream {
    /// One channel per spec; every spec must use `Normalize::Local`.
    pub fn new(specs: &[ChannelSpec]) -> Result<Self> {
        if specs.is_empty() {
            return Err(Error::invalid("at least one channel spec is needed"));
        }
        let mut channels = Vec::with_capacity(specs.len());
        for (i, s) in specs.iter().enumerate() {
            s.validate()
                .map_err(|e| Error::invalid(format!("spec {i}: {e}")))?;
            if s.rsst.normalize != Normalize::Local {
                return Err(Error::invalid(format!(
                    "spec {i}: online encoding needs normalize='local' (a global maximum is not known until the end)"
                )));
            }
            channels.push(Channel {
                rsst: RsstStream::new(s.rsst.clone())?,
                window: s.peaks.window,
                floor: s.peaks.threshold, // × max(y) = 1 under local normalisation
                y: VecDeque::new(),
                base: 0,
                next: 0,
                pending: VecDeque::new(),
            });
        }
        Ok(PtsStream {
            channels,
            released: 0,
            finished: false,
        })
    }

    /// Number of channels.
    pub fn n_channels(&self) -> usize {
        self.channels.len()
    }

    /// Symbols released so far.
    pub fn len(&self) -> usize {
        self.released
    }

    /// True before the first symbol is released.
    pub fn is_empty(&self) -> bool {
        self.released == 0
    }

    /// Pushes frames (row-major, `n_channels` values each); returns the channel codes of the
    /// newly released transitions, with their times.
    pub fn push(&mut self, frames: &[f64]) -> Result<(Vec<u32>, Vec<usize>)> {
        if self.finished {
            return Err(Error::invalid("the encoder is finished; make a new one"));
        }
        let c = self.channels.len();
        if !frames.len().is_multiple_of(c) {
            return Err(Error::invalid(format!(
                "got {} values, not a whole number of {c}-channel frames",
                frames.len()
            )));
        }
        ensure_finite(frames, "the frames")?;
        let mut column = Vec::with_capacity(frames.len() / c);
        for (j, ch) in self.channels.iter_mut().enumerate() {
            column.clear();
            column.extend(frames.iter().skip(j).step_by(c));
            let ys = ch.rsst.push(&column)?;
            ch.y.extend(ys);
            ch.decide(false);
        }
        Ok(self.release(false))
    }

    /// Ends the stream and releases every remaining transition.
    pub fn finish(&mut self) -> Result<(Vec<u32>, Vec<usize>)> {
        if self.finished {
            return Ok((Vec::new(), Vec::new()));
        }
        self.finished = true;
        for ch in self.channels.iter_mut() {
            let ys = ch.rsst.finish()?;
            ch.y.extend(ys);
            ch.decide(true);
        }
        Ok(self.release(true))
    }

    /// Releases transitions in (time, channel) order up to the time every channel has decided.
    fn release(&mut self, all: bool) -> (Vec<u32>, Vec<usize>) {
        let safe = if all {
            usize::MAX
        } else {
            self.channels.iter().map(|c| c.next).min().unwrap_or(0)
        };
        let mut codes = Vec::new();
        let mut times = Vec::new();
        loop {
            let mut best: Option<(usize, usize)> = None;
            for (j, ch) in self.channels.iter().enumerate() {
                if let Some(&t) = ch.pending.front() {
                    if t < safe && best.is_none_or(|(bt, _)| t < bt) {
                        best = Some((t, j));
                    }
                }
            }
            let Some((t, j)) = best else { break };
            self.channels[j].pending.pop_front();
            codes.push(j as u32);
            times.push(t);
        }
        self.released += codes.len();
        (codes, times)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::encode::encode;
    use crate::peaks::PeakParams;
    use crate::rsst::RsstParams;

    fn spec(n_r: usize, n_c: usize, w: usize) -> ChannelSpec {
        let mut rsst = RsstParams::new(n_r, n_c);
        rsst.normalize = Normalize::Local;
        ChannelSpec {
            rsst,
            peaks: PeakParams {
                window: w,
                threshold: 0.3,
            },
        }
    }

    #[test]
    fn online_pts_equals_offline_and_is_always_a_prefix() {
        let n = 500;
        let chans: Vec<Vec<f64>> = (0..3)
            .map(|c| {
                (0..n)
                    .map(|i| {
                        let t = i as f64;
                        let period = 60 + 25 * c;
                        if (i / period) % 2 == 0 {
                            (0.2 * t + c as f64).sin()
                        } else {
                            3.0 * (0.7 * t).cos() + 2.0
                        }
                    })
                    .collect()
            })
            .collect();
        let specs = vec![spec(6, 6, 6), spec(8, 4, 8), spec(10, 10, 5)];
        let refs: Vec<&[f64]> = chans.iter().map(|c| c.as_slice()).collect();
        let want = encode(&refs, &specs).expect("valid");
        assert!(want.codes.len() > 5);
        for chunk in [1usize, 13, n] {
            let mut s = PtsStream::new(&specs).expect("valid");
            let mut got = Vec::new();
            let mut got_t = Vec::new();
            for start in (0..n).step_by(chunk) {
                let end = (start + chunk).min(n);
                let frames: Vec<f64> = (start..end)
                    .flat_map(|i| chans.iter().map(move |c| c[i]))
                    .collect();
                let (c, t) = s.push(&frames).expect("finite");
                got.extend(c);
                got_t.extend(t);
                assert_eq!(&want.codes[..got.len()], &got[..], "prefix at {end}");
            }
            let (c, t) = s.finish().expect("once");
            got.extend(c);
            got_t.extend(t);
            assert_eq!(got, want.codes, "chunk {chunk}");
            assert_eq!(got_t, want.event_times);
        }
    }

    #[test]
    fn needs_local_normalisation_and_whole_frames() {
        let mut global = spec(5, 5, 5);
        global.rsst.normalize = Normalize::Global;
        assert!(PtsStream::new(&[global]).is_err());
        let mut s = PtsStream::new(&[spec(5, 5, 5), spec(5, 5, 5)]).expect("valid");
        assert!(s.push(&[1.0, 2.0, 3.0]).is_err());
    }
}
