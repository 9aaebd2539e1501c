"""The numbers of Table III, Fig. 12(a) and Table IV, from finished runs and recordings."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ..baselines import similarity_ed, similarity_tw
from ..encoding import encode
from ..sequences import similarity_pts
from . import paper
from .demonstration import DemoPhase

#: Table III's last column: runs converged within this many episodes.
FAST_EPISODES = 14


def speed_summary(rs: list[dict[str, Any]], base: list[int], max_episodes: int, fast_episodes: int) -> dict[str, Any]:
    """Learning speed of one reward's runs: average, converged-only average, successes, fast runs.

    A failed run counts as ``max_episodes`` (what it used) in ``avg_speed``; ``fast`` counts the runs
    converged within ``fast_episodes``; ``vs_none`` compares run k with run k of ``base`` (the same
    seed without sub-goals), None when ``base`` is empty or of another length.
    """
    used = [r["speed"] if r["converged"] else max_episodes for r in rs]
    conv = [r["speed"] for r in rs if r["converged"]]
    return {
        "runs": len(rs), "avg_speed": float(np.mean(used)),
        "avg_speed_converged": float(np.mean(conv)) if conv else None,
        "median_speed": float(np.median(used)),
        "successful": len(conv), "fast": sum(s <= fast_episodes for s in conv),
        "vs_none": _paired(used, base) if base and len(base) == len(used) else None,
    }


def table_iii(runs: dict[str, list[dict[str, Any]]], max_episodes: int, *, paper_task: bool = True) -> list[dict[str, Any]]:
    """One row per reward: average speed, successful runs, runs within 14 episodes.

    ``avg_speed`` counts a failed run as ``max_episodes`` (what it used); ``avg_speed_converged``
    averages the converged runs only (the paper does not say which it printed). The paper's
    columns are None for a task the paper did not run (``paper_task=False``: the fine sit-up).
    """
    rows = []
    base = [r["speed"] if r["converged"] else max_episodes for r in runs.get("none", [])]
    for reward in paper.ALL_REWARDS:
        rs = runs.get(reward, [])
        if not rs:
            continue
        row = speed_summary(rs, base if reward != "none" else [], max_episodes, FAST_EPISODES)
        p = paper.TABLE_III.get(reward, (None, None, None)) if paper_task else (None, None, None)
        fast = row.pop("fast")
        rows.append({"reward": reward, "label": paper.LABELS[reward]} | row | {
            "under_14": fast, "paper_avg_speed": p[0], "paper_successful": p[1], "paper_under_14": p[2],
        })
    return rows


def _paired(used: list[int], base: list[int]) -> dict[str, int]:
    return {"faster": sum(u < b for u, b in zip(used, base)), "same": sum(u == b for u, b in zip(used, base)),
            "slower": sum(u > b for u, b in zip(used, base))}


def similarities(demo: DemoPhase, motion: np.ndarray) -> dict[str, float]:
    """ED, TW and PTS similarity of a whole motion (samples × Table I channels) to the reference;
    PTS (and its ``length``) in the demonstration phase's variant (:attr:`DemoPhase.variant`)."""
    ref = demo.demos[demo.reference]
    if demo.variant == "paper":
        codes = encode(motion, demo.specs, channel_names=demo.channels).codes
        pts_sim, n = similarity_pts(demo.reference_codes, codes), codes.size
    else:
        enc = demo.encode(motion)
        pts_sim, n = demo.similarity(enc), len(enc.codes)
    return {
        "ED": similarity_ed(ref, motion, c_e=demo.c_e),
        "TW": similarity_tw(ref, motion, c_t=demo.c_t),
        "PTS": pts_sim,
        "length": float(n),
    }


def robustness(demo: DemoPhase, ss: Sequence[np.ndarray]) -> dict[str, Any]:
    """Fig. 12(a): similarity of each TS demonstration and SS sit-up to the reference.

    The TS boundary of each measure is the least similar demonstration (the reference itself
    excluded); an SS motion is *inside* if its similarity is at least the boundary.
    """
    ts = [similarities(demo, d) for j, d in enumerate(demo.demos) if j != demo.reference]
    ssv = [similarities(demo, m) for m in ss]
    out: dict[str, Any] = {"n_ts": len(ts), "n_ss": len(ssv), "measures": {}}
    for m in ("ED", "TW", "PTS"):
        t = [s[m] for s in ts]
        s_ = [s[m] for s in ssv]
        boundary = min(t) if t else float("nan")
        out["measures"][m] = {
            "ts": t, "ss": s_, "boundary": boundary,
            "ss_inside": float(np.mean([v >= boundary for v in s_])) if s_ else None,
            "paper_ss_inside": paper.FIG_12A_SS_INSIDE[m],
        }
    out["ss_lengths"] = [int(s["length"]) for s in ssv]
    return out


def table_iv(demo: DemoPhase, ss_lengths: Sequence[int]) -> dict[str, Any]:
    """Mean, variance and standard deviation of PTS lengths of the TS and SS sit-ups."""
    def stats(x: Sequence[int]) -> dict[str, float | int | None]:
        a = np.asarray(x, dtype=np.float64)
        if a.size == 0:
            return {"n": 0, "mean": None, "var": None, "std": None}
        return {"n": int(a.size), "mean": float(a.mean()), "var": float(a.var(ddof=1)) if a.size > 1 else 0.0,
                "std": float(a.std(ddof=1)) if a.size > 1 else 0.0}

    def with_paper(kind: str, x: Sequence[int]) -> dict[str, Any]:
        mean, var = paper.TABLE_IV[kind]
        return stats(x) | {"paper_mean": mean, "paper_variance": var}

    return {"TS": with_paper("TS", [len(e) for e in demo.encodings]), "SS": with_paper("SS", list(ss_lengths))}


def mean_convergence(runs: list[dict[str, Any]]) -> float | None:
    """Average speed of the converged runs (Fig. 8a's vertical line), None if none converged."""
    conv = [r["speed"] for r in runs if r["converged"]]
    return float(np.mean(conv)) if conv else None


def smooth(x: Sequence[float], window: int = 3) -> np.ndarray:
    """Trailing moving average over ``window`` episodes (fewer at the start): Fig. 8's low-pass."""
    a = np.asarray(x, dtype=np.float64)
    c = np.cumsum(np.concatenate([[0.0], a]))
    n = np.arange(1, a.size + 1)
    lo = np.maximum(n - window, 0)
    return (c[n] - c[lo]) / (n - lo)


def shaping_usage(runs: dict[str, list[dict[str, Any]]]) -> dict[str, dict[str, Any]]:
    """Where the sub-goal terms f (eq. 7) entered the rewards: f = r − eq. (5)'s task reward.

    Per reward kind: transitions, how many had f ≠ 0, how many of those were the last transition
    of a successful episode (the only place eq. 6 keeps f when eq. 7 zeroes f out of s_s and every
    intermediate state is s_s or leads straight to the end), and the mean f there. Also the mean
    f summed over the *earlier* transitions of an episode, for the episodes that then succeeded and
    for those that failed: a sub-goal that can steer the agent gives the first more than the second.
    """
    out = {}
    for kind, rs in runs.items():
        n = nonzero = on_success = 0
        f_success: list[float] = []
        early: dict[bool, list[float]] = {True: [], False: []}
        for r in rs:
            for rewards, ok in zip(r.get("rewards", []), r["successes"]):
                last = len(rewards) - 1
                early[bool(ok)].append(float(sum(rewards[:last])))  # task reward is 0 before the end
                for k, rew in enumerate(rewards):
                    task = (1.0 if ok else -1.0) if k == last else 0.0
                    f = rew - task
                    n += 1
                    if abs(f) > 1e-12:
                        nonzero += 1
                        on_success += int(k == last and ok)
                    if k == last and ok:
                        f_success.append(f)
        out[kind] = {"transitions": n, "nonzero_f": nonzero, "nonzero_f_on_final_success": on_success,
                     "mean_f_on_final_success": float(np.mean(f_success)) if f_success else None,
                     "mean_early_f_success": float(np.mean(early[True])) if early[True] else None,
                     "mean_early_f_failure": float(np.mean(early[False])) if early[False] else None}
    return out
