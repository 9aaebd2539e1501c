"""``pts detect``: change points of a recording, with no parameter to set (:func:`pts.detect`)."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from ._common import EXIT_OK, EXIT_USAGE, HelpFormatter, data_errors, write_output


def _rows(rec: Any, res: Any) -> list[dict[str, Any]]:
    """One row per change point: sample, time in s, and which channels change there alone."""
    times = rec.times
    rows = []
    for t in res.change_points.tolist():
        alone = [rec.channel_names[j] for j, cp in enumerate(res.per_channel)
                 if cp.size and int(abs(cp - t).min()) <= 16]
        rows.append({"sample": int(t), "time_s": float(times[t]), "channels": alone})
    return rows


def _text(path: str, rec: Any, rows: list[dict[str, Any]]) -> str:
    head = f"{path}: {len(rec.data)} samples x {rec.n_channels} channels, {len(rows)} change points\n"
    lines = [f"{r['sample']:>10} {r['time_s']:>12.4f}  {' '.join(r['channels'])}" for r in rows]
    return head + (f"{'sample':>10} {'time_s':>12}  channels (that change alone)\n" if rows else "") + \
        "".join(line + "\n" for line in lines)


@data_errors("detect")
def run(args: argparse.Namespace) -> int:
    from .. import io
    from ..changepoints import detect

    options: dict[str, Any] = {"nan": args.nan}
    if args.time_column:
        options["time_column"] = args.time_column
    rec = io.load(args.file, rate_hz=args.input_rate, **options)
    if args.channels:
        rec = rec.select(args.channels)
    if args.min_size is not None and args.min_size <= 0:
        print("pts detect: error: --min-size must be > 0 seconds", file=sys.stderr)
        return EXIT_USAGE
    rate = rec.rate_hz
    if rate is None and len(rec.data) > 1:
        rate = (len(rec.data) - 1) / float(rec.times[-1] - rec.times[0])
    res = detect(rec.data, min_size=args.min_size, rate=rate if args.min_size else None, full=True)
    rows = _rows(rec, res)
    if args.json:
        text = json.dumps({
            "file": args.file, "n_samples": len(rec.data), "channels": list(rec.channel_names),
            "change_points": rows,
            "per_channel": {name: cp.tolist() for name, cp in zip(rec.channel_names, res.per_channel)},
        }, indent=1) + "\n"
    elif args.csv:
        text = "sample,time_s,channels\n" + "".join(
            f"{r['sample']},{r['time_s']:.6f},{' '.join(r['channels'])}\n" for r in rows)
    else:
        text = _text(args.file, rec, rows)
    write_output(text, args.out)
    if args.plot:
        from ..plot_detect import plot_detection

        plot_detection(rec, res, args.plot)
    return EXIT_OK


def register(sub: Any) -> None:
    """Add ``pts detect`` to the sub-command parsers."""
    p = sub.add_parser(
        "detect", help="change points of a recording (multi-scale RSST + a significance test)",
        description="Change points of FILE's channels judged together, with no parameter to set: "
        "multi-scale RSST proposes candidates, a penalised AR likelihood keeps the significant "
        "ones (white noise, random walks and AR processes get none). Prints one line per change "
        "point: its sample, its time in s, and the channels that change there on their own.",
        formatter_class=HelpFormatter,
    )
    p.add_argument("file", metavar="FILE", help="recording (.csv/.tsv, .npz, .parquet)")
    p.add_argument("--channels", nargs="+", metavar="NAME", help="only these channels (default: all)")
    p.add_argument("--min-size", type=float, metavar="SECONDS",
                   help="shortest segment in s (default: 16 samples)")
    fmt = p.add_mutually_exclusive_group()
    fmt.add_argument("--json", action="store_true", help="print JSON (with each channel's own change points)")
    fmt.add_argument("--csv", action="store_true", help="print CSV: sample,time_s,channels")
    p.add_argument("-o", "--out", metavar="FILE", help="write the result here instead of stdout")
    p.add_argument("--plot", metavar="PNG", help="draw signal, score and change points into this figure")
    p.add_argument("--nan", choices=("reject", "interpolate"), default="reject",
                   help="missing/NaN samples: reject the file (default) or interpolate linearly")
    p.add_argument("--time-column", metavar="NAME", help="name of the time column (default: time, t or timestamp)")
    p.add_argument("--input-rate", type=float, metavar="HZ", help="sampling rate of a file without a time column")
    p.set_defaults(func=run)
