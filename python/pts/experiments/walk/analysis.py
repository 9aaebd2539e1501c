"""The numbers of Table III(b), Fig. 12(b) and Table IV (walk columns), from finished runs and walks."""

from __future__ import annotations

from collections import Counter
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from .. import paper
from . import paper as walk_paper
from ..analysis import similarities, speed_summary
from .demonstration import WalkDemos

REWARD_LABELS = paper.LABELS


def table_iii_walk(runs: Mapping[str, list[dict[str, Any]]], max_episodes: int) -> list[dict[str, Any]]:
    """One row per reward: average speed, successful runs, runs converged within 200 episodes.

    ``avg_speed`` counts a failed run as ``max_episodes``; ``avg_speed_converged`` averages the
    converged runs only (what the paper's 390 / 477 with 9 / 10 successful runs most likely are).
    """
    base = [r["speed"] if r["converged"] else max_episodes for r in runs.get("none", [])]
    rows = []
    for reward in paper.ALL_REWARDS:
        rs = runs.get(reward, [])
        if not rs:
            continue
        row = speed_summary(rs, base if reward != "none" else [], max_episodes, walk_paper.FAST_EPISODES)
        p = walk_paper.TABLE_III_WALK.get(reward)
        fast = row.pop("fast")
        rows.append({"reward": reward, "label": REWARD_LABELS[reward]} | row | {
            "within_200": fast, "paper_avg_speed": None if p is None else p[0],
            "paper_successful": None if p is None else p[1], "paper_within_200": None if p is None else p[2],
        })
    return rows


def learned_sequence(runs: Mapping[str, list[dict[str, Any]]], n_consecutive: int) -> tuple[int, ...] | None:
    """The action sequence most often taken in the successful streaks that ended the converged runs.

    Ties go to the sequence seen first (rewards in the paper's order, runs in index order).
    None if no run converged.
    """
    seqs: Counter[tuple[int, ...]] = Counter()
    first: dict[tuple[int, ...], int] = {}
    for reward in ("none", "PTS", "ED", "TW"):
        for r in runs.get(reward, []):
            if not r["converged"]:
                continue
            for acts in r["actions"][-n_consecutive:]:
                key = tuple(int(a) for a in acts)
                seqs[key] += 1
                first.setdefault(key, len(first))
    if not seqs:
        return None
    return min(seqs, key=lambda k: (-seqs[k], first[k]))


def robustness_walk(demos: WalkDemos, groups: Mapping[str, Sequence[np.ndarray]]) -> dict[str, Any]:
    """Fig. 12(b): ED, TW and PTS similarity of each motion group to the reference TS walk.

    ``groups`` maps "bad", "ss" and "failure" to motions (samples × Table I walk channels); the
    "good" group is the good-support demonstrations other than the reference. The TS boundary of a
    measure is the least similar good-support demonstration; a motion is *inside* if its
    similarity is at least the boundary.
    """
    phase = demos.phase
    motions: dict[str, list[np.ndarray]] = {
        "good": [d for j, d in enumerate(phase.demos) if j != phase.reference],
        **{g: list(groups.get(g, [])) for g in ("bad", "ss", "failure")},
    }
    sims = {g: [similarities(phase, m) for m in ms] for g, ms in motions.items()}
    out: dict[str, Any] = {"n": {g: len(v) for g, v in sims.items()}, "measures": {},
                           "lengths": {g: [int(s["length"]) for s in v] for g, v in sims.items()}}
    for m in ("ED", "TW", "PTS"):
        vals = {g: [s[m] for s in v] for g, v in sims.items()}
        boundary = min(vals["good"]) if vals["good"] else float("nan")
        inside = {g: (float(np.mean([x >= boundary for x in v])) if v else None) for g, v in vals.items()}
        paper = walk_paper.FIG_12B[m]
        out["measures"][m] = {"values": vals, "boundary": boundary, "inside": inside,
                              "paper_boundary": paper["boundary"], "paper_inside": paper["inside"]}
    return out


def table_iv_walk(demos: WalkDemos, ss_lengths: Sequence[int]) -> dict[str, Any]:
    """Mean, variance and standard deviation of the PTS lengths of the TS and SS walks."""
    def stats(kind: str, x: Sequence[int]) -> dict[str, Any]:
        a = np.asarray(x, dtype=np.float64)
        mean, var = walk_paper.TABLE_IV_WALK[kind]
        base: dict[str, Any] = {"n": int(a.size), "mean": None, "var": None, "std": None}
        if a.size:
            base.update(mean=float(a.mean()), var=float(a.var(ddof=1)) if a.size > 1 else 0.0,
                        std=float(a.std(ddof=1)) if a.size > 1 else 0.0)
        return base | {"paper_mean": mean, "paper_variance": var}

    return {"TS": stats("TS", [len(e) for e in demos.phase.encodings]), "SS": stats("SS", list(ss_lengths))}

