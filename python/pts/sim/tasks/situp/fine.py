"""The fine sit-up: the paper's sit-up with K decisions and a half-way posture (beyond the paper).

In the paper's sit-up (decisions at 0.0 and 0.6 s; a0, a1, keep) the shaping term f(s, s')
of eq. (7) can be non-zero only on the last transition of a successful episode, so a
sub-goal reward cannot steer any decision. The fine sit-up keeps the scene, the sensors,
the 1.2 s episode, the success test and eq. (12), and changes only what the agent decides:

* K decisions, at t_k = k·T/K for k = 0 … K−1 (T = 1.2 s; K = 4: 0.0, 0.3, 0.6, 0.9 s);
* four actions: a0, a1 (Table II), a2 = keep the last commanded posture, and a3, the
  half-way posture (each joint angle the mean of a0's and a1's, ``[fine]`` in situp.toml);
* K + 1 states by eq. (12), the references recorded at t_0 … t_{K−1} and T of the nominal
  (noise-free) a1-only sit-up; the start state s_s = 0, the goal state s_g = K;
* success: s_g at T and the signed upright test, as in the paper's task.

States 1 … K−1 are reached part of the way up, so transitions out of them carry f and the
decisions taken there decide the outcome (a0 at 0.3 or 0.6 s undoes a started sit-up).
"""

from __future__ import annotations

import dataclasses
from typing import Any

from ... import presets
from ...scene import SitUpConfig

#: The fine sit-up's actions by index: the paper's three, then the half-way posture.
FINE_ACTIONS: tuple[str, ...] = ("a0", "a1", "a2", "a3")
#: The half-way posture's name.
HALFWAY = "a3"


def fine_table() -> dict[str, Any]:
    """The ``[fine]`` table of situp.toml: the default K and the half-way posture (deg)."""
    return presets.load("situp.toml")["fine"]


def default_decisions() -> int:
    """The default K of the fine sit-up (``[fine].decisions``)."""
    return int(fine_table()["decisions"])


def decision_times(decisions: int, episode_s: float) -> tuple[float, ...]:
    """t_k = k·T/K, k = 0 … K−1, in s (rounded to the 5 ms sample grid's µs)."""
    return tuple(round(k * episode_s / decisions, 6) for k in range(decisions))


def check_decisions(decisions: object) -> int:
    """``decisions`` as an int K with 2 <= K <= 24 (decision intervals of at least 50 ms);
    TypeError / ValueError otherwise."""
    if isinstance(decisions, bool) or not isinstance(decisions, int):
        raise TypeError(f"decisions must be an int, got {type(decisions).__name__} {decisions!r}")
    if not 2 <= decisions <= 24:
        raise ValueError(f"decisions must be in 2 … 24 (at least 50 ms per decision), got {decisions}")
    return decisions


def fine_config(decisions: int, base: SitUpConfig | None = None) -> SitUpConfig:
    """The fine sit-up's configuration: ``base`` (default situp.toml) with K = ``decisions``
    evenly spaced decision times and the four actions of :data:`FINE_ACTIONS`.

    Raises:
        TypeError, ValueError: for a K that is not an int in 2 … 24.
    """
    k = check_decisions(decisions)
    cfg = base or SitUpConfig.from_toml()
    postures = dict(cfg.postures) | {HALFWAY: dict(fine_table()["postures"][HALFWAY])}
    return dataclasses.replace(cfg, decision_times=decision_times(k, cfg.episode_s), postures=postures,
                               actions=FINE_ACTIONS)
