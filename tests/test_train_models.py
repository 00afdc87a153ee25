"""baselines.train_models: trains the missing seeds of each configuration, skips finished ones, resumes
interrupted ones, and stops at its budget."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

pytest.importorskip("stable_baselines3")

from baselines import train_models  # noqa: E402

TINY = {"n_steps": 32, "batch_size": 64, "n_epochs": 1, "n_envs": 4, "eval_freq": 128, "n_eval_episodes": 2}


def _configurations(tmp_path, seeds=(0, 1)):
    path = tmp_path / "models.yml"
    entry = {"algo": "ppo", "control": "pressure", "timesteps": 128, "hp": TINY}
    path.write_text(
        yaml.safe_dump({"tiny": entry, "tiny-residual": {**entry, "residual": "pid"}, "seeds": list(seeds)})
    )
    return path


def test_trains_every_seed_once_then_skips(tmp_path):
    conf, models = _configurations(tmp_path), tmp_path / "models"
    assert train_models.main(["--configurations", str(conf), "--models", str(models), "--only", "tiny-residual"]) == 0
    for seed in (0, 1):
        out = models / "tiny-residual" / f"seed{seed}"
        cfg = yaml.safe_load((out / "config.yml").read_text())
        assert cfg["seed"] == seed and cfg["residual"] == "pid" and train_models.status(out) == "finished"
    assert not (models / "tiny").exists()
    stamp = (models / "tiny-residual" / "seed0" / "model.zip").stat().st_mtime_ns
    assert train_models.main(["--configurations", str(conf), "--models", str(models), "--only", "tiny-residual"]) == 0
    assert (models / "tiny-residual" / "seed0" / "model.zip").stat().st_mtime_ns == stamp  # not retrained


def test_a_spent_budget_starts_nothing(tmp_path, capsys):
    conf, models = _configurations(tmp_path), tmp_path / "models"
    assert train_models.main(["--configurations", str(conf), "--models", str(models), "--budget-min", "0"]) == 0
    assert "budget spent; next: tiny seed 0" in capsys.readouterr().out
    assert not models.exists()


def test_bad_configurations_are_refused(tmp_path):
    path = tmp_path / "bad.yml"
    path.write_text(yaml.safe_dump({"x": {"algo": "ppo"}, "seeds": [0]}))
    with pytest.raises(SystemExit, match="needs algo and control"):
        train_models.load_configurations(path)
    path.write_text(yaml.safe_dump({"x": {"algo": "ppo", "control": "valves"}, "seeds": []}))
    with pytest.raises(SystemExit, match="'seeds' must be a non-empty list"):
        train_models.load_configurations(path)
    path.write_text(yaml.safe_dump({"x": {"algo": "ppo", "control": "valves", "init_from": "y"}, "seeds": [0]}))
    with pytest.raises(SystemExit, match="init_from 'y' is not a configuration"):
        train_models.load_configurations(path)
    with pytest.raises(SystemExit, match="unknown configuration"):
        train_models.main(["--configurations", str(_configurations(tmp_path)), "--only", "nope"])


def test_committed_seeds_record_repository_relative_paths(tmp_path):
    """config.yml records baselines.train's command; inside the repository its --out is relative."""
    assert train_models._repo_relative(train_models.ROOT / "models" / "x" / "seed0") == Path("models/x/seed0")
    assert train_models._repo_relative(tmp_path / "seed0") == tmp_path / "seed0"
    argv = train_models.train_argv({"algo": "ppo", "control": "valves", "hp": {"eval_freq": 512}}, 3, Path("m/s3"))
    assert argv[argv.index("--out") + 1] == "m/s3" and argv[argv.index("--eval-freq") + 1] == "512"


def test_a_larger_budget_extends_a_finished_seed_from_its_saved_model(tmp_path, capsys):
    """Raising a configuration's timesteps continues its finished seeds from model.zip (no checkpoints are
    committed), appending to the run log and the evaluations; a budget-dependent schedule is refused."""
    conf, models = _configurations(tmp_path, seeds=(0,)), tmp_path / "models"
    table = yaml.safe_load(conf.read_text())
    table["tiny"]["hp"]["learning_rate"] = 3.0e-4  # constant (pressure mode's file decays it over the budget)
    conf.write_text(yaml.safe_dump(table))
    args = ["--configurations", str(conf), "--models", str(models), "--only", "tiny"]
    assert train_models.main(args) == 0
    out = models / "tiny" / "seed0"
    for p in (out / "checkpoints").iterdir():
        p.unlink()
    table["tiny"]["timesteps"] = 256
    conf.write_text(yaml.safe_dump(table))
    assert train_models.status(out, 256) == "extend"
    assert train_models.main(args) == 0
    assert "tiny seed 0: extending" in capsys.readouterr().out
    cfg = yaml.safe_load((out / "config.yml").read_text())
    assert cfg["status"] == "finished" and cfg["n_timesteps"] == 256 and cfg["num_timesteps"] >= 256
    assert [r["from_timesteps"] for r in cfg["runs"]] == [0, cfg["runs"][0]["to_timesteps"]]
    assert train_models.status(out, 256) == "finished"
    cfg["hyperparams"]["learning_rate"] = "lin_3.0e-4"
    (out / "config.yml").write_text(yaml.safe_dump(cfg))
    with pytest.raises(SystemExit, match=r"cannot be extended.*\['learning_rate'\]"):
        train_models.checkpoint_final_model(out)


def test_init_from_continues_another_configurations_seeds_with_its_own_settings(tmp_path, capsys):
    """A fine-tuning stage: each seed starts from the other configuration's finished seed and trains on to
    its own budget with its own hyperparameters; the record (runs, evaluations) covers both stages."""
    conf, models = _configurations(tmp_path, seeds=(0,)), tmp_path / "models"
    table = yaml.safe_load(conf.read_text())
    table["tiny"]["hp"]["learning_rate"] = 3.0e-4
    hp = {**table["tiny"]["hp"], "env_kwargs.reward_weights.air": 0.5}
    table["tiny-air"] = {**table["tiny"], "init_from": "tiny", "timesteps": 256, "hp": hp}
    conf.write_text(yaml.safe_dump(table))
    args = ["--configurations", str(conf), "--models", str(models), "--only"]
    with pytest.raises(SystemExit, match="not trained yet"):
        train_models.main([*args, "tiny-air"])
    assert train_models.main([*args, "tiny", "tiny-air"]) == 0
    assert "tiny-air seed 0: extending" in capsys.readouterr().out
    cfg = yaml.safe_load((models / "tiny-air" / "seed0" / "config.yml").read_text())
    first = yaml.safe_load((models / "tiny" / "seed0" / "config.yml").read_text())
    assert cfg["status"] == "finished" and cfg["n_timesteps"] == 256 and first["n_timesteps"] == 128
    weights = first["env_kwargs"].get("reward_weights", {})
    assert cfg["env_kwargs"]["reward_weights"] == {**weights, "air": 0.5} and "air" not in weights
    assert [r["from_timesteps"] for r in cfg["runs"]] == [0, first["num_timesteps"]]
    with np.load(models / "tiny-air" / "seed0" / "evaluations.npz") as ev:
        assert ev["timesteps"][0] <= first["num_timesteps"] < ev["timesteps"][-1]
    table["tiny-air"]["timesteps"] = 64
    conf.write_text(yaml.safe_dump(table))
    with pytest.raises(SystemExit, match="init_from needs timesteps above"):
        train_models.start_from(models / "tiny" / "seed0", tmp_path / "x" / "seed0", 64)
