"""Long core computations stop on Ctrl-C (KeyboardInterrupt within a fraction of a second), and
MLCS has a time bound that turns the exact search into a beam search."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import pts

LONG = {
    "rsst": "x=np.random.default_rng(0).normal(size=3_000_000); print('go', flush=True); pts.rsst(x, 30, 30)",
    "detect": "x=np.random.default_rng(0).normal(size=(3_000_000, 2)); print('go', flush=True); pts.detect(x)",
    "mlcs": "r=np.random.default_rng(0); s=[r.integers(0, 4, 100) for _ in range(20)]; print('go', flush=True); "
            "pts.mlcs(s, max_seconds=None)",
    "lcs_matrix": "r=np.random.default_rng(0); s=[r.integers(0, 12, 1500) for _ in range(4000)]; print('go', flush=True); "
                  "pts.lcs_matrix(s)",
    "dtw": "x=np.random.default_rng(0).normal(size=120_000); print('go', flush=True); pts.dtw(x, x[::-1])",
    "dtw_matrix": "r=np.random.default_rng(0); s=r.normal(size=(3000, 200)); print('go', flush=True); "
                  "pts.dtw_matrix(s)",
    "dtw_matrix one thread": "r=np.random.default_rng(0); s=r.normal(size=(3000, 200)); print('go', flush=True); "
                             "pts.dtw_matrix(s, threads=1)",
}


@pytest.mark.parametrize("name", list(LONG))
def test_ctrl_c_stops_a_long_core_call(name):
    env = {**os.environ, "PYTHONPATH": str(Path(pts.__file__).parents[1])}
    code = "import numpy as np, pts\n" + LONG[name]
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True, env=env)
    try:
        assert p.stdout is not None and p.stdout.readline().strip() == "go"
        time.sleep(0.8)
        assert p.poll() is None, "the call ended before the interrupt"
        t0 = time.perf_counter()
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=20)
        latency = time.perf_counter() - t0
    finally:
        p.kill()
    assert "KeyboardInterrupt" in err
    assert latency < 1.0, f"{name}: {latency:.3f} s from SIGINT to exit"


def test_mlcs_time_bound_gives_a_common_subsequence_soon():
    r = np.random.default_rng(0)
    seqs = [r.integers(0, 4, 100) for _ in range(20)]  # unbounded: > 10 min
    t0 = time.perf_counter()
    m = pts.mlcs(seqs, max_seconds=0.3)
    assert time.perf_counter() - t0 < 6.0
    assert not m.exact and len(m.codes) > 0
    for i, s in enumerate(seqs):  # common: its positions pick its symbols, in order
        pos = m.positions[:, i]
        assert np.all(np.diff(pos) > 0) and np.array_equal(s[pos], m.codes)
    small = [r.integers(0, 4, 30) for _ in range(3)]
    assert pts.mlcs(small).exact and pts.mlcs(small).codes.tolist() == pts.mlcs(small, max_seconds=None).codes.tolist()
    with pytest.raises(ValueError):
        pts.mlcs(small, max_seconds=-1.0)


def test_raw_scores_of_huge_inputs_stay_finite():
    x = np.random.default_rng(0).normal(size=500) * 1e300
    y = pts.rsst(x, 10, 10, normalize="none")
    assert np.isfinite(y).all() and y.max() == np.finfo(float).max


def test_a_stream_of_huge_samples_scores_as_offline():
    # The stream cannot scale by max|x| as the offline scan does; blocks whose Gram entries
    # overflow are solved at their own scale instead.
    x = np.random.default_rng(0).normal(size=500) * 1e300
    for normalize in ("none", "local"):
        s = pts.RsstStream(10, 10, normalize=normalize)
        got = np.concatenate([s.push(x), s.finish()])
        want = pts.rsst(x, 10, 10, normalize=normalize)
        assert np.isfinite(got).all()
        np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-12)
