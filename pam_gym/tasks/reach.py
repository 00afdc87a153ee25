"""Point-to-point reaching: a minimum-jerk straight line from the paper start point to a random target."""

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from pam_gym.tasks.base import PAPER_START_XY_M, SAFE_DISK_RADIUS_M, RandomTask, check_hold, check_real, check_split
from pam_gym.tasks.trajectory import CartesianPath, min_jerk


@dataclass(frozen=True)
class MinJerkLinePath(CartesianPath):
    """Straight end-effector line start_xy_m -> target_xy_m [m] with the minimum-jerk profile in move_s [s]."""

    start_xy_m: tuple[float, float]
    target_xy_m: tuple[float, float]
    move_s: float

    def cartesian(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        start, delta = np.asarray(self.start_xy_m), np.subtract(self.target_xy_m, self.start_xy_m)
        s, ds = min_jerk(t / self.move_s)
        return start + s[..., None] * delta, (ds / self.move_s)[..., None] * delta


@dataclass(frozen=True)
class ReachTask(RandomTask):
    """Reach from the paper start point (0.52, 0.352) m to a random target, then hold.

    The target is uniform (by area) in the annulus min_distance_m <= |target - start| <= max_distance_m
    around the start point. That annulus lies in the disk of radius SAFE_DISK_RADIUS_M (0.145 m), whose
    inverse kinematics stays in the safe joint box theta1 in [-30, 35] deg, theta2 in [55, 125] deg; the
    disk is convex, so the whole straight line stays in the box too.

    Args:
        move_s: duration of the motion [s], > 0.
        hold_s: hold at the target after the motion [s], >= 0.
        split: "train" or "test" trajectory ids (see ``pam_gym.tasks``).
        min_distance_m, max_distance_m: target distance range [m], 0 < min <= max <= SAFE_DISK_RADIUS_M.
    """

    name: ClassVar[str] = "reach"
    move_s: float = 1.0
    hold_s: float = 0.0
    split: str = "train"
    min_distance_m: float = 0.03
    max_distance_m: float = 0.14

    def __post_init__(self):
        check_real("move_s", self.move_s, low=0.0)
        check_hold(self.hold_s)
        check_split(self.split)
        check_real("max_distance_m", self.max_distance_m, low=0.0, high=SAFE_DISK_RADIUS_M)
        check_real("min_distance_m", self.min_distance_m, low=0.0, high=self.max_distance_m)

    @property
    def duration_s(self) -> float:
        return self.move_s + self.hold_s

    def _path(self, rng: np.random.Generator) -> MinJerkLinePath:
        distance = math.sqrt(rng.uniform(self.min_distance_m**2, self.max_distance_m**2))
        angle = rng.uniform(0.0, 2.0 * math.pi)
        x0, y0 = PAPER_START_XY_M
        target = (x0 + distance * math.cos(angle), y0 + distance * math.sin(angle))
        return MinJerkLinePath(PAPER_START_XY_M, target, self.move_s)
