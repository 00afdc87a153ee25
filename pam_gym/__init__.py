"""pam-gym: a Gymnasium environment of a 2-DOF arm driven by four pneumatic artificial muscles.

Importing the package registers the environments (idempotently):

- ``PamArm-v0``: the paper's task, a 1 s straight line of the end effector (100 steps at 100 Hz).
- ``PamArmReach-v0``: minimum-jerk point-to-point reaching (1 s, 100 steps).
- ``PamArmCircle-v0``: one revolution of a 4 cm circle (2 s, 200 steps).
- ``PamArmRandom-v0``: random smooth joint trajectories (2 s, 200 steps).

Every variant takes the keyword arguments of :class:`pam_gym.envs.PamArmEnv`, ``control="valves"`` (the
default) or ``control="pressure"`` among them; ``PamArmPressure-v0``, ``PamArmReachPressure-v0``,
``PamArmCirclePressure-v0`` and ``PamArmRandomPressure-v0`` are the same variants in pressure mode, for
clients that take only an id. ``gym.make_vec(id, num_envs=N)`` returns the native batched
:class:`pam_gym.envs.vector.PamArmVectorEnv`.
"""

import gymnasium as gym

__version__ = "0.4.1"

#: Registered ids -> (task, episode length in control steps at the default 100 Hz). The env truncates
#: itself at the end of its task, at any control_hz; ``env.spec.max_episode_steps`` reports it.
VARIANTS = {
    "PamArm-v0": ("paper_line", 100),
    "PamArmReach-v0": ("reach", 100),
    "PamArmCircle-v0": ("circle", 200),
    "PamArmRandom-v0": ("random_smooth", 200),
}


#: Pressure-mode ids -> the variant they are in pressure mode ("<variant>Pressure-v0"), for clients
#: that take only an env id (CLIs, CleanRL's --env-id, leaderboards).
PRESSURE_VARIANTS = {env_id.removesuffix("-v0") + "Pressure-v0": env_id for env_id in VARIANTS}


def register_envs() -> None:
    """Register every variant, and its pressure-mode id, with Gymnasium unless registered already.

    No ``max_episode_steps`` is registered: the env truncates itself at its task's end, so other task
    or rate kwargs need no matching TimeLimit; ``gym.make(..., max_episode_steps=K)`` still adds a
    shorter one.
    """
    ids = [(env_id, {"task": task}) for env_id, (task, _) in VARIANTS.items()]
    ids += [(p, {"task": VARIANTS[v][0], "control": "pressure"}) for p, v in PRESSURE_VARIANTS.items()]
    for env_id, kwargs in ids:
        if env_id not in gym.registry:
            gym.register(
                id=env_id,
                entry_point="pam_gym.envs.pam_arm:PamArmEnv",
                vector_entry_point="pam_gym.envs.vector:PamArmVectorEnv",
                kwargs=kwargs,
            )


register_envs()
