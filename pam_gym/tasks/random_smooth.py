"""Random smooth joint motion: minimum-jerk segments through random via points in the safe joint box."""

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from pam_gym.tasks.base import PAPER_START_Q_RAD, SAFE_JOINT_BOX_DEG, RandomTask, check_hold, check_real, check_split
from pam_gym.tasks.trajectory import MIN_JERK_PEAK_RATE, Path, min_jerk

VIA_COUNTS = (3, 4)
"""Possible numbers of via points after the start (the last one is the end point), drawn uniformly."""
_BOX_RAD = np.radians(SAFE_JOINT_BOX_DEG)  # (joint, low/high)
_MAX_STEP_RAD = 0.5 * float(np.min(_BOX_RAD[:, 1] - _BOX_RAD[:, 0]))


@dataclass(frozen=True)
class MinJerkViaPath(Path):
    """Joint-space chain of rest-to-rest minimum-jerk segments of equal duration through via points.

    Attributes:
        q_via_rad: start and via points (theta1, theta2) [rad], N + 1 pairs for N segments.
        move_s: total duration [s]; each segment lasts move_s / N.
    """

    q_via_rad: tuple[tuple[float, float], ...]
    move_s: float

    def joint(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        via = np.asarray(self.q_via_rad)
        n_seg = len(via) - 1
        seg_s = self.move_s / n_seg
        k = np.minimum((t / seg_s).astype(int), n_seg - 1)
        s, ds = min_jerk(t / seg_s - k)
        delta = via[k + 1] - via[k]
        return via[k] + s[..., None] * delta, (ds / seg_s)[..., None] * delta


@dataclass(frozen=True)
class RandomSmoothTask(RandomTask):
    """Random smooth joint trajectory from the paper start configuration (0, 90) deg, then hold.

    Each trajectory passes through 3 or 4 via points, stopping briefly at each (rest-to-rest minimum-jerk
    segments of equal duration, so q is C2). A peak joint speed v is drawn uniformly from peak_speed_dps;
    every segment moves its dominant joint by exactly d = v move_s / (1.875 N) (N segments) and the other
    joint by a uniform amount in [-d, d], so the largest |qdot| of each segment is exactly v. A step
    component that would leave the safe joint box (theta1 in [-30, 35] deg, theta2 in [55, 125] deg) is
    reversed, which stays inside because d is at most half the box width (checked on construction).
    For comparison, the paper line peaks at about 13 and 42 deg/s for joints 1 and 2.

    Args:
        move_s: duration of the motion [s], > 0.
        hold_s: hold at the last via point after the motion [s], >= 0.
        split: "train" or "test" trajectory ids (see ``pam_gym.tasks``).
        peak_speed_dps: (low, high) range of the peak joint speed [deg/s], 0 < low <= high, with
            high * move_s <= 1.875 * 3 * 32.5 deg (half the box's narrowest width per segment).
    """

    name: ClassVar[str] = "random_smooth"
    move_s: float = 2.0
    hold_s: float = 0.0
    split: str = "train"
    peak_speed_dps: tuple[float, float] = (30.0, 60.0)

    def __post_init__(self):
        check_real("move_s", self.move_s, low=0.0)
        check_hold(self.hold_s)
        check_split(self.split)
        speeds = self.peak_speed_dps
        if not (isinstance(speeds, (tuple, list)) and len(speeds) == 2):
            raise ValueError(f"peak_speed_dps must be a (low, high) pair [deg/s], got {speeds!r}")
        object.__setattr__(self, "peak_speed_dps", tuple(speeds))  # lists (e.g. from YAML) -> hashable
        check_real("peak_speed_dps[1]", speeds[1], low=0.0)
        check_real("peak_speed_dps[0]", speeds[0], low=0.0, high=speeds[1])
        if self._step_rad(speeds[1], min(VIA_COUNTS)) > _MAX_STEP_RAD:
            limit = math.degrees(_MAX_STEP_RAD) * MIN_JERK_PEAK_RATE * min(VIA_COUNTS)
            raise ValueError(
                f"peak_speed_dps[1] * move_s = {speeds[1] * self.move_s:g} deg must be <= {limit:g} deg, "
                f"else a segment cannot stay in the safe joint box; lower peak_speed_dps or move_s"
            )

    @property
    def duration_s(self) -> float:
        return self.move_s + self.hold_s

    def _step_rad(self, speed_dps: float, n_seg: int) -> float:
        """Dominant-joint step [rad] of each of n_seg segments for peak speed speed_dps [deg/s]."""
        return math.radians(speed_dps) * self.move_s / (MIN_JERK_PEAK_RATE * n_seg)

    def _path(self, rng: np.random.Generator) -> MinJerkViaPath:
        n_seg = int(rng.choice(VIA_COUNTS))
        step_rad = self._step_rad(rng.uniform(*self.peak_speed_dps), n_seg)
        via = [np.asarray(PAPER_START_Q_RAD)]
        for _ in range(n_seg):
            step = rng.uniform(-step_rad, step_rad, size=2)
            step[rng.integers(2)] = step_rad * rng.choice((-1.0, 1.0))
            outside = (via[-1] + step < _BOX_RAD[:, 0]) | (via[-1] + step > _BOX_RAD[:, 1])
            via.append(via[-1] + np.where(outside, -step, step))
        return MinJerkViaPath(tuple((float(a), float(b)) for a, b in via), self.move_s)
