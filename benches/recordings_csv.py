"""Time to encode recorded trials from CSV: reading vs encoding (docs/recordings.md).

    PYTHONPATH=python python benches/recordings_csv.py [--trials 1000] [--samples 300]

Writes ``--trials`` CSV files of the 11 Table I sit-up channels × ``--samples`` samples
(200 Hz; smooth phase-structured signals plus noise) into a temporary folder, twice: with 17
significant digits (what ``pts.io.save`` writes; float64 exact) and with 6 (a typical logger).
Then times, in one run: reading them all (``pts.io.load_many``), encoding them all with the
Table I sit-up (simulation) specs on 1 thread and on every core (``pts.batch.encode_many``), and
the whole ``pts encode`` command. Prints a table of wall and CPU seconds; the read share is
reading's part of read + encode CPU time.
"""

from __future__ import annotations

import argparse
import contextlib
import io as stdio
import os
import tempfile
import time
from pathlib import Path

import numpy as np

import pts
from pts import io
from pts.batch import encode_many
from pts.cli import main


def _trial(rng: np.random.Generator, n: int, names: tuple[str, ...]) -> pts.Recording:
    u = np.linspace(0.0, 1.0, n)
    cols = []
    for _ in names:
        cuts = np.sort(rng.uniform(0.1, 0.9, 3))
        level = np.searchsorted(cuts, u) * rng.uniform(-5, 5)
        cols.append(level + np.sin(2 * np.pi * rng.uniform(1, 6) * u) + 0.1 * rng.standard_normal(n))
    return pts.Recording(np.column_stack(cols), rate_hz=200.0, channel_names=names)


def _write(folder: Path, recs: list[pts.Recording], digits: int) -> list[Path]:
    paths = []
    for i, r in enumerate(recs):
        p = folder / f"trial{i:04d}.csv"
        if digits >= 17:
            io.save(r, p)
        else:
            header = "time [s]," + ",".join(r.channel_names)
            np.savetxt(p, np.column_stack([r.times, r.data]), fmt=f"%.{digits}g", delimiter=",", header=header, comments="")
        paths.append(p)
    return paths


def _best(f, repeat: int) -> tuple[float, float]:  # type: ignore[no-untyped-def]
    """Best wall time and best process CPU time of ``repeat`` runs (s). CPU time barely moves
    when other jobs share the machine; wall time does."""
    walls, cpus = [], []
    for _ in range(repeat):
        t, c = time.perf_counter(), time.process_time()
        f()
        walls.append(time.perf_counter() - t)
        cpus.append(time.process_time() - c)
    return min(walls), min(cpus)


def run(n_trials: int, n_samples: int, repeat: int) -> str:
    specs = pts.presets.table_i("situp", "sim")
    names = tuple(str(s.channel) for s in specs)
    rng = np.random.default_rng(0)
    recs = [_trial(rng, n_samples, names) for _ in range(n_trials)]
    cores = os.cpu_count() or 1
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for digits in (17, 6):
            folder = Path(tmp) / f"d{digits}"
            folder.mkdir()
            paths = _write(folder, recs, digits)
            mb = sum(p.stat().st_size for p in paths) / 1e6
            loaded: list[pts.Recording] = []
            t_read = _best(lambda: loaded.__setitem__(slice(None), io.load_many(paths)), repeat)
            t_enc1 = _best(lambda: encode_many(loaded, specs), repeat)
            t_encn = _best(lambda: encode_many(loaded, specs, workers=cores), repeat)
            argv = ["encode", *map(str, paths), "--preset", "situp-sim", "-q", "-o", os.devnull]
            with contextlib.redirect_stdout(stdio.StringIO()):
                t_cli = _best(lambda: main(argv), repeat)
            rows.append((digits, mb, t_read, t_enc1, t_encn, t_cli))
    load = os.getloadavg()[0]
    lines = [
        f"{n_trials} trials × 11 channels × {n_samples} samples, CSV; {cores} cores; best of {repeat}; "
        f"load average {load:.1f} at the end; seconds as wall (CPU)",
        f"{'digits':>6} {'MB':>5} {'read':>12} {'encode 1 thread':>16} {f'encode {cores} threads':>17} "
        f"{'pts encode':>13} {'read share':>10}",
    ]
    for d, mb, r, e1, en, c in rows:
        lines.append(f"{d:>6} {mb:>5.1f} {r[0]:>5.2f} ({r[1]:>4.2f}) {e1[0]:>7.2f} ({e1[1]:>5.2f}) "
                     f"{en[0]:>7.2f} ({en[1]:>5.2f}) {c[0]:>6.2f} ({c[1]:>5.2f}) {r[1] / (r[1] + e1[1]):>10.0%}")
    return "\n".join(lines)


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=1000)
    ap.add_argument("--samples", type=int, default=300)
    ap.add_argument("--repeat", type=int, default=1)
    a = ap.parse_args()
    print(run(a.trials, a.samples, a.repeat))
