"""The paper's task (section 5, eq. 11): a straight line from (0.52, 0.352) m to (0.32, 0.352) m in 1 s."""

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from pam_gym.tasks.base import Task, check_hold
from pam_gym.tasks.trajectory import CartesianPath, Trajectory


@dataclass(frozen=True)
class PaperLinePath(CartesianPath):
    """Paper eq. 11: x = 0.52 - 0.6 t^2 + 0.4 t^3 [m], y = 0.352 m, 0 <= t <= 1 s (cubic, rest to rest)."""

    move_s: ClassVar[float] = 1.0

    def cartesian(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        x = 0.52 - 0.6 * t**2 + 0.4 * t**3
        x_dot = -1.2 * t + 1.2 * t**2
        xy = np.stack([x, np.full_like(x, 0.352)], axis=-1)
        xy_dot = np.stack([x_dot, np.zeros_like(x_dot)], axis=-1)
        return xy, xy_dot


@dataclass(frozen=True)
class PaperLineTask(Task):
    """Paper eq. 11 mapped to joints by eq. 12: (0, 90) deg at t = 0 to about (6.6, 117.3) deg at t = 1 s.

    Deterministic: ``sample`` ignores its rng and the trajectory id is None.

    Args:
        hold_s: hold at the end point after the 1 s motion [s], >= 0.
    """

    name: ClassVar[str] = "paper_line"
    hold_s: float = 0.0

    def __post_init__(self):
        check_hold(self.hold_s)

    @property
    def duration_s(self) -> float:
        return PaperLinePath.move_s + self.hold_s

    def sample(self, rng: np.random.Generator) -> Trajectory:
        return Trajectory(self.duration_s, PaperLinePath())
