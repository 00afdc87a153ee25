"""Task interface, shared constants, the train/test id split and keyword validation."""

import math
from abc import ABC, abstractmethod
from numbers import Real
from typing import ClassVar

import numpy as np

from pam_gym.tasks.trajectory import Trajectory

PAPER_START_XY_M = (0.52, 0.352)
"""End-effector start point [m] (source: paper eq. 11 at t = 0)."""
PAPER_START_Q_RAD = (0.0, math.pi / 2)
"""Joint configuration (theta1, theta2) [rad] at PAPER_START_XY_M (paper eq. 12: (0, 90) deg)."""
SAFE_JOINT_BOX_DEG = ((-30.0, 35.0), (55.0, 125.0))
"""(low, high) [deg] for theta1 and theta2 that every desired trajectory stays inside (assumed: a
margin of 15 deg to the paper's joint limits theta1 in [-45, 50] deg, theta2 in [40, 140] deg)."""
SAFE_DISK_RADIUS_M = 0.145
"""Radius [m] of a disk around PAPER_START_XY_M whose inverse kinematics lies in SAFE_JOINT_BOX_DEG
(computed: the largest such disk has radius 0.1494 m, limited by theta2 >= 55 deg). A disk is convex,
so every straight segment or circle inside it is safe too."""

N_TEST_IDS = 1000
"""Trajectory ids in [0, N_TEST_IDS) are held out for testing; training ids are in [N_TEST_IDS, 2**31)."""
MAX_ID = 2**31
SPLITS = ("train", "test")


def in_safe_box(q: np.ndarray) -> np.ndarray:
    """Whether joint angles q [rad], shape (..., 2), lie in SAFE_JOINT_BOX_DEG; returns shape (...)."""
    deg = np.degrees(q)
    (lo1, hi1), (lo2, hi2) = SAFE_JOINT_BOX_DEG
    return (lo1 <= deg[..., 0]) & (deg[..., 0] <= hi1) & (lo2 <= deg[..., 1]) & (deg[..., 1] <= hi2)


def check_real(name: str, value, *, low: float = -math.inf, allow_low: bool = False, high: float = math.inf):
    """Raise ValueError naming ``name`` unless ``value`` is a finite real number with low < value <= high
    (low <= value if ``allow_low``)."""
    ok = isinstance(value, Real) and not isinstance(value, bool) and math.isfinite(value) and value <= high
    ok = ok and (value >= low if allow_low else value > low)
    if not ok:
        lower = f"{low:g} <=" if allow_low else f"{low:g} <"
        upper = f" <= {high:g}" if high < math.inf else ""
        raise ValueError(f"{name} must be a finite real number with {lower} {name}{upper}, got {value!r}")


def check_hold(hold_s) -> None:
    check_real("hold_s", hold_s, low=0.0, allow_low=True)


def check_split(split) -> None:
    if split not in SPLITS:
        raise ValueError(f"split must be one of {SPLITS}, got {split!r}")


def draw_trajectory_id(rng: np.random.Generator, split: str) -> int:
    """One trajectory id from ``rng``: uniform in [N_TEST_IDS, MAX_ID) for "train", [0, N_TEST_IDS) for "test"."""
    low, high = (N_TEST_IDS, MAX_ID) if split == "train" else (0, N_TEST_IDS)
    return int(rng.integers(low, high))


class Task(ABC):
    """A family of desired trajectories of fixed duration.

    Attributes:
        name: key of the task in ``pam_gym.tasks.TASKS``.
        duration_s: every sampled trajectory's duration, motion + hold [s].
    """

    name: ClassVar[str]

    @property
    @abstractmethod
    def duration_s(self) -> float:
        """Motion + hold [s], the same for every trajectory of this task."""

    @abstractmethod
    def sample(self, rng: np.random.Generator) -> Trajectory:
        """One episode's trajectory; all randomness comes from ``rng`` (deterministic tasks ignore it)."""


class RandomTask(Task):
    """A task whose trajectories are generated from an integer id, split into train and test ids.

    Subclasses are dataclasses with a ``split`` field ("train" or "test") and implement ``from_id``.
    """

    split: str

    def sample(self, rng: np.random.Generator) -> Trajectory:
        """Draw an id of this task's split from ``rng`` and build its trajectory (see ``from_id``)."""
        return self.from_id(draw_trajectory_id(rng, self.split))

    def from_id(self, trajectory_id: int) -> Trajectory:
        """The trajectory generated from ``np.random.default_rng(trajectory_id)``, for any id in [0, MAX_ID);
        e.g. ``[task.from_id(i) for i in range(N_TEST_IDS)]`` is the whole held-out set."""
        if isinstance(trajectory_id, bool) or not isinstance(trajectory_id, (int, np.integer)):
            raise ValueError(f"trajectory_id must be an int, got {trajectory_id!r}")
        if not 0 <= trajectory_id < MAX_ID:
            raise ValueError(f"trajectory_id must be in [0, {MAX_ID}), got {trajectory_id}")
        trajectory_id = int(trajectory_id)
        return Trajectory(self.duration_s, self._path(np.random.default_rng(trajectory_id)), trajectory_id)

    @abstractmethod
    def _path(self, rng: np.random.Generator):
        """The motion ``Path`` drawn from ``rng`` (a generator seeded with the trajectory id)."""
