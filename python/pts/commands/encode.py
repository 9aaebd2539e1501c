"""``pts encode``: the PTS of each trial file, as JSON or CSV."""

from __future__ import annotations

import argparse
import csv
import io
import json
import sys
from collections.abc import Sequence
from typing import Any

from ._common import (
    EXIT_OK, EXIT_USAGE, Progress, add_backend_arguments, add_file_command, backend_from_args, choose_specs,
    data_errors, encode_all, load_trials, refuse_input_as_output, write_output,
)


def encode_files(paths: Sequence[str], args: argparse.Namespace) -> dict[str, Any]:
    """The Python side of ``pts encode``: specs used and one :func:`pts.batch.summary` per file.

    ``--backend local`` (the default) reads and encodes here, ``--jobs`` threads; ``--backend ray``
    sends chunks of files to Ray workers (:func:`pts.batch.summarize_files`); same result.
    """
    from ..batch import summary

    if getattr(args, "backend", "local") != "local":
        return _encode_on_backend(paths, args)
    recs = load_trials(paths, args)
    specs = choose_specs(args, recs[0])
    encs = encode_all(recs, specs, paths, args)
    return {"specs": _spec_dicts(specs), "trials": [summary(e, r, p) for e, r, p in zip(encs, recs, paths)]}


def _spec_dicts(specs: Sequence[Any]) -> list[dict[str, Any]]:
    return [{"symbol": s.symbol, "channel": s.channel, "name": s.name, "n_r": s.n_r, "n_c": s.n_c} for s in specs]


def _load_options(args: argparse.Namespace) -> dict[str, Any]:
    options: dict[str, Any] = {"nan": args.nan, "rate_hz": args.input_rate}
    if args.time_column:
        options["time_column"] = args.time_column
    return options


def _encode_on_backend(paths: Sequence[str], args: argparse.Namespace) -> dict[str, Any]:
    from .. import io
    from ..batch import summarize_files

    backend = backend_from_args(args, "encode")
    # Default specs come from the first file's channels, as on the local path.
    options = _load_options(args)
    first = None if (args.specs or args.preset) else io.load(paths[0], **options)
    specs = choose_specs(args, first)  # type: ignore[arg-type]
    show = Progress(len(paths), not args.quiet)
    with backend:
        trials = summarize_files(paths, specs, backend=backend, rate_hz=args.rate,
                                 progress=lambda i, n, p: show(i, n, f"encode {p}"),
                                 input_rate_hz=options.pop("rate_hz"), **options)
    return {"specs": _spec_dicts(specs), "trials": trials}


def to_csv(result: dict[str, Any]) -> str:
    """One row per trial: trial, n_samples, duration_s, n_events, pts, event times (s)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["trial", "n_samples", "duration_s", "n_events", "pts", "event_times_s"])
    for t in result["trials"]:
        times = " ".join(f"{e['time_s']:.6g}" for e in t["events"])
        w.writerow([t["trial"], t["n_samples"], f"{t['duration_s']:.6g}", t["n_events"], t["pts"], times])
    return buf.getvalue()


@data_errors("encode")
def run(args: argparse.Namespace) -> int:
    refuse_input_as_output("encode", args, args.output)
    if args.backend == "local" and args.workers is not None:
        print("pts encode: error: --workers is for --backend ray; on this machine use -j/--jobs N (threads)",
              file=sys.stderr)
        return EXIT_USAGE
    result = encode_files(args.files, args)
    text = to_csv(result) if args.format == "csv" else json.dumps(result, indent=1) + "\n"
    write_output(text, args.output)
    return EXIT_OK


def register(sub: Any) -> None:
    """Add ``pts encode`` to the sub-command parsers."""
    p = add_file_command(
        sub, "encode", help="PTS of each trial file (JSON or CSV)",
        description="Encode each trial: RSST change score per sensor, peaks -> transitions, the "
        "symbols sorted by time. Prints, per trial, the PTS string and each event's symbol, "
        "sample index and time (s).",
        inputs=[("files", "+", "FILE", "trial recordings")],
        output="write there instead of stdout",
    )
    p.add_argument("--format", choices=("json", "csv"), default="json", help="output format (default json)")
    add_backend_arguments(p, workers_help="with --backend ray: at most N Ray workers (default: one per CPU "
                          "of the cluster); locally, -j/--jobs sets the threads")
    p.set_defaults(func=run)
