"""pts.detect's speed against ruptures Pelt (rbf cost, BIC-style penalty) on the same series.

Prints seconds per call and the ratio, on white noise with 5 level steps, 6 channels::

    python benches/detect_speed.py [--n 100000] [--peer-n 5000]

Pelt with the rbf cost is quadratic in the worst case, so it is timed at ``--peer-n`` samples
and pts.detect at both lengths.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import pts


def series(n: int, d: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    x = rng.normal(size=(n, d))
    for k in range(1, 6):
        x[k * n // 6:, k % d] += 2.0
    return x


def best_of(fn, repeats: int = 3) -> float:
    best = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=100_000)
    ap.add_argument("--peer-n", type=int, default=5_000)
    ap.add_argument("--channels", type=int, default=6)
    a = ap.parse_args()
    big, small = series(a.n, a.channels), series(a.peer_n, a.channels)
    t_big = best_of(lambda: pts.detect(big))
    t_small = best_of(lambda: pts.detect(small))
    print(f"pts.detect {a.n} x {a.channels}: {t_big:.3f} s")
    try:
        import ruptures as rpt
    except ImportError:
        print("ruptures not installed: pip install ruptures")
        return
    pen = (a.channels + 1) * np.log(a.peer_n) / 2
    t_peer = best_of(lambda: rpt.Pelt(model="rbf", min_size=2, jump=5).fit(small).predict(pen=pen), 1)
    print(f"{a.peer_n} x {a.channels}: pts.detect {t_small:.3f} s, ruptures Pelt rbf {t_peer:.3f} s, "
          f"ratio {t_peer / t_small:.1f}x")


if __name__ == "__main__":
    main()
