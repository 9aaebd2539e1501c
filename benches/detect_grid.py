"""Change-point detection on a fixed grid of ruptures' synthetic generators, side by side.

The grid (declared here, before any tuning of ``pts.detect``, and never changed to favour it):
- ``pw_constant`` (mean shifts) and ``pw_linear`` (changes of a linear regression's
  coefficients): n ∈ {500, 2000}, d ∈ {1, 3}, noise_std ∈ {0.5, 1, 2}, n_bkps ∈ {2, 5};
- ``pw_wavy`` (frequency changes, 1-D): n ∈ {500, 2000}, noise_std ∈ {0.5, 1, 2}, n_bkps ∈ {2, 5};
- ``pw_normal`` (2-D covariance changes): n ∈ {500, 2000}, n_bkps ∈ {2, 5};
- three seeds each (0, 1, 2): 192 series.

Methods, in one run: ``pts.detect`` with all defaults; the paper's fixed RSST setting
(n_r = n_c = 10, threshold 0.1, peak window n_r, per channel, change points merged across
channels within 5 samples); ruptures ``Pelt`` and ``Binseg`` with the ``l2`` and ``rbf``
costs (min_size 2, jump 5) and BIC-style penalties: ``l2``: σ̂²·(d + 1)·log n with σ̂ the
median over channels of the MAD of first differences / (√2 · 0.6745); ``rbf``: (d + 1)·log n / 2
(the rbf cost counts each sample at most once; its per-sample scale is that of a
standardised variance).

Metrics: F1 with a margin of 5 samples (ruptures.metrics.precision_recall; no prediction
scores F1 = 0) and segment covering (Arbeláez et al. 2011). The baselines' predictions are
cached per series and ruptures version (the rbf cost is slow), by default in
``~/.cache/pts/detect_grid.json``; ``--no-cache`` recomputes them. Usage::

    python benches/detect_grid.py [--quick] [--json OUT] [--methods a,b] [--cache FILE | --no-cache]
"""

from __future__ import annotations

import argparse
import itertools
import json
import os
import sys
import time
from collections import defaultdict
from typing import Any, Callable

import numpy as np


def grid(quick: bool = False) -> list[dict[str, Any]]:
    """The fixed grid of generator settings (``quick``: the first seed only)."""
    seeds = (0,) if quick else (0, 1, 2)
    out: list[dict[str, Any]] = []
    for gen in ("pw_constant", "pw_linear"):
        for n, d, noise, k, s in itertools.product((500, 2000), (1, 3), (0.5, 1.0, 2.0), (2, 5), seeds):
            out.append(dict(gen=gen, n=n, d=d, noise=noise, n_bkps=k, seed=s))
    for n, noise, k, s in itertools.product((500, 2000), (0.5, 1.0, 2.0), (2, 5), seeds):
        out.append(dict(gen="pw_wavy", n=n, d=1, noise=noise, n_bkps=k, seed=s))
    for n, k, s in itertools.product((500, 2000), (2, 5), seeds):
        out.append(dict(gen="pw_normal", n=n, d=2, noise=0.0, n_bkps=k, seed=s))
    return out


def make(case: dict[str, Any]) -> tuple[np.ndarray, list[int]]:
    """The signal (n, d) and its true breakpoints (ruptures' convention, n included)."""
    import ruptures as rpt

    g, n, d, noise, k, s = (case[x] for x in ("gen", "n", "d", "noise", "n_bkps", "seed"))
    if g == "pw_constant":
        sig, bk = rpt.pw_constant(n, d, k, noise_std=noise, seed=s)
    elif g == "pw_linear":
        sig, bk = rpt.pw_linear(n, d - 1 if d > 1 else 1, k, noise_std=noise, seed=s)
        sig = sig[:, :d]
    elif g == "pw_wavy":
        sig, bk = rpt.pw_wavy(n, k, noise_std=noise, seed=s)
    else:
        sig, bk = rpt.pw_normal(n, k, seed=s)
    sig = np.asarray(sig, float)
    return (sig[:, None] if sig.ndim == 1 else sig), [int(b) for b in bk]


def covering(true_bkps: list[int], pred_bkps: list[int], n: int) -> float:
    """Segment covering of the true segmentation by the predicted one (both with n at the end)."""
    def segs(b: list[int]) -> list[tuple[int, int]]:
        e = sorted(set([0] + [x for x in b if 0 < x < n] + [n]))
        return list(zip(e[:-1], e[1:]))

    pred = segs(pred_bkps)
    total = 0.0
    for a, b in segs(true_bkps):
        best = 0.0
        for c, d in pred:
            inter = max(0, min(b, d) - max(a, c))
            if inter:
                best = max(best, inter / (max(b, d) - min(a, c)))
        total += (b - a) * best
    return total / n


def f1(true_bkps: list[int], pred_bkps: list[int], margin: int = 5) -> float:
    """F1 of the change points (n excluded) within ``margin`` samples, each matched once."""
    from ruptures.metrics import precision_recall

    if len(pred_bkps) <= 1:
        return 0.0 if len(true_bkps) > 1 else 1.0
    p, r = precision_recall(true_bkps, pred_bkps, margin=margin)
    return 0.0 if p + r == 0 else 2 * p * r / (p + r)


def _sigma(x: np.ndarray) -> float:
    mad = np.median(np.abs(np.diff(x, axis=0) - np.median(np.diff(x, axis=0), axis=0)), axis=0)
    return float(np.median(mad) / (np.sqrt(2) * 0.6745)) or 1.0


def ruptures_method(algo: str, cost: str) -> Callable[[np.ndarray], list[int]]:
    import ruptures as rpt

    def run(x: np.ndarray) -> list[int]:
        n, d = x.shape
        pen = _sigma(x) ** 2 * (d + 1) * np.log(n) if cost == "l2" else (d + 1) * np.log(n) / 2
        est = (rpt.Pelt if algo == "pelt" else rpt.Binseg)(model=cost, min_size=2, jump=5)
        return [int(b) for b in est.fit(x).predict(pen=pen)]

    return run


def paper_rsst(x: np.ndarray) -> list[int]:
    """The paper's fixed setting per channel; channels' change points merged within 5 samples."""
    import pts

    n = len(x)
    found: list[int] = []
    for j in range(x.shape[1]):
        y = pts.rsst(x[:, j], 10, 10)
        found += [int(t) for t in pts.find_transitions(y, w=10, threshold=0.1)]
    merged: list[int] = []
    for t in sorted(found):
        if not merged or t - merged[-1] > 5:
            merged.append(t)
    return [t for t in merged if 0 < t < n] + [n]


def pts_detect(x: np.ndarray) -> list[int]:
    import pts

    return [int(t) for t in pts.detect(x)] + [len(x)]


def methods() -> dict[str, Callable[[np.ndarray], list[int]]]:
    return {
        "pts.detect": pts_detect,
        "rsst paper fixed": paper_rsst,
        "pelt l2": ruptures_method("pelt", "l2"),
        "binseg l2": ruptures_method("binseg", "l2"),
        "pelt rbf": ruptures_method("pelt", "rbf"),
        "binseg rbf": ruptures_method("binseg", "rbf"),
    }


#: Methods whose predictions depend only on the series and ruptures' version (cached).
CACHED = ("pelt l2", "binseg l2", "pelt rbf", "binseg rbf")


def _cache_key(name: str, case: dict[str, Any]) -> str:
    import ruptures as rpt

    return f"{rpt.__version__}|{name}|" + json.dumps(case, sort_keys=True)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="one seed per setting")
    ap.add_argument("--methods", default=None, help="comma-separated subset of the methods")
    ap.add_argument("--json", default=None, help="write the per-family table as JSON here")
    default_cache = os.path.join(os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"),
                                 "pts", "detect_grid.json")
    ap.add_argument("--cache", default=default_cache, help="baseline predictions cache (JSON)")
    ap.add_argument("--no-cache", action="store_true", help="recompute the baselines")
    args = ap.parse_args(argv)
    cache: dict[str, list[int]] = {}
    if not args.no_cache and os.path.exists(args.cache):
        with open(args.cache) as fh:
            cache = json.load(fh)
    dirty = False
    meths = methods()
    if args.methods:
        meths = {k: v for k, v in meths.items() if k in args.methods.split(",")}
    res: dict[str, dict[str, list[float]]] = defaultdict(lambda: defaultdict(list))
    secs: dict[str, float] = defaultdict(float)
    for case in grid(args.quick):
        x, bk = make(case)
        for name, fn in meths.items():
            key = _cache_key(name, case) if name in CACHED else None
            t0 = time.perf_counter()
            if key is not None and key in cache and not args.no_cache:
                pred = cache[key]
            else:
                pred = fn(x)
                if key is not None:
                    cache[key] = pred
                    dirty = True
            secs[name] += time.perf_counter() - t0
            res[name][case["gen"]].append(f1(bk, pred))
            res[name][case["gen"] + ":cov"].append(covering(bk, pred, len(x)))
    if dirty and not args.no_cache:
        os.makedirs(os.path.dirname(os.path.abspath(args.cache)), exist_ok=True)
        with open(args.cache + ".tmp", "w") as fh:
            json.dump(cache, fh)
        os.replace(args.cache + ".tmp", args.cache)
    fams = ("pw_constant", "pw_linear", "pw_wavy", "pw_normal")
    head = f"{'method':<18}" + "".join(f"{f:>20}" for f in fams) + f"{'mean':>16}{'seconds':>9}"
    print(head + "\n" + " " * 18 + "".join(f"{'F1 / cover':>20}" for f in fams) + f"{'F1 / cover':>16}")
    table: dict[str, Any] = {}
    for name in meths:
        row = {f: (float(np.mean(res[name][f])), float(np.mean(res[name][f + ':cov']))) for f in fams}
        all_f1 = float(np.mean([v for f in fams for v in res[name][f]]))
        all_cov = float(np.mean([v for f in fams for v in res[name][f + ':cov']]))
        table[name] = {"families": row, "mean": (all_f1, all_cov), "seconds": secs[name]}
        print(f"{name:<18}" + "".join(f"{a:>11.3f} /{b:>6.3f} " for a, b in row.values())
              + f"{all_f1:>8.3f} /{all_cov:>6.3f}{secs[name]:>9.1f}")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(table, fh, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
