//! PTS encoding (paper Algorithm 1): per-channel RSST → transitions → symbols sorted by time.
//!
//! A PTS is a sequence of channel indices (`u32` codes); rendering codes as the sensors'
//! symbols is the caller's business, so any number of sensors is fine.

use crate::error::{ensure_finite, Error, Result};
use crate::peaks::{transitions_unchecked, PeakParams};
use crate::rsst::{self, RsstParams};

/// How one channel becomes transitions.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelSpec {
    /// RSST parameters of the channel.
    pub rsst: RsstParams,
    /// Peak-picking parameters of the channel.
    pub peaks: PeakParams,
}

impl ChannelSpec {
    /// Checks both parameter sets.
    pub fn validate(&self) -> Result<()> {
        self.rsst.validate()?;
        self.peaks.validate()
    }
}

/// The PTS of a recording and what it was made from.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Encoding {
    /// Transition times (sample indices) of each channel, ascending.
    pub times: Vec<Vec<usize>>,
    /// The PTS: channel index of every transition, sorted by time, ties by channel order.
    pub codes: Vec<u32>,
    /// The time of each entry of `codes`.
    pub event_times: Vec<usize>,
    /// The normalised change score of each channel (length N each).
    pub scores: Vec<Vec<f64>>,
}

fn check_inputs(channels: &[&[f64]], specs: &[ChannelSpec]) -> Result<usize> {
    if specs.is_empty() {
        return Err(Error::invalid("at least one channel spec is needed"));
    }
    if channels.len() != specs.len() {
        return Err(Error::invalid(format!(
            "got {} channels but {} specs; give one spec per channel",
            channels.len(),
            specs.len()
        )));
    }
    let n = channels[0].len();
    for (i, (c, s)) in channels.iter().zip(specs).enumerate() {
        if c.len() != n {
            return Err(Error::invalid(format!(
                "channel {i} has {} samples, channel 0 has {n}; channels must have equal length",
                c.len()
            )));
        }
        ensure_finite(c, &format!("channel {i}"))?;
        s.validate()
            .map_err(|e| Error::invalid(format!("spec {i}: {e}")))?;
    }
    Ok(n)
}

/// Merges per-channel transition times into the PTS (stable: ties keep channel order).
pub fn merge_events(times: &[Vec<usize>]) -> (Vec<u32>, Vec<usize>) {
    let mut events: Vec<(usize, u32)> = times
        .iter()
        .enumerate()
        .flat_map(|(c, ts)| ts.iter().map(move |&t| (t, c as u32)))
        .collect();
    events.sort_unstable();
    events.into_iter().map(|(t, c)| (c, t)).unzip()
}

/// Score and transitions of one channel; a channel too short for its windows has none.
fn channel_transitions(x: &[f64], spec: &ChannelSpec) -> Result<(Vec<f64>, Vec<usize>)> {
    if spec.rsst.scored_range(x.len()).is_none() {
        return Ok((vec![0.0; x.len()], Vec::new()));
    }
    // Fast mode's skipped scores stay below half the peak threshold: the same transitions.
    let tol = rsst::FAST_TOL.min(0.5 * spec.peaks.threshold);
    let y = rsst::scores(x, &spec.rsst, tol)?;
    let t = transitions_unchecked(&y, &spec.peaks);
    Ok((y, t))
}

/// Runs `f` on every channel, on up to `threads` threads (`None`: every core) when the
/// recording is large enough for threads to pay (≥ [`PARALLEL_MIN_SAMPLES`] samples in all).
pub fn map_channels<T: Send>(
    channels: &[&[f64]],
    specs: &[ChannelSpec],
    threads: Option<usize>,
    f: impl Fn(&[f64], &ChannelSpec) -> Result<T> + Sync,
) -> Result<Vec<T>> {
    let total: usize = channels.iter().map(|c| c.len()).sum();
    // Asking the OS for the core count reads cgroup files: only when the caller did not say.
    let threads = threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .clamp(1, channels.len().max(1));
    if threads == 1 || total < PARALLEL_MIN_SAMPLES {
        return channels.iter().zip(specs).map(|(x, s)| f(x, s)).collect();
    }
    // Channels are dealt round-robin: neighbouring channels often have similar sizes.
    let indices: Vec<usize> = (0..channels.len()).collect();
    map_threads(&indices, threads, |&i| f(channels[i], &specs[i]))
        .into_iter()
        .collect()
}

/// `f` of every item on `threads` threads (items dealt round-robin), results in item order; a
/// panicking worker's items come back as errors.
fn map_threads<I: Sync, T: Send>(
    items: &[I],
    threads: usize,
    f: impl Fn(&I) -> Result<T> + Sync,
) -> Vec<Result<T>> {
    if threads <= 1 || items.len() < 2 {
        return items.iter().map(&f).collect();
    }
    let f = &f;
    let mut slots: Vec<Option<Result<T>>> = (0..items.len()).map(|_| None).collect();
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|w| {
                scope.spawn(move || {
                    (w..items.len())
                        .step_by(threads)
                        .map(|i| (i, f(&items[i])))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        for h in handles {
            // A panicking worker leaves its slots empty; they are reported as errors below.
            if let Ok(done) = h.join() {
                for (i, r) in done {
                    slots[i] = Some(r);
                }
            }
        }
    });
    slots
        .into_iter()
        .map(|s| s.unwrap_or_else(|| Err(Error::Numerical("a worker thread failed".into()))))
        .collect()
}

/// [`encode`] of each recording (channels as for [`encode`], the same specs for all), the
/// recordings on up to `threads` threads (`None`: every core), each recording's channels on
/// its thread; one result per recording, in order.
pub fn encode_many(
    recordings: &[Vec<&[f64]>],
    specs: &[ChannelSpec],
    threads: Option<usize>,
) -> Vec<Result<Encoding>> {
    let threads = threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .clamp(1, recordings.len().max(1));
    map_threads(recordings, threads, |channels| {
        encode_with_threads(channels, specs, Some(1))
    })
}

/// Below this many samples (all channels together) encoding stays on one thread.
pub const PARALLEL_MIN_SAMPLES: usize = 2_000;

/// Encodes a recording given as one slice per channel (equal lengths) with one spec each.
pub fn encode(channels: &[&[f64]], specs: &[ChannelSpec]) -> Result<Encoding> {
    encode_with_threads(channels, specs, Some(1))
}

/// [`encode`] with channels spread over up to `threads` threads (`None`: every core).
pub fn encode_with_threads(
    channels: &[&[f64]],
    specs: &[ChannelSpec],
    threads: Option<usize>,
) -> Result<Encoding> {
    check_inputs(channels, specs)?;
    let per = map_channels(channels, specs, threads, channel_transitions)?;
    let (scores, times): (Vec<_>, Vec<_>) = per.into_iter().unzip();
    let (codes, event_times) = merge_events(&times);
    Ok(Encoding {
        times,
        codes,
        event_times,
        scores,
    })
}

/// The PTS codes of every prefix `x[..end]` for `end` in `ends`, equal to encoding each prefix,
/// but with one RSST scan per channel: the preliminary score at t depends only on x[..t+span+g],
/// so a prefix's x̂ is the full x̂ cut where the prefix's scored range ends.
pub fn encode_prefixes(
    channels: &[&[f64]],
    specs: &[ChannelSpec],
    ends: &[usize],
) -> Result<Vec<Vec<u32>>> {
    encode_prefixes_with_threads(channels, specs, ends, Some(1))
}

/// [`encode_prefixes`] with the RSST scans spread over up to `threads` threads.
pub fn encode_prefixes_with_threads(
    channels: &[&[f64]],
    specs: &[ChannelSpec],
    ends: &[usize],
    threads: Option<usize>,
) -> Result<Vec<Vec<u32>>> {
    let n = check_inputs(channels, specs)?;
    if let Some(&bad) = ends.iter().find(|&&e| e > n) {
        return Err(Error::invalid(format!(
            "prefix end {bad} is beyond the recording's {n} samples"
        )));
    }
    let full: Vec<Option<Vec<f64>>> = map_channels(channels, specs, threads, |x, s| {
        s.rsst
            .scored_range(n)
            .map(|_| rsst::preliminary(x, &s.rsst))
            .transpose()
    })?;
    let mut out = Vec::with_capacity(ends.len());
    let mut times = vec![Vec::new(); specs.len()];
    for &end in ends {
        for (c, (spec, xhat)) in specs.iter().zip(&full).enumerate() {
            times[c].clear();
            let (Some(xhat), Some((_, t_max))) = (xhat, spec.rsst.scored_range(end)) else {
                continue;
            };
            let mut cut = xhat[..end].to_vec();
            cut[t_max + 1..].iter_mut().for_each(|v| *v = 0.0);
            let y = rsst::finish(&cut, &channels[c][..end], &spec.rsst);
            times[c] = transitions_unchecked(&y, &spec.peaks);
        }
        out.push(merge_events(&times).0);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(n: usize) -> ChannelSpec {
        ChannelSpec {
            rsst: RsstParams::new(n, n),
            peaks: PeakParams {
                window: n,
                threshold: 0.1,
            },
        }
    }

    fn signal(n: usize, change: usize, phase: f64) -> Vec<f64> {
        (0..n)
            .map(|i| {
                let t = i as f64;
                let base = (0.37 * t + phase).sin() + 0.05 * (1.7 * t).cos();
                if i < change {
                    base
                } else {
                    3.0 * (1.3 * t).sin() + 1.0
                }
            })
            .collect()
    }

    #[test]
    fn merge_sorts_by_time_then_channel() {
        let (codes, times) = merge_events(&[vec![1, 4], vec![2, 3], vec![4]]);
        assert_eq!(codes, vec![0, 1, 1, 0, 2]);
        assert_eq!(times, vec![1, 2, 3, 4, 4]);
    }

    #[test]
    fn prefixes_equal_encoding_each_prefix() {
        let a = signal(160, 60, 0.0);
        let b = signal(160, 100, 1.0);
        let chans: Vec<&[f64]> = vec![&a, &b];
        let specs = vec![spec(6), spec(8)];
        let ends = [0, 10, 30, 61, 90, 120, 159, 160];
        let fast = encode_prefixes(&chans, &specs, &ends).expect("valid");
        for (e, got) in ends.iter().zip(fast) {
            let pre: Vec<&[f64]> = vec![&a[..*e], &b[..*e]];
            assert_eq!(got, encode(&pre, &specs).expect("valid").codes, "end {e}");
        }
        let one = encode(&chans, &specs).expect("valid");
        assert!(!one.codes.is_empty());
        // Threads change nothing but the wall time.
        let long_a = signal(3000, 900, 0.0);
        let long_b = signal(3000, 1700, 1.0);
        let long: Vec<&[f64]> = vec![&long_a, &long_b];
        let seq = encode_with_threads(&long, &specs, Some(1)).expect("valid");
        let par = encode_with_threads(&long, &specs, Some(2)).expect("valid");
        assert_eq!(seq, par);
        let e = [500, 3000];
        assert_eq!(
            encode_prefixes_with_threads(&long, &specs, &e, Some(2)).expect("valid"),
            encode_prefixes(&long, &specs, &e).expect("valid")
        );
    }

    #[test]
    fn mismatched_inputs_are_errors() {
        let a = signal(50, 20, 0.0);
        let b = signal(49, 20, 0.0);
        assert!(encode(&[&a, &b], &[spec(4), spec(4)]).is_err());
        assert!(encode(&[&a], &[spec(4), spec(4)]).is_err());
        assert!(encode(&[&a], &[]).is_err());
        assert!(encode_prefixes(&[&a], &[spec(4)], &[51]).is_err());
    }
}
