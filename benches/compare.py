"""Side-by-side benchmark of pts against the tools a user would otherwise pick.

Installs nothing. Peers are used when importable:
    pip install ".[bench]"            # rapidfuzz, dtaidistance
    pip install --no-deps fastsst     # Ide & Tsuda's Lanczos SST (a different score)
The numpy RSST peer (one batched ``np.linalg.eigh`` per Hankel block, default options) is
defined here and checked against pts before it is timed.

Run:  python benches/compare.py [--quick]
Prints one table: case, pts time, peer time, ratio (peer / pts; > 1 means pts is faster),
throughput. All timings single-threaded, best of several repeats, measured in this run.
"""

from __future__ import annotations

import argparse
import os

os.environ.setdefault("OMP_NUM_THREADS", "1")  # the numpy peer single-threaded, like pts
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

import pts  # noqa: E402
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


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="smaller inputs, fewer repeats")
    args = ap.parse_args()
    repeat = 2 if args.quick else 5
    rows: list[Row] = []

    n = 20_000 if args.quick else 100_000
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
        print(f"(fastsst skipped: {e})")
        SingularSpectrumTransformation = None  # noqa: N806
    if SingularSpectrumTransformation is not None:
        xs = x[: n // 5]
        sst = SingularSpectrumTransformation(win_length=30, n_components=2, order=30, lag=0)
        t_f = best_of(lambda: sst.score_offline(xs), 1 if not args.quick else 1)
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

    rows += compare_lcs.cases(args.quick, repeat)
    rows += compare_dtw.cases(args.quick, repeat)

    w = max(len(r[0]) for r in rows)
    print(f"{'case':<{w}}  {'pts':>10}  {'peer':>10}  {'ratio':>7}  {'peer name':<32} throughput")
    for case, tp, tq, peer, thr in rows:
        ratio = f"{tq / tp:.2f}x" if tq else "-"
        print(f"{case:<{w}}  {fmt_time(tp):>10}  {fmt_time(tq) if tq else '-':>10}  {ratio:>7}  {peer:<32} {thr}")


if __name__ == "__main__":
    main()
