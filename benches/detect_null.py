"""pts.detect on series with no change: how many get a change point (all defaults).

Families: white noise, random walks and AR(1) with φ = 0.5, 0.9, 0.99; 30 series each (seed 1),
10 at each of n = 3,000, 30,000 and 100,000 (``--short``: n = 1,000, 3,000, 10,000). Each is run
1-D and as 2-, 3- and 4-channel series whose channels share the family and are mixed by a fixed
random correlation (the joint test of 2–4 channels is the full-covariance one). Usage::

    python benches/detect_null.py [--short] [--dims 1,2,3,4]
"""

from __future__ import annotations

import argparse

import numpy as np
from scipy.signal import lfilter

import pts

FAMILIES = {"white": None, "random walk": 1.0, "ar 0.5": 0.5, "ar 0.9": 0.9, "ar 0.99": 0.99}


def series(kind: str, n: int, d: int, rng: np.random.Generator) -> np.ndarray:
    e = rng.normal(size=(n, d))
    if d > 1:
        a = rng.normal(size=(d, d))
        e = e @ np.linalg.cholesky(np.corrcoef(a) + 0.1 * np.eye(d)).T
    phi = FAMILIES[kind]
    x = e if phi is None else lfilter([1], [1, -phi], e, axis=0)
    return x[:, 0] if d == 1 else x


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--short", action="store_true")
    ap.add_argument("--dims", default="1,2,3,4")
    a = ap.parse_args()
    lengths = (1000, 3000, 10000) if a.short else (3000, 30000, 100000)
    for d in (int(v) for v in a.dims.split(",")):
        rng = np.random.default_rng(1)
        total = hits = 0
        per = {}
        for kind in FAMILIES:
            k = 0
            for n in lengths:
                for _ in range(10):
                    k += len(pts.detect(series(kind, n, d, rng))) > 0
            per[kind] = k
            hits += k
            total += 30
        print(f"d={d}: {hits} of {total} series with a change point  " + ", ".join(f"{k} {v}/30" for k, v in per.items()))


if __name__ == "__main__":
    main()
