"""The anti-aliasing low-pass of :meth:`pts.Recording.resample` when it lowers the rate.

Linear interpolation onto a coarser grid folds everything above the new Nyquist frequency
(``rate / 2``) back into the band: a 180 Hz vibration sampled at 200 Hz shows up as a 20 Hz
wave. So before interpolating, each channel is low-passed at its own rate by a linear-phase
FIR (a Kaiser-windowed sinc, no delay):

- passband up to 0.8 × the new Nyquist frequency, cutoff (−6 dB) at 0.9 ×, stopband from
  1.0 × on, attenuated by at least :data:`STOPBAND_DB` (80 dB; flat within 0.01 %);
- the taps sum to 1, so a constant stays constant and, with the ends extended by odd
  reflection (point symmetry about the first and last sample), a linear trend stays linear
  and the first and last values are kept;
- applied by FFT convolution, only over the samples the grid needs plus half the filter on
  each side (real samples where the recording has them, the reflection beyond its ends).

A clock that is not uniform (:attr:`pts.Recording.is_uniform`) is first put on an even grid
at its median rate by linear interpolation (the FIR counts samples). numpy alone: the result
does not depend on which optional packages are installed.
"""

from __future__ import annotations

import math

import numpy as np

from ._validate import FloatArray

#: Attenuation (dB) of the stopband (from the new Nyquist frequency up).
STOPBAND_DB = 80.0
# Kaiser's length and beta estimates are close, not exact: designed for 6 dB more.
_DESIGN_DB = STOPBAND_DB + 6.0
#: Cutoff and transition band, as fractions of the new Nyquist frequency.
CUTOFF, PASSBAND_EDGE = 0.9, 0.8


def lowpass_taps(ratio: float, max_taps: int | None = None) -> FloatArray:
    """The FIR for lowering the rate by ``ratio = new rate / old rate`` (0 < ratio < 1).

    Odd length, symmetric (zero phase about the middle tap), sum 1. Its length grows as
    1 / ratio: 273 taps for 1 kHz → 200 Hz, 545 for 1 kHz → 100 Hz. ``max_taps`` caps it (the
    window is then shorter: same cutoff, a wider transition band, less attenuation).
    """
    if not 0.0 < ratio < 1.0:
        raise ValueError(f"the rate ratio must lie in (0, 1), got {ratio}")
    cutoff = CUTOFF * ratio / 2  # cycles per (old) sample
    width = 2 * (CUTOFF - PASSBAND_EDGE) * ratio / 2  # the full transition band, cycles per sample
    # Kaiser's estimates: the window's beta for the attenuation, the length for the transition.
    beta = 0.1102 * (_DESIGN_DB - 8.7)
    n = int(math.ceil((_DESIGN_DB - 8.0) / (2.285 * 2 * math.pi * width))) + 1
    if max_taps is not None:
        n = min(n, max(int(max_taps), 1))
    n += 1 - n % 2
    k = np.arange(n) - (n - 1) / 2
    h = 2 * cutoff * np.sinc(2 * cutoff * k) * np.kaiser(n, beta)
    return h / h.sum()


def _filter(x: FloatArray, taps: FloatArray) -> FloatArray:
    """``x`` (N, C) convolved with ``taps`` along time, same length; ends odd-reflected."""
    half = len(taps) // 2
    padded = np.pad(x, ((half, half), (0, 0)), mode="reflect", reflect_type="odd")
    m = len(padded) + len(taps) - 1
    n_fft = 1 << (m - 1).bit_length()
    spectrum = np.fft.rfft(taps, n_fft)
    out = np.empty_like(x)
    for c in range(x.shape[1]):  # one channel at a time: memory of one FFT
        full = np.fft.irfft(np.fft.rfft(padded[:, c], n_fft) * spectrum, n_fft)
        out[:, c] = full[len(taps) - 1 : len(taps) - 1 + len(x)]
    return out


def source_rate(t: FloatArray, uniform: bool) -> float:
    """The rate (Hz) of stamps ``t``: from the mean interval if uniform, else the median one."""
    d = np.diff(t)
    return float(1.0 / np.mean(d)) if uniform else float(1.0 / np.median(d))


def downsample(t: FloatArray, x: FloatArray, rate_src: float, rate: float, grid: FloatArray, *,
               uniform: bool, max_values: int) -> FloatArray:
    """``x`` (N, C) on stamps ``t`` (s), low-passed for ``rate`` (Hz) and interpolated onto ``grid``.

    Args:
        rate_src: the recording's rate (Hz), above ``rate``; see :func:`source_rate`.
        grid: the new stamps (s), within ``[t[0], t[-1]]``.
        uniform: whether ``t`` is evenly spaced (else an even grid at ``rate_src`` comes first).
        max_values: the most float64 values an intermediate array may hold (ValueError above).
    """
    # Longer than twice the samples, the filter would reach past the reflected ends: cap it there
    # (a recording shorter than the filter gets a gentler one).
    half = len(lowpass_taps(rate / rate_src, 2 * len(t) + 1)) // 2
    if not uniform:
        # An even grid at the median rate over the span the filter needs, ends included.
        margin = (half + 4) / rate_src  # a few samples beyond the final filter's half
        lo, hi = max(float(t[0]), float(grid[0]) - margin), min(float(t[-1]), float(grid[-1]) + margin)
        n = int(math.ceil((hi - lo) * rate_src - 1e-9)) + 1
        if n * (x.shape[1] + 1) > max_values:
            raise ValueError(f"the anti-aliasing filter would put {n:,} samples on an even grid at the median rate "
                             f"{rate_src:g} Hz (gaps in the stamps); pass antialias=False")
        u = np.linspace(lo, hi, max(n, 2))
        x = np.column_stack([np.interp(u, t, x[:, c]) for c in range(x.shape[1])])
        t = u
        rate_src = (len(u) - 1) / (hi - lo)
    taps = lowpass_taps(rate / rate_src, 2 * len(t) + 1)
    half = len(taps) // 2
    # Only the samples the grid falls between, plus half the filter each side.
    i0 = max(int(np.searchsorted(t, grid[0], side="right")) - 1, 0)
    i1 = int(np.searchsorted(t, grid[-1], side="left"))
    a, b = max(0, i0 - half), min(len(t), i1 + half + 1)
    if (b - a + 2 * half) * 2 > max_values:
        raise ValueError(f"the anti-aliasing filter ({len(taps):,} taps over {b - a:,} samples) is too large; "
                         "lower the rate in steps or pass antialias=False")
    y = _filter(x[a:b], taps)
    return np.column_stack([np.interp(grid, t[a:b], y[:, c]) for c in range(x.shape[1])])
