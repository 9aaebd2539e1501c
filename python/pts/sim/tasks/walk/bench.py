"""Measurements of the walking task: ``python -m pts.sim.tasks.walk.bench [--seeds N] [--noise-seeds M]``.

Prints the wall time of scene building, of one SS walk (reset + up to 1.6 s with
200 Hz recording) and of one TS demonstration, the SS outcome table over the 27
action sequences x ``--seeds`` seeds (docs/sim.md), and the TS good/bad outcomes.
"""

from __future__ import annotations

import argparse
import collections
import itertools
import time

import numpy as np

from .scene import WalkScene
from .teacher import demonstrate_walk
from .walk import WalkTask, run_walk


def ss_table(task: WalkTask, seeds: int) -> tuple[list[str], list[float]]:
    """Markdown rows (sequence | success rate | goal/fell/left/timeout | goal time | final cells) and episode wall times (s)."""
    rows, walls = [], []
    for seq in itertools.product(range(3), repeat=3):
        outs: list[str] = []
        t_goal: list[float] = []
        final: collections.Counter[int] = collections.Counter()
        for s in range(seeds):
            t0 = time.perf_counter()
            rec = run_walk(task, seq, s)
            walls.append(time.perf_counter() - t0)
            outs.append(rec.meta["outcome"])
            final[rec.meta["states"][-1]] += 1
            if rec.success:
                t_goal.append(float(rec.times[-1]))
        c = collections.Counter(outs)
        tg = f"{min(t_goal):.2f}–{max(t_goal):.2f}" if t_goal else "–"
        cells = " ".join(f"{k}:{v}" for k, v in sorted(final.items()))
        rows.append(
            f"| a{seq[0]}, a{seq[1]}, a{seq[2]} | {c['goal'] / seeds:.1f} | "
            f"{c['goal']}/{c['fell']}/{c['left_area']}/{c['timeout']} | {tg} | {cells} |"
        )
    return rows, walls


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(prog="python -m pts.sim.tasks.walk.bench")
    p.add_argument("--seeds", type=int, default=10, help="seeds per SS action sequence")
    p.add_argument("--demos", type=int, default=10, help="TS demonstrations per support")
    p.add_argument("--noise-seeds", type=int, default=0, help="seeds per sequence with action noise 10 deg (0: skip)")
    args = p.parse_args(argv)
    t0 = time.perf_counter()
    task = WalkTask()
    print(f"SS scene build (compile, settle): {time.perf_counter() - t0:.2f} s")
    rows, walls = ss_table(task, args.seeds)
    print("| a(0.0 s), a(0.4 s), a(0.8 s) | success rate | goal/fell/left area/timeout | goal reached at (s) | final cell: count |")
    print("|---|---|---|---|---|")
    print("\n".join(rows))
    w = np.array(walls)
    print(f"SS episode wall: mean {w.mean():.3f} s, median {np.median(w):.3f} s, best {w.min():.3f} s, worst {w.max():.3f} s ({len(w)} episodes)")
    if args.noise_seeds:
        noisy = WalkTask(action_noise_deg=10.0)
        for seq in itertools.product(range(3), repeat=3):
            n = sum(run_walk(noisy, seq, s).success for s in range(args.noise_seeds))
            if n:
                print(f"action noise 10 deg: {seq} succeeds {n}/{args.noise_seeds}")
    scene = WalkScene(start="home")
    for support in ("good", "bad"):
        walls, out = [], []
        for i, child in enumerate(np.random.SeedSequence(0).spawn(args.demos)):
            t0 = time.perf_counter()
            rec = demonstrate_walk(scene, child, support=support)
            walls.append(time.perf_counter() - t0)
            adv = " ".join(f"{s.advance:.3f}" for s in rec.meta["steps"])
            out.append(f"  {i}: success={rec.success} duration={rec.times[-1]:.2f} s steps advance (m)=[{adv}]")
        n_ok = sum("success=True" in o for o in out)
        print(f"TS {support} support: {n_ok}/{args.demos} successful; demo wall mean {np.mean(walls):.2f} s")
        print("\n".join(out))


if __name__ == "__main__":
    main()
