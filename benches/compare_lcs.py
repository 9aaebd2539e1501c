"""LCS rows of benches/compare.py: pts.lcs_len and pts.lcs_matrix against rapidfuzz.

Peers: ``rapidfuzz.distance.LCSseq.similarity`` for one pair and ``rapidfuzz.process.cdist``
(scorer ``LCSseq.similarity``) for matrices, given the very same Python objects as pts (rapidfuzz
also takes lists of ints and numpy arrays). ``threads=k`` is compared with ``workers=k``.
The int64 rows of ``lcs_len`` compare pts with itself on the str of the same symbols (the
target: an int array costs at most twice a str).

The "real PTS" rows use PTS strings of a real recording: HuGaDB v2 (``shared/data/HuGaDB``, one
participant, 38 channels at ≈ 59 Hz, 3,142 samples), windows of 400 samples every 8 samples
(every 16 in --quick), each window's first 24 channels (the six leg IMUs) encoded by
``pts.encode`` with one spec per channel (symbols A–X, n_r = n_c = 10, every other option at its
default): 343 strings of 44–122 symbols over 24 symbols. Where the data folder is absent the
rows are skipped.
"""

from __future__ import annotations

import random
import string
from pathlib import Path

import numpy as np

import pts
from _timing import Row, best_of

#: The development data folder (see its README).
DATA = Path(__file__).resolve().parents[1] / ".." / "shared" / "data"


def real_pts_strings(stride: int = 8) -> list[str] | None:
    """The PTS strings of HuGaDB windows described in the module docstring (None: no data)."""
    path = DATA / "HuGaDB" / "HuGaDB_v2_various_01_00.txt"
    if not path.exists():
        return None
    from pts.io import hugadb

    rec, _ = hugadb.read_labelled(path)
    x = np.asarray(rec.data)
    specs = [pts.SensorSpec(symbol=string.ascii_uppercase[i], n_r=10, n_c=10, channel=i) for i in range(24)]
    width = 400
    return [str(pts.encode(x[s : s + width, :24], specs)) for s in range(0, x.shape[0] - width + 1, stride)]


def _text(rng: random.Random, n: int, alphabet: str) -> str:
    return "".join(rng.choice(alphabet) for _ in range(n))


def cases(quick: bool, repeat: int) -> list[Row]:
    """The LCS rows; the peer columns are None where rapidfuzz is not installed."""
    rows: list[Row] = []
    floor = 0.03 if quick else 0.2  # seconds of calls per timing round
    try:
        from rapidfuzz.distance import LCSseq  # type: ignore[import-not-found]
        from rapidfuzz.process import cdist  # type: ignore[import-not-found]
    except ImportError:
        LCSseq = cdist = None  # noqa: N806
    rf_one = "rapidfuzz LCSseq.similarity"
    rf_mat = "rapidfuzz process.cdist"
    rng = random.Random(1)
    small = string.ascii_lowercase[:11]  # a PTS-like alphabet
    text = string.ascii_letters + string.digits + " .,;:!?'-"  # general text, 71 symbols

    # One pair, str: equal lengths over the small alphabet; a few unequal and general-text pairs.
    lengths = [10, 50, 64, 65, 100, 128, 200, 256, 500, 700, 1000, 3000, 10000]
    if quick:
        lengths = [50, 65, 256, 1000, 10000]
    pairs = [(n, n, small) for n in lengths]
    pairs += [(256, 1000, small), (1000, 256, text), (256, 256, text), (1000, 1000, text)]
    if quick:
        pairs = pairs[:-2]
    for na, nb, alpha in pairs:
        a, b = _text(rng, na, alpha), _text(rng, nb, alpha)
        t = best_of(lambda: pts.lcs_len(a, b), repeat, floor)
        t_rf = best_of(lambda: LCSseq.similarity(a, b), repeat, floor) if LCSseq else None
        kind = "text" if alpha is text else f"{len(alpha)} symbols"
        rows.append((f"lcs_len str {na}x{nb} ({kind})", t, t_rf, rf_one, ""))

    # One pair, int arrays (how docs/api.md passes a PTS) against the same symbols as str.
    for n in [50, 256, 1000, 10000] if not quick else [50, 1000]:
        a, b = _text(rng, n, small), _text(rng, n, small)
        ia = np.frombuffer(a.encode(), np.uint8).astype(np.int64)
        ib = np.frombuffer(b.encode(), np.uint8).astype(np.int64)
        t = best_of(lambda: pts.lcs_len(ia, ib), repeat, floor)
        t_str = best_of(lambda: pts.lcs_len(a, b), repeat, floor)
        rows.append((f"lcs_len int64 arrays {n}x{n}", t, t_str, "pts.lcs_len (str)", "target: peer/pts >= 0.5"))
        la, lb = ia.tolist(), ib.tolist()
        t = best_of(lambda: pts.lcs_len(la, lb), repeat, floor)
        rows.append((f"lcs_len int lists {n}x{n}", t, t_str, "pts.lcs_len (str)", ""))

    # Matrices: the same objects to both tools, single-threaded and with two threads.
    def matrix_rows(label: str, seqs_a: list, seqs_b: list, threads: tuple[int, ...] = (1,)) -> None:
        for k in threads:
            t = best_of(lambda: pts.lcs_matrix(seqs_a, seqs_b, threads=k), repeat, 1.5 * floor)
            t_rf = (best_of(lambda: cdist(seqs_a, seqs_b, scorer=LCSseq.similarity, workers=k), repeat,
                                   1.5 * floor)
                    if cdist else None)
            pairs = len(seqs_a) * len(seqs_b)
            rows.append((f"lcs_matrix {label}, threads={k}", t, t_rf, f"{rf_mat} workers={k}",
                         f"{pairs / t / 1e6:.1f}M pairs/s"))

    nprng = np.random.default_rng(1)
    shapes = [(1000, 10), (1000, 50), (100, 1000)] if not quick else [(300, 10), (300, 50), (40, 1000)]
    for count, n in shapes:
        codes = [nprng.integers(0, 11, size=n) for _ in range(count)]
        strs = ["".join(chr(97 + int(c)) for c in s) for s in codes]
        lists = [s.tolist() for s in codes]
        shape = f"{count}x{count} of {n} symbols"
        matrix_rows(f"{shape}, str", strs, strs, (1, 2))
        matrix_rows(f"{shape}, int lists", lists, lists, (1, 2))
        matrix_rows(f"{shape}, int64 arrays", codes, codes)

    real = real_pts_strings(16 if quick else 8)
    if real is not None:
        lens = [len(s) for s in real]
        label = f"{len(real)} real PTS ({min(lens)}-{max(lens)} symbols)"
        matrix_rows(f"{label}, str", real, real, (1, 2))
        codes = [np.frombuffer(s.encode(), np.uint8).astype(np.int64) - 65 for s in real]
        matrix_rows(f"{label}, int64 arrays", codes, codes)
    return rows


def main() -> None:
    """Prints the LCS rows alone (``python benches/compare_lcs.py [--quick]``)."""
    import argparse

    from _timing import fmt_time

    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="smaller inputs, fewer repeats")
    args = ap.parse_args()
    rows = cases(args.quick, 2 if args.quick else 5)
    w = max(len(r[0]) for r in rows)
    print(f"simd path: {pts.simd_path()}")
    print(f"{'case':<{w}}  {'pts':>10}  {'peer':>10}  {'ratio':>7}  {'peer name':<34} throughput")
    for case, tp, tq, peer, thr in rows:
        ratio = f"{tq / tp:.2f}x" if tq else "-"
        print(f"{case:<{w}}  {fmt_time(tp):>10}  {fmt_time(tq) if tq else '-':>10}  {ratio:>7}  {peer:<34} {thr}")


if __name__ == "__main__":
    main()
