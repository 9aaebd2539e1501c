"""``pts subgoals``: the sub-goal sequence common to many trials (MLCS of their PTSs)."""

from __future__ import annotations

import argparse
import json
from typing import Any

from ._common import (
    EXIT_OK, add_file_command, choose_specs, data_errors, load_trials, refuse_input_as_output, write_output,
)


@data_errors("subgoals")
def run(args: argparse.Namespace) -> int:
    refuse_input_as_output("subgoals", args, args.output)
    from ..subgoals import subgoals

    recs = load_trials(args.files, args)
    specs = choose_specs(args, recs[0])
    sg = subgoals(recs, specs, max_front=args.max_front)
    if args.json:
        text = json.dumps({
            "subgoals": sg.string, "exact": sg.exact,
            "steps": [
                {"symbol": sg.symbols[int(c)], "sensor": n, "mean_time_s": float(t)}
                for c, n, t in zip(sg.codes, sg.names, sg.mean_time_s)
            ],
        }, indent=1) + "\n"
    else:
        note = "" if sg.exact else "  (beam search: common, maybe not the longest)"
        text = (f"sub-goals (MLCS of {len(recs)} PTSs, {len(sg.codes)} symbols): "
                f"{sg.string or '(none)'}{note}\n\n{sg.table()}\n")
    write_output(text, args.output)
    return EXIT_OK


def register(sub: Any) -> None:
    """Add ``pts subgoals`` to the sub-command parsers."""
    p = add_file_command(
        sub, "subgoals", help="sub-goals common to many trials (the MLCS of their PTSs)",
        description="Encode every trial and print the longest subsequence common to all their "
        "PTSs (paper Sec. IV-2), with each sub-goal's sensor and its mean time (s from each "
        "trial's start). Exact dominant-point MLCS; --max-front bounds its search levels.",
        inputs=[("files", "+", "FILE", "trial recordings")],
        output="write there instead of stdout",
    )
    p.add_argument("--max-front", type=int, default=20_000, metavar="N",
                   help="points per MLCS search level before it turns into a beam search (default 20000)")
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    p.set_defaults(func=run)
