"""Train the committed learned configurations, seed by seed, within a time budget.

    python -m baselines.train_models [--budget-min M] [--only NAME ...] [--models models/]

``baselines/models.yml`` lists the configurations of ``results/compare`` (name -> ``baselines.train``
arguments; ``hp`` may also set baselines.train's eval_freq, n_eval_episodes and checkpoint_freq,
passed as their flags) and their seeds. Each (configuration, seed) trains into ``models/<name>/seed<k>/``
with ``python -m baselines.train ... --seed k --out models/<name>/seed<k>``: a finished seed is skipped, an
interrupted one resumes from its last checkpoint (``--resume``), so the script can be run again and
again until every seed is done. It starts no new run once ``--budget-min`` minutes have passed, and a
run still going at the budget's end is stopped with SIGTERM, which makes baselines.train write a
checkpoint (the next call resumes it).
"""

from __future__ import annotations

import argparse
import signal
import subprocess
import sys
import time
from pathlib import Path

import yaml

from baselines.train_checkpoints import list_checkpoints
from baselines.train_config import split_script_settings

ROOT = Path(__file__).resolve().parent.parent
CONFIGURATIONS = Path(__file__).resolve().parent / "models.yml"
#: Arguments a configuration may set (the rest is baselines.train's defaults and hyperparameter file).
KEYS = ("algo", "control", "residual", "env", "timesteps", "hp")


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


def status(out: Path) -> str:
    """ "finished", "interrupted" (checkpoints to resume from) or "new"."""
    cfg_path = out / "config.yml"
    if (out / "model.zip").is_file() and cfg_path.is_file():
        if (yaml.safe_load(cfg_path.read_text()) or {}).get("status") == "finished":
            return "finished"
    return "interrupted" if list_checkpoints(out / "checkpoints") else "new"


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
            state = status(out)
            if state == "finished":
                continue
            if time.monotonic() > deadline:
                print(f"budget spent; next: {name} seed {seed}", flush=True)
                return 0
            print(f"{name} seed {seed}: {'resuming' if state == 'interrupted' else 'training'}", flush=True)
            resume = ["--resume"] if state == "interrupted" else []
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
