"""``pts experiment situp|walk|rar --variant NAME``: the paper's numbers by default, another PTS
variant's reference, g^P, Fig. 12 and Table IV on request, recorded with the results."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import pts
from pts import variants
from pts.cli import main
from pts.experiments import run_situp
from pts.experiments.demonstration import from_recordings, situp_specs
from pts.experiments.situp.experiment import SitUpParams
from pts.learn import PTSSubGoal

ENV = {"PYTHONPATH": str(Path(pts.__file__).parents[1])}

#: Changeable parts of results.json (wall times); everything else must be equal.
TIMING = ("timing",)


def _strip_times(res: dict) -> dict:
    out = {k: v for k, v in res.items() if k not in TIMING}
    out["runs"] = {r: [{k: v for k, v in run.items() if k not in ("wall_s", "seconds")} for run in rs]
                   for r, rs in res["runs"].items()}
    out["demonstrations"] = {k: v for k, v in res["demonstrations"].items() if k != "seconds"}
    return out


def _cli(*args: str) -> subprocess.CompletedProcess:
    import os

    return subprocess.run([sys.executable, "-m", "pts.cli", *args], capture_output=True, text=True,
                          env=os.environ | ENV, timeout=600)


@pytest.fixture(scope="module")
def quick(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """``--quick`` sit-up runs: without the flag, with ``--variant paper``, with ``--variant robust``."""
    base = tmp_path_factory.mktemp("variant")
    outs = {"none": base / "none", "paper": base / "paper", "robust": base / "robust"}
    for name, out in outs.items():
        flag = [] if name == "none" else ["--variant", name]
        r = _cli("experiment", "situp", "--quick", "--workers", "2", "--out", str(out), *flag)
        assert r.returncode == 0, r.stderr[-2000:]
    return outs


def _results(out: Path) -> dict:
    return json.loads((out / "results.json").read_text())


def test_variant_paper_is_the_default_and_changes_nothing(quick: dict[str, Path]) -> None:
    a, b = _results(quick["none"]), _results(quick["paper"])
    assert a["variant"] == b["variant"] == "paper"
    assert "variant" not in a["params"]  # the paper's parameters (and resume keys) are as they were
    assert _strip_times(a) == _strip_times(b)
    assert a["key"] == b["key"]
    assert "PTS variant: `paper`" in (quick["paper"] / "report.md").read_text()


def test_variant_robust_runs_end_to_end_and_is_recorded(quick: dict[str, Path]) -> None:
    res = _results(quick["robust"])
    assert res["variant"] == "robust" and res["params"]["variant"] == "robust"
    assert res["demonstrations"]["variant"] == "robust"
    assert [r["reward"] for r in res["table_iii"]] == ["none", "PTS", "ED", "TW"]
    assert res["key"] != _results(quick["paper"])["key"]
    assert "PTS variant: `robust`" in (quick["robust"] / "report.md").read_text()
    params = json.loads((quick["robust"] / "params.json").read_text())
    assert params["learning runs"]["params"]["variant"] == "robust"


def _ss_recordings(out: Path) -> list[np.ndarray]:
    from pts.experiments.situp.experiment import unique
    from pts.experiments.store import RunStore

    store, res = RunStore(out), _results(out)
    return unique([rec for r in res["params"]["rewards"] for k in range(res["params"]["runs"])
                   for rec in store.recordings(r, k)])


def test_robust_fig12_equals_a_direct_computation_with_pts_variants(quick: dict[str, Path]) -> None:
    from pts import sim

    res = _results(quick["robust"])
    p = SitUpParams.quick()
    specs = situp_specs()
    channels = [str(s.channel) for s in specs]
    demos = [r.columns(channels) for r in sim.demonstrate("situp", n=p.n_demos, seed=p.seed)]
    encs = [pts.encode(d, specs, channel_names=channels, variant="robust") for d in demos]
    i_r, _ = variants.select_reference(encs, variant="robust")
    assert res["demonstrations"]["reference"] == i_r
    ts = [variants.similarity(encs[i_r], e, variant="robust") for j, e in enumerate(encs) if j != i_r]
    ss_encs = [pts.encode(m, specs, channel_names=channels, variant="robust") for m in _ss_recordings(quick["robust"])]
    ss = [variants.similarity(encs[i_r], e, variant="robust") for e in ss_encs]
    m = res["fig12a"]["measures"]["PTS"]
    assert m["ts"] == pytest.approx(ts, abs=1e-12) and m["ss"] == pytest.approx(ss, abs=1e-12)
    assert m["boundary"] == pytest.approx(min(ts))
    assert m["ss_inside"] == pytest.approx(np.mean([v >= min(ts) for v in ss]))
    assert res["fig12a"]["ss_lengths"] == [len(e) for e in ss_encs]
    assert res["table_iv"]["TS"]["mean"] == pytest.approx(np.mean([len(e) for e in encs]))


def test_another_variant_into_the_same_folder_is_refused_without_force(quick: dict[str, Path]) -> None:
    r = _cli("experiment", "situp", "--quick", "--out", str(quick["paper"]), "--variant", "robust")
    assert r.returncode == 2 and "pts experiment situp: error:" in r.stderr and "variant" in r.stderr


def test_bad_variant_name_is_a_usage_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    for cmd in ("situp", "walk", "rar"):
        with pytest.raises(SystemExit) as e:
            main(["experiment", cmd, "--variant", "fancy", "--out", str(tmp_path / cmd)])
        assert e.value.code == 2
        err = capsys.readouterr().err
        assert f"pts experiment {cmd}: error:" in err and "--variant" in err
        assert not (tmp_path / cmd).exists()


def test_params_reject_an_unknown_variant() -> None:
    with pytest.raises(ValueError, match="unknown variant"):
        SitUpParams(variant="fancy")
    assert SitUpParams(variant="recommended").variant == "robust"


def test_pts_subgoal_of_the_robust_variant_is_its_similarity_of_prefixes() -> None:
    from pts import sim

    specs = situp_specs()
    channels = [str(s.channel) for s in specs]
    demos = [r.columns(channels) for r in sim.demonstrate("situp", n=2, seed=0)]
    ph = from_recordings(demos, specs, variant="robust")
    g = ph.subgoal("PTS")
    assert isinstance(g, PTSSubGoal) and g.variant == "robust"
    x = demos[1 - ph.reference]
    ends = [0, 100, x.shape[0]]
    vals = g.values(x, ends, channel_names=channels)
    ref = ph.encodings[ph.reference]
    want = [variants.similarity(ref, pts.encode(x[:e], specs, channel_names=channels, variant="robust"),
                                variant="robust") for e in ends[1:]]
    assert np.isnan(vals[0]) and vals[1:] == pytest.approx(want, abs=1e-12)
    # The paper's g^P is untouched: the same object as before, codes and eq. (11).
    paper = from_recordings(demos, specs)
    gp = paper.subgoal("PTS")
    assert gp.variant == "paper"
    np.testing.assert_array_equal(gp.reference, paper.reference_codes)


def test_tiny_situp_run_in_process_records_the_variant(tmp_path: Path) -> None:
    from pts.learn import RunConfig

    p = SitUpParams(runs=1, n_demos=2, rewards=("none", "PTS"), run=RunConfig(max_episodes=4, n_consecutive=1),
                    variant="recommended")
    res = run_situp(tmp_path, p, workers=1, progress=lambda m: None)
    assert res["variant"] == "robust" and res["params"]["variant"] == "robust"


def test_walk_quick_with_the_robust_variant(tmp_path: Path) -> None:
    import dataclasses

    from pts.experiments.walk.experiment import WalkParams, run_walk
    from pts.experiments.walk.demonstration import walk_demonstration_phase

    p = dataclasses.replace(WalkParams.quick(), variant="robust")
    res = run_walk(tmp_path, p, workers=2, progress=lambda m: None)
    on_disk = json.loads((tmp_path / "results.json").read_text())
    assert on_disk["variant"] == "robust" and on_disk["params"]["variant"] == "robust"
    assert "PTS variant: `robust`" in (tmp_path / "report.md").read_text()
    # The same demonstrations (they do not depend on the variant), encoded and compared directly.
    d = walk_demonstration_phase(p.n_demos, p.n_bad, p.seed)
    enc = [pts.encode(x, d.phase.specs, channel_names=d.phase.channels, variant="robust") for x in d.phase.demos]
    i_r, _ = variants.select_reference(enc, variant="robust")
    assert res["demonstrations"]["reference"] == i_r
    good = [variants.similarity(enc[i_r], e, variant="robust") for j, e in enumerate(enc) if j != i_r]
    bad = [variants.similarity(enc[i_r], pts.encode(x, d.phase.specs, channel_names=d.phase.channels,
                                                    variant="robust"), variant="robust") for x in d.bad]
    m = res["fig12b"]["measures"]["PTS"]
    assert m["values"]["good"] == pytest.approx(good, abs=1e-12)
    assert m["values"]["bad"] == pytest.approx(bad, abs=1e-12)
    assert m["boundary"] == pytest.approx(min(good))
    assert res["table_iv_walk"]["TS"]["mean"] == pytest.approx(np.mean([len(e) for e in enc]))


def test_rar_quick_with_the_robust_variant(tmp_path: Path) -> None:
    import dataclasses

    from pts.experiments.demonstration import demonstration_phase
    from pts.experiments.rar.experiment import RarParams, run_rar, ss_situps
    from pts.sim.tasks.rar.rar import roll_and_rise

    p = dataclasses.replace(RarParams.quick(), variant="robust")
    res = run_rar(tmp_path, p, progress=lambda m: None)
    on_disk = json.loads((tmp_path / "rar_results.json").read_text())
    assert on_disk["variant"] == "robust" and on_disk["params"]["variant"] == "robust"
    assert on_disk["random"] == {} and "not run under another variant" in (tmp_path / "rar.md").read_text()
    demo = demonstration_phase(p.n_demos, p.seed)
    specs, ch = demo.specs, demo.channels
    enc = [pts.encode(x, specs, channel_names=ch, variant="robust") for x in demo.demos]
    i_r, _ = variants.select_reference(enc, variant="robust")
    assert res["reference"]["index"] == i_r
    ts = [variants.similarity(enc[i_r], e, variant="robust") for j, e in enumerate(enc) if j != i_r]
    rar = [r.columns(list(ch)) for r in roll_and_rise(p.n_trials, p.seed)]
    ss = ss_situps(p.n_ss, p.seed, ch)
    f = res["fig12c"]
    for name, motions in (("RAR", rar), ("SS", ss)):
        e = [pts.encode(x, specs, channel_names=ch, variant="robust") for x in motions]
        assert f["groups"][name]["PTS"] == pytest.approx([variants.similarity(enc[i_r], y, variant="robust")
                                                          for y in e], abs=1e-12)
        assert f["groups"][name]["length"] == [len(y) for y in e]
    assert f["groups"]["TS"]["PTS"] == pytest.approx(ts, abs=1e-12)
    assert f["boundary"]["PTS"] == pytest.approx(min(ts))
    # Another variant into the same folder: refused without force.
    from pts.experiments.folder import ParamsMismatch

    with pytest.raises(ParamsMismatch, match="variant"):
        run_rar(tmp_path, RarParams.quick(), progress=lambda m: None)
