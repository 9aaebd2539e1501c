"""Measurements reported in docs/sim.md: speed, SS outcome table, TS demos, replays.

Run ``python -m pts.sim bench [--seeds 20]``; prints Markdown tables. Timings are
wall-clock on the calling machine, one core.
"""

from __future__ import annotations

import functools
import itertools
import time
from collections.abc import Callable

import mujoco
import numpy as np

from ...replay import replay
from ...scene import Scene
from .situp import ACTIONS, SitUpTask, run_episode
from .teacher import demonstrate_one


def physics_speed(scene: Scene, seconds: float = 2.0) -> float:
    """Raw ``mj_step`` rate (steps/s) of the robot lying on the bed with its servos holding a0."""
    scene.reset(None)
    m, d = scene.model, scene.data
    n = int(seconds / m.opt.timestep)
    t = time.perf_counter()
    for _ in range(n):
        mujoco.mj_step(m, d)
    return n / (time.perf_counter() - t)


def _timed(fn: Callable[[], object]) -> float:
    t = time.perf_counter()
    fn()
    return time.perf_counter() - t


def hip_sweep(limits: tuple[float, ...] = (14, 15, 16, 16.5, 17, 18, 20, 25), seeds: int = 10) -> list[str]:
    """Markdown rows: SS a1 outcome vs the hip-pitch torque limit (Nm)."""
    import copy

    from ...scene import SitUpConfig

    base = SitUpConfig.from_toml()
    rows = ["| hip limit (Nm) | {a1,a1} sitting at 1.2 s | lean at 1.2 s (deg) | {a0,a1} sitting at 1.2 s "
            "| a1 at 20 deg/s: lean after 8 s |", "|---|---|---|---|---|"]
    for hip in limits:
        act = copy.deepcopy(base.actuators)
        next(g for g in act["group"] if "l_hip_pitch" in g["joints"])["limit"] = float(hip)
        s = Scene(SitUpConfig.from_toml({"actuators": act}))
        ok, leans, late = [], [], []
        for k in range(seeds):
            s.reset(np.random.default_rng(k))
            s.command(s.postures["a1"])
            s.run(1.2)
            ok.append(s.is_sitting())
            leans.append(s.torso_lean_deg())
            s.reset(np.random.default_rng(k))
            s.run(0.6)
            s.command(s.postures["a1"])
            s.run(0.6)
            late.append(s.is_sitting())
        slow = Scene(SitUpConfig.from_toml({"actuators": act, "trajectory": {"max_velocity_deg_s": 20.0}}))
        slow.reset(None)
        slow.command(slow.postures["a1"])
        slow.run(8.0)
        rows.append(f"| {hip:g} | {np.mean(ok):.1f} | {np.mean(leans):.0f} ± {np.std(leans):.0f} "
                    f"| {np.mean(late):.1f} | {slow.torso_lean_deg():.0f} |")
    return rows


def main(seeds: int = 20, demos: int = 10, sweep: bool = False) -> str:
    """Run all measurements (``sweep``: also the hip-limit sweep); returns (and prints) Markdown."""
    out: list[str] = []
    if sweep:
        out += ["## SS a1 vs hip-pitch torque limit\n", *hip_sweep(), ""]
    t0 = time.perf_counter()
    scene = Scene()
    t_build = time.perf_counter() - t0
    task = SitUpTask(scene)
    out.append("## Speed (best of 5 repeats: the machine may be shared)\n")
    sps = max(physics_speed(scene, 1.0) for _ in range(5))
    t_ep = min(_timed(functools.partial(run_episode, task, (1, 1), k)) for k in range(5))
    ts, t_ts_all = [], []
    for k in range(demos):
        t = time.perf_counter()
        ts.append(demonstrate_one(scene, k))
        t_ts_all.append(time.perf_counter() - t)
    t_ts = min(t_ts_all)
    ts_sim = float(np.mean([d.times[-1] for d in ts]))
    out += [
        "| quantity | value |", "|---|---|",
        f"| physics, `mj_step` on the bed (steps/s) | {sps:,.0f} |",
        f"| real-time factor at dt = 1 ms | {sps / 1000:.1f}x |",
        f"| one 1.2 s SS episode with 200 Hz logging (wall s) | {t_ep:.3f} |",
        f"| one TS demonstration (mean {ts_sim:.2f} s simulated; fastest, wall s) | {t_ts:.3f} |",
        f"| building the scene (fit + compile + settle, wall s) | {t_build:.2f} |",
        "",
    ]
    out.append(f"## SS outcome per action sequence ({seeds} seeds each)\n")
    out += ["| a(0.0 s), a(0.6 s) | success rate | final state (counts s0/s1/s2) | torso lean at 1.2 s (deg, mean ± sd) |",
            "|---|---|---|---|"]
    for seq in itertools.product(range(3), repeat=2):
        recs = [run_episode(task, seq, k) for k in range(seeds)]
        succ = np.mean([r.success for r in recs])
        fin = np.bincount([r.meta["states"][-1] for r in recs], minlength=3)
        lean = np.array([r.meta["lean_deg"] for r in recs])
        name = f"{ACTIONS[seq[0]]}, {ACTIONS[seq[1]]}"
        out.append(f"| {name} | {succ:.2f} | {fin[0]}/{fin[1]}/{fin[2]} | {lean.mean():.1f} ± {lean.std():.1f} |")
    out.append("")
    out.append(f"## {demos} TS demonstrations, their replays without the teacher, and SS {{a1, a1}}\n")
    out += ["| seed | TS sits | TS duration (s) | pulls | peak l_arm_ft_force_x (N) | peak hip speed (deg/s) "
            "| replay sitting at 1.2 s | replay sitting at end (+0.5 s) | replay squeezed to 1.0 s sitting |",
            "|---|---|---|---|---|---|---|---|---|"]
    rp_own, rp_end, rp_fast, rp_lean = [], [], [], []
    for k, d in enumerate(ts):
        r1 = replay(scene, d, k)
        r2 = replay(scene, d, k, duration_s=1.0)
        lo, hi = scene.config.upright_min_deg, scene.config.upright_max_deg
        at12 = lo <= r1.meta["lean_at_1_2_s"] <= hi
        rp_own.append(at12)
        rp_lean.append(r1.meta["lean_at_1_2_s"])
        rp_end.append(r1.success)
        rp_fast.append(r2.success)
        hipv = np.abs(np.gradient(d.channel("l_hip_pitch_enc"), d.times)).max()
        fx = np.abs(d.channel("l_arm_ft_force_x")).max()
        out.append(f"| {k} | {d.success} | {d.times[-1]:.2f} | {len(d.meta['pulls'])} | {fx:.1f} | {hipv:.0f} "
                   f"| {at12} | {r1.success} | {r2.success} |")
    ss = [run_episode(task, (1, 1), k) for k in range(demos)]
    ss_fx = np.mean([np.abs(r.channel("l_arm_ft_force_x")).max() for r in ss])
    ss_hv = np.mean([np.abs(np.gradient(r.channel("l_hip_pitch_enc"), r.times)).max() for r in ss])
    out += [
        "",
        f"TS success {np.mean([d.success for d in ts]):.2f}; replays sitting at t_e = 1.2 s: {np.mean(rp_own):.2f}, "
        f"at their own end: {np.mean(rp_end):.2f}, squeezed to 1.0 s: {np.mean(rp_fast):.2f}; "
        f"replay lean at 1.2 s: {min(rp_lean):.0f} ... {max(rp_lean):.0f} deg.",
        f"SS {{a1, a1}} for comparison: 1.20 s, peak l_arm_ft_force_x {ss_fx:.1f} N, peak hip speed {ss_hv:.0f} deg/s.",
        "",
    ]
    text = "\n".join(out)
    print(text)
    return text
