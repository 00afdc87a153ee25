"""Desired trajectories: API, paper line, safety, smoothness, holds, determinism and the train/test split."""

import pickle

import numpy as np
import pytest

from pam_gym.sim.kinematics import L1_M, L2_M, forward, inverse
from pam_gym.tasks import (
    N_TEST_IDS,
    PAPER_START_Q_RAD,
    PAPER_START_XY_M,
    SAFE_DISK_RADIUS_M,
    TASKS,
    RandomTask,
    Trajectory,
    in_safe_box,
    make_task,
)

RANDOM_TASKS = [name for name, cls in TASKS.items() if issubclass(cls, RandomTask)]
HOLD_S = 0.3
N_SEEDS = 20


def trajectories(name, **kwargs):
    """Trajectories of task ``name`` for N_SEEDS seeds (one for a deterministic task)."""
    task = make_task(name, hold_s=HOLD_S, **kwargs)
    seeds = range(N_SEEDS) if name in RANDOM_TASKS else [0]
    return task, [task.sample(np.random.default_rng(seed)) for seed in seeds]


def test_registry_names():
    assert set(TASKS) == {"paper_line", "reach", "circle", "random_smooth"}
    assert set(RANDOM_TASKS) == {"reach", "random_smooth"}
    assert all(cls.name == name for name, cls in TASKS.items())


def test_paper_line_matches_eq11_and_eq12():
    traj = make_task("paper_line").sample(np.random.default_rng(0))
    assert traj.duration_s == 1.0 and traj.trajectory_id is None
    q, _ = traj.joint(np.array([0.0, 1.0]))
    np.testing.assert_allclose(np.degrees(q[0]), [0.0, 90.0], atol=1e-9)
    np.testing.assert_allclose(np.degrees(q[1]), [6.6, 117.3], atol=0.05)
    t = np.linspace(0.0, 1.0, 11)
    expected = np.stack([0.52 - 0.6 * t**2 + 0.4 * t**3, np.full_like(t, 0.352)], axis=-1)
    np.testing.assert_allclose(traj.cartesian(t), expected, atol=1e-12)


@pytest.mark.parametrize("name", sorted(TASKS))
def test_trajectory_shape_start_safety_and_smoothness(name):
    task, trajs = trajectories(name)
    t = np.linspace(0.0, task.duration_s, 1501)
    for traj in trajs:
        assert isinstance(traj, Trajectory) and traj.duration_s == task.duration_s
        q, qdot = traj.joint(t)
        assert q.shape == qdot.shape == (t.size, 2)
        np.testing.assert_allclose(q[0], PAPER_START_Q_RAD, atol=1e-12)
        np.testing.assert_allclose(traj.cartesian(t[:1])[0], PAPER_START_XY_M, atol=1e-12)
        assert in_safe_box(q).all()
        np.testing.assert_allclose(qdot[[0, -1]], 0.0, atol=1e-12)  # starts and ends at rest
        # C1: qdot_d is the derivative of q_d (central differences; q_d is C1 across the hold boundary too)
        dt = 1e-6
        t_mid = t[1:-1]
        numeric = (traj.joint(t_mid + dt)[0] - traj.joint(t_mid - dt)[0]) / (2 * dt)
        np.testing.assert_allclose(traj.joint(t_mid)[1], numeric, atol=1e-6)
        assert np.abs(np.diff(qdot, axis=0)).max() < 0.05  # no jumps in qdot on a 1 ms-ish grid


@pytest.mark.parametrize("name", sorted(TASKS))
def test_hold_phase_holds_end_point(name):
    task, trajs = trajectories(name)
    for traj in trajs:
        assert traj.duration_s == pytest.approx(traj.move_s + HOLD_S)
        t_hold = np.linspace(traj.move_s, task.duration_s + 1.0, 50)  # also beyond the duration
        q, qdot = traj.joint(t_hold)
        np.testing.assert_array_equal(q, np.broadcast_to(q[0], q.shape))
        np.testing.assert_array_equal(qdot, 0.0)
        q_before, qdot_before = traj.joint(np.array([-1.0]))
        np.testing.assert_allclose(q_before[0], PAPER_START_Q_RAD, atol=1e-12)
        np.testing.assert_array_equal(qdot_before, 0.0)


def test_circle_geometry():
    traj = make_task("circle", radius_m=0.05, clockwise=True).sample(np.random.default_rng(0))
    xy = traj.cartesian(np.linspace(0.0, traj.duration_s, 401))
    center = np.array([PAPER_START_XY_M[0] - 0.05, PAPER_START_XY_M[1]])
    np.testing.assert_allclose(np.linalg.norm(xy - center, axis=-1), 0.05, atol=1e-12)
    assert xy[10, 1] < PAPER_START_XY_M[1]  # clockwise from the rightmost point: downwards first


def test_reach_is_a_straight_line_to_a_target_in_range():
    task = make_task("reach", min_distance_m=0.05, max_distance_m=0.1)
    for seed in range(N_SEEDS):
        traj = task.sample(np.random.default_rng(seed))
        xy = traj.cartesian(np.linspace(0.0, traj.duration_s, 101))
        offset = xy - np.asarray(PAPER_START_XY_M)
        distance = np.linalg.norm(offset[-1])
        assert 0.05 - 1e-12 <= distance <= 0.1 + 1e-12
        cross = offset[:, 0] * offset[-1, 1] - offset[:, 1] * offset[-1, 0]
        np.testing.assert_allclose(cross / distance, 0.0, atol=1e-12)  # every point on the start-target line


def test_random_smooth_peak_speeds_comparable_to_paper():
    task = make_task("random_smooth")
    t = np.linspace(0.0, task.duration_s, 2001)
    peaks = [np.degrees(np.abs(task.from_id(i).joint(t)[1]).max()) for i in range(50)]
    assert 30.0 - 0.1 <= min(peaks) and max(peaks) <= 60.0 + 0.1
    via_counts = {len(task.from_id(i).path.q_via_rad) - 1 for i in range(50)}
    assert via_counts == {3, 4}


def test_safe_disk_radius_is_safe():
    angle = np.linspace(0.0, 2 * np.pi, 20001)
    circle = np.asarray(PAPER_START_XY_M) + SAFE_DISK_RADIUS_M * np.stack([np.cos(angle), np.sin(angle)], -1)
    assert in_safe_box(inverse(circle, L1_M, L2_M)).all()
    np.testing.assert_allclose(forward(np.asarray(PAPER_START_Q_RAD), L1_M, L2_M), PAPER_START_XY_M, atol=1e-15)


@pytest.mark.parametrize("name", sorted(TASKS))
def test_same_seed_same_trajectory(name):
    task = make_task(name)
    t = np.linspace(0.0, task.duration_s, 301)
    a, b = (task.sample(np.random.default_rng(7)) for _ in range(2))
    assert a == b and hash(a) == hash(b)
    np.testing.assert_array_equal(a.joint(t)[0], b.joint(t)[0])
    assert pickle.loads(pickle.dumps(a)) == a


@pytest.mark.parametrize("name", RANDOM_TASKS)
def test_different_seeds_different_trajectories(name):
    task = make_task(name)
    t = np.linspace(0.0, task.duration_s, 301)
    ends = {tuple(task.sample(np.random.default_rng(seed)).joint(t)[0][-1]) for seed in range(N_SEEDS)}
    assert len(ends) == N_SEEDS


@pytest.mark.parametrize("name", RANDOM_TASKS)
def test_train_and_test_ids_are_disjoint(name):
    rng = np.random.default_rng(0)
    train = {make_task(name, split="train").sample(rng).trajectory_id for _ in range(300)}
    test = {make_task(name, split="test").sample(rng).trajectory_id for _ in range(300)}
    assert min(train) >= N_TEST_IDS and max(test) < N_TEST_IDS
    assert len(test) > 200  # draws cover the held-out set rather than a few ids
    task = make_task(name)
    assert task.from_id(5) == make_task(name, split="test").from_id(5)  # the id alone defines the trajectory


def test_no_global_random_state_used():
    state = np.random.get_state()[1].copy()
    for name in TASKS:
        make_task(name).sample(np.random.default_rng(1))
    np.testing.assert_array_equal(np.random.get_state()[1], state)


@pytest.mark.parametrize(
    ("name", "kwargs", "match"),
    [
        ("nope", {}, "valid tasks: .*paper_line"),
        ("paper_line", {"move_s": 2.0}, r"unknown kwarg.*'move_s'.*valid kwargs: \['hold_s'\]"),
        ("paper_line", {"hold_s": -0.1}, "hold_s"),
        ("reach", {"move_s": 0.0}, "move_s"),
        ("reach", {"hold_s": float("nan")}, "hold_s"),
        ("reach", {"split": "val"}, "split"),
        ("reach", {"max_distance_m": 0.2}, "max_distance_m"),
        ("reach", {"min_distance_m": 0.1, "max_distance_m": 0.05}, "min_distance_m"),
        ("circle", {"radius_m": 0.0}, "radius_m"),
        ("circle", {"radius_m": 0.1}, "radius_m"),
        ("circle", {"move_s": "2"}, "move_s"),
        ("circle", {"clockwise": 1}, "clockwise"),
        ("random_smooth", {"peak_speed_dps": (60.0, 30.0)}, r"peak_speed_dps\[0\]"),
        ("random_smooth", {"peak_speed_dps": 45.0}, "peak_speed_dps"),
        ("random_smooth", {"move_s": 4.0}, "peak_speed_dps"),
        ("random_smooth", {"split": None}, "split"),
    ],
)
def test_invalid_kwargs_raise(name, kwargs, match):
    with pytest.raises(ValueError, match=match):
        make_task(name, **kwargs)


def test_from_id_validates_id():
    task = make_task("reach")
    for bad in (-1, 2**31, 1.5, True):
        with pytest.raises(ValueError, match="trajectory_id"):
            task.from_id(bad)


def test_list_kwarg_is_stored_hashable():
    task = make_task("random_smooth", peak_speed_dps=[20, 40])
    assert task.peak_speed_dps == (20, 40) and hash(task) == hash(make_task("random_smooth", peak_speed_dps=(20, 40)))
