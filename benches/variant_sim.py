"""Fig. 12-style test of each PTS variant on the simulated sit-up: are successful self-sustained
sit-ups inside the teacher-supported boundary, and failed episodes outside it?

TS: ``pts.sim.demonstrate("situp", n=10, seed=0)``; the reference is chosen by each variant's own
rule and the boundary is the least similar other demonstration. SS: every action sequence of the
paper's sit-up (2 decisions × 3 actions) over ``--seeds`` seeds; an episode's success is the
simulator's. Channels and symbols: paper Table I (``pts.presets.table_i("situp", "sim")``)::

    python benches/variant_sim.py [--seeds 10] [--variants paper,robust] [--json OUT]
"""

from __future__ import annotations

import argparse
import itertools
import json

import numpy as np

import pts
import pts.sim as sim
from pts import variants


def measure(variant: str, demos: list, successes: list, failures: list, specs: list) -> dict:
    def enc(r):
        return pts.encode(r, specs, channel_names=r.channel_names, variant=variant)

    ts = [enc(d) for d in demos]
    i_r, _ = variants.select_reference(ts, variant=variant)
    ref = ts[i_r]
    sim_ts = [variants.similarity(ref, e, variant=variant) for j, e in enumerate(ts) if j != i_r]
    boundary = min(sim_ts)
    s_ok = [variants.similarity(ref, enc(r), variant=variant) for r in successes]
    s_bad = [variants.similarity(ref, enc(r), variant=variant) for r in failures]
    return {
        "reference": int(i_r), "reference_length": len(ref), "boundary": boundary,
        "ts": sim_ts, "ss_success": s_ok, "ss_failed": s_bad,
        "success_inside": float(np.mean([v >= boundary for v in s_ok])),
        "failed_outside": float(np.mean([v < boundary for v in s_bad])),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--variants", default="paper,robust")
    ap.add_argument("--json", default=None)
    a = ap.parse_args()
    demos = sim.demonstrate("situp", n=10, seed=0)
    successes, failures = [], []
    for actions in itertools.product(range(3), repeat=2):
        for seed in range(a.seeds):
            r = sim.episode(actions, seed=seed)
            (successes if r.success else failures).append(r)
    specs = pts.presets.table_i("situp", "sim")
    out = {v: measure(v, demos, successes, failures, specs) for v in a.variants.split(",")}
    print(f"{len(demos)} TS demonstrations, {len(successes)} successful and {len(failures)} failed SS episodes")
    print(f"{'variant':<10}{'boundary':>10}{'TS range':>16}{'success inside':>16}{'failed outside':>16}")
    for v, m in out.items():
        print(f"{v:<10}{m['boundary']:>10.3f}{min(m['ts']):>8.3f}-{max(m['ts']):<7.3f}"
              f"{m['success_inside']:>16.2f}{m['failed_outside']:>16.2f}")
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(out, fh, indent=1)


if __name__ == "__main__":
    main()
