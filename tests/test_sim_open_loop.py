"""The physics' fast paths give the same numbers, bit for bit, as the step-by-step loop.

``Scene.run`` without a per-step callback computes MuJoCo's sensors only on the step that ends a
sample and runs constant references in one ``mj_step(nstep)`` call; ``Recorder`` computes the
channel values of its samples when they are read. Both must leave every recorded value as
``sensors.read`` gives it sample by sample.
"""

import conftest_sim  # noqa: F401
import numpy as np
import pytest

from pts.sim import sensors
from pts.sim.scene import Scene


@pytest.fixture(scope="module")
def scene():
    return Scene()


def _episode(scene, *, callback, seed=3):
    """A perturbed sit-up: hold a0 for 0.1 s, then a1 for 0.6 s, then keep for 0.1 s."""
    scene.reset(np.random.default_rng(seed))
    rec = sensors.Recorder(scene.robot, np.random.default_rng(seed + 1), noise=True)
    rows = []  # sample by sample, by the reference reader
    def on_sample(data):
        row = np.empty(len(rec.names))
        sensors.read(scene.robot, data, row)
        rows.append(row)
    before = (lambda data: None) if callback else None
    rec.sample(scene.data)
    on_sample(scene.data)
    scene.run(0.1, rec, before_step=before, on_sample=on_sample)  # constant reference
    scene.command(scene.postures["a1"])
    scene.run(0.6, rec, before_step=before, on_sample=on_sample)  # a minimum-jerk move
    scene.run(0.1, rec, before_step=before, on_sample=on_sample)
    return rec, np.array(rows), scene.data.qpos.copy(), scene.ref.copy()


def test_open_loop_run_equals_the_step_loop(scene):
    fast, fast_rows, fast_q, fast_ref = _episode(scene, callback=False)
    slow, slow_rows, slow_q, slow_ref = _episode(scene, callback=True)
    assert fast.n == slow.n == 1 + 160
    assert np.array_equal(fast_q, slow_q)
    assert np.array_equal(fast_ref, slow_ref)
    assert np.array_equal(fast_rows, slow_rows)
    assert np.array_equal(fast.values, slow.values)
    assert np.array_equal(fast.times, slow.times)
    assert not np.array_equal(fast_rows[0], fast_rows[-1])  # the robot moved


def test_recorder_values_are_read_plus_noise_sample_by_sample(scene):
    rec, rows, _, _ = _episode(scene, callback=False, seed=5)
    noise = sensors.noise_std(rec.names) * np.random.default_rng(6).standard_normal((rec.n, len(rec.names)))
    assert np.array_equal(rec.values, rows + noise)
    first = rec.last.copy()  # reading in between computes only the new rows
    rec.sample(scene.data)
    assert np.array_equal(rec.values[-2], first) and rec.n == 162


def test_the_sensors_are_on_again_after_a_run(scene):
    scene.reset(None)
    scene.run(0.05)
    assert scene.model.opt.disableflags == 0
