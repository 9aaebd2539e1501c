"""The paper's published walking numbers, printed next to ours (never used in a computation)."""

from __future__ import annotations

#: Sec. III-A2 / Table III(b): reward -> (average convergence speed, successful runs, runs within 200
#: episodes), 10 runs each. The paper ran no ED or TW walk learning (our extension): None.
TABLE_III_WALK: dict[str, tuple[float, int, int] | None] = {
    "none": (477.0, 10, 1),
    "PTS": (390.0, 9, 4),
    "ED": None,
    "TW": None,
}

#: Table IV, walk columns: PTS length (average, "variance" as printed) of TS and SS walks.
TABLE_IV_WALK: dict[str, tuple[float, float]] = {"TS": (50.7, 19.9), "SS": (49.0, 43.0)}

#: Fig. 12(b): boundary printed in the text (None where the paper gives none) and, per motion group,
#: whether the paper has it inside the TS boundary ("good" = TS with good support, "bad" = TS with bad
#: support, "ss" = successful SS walks, "failure" = failed SS walks).
FIG_12B: dict[str, dict[str, object]] = {
    "ED": {"boundary": 0.34, "inside": {"good": True, "bad": None, "ss": False, "failure": False}},
    "TW": {"boundary": 0.61, "inside": {"good": True, "bad": None, "ss": True, "failure": True}},
    "PTS": {"boundary": 0.72, "inside": {"good": True, "bad": False, "ss": True, "failure": False}},
}

#: Runs converged within this many episodes: Table III(b)'s last column.
FAST_EPISODES = 200
#: Fig. 8(b)'s low-pass window (episodes).
SMOOTH_EPISODES = 80

GROUPS: dict[str, str] = {
    "good": "with good support (TS)",
    "bad": "with bad support (TS)",
    "ss": "without support (SS)",
    "failure": "failure (SS)",
}
