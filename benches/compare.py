"""Side-by-side benchmark of pts against the tools a user would otherwise pick.

Installs nothing. Peers are used when importable:
    pip install ".[bench]"            # rapidfuzz, dtaidistance
    pip install --no-deps fastsst     # Ide & Tsuda's Lanczos SST (a different score)
The numpy RSST peer (one batched ``np.linalg.eigh`` per Hankel block, default options) is
defined here and checked against pts before it is timed.

Run:  python benches/compare.py [--quick] [--simd all|avx512|avx2|neon|portable] [--json FILE]
Prints one table: case, pts time, peer time, ratio (peer / pts; > 1 means pts is faster),
throughput. All timings single-threaded unless a row says otherwise, best of several repeats,
measured in this run. ``--simd all`` runs every instruction-set path this CPU has (each in its
own interpreter, with PTS_SIMD set) and prints them side by side; ``--simd avx2`` runs one.
``--json FILE`` (``-`` for stdout) writes the rows and the machine they came from.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

os.environ.setdefault("OMP_NUM_THREADS", "1")  # the numpy peer single-threaded, like pts
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

import pts  # noqa: E402
from pts.encoding import encode_each  # noqa: E402
import compare_dtw  # noqa: E402
import compare_lcs  # noqa: E402
from _timing import Row, best_of, fmt_time  # noqa: E402


def numpy_rsst(x: np.ndarray, n_r: int, n_c: int) -> np.ndarray:
    """RSST with rsst.md's default options, vectorised: one batched eigh over all blocks."""
    n = x.size
    span = n_r + n_c - 1
    r = min(n_r, n_c)
    nb = n - span + 1
    win = np.lib.stride_tricks.sliding_window_view(x, n_r)  # (n - n_r + 1, n_r)
    blocks = np.lib.stride_tricks.sliding_window_view(win, n_c, axis=0)  # (nb, n_r, n_c)
    gram = blocks @ blocks.transpose(0, 2, 1)
    lam, vec = np.linalg.eigh(gram)  # ascending
    lam = lam[:, ::-1][:, :r]
    vec = vec[:, :, ::-1][:, :, :r]
    sig = np.sqrt(np.maximum(lam, 0.0))
    mean = sig.mean(axis=1, keepdims=True)
    keep = sig >= mean * (1 - 1e-12)
    keep[:, 0] = True
    t = np.arange(span, n - span + 2)
    kp, kf = t - span, t
    ok = kf < nb
    t, kp, kf = t[ok], kp[ok], kf[ok]
    proj = np.einsum("tij,tik->tjk", vec[kp], vec[kf])  # (T, r_p, r_f)
    p = np.sqrt(np.einsum("tjk,tj->tk", proj**2, keep[kp]))
    cs = 1.0 - np.minimum(1.0, p)
    w = lam[kf] * keep[kf]
    xhat_t = (w * cs).sum(axis=1) / np.maximum(w.sum(axis=1), 1e-300)
    degenerate = (sig[kp, 0] < 1e-9) | (sig[kf, 0] < 1e-9)
    xhat_t[degenerate] = 0.0
    xhat = np.zeros(n)
    xhat[t] = xhat_t
    # Noise filter (signal), e_mu = e_sigma = 1, then global normalisation.
    out = np.zeros(n)
    tt = np.arange(n_r, n - n_r + 1)
    past = np.lib.stride_tricks.sliding_window_view(x, n_r)[tt - n_r]
    fut = np.lib.stride_tricks.sliding_window_view(x, n_r)[tt]
    out[tt] = xhat[tt] * np.abs(fut.mean(1) - past.mean(1)) * np.abs(fut.std(1) - past.std(1))
    m = out.max()
    return out / m if m > 0 else out


def signal(n: int, seed: int = 0) -> np.ndarray:
    """Piecewise AR-like benchmark signal with a regime change every 2,000 samples."""
    rng = np.random.default_rng(seed)
    t = np.arange(n)
    regime = (t // 2000) % 3
    base = np.choose(regime, [np.sin(0.05 * t), 2 * np.sin(0.2 * t) + 1, 0.5 * np.cos(0.01 * t) - 0.5])
    return base + 0.1 * rng.standard_normal(n)


def machine() -> dict[str, str]:
    """The CPU model, its best SIMD path and the path this run took."""
    model = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {"cpu": model, "cores": str(os.cpu_count()), "best_path": pts.cpu.simd_detected(),
            "path": pts.simd_path(), "arch": platform.machine()}


def measure(quick: bool) -> list[Row]:
    """Every row, on the path this interpreter's core takes."""
    repeat = 2 if quick else 5
    rows: list[Row] = []

    n = 20_000 if quick else 100_000
    x = signal(n)
    t_numpy: dict[int, float] = {}
    for m in (10, 30):
        n_case = n if m == 10 else n // 5
        xs = x[:n_case]
        ref = numpy_rsst(xs, m, m)
        got = pts.rsst(xs, m, m)
        err = float(np.abs(ref - got).max())
        assert err < 1e-6, f"numpy peer disagrees with pts at {m}x{m}: {err}"
        t_pts = best_of(lambda: pts.rsst(xs, m, m), repeat)
        t_np = best_of(lambda: numpy_rsst(xs, m, m), repeat)
        t_numpy[m] = t_np
        rows.append((f"RSST {m}x{m}, {n_case} samples", t_pts, t_np, "numpy batched eigh",
                     f"{n_case / t_pts / 1e3:.0f}k samples/s"))
    try:
        from fastsst import SingularSpectrumTransformation  # type: ignore[import-not-found]
    except ImportError as e:  # fastsst needs numba, scipy and scikit-learn at import
        print(f"(fastsst skipped: {e})", file=sys.stderr)
        SingularSpectrumTransformation = None  # noqa: N806
    if SingularSpectrumTransformation is not None:
        xs = x[: n // 5]
        sst = SingularSpectrumTransformation(win_length=30, n_components=2, order=30, lag=0)
        t_f = best_of(lambda: sst.score_offline(xs), 1 if not quick else 1)
        t_pts = best_of(lambda: pts.rsst(xs, 30, 30), repeat)
        rows.append((f"RSST 30x30 vs fastsst SST, {xs.size} samples", t_pts, t_f, "fastsst (Lanczos SST)",
                     f"{xs.size / t_pts / 1e3:.0f}k samples/s"))

    # RSST fast mode (approximate) at 30x30: its speed against both peers and its distance from
    # the exact scores (the issue asks max|fast - exact| <= 0.02 and identical transitions).
    xs = x[: n // 5]
    exact = pts.rsst(xs, 30, 30)
    fast = pts.rsst(xs, 30, 30, method="fast")
    dev = float(np.abs(fast - exact).max())
    same = np.array_equal(pts.find_transitions(fast, w=30), pts.find_transitions(exact, w=30))
    t_fast = best_of(lambda: pts.rsst(xs, 30, 30, method="fast"), repeat)
    t_np = t_numpy[30]  # the same 20,000 samples as the exact 30x30 row
    note = f"{xs.size / t_fast / 1e3:.0f}k samples/s, max|fast-exact| {dev:.1e}, transitions {'same' if same else 'differ'}"
    rows.append((f"RSST 30x30 fast mode, {xs.size} samples", t_fast, t_np, "numpy batched eigh", note))
    if SingularSpectrumTransformation is not None:
        rows.append((f"RSST 30x30 fast mode vs fastsst, {xs.size} samples", t_fast, t_f, "fastsst (Lanczos SST)", ""))

    # PTS of one 11-sensor, 240-sample episode with Table I sit-up (simulation) specs.
    table_i = [(8, 8), (6, 6), (8, 8), (8, 6), (10, 10), (10, 10), (10, 10), (10, 10), (10, 10), (8, 4), (16, 4)]
    specs = [pts.SensorSpec(symbol=str(i), n_r=a, n_c=b) for i, (a, b) in enumerate(table_i)]
    rec = np.column_stack([signal(240, seed=s) for s in range(11)])
    t_enc = best_of(lambda: pts.encode(rec, specs), repeat)
    rows.append(("PTS of an 11-sensor 240-sample episode", t_enc, None, "(target ≤ 1 ms)", ""))

    rows += compare_lcs.cases(quick, repeat)
    rows += compare_dtw.cases(quick, repeat)

    return rows


def _batch() -> tuple[list[np.ndarray], list[pts.SensorSpec]]:
    """64 sit-up-like episodes (240 samples × Table I's 11 channels) and their specs."""
    table_i = [(8, 8), (6, 6), (8, 8), (8, 6), (10, 10), (10, 10), (10, 10), (10, 10), (10, 10), (8, 4), (16, 4)]
    specs = [pts.SensorSpec(symbol=str(i), n_r=a, n_c=b) for i, (a, b) in enumerate(table_i)]
    return [np.column_stack([signal(240, seed=100 * e + s) for s in range(11)]) for e in range(64)], specs


def _rounds(recs: list[np.ndarray], specs: list[pts.SensorSpec], rounds: int) -> float:
    """Mean wall time of ``rounds`` back-to-back encodings of ``recs`` on one thread (s)."""
    encode_each(recs, specs, threads=1)
    t0 = time.perf_counter()
    for _ in range(rounds):
        encode_each(recs, specs, threads=1)
    return (time.perf_counter() - t0) / rounds


def _encode_half(args: tuple[int, int, Any]) -> float:
    """In a worker process: half of the batch, ``rounds`` times, started with the other half."""
    half, rounds, barrier = args
    recs, specs = _batch()
    part = recs[half * 32:(half + 1) * 32]
    encode_each(part, specs, threads=1)
    barrier.wait()
    return _rounds(part, specs, rounds)


def encode_batch_rows(repeat: int) -> list[Row]:
    """encode_many of 64 episodes on two threads against one (the peer is pts on one core), and
    the machine's own ceiling: two processes, each encoding half, started together (means of
    10·``repeat`` rounds on both sides, so that the two halves run at the same time throughout)."""
    import multiprocessing

    recs, specs = _batch()
    t1 = best_of(lambda: encode_each(recs, specs, threads=1), repeat)
    t2 = best_of(lambda: encode_each(recs, specs, threads=2), repeat)
    rounds = 10 * repeat
    ctx = multiprocessing.get_context("spawn")
    with ctx.Manager() as manager:
        barrier = manager.Barrier(2)
        with ctx.Pool(2) as pool:
            t_procs = max(pool.map(_encode_half, [(0, rounds, barrier), (1, rounds, barrier)]))
    t_one = _rounds(recs, specs, rounds)
    return [("PTS of 64 episodes, 2 threads (peer: 1 thread)", t2, t1, "pts encode, threads=1", "(target ≥ 1.8x)"),
            ("PTS of 64 episodes, 2 processes × 32 at once (mean)", t_procs, t_one, "pts encode, threads=1 (mean)",
             "(this machine's two-core ceiling)")]


def print_table(rows: list[Row]) -> None:
    w = max(len(r[0]) for r in rows)
    print(f"{'case':<{w}}  {'pts':>10}  {'peer':>10}  {'ratio':>7}  {'peer name':<32} throughput")
    for case, tp, tq, peer, thr in rows:
        ratio = f"{tq / tp:.2f}x" if tq else "-"
        print(f"{case:<{w}}  {fmt_time(tp):>10}  {fmt_time(tq) if tq else '-':>10}  {ratio:>7}  {peer:<32} {thr}")


def run_path(path: str, quick: bool) -> dict:
    """This benchmark in a fresh interpreter with PTS_SIMD=path; its JSON report."""
    cmd = [sys.executable, __file__, "--json", "-"] + (["--quick"] if quick else [])
    out = subprocess.run(cmd, env={**os.environ, "PTS_SIMD": path}, capture_output=True, text=True)
    if out.returncode != 0:
        raise SystemExit(f"the {path} run failed:\n{out.stderr}")
    return json.loads(out.stdout)


def print_paths(reports: dict[str, dict]) -> None:
    """One table: per case the peer, then pts's time and ratio on each path."""
    paths = list(reports)
    first = reports[paths[0]]["rows"]
    w = max(len(r[0]) for r in first)
    head = f"{'case':<{w}}  {'peer':>10}  " + "  ".join(f"{p:>18}" for p in paths) + "  peer name"
    print(head)
    for i, (case, _, tq, peer, _) in enumerate(first):
        cells = []
        for p in paths:
            _, tp, tq_p, _, _ = reports[p]["rows"][i]
            ratio = f"{tq_p / tp:.2f}x" if tq_p else "-"
            cells.append(f"{fmt_time(tp):>9} {ratio:>8}")
        print(f"{case:<{w}}  {fmt_time(tq) if tq else '-':>10}  " + "  ".join(f"{c:>18}" for c in cells) + f"  {peer}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="smaller inputs, fewer repeats")
    ap.add_argument("--simd", choices=["all", "avx512", "avx2", "neon", "portable"],
                    help="run on this instruction-set path (or all this CPU has), each in a fresh interpreter")
    ap.add_argument("--json", metavar="FILE", help="write the rows as JSON to FILE ('-': stdout, no table)")
    args = ap.parse_args()
    if args.simd is not None:
        available = pts.cpu.simd_paths()
        wanted = available if args.simd == "all" else [args.simd]
        if any(p not in available for p in wanted):
            ap.error(f"this CPU runs {', '.join(available)}; --simd {args.simd} is not available")
        reports = {p: run_path(p, args.quick) for p in wanted}
        m = next(iter(reports.values()))["machine"]
        print(f"machine: {m['cpu']}, {m['cores']} cores, best path {m['best_path']}")
        print_paths(reports)
        if args.json:
            text = json.dumps(reports, indent=1)
            print(text) if args.json == "-" else Path(args.json).write_text(text + "\n")
        return
    rows = measure(args.quick)
    rows += encode_batch_rows(2 if args.quick else 5)
    report = {"machine": machine(), "rows": rows}
    if args.json == "-":
        print(json.dumps(report))
        return
    m = report["machine"]
    print(f"machine: {m['cpu']}, {m['cores']} cores, path {m['path']} (best {m['best_path']})")
    print_table(rows)
    if args.json:
        Path(args.json).write_text(json.dumps(report, indent=1) + "\n")


if __name__ == "__main__":
    main()
