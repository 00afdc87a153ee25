"""Desired trajectories: a motion ``Path`` followed by a hold at its end point.

A ``Path`` is an immutable, hashable description of one motion (a few floats), evaluated analytically,
so a ``Trajectory`` is cheap to build, to pickle, and to evaluate on a whole control grid at once.
"""

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from pam_gym.sim.kinematics import L1_M, L2_M, forward, inverse, joint_rates

MIN_JERK_PEAK_RATE = 1.875
"""max over tau of ds/dtau for the minimum-jerk profile s(tau), reached at tau = 0.5."""


def min_jerk(tau: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Minimum-jerk profile s = 10 tau^3 - 15 tau^4 + 6 tau^5 and its derivative ds/dtau.

    Args:
        tau: normalised time in [0, 1], any shape.

    Returns:
        (s, ds/dtau), same shape as ``tau``; s goes 0 -> 1 with zero rate and acceleration at both ends.
    """
    tau2 = tau * tau
    s = tau2 * tau * (10.0 - 15.0 * tau + 6.0 * tau2)
    ds = 30.0 * tau2 * (1.0 - 2.0 * tau + tau2)
    return s, ds


class Path(ABC):
    """One motion of duration ``move_s`` [s] that starts and ends at rest."""

    move_s: float

    @abstractmethod
    def joint(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Desired joint angles [rad] and rates [rad/s], each shape (K, 2), for t (K,) in [0, move_s]."""


class CartesianPath(Path):
    """A path given in end-effector space and mapped to joints by paper eq. 12 (paper link lengths)."""

    @abstractmethod
    def cartesian(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """End-effector position [m] and velocity [m/s], each shape (K, 2), for t (K,) in [0, move_s]."""

    def joint(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        xy, xy_dot = self.cartesian(t)
        q = inverse(xy, L1_M, L2_M)
        return q, joint_rates(q, xy_dot, L1_M, L2_M)


@dataclass(frozen=True)
class Trajectory:
    """One episode's desired path: ``path`` for ``path.move_s`` seconds, then a hold at its end point.

    Attributes:
        duration_s: motion + hold [s].
        path: the motion.
        trajectory_id: id the trajectory was generated from (random tasks, see ``pam_gym.tasks``), or
            None for deterministic tasks.
    """

    duration_s: float
    path: Path
    trajectory_id: int | None = None

    def __post_init__(self):
        if not self.duration_s >= self.path.move_s:
            raise ValueError(f"duration_s={self.duration_s!r} is shorter than the motion ({self.path.move_s!r} s)")

    @property
    def move_s(self) -> float:
        """Duration of the motion [s]; the hold starts here."""
        return self.path.move_s

    def joint(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Desired joint angles and rates.

        Args:
            t: times [s], shape (K,). Times before 0 give the start point at rest, times after the motion
                (including beyond ``duration_s``) the end point at rest.

        Returns:
            q_d [rad] and qdot_d [rad/s], each shape (K, 2), columns (theta1, theta2).
        """
        t = np.asarray(t, dtype=float)
        if not np.all(np.isfinite(t)):
            raise ValueError("t must be finite")
        q, qdot = self.path.joint(np.clip(t, 0.0, self.path.move_s))
        moving = (t > 0.0) & (t < self.path.move_s)
        return q, np.where(moving[..., None], qdot, 0.0)

    def cartesian(self, t: np.ndarray) -> np.ndarray:
        """Desired end-effector position [m], shape (K, 2), the forward kinematics (paper link lengths)
        of ``joint(t)``."""
        return forward(self.joint(t)[0], L1_M, L2_M)
