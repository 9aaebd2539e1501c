"""PTS_SIMD forces the core's instruction-set path, and every path gives the same bits.

Each path runs in its own interpreter (the setting is read once, at import); the outputs of
RSST (exact and fast), encoding, DTW (pairs and matrices) and the LCS matrix are compared byte for byte.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

import pts

ENV = {**os.environ, "PYTHONPATH": str(Path(pts.__file__).parents[1])}

PROBE = r"""
import hashlib, sys, warnings
import numpy as np
warnings.simplefilter("error")
import pts
rng = np.random.default_rng(3)
x = np.cumsum(rng.normal(size=3000))
h = hashlib.sha256()
for m in (4, 10, 30):
    h.update(pts.rsst(x, m, m).tobytes())
h.update(pts.rsst(x, 30, 30, method="fast").tobytes())
specs = [pts.SensorSpec(symbol=str(i), n_r=8, n_c=6) for i in range(3)]
h.update(pts.encode(np.column_stack([x, x[::-1], np.sin(x)]), specs).codes.tobytes())
h.update(np.float64(pts.dtw(x[:300], x[100:420])).tobytes())
for n, m, w in ((1, 1, None), (17, 64, None), (65, 64, 1), (240, 320, 90), (300, 1100, None)):
    for metric in ("euclidean", "abs"):
        h.update(np.float64(pts.dtw(x[:n], x[500:500 + m], window=w, metric=metric)).tobytes())
rows = [x[i:i + k] for i, k in zip(range(0, 2000, 37), [3, 64, 65, 17, 100, 1] * 10)]
h.update(pts.dtw_matrix(rows, threads=1).tobytes())
h.update(pts.dtw_matrix(rows[:20], rows[20:], metric="abs", threads=1).tobytes())
seqs = [rng.integers(0, 9, size=n) for n in (10, 50, 64, 65, 200)]
h.update(pts.lcs_matrix(seqs, seqs, threads=1).tobytes())
print(pts.simd_path(), h.hexdigest())
"""


def probe(setting: str | None) -> tuple[str, str]:
    env = dict(ENV)
    env.pop("PTS_SIMD", None)
    if setting is not None:
        env["PTS_SIMD"] = setting
    out = subprocess.run([sys.executable, "-c", PROBE], env=env, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    path, digest = out.stdout.split()
    return path, digest


def test_every_path_gives_the_same_bits() -> None:
    best = pts.cpu.simd_detected()
    native_path, native = probe(None)
    assert native_path == best
    assert pts.cpu.simd_paths()[0] == best
    for setting in pts.cpu.simd_paths():
        path, digest = probe(setting)
        assert path == setting
        assert digest == native, f"{setting} differs from {best}"


def test_a_cap_above_the_cpu_gives_the_cpus_best() -> None:
    path, _ = probe("avx512")
    assert path == pts.cpu.simd_detected()


def test_a_bad_setting_warns_and_is_ignored() -> None:
    env = {**ENV, "PTS_SIMD": "sse9"}
    out = subprocess.run([sys.executable, "-c", "import pts; print(pts.simd_path())"], env=env,
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == pts.cpu.simd_detected()
    assert "PTS_SIMD=\"sse9\" is not one of" in out.stderr


@pytest.mark.parametrize("name", ["native", "NATIVE", ""])
def test_native_means_no_cap(name: str) -> None:
    path, _ = probe(name)
    assert path == pts.cpu.simd_detected()

