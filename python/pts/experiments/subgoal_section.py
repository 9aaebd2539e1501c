"""The sit-up report's sub-goal section (paper Sec. IV-2): the MLCS of the motions' PTSs.

The paper read "b, 54, 1, 67, 2, a" off pairwise LCSs of the reference and SS sit-ups (head
gyro, hip encoders, right-arm force, shoulder encoders, left-leg force, head angle); here the
exact MLCS of all TS and SS sit-ups gives the sub-goal sequence common to every one of them.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ..spec import SensorSpec
from ..subgoals import subgoals

#: The paper's sub-goal sequence (Sec. IV-2), Table I symbols ("54": both hip encoders).
PAPER_SUBGOALS_TEXT = "b, 54, 1, 67, 2, a"

RATE_HZ = 200.0


def subgoal_results(
    demos: Sequence[np.ndarray],
    ss: Sequence[np.ndarray],
    specs: Sequence[SensorSpec],
    channels: Sequence[str],
) -> dict[str, Any]:
    """Sub-goals of TS + SS sit-ups, of TS alone and of SS alone (recordings: samples × the
    spec channels, 200 Hz)."""
    out: dict[str, Any] = {"paper": PAPER_SUBGOALS_TEXT}
    groups = {"ts_and_ss": list(demos) + list(ss), "ts": list(demos), "ss": list(ss)}
    for name, recs in groups.items():
        if not recs:
            continue
        sg = subgoals(recs, specs, rate_hz=RATE_HZ, channel_names=channels)
        out[name] = {
            "n_motions": len(recs),
            "string": sg.string,
            "exact": sg.exact,
            "steps": [
                {"symbol": sg.symbols[int(c)], "sensor": n, "mean_time_s": float(t)}
                for c, n, t in zip(sg.codes, sg.names, sg.mean_time_s)
            ],
        }
    return out


def subgoals_markdown(res: dict[str, Any]) -> str:
    """The section as Markdown."""
    lines = ["## Sub-goals: the MLCS of the sit-ups' PTSs (Sec. IV-2)", ""]
    lines.append(f"Paper (read off pairwise LCSs): **{res['paper']}**.")
    lines.append("")
    lines.append("| motions | n | sub-goal sequence | exact |")
    lines.append("|---|---|---|---|")
    labels = {"ts_and_ss": "TS and SS", "ts": "TS only", "ss": "SS only"}
    for key, label in labels.items():
        if key in res:
            r = res[key]
            lines.append(f"| {label} | {r['n_motions']} | `{r['string'] or '(none)'}` | {r['exact']} |")
    if "ts_and_ss" in res and res["ts_and_ss"]["steps"]:
        lines += ["", "TS and SS, step by step (mean time over the motions, s from each start):", "",
                  "| # | symbol | sensor | mean time (s) |", "|---|---|---|---|"]
        for j, s in enumerate(res["ts_and_ss"]["steps"], 1):
            lines.append(f"| {j} | {s['symbol']} | {s['sensor']} | {s['mean_time_s']:.3f} |")
    return "\n".join(lines) + "\n"
