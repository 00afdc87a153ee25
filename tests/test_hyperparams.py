"""baselines/hyperparams/*.yml: they parse with yaml.safe_load and every key is a real argument."""

from __future__ import annotations

import inspect
from pathlib import Path

import pytest
import yaml

pytest.importorskip("stable_baselines3")

import pam_gym  # noqa: E402
from baselines import train_config as train  # noqa: E402
from pam_gym.envs.actions import CONTROLS  # noqa: E402

FILES = sorted(train.HYPERPARAMS_DIR.glob("*.yml"))
ENTRIES = [(f.stem, key) for f in FILES for key in yaml.safe_load(f.read_text())]


def entry(algo, key):
    return yaml.safe_load((train.HYPERPARAMS_DIR / f"{algo}.yml").read_text())[key]


def test_one_file_per_algorithm():
    assert sorted(f.stem for f in FILES) == sorted(train.ALGOS)


@pytest.mark.parametrize("path", FILES, ids=[f.name for f in FILES])
def test_parses_with_safe_load(path: Path):
    table = yaml.safe_load(path.read_text())
    assert isinstance(table, dict) and table
    for key, hp in table.items():
        env_id, control, _ = train.parse_hp_key(key)
        assert env_id in pam_gym.VARIANTS and control in CONTROLS, key
        assert isinstance(hp, dict)
    if path.stem in train.CONTINUOUS_ONLY:
        assert all(train.parse_hp_key(k)[1] == "pressure" for k in table), "SAC/TD3 cannot drive the valves"
    # The default training variant has an entry for every control mode the algorithm supports.
    modes = ("pressure",) if path.stem in train.CONTINUOUS_ONLY else CONTROLS
    assert all(train.hp_key(train.DEFAULT_ENV, c) in table for c in modes)


@pytest.mark.parametrize("algo,key", ENTRIES, ids=[f"{a}:{k}" for a, k in ENTRIES])
def test_keys_are_real_arguments(algo, key):
    hp = entry(algo, key)
    cls = train.algo_class(algo)
    params = set(inspect.signature(cls.__init__).parameters) - {"self", "env"}
    unknown = [k for k in hp if k not in params and k not in train.TRAIN_KEYS]
    assert not unknown, f"{algo}.yml {key}: {unknown} are neither {cls.__name__} arguments nor script keys"
    # YAML 1.1 reads "3e-4" as a string: numbers must be numbers (schedules are "lin_<float>").
    for k in ("learning_rate", "gamma", "gae_lambda", "tau", "ent_coef", "clip_range", "vf_coef"):
        if k in hp:
            v = hp[k]
            assert isinstance(v, (int, float)) or (isinstance(v, str) and (v.startswith("lin_") or v == "auto")), (k, v)
    assert isinstance(hp["n_timesteps"], int) and isinstance(hp["n_envs"], int)
    pk = hp.get("policy_kwargs") or {}
    assert pk.get("activation_fn", "tanh") in train.ACTIVATIONS
    norm = hp.get("normalize", False)
    if isinstance(norm, dict):
        from stable_baselines3.common.vec_env import VecNormalize

        assert set(norm) <= set(inspect.signature(VecNormalize.__init__).parameters) - {"self", "venv"}


@pytest.mark.parametrize("algo,key", ENTRIES, ids=[f"{a}:{k}" for a, k in ENTRIES])
def test_entry_builds_the_model(algo, key):
    """The resolved kwargs (policy_kwargs, activation, noise, ...) are accepted by the constructor."""
    hp = entry(algo, key)
    env_id, control, residual = train.parse_hp_key(key)
    check = dict(hp)
    if "buffer_size" in check:
        check["buffer_size"] = 1000  # the values are checked, not the memory
    base = ("pid", float(hp.get("residual_scale", 1.0))) if residual else None
    venv = train.make_train_env(env_id, hp["n_envs"], "native", train.env_kwargs_for(control, hp), base)
    try:
        model = train.algo_class(algo)(
            hp.get("policy", "MlpPolicy"),
            venv,
            seed=0,
            **train.algo_kwargs(algo, check, 2 if control == "pressure" else 8),
        )
        assert model.policy is not None
    finally:
        venv.close()
