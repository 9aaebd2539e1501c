"""Command line of the simulator: ``python -m pts.sim {bench,render,teach,export} ...``.

``pts.cli`` can delegate ``pts sim ...`` / ``pts teach situp`` here via :func:`main`.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence


def main(argv: Sequence[str] | None = None) -> int:
    """Parse ``argv`` and run; returns the exit status."""
    p = argparse.ArgumentParser(prog="pts sim", description="the simulated iCub")
    sub = p.add_subparsers(dest="cmd", required=True)
    b = sub.add_parser("bench", help="measure speed and the SS/TS outcome tables (Markdown)")
    b.add_argument("--seeds", type=int, default=20)
    b.add_argument("--demos", type=int, default=10)
    b.add_argument("--hip-sweep", action="store_true", help="also sweep the hip-pitch torque limit")
    r = sub.add_parser("render", help="write PNG strips of a TS demonstration and an SS episode")
    r.add_argument("-o", "--out", default=".", help="folder for situp_ss.png and situp_ts.png")
    r.add_argument("--seed", type=int, default=0)
    r.add_argument("--width", type=int, default=320)
    r.add_argument("--height", type=int, default=240)
    t = sub.add_parser("teach", help="teach a sit-up in MuJoCo's viewer (Ctrl + right-drag the arms)")
    t.add_argument("task", choices=["situp"])
    t.add_argument("-o", "--out", default="situp_demo.npz")
    t.add_argument("--max-s", type=float, default=20.0)
    e = sub.add_parser("export", help="write teacher-supported demonstrations as files (YARP dumps, NPZ, CSV, Parquet)")
    e.add_argument("task", choices=["situp", "walk"])
    e.add_argument("--format", choices=["yarp", "npz", "csv", "parquet"], default="yarp",
                   help="yarp: one yarpdatadumper folder per iCub port under --out (default); else one file")
    e.add_argument("-o", "--out", default="demo", help="folder (yarp) or file name without suffix (default demo)")
    e.add_argument("-n", type=int, default=1, help="demonstrations (default 1; more get _00, _01, ... names)")
    e.add_argument("--seed", type=int, default=0)
    args = p.parse_args(argv)
    if args.cmd == "export":
        from .export import export

        for path in export(args.task, args.out, fmt=args.format, n=args.n, seed=args.seed):
            print(path)
    elif args.cmd == "bench":
        from .tasks.situp.bench import main as bench

        bench(seeds=args.seeds, demos=args.demos, sweep=args.hip_sweep)
    elif args.cmd == "render":
        from .render import render_situp

        for path in render_situp(args.out, seed=args.seed, width=args.width, height=args.height):
            print(path)
    else:
        from .teach import teach_situp

        rec = teach_situp(args.out, max_s=args.max_s)
        print(f"{args.out}: {len(rec)} samples, sitting: {rec.success}")
    return 0
