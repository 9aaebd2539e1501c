"""``pts compare``: two trials by PTS, ED and TW similarity."""

from __future__ import annotations

import argparse
import json
from typing import Any

from ._common import EXIT_OK, add_file_command, choose_specs, data_errors, load_trials, write_output


def format_comparison(c: Any, ref_name: str, cur_name: str) -> str:
    """A human-readable report of a :class:`pts.comparison.Comparison`."""
    return "\n".join([
        f"reference: {ref_name}",
        f"  PTS {c.reference.string or '(empty)'}  (|o_r| = {len(c.reference)})",
        f"current:   {cur_name}",
        f"  PTS {c.current.string or '(empty)'}  (|o_c| = {len(c.current)})",
        f"LCS:       {c.lcs or '(empty)'}  (|LCS| = {c.lcs_len})",
        "similarity of current to reference (1 = identical):",
        f"  PTS  |LCS|/|o_r|  = {c.pts:.4f}",
        f"  TW   g^T (eq. 10) = {c.tw:.4f}   (c_t = {c.c_t:.4g})",
        f"  ED   g^E (eq. 9)  = {c.ed:.4f}   (c_e = {c.c_e:.4g})",
    ]) + "\n"


@data_errors("compare")
def run(args: argparse.Namespace) -> int:
    from ..comparison import compare_recordings

    ref, cur = load_trials([args.reference, args.current], args, progress=False)
    specs = choose_specs(args, ref)
    c = compare_recordings(ref, cur, specs, c_e=args.c_e, c_t=args.c_t, window=args.window)
    if args.json:
        text = json.dumps({
            "reference": args.reference, "current": args.current,
            "pts_reference": c.reference.string, "pts_current": c.current.string, "lcs": c.lcs,
            "similarity": {"pts": c.pts, "tw": c.tw, "ed": c.ed}, "c_e": c.c_e, "c_t": c.c_t,
        }, indent=1) + "\n"
    else:
        text = format_comparison(c, args.reference, args.current)
    write_output(text, None)
    return EXIT_OK


def register(sub: Any) -> None:
    """Add ``pts compare`` to the sub-command parsers."""
    p = add_file_command(
        sub, "compare", help="PTS, ED and TW similarity of two trials",
        description="Compare CURRENT with REFERENCE: their PTS and LCS, and three similarities in "
        "(0, 1]: PTS |LCS|/|o_r| (eq. 11), TW (eq. 10: 1/(1 + c_t sum_i DTW)) and ED (eq. 9: "
        "1/(1 + c_e sum_i ||cur_i - ref_i||)), over the specs' channels in their own units. "
        "c_e and c_t default to 1 / sum_i ||reference channel i||.",
        inputs=[("reference", None, "REFERENCE", "reference trial file"),
                ("current", None, "CURRENT", "trial file compared with it")],
        output=None,
    )
    p.add_argument("--c-e", type=float, metavar="C", help="ED scale (1 / channel units)")
    p.add_argument("--c-t", type=float, metavar="C", help="TW scale (1 / channel units)")
    p.add_argument("--window", type=int, metavar="SAMPLES", help="TW Sakoe-Chiba band (default: none)")
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    p.set_defaults(func=run)
