"""pts.detect on HuGaDB's labelled sit/stand boundaries (``../shared/data/HuGaDB``, all defaults).

A boundary is a sample where the activity label changes to or from standing up (7) or sitting
down (6); it is found if a change point lies within 0.5 s of it. Every change point not within
0.5 s of a boundary is a false alarm. Usage::

    python benches/detect_hugadb.py [--data DIR]
"""

from __future__ import annotations

import argparse
import glob
import os
import time
from pathlib import Path

import numpy as np

import pts
from pts.io import hugadb


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    default = os.environ.get("PTS_DEV_DATA") or str(Path(__file__).resolve().parents[2] / "shared" / "data")
    ap.add_argument("--data", default=default)
    a = ap.parse_args()
    files = sorted(glob.glob(str(Path(a.data) / "HuGaDB" / "*.txt")))
    if not files:
        raise SystemExit(f"no HuGaDB file under {a.data}")
    rec, act = hugadb.read_labelled(files[0])
    rate = rec.rate_hz or 58.8
    act = np.asarray(act)
    true = [i for i in range(1, len(act)) if act[i] != act[i - 1] and {int(act[i]), int(act[i - 1])} & {6, 7}]
    t0 = time.perf_counter()
    cps = pts.detect(rec.data)
    dt = time.perf_counter() - t0
    tol = 0.5 * rate
    errors = [float(np.min(np.abs(cps - t))) / rate if len(cps) else float("inf") for t in true]
    false_alarms = [int(c) for c in cps if np.min(np.abs(np.array(true) - c)) > tol]
    print(f"{Path(files[0]).name}: {len(rec.data)} samples x {rec.data.shape[1]} channels at {rate:.1f} Hz")
    print(f"boundaries {len(true)}, found within 0.5 s {sum(e <= 0.5 for e in errors)}, "
          f"false alarms {len(false_alarms)}, change points {len(cps)}, {dt:.2f} s")
    print("distance of each boundary to the nearest change point (s):", [round(e, 2) for e in errors])


if __name__ == "__main__":
    main()
