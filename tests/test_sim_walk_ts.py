"""The teacher-supported walk: pts.sim.demonstrate("walk", ...)."""

import conftest_sim  # noqa: F401
import numpy as np
import pytest

import pts.sim
from pts.sim.tasks.walk.scene import WalkScene
from pts.sim.tasks.walk.teacher import demonstrate_walk


@pytest.fixture(scope="module")
def scene():
    return WalkScene(start="home")


@pytest.fixture(scope="module")
def good(scene):
    return pts.sim.demonstrate("walk", n=2, seed=0, support="good", scene=scene)


def test_contract(good):
    assert len(good) == 2
    for i, rec in enumerate(good):
        assert rec.kind == "ts" and rec.symbols == pts.sim.table_i_channels("walk")
        assert rec.meta["seed"] == (0, i) and rec.meta["support"] == "good" and rec.meta["n_steps"] == 4
        assert rec.rate == 200.0 and rec.data.shape == (len(rec.times), 50) and rec.times[0] == 0.0
        first = rec.meta["stimuli"][0].start
        assert first == pytest.approx(0.1)  # sampled from 0.1 s before the first stimulus ...
        if rec.success:  # ... to 0.1 s after the last step
            assert rec.times[-1] == pytest.approx(rec.meta["steps"][-1].end + 0.1, abs=0.006)


def test_good_support_walks(good):
    for rec in good:
        steps = rec.meta["steps"]
        assert rec.success and not rec.meta["fell"] and len(steps) == 4
        assert [s.side for s in steps] == ["l", "r", "l", "r"]  # alternating stimuli, alternating legs
        assert all(s.advance >= 0.03 for s in steps)
        head = rec.meta["head_xyz"]
        assert head[-1, 0] - head[0, 0] > 0.1  # it walked forward


def test_reaction_follows_stimulus(good):
    rec = good[0]
    st, stim = rec.meta["steps"][0], rec.meta["stimuli"][0]
    assert stim.side == "l" and stim.start < st.start < stim.start + stim.duration  # detected while held up
    # reaction "right" to the left arm: the right hip flexes, the torso rolls to -8 deg
    i = np.searchsorted(rec.times, st.end)
    assert rec.columns(["r_hip_pitch_enc"])[i, 0] > 4.0 and rec.columns(["torso_roll_enc"])[i, 0] < -4.0


def test_seeding_rule(scene, good):
    child = np.random.SeedSequence(0).spawn(2)[1]
    one = demonstrate_walk(scene, child, support="good")
    np.testing.assert_array_equal(one.data, good[1].data)


def test_demos_vary(good):
    a, b = good
    assert a.meta["pace_m_s"] != b.meta["pace_m_s"] and len(a.times) != len(b.times)


def test_bad_input(scene):
    with pytest.raises(ValueError, match="support must be one of"):
        pts.sim.demonstrate("walk", n=1, seed=0, support="ok", scene=scene)
    with pytest.raises(ValueError, match="support applies to the walk only"):
        pts.sim.demonstrate("situp", n=1, seed=0, support="bad")
    with pytest.raises(ValueError, match="task must be one of"):
        pts.sim.demonstrate("run", n=1)
    with pytest.raises(ValueError, match="not a walking scene"):
        pts.sim.demonstrate("walk", n=1, scene=object())
    with pytest.raises(ValueError, match="start must be"):
        WalkScene(start="sit")


def test_bad_support_stumbles(scene, good):
    bad = pts.sim.demonstrate("walk", n=2, seed=0, support="bad", scene=scene)
    for b, g in zip(bad, good):
        assert b.meta["support"] == "bad" and b.meta["stuck_s"] > 0 and b.kind == "ts"
        # same person, same first two steps; the third step's foot sticks to the floor
        np.testing.assert_allclose([s.advance for s in b.meta["steps"][:2]], [s.advance for s in g.meta["steps"][:2]])
        assert b.meta["steps"][2].advance < 0.03 <= g.meta["steps"][2].advance
        assert not b.success


@pytest.mark.slow
def test_ten_good_demonstrations(scene):
    demos = pts.sim.demonstrate("walk", n=10, seed=0, support="good", scene=scene)
    assert sum(d.success for d in demos) >= 9
    durations = [d.times[-1] for d in demos]
    assert max(durations) - min(durations) > 0.2  # like a person's: timing varies
