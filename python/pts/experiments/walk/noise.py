"""Fig. 12(b)'s SS walks: the learned action sequence with N(0, σ) degrees added to every commanded joint.

Paper Sec. III-B2: ten successful and ten failed SS walks "produced by adding normally-distributed
random noise N(0.0, 10.0) to the walking actions". Trial k uses child k of ``SeedSequence(seed)``
(its action noise and its start), and trials run until both groups are full or ``max_tries``.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class NoisyWalks:
    """The noisy SS walks, Table I walk channels in spec order (samples × 7 each).

    Attributes:
        successes, failures: the walks that reached / did not reach the goal cell.
        tries: walks simulated; seeds: each kept walk's seed (successes first).
    """

    successes: tuple[np.ndarray, ...]
    failures: tuple[np.ndarray, ...]
    tries: int
    seeds: tuple[tuple[int, ...], tuple[int, ...]]


def noisy_walks(
    actions: Sequence[int],
    channels: Sequence[str],
    seed: int,
    *,
    n_success: int = 10,
    n_failure: int = 10,
    sigma_deg: float = 10.0,
    max_tries: int = 400,
    progress: Callable[[str], None] | None = None,
) -> NoisyWalks:
    """Simulate noisy SS walks of ``actions`` until ``n_success`` successes and ``n_failure`` failures.

    Raises:
        ValueError: for a negative σ or counts, or ``max_tries`` < 1.
    """
    from ... import sim

    if sigma_deg < 0 or n_success < 0 or n_failure < 0 or max_tries < 1:
        raise ValueError(f"need sigma_deg >= 0, counts >= 0, max_tries >= 1; got {sigma_deg}, {n_success}, "
                         f"{n_failure}, {max_tries}")
    ok: list[np.ndarray] = []
    bad: list[np.ndarray] = []
    ok_seeds: list[int] = []
    bad_seeds: list[int] = []
    tries = 0
    children = np.random.SeedSequence([seed, 12]).generate_state(max_tries)
    for k in range(max_tries):
        if len(ok) >= n_success and len(bad) >= n_failure:
            break
        s = int(children[k])
        rec = sim.walk_episode(list(actions), s, action_noise_deg=sigma_deg)
        tries += 1
        x = np.ascontiguousarray(rec.columns(list(channels)))
        if rec.success and len(ok) < n_success:
            ok.append(x)
            ok_seeds.append(s)
        elif not rec.success and len(bad) < n_failure:
            bad.append(x)
            bad_seeds.append(s)
        if progress is not None and tries % 50 == 0:
            progress(f"  noisy SS walks: {tries} tried, {len(ok)} successes, {len(bad)} failures")
    return NoisyWalks(tuple(ok), tuple(bad), tries, (tuple(ok_seeds), tuple(bad_seeds)))
