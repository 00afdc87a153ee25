"""Hyperparameter x seed sweeps of ``baselines.train`` on Ray Tune (``python -m baselines.sweep --help``).

    python -m baselines.sweep baselines/sweeps/tiny.yml                      # local Ray on this machine
    python -m baselines.sweep baselines/sweeps/tiny.yml --resume             # continue an interrupted sweep
    python -m baselines.sweep baselines/sweeps/tiny.yml --table-only         # rewrite table.md from the files
    python -m baselines.sweep CONFIG.yml --address auto --storage /shared/sweeps   # on a running Ray cluster

Every Tune trial is one ``baselines.train`` run (one algorithm, control mode, env, hyperparameter set and
seed), in a child process of the trial (``train_child``) whose output folder is ``train/`` inside the
trial's folder of the storage, so a restored trial continues its run from its own checkpoints. The trial
reports each held-out evaluation that the run appends to ``train/evaluations.npz`` to Tune (metrics
``rms_deg``, ``air_nl``, ``return``, ``paper_rms_deg`` at ``timesteps``), so ASHA can stop it early.
The YAML schema is ``SPEC_KEYS``; docs/sweeps.md describes it, the outputs and the cost per trial.

Outputs in ``<storage>/<name>/``: Tune's experiment state, one folder per trial (Tune's result files,
``sweep_trial.json`` with the trial's settings and wall times, ``train.log``, ``train/``), ``sweep.yml``
(the configuration the sweep started with), ``table.md`` and ``results.json`` (one row per
configuration, the seeds pooled).
"""

from __future__ import annotations

import argparse
import ctypes
import dataclasses
import fcntl
import itertools
import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import yaml

from baselines import atomic
from baselines.train_checkpoints import list_checkpoints
from baselines.train_config import (
    ALGOS,
    CONTINUOUS_ONLY,
    DEFAULT_ENV,
    SCRIPT_KEYS,
    apply_overrides,
    check_keys,
    load_hyperparams,
    split_script_settings,
)

#: Keys of a sweep YAML file. algo, control and env take a value or a list (a search axis).
SPEC_KEYS = {
    "name": "folder of the sweep under --storage (default: the YAML file's stem)",
    "algo": f"algorithm(s): {', '.join(ALGOS)}",
    "control": "control mode(s), as baselines.train --control takes them",
    "env": f"env id(s) (default {DEFAULT_ENV})",
    "seeds": "list of seeds: every configuration is trained once per seed",
    "timesteps": "env steps per trial (default: the hyperparameter file's n_timesteps)",
    "n_envs": "parallel envs per trial (default: the hyperparameter file's n_envs)",
    "hp": "fixed hyperparameter overrides, key: value (baselines.train --hp key=value; eval_freq, "
    "n_eval_episodes and checkpoint_freq go to their baselines.train flags)",
    "space": "searched hyperparameters, key: [values] or key: {loguniform|uniform: [low, high]} (optuna only)",
    "search": "grid (default: every combination) or optuna (num_samples configurations by Optuna's TPE)",
    "num_samples": "optuna: number of configurations sampled (each trained once per seed)",
    "scheduler": "none (default) or asha (early stopping on metric; needs timesteps)",
    "asha": "asha options: grace_period [env steps] (default timesteps // 4), reduction_factor (default 3)",
    "metric": "reported metric to optimise: rms_deg (default), air_nl, return, paper_rms_deg",
    "mode": "min (default) or max",
    "cpus_per_trial": "CPUs Ray reserves per trial; also the trial's torch and numba threads (default 1)",
    "max_concurrent": "at most this many trials at once (default: as many as the CPUs allow)",
}
METRICS = ("rms_deg", "air_nl", "return", "paper_rms_deg")
SEARCHES = ("grid", "optuna")
SCHEDULERS = ("none", "asha")
RANGES = ("loguniform", "uniform")
DEFAULT_STORAGE = "runs/sweeps"
TRIAL_FILE = "sweep_trial.json"
TRAIN_DIR = "train"
CHILD_CODE = "import sys; from baselines import sweep; sweep.die_with_parent(); sys.exit(sweep.train_child())"
"""What a trial's child process runs (``python -c CHILD_CODE <baselines.train arguments>``)."""
POLL_S = 0.5
"""Seconds between looks of a trial at its run's evaluations.npz."""


def _error(message: str) -> SystemExit:
    return SystemExit(f"error: {message}")


# ---- the sweep configuration ----------------------------------------------------------------------
@dataclasses.dataclass(frozen=True)
class Sweep:
    """A validated sweep YAML file (``load_sweep``). ``axes`` holds the searched settings: algo, control,
    env with more than one value and every ``space`` key (as ``hp.<key>``); ``fixed`` the rest."""

    name: str
    seeds: tuple[int, ...]
    fixed: dict
    axes: dict
    search: str = "grid"
    num_samples: int = 1
    scheduler: str = "none"
    asha: dict = dataclasses.field(default_factory=dict)
    metric: str = "rms_deg"
    mode: str = "min"
    cpus_per_trial: int = 1
    max_concurrent: int | None = None
    text: str = ""

    @property
    def n_trials(self) -> int:
        """Number of trials of the complete sweep (configurations x seeds)."""
        if self.search == "optuna":
            return self.num_samples * len(self.seeds)
        return math.prod(len(v) for v in self.axes.values()) * len(self.seeds)


def _as_list(spec: dict, key: str, default=None) -> list:
    value = spec.get(key, default)
    values = value if isinstance(value, list) else [value]
    if not values or any(v is None for v in values):
        raise _error(f"{key!r} needs a value or a non-empty list")
    return values


def _positive_int(spec: dict, key: str, default=None):
    value = spec.get(key, default)
    if value is not None and (isinstance(value, bool) or not isinstance(value, int) or value <= 0):
        raise _error(f"{key!r} must be a positive integer, got {value!r}")
    return value


def _choice(spec: dict, key: str, choices: tuple[str, ...]) -> str:
    value = spec.get(key, choices[0])
    if value not in choices:
        raise _error(f"{key!r} must be one of {list(choices)}, got {value!r}")
    return value


def _check_value(key: str, value) -> None:
    """A float written without a dot (3e-4) is a string to yaml.safe_load, and to baselines.train."""
    if isinstance(value, str):
        try:
            float(value)
        except ValueError:
            return
        raise _error(f"hyperparameter {key}: {value!r} is read as a string; write floats with a dot (3.0e-4)")


def _space_axis(key: str, value, search: str):
    """A ``space`` entry: a non-empty list of values, or (optuna only) {loguniform|uniform: [low, high]}."""
    if isinstance(value, list) and value:
        for v in value:
            _check_value(key, v)
        return value
    if isinstance(value, dict) and len(value) == 1 and next(iter(value)) in RANGES:
        kind, bounds = next(iter(value.items()))
        ok = isinstance(bounds, list) and len(bounds) == 2 and all(isinstance(b, (int, float)) for b in bounds)
        if not ok or not bounds[0] < bounds[1] or (kind == "loguniform" and bounds[0] <= 0):
            raise _error(f"space {key}: {kind} needs [low, high] with low < high (and low > 0 for loguniform)")
        if search != "optuna":
            raise _error(f"space {key}: a {kind} range needs search: optuna; grid search takes a list of values")
        return value
    raise _error(f"space {key}: expected a non-empty list of values or {{loguniform|uniform: [low, high]}}")


def parse_sweep(spec, name: str, text: str = "") -> Sweep:
    """Validate a sweep configuration (the parsed YAML) into a ``Sweep``; SystemExit naming the problem."""
    if not isinstance(spec, dict):
        raise _error("a sweep file must be a YAML mapping of the keys " + ", ".join(SPEC_KEYS))
    unknown = sorted(set(spec) - set(SPEC_KEYS))
    if unknown:
        raise _error(f"unknown key(s) {unknown}; known keys: {', '.join(SPEC_KEYS)}")
    search = _choice(spec, "search", SEARCHES)
    scheduler = _choice(spec, "scheduler", SCHEDULERS)
    seeds = spec.get("seeds")
    if not isinstance(seeds, list) or not seeds:
        raise _error(f"'seeds' must be a non-empty list of integers, got {seeds!r}")
    if any(isinstance(s, bool) or not isinstance(s, int) for s in seeds) or len(set(seeds)) != len(seeds):
        raise _error(f"'seeds' must be distinct integers, got {seeds!r}")
    hp, space = spec.get("hp") or {}, spec.get("space") or {}
    if not isinstance(hp, dict) or not isinstance(space, dict):
        raise _error("'hp' and 'space' must be mappings of hyperparameter: value(s)")
    for k, v in hp.items():
        _check_value(k, v)
    if set(hp) & set(space):
        raise _error(f"hyperparameter(s) {sorted(set(hp) & set(space))} are both fixed (hp) and searched (space)")
    fixed = {"timesteps": _positive_int(spec, "timesteps"), "n_envs": _positive_int(spec, "n_envs"), "hp": dict(hp)}
    from pam_gym.envs.actions import CONTROLS  # here: a trial process imports this module without pam_gym

    axes = {}
    for key, choices in (("algo", ALGOS), ("control", CONTROLS), ("env", None)):
        values = _as_list(spec, key, DEFAULT_ENV if key == "env" else None)
        bad = [v for v in values if choices is not None and v not in choices]
        if bad:
            raise _error(f"unknown {key} {bad}; choose from {list(choices)}")
        if len(values) == 1:
            fixed[key] = values[0]
        else:
            axes[key] = values
    axes.update({f"hp.{k}": _space_axis(k, v, search) for k, v in space.items()})
    num_samples = _positive_int(spec, "num_samples", 1)
    if search == "optuna" and ("num_samples" not in spec or not axes):
        raise _error("search: optuna needs num_samples and at least one searched setting (space, or lists)")
    if search == "grid" and "num_samples" in spec:
        raise _error("num_samples applies to search: optuna; grid search trains every combination")
    asha = spec.get("asha") or {}
    if scheduler != "asha" and asha:
        raise _error("'asha' options need scheduler: asha")
    if scheduler == "asha" and fixed["timesteps"] is None:
        raise _error("scheduler: asha needs 'timesteps' (its time axis ends there)")
    if set(asha) - {"grace_period", "reduction_factor"}:
        raise _error(f"asha options are grace_period and reduction_factor, got {sorted(asha)}")
    metric = _choice(spec, "metric", METRICS)
    sweep = Sweep(
        name=str(spec.get("name", name)),
        seeds=tuple(seeds),
        fixed=fixed,
        axes=axes,
        search=search,
        num_samples=num_samples,
        scheduler=scheduler,
        asha=dict(asha),
        metric=metric,
        mode=_choice(spec, "mode", ("min", "max")),
        cpus_per_trial=_positive_int(spec, "cpus_per_trial", 1),
        max_concurrent=_positive_int(spec, "max_concurrent"),
        text=text,
    )
    _check_runs(sweep)
    return sweep


def load_sweep(path: str | os.PathLike) -> Sweep:
    path = Path(path)
    if not path.is_file():
        raise _error(f"no sweep file {path}")
    text = path.read_text(encoding="utf-8")
    return parse_sweep(yaml.safe_load(text), path.stem, text)


def _check_runs(sweep: Sweep) -> None:
    """Every (algo, control, env) of the sweep must be a run baselines.train accepts with every hp key."""
    import pam_gym

    searched = [k.removeprefix("hp.") for k in sweep.axes if k.startswith("hp.")]
    fixed, _ = split_script_settings(sweep.fixed["hp"])
    overrides = [f"{k}={_yaml_value(v)}" for k, v in fixed.items()]
    overrides += [f"{k}=0" for k in searched if k not in SCRIPT_KEYS]
    for algo, control, env in itertools.product(*(_values(sweep, k) for k in ("algo", "control", "env"))):
        if env not in pam_gym.VARIANTS:
            raise _error(f"unknown env {env!r}; choose from {sorted(pam_gym.VARIANTS)}")
        if algo in CONTINUOUS_ONLY and control != "pressure":
            raise _error(f"{algo} needs a continuous action space: use control: pressure with it")
        check_keys(algo, apply_overrides(load_hyperparams(algo, env, control), overrides))


def _values(sweep: Sweep, key: str) -> list:
    return sweep.axes.get(key) or [sweep.fixed[key]]


# ---- Tune -----------------------------------------------------------------------------------------
def param_space(sweep: Sweep) -> dict:
    """Tune's search space: grid_search axes (with the seeds) for grid search; choices and ranges for
    Optuna, whose seeds come from the Repeater (``tune_config``)."""
    from ray import tune

    def axis(values):
        if isinstance(values, dict):
            kind, (low, high) = next(iter(values.items()))
            return getattr(tune, kind)(low, high)
        return tune.grid_search(values) if sweep.search == "grid" else tune.choice(values)

    space = {k: axis(v) for k, v in sweep.axes.items()}
    if sweep.search == "grid":
        space["seed"] = tune.grid_search(list(sweep.seeds))
    return space


def _repeater():
    """ray.tune.search.Repeater (trains each Optuna configuration once per seed) that also saves and
    restores its own trial groups: the stock one checkpoints only the searcher it wraps, so after
    Tuner.restore it would not know the trials it had started."""
    import pickle

    from ray.tune.search import Repeater

    class SeedRepeater(Repeater):
        def save(self, checkpoint_path: str) -> None:
            super().save(checkpoint_path)
            atomic.write_pickle(checkpoint_path + ".groups", self.get_state())

        def restore(self, checkpoint_path: str) -> None:
            super().restore(checkpoint_path)
            with open(checkpoint_path + ".groups", "rb") as f:
                self.set_state(pickle.load(f))

    return SeedRepeater


def tune_config(sweep: Sweep, max_concurrent: int | None = None):
    """TuneConfig of the sweep: metric and mode, Optuna search (each sample repeated per seed), ASHA on
    the ``timesteps`` axis, and the concurrency limit."""
    from ray import tune

    search_alg, scheduler = None, None
    num_samples = 1
    if sweep.search == "optuna":
        from ray.tune.search.optuna import OptunaSearch

        search_alg = _repeater()(OptunaSearch(seed=0), repeat=len(sweep.seeds), set_index=True)
        num_samples = sweep.n_trials
    if sweep.scheduler == "asha":
        from ray.tune.schedulers import ASHAScheduler

        total = sweep.fixed["timesteps"]
        scheduler = ASHAScheduler(
            time_attr="timesteps",
            max_t=total,
            grace_period=int(sweep.asha.get("grace_period", max(total // 4, 1))),
            reduction_factor=float(sweep.asha.get("reduction_factor", 3)),
        )
    return tune.TuneConfig(
        metric=sweep.metric,
        mode=sweep.mode,
        search_alg=search_alg,
        scheduler=scheduler,
        num_samples=num_samples,
        max_concurrent_trials=max_concurrent or sweep.max_concurrent,
        reuse_actors=False,
    )


def trial_settings(sweep: Sweep, config: dict) -> dict:
    """The run of a trial: algo, control, env, seed, timesteps, n_envs, hp (fixed and searched)."""
    searched = {k: v for k, v in config.items() if k in sweep.axes}
    seed = config["seed"] if "seed" in config else sweep.seeds[config["__trial_index__"]]
    run = {k: v for k, v in sweep.fixed.items() if k != "hp"}
    run.update({k: v for k, v in searched.items() if not k.startswith("hp.")})
    hp = {**sweep.fixed["hp"], **{k.removeprefix("hp."): v for k, v in searched.items() if k.startswith("hp.")}}
    return {**run, "seed": seed, "hp": hp}


def _yaml_value(value) -> str:
    """A value as baselines.train's --hp parses it back (yaml.safe_load): floats keep their dot."""
    return yaml.safe_dump(value, default_flow_style=True, width=1 << 30).removesuffix("\n...\n").strip()


def train_argv(run: dict, out: Path, threads: int) -> list[str]:
    """baselines.train's arguments for a trial's run (``trial_settings``) into ``out``."""
    argv = ["--algo", run["algo"], "--control", run["control"], "--env", run["env"], "--seed", str(run["seed"])]
    if run["timesteps"] is not None:
        argv += ["--timesteps", str(run["timesteps"])]
    if run["n_envs"] is not None:
        argv += ["--n-envs", str(run["n_envs"])]
    argv += ["--out", str(out), "--torch-threads", str(threads), "--no-progress", "--no-tensorboard"]
    hp, flags = split_script_settings(run["hp"])
    argv += flags
    if hp:
        argv += ["--hp", *(f"{k}={_yaml_value(v)}" for k, v in hp.items())]
    return argv


# ---- a trial --------------------------------------------------------------------------------------
def eval_metrics(log, i: int) -> dict:
    """Tune's metrics of row ``i`` of an evaluations.npz: means over the held-out episodes."""
    return {
        "timesteps": int(log["timesteps"][i]),
        "rms_deg": float(np.mean(log["rms_deg"][i])),
        "air_nl": float(np.mean(log["air_nl"][i])),
        "return": float(np.mean(log["results"][i])),
        "paper_rms_deg": float(log["paper_rms_deg"][i]),
    }


class _EvalFollower:
    """The evaluations a run appends to its evaluations.npz (written atomically) after ``since_ns``."""

    def __init__(self, path: Path, since_ns: int) -> None:
        self.path, self.mtime, self.last = path, since_ns, -1

    def new(self) -> list[dict]:
        """Metrics of the rows not returned before (a resumed run rewrites the file from its checkpoint)."""
        try:
            mtime = self.path.stat().st_mtime_ns
        except FileNotFoundError:
            return []
        if mtime <= self.mtime:
            return []
        self.mtime = mtime
        with np.load(self.path) as log:
            rows = [eval_metrics(log, i) for i in range(len(log["timesteps"]))]
        fresh = [r for r in rows if r["timesteps"] > self.last]
        self.last = max([self.last] + [r["timesteps"] for r in rows])
        return fresh

    def final(self) -> dict:
        with np.load(self.path) as log:
            return {**eval_metrics(log, len(log["timesteps"]) - 1), "final": True}


def run_trial(config: dict, sweep: Sweep, experiment_dir: str) -> None:
    """Tune trainable: train the trial's run in a child process (``train_child``) inside the trial's
    folder of the storage, reporting each held-out evaluation, then the final one. A run that finished
    before (a trial restored after an interruption) only reports its final evaluation again."""
    from ray import tune

    trial_dir = Path(experiment_dir) / Path(tune.get_context().get_trial_dir()).name
    trial_dir.mkdir(parents=True, exist_ok=True)  # Tune creates it at the trial's first result
    out = trial_dir / TRAIN_DIR
    follower = _EvalFollower(out / "evaluations.npz", time.time_ns())
    if not run_finished(out):
        run = trial_settings(sweep, config)
        _train_in_child(trial_dir, run, train_argv(run, out, sweep.cpus_per_trial), sweep.cpus_per_trial, follower)
    tune.report(follower.final())


def _train_in_child(trial_dir: Path, run: dict, argv: list[str], threads: int, follower: _EvalFollower) -> None:
    """Run ``train_child`` on ``argv`` (output in ``train.log``), reporting the new evaluations to Tune
    while it runs; RuntimeError if it fails. Each attempt is an entry of ``sweep_trial.json``: its wall
    time [s] and exit code, both None if the trial process was killed before the child ended."""
    from ray import tune

    record_path = trial_dir / TRIAL_FILE
    record = json.loads(record_path.read_text()) if record_path.exists() else {"run": run, "attempts": []}
    attempt = {"wall_s": None, "returncode": None}
    record["attempts"].append(attempt)
    atomic.write_text(record_path, json.dumps(record, indent=1))
    code_root = str(Path(__file__).resolve().parent.parent)
    env = {
        **os.environ,
        "PYTHONPATH": os.pathsep.join([code_root, *filter(None, [os.environ.get("PYTHONPATH")])]),
        "NUMBA_NUM_THREADS": str(threads),
        "SWEEP_PARENT_PID": str(os.getpid()),
    }
    t0 = time.time()
    with open(trial_dir / "train.log", "a") as log:
        proc = subprocess.Popen(
            [sys.executable, "-c", CHILD_CODE, *argv], stdout=log, stderr=subprocess.STDOUT, env=env, cwd=trial_dir
        )
    try:
        while proc.poll() is None:
            time.sleep(POLL_S)
            for metrics in follower.new():
                tune.report(metrics)
    finally:  # also when Tune stops the trial (ASHA, Ctrl-C): the run checkpoints on SIGTERM
        if proc.poll() is None:
            proc.terminate()
            proc.wait()
        attempt.update(wall_s=round(time.time() - t0, 2), returncode=proc.returncode)
        atomic.write_text(record_path, json.dumps(record, indent=1))
    if proc.returncode != 0:
        tail = (trial_dir / "train.log").read_text().splitlines()[-20:]
        raise RuntimeError(f"baselines.train exited with {proc.returncode}:\n" + "\n".join(tail))


def die_with_parent() -> None:
    """Linux: SIGTERM this process when the trial that started it dies (Ray kills trial processes when
    a sweep is interrupted), so an interrupted run checkpoints instead of training on as an orphan."""
    if sys.platform != "linux":
        return
    pr_set_pdeathsig = 1  # prctl(2)
    ctypes.CDLL(None, use_errno=True).prctl(pr_set_pdeathsig, signal.SIGTERM)
    if str(os.getppid()) != os.environ.get("SWEEP_PARENT_PID", str(os.getppid())):
        sys.exit(143)  # the parent died before prctl


def train_child(argv: list[str] | None = None) -> int:
    """A trial's ``baselines.train`` run (arguments: baselines.train's), holding ``<out>.lock`` so that
    no two processes train into one folder (a restored trial waits for its predecessor's checkpoint);
    adds ``--resume`` when the folder has checkpoints and does nothing when the run has finished."""
    from baselines import train

    argv = list(sys.argv[1:] if argv is None else argv)
    out = Path(train.parse_args(argv).out)
    out.parent.mkdir(parents=True, exist_ok=True)
    with open(out.with_suffix(".lock"), "a") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if run_finished(out):
            return 0
        if list_checkpoints(out / "checkpoints"):
            argv.append("--resume")
        return train.main(argv)


def _train_config(out: Path) -> dict | None:
    path = out / "config.yml"
    return yaml.safe_load(path.read_text()) if path.exists() else None


def run_finished(out: Path) -> bool:
    """The baselines.train run in ``out`` has finished (final evaluation and model.zip written)."""
    return (_train_config(out) or {}).get("status") == "finished" and (out / "model.zip").exists()


# ---- the aggregated table -------------------------------------------------------------------------
def collect_trials(experiment_dir: Path) -> list[dict]:
    """One record per trial folder: its run settings, train status, steps, final held-out metrics, wall
    time of its train processes [s] (attempts that ended), training-loop time [s], and whether it ran in
    one go (one attempt, one train run: not interrupted and resumed)."""
    trials = []
    for path in sorted(experiment_dir.glob(f"*/{TRIAL_FILE}")):
        record = json.loads(path.read_text())
        cfg = _train_config(path.parent / TRAIN_DIR) or {}
        final = cfg.get("final_eval") or {}
        trials.append(
            {
                "trial": path.parent.name,
                **record["run"],
                "status": cfg.get("status", "pending"),
                "num_timesteps": cfg.get("num_timesteps", 0),
                "rms_deg": final.get("rms_deg"),
                "air_nl": final.get("air_nl"),
                "wall_s": round(sum(a["wall_s"] or 0.0 for a in record["attempts"]), 2),
                "train_wall_s": cfg.get("train_wall_s"),
                "attempts": len(record["attempts"]),
                "in_one_go": len(record["attempts"]) == 1 and len(cfg.get("runs") or []) == 1,
            }
        )
    return trials


def _config_key(trial: dict) -> str:
    return json.dumps({k: trial[k] for k in ("algo", "control", "env", "timesteps", "n_envs", "hp")}, sort_keys=True)


def _label(trial: dict, sweep: Sweep) -> str:
    """The searched settings of a trial's configuration, e.g. ``learning_rate=0.001``."""
    parts = [f"{k}={trial[k]}" for k in ("algo", "control", "env") if k in sweep.axes]
    parts += [f"{k}={trial['hp'][k]}" for k in (a.removeprefix("hp.") for a in sweep.axes if a.startswith("hp."))]
    return ", ".join(parts) or "(single configuration)"


def _stats(values: list[float]) -> dict:
    if not values:
        return {"mean": None, "min": None, "max": None}
    return {"mean": float(np.mean(values)), "min": float(np.min(values)), "max": float(np.max(values))}


def aggregate(trials: list[dict], sweep: Sweep) -> list[dict]:
    """One row per configuration (the seeds pooled): finished seeds, final held-out RMS error [deg] and
    air [NL] over them, mean wall time per trial [s], and the per-seed values."""
    groups: dict[str, list[dict]] = {}
    for t in trials:
        groups.setdefault(_config_key(t), []).append(t)
    rows = []
    for members in groups.values():
        done = [t for t in sorted(members, key=lambda t: t["seed"]) if t["status"] == "finished"]
        rows.append(
            {
                "configuration": _label(members[0], sweep),
                "settings": {k: members[0][k] for k in ("algo", "control", "env", "timesteps", "n_envs", "hp")},
                "seeds_finished": len(done),
                "seeds": len(members),
                "rms_deg": _stats([t["rms_deg"] for t in done]),
                "air_nl": _stats([t["air_nl"] for t in done]),
                "wall_s_per_trial": _stats([t["wall_s"] for t in done])["mean"],
                "per_seed": {
                    str(t["seed"]): {"status": t["status"], "rms_deg": t["rms_deg"], "air_nl": t["air_nl"]}
                    for t in sorted(members, key=lambda t: t["seed"])
                },
            }
        )
    sign = 1 if sweep.mode == "min" else -1
    rows.sort(key=lambda r: (r["rms_deg"]["mean"] is None, sign * (r["rms_deg"]["mean"] or 0.0)))
    return rows


def trial_cost(trials: list[dict]) -> dict:
    """Cost of a trial, over the trials that finished in one go: wall time of the train process [s]
    (interpreter start, imports, training, evaluations, saves; not Ray's start of the trial process),
    the same per 1000 env steps, and the training loop alone per 1000 env steps."""
    done = [t for t in trials if t["status"] == "finished" and t["in_one_go"]]
    if not done:
        return {"trials": 0}
    per_k = [t["wall_s"] / t["num_timesteps"] * 1000 for t in done]
    train_k = [t["train_wall_s"] / t["num_timesteps"] * 1000 for t in done]
    return {
        "trials": len(done),
        "wall_s_per_trial": float(np.mean([t["wall_s"] for t in done])),
        "wall_s_per_1000_steps": float(np.mean(per_k)),
        "train_loop_s_per_1000_steps": float(np.mean(train_k)),
    }


def _fmt(x, digits: int = 3) -> str:
    return "-" if x is None else f"{x:.{digits}f}"


def table_markdown(sweep: Sweep, rows: list[dict], cost: dict, n_found: int) -> str:
    finished = sum(r["seeds_finished"] for r in rows)
    lines = [
        f"# Sweep {sweep.name}",
        "",
        f"{finished} of {sweep.n_trials} trials finished ({n_found} started); search {sweep.search}, "
        f"scheduler {sweep.scheduler}, {sweep.cpus_per_trial} CPU per trial, "
        f"at most {sweep.max_concurrent or 'CPU-limited'} at once. Metrics: the final held-out evaluation "
        "(mean over the held-out trajectories), summarised over the finished seeds.",
        "",
    ]
    if cost["trials"]:
        lines += [
            f"Cost per trial: {cost['wall_s_per_trial']:.1f} s wall ({cost['wall_s_per_1000_steps']:.2f} s per "
            f"1000 env steps; the training loop alone {cost['train_loop_s_per_1000_steps']:.2f} s per 1000), "
            f"mean over the {cost['trials']} trials that finished in one go.",
            "",
        ]
    lines += [
        "| configuration | seeds finished | RMS error [deg] mean | min | max | air [NL] mean | wall s/trial | "
        "RMS per seed [deg] |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        per_seed = ", ".join(
            f"{s}: {_fmt(v['rms_deg'])}" if v["status"] == "finished" else f"{s}: {v['status']}"
            for s, v in r["per_seed"].items()
        )
        rms = r["rms_deg"]
        lines.append(
            f"| {r['configuration']} | {r['seeds_finished']}/{r['seeds']} | {_fmt(rms['mean'])} | "
            f"{_fmt(rms['min'])} | {_fmt(rms['max'])} | {_fmt(r['air_nl']['mean'])} | "
            f"{_fmt(r['wall_s_per_trial'], 1)} | {per_seed} |"
        )
    return "\n".join(lines) + "\n"


def write_results(experiment_dir: Path, sweep: Sweep) -> dict:
    """Write ``table.md`` and ``results.json`` of the trial folders in ``experiment_dir``; returns the
    results."""
    trials = collect_trials(experiment_dir)
    rows = aggregate(trials, sweep)
    cost = trial_cost(trials)
    results = {"name": sweep.name, "n_trials": sweep.n_trials, "configurations": rows, "cost": cost, "trials": trials}
    atomic.write_text(experiment_dir / "results.json", json.dumps(results, indent=1))
    atomic.write_text(experiment_dir / "table.md", table_markdown(sweep, rows, cost, len(trials)))
    return results


# ---- command line ---------------------------------------------------------------------------------
def parse_args(argv=None) -> argparse.Namespace:
    p = argparse.ArgumentParser(
        prog="python -m baselines.sweep",
        description=__doc__.split("\n\n")[0],
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("config", help="sweep YAML file (baselines/sweeps/*.yml; keys: docs/sweeps.md)")
    p.add_argument(
        "--address",
        default=None,
        help="Ray cluster to join: auto, or ray://host:port (default: start a local Ray on this machine)",
    )
    p.add_argument(
        "--storage",
        default=DEFAULT_STORAGE,
        help=f"folder of the sweeps, on a file system every node sees (default {DEFAULT_STORAGE})",
    )
    p.add_argument("--resume", action="store_true", help="continue the interrupted sweep in --storage")
    p.add_argument(
        "--max-concurrent", type=int, default=None, metavar="K", help="at most K trials at once (new sweeps)"
    )
    p.add_argument("--table-only", action="store_true", help="only rewrite table.md and results.json")
    return p.parse_args(argv)


def _init_ray(address: str | None) -> None:
    """Local Ray (this machine's CPUs) with this source tree on the workers' path, or a cluster at
    ``address`` with the source tree shipped as the job's working_dir (the nodes need the project's
    dependencies installed)."""
    import ray

    code_root = str(Path(__file__).resolve().parent.parent)
    if address is None:
        path = os.pathsep.join([code_root, *filter(None, [os.environ.get("PYTHONPATH")])])
        ray.init(address="local", runtime_env={"env_vars": {"PYTHONPATH": path}}, include_dashboard=False)
    else:
        ray.init(address=address, runtime_env={"working_dir": code_root})


def _storage_dir(storage: str) -> Path:
    if "://" in storage:
        raise _error(
            f"--storage {storage}: the trials train into the storage folder, so it must be a path "
            "(on a cluster: a shared file system mounted at the same path on every node)"
        )
    return Path(storage).expanduser().resolve()


def run_sweep(sweep: Sweep, experiment_dir: Path, args: argparse.Namespace):
    """Start (or, with --resume, restore) the Tune experiment and run it; returns Tune's ResultGrid."""
    from ray import tune

    if tune.Tuner.can_restore(str(experiment_dir)) and not args.resume:
        raise _error(f"{experiment_dir} holds a sweep; pass --resume to continue it, or choose another name/--storage")
    if args.resume:
        if not tune.Tuner.can_restore(str(experiment_dir)):
            raise _error(f"--resume: no sweep to continue in {experiment_dir}")
        started = (experiment_dir / "sweep.yml").read_text(encoding="utf-8")
        if yaml.safe_load(started) != yaml.safe_load(sweep.text):
            raise _error(f"--resume: {experiment_dir}/sweep.yml differs from the given file; resume with that one")
        if args.max_concurrent is not None:
            raise _error("--resume continues with the sweep's stored settings; --max-concurrent applies to new sweeps")
    _init_ray(args.address)
    trainable = tune.with_resources(
        tune.with_parameters(run_trial, sweep=sweep, experiment_dir=str(experiment_dir)), {"cpu": sweep.cpus_per_trial}
    )
    if args.resume:
        tuner = tune.Tuner.restore(str(experiment_dir), trainable, resume_unfinished=True, resume_errored=True)
    else:
        atomic.write_text(experiment_dir / "sweep.yml", sweep.text)
        tuner = tune.Tuner(
            trainable,
            param_space=param_space(sweep),
            tune_config=tune_config(sweep, args.max_concurrent),
            run_config=tune.RunConfig(name=sweep.name, storage_path=str(experiment_dir.parent)),
        )
    return tuner.fit()


def main(argv=None) -> int:
    args = parse_args(argv)
    sweep = load_sweep(args.config)
    experiment_dir = _storage_dir(args.storage) / sweep.name
    if args.table_only:
        if not experiment_dir.is_dir():
            raise _error(f"--table-only: no sweep in {experiment_dir}")
    else:
        grid = run_sweep(sweep, experiment_dir, args)
    results = write_results(experiment_dir, sweep)
    print(f"Wrote {experiment_dir}/table.md and results.json", flush=True)
    cost = results["cost"]
    if cost["trials"]:
        print(
            f"Cost per trial: {cost['wall_s_per_trial']:.1f} s wall, {cost['wall_s_per_1000_steps']:.2f} s per 1000 "
            f"env steps (mean over the {cost['trials']} trials that finished in one go)",
            flush=True,
        )
    if args.table_only:
        return 0
    if grid.errors:
        print(f"{len(grid.errors)} trial(s) failed; see their train.log. Continue with --resume.", file=sys.stderr)
        return 1
    if grid.num_terminated < sweep.n_trials:
        print(
            f"Sweep incomplete: {grid.num_terminated} of {sweep.n_trials} trials done. Continue with the same "
            f"command plus --resume.",
            file=sys.stderr,
            flush=True,
        )
        return 130
    return 0


if __name__ == "__main__":
    # Run the imported module's main: Tune pickles the trainable by reference to baselines.sweep then, which
    # a trial process on another node imports from the shipped source; functions of __main__ would travel
    # by value, with the driver's paths (__file__) in them.
    from baselines import sweep

    sys.exit(sweep.main())
