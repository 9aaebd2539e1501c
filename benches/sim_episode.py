"""Wall time of one simulated episode: the open-loop fast path against the per-step loop.

``Scene.run`` without a per-step callback computes MuJoCo's sensors only on the step that ends
a 5 ms sample and runs constant servo references in one ``mj_step(nstep)`` call, and the recorder computes
the channel values of a decision's samples at once when the state is read. The peer is the
step-by-step way: one physics step at a time with the sensors on (forced by a no-op
``before_step``, the path the teacher's forces take) and each sample's channels computed as it
is taken. Both give the same numbers bit for bit (``tests/test_sim_open_loop.py``).

Run ``python benches/sim_episode.py [--repeat N]``; one core, best of N.
"""

from __future__ import annotations

import argparse
import pathlib
import sys
import time

import mujoco
import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).parent))
from _timing import fmt_time  # noqa: E402

from pts.sim import sensors  # noqa: E402
from pts.sim.scene import Scene  # noqa: E402
from pts.sim.tasks.walk.scene import WalkScene  # noqa: E402


def _noop(data: mujoco.MjData) -> None:
    pass


def _episode(scene: Scene, seed: int, moves: list[tuple[str | None, float]], step_loop: bool) -> None:
    scene.reset(np.random.default_rng(seed))
    rec = sensors.Recorder(scene.robot, np.random.default_rng(seed), noise=True)
    rec.sample(scene.data)
    before, each = (_noop, lambda data: rec.last) if step_loop else (None, None)
    for posture, seconds in moves:
        if posture is not None:
            scene.command(scene.postures[posture])
        scene.run(seconds, rec, before_step=before, on_sample=each)
        rec.last  # the state is read at each decision


def sit_up(scene: Scene, seed: int, step_loop: bool = False) -> None:
    """A perturbed, noisy fine sit-up (K = 4): a1 at 0.0 s, then keep at 0.3, 0.6, 0.9 s."""
    _episode(scene, seed, [("a1", 0.3), (None, 0.3), (None, 0.3), (None, 0.3)], step_loop)


def walk(scene: WalkScene, seed: int, step_loop: bool = False) -> None:
    """A 1.6 s self-sustained walk, a0 at each of its decisions (without the end checks)."""
    _episode(scene, seed, [("a0", 0.4)] * 4, step_loop)


def best(fn, repeat: int, n: int = 10) -> float:
    """Best mean seconds per call over ``repeat`` rounds of ``n`` calls (seeds 0..n-1)."""
    fn(0)
    out = np.inf
    for _ in range(repeat):
        t = time.perf_counter()
        for s in range(n):
            fn(s)
        out = min(out, (time.perf_counter() - t) / n)
    return out


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5, help="rounds, best taken (default 5)")
    args = ap.parse_args(argv)
    situp, walking = Scene(), WalkScene()
    rows = [
        ("fine sit-up episode (reset + 1.2 s)", best(lambda s: sit_up(situp, s), args.repeat),
         best(lambda s: sit_up(situp, s, True), args.repeat)),
        ("SS walk episode (reset + 1.6 s)", best(lambda s: walk(walking, s), args.repeat),
         best(lambda s: walk(walking, s, True), args.repeat)),
    ]
    print(f"{'case':<36} {'open loop':>10} {'step loop':>10} {'ratio':>7}")
    for case, fast, slow in rows:
        print(f"{case:<36} {fmt_time(fast):>10} {fmt_time(slow):>10} {slow / fast:>6.2f}x")


if __name__ == "__main__":
    main()
