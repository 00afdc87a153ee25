"""Configuration of ``baselines.train``: algorithms, hyperparameter files and overrides, the algorithm's
constructor arguments, the training and evaluation envs, and the resolved config.yml."""

from __future__ import annotations

import copy
import inspect
import os
import platform
from pathlib import Path

import numpy as np
import yaml

from baselines import atomic

HYPERPARAMS_DIR = Path(__file__).resolve().parent / "hyperparams"
#: The algorithms train.py trains: those with a hyperparameter file.
ALGOS = tuple(sorted(p.stem for p in HYPERPARAMS_DIR.glob("*.yml")))
OFF_POLICY = ("sac", "td3")
CONTINUOUS_ONLY = ("sac", "td3")
VEC_KINDS = ("native", "dummy", "subproc")
DEFAULT_ENV = "PamArmRandom-v0"
PAPER_ENV = "PamArm-v0"

#: Keys of a hyperparameter entry that this script consumes (everything else goes to the algorithm).
TRAIN_KEYS = {
    "n_envs": "number of parallel envs",
    "n_timesteps": "training budget in env steps",
    "policy": "SB3 policy name (MlpPolicy)",
    "normalize": "VecNormalize: false, true, or a dict of VecNormalize kwargs (norm_obs, norm_reward, clip_obs, ...)",
    "env_kwargs": "extra PamArmEnv kwargs for training and evaluation envs",
    "eval_freq": "env steps between evaluations",
    "n_eval_episodes": "held-out trajectories per evaluation",
    "checkpoint_freq": "env steps between checkpoints",
    "noise_type": "action noise for sac/td3: normal or ornstein-uhlenbeck",
    "noise_std": "action noise standard deviation",
    "residual_scale": "scale of a residual policy's pressure correction (--residual; default 1)",
}

ACTIVATIONS = {
    "tanh": "Tanh",
    "relu": "ReLU",
    "elu": "ELU",
    "leaky_relu": "LeakyReLU",
    "gelu": "GELU",
    "silu": "SiLU",
    "sigmoid": "Sigmoid",
}

EVAL_SEED = 10_000
"""Seed of the held-out evaluation envs (sub-env i: EVAL_SEED + i); fixed so every evaluation uses the
same test-split trajectories."""


def algo_class(algo: str):
    import stable_baselines3 as sb3

    return {"ppo": sb3.PPO, "sac": sb3.SAC, "td3": sb3.TD3, "a2c": sb3.A2C}[algo]


# ---- hyperparameters ------------------------------------------------------------------------------
def hp_key(env_id: str, control: str) -> str:
    return f"{env_id}-{control}"


def parse_hp_key(key: str) -> tuple[str, str, bool]:
    """(env id, control, residual) of a hyperparameter entry ``"<env id>-<control>[-residual]"``."""
    residual = key.endswith("-residual")
    env_id, _, control = key.removesuffix("-residual").rpartition("-")
    return env_id, control, residual


def load_hyperparams(
    algo: str, env_id: str, control: str, path: str | os.PathLike | None = None, residual: bool = False
) -> dict:
    """The hyperparameter entry for (env_id, control) of ``<algo>.yml`` (a deep copy); a residual policy's
    entry is ``"<env id>-<control>-residual"``."""
    path = Path(path) if path is not None else HYPERPARAMS_DIR / f"{algo}.yml"
    with open(path, encoding="utf-8") as f:
        table = yaml.safe_load(f) or {}
    key = hp_key(env_id, control) + ("-residual" if residual else "")
    if key not in table:
        raise SystemExit(f"error: {path} has no entry {key!r}; entries: {sorted(table)}")
    return copy.deepcopy(table[key])


def apply_overrides(hp: dict, overrides: list[str]) -> dict:
    """Apply ``key=value`` overrides (value parsed with yaml.safe_load; dotted keys set nested dicts)."""
    for item in overrides:
        if "=" not in item:
            raise SystemExit(f"error: --hp expects key=value, got {item!r}")
        key, raw = item.split("=", 1)
        value = yaml.safe_load(raw)
        parts = key.strip().split(".")
        node = hp
        for p in parts[:-1]:
            if not isinstance(node.get(p), dict):
                node[p] = {}
            node = node[p]
        node[parts[-1]] = value
    return hp


def check_keys(algo: str, hp: dict) -> None:
    """Every key must be a train-script key or a constructor argument of the algorithm."""
    params = set(inspect.signature(algo_class(algo).__init__).parameters) - {"self", "policy", "env"}
    bad = sorted(k for k in hp if k not in TRAIN_KEYS and k not in params)
    if bad:
        raise SystemExit(
            f"error: unknown hyperparameter(s) {bad} for {algo}; "
            f"algorithm arguments: {sorted(params)}; script keys: {sorted(TRAIN_KEYS)}"
        )


def _schedule(value):
    """rl_zoo3's schedule strings: "lin_<v>" falls linearly from v to 0 over training (SB3's
    LinearSchedule on progress_remaining); other values pass through."""
    if isinstance(value, str) and value.startswith("lin_"):
        from stable_baselines3.common.utils import LinearSchedule

        return LinearSchedule(start=float(value[4:]), end=0.0, end_fraction=1.0)
    return value


def algo_kwargs(algo: str, hp: dict, n_actions: int) -> dict:
    """Constructor kwargs for the algorithm: strings mapped to objects (activation, schedules, noise)."""
    import torch.nn as nn

    kw = {k: v for k, v in hp.items() if k not in TRAIN_KEYS}
    pk = dict(kw.get("policy_kwargs") or {})
    if "activation_fn" in pk and isinstance(pk["activation_fn"], str):
        name = pk["activation_fn"].lower().removeprefix("nn.")
        if name not in ACTIVATIONS:
            raise SystemExit(f"error: activation_fn {pk['activation_fn']!r} not one of {sorted(ACTIVATIONS)}")
        pk["activation_fn"] = getattr(nn, ACTIVATIONS[name])
    if pk:
        kw["policy_kwargs"] = pk
    for k in ("learning_rate", "clip_range", "clip_range_vf"):
        if k in kw:
            kw[k] = _schedule(kw[k])
    if isinstance(kw.get("train_freq"), list):
        kw["train_freq"] = tuple(kw["train_freq"])
    noise = hp.get("noise_type")
    if noise is not None:
        from stable_baselines3.common.noise import NormalActionNoise, OrnsteinUhlenbeckActionNoise

        std = float(hp.get("noise_std", 0.1))
        cls = {"normal": NormalActionNoise, "ornstein-uhlenbeck": OrnsteinUhlenbeckActionNoise}.get(noise)
        if cls is None:
            raise SystemExit(f"error: noise_type must be normal or ornstein-uhlenbeck, got {noise!r}")
        kw["action_noise"] = cls(np.zeros(n_actions), std * np.ones(n_actions))
    kw.setdefault("device", "cpu")
    return kw


def normalize_kwargs(hp: dict) -> dict | None:
    norm = hp.get("normalize", False)
    if norm is False or norm is None:
        return None
    kw = {} if norm is True else dict(norm)
    kw.setdefault("gamma", hp.get("gamma", 0.99))
    return kw


# ---- envs -----------------------------------------------------------------------------------------
def env_kwargs_for(control: str, hp: dict) -> dict:
    return {**(hp.get("env_kwargs") or {}), "control": control}


def env_config_for(env_id: str, env_kwargs: dict):
    """The ``EnvConfig`` of ``gym.make(env_id, **env_kwargs)`` (what agents read their scales from)."""
    import gymnasium as gym

    import pam_gym  # noqa: F401  (registers the ids)
    from pam_gym.envs.config import EnvConfig

    return EnvConfig.from_kwargs("env_kwargs", **{**gym.spec(env_id).kwargs, **env_kwargs})


def make_train_env(env_id: str, n_envs: int, vec: str, env_kwargs: dict, residual: tuple[str, float] | None = None):
    """VecMonitor over the chosen VecEnv of ``n_envs`` envs (VecNormalize goes on top of this). With
    ``residual`` = (base controller, scale), the policy's actions correct the base's
    (``baselines.residual_vec_env``)."""
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecMonitor

    if vec == "native":
        from baselines.sb3_vec_env import PamArmSB3VecEnv

        base = PamArmSB3VecEnv(n_envs, env_id=env_id, **env_kwargs)
    else:
        import gymnasium as gym
        import pam_gym  # noqa: F401  (registers the ids, also in subprocesses)

        def make(kw=env_kwargs):
            import pam_gym  # noqa: F401,F811

            return gym.make(env_id, **kw)

        base = (DummyVecEnv if vec == "dummy" else SubprocVecEnv)([make] * n_envs)
    if residual is not None:
        import agents
        from baselines.residual_vec_env import ResidualVecEnv

        name, scale = residual
        controller = agents.make_for_config(
            name, (base.observation_space, base.action_space), env_config_for(env_id, env_kwargs)
        )
        base = ResidualVecEnv(base, controller, scale)
    return VecMonitor(base)


def heldout_env_id_and_kwargs(env_id: str, env_kwargs: dict) -> tuple[str, dict]:
    """The held-out evaluation variant: the test split of a random task, or the deterministic task itself."""
    import gymnasium as gym

    import pam_gym  # noqa: F401  (registers the ids)
    from pam_gym.tasks import TASKS

    task = gym.spec(env_id).kwargs["task"]
    kw = dict(env_kwargs)
    if issubclass_random(TASKS[task]):
        kw["task_kwargs"] = {**(kw.get("task_kwargs") or {}), "split": "test"}
    return env_id, kw


def issubclass_random(task_cls) -> bool:
    from pam_gym.tasks import RandomTask

    return isinstance(task_cls, type) and issubclass(task_cls, RandomTask)


# ---- config ---------------------------------------------------------------------------------------
def versions() -> dict:
    import gymnasium
    import stable_baselines3
    import torch
    import pam_gym

    return {
        "python": platform.python_version(),
        "pam_gym": pam_gym.__version__,
        "stable_baselines3": stable_baselines3.__version__,
        "torch": torch.__version__,
        "gymnasium": gymnasium.__version__,
        "numpy": np.__version__,
        "git": git_revision(),
    }


def git_revision() -> str | None:
    """Commit of the source tree (with "-dirty" if it has local changes), None outside a git checkout."""
    import subprocess

    root = Path(__file__).resolve().parent.parent
    try:
        rev = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"], cwd=root, capture_output=True, text=True, timeout=10
        )
        if rev.returncode != 0:
            return None
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"],
            cwd=root,
            capture_output=True,
            text=True,
            timeout=10,
        ).stdout.strip()
        return rev.stdout.strip() + ("-dirty" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        return None


def _plain(x):
    """YAML-safe plain data (tuples -> lists, numpy scalars -> python)."""
    if isinstance(x, dict):
        return {str(k): _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, str):
        return str(x)  # str subclasses (torch.__version__) are not safe_dump-able
    return x


def write_config(out: Path, cfg: dict) -> None:
    atomic.write_text(out / "config.yml", yaml.safe_dump(_plain(cfg), sort_keys=False))
