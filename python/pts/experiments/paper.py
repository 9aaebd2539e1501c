"""The paper's published sit-up numbers, to print next to ours (never used in a computation)."""

from __future__ import annotations

#: Table III: sub-goal reward -> (average speed, successful runs, runs under 14 episodes), 10 runs each.
TABLE_III: dict[str, tuple[float, int, int]] = {
    "none": (18.0, 10, 2),
    "PTS": (14.3, 9, 8),
    "ED": (19.9, 8, 4),
    "TW": (16.9, 10, 4),
}

#: Table IV, sit-up columns: PTS length (average, "variance" as printed) of TS and SS motions.
TABLE_IV: dict[str, tuple[float, float]] = {"TS": (35.39, 6.63), "SS": (29.0, 7.4)}

#: Fig. 12(a), simulated sit-up: which measures put the SS sit-ups inside the TS boundary.
FIG_12A_SS_INSIDE: dict[str, bool] = {"ED": False, "TW": False, "PTS": True}

#: Reward kinds in the paper's order, and their labels.
REWARDS: tuple[str, ...] = ("none", "PTS", "ED", "TW")
#: Every reward kind the experiments run: the paper's, then g^M of the demonstrations' shared
#: sub-goals (beyond the paper, :class:`pts.learn.MlcsSubGoal`).
ALL_REWARDS: tuple[str, ...] = (*REWARDS, "MLCS")
LABELS: dict[str, str] = {"none": "None", "PTS": "PTS", "ED": "Euclidean", "TW": "TW", "MLCS": "MLCS sub-goals"}
