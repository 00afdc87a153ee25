"""End-effector circle through the paper start point, one revolution with a minimum-jerk phase."""

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from pam_gym.tasks.base import PAPER_START_XY_M, SAFE_DISK_RADIUS_M, Task, check_hold, check_real
from pam_gym.tasks.trajectory import CartesianPath, Trajectory, min_jerk


@dataclass(frozen=True)
class CirclePath(CartesianPath):
    """One revolution around center_xy_m [m] of radius radius_m [m] in move_s [s], starting at angle 0
    (the rightmost point) with phase 2 pi s(t / move_s), s the minimum-jerk profile; counter-clockwise
    unless ``clockwise``."""

    center_xy_m: tuple[float, float]
    radius_m: float
    move_s: float
    clockwise: bool

    def cartesian(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        s, ds = min_jerk(t / self.move_s)
        sign = -1.0 if self.clockwise else 1.0
        phase, phase_rate = sign * 2.0 * math.pi * s, sign * 2.0 * math.pi * ds / self.move_s
        cos, sin = np.cos(phase), np.sin(phase)
        xy = np.asarray(self.center_xy_m) + self.radius_m * np.stack([cos, sin], axis=-1)
        xy_dot = (self.radius_m * phase_rate)[..., None] * np.stack([-sin, cos], axis=-1)
        return xy, xy_dot


@dataclass(frozen=True)
class CircleTask(Task):
    """Trace a circle that starts and ends at the paper start point (0.52, 0.352) m, then hold.

    The circle's center is radius_m to the left of the start point, (0.52 - radius_m, 0.352) m. It lies
    in the disk of radius 2 radius_m <= SAFE_DISK_RADIUS_M around the start point, so its inverse
    kinematics stays in the safe joint box theta1 in [-30, 35] deg, theta2 in [55, 125] deg.
    Deterministic: the direction is the ``clockwise`` kwarg, ``sample`` ignores its rng and the
    trajectory id is None.

    Args:
        radius_m: circle radius [m], 0 < radius_m <= SAFE_DISK_RADIUS_M / 2.
        move_s: duration of the revolution [s], > 0.
        hold_s: hold at the start/end point after the revolution [s], >= 0.
        clockwise: direction of travel (default counter-clockwise: upwards first).
    """

    name: ClassVar[str] = "circle"
    radius_m: float = 0.04
    move_s: float = 2.0
    hold_s: float = 0.0
    clockwise: bool = False

    def __post_init__(self):
        check_real("radius_m", self.radius_m, low=0.0, high=SAFE_DISK_RADIUS_M / 2)
        check_real("move_s", self.move_s, low=0.0)
        check_hold(self.hold_s)
        if not isinstance(self.clockwise, bool):
            raise ValueError(f"clockwise must be a bool, got {self.clockwise!r}")

    @property
    def duration_s(self) -> float:
        return self.move_s + self.hold_s

    def sample(self, rng: np.random.Generator) -> Trajectory:
        x0, y0 = PAPER_START_XY_M
        path = CirclePath((x0 - self.radius_m, y0), self.radius_m, self.move_s, self.clockwise)
        return Trajectory(self.duration_s, path)
