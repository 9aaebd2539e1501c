"""The pts environments in Gymnasium's own vector envs, and the ``record=`` option.

Real ``gym.make_vec`` (``SyncVectorEnv`` / ``AsyncVectorEnv``) over the registered envs: every
sub-env's info is checked against a single env replaying the same seed, actions and autoresets.
"""

from __future__ import annotations

import conftest_sim  # noqa: F401  (loads pts.sim even without the Rust core)
import gymnasium as gym
import numpy as np
import pts
import pts.sim
import pytest
from pts.learn import EuclideanSubGoal, RunConfig, learn

ENVS = [pts.sim.SITUP_ID, pts.sim.WALK_ID, pts.sim.RAR_ID]
N = 4


def _run_vector(env_id: str, mode: str, record: str) -> list[dict]:
    """Reset with seeds 0 … N−1, random actions until every sub-env has ended, then one more step
    (the autoreset); returns the history: per call, the actions, observations, terminations, infos."""
    env = gym.make_vec(env_id, num_envs=N, vectorization_mode=mode, record=record)
    try:
        assert env.metadata["autoreset_mode"] == gym.vector.AutoresetMode.NEXT_STEP
        env.action_space.seed(0)
        obs, infos = env.reset(seed=list(range(N)))
        history = [{"action": None, "obs": obs, "term": np.zeros(N, bool), "infos": infos}]
        ended = np.zeros(N, bool)
        while True:
            action = env.action_space.sample()
            obs, _, term, trunc, infos = env.step(action)
            assert not trunc.any()
            history.append({"action": action, "obs": obs, "term": term, "infos": infos})
            if ended.all():  # this step autoreset the sub-envs that ended in the previous one
                break
            ended |= term
            assert len(history) < 20
    finally:
        env.close()
    return history


def _sub_info(infos: dict, i: int) -> dict:
    """Sub-env i's info out of the vector env's batched info (masks checked)."""
    out = {}
    for key, value in infos.items():
        if key.startswith("_"):
            continue
        assert infos[f"_{key}"][i], key
        out[key] = _sub_info(value, i) if isinstance(value, dict) else value[i]
    return out


def _check_against_single(env_id: str, record: str, history: list[dict]) -> None:
    single = gym.make(env_id, record=record)
    try:
        for i in range(N):
            for k, h in enumerate(history):
                if k == 0:
                    obs, info = single.reset(seed=i)
                elif history[k - 1]["term"][i]:  # NEXT_STEP autoreset: this step reset sub-env i
                    obs, info = single.reset()
                else:
                    obs, _, _, _, info = single.step(h["action"][i])
                sub = _sub_info(h["infos"], i)
                assert h["obs"][i] == obs
                assert set(sub) == set(info)
                assert sub["n_samples"] == info["n_samples"] and sub["t"] == info["t"]
                assert sub["success"] == info["success"] and sub["actions"] == info["actions"]
                if record == "recording":
                    rec = sub["recording"]
                    assert isinstance(rec, pts.sim.Recording) and isinstance(rec, pts.Recording)
                    assert rec == info["recording"] and len(rec) == sub["n_samples"]
                    assert rec.success == sub["success"] and rec.symbols == info["symbols"]
                    assert not rec.data.flags.writeable and not rec.times.flags.writeable
                else:
                    assert "recording" not in sub and "times" not in sub
    finally:
        single.close()


@pytest.mark.parametrize("record", ["recording", "none"])
@pytest.mark.parametrize("mode", ["sync", "async"])
@pytest.mark.parametrize("env_id", ENVS)
def test_make_vec_matches_single_envs(env_id: str, mode: str, record: str) -> None:
    history = _run_vector(env_id, mode, record)
    assert all(np.logical_or.reduce([h["term"] for h in history]))  # every sub-env ended at least once
    final, before = history[-1]["infos"], history[-2]["infos"]
    just_reset = history[-2]["term"]
    assert (final["n_samples"][just_reset] < before["n_samples"][just_reset]).all()  # back at the start
    if record == "recording":
        assert final["recording"].dtype == object and final["recording"].shape == (N,)
    _check_against_single(env_id, record, history)


def test_array_mode_cannot_be_stacked() -> None:
    """The default ``record="array"`` stops Gymnasium as soon as the sub-envs' recordings differ."""
    env = gym.make_vec(pts.sim.WALK_ID, num_envs=N, vectorization_mode="sync")
    env.reset(seed=list(range(N)))
    with pytest.raises(ValueError, match="could not broadcast"):
        for _ in range(4):
            env.step(np.array([0, 1, 2, 2]))
    env.close()


@pytest.mark.parametrize("env_id", ENVS)
def test_record_modes_same_episode(env_id: str) -> None:
    """``"recording"`` and ``"none"`` change what info holds of the recording, nothing else."""
    acts = {pts.sim.SITUP_ID: [1, 1], pts.sim.WALK_ID: [2, 1, 1], pts.sim.RAR_ID: [1, 2, 3, 4, 5, 6]}[env_id]
    infos = {}
    for record in ("array", "recording", "none"):
        env = gym.make(env_id, record=record)
        assert env.unwrapped.record == record
        steps = [env.reset(seed=2)[1]]
        for a in acts:
            *_, term, _, info = env.step(a)
            steps.append(info)
            if term:
                break
        env.close()
        infos[record] = steps
    for a, r, n in zip(infos["array"], infos["recording"], infos["none"]):
        rec = r["recording"]
        assert a["n_samples"] == len(a["recording"]) == len(rec) == n["n_samples"]
        np.testing.assert_array_equal(np.asarray(rec), a["recording"])
        np.testing.assert_array_equal(rec.times, a["times"])
        assert rec.channel_names == a["channel_names"] and rec.rate == a["rate"] == 200.0
        assert set(a) - set(r) == {"times"} and set(a) - set(n) == {"recording", "times"}
        for key in set(n) - {"head_xyz", "state_vector"}:
            assert a[key] == r[key] == n[key], key
    assert "recording" not in infos["none"][-1]


@pytest.mark.parametrize("env_id", ENVS)
@pytest.mark.parametrize("bad", ["Recording", "", None, 1, "arrays"])
def test_record_validated(env_id: str, bad: object) -> None:
    with pytest.raises(ValueError, match="record must be one of 'array', 'recording', 'none'"):
        gym.make(env_id, record=bad)


def test_learn_with_every_record_mode() -> None:
    """``pts.learn.learn`` gives the same run with ``"array"`` and ``"recording"``; ``"none"``
    learns without a sub-goal and says what is missing with one."""
    ref = pts.sim.episode((1, 1), seed=0)
    channels = list(ref.symbols.values())
    subgoal = EuclideanSubGoal(ref.columns(channels), 0.01, channels)
    rc = RunConfig(max_episodes=3, n_consecutive=3)
    runs = {}
    for record in ("array", "recording", "none"):
        env = gym.make(pts.sim.SITUP_ID, record=record)
        plain = learn(env, seed=1, run_config=rc)
        with_subgoal = None
        if record == "none":
            with pytest.raises(KeyError, match="record='none'"):
                learn(env, seed=1, run_config=rc, subgoal=subgoal)
        else:
            with_subgoal = learn(env, seed=1, run_config=rc, subgoal=subgoal, keep=lambda i, ep: True)
        runs[record] = (plain, with_subgoal)
        env.close()

    def outcome(res):  # everything but the wall times
        return {k: v for k, v in res.to_dict().items() if k != "seconds"}

    for record in ("recording", "none"):
        assert outcome(runs[record][0]) == outcome(runs["array"][0])
    a, r = runs["array"][1], runs["recording"][1]
    assert outcome(r) == outcome(a) and len(a.kept) == len(r.kept) == 3
    for ea, er in zip(a.kept, r.kept):
        assert np.isfinite(ea.g[1:]).all() and (ea.g[1:] > 0).all()  # g measured on the recording
        np.testing.assert_array_equal(ea.recording, er.recording)
        np.testing.assert_array_equal(ea.g, er.g)
        assert ea.ends == er.ends
