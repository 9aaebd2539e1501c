"""``pts evaluate``: which representation separates a labelled collection (:mod:`pts.evaluation`)."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from ._common import EXIT_DATA, EXIT_OK, EXIT_USAGE, HelpFormatter, Progress

EPILOG = """\
manifest: CSV with a header path,label,group and optional split (train/test) and condition;
  paths relative to the manifest; recordings in any format pts.io reads (.csv/.tsv, .npz,
  .parquet); channels = all numeric columns unless --channels names them.
methods: pts (the recommended PTS variant), pts_paper (the paper's PTS, one sensor per channel,
  n_r = n_c = min(10, N_min // 8), threshold 0.1), ed (eq. 9 on z-scored channels), dtw
  (per-channel DTW on z-scored channels, summed).
metrics: ref_accuracy (one reference per class, by each method's own rule), nn_accuracy (1-NN),
  auc (same- vs different-label pairs across groups), boundary_inside per condition (with a
  condition column), seconds per comparison and per encoding.
exit status: 0 ok, 1 data error (unreadable recording, channels that differ),
  2 usage error (bad options or manifest, a method that is not available).
"""


def _methods(text: str) -> list[str]:
    names = [m.strip() for m in text.split(",") if m.strip()]
    if not names:
        raise argparse.ArgumentTypeError("name at least one method")
    return names


def _channels(text: str) -> list[str]:
    return [c.strip() for c in text.split(",") if c.strip()]


def _fail(msg: str, code: int) -> int:
    print(f"pts evaluate: error: {msg}", file=sys.stderr)
    return code


class _StageProgress:
    """``[i/n] method: step`` lines on stderr, one :class:`Progress` per step."""

    def __init__(self, enabled: bool) -> None:
        self.enabled, self.current = enabled, ""
        self.bar = Progress(0, False)

    def __call__(self, done: int, total: int, what: str) -> None:
        if what != self.current:
            self.current, self.bar = what, Progress(total, self.enabled)
        self.bar(done, total, what)


def run(args: argparse.Namespace) -> int:
    from ..evaluation import MethodUnavailable, evaluate, format_table, get_method, read_manifest

    if args.jobs < 1:
        return _fail(f"--jobs must be >= 1, got {args.jobs}", EXIT_USAGE)
    if args.rate is not None and not args.rate > 0:
        return _fail(f"--rate must be > 0 Hz, got {args.rate}", EXIT_USAGE)
    try:
        methods = [get_method(m) for m in args.methods]
    except (ValueError, MethodUnavailable) as e:
        return _fail(str(e), EXIT_USAGE)
    try:
        manifest = read_manifest(args.manifest)
    except OSError as e:
        return _fail(f"{e.filename}: {e.strerror}", EXIT_USAGE)
    except ValueError as e:
        return _fail(str(e), EXIT_USAGE)
    protocol = args.protocol or ("split" if manifest.splits is not None else "logo")
    if protocol == "split" and manifest.splits is None:
        return _fail(f"--protocol split needs a split column (train/test) in {args.manifest}", EXIT_USAGE)
    loading = Progress(len(manifest), not args.quiet)
    try:
        recs = manifest.load(rate_hz=args.rate, channels=args.channels, nan=args.nan,
                             progress=lambda i, n, p: loading(i, n, f"read {p}"))
    except OSError as e:
        return _fail(f"{e.filename}: {e.strerror}" if e.filename else str(e), EXIT_DATA)
    except ValueError as e:
        return _fail(str(e), EXIT_DATA)
    try:
        result = evaluate(recs, manifest.labels, manifest.groups, methods=methods, protocol=protocol,
                          splits=manifest.splits, conditions=manifest.conditions, jobs=args.jobs,
                          progress=_StageProgress(not args.quiet))
    except ValueError as e:
        return _fail(str(e), EXIT_USAGE)
    sys.stdout.write(format_table(result))
    if args.json:
        text = json.dumps(result, indent=1) + "\n"
        if args.json == "-":
            sys.stdout.write(text)
        else:
            try:
                with open(args.json, "w", encoding="utf-8") as fh:
                    fh.write(text)
            except OSError as e:
                return _fail(f"{args.json}: {e.strerror}", EXIT_DATA)
    return EXIT_OK


def register(sub: Any) -> None:
    """Add ``pts evaluate`` to the sub-command parsers."""
    from ..evaluation.evaluate import DEFAULT_METHODS

    p = sub.add_parser(
        "evaluate", help="measure which representation separates a labelled collection",
        description="Encode every recording of MANIFEST once with each method, compare them under a "
        "protocol (leave one group out, or the manifest's train/test split) and print the methods' "
        "metrics side by side (progress on stderr).",
        epilog=EPILOG, formatter_class=HelpFormatter,
    )
    p.add_argument("manifest", metavar="MANIFEST", help="CSV: path,label,group[,split][,condition]")
    p.add_argument("--methods", type=_methods, default=list(DEFAULT_METHODS), metavar="A,B,...",
                   help=f"methods to compare (default {','.join(DEFAULT_METHODS)})")
    p.add_argument("--protocol", choices=("logo", "split"), default=None,
                   help="logo: leave one group out; split: the manifest's train/test split "
                   "(default: split when the manifest has a split column, else logo)")
    p.add_argument("--json", metavar="OUT", help="also write the result as JSON to OUT ('-': stdout)")
    p.add_argument("-j", "--jobs", type=int, default=1, metavar="N",
                   help="processes for encoding and comparing (default 1)")
    p.add_argument("--channels", type=_channels, metavar="A,B,...", help="use only these channels")
    p.add_argument("--rate", type=float, metavar="HZ",
                   help="rate of files without time stamps, and the rate all recordings are resampled to")
    p.add_argument("--nan", choices=("reject", "interpolate"), default="reject",
                   help="missing/NaN samples: reject the file (default) or interpolate linearly in time")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress lines on stderr")
    p.set_defaults(func=run)
