"""Demonstration phase of the walk (paper Sec. III-A2): TS walks with good and with bad support.

The good-support walks are the demonstrations: they are encoded under Table I's walk specs
(simulation column), the reference is selected by eq. (1) among them and c^E, c^T are calibrated
on them. The bad-support walks (the teacher lets a foot stick, Fig. 10c) are only compared with
the reference in Fig. 12(b).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ...presets import table_i
from ..demonstration import DemoPhase, from_recordings


@dataclass(frozen=True)
class WalkDemos:
    """The walk's demonstration phase.

    Attributes:
        phase: the good-support demonstrations as a :class:`DemoPhase` (reference, sub-goals).
        bad: the bad-support TS walks, Table I walk channels in spec order, (N_j, 7) each.
        bad_success: whether each bad-support walk completed its steps.
        discarded: indices (demonstration seeds' children) of good-support walks that failed and were
            replaced by the next child, so that the phase has ``n_demos`` successful walks.
        seconds: wall time of the simulation.
    """

    phase: DemoPhase
    bad: tuple[np.ndarray, ...]
    bad_success: tuple[bool, ...]
    discarded: tuple[int, ...] = ()
    seconds: dict[str, float] = field(default_factory=dict)

    def summary(self) -> dict[str, Any]:
        """JSON-ready description (no raw samples)."""
        return self.phase.summary() | {
            "n_bad": len(self.bad), "bad_success": list(self.bad_success), "bad_samples": [int(b.shape[0]) for b in self.bad],
            "discarded": list(self.discarded), "simulate_s": self.seconds.get("simulate"),
        }


def walk_specs() -> list:
    """Paper Table I (walk, simulation column) as specs whose channels are simulator names."""
    return list(table_i("walk", "sim"))


def walk_demonstration_phase(n_demos: int, n_bad: int, seed: int, *, max_tries: int | None = None,
                             variant: str = "paper") -> WalkDemos:
    """``n_demos`` successful good-support TS walks and ``n_bad`` bad-support ones, reproducible from ``seed``.

    Good-support walk k uses child k of ``SeedSequence(seed)`` (``pts.sim.demonstrate``); a walk that
    fails (falls) is left out and the next child is used, up to ``max_tries`` (default 2 · n_demos).

    ``variant``: the PTS variant (:mod:`pts.variants`) of the encodings, the reference rule and g^P.

    Raises:
        RuntimeError: if fewer than ``n_demos`` of ``max_tries`` good-support walks succeed.
    """
    from ... import sim  # the simulator is imported only by the experiments that need it

    if n_demos < 1 or n_bad < 0:
        raise ValueError(f"need n_demos >= 1 and n_bad >= 0, got {n_demos} and {n_bad}")
    specs = walk_specs()
    channels = [str(s.channel) for s in specs]
    tries = max_tries or 2 * n_demos
    t0 = time.perf_counter()
    n = n_demos
    while True:
        recs = sim.demonstrate("walk", n=n, seed=seed, support="good")
        ok = [i for i, r in enumerate(recs) if r.success]
        if len(ok) >= n_demos or n >= tries:
            break
        n = min(tries, n + (n_demos - len(ok)))
    if len(ok) < n_demos:
        raise RuntimeError(f"only {len(ok)} of {n} good-support TS walks succeeded (need {n_demos}); "
                           "the walking simulation is not ready")
    ok = ok[:n_demos]
    discarded = tuple(i for i in range(ok[-1] + 1) if i not in ok)
    bad_recs = sim.demonstrate("walk", n=n_bad, seed=seed + 1, support="bad") if n_bad else []
    t_sim = time.perf_counter() - t0
    phase = from_recordings([recs[i].columns(channels) for i in ok], specs, variant=variant)
    phase.seconds["simulate"] = t_sim
    return WalkDemos(
        phase=phase,
        bad=tuple(np.ascontiguousarray(r.columns(channels)) for r in bad_recs),
        bad_success=tuple(bool(r.success) for r in bad_recs),
        discarded=discarded,
        seconds={"simulate": t_sim},
    )
