"""The self-sustained sit-up: actions, states (eq. 12), success, divergence, bad inputs."""

import itertools

import conftest_sim  # noqa: F401
import numpy as np
import pytest

import pts.sim
from pts.sim.scene import DivergedError
from pts.sim.tasks.situp.situp import GOAL_STATE, SitUpTask, run_episode

SUCCEEDING = {(1, 1), (1, 2)}  # a1 first, then a1 again or keep


@pytest.fixture(scope="module")
def task():
    return SitUpTask()


def test_references_are_the_a1_a1_path(task):
    ref = task.references
    assert ref.shape == (3, 7)
    assert ref[0, 1] > 70 and abs(ref[2, 1]) < 25  # head pitch: supine -> sitting
    assert ref[2, 5] > 80 and ref[2, 3] < -80  # hips flexed, arms forward (deg)


@pytest.mark.parametrize("seq", list(itertools.product(range(3), repeat=2)))
def test_outcome_of_every_action_sequence(task, seq):
    for seed in (0, 1):
        rec = run_episode(task, seq, seed)
        assert rec.success == (seq in SUCCEEDING), (seq, seed, rec.meta)
        assert not rec.meta["diverged"]
    if seq == (1, 1):
        assert rec.meta["states"] == [0, 1, GOAL_STATE]


def test_signed_upright_test(task):
    s = task.scene
    s.reset(None)
    assert s.torso_lean_deg() == pytest.approx(-80, abs=5)  # supine (the chest's back is thick)
    assert not s.is_sitting()
    # a robot pitched far forward over its legs is not sitting, though |lean| is the same as leaning back
    lo, hi = s.config.upright_min_deg, s.config.upright_max_deg
    assert lo < 0 < hi and hi < 45


def test_reproducible_and_perturbed(task):
    a = run_episode(task, (1, 1), 7)
    b = run_episode(task, (1, 1), 7)
    np.testing.assert_array_equal(a.values, b.values)
    leans = {round(run_episode(task, (1, 1), k).meta["lean_deg"], 3) for k in range(3)}
    assert len(leans) == 3  # the seeded perturbation changes the outcome a little


def test_divergence_is_a_failure_not_a_reset(task):
    task.begin(np.random.default_rng(0))
    task.scene.data.qfrc_applied[:] = 1e20  # blow the physics up
    task.act(1)
    assert task.diverged and task.done and not task.success()
    with pytest.raises(RuntimeError, match="episode is over"):
        task.act(1)
    s = task.scene
    s.reset(None)
    s.data.qfrc_applied[:] = 1e20
    with pytest.raises(DivergedError, match="mjWARN_BADQACC"):
        s.run(0.01)
    s.reset(None)
    assert not s.diverged()


@pytest.mark.parametrize("bad", [3, -1, 1.5, "1", None, True, np.array([1])])
def test_invalid_actions(task, bad):
    task.begin(np.random.default_rng(0))
    with pytest.raises((TypeError, ValueError), match="action must be"):
        task.act(bad)


def test_bad_episode_arguments(task):
    with pytest.raises(ValueError, match="one per decision time"):
        run_episode(task, (1,), 0)
    with pytest.raises(ValueError, match="action must be"):
        run_episode(task, (1, 5), 0)
    with pytest.raises(TypeError, match="seed must be an int"):
        pts.sim.episode((1, 1), seed="0", task=task)
    with pytest.raises(ValueError, match="seed must be >= 0"):
        pts.sim.episode((1, 1), seed=-1, task=task)
    with pytest.raises(ValueError, match="unknown posture"):
        task.scene.posture("a9")


def test_numpy_integer_actions(task):
    rec = run_episode(task, (np.int64(1), np.int32(1)), 0)
    assert rec.success
