"""Labelled collections from public data, ready for :func:`pts.evaluation.evaluate`.

``basic_motions(folder)``: the UEA BasicMotions archive (``BasicMotions_TRAIN.ts`` and
``_TEST.ts``: 6 channels, 10 Hz, 4 classes), with its official train/test split.
``hugadb_sit_stand(path)``: the stand-up (activity 7) and sit-down (6) segments of one HuGaDB
recording, grouped by cycle (one sit → stand → sit: a stand-up and the sit-down after it), for
leave-one-cycle-out.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ..io import hugadb, ts
from ..recording import Recording

BASIC_MOTIONS_RATE_HZ = 10.0
STAND_UP, SIT_DOWN = 7, 6


@dataclass(frozen=True)
class Collection:
    """Recordings with what ``evaluate`` needs: one label, group and (optional) split each."""

    recordings: list[Recording]
    labels: list[str]
    groups: list[str]
    splits: list[str] | None = None

    def __len__(self) -> int:
        return len(self.recordings)


def basic_motions(folder: str | Path) -> Collection:
    """BasicMotions: the 40 TRAIN cases then the 40 TEST cases; ``splits`` train/test; the
    groups are the splits (the archive does not say who moved)."""
    recs: list[Recording] = []
    labels: list[str] = []
    splits: list[str] = []
    for side in ("TRAIN", "TEST"):
        for rec, label in ts.read_cases(Path(folder) / f"BasicMotions_{side}.ts", rate_hz=BASIC_MOTIONS_RATE_HZ):
            recs.append(rec)
            labels.append(label)
            splits.append(side.lower())
    return Collection(recs, labels, list(splits), splits)


def hugadb_sit_stand(path: str | Path, rate_hz: float | None = None) -> Collection:
    """Stand-up (label ``standing_up``) and sit-down (``sitting_down``) segments of a HuGaDB
    file, in file order; group ``cycle<k>``: the k-th stand-up and the sit-down that follows it.

    Raises:
        ValueError: the file has no stand-up.
    """
    recs: list[Recording] = []
    labels: list[str] = []
    groups: list[str] = []
    cycle = -1
    for rec, act, _, _ in hugadb.read_segments(path, rate_hz):
        if act == STAND_UP:
            cycle += 1
        if act not in (STAND_UP, SIT_DOWN) or cycle < 0:
            continue  # a sit-down before the first stand-up belongs to no cycle
        recs.append(rec)
        labels.append(hugadb.ACTIVITIES[act])
        groups.append(f"cycle{cycle}")
    if not recs:
        raise ValueError(f"{path}: no stand-up (activity {STAND_UP}) segment")
    return Collection(recs, labels, groups)
