"""``pts reference``: eq. (1) over trial files — the reference, and every trial's score."""

from __future__ import annotations

import argparse
import json
from collections.abc import Sequence
from typing import Any

from ._common import (
    EXIT_OK, add_file_command, choose_specs, data_errors, encode_all, load_trials, refuse_input_as_output,
    write_output,
)


def format_reference(paths: Sequence[str], encs: Sequence[Any], choice: Any) -> str:
    """A table: one row per trial (its eq. 1 score, similarity to the reference, PTS)."""
    width = max(len("trial"), *(len(p) for p in paths))
    lines = [
        f"reference (eq. 1): {paths[choice.index]}  PTS {encs[choice.index].string or '(empty)'}",
        "",
        f"  {'trial'.ljust(width)}  {'|PTS|':>5}  {'score':>6}  {'sim':>5}  PTS",
    ]
    for i, (p, e) in enumerate(zip(paths, encs)):
        mark = "*" if i == choice.index else " "
        lines.append(f"{mark} {p.ljust(width)}  {len(e):5d}  {int(choice.scores[i]):6d}  "
                     f"{choice.similarity[i]:5.3f}  {e.string}")
    lines += ["", "score: sum over the other trials of |LCS|; sim: |LCS(o_r, o)| / |o_r|; * = reference"]
    return "\n".join(lines) + "\n"


@data_errors("reference")
def run(args: argparse.Namespace) -> int:
    refuse_input_as_output("reference", args, args.output)
    from ..ranking import choose_reference

    recs = load_trials(args.files, args)
    specs = choose_specs(args, recs[0])
    encs = encode_all(recs, specs, args.files, args)
    choice = choose_reference(encs)
    if args.json:
        text = json.dumps({
            "reference": args.files[choice.index], "index": choice.index,
            "trials": [
                {"trial": p, "pts": e.string, "score": int(s), "similarity": float(m)}
                for p, e, s, m in zip(args.files, encs, choice.scores, choice.similarity)
            ],
        }, indent=1) + "\n"
    else:
        text = format_reference(args.files, encs, choice)
    write_output(text, args.output)
    return EXIT_OK


def register(sub: Any) -> None:
    """Add ``pts reference`` to the sub-command parsers."""
    p = add_file_command(
        sub, "reference", help="choose the reference trial (eq. 1) and score every trial",
        description="Encode every trial and choose the reference i^r = argmax_i sum_{j != i} "
        "|LCS(o_i, o_j)| (eq. 1; ties -> the first). Prints each trial's score and its PTS "
        "similarity |LCS(o_r, o_j)| / |o_r| to the reference.",
        inputs=[("files", "+", "FILE", "trial recordings (demonstrations)")],
        output="write there instead of stdout",
    )
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    p.set_defaults(func=run)
