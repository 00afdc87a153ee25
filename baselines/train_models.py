"""Train the committed learned configurations, seed by seed, within a time budget.

    python -m baselines.train_models [--budget-min M] [--only NAME ...] [--models models/]

``baselines/models.yml`` lists the configurations of ``results/compare`` (name -> ``baselines.train``
arguments; ``hp`` may also set baselines.train's eval_freq, n_eval_episodes and checkpoint_freq,
passed as their flags) and their seeds. Each (configuration, seed) trains into ``models/<name>/seed<k>/``
with ``python -m baselines.train ... --seed k --out models/<name>/seed<k>``: a finished seed is skipped, an
interrupted one resumes from its last checkpoint (``--resume``), so the script can be run again and
again until every seed is done. A finished seed whose recorded budget is below the configuration's
``timesteps`` is extended: its saved model continues to the new total (allowed only where no schedule
depends on the total budget, so that the extended run is the run a longer budget would have trained).
A configuration with ``init_from: OTHER`` continues each finished seed of OTHER to its own ``timesteps``
with its own settings (a fine-tuning stage, such as a reward with an air weight): the seed folder starts
as a copy of OTHER's (model, VecNormalize statistics, config.yml, evaluations.npz), so its record
covers both stages.
It starts no new run once ``--budget-min`` minutes have passed, and a run still going at the budget's
end is stopped with SIGTERM, which makes baselines.train write a checkpoint (the next call resumes it).
"""

from __future__ import annotations

import argparse
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import yaml

from baselines.train_checkpoints import list_checkpoints
from baselines.train_config import OFF_POLICY, split_script_settings

ROOT = Path(__file__).resolve().parent.parent
CONFIGURATIONS = Path(__file__).resolve().parent / "models.yml"
#: Arguments a configuration may set (the rest is baselines.train's defaults and hyperparameter file).
KEYS = ("algo", "control", "residual", "env", "timesteps", "hp", "init_from")
VERBS = {"new": "training", "interrupted": "resuming", "extend": "extending to the configured budget"}


def load_configurations(path: Path = CONFIGURATIONS) -> tuple[dict[str, dict], list[int]]:
    """({name: train arguments}, seeds) of the configurations file; SystemExit naming a bad entry."""
    table = yaml.safe_load(Path(path).read_text()) or {}
    seeds = table.pop("seeds", None)
    if not (isinstance(seeds, list) and seeds and all(isinstance(s, int) for s in seeds)):
        raise SystemExit(f"error: {path}: 'seeds' must be a non-empty list of ints, got {seeds!r}")
    for name, cfg in table.items():
        bad = sorted(set(cfg) - set(KEYS)) if isinstance(cfg, dict) else None
        if bad is None or bad or "algo" not in cfg or "control" not in cfg:
            raise SystemExit(f"error: {path}: {name}: needs algo and control, may set {list(KEYS)}; got {cfg!r}")
        if cfg.get("init_from") is not None and cfg["init_from"] not in table:
            raise SystemExit(f"error: {path}: {name}: init_from {cfg['init_from']!r} is not a configuration")
    return table, seeds


def train_argv(cfg: dict, seed: int, out: Path) -> list[str]:
    """baselines.train's arguments for one seed of a configuration."""
    argv = ["--algo", cfg["algo"], "--control", cfg["control"], "--seed", str(seed), "--out", str(out)]
    for key in ("residual", "env", "timesteps"):
        if cfg.get(key) is not None:
            argv += [f"--{key}", str(cfg[key])]
    hp, flags = split_script_settings(cfg.get("hp") or {})
    argv += flags
    if hp:
        argv += ["--hp", *[f"{k}={v}" for k, v in hp.items()]]
    return argv + ["--no-progress", "--no-tensorboard"]


def status(out: Path, timesteps: int | None = None) -> str:
    """ "finished", "extend" (finished, with a recorded budget below ``timesteps``), "interrupted"
    (checkpoints to resume from) or "new"."""
    cfg_path = out / "config.yml"
    if (out / "model.zip").is_file() and cfg_path.is_file():
        cfg = yaml.safe_load(cfg_path.read_text()) or {}
        if cfg.get("status") == "finished":
            return "extend" if timesteps is not None and int(cfg["n_timesteps"]) < timesteps else "finished"
    return "interrupted" if list_checkpoints(out / "checkpoints") else "new"


def checkpoint_final_model(out: Path) -> None:
    """Make a finished seed resumable from its saved model: model.zip and vecnormalize.pkl are written as a
    checkpoint's files are (``baselines.train_checkpoints.save_checkpoint``), so they are copied in as
    the checkpoint at the recorded step count unless that checkpoint is still there. SystemExit when the
    run cannot be extended: a hyperparameter schedule over the total budget ("lin_...") would restart
    from a different point, and an off-policy run needs its replay buffer."""
    cfg = yaml.safe_load((out / "config.yml").read_text())
    schedules = sorted(k for k, v in (cfg.get("hyperparams") or {}).items() if str(v).startswith("lin_"))
    if schedules:
        raise SystemExit(
            f"error: {out} cannot be extended to a longer budget: {schedules} follow the total budget; "
            f"delete the folder to train it again"
        )
    steps, folder = int(cfg["num_timesteps"]), out / "checkpoints"
    if steps in list_checkpoints(folder):
        return
    if cfg["algo"] in OFF_POLICY:
        raise SystemExit(f"error: {out}: extending {cfg['algo']} needs its replay-buffer checkpoint at {steps} steps")
    folder.mkdir(exist_ok=True)
    if (out / "vecnormalize.pkl").is_file():
        shutil.copyfile(out / "vecnormalize.pkl", folder / f"rl_model_vecnormalize_{steps}_steps.pkl")
    shutil.copyfile(out / "model.zip", folder / f"rl_model_{steps}_steps.zip")  # last: a zip marks it complete


def start_from(source: Path, out: Path, timesteps: int | None) -> None:
    """Begin the seed folder ``out`` as a copy of the finished seed ``source`` (not its checkpoints), to be
    extended to ``timesteps``; SystemExit if ``source`` is not finished or already has that budget."""
    if status(source) != "finished":
        raise SystemExit(f"error: {out} starts from {source}, which is not trained yet (train it first)")
    budget = int(yaml.safe_load((source / "config.yml").read_text())["n_timesteps"])
    if timesteps is None or timesteps <= budget:
        raise SystemExit(f"error: {out}: init_from needs timesteps above {source}'s {budget}, got {timesteps!r}")
    out.mkdir(parents=True)
    for name in ("evaluations.npz", "vecnormalize.pkl", "model.zip", "config.yml"):  # config.yml last
        if (source / name).is_file():
            shutil.copyfile(source / name, out / name)


def run(argv: list[str], deadline: float) -> int:
    """Run baselines.train in a subprocess; SIGTERM it at ``deadline`` (it checkpoints and exits)."""
    proc = subprocess.Popen([sys.executable, "-m", "baselines.train", *argv], cwd=ROOT)
    while proc.poll() is None:
        if time.monotonic() > deadline:
            proc.send_signal(signal.SIGTERM)
            return proc.wait()
        time.sleep(2.0)
    return proc.returncode


def _repo_relative(path: Path) -> Path:
    """Absolute ``path`` relative to the repository when inside it (baselines.train runs there and records its
    command in config.yml, which is committed with the seed), else absolute."""
    return path.relative_to(ROOT) if path.is_relative_to(ROOT) else path


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m baselines.train_models", description=__doc__.split("\n\n")[0])
    p.add_argument("--budget-min", type=float, default=60.0, help="wall minutes before stopping (default 60)")
    p.add_argument("--only", nargs="*", default=None, help="configuration names (default: all)")
    p.add_argument("--models", default=str(ROOT / "models"), help="folder of the configurations (default models/)")
    p.add_argument("--configurations", default=str(CONFIGURATIONS), help="configurations file")
    args = p.parse_args(argv)
    table, seeds = load_configurations(Path(args.configurations))
    names = args.only or list(table)
    unknown = sorted(set(names) - set(table))
    if unknown:
        raise SystemExit(f"error: unknown configuration(s) {unknown}; known: {list(table)}")
    deadline = time.monotonic() + 60.0 * args.budget_min
    for seed in seeds:  # seed-major: every configuration gets its first seeds before any gets its fifth
        for name in names:
            out = Path(args.models).resolve() / name / f"seed{seed}"
            if table[name].get("init_from") and status(out) == "new":
                start_from(out.parent.parent / table[name]["init_from"] / out.name, out, table[name].get("timesteps"))
            state = status(out, table[name].get("timesteps"))
            if state == "finished":
                continue
            if time.monotonic() > deadline:
                print(f"budget spent; next: {name} seed {seed}", flush=True)
                return 0
            if state == "extend":
                checkpoint_final_model(out)
            print(f"{name} seed {seed}: {VERBS[state]}", flush=True)
            resume = ["--resume"] if state in ("interrupted", "extend") else []
            code = run(train_argv(table[name], seed, _repo_relative(out)) + resume, deadline)
            if time.monotonic() > deadline:  # stopped at the budget's end (checkpointed if it got that far)
                print(f"budget spent during {name} seed {seed} (exit code {code})", flush=True)
                return 0
            if code != 0:
                print(f"{name} seed {seed}: baselines.train exited with {code}", file=sys.stderr, flush=True)
                return code
    return 0


if __name__ == "__main__":
    sys.exit(main())
