"""Minimum-jerk posture trajectories and servo modes.

An action is a whole-body target posture (paper Table II). Each joint moves
from where its reference is now to the target along a quintic minimum-jerk
profile (bell-shaped velocity); all joints share one duration, set by the
joint with the farthest to go so that no joint exceeds the peak velocity v̄:
for a rest-to-rest minimum-jerk move the peak velocity is 1.875 Δ/T, so
T = 1.875 max|Δ| / v̄. A new target in mid-motion starts from the current
reference position, velocity and acceleration (no jump in the servo reference).
The reference is tracked by MuJoCo position servos (PD, see ``situp.toml``).
"""

from __future__ import annotations

import mujoco
import numpy as np

#: Peak velocity / mean velocity of a rest-to-rest minimum-jerk move.
PEAK_FACTOR = 1.875


class MinJerk:
    """Quintic trajectories for n joints from (q0, v0, a0) to (qf, 0, 0) in time T.

    Args:
        q0, v0, a0: start position (rad), velocity (rad/s), acceleration (rad/s^2), shape (n,).
        qf: target position (rad), shape (n,).
        duration: T in s, > 0.
    """

    def __init__(self, q0: np.ndarray, v0: np.ndarray, a0: np.ndarray, qf: np.ndarray, duration: float):
        if not duration > 0:
            raise ValueError(f"duration must be > 0 s, got {duration}")
        q0, v0, a0, qf = (np.asarray(x, dtype=float) for x in (q0, v0, a0, qf))
        if not (q0.shape == v0.shape == a0.shape == qf.shape):
            raise ValueError(f"q0, v0, a0, qf must have one shape, got {q0.shape}, {v0.shape}, {a0.shape}, {qf.shape}")
        T = float(duration)
        d = qf - q0
        # Coefficients of q(s) = sum c_k t^k with q(T)=qf, q'(T)=q''(T)=0.
        c3 = (20 * d - 12 * v0 * T - 3 * a0 * T**2) / (2 * T**3)
        c4 = (-30 * d + 16 * v0 * T + 3 * a0 * T**2) / (2 * T**4)
        c5 = (12 * d - 6 * v0 * T - a0 * T**2) / (2 * T**5)
        self.coef = np.stack([q0, v0, a0 / 2.0, c3, c4, c5])  # (6, n)
        self.qf = qf
        self.duration = T

    def __call__(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position, velocity, acceleration at time ``t`` (s) since the start, each (n,)."""
        if t >= self.duration:
            z = np.zeros_like(self.qf)
            return self.qf.copy(), z, z.copy()
        t = max(t, 0.0)
        c = self.coef
        q = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))))
        v = c[1] + t * (2 * c[2] + t * (3 * c[3] + t * (4 * c[4] + t * 5 * c[5])))
        a = 2 * c[2] + t * (6 * c[3] + t * (12 * c[4] + t * 20 * c[5]))
        return q, v, a


    def sample(self, ts: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position, velocity, acceleration at the times ``ts`` (s, shape (k,)), each (k, n).

        One vectorised evaluation for a block of servo steps (cheaper than k calls).
        """
        t = np.clip(np.asarray(ts, dtype=float), 0.0, self.duration)[:, None]
        c = self.coef
        q = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))))
        v = c[1] + t * (2 * c[2] + t * (3 * c[3] + t * (4 * c[4] + t * 5 * c[5])))
        a = 2 * c[2] + t * (6 * c[3] + t * (12 * c[4] + t * 20 * c[5]))
        return q, v, a


def move_duration(delta: np.ndarray, max_velocity: float, min_duration: float) -> float:
    """Duration (s) of a synchronised minimum-jerk move of ``delta`` (rad) at peak ``max_velocity`` (rad/s)."""
    if not max_velocity > 0:
        raise ValueError(f"max_velocity must be > 0 rad/s, got {max_velocity}")
    return max(PEAK_FACTOR * float(np.max(np.abs(delta), initial=0.0)) / max_velocity, min_duration)


def set_servo(
    model: mujoco.MjModel, actuator: int | slice | np.ndarray, kp: float | np.ndarray, kv: float | np.ndarray
) -> None:
    """Set position-servo gains in place: tau = kp (ctrl - q) - kv dq (kp = kv = 0 frees the joint)."""
    model.actuator_gainprm[actuator, 0] = kp
    model.actuator_biasprm[actuator, 1] = -np.asarray(kp)
    model.actuator_biasprm[actuator, 2] = -np.asarray(kv)


def servo_gains(model: mujoco.MjModel) -> tuple[np.ndarray, np.ndarray]:
    """Current (kp, kv) of every actuator, each (nactuator,)."""
    return model.actuator_gainprm[:, 0].copy(), -model.actuator_biasprm[:, 2].copy()
