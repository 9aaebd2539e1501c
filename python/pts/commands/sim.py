"""``pts teach situp`` and ``pts sim {bench,render,teach,export}``: the simulator's own tools."""

from __future__ import annotations

import argparse


def _teach(args: argparse.Namespace) -> int:
    from pts.sim.cli import main

    return main(["teach", args.task, "--out", args.out, "--max-s", str(args.max_s)])


def _sim(args: argparse.Namespace) -> int:
    from pts.sim.cli import main

    return main(args.rest)


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Adds ``teach`` and ``sim`` to the ``pts`` command."""
    t = sub.add_parser(
        "teach",
        help="teach a sit-up by dragging the iCub's arms in MuJoCo's viewer",
        description="Opens MuJoCo's viewer on the simulated iCub lying on the bed; Ctrl + "
        "right-drag a forearm to pull it (the paper's mouse teacher). Closing the window (or "
        "--max-s) ends the demonstration, which is written as an NPZ recording (200 Hz) that "
        "pts.io.load and every pts command read. Needs a display (or xvfb-run).",
    )
    t.add_argument("task", choices=["situp"])
    t.add_argument("-o", "--out", default="situp_demo.npz", help="output file (default situp_demo.npz)")
    t.add_argument("--max-s", type=float, default=20.0, help="longest demonstration, s (default 20)")
    t.set_defaults(func=_teach)
    s = sub.add_parser(
        "sim",
        help="the simulator's tools: bench, render, teach, export (see 'pts sim -h')",
        description="Runs 'python -m pts.sim ARGS': bench (speed and outcome tables), render "
        "(PNG strips of a TS and an SS sit-up), teach, export (demonstrations as YARP dumps or files).",
        add_help=False,
    )
    s.add_argument("rest", nargs=argparse.REMAINDER)
    s.set_defaults(func=_sim)
