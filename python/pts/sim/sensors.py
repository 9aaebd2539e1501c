"""The robot's sensor channels (paper Table I and more), sampled at 200 Hz.

Every channel is named ``<part>_<sensor>``:

* ``{l,r}_{arm,leg}_ft_force_{x,y,z}`` - the four limb F/T sensors (N), force on
  the link below the sensor from the link above, in the official sensor frame;
* ``<joint>_enc`` - joint encoders of all 32 revolute joints (deg), e.g.
  ``l_hip_pitch_enc``, ``torso_pitch_enc``;
* ``head_imu_{roll,pitch,yaw}`` - head inertial orientation (deg), Euler angles
  of the ``head_imu_0`` frame with pitch first (R = Ry(pitch) Rx(roll) Rz(yaw)),
  so that lying supine (pitch +90) and sitting (pitch 0) are far from the
  gimbal lock; pitch is negative when the head leans towards the feet;
* ``head_gyro_{x,y,z}`` - head angular velocity in the IMU frame (deg/s);
  ``y`` is the lateral (pitch) axis.

:func:`table_i_channels` maps paper Table I's symbols to these names.
Seeded Gaussian noise (``sensors.toml [noise]``) is added by :class:`Recorder`.
"""

from __future__ import annotations

import mujoco
import numpy as np

from . import presets
from .model import FT_SENSORS, Robot

RATE_HZ = 200.0

_AXES = ("x", "y", "z")


def channel_names(robot: Robot) -> tuple[str, ...]:
    """All channel names of a recording of ``robot``, in column order."""
    names = [f"{ft}_force_{a}" for ft in FT_SENSORS for a in _AXES]
    names += [f"{j}_enc" for j in robot.joints]
    names += [f"head_imu_{a}" for a in ("roll", "pitch", "yaw")]
    names += [f"head_gyro_{a}" for a in _AXES]
    return tuple(names)


def table_i_channels(task: str = "situp") -> dict[str, str]:
    """Paper Table I as ``{symbol: channel name}`` for ``task`` in {"situp", "walk"}."""
    return {row.symbol: row.channel for row in presets.table_i(task)}


def noise_std(names: tuple[str, ...]) -> np.ndarray:
    """Per-channel noise standard deviation (channel units), shape (len(names),)."""
    n = presets.load("sensors.toml")["noise"]
    out = np.empty(len(names))
    for i, name in enumerate(names):
        if "_force_" in name:
            out[i] = n["force_n"]
        elif name.endswith("_enc"):
            out[i] = n["encoder_deg"]
        elif name.startswith("head_imu_"):
            out[i] = n["imu_angle_deg"]
        elif name.startswith("head_gyro_"):
            out[i] = n["gyro_deg_s"]
        else:  # pragma: no cover - all names are covered above
            raise ValueError(f"no noise level for channel {name!r}")
    return out


def euler_ypr(quat: np.ndarray) -> np.ndarray:
    """(roll, pitch, yaw) in rad of R = Ry(pitch) Rx(roll) Rz(yaw) for a (w, x, y, z) quaternion."""
    flat = np.empty(9)
    mujoco.mju_quat2Mat(flat, quat)
    r = flat.reshape(3, 3)
    roll = np.arcsin(np.clip(-r[1, 2], -1.0, 1.0))
    pitch = np.arctan2(r[0, 2], r[2, 2])
    yaw = np.arctan2(r[1, 0], r[1, 1])
    return np.array([roll, pitch, yaw])


def read(robot: Robot, data: mujoco.MjData, out: np.ndarray) -> None:
    """Write one noise-free sample of all channels into ``out`` (shape (n_channels,))."""
    sd, adr = data.sensordata, robot.sensor_adr
    k = 0
    for ft in FT_SENSORS:
        a = adr[f"{ft}_force"]
        out[k : k + 3] = sd[a : a + 3]
        k += 3
    nj = robot.n_joints
    out[k : k + nj] = np.rad2deg(data.qpos[robot.qadr])
    k += nj
    q = adr["head_imu_quat"]
    out[k : k + 3] = np.rad2deg(euler_ypr(sd[q : q + 4]))
    g = adr["head_gyro"]
    out[k + 3 : k + 6] = np.rad2deg(sd[g : g + 3])


#: the entries of the row-major rotation matrix that euler_ypr reads: r[1,2], r[0,2], r[2,2], r[1,0], r[1,1]
_ROT = np.array([5, 2, 8, 3, 4])


class Recorder:
    """Collects 200 Hz samples with seeded Gaussian noise.

    A sample stores MuJoCo's raw values (and draws its noise) when it is taken; the channel
    values (deg, deg/s, N) are computed for all pending samples at once when they are read
    (:attr:`last`, :attr:`values`), with the same numpy operations as :func:`read`, so the
    numbers are the same bit for bit.

    Args:
        robot: index maps of the model.
        rng: the generator the noise is drawn from (owned by the caller, for reproducibility).
        capacity: initial number of rows (grows as needed).
        noise: add sensor noise (False gives the ideal signals).
    """

    def __init__(self, robot: Robot, rng: np.random.Generator, capacity: int = 256, noise: bool = True):
        self.robot = robot
        self.names = channel_names(robot)
        self.rng = rng
        self.noise = noise
        self._std = noise_std(self.names)
        adr = robot.sensor_adr
        ft = [adr[f"{name}_force"] + i for name in FT_SENSORS for i in range(3)]
        self._sd_idx = np.array(ft + [adr["head_gyro"] + i for i in range(3)])  # F/T forces, then the gyro
        self._qadr, self._quat, self._flat = robot.qadr, adr["head_imu_quat"], np.empty(9)
        self._nft, self._nj = len(ft), robot.n_joints
        width = len(self._sd_idx) + self._nj + len(_ROT)
        self._raw = np.zeros((capacity, width))
        self._z = np.zeros((capacity, len(self.names)))
        self._buf = np.zeros((capacity, len(self.names)))
        self._t = np.zeros(capacity)
        self.n = 0
        self._ready = 0  # rows of _buf computed from _raw

    def sample(self, data: mujoco.MjData) -> None:
        """Append one sample at ``data.time``."""
        n = self.n
        if n == len(self._buf):
            self._raw, self._z, self._buf, self._t = (
                np.concatenate([a, np.zeros_like(a)]) for a in (self._raw, self._z, self._buf, self._t))
        raw, ns, nj = self._raw[n], len(self._sd_idx), self._nj
        sd = data.sensordata
        raw[:ns] = sd[self._sd_idx]
        raw[ns : ns + nj] = data.qpos[self._qadr]
        mujoco.mju_quat2Mat(self._flat, sd[self._quat : self._quat + 4])
        raw[ns + nj :] = self._flat[_ROT]
        if self.noise:
            self.rng.standard_normal(out=self._z[n])
        self._t[n] = data.time
        self.n = n + 1

    def _compute(self) -> None:
        """The channel values of the samples taken since the last read (as :func:`read`, plus noise)."""
        a, b = self._ready, self.n
        if a == b:
            return
        raw, out = self._raw[a:b], self._buf[a:b]
        k, nj, ng = self._nft, self._nj, 3
        out[:, :k] = raw[:, :k]
        out[:, k : k + nj] = np.rad2deg(raw[:, k + ng : k + ng + nj])
        rot = raw[:, k + ng + nj :]
        roll = np.arcsin(np.clip(-rot[:, 0], -1.0, 1.0))
        pitch = np.arctan2(rot[:, 1], rot[:, 2])
        yaw = np.arctan2(rot[:, 3], rot[:, 4])
        out[:, k + nj : k + nj + 3] = np.rad2deg(np.stack([roll, pitch, yaw], axis=1))
        out[:, k + nj + 3 : k + nj + 6] = np.rad2deg(raw[:, k : k + ng])
        if self.noise:
            out += self._std * self._z[a:b]
        self._ready = b

    @property
    def last(self) -> np.ndarray:
        """The latest sample (a view), shape (n_channels,)."""
        if self.n == 0:
            raise RuntimeError("no sample recorded yet")
        self._compute()
        return self._buf[self.n - 1]

    @property
    def values(self) -> np.ndarray:
        """The samples so far, float64 (n_samples, n_channels) (a copy)."""
        self._compute()
        return self._buf[: self.n].copy()

    @property
    def times(self) -> np.ndarray:
        """Time stamps of the samples (s), shape (n_samples,) (a copy)."""
        return self._t[: self.n].copy()
