"""Desired trajectories for the arm.

Every task yields a ``Trajectory``: a motion that starts at the paper start configuration
q = (0, 90) deg, i.e. end-effector (0.52, 0.352) m, and starts and ends at rest, then holds its end
point for ``hold_s`` seconds. ``Trajectory.joint(t)`` gives q_d [rad] and qdot_d [rad/s] for a vector
of times, ``Trajectory.cartesian(t)`` the end-effector position [m]. All trajectories stay in the safe
joint box theta1 in [-30, 35] deg, theta2 in [55, 125] deg (joint limits: [-45, 50] and [40, 140] deg).

Tasks (``make_task(name, **kwargs)``; every task takes ``hold_s``, default 0):

- "paper_line": paper eq. 11 + eq. 12, 1 s line from (0.52, 0.352) to (0.32, 0.352) m. Deterministic.
- "reach": minimum-jerk straight line to a random target near the start point. Random.
- "circle": one revolution of a 0.04 m circle through the start point, minimum-jerk phase. Deterministic.
- "random_smooth": minimum-jerk joint segments through 3-4 random via points. Random.

Train/test split of random tasks: each random task has a kwarg ``split`` ("train" or "test").
``task.sample(rng)`` draws an integer trajectory id from ``rng`` -- uniform in [1000, 2**31) for
"train", in [0, 1000) for "test" -- and builds the trajectory from ``np.random.default_rng(id)``
(``task.from_id(id)``). The 1000 held-out test trajectories are therefore never seen in training, and
``[task.from_id(i) for i in range(1000)]`` is the complete test set. The id is ``Trajectory.trajectory_id``
(None for deterministic tasks). Nothing uses the global ``np.random`` state.
"""

from pam_gym.tasks.base import (
    MAX_ID,
    N_TEST_IDS,
    PAPER_START_Q_RAD,
    PAPER_START_XY_M,
    SAFE_DISK_RADIUS_M,
    SAFE_JOINT_BOX_DEG,
    RandomTask,
    Task,
    in_safe_box,
)
from pam_gym.tasks.circle import CircleTask
from pam_gym.tasks.paper_line import PaperLineTask
from pam_gym.tasks.random_smooth import RandomSmoothTask
from pam_gym.tasks.reach import ReachTask
from pam_gym.tasks.registry import TASKS, make_task
from pam_gym.tasks.trajectory import Trajectory

__all__ = [
    "MAX_ID",
    "N_TEST_IDS",
    "PAPER_START_Q_RAD",
    "PAPER_START_XY_M",
    "SAFE_DISK_RADIUS_M",
    "SAFE_JOINT_BOX_DEG",
    "TASKS",
    "CircleTask",
    "PaperLineTask",
    "RandomSmoothTask",
    "RandomTask",
    "ReachTask",
    "Task",
    "Trajectory",
    "in_safe_box",
    "make_task",
]
