"""The sit-up report's sub-goal section on real simulator recordings."""

from __future__ import annotations

import pts
import pts.sim
from pts.experiments.subgoal_section import subgoal_results, subgoals_markdown


def test_subgoal_section_on_simulated_situps() -> None:
    specs = pts.presets.table_i("situp", "sim")
    chans = tuple(s.channel for s in specs)
    demos = [d.columns(chans) for d in pts.sim.demonstrate("situp", n=2, seed=0)]
    ss = [pts.sim.episode((1, 1), seed=s).columns(chans) for s in range(2)]
    res = subgoal_results(demos, ss, specs, chans)
    both = res["ts_and_ss"]
    assert both["n_motions"] == 4 and both["exact"]
    # Common to all four motions: at most as long as each group's own MLCS.
    assert len(both["string"]) <= min(len(res["ts"]["string"]), len(res["ss"]["string"]))
    for step in both["steps"]:
        assert step["symbol"] in "012345678ab" and step["mean_time_s"] >= 0
    md = subgoals_markdown(res)
    assert "b, 54, 1, 67, 2, a" in md and both["string"] in md
