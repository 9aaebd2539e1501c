"""A built-in multi-sensor example: a synthetic 4-sensor motion and a warped, rescaled copy.

Each sensor's signal is piecewise in *phase* u ∈ [0, 1]: within a phase it oscillates with its
own mean, amplitude and frequency, so every phase boundary is a change RSST can see. The copy
runs the same phases on a non-linear, longer clock (a timing gap) with every amplitude scaled
(an amplitude gap) and fresh noise — the situation of the paper's Fig. 2.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._validate import FloatArray
from .baselines import similarity_ed, similarity_tw
from .encoding import Encoding, encode
from .sequences import lcs, similarity_pts
from .spec import SensorSpec

RATE_HZ = 200.0

# Per sensor: phase boundaries (in u) and (mean, amplitude, cycles per unit u) of each phase.
_SENSORS: dict[str, tuple[list[float], list[tuple[float, float, float]]]] = {
    "A": ([0.25, 0.6], [(0.0, 0.3, 18.0), (1.5, 1.0, 40.0), (0.5, 0.2, 12.0)]),
    "B": ([0.4, 0.8], [(0.0, 0.5, 25.0), (-1.0, 0.1, 10.0), (0.8, 0.8, 35.0)]),
    "C": ([0.15, 0.5, 0.7], [(0.2, 0.2, 15.0), (0.2, 1.2, 30.0), (2.0, 0.3, 20.0), (0.0, 0.6, 45.0)]),
    "D": ([0.33], [(0.0, 0.4, 22.0), (1.0, 0.4, 50.0)]),
}


@dataclass(frozen=True)
class DemoResult:
    """What :func:`run_demo` computed."""

    reference: FloatArray
    copy: FloatArray
    specs: tuple[SensorSpec, ...]
    enc_reference: Encoding
    enc_copy: Encoding
    sim_pts: float
    sim_ed: float
    sim_tw: float
    sim_ed_self: float
    sim_tw_self: float


def _synth(u: FloatArray, scale: float, rng: np.random.Generator) -> FloatArray:
    cols = []
    for bounds, phases in _SENSORS.values():
        k = np.searchsorted(np.asarray(bounds), u, side="right")
        mean = np.array([p[0] for p in phases])[k]
        amp = np.array([p[1] for p in phases])[k]
        cyc = np.array([p[2] for p in phases])[k]
        x = mean + amp * np.sin(2 * np.pi * cyc * u)
        cols.append(scale * (x + 0.02 * rng.standard_normal(u.size)))
    return np.column_stack(cols)


def example_recordings(seed: int = 0) -> tuple[FloatArray, FloatArray]:
    """The reference motion, (400, 4) at 200 Hz, and its copy, (520, 4): same phases on a
    warped clock u = s + 0.12·sin(π s), amplitudes × 1.8, fresh noise."""
    rng = np.random.default_rng(seed)
    ref = _synth(np.linspace(0.0, 1.0, 400), 1.0, rng)
    s = np.linspace(0.0, 1.0, 520)
    warped = s + 0.12 * np.sin(np.pi * s)
    return ref, _synth(warped, 1.8, rng)


def example_specs() -> tuple[SensorSpec, ...]:
    """One spec per demo sensor (n_r = n_c = 10, defaults otherwise)."""
    return tuple(SensorSpec(symbol=s, n_r=10, n_c=10, name=f"sensor {s}") for s in _SENSORS)


def run_demo(seed: int = 0) -> DemoResult:
    """Encodes both recordings and compares them by PTS, ED and TW."""
    ref, cp = example_recordings(seed)
    specs = example_specs()
    e_ref, e_cp = encode(ref, specs), encode(cp, specs)
    # Scale ED/TW by the reference's size so the three indices share a range.
    c = 1.0 / float(np.linalg.norm(ref, axis=0).sum())
    return DemoResult(
        ref, cp, specs, e_ref, e_cp,
        sim_pts=similarity_pts(e_ref.codes, e_cp.codes),
        sim_ed=similarity_ed(ref, cp, c_e=c),
        sim_tw=similarity_tw(ref, cp, c_t=c),
        sim_ed_self=similarity_ed(ref, ref, c_e=c),
        sim_tw_self=similarity_tw(ref, ref, c_t=c),
    )


def format_demo(r: DemoResult) -> str:
    """A human-readable report of :func:`run_demo`."""
    lines = [
        "pts demo: a 4-sensor motion (400 samples @ 200 Hz) and a time-warped (520 samples),",
        "          ×1.8 rescaled copy with fresh noise; RSST n_r = n_c = 10, peaks ≥ 0.1·max",
        "",
        "change points (sample index / seconds):",
    ]
    for name, enc in (("reference", r.enc_reference), ("copy", r.enc_copy)):
        lines.append(f"  {name}:")
        for sym, t in zip(enc.symbols, enc.times):
            secs = ", ".join(f"{i}/{i / RATE_HZ:.3f}s" for i in t)
            lines.append(f"    {sym}: {secs}")
    common = lcs(r.enc_reference.string, r.enc_copy.string)
    lines += [
        "",
        f"PTS reference: {r.enc_reference.string}  (|o_r| = {len(r.enc_reference)})",
        f"PTS copy:      {r.enc_copy.string}  (|o_c| = {len(r.enc_copy)})",
        f"LCS:           {common}",
        "",
        "similarity of the copy to the reference (1 = identical; eqs. 9-11;",
        "ED/TW scaled by c = 1 / Σ‖reference channel‖):",
        f"  PTS  |LCS|/|o_r| = {r.sim_pts:.3f}",
        f"  TW   g^T         = {r.sim_tw:.3f}   (reference vs itself: {r.sim_tw_self:.3f})",
        f"  ED   g^E         = {r.sim_ed:.3f}   (reference vs itself: {r.sim_ed_self:.3f})",
    ]
    return "\n".join(lines)
