"""Training a residual policy: an SB3 VecEnv wrapper whose actions correct a classical controller's.

``ResidualVecEnv(venv, base_agent)`` runs ``base_agent`` on the raw observations of ``venv`` (under any
VecNormalize, which goes on top of this wrapper) and steps ``venv`` with
``agents.residual.combine(control, base action, policy action)``; the base controller is reset for
the sub-envs whose episode ends. The policy therefore learns the correction that
``agents.make("residual", env, base=..., path=...)`` applies at evaluation.
"""

from __future__ import annotations

import numpy as np
from stable_baselines3.common.vec_env import VecEnvWrapper

from agents.base import Agent
from agents.residual import combine


class ResidualVecEnv(VecEnvWrapper):
    """``venv``'s sub-envs driven by ``base``'s actions corrected by the policy's (``scale``: pressure mode)."""

    def __init__(self, venv, base: Agent, scale: float = 1.0) -> None:
        super().__init__(venv)
        self.base = base
        self.scale = float(scale)
        self._obs: np.ndarray | None = None

    def reset(self) -> np.ndarray:
        self._obs = self.venv.reset()
        self.base.reset()
        return self._obs

    def step_async(self, actions: np.ndarray) -> None:
        if self._obs is None:
            raise RuntimeError("ResidualVecEnv.step_async() called before reset()")
        self.venv.step_async(combine(self.base.control, self.base.act(self._obs), actions, self.scale))

    def step_wait(self):
        obs, rewards, dones, infos = self.venv.step_wait()
        if dones.any():  # those sub-envs were reset (SB3's auto-reset): their first observation is in obs
            self.base.reset(mask=dones)
        self._obs = obs
        return obs, rewards, dones, infos
