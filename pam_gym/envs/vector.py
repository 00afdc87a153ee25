"""PamArmVectorEnv: N arms stepped in one kernel call, a native Gymnasium 1.x VectorEnv.

Sub-env i is seeded with ``seed + i`` (Gymnasium's convention for vector envs) and draws its episodes
from its own generator exactly as a single :class:`PamArmEnv` does, so sub-env i reproduces, bit for bit,
``PamArmEnv`` reset with ``seed + i`` and given the same actions. Episodes end by truncation after the
task's episode length at ``control_hz`` (or an earlier ``max_episode_steps``). Sub-envs
autoreset in one of Gymnasium's modes (``autoreset_mode``):

- "next_step" (default, Gymnasium's): the step after an episode's last step returns the first
  observation of the new episode, with reward 0 and terminated = truncated = False, and ignores that
  step's action for the sub-env.
- "same_step": the last step of an episode already returns the new episode's first observation; the
  last observation is in ``infos["final_obs"]`` (object array, set where ``infos["_final_obs"]``) and
  the last step's infos in ``infos["final_info"]`` (mask ``infos["_final_info"]``).
  This is the convention of Stable-Baselines3 (see ``baselines.sb3_vec_env``).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from pam_gym.envs.actions import action_space_for, validate_actions
from pam_gym.envs.config import EnvConfig
from pam_gym.envs.core import PamArmCore
from pam_gym.envs.pam_arm import observation_space_for


class PamArmVectorEnv(VectorEnv):
    """``num_envs`` PamArm envs in one batch; takes every keyword argument of :class:`PamArmEnv`.

    Args:
        num_envs: number of sub-envs N.
        max_episode_steps: truncation length; None (what gym.make_vec passes) is the task's episode length
            at ``control_hz``, a shorter one truncates earlier, a longer one is refused.
        parallel: force the parallel (True) or serial (False) kernel; None picks by N.
        **kwargs: as for PamArmEnv (``render_mode`` is not supported here).

    Observations are float32 (N, obs_dim); actions (N, 8) valve bits or (N, 2) pressure deltas.
    ``infos`` holds per-sub-env arrays: ``joint_error`` (N, 2) rad, ``ee_error`` (N,) m, ``pressures``
    (N, 4) Pa, ``air_used`` and ``air_stored`` (N,) NL, ``valve_switches`` (N,), ``contact`` (N, 2),
    ``time_s`` (N,), ``desired_angles`` and ``angles`` (N, 2) rad, and ``rewards`` a dict of (N,) raw terms: the single
    env's info entries with a leading N, each paired with Gymnasium's ``_key`` mask exactly as
    SyncVectorEnv builds them (tests/test_vector_env.py compares the two key for key).
    """

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(
        self,
        num_envs: int = 1,
        max_episode_steps: int | None = None,
        parallel: bool | None = None,
        autoreset_mode: str | AutoresetMode = "next_step",
        **kwargs: Any,
    ) -> None:
        if not (isinstance(num_envs, int) and num_envs >= 1):
            raise ValueError(f"num_envs must be an int >= 1, got {num_envs!r}")
        modes = {"next_step": AutoresetMode.NEXT_STEP, "same_step": AutoresetMode.SAME_STEP}
        modes.update({m: m for m in list(modes.values())})  # Gymnasium's enum members
        modes.update({m.value: m for m in list(modes.values())})  # and their values, "NextStep", "SameStep"
        if autoreset_mode not in modes:
            raise ValueError(
                f"autoreset_mode must be one of {[k for k in modes if isinstance(k, str)]} or the "
                f"AutoresetMode members NEXT_STEP, SAME_STEP, got {autoreset_mode!r}"
            )
        self.autoreset_mode = modes[autoreset_mode]  # as SyncVectorEnv has it
        self.metadata = {**self.metadata, "autoreset_mode": self.autoreset_mode}
        if kwargs.get("render_mode") is not None:
            raise ValueError("PamArmVectorEnv does not render; use PamArmEnv with render_mode")
        self.config = EnvConfig.from_kwargs("PamArmVectorEnv.__init__", **kwargs)
        self.num_envs = num_envs
        self._core = PamArmCore(self.config, num_envs, parallel=parallel)
        self.max_episode_steps = self._core.episode_steps
        if max_episode_steps is not None:
            if not (isinstance(max_episode_steps, int) and 1 <= max_episode_steps <= self.max_episode_steps):
                raise ValueError(
                    f"max_episode_steps must be an int in [1, {self.max_episode_steps}], the episode of task "
                    f"{self.config.task!r} at {self.config.control_hz} Hz, got {max_episode_steps!r}"
                )
            self.max_episode_steps = max_episode_steps
        self.single_action_space = action_space_for(self.config.control)
        self.single_observation_space = observation_space_for(len(self.config.lookahead_steps))
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self._rngs: list[np.random.Generator] = [seeding.np_random()[0] for _ in range(num_envs)]
        self._elapsed = np.zeros(num_envs, dtype=np.int64)
        self._autoreset = np.zeros(num_envs, dtype=np.bool_)
        self._needs_reset = True
        self._false = np.zeros(num_envs, dtype=np.bool_)

    def reset(self, *, seed: int | list[int | None] | None = None, options: dict | None = None):
        """Reset every sub-env; ``seed`` is an int (sub-env i gets seed + i), a list of N seeds, or None."""
        for i, s in enumerate(self._seed_list(seed)):
            if s is not None:
                self._rngs[i] = seeding.np_random(s)[0]
        self._reset_arms(np.arange(self.num_envs))
        self._core.observe()
        self._elapsed[:] = 0
        self._autoreset[:] = False
        self._needs_reset = False
        return self._core.obs.copy(), self.current_infos()

    def _reset_arms(self, arms: np.ndarray) -> None:
        """New episodes on the sub-envs ``arms`` (indices), each from its own generator."""
        self._core.reset_arms(arms, [self._rngs[i] for i in arms])

    def _seed_list(self, seed) -> list[int | None]:
        if seed is None:
            return [None] * self.num_envs
        if isinstance(seed, (int, np.integer)):
            return [int(seed) + i for i in range(self.num_envs)]
        seeds = list(seed)
        if len(seeds) != self.num_envs:
            raise ValueError(f"seed must be an int, None or a list of {self.num_envs} seeds, got {len(seeds)}")
        return seeds

    def step(self, actions):
        if self._needs_reset:
            raise RuntimeError("PamArmVectorEnv.step() called before reset()")
        core = self._core
        a = validate_actions(actions, self.config.control, self.num_envs)
        done = self._autoreset
        if done.any():
            # Autoreset (NEXT_STEP): these sub-envs start a new episode and are not stepped.
            self._reset_arms(np.flatnonzero(done))
            a[done] = 0.0
            core.batch.active[:] = ~done
            core.step(a)
            core.batch.active[:] = True
        else:
            core.step(a)
        rewards = np.where(done, 0.0, core.reward)
        self._elapsed = np.where(done, 0, self._elapsed + 1)
        truncated = self._elapsed >= self.max_episode_steps
        if self.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP:
            self._autoreset = truncated.copy()
            return core.obs.copy(), rewards, self._false.copy(), truncated, self.current_infos()
        if not truncated.any():
            return core.obs.copy(), rewards, self._false.copy(), truncated, self.current_infos()
        final_infos = self.current_infos(present=truncated)
        final_obs = np.full(self.num_envs, None, dtype=object)
        ended = np.flatnonzero(truncated)
        for i in ended:
            final_obs[i] = core.obs[i].copy()
        self._reset_arms(ended)
        self._elapsed[truncated] = 0
        core.observe()  # first observations of the new episodes; the others are unchanged
        infos = self.current_infos()
        infos["final_obs"], infos["_final_obs"] = final_obs, truncated.copy()
        infos["final_info"], infos["_final_info"] = final_infos, truncated.copy()
        return core.obs.copy(), rewards, self._false.copy(), truncated, infos

    def buffer_nbytes(self) -> int:
        """Bytes of every numpy array the env holds (state, parameters, desired paths, noise, delay
        line, outputs), each array counted once: the memory that grows with num_envs."""
        seen: set[int] = set()
        total = 0

        def visit(value) -> None:
            nonlocal total
            if isinstance(value, np.ndarray):
                if id(value) not in seen:
                    seen.add(id(value))
                    total += value.nbytes
            elif isinstance(value, (list, tuple)):
                for v in value:
                    visit(v)
            elif isinstance(value, dict):
                for v in value.values():
                    visit(v)

        for obj in (self, self._core, self._core.batch):
            for value in vars(obj).values():
                visit(value)
        return total

    def current_infos(self, present: np.ndarray | None = None) -> dict:
        """Per-sub-env diagnostics as arrays with leading N (the infos of reset and step), each key
        paired with Gymnasium's ``_key`` mask as SyncVectorEnv builds them. ``present`` (N,) bool marks
        the sub-envs that have the info (default: all); the others' rows are zero, as in SyncVectorEnv."""
        mask = np.ones(self.num_envs, dtype=np.bool_) if present is None else present
        return _with_masks(self._core.infos(slice(None)), mask)


def _with_masks(infos: dict, mask: np.ndarray) -> dict:
    """``infos`` (arrays with a leading N, nested dicts) with a ``_key`` bool mask beside every key, as
    Gymnasium's VectorEnv._add_info makes them; rows where ``mask`` is False are zeroed."""
    out = {}
    for key, value in infos.items():
        if isinstance(value, dict):
            out[key] = _with_masks(value, mask)
        else:
            if not mask.all():
                value = np.where(mask.reshape(-1, *([1] * (value.ndim - 1))), value, np.zeros_like(value))
            out[key] = value
        out[f"_{key}"] = mask.copy()
    return out
