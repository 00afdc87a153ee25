"""Benchmark: simulator kernel and env throughput beside Gymnasium peers measured in the same run.

    python -m baselines.bench [--seconds S] [--out results/bench.md]

Every figure is the median of three timed runs of about S seconds each, after a warm-up that
compiles the numba kernels. Actions are presampled, so that the spaces' ``sample()`` is not timed.
Ratios compare against Acrobot-v1 measured in the same process, because absolute figures swing with
the machine's load.
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path
from typing import Callable

import gymnasium as gym
import numpy as np

import pam_gym  # noqa: F401  (registers the envs)
from pam_gym.sim import BAR_PA, P_ATM_PA, ArmBatch, PamArmParams, holding_pressures, pack


def rate(run: Callable[[], int], seconds: float) -> float:
    """Median over three runs of (units done by ``run`` calls) / (time), each run lasting ~seconds."""
    run()  # warm-up (numba compilation, caches)
    rates = []
    for _ in range(3):
        done, start = 0, time.perf_counter()
        while (elapsed := time.perf_counter() - start) < seconds:
            done += run()
        rates.append(done / elapsed)
    return statistics.median(rates)


def kernel_rate(n: int, parallel: bool, seconds: float) -> float:
    """Control steps x arms per second of the bare simulator kernel (valve mode, random valves)."""
    params = pack(PamArmParams())
    batch = ArmBatch(np.tile(params, (n, 1)), "valves", 0.01, parallel=parallel)
    q0 = np.radians([0.0, 90.0])
    p_co = P_ATM_PA + 1.2 * BAR_PA
    rng = np.random.default_rng(0)
    commands = (rng.random((20, n, 8)) < 0.2).astype(np.float64)

    def run() -> int:
        batch.state[:] = 0.0
        batch.state[:, 0:2] = q0
        batch.state[:, 4:8] = holding_pressures(params, q0, p_co, p_co)
        for u in commands:
            batch.step(u)
        return len(commands) * n

    return rate(run, seconds)


def env_rate(env_id: str, seconds: float, **kwargs) -> float:
    """Steps per second of ``gym.make(env_id, **kwargs)`` with presampled actions, resets included."""
    env = gym.make(env_id, **kwargs)
    env.action_space.seed(0)
    actions = [env.action_space.sample() for _ in range(500)]
    env.reset(seed=0)

    def run() -> int:
        for a in actions:
            _, _, terminated, truncated, _ = env.step(a)
            if terminated or truncated:
                env.reset()
        return len(actions)

    r = rate(run, seconds)
    env.close()
    return r


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=1.0, help="length of one timed run [s]")
    parser.add_argument("--out", type=Path, default=Path("results/bench.md"))
    args = parser.parse_args(argv)
    s = args.seconds

    rows: list[tuple[str, float, str]] = []
    acrobot = env_rate("Acrobot-v1", s)
    rows.append(("Acrobot-v1 (gym.make)", acrobot, "env steps/s"))
    rows.append(("Pendulum-v1 (gym.make)", env_rate("Pendulum-v1", s), "env steps/s"))
    rows.append(("CartPole-v1 (gym.make)", env_rate("CartPole-v1", s), "env steps/s"))
    rows.append(("PamArm-v0 valves (gym.make)", env_rate("PamArm-v0", s), "env steps/s"))
    rows.append(("PamArm-v0 pressure (gym.make)", env_rate("PamArm-v0", s, control="pressure"), "env steps/s"))
    for n, parallel in ((1, False), (64, False), (4096, False), (4096, True)):
        label = f"kernel N={n} {'parallel' if parallel else 'serial'}"
        rows.append((label, kernel_rate(n, parallel, s), "arm control steps/s (10 RK4 substeps each)"))

    lines = ["| what | rate | unit | x Acrobot-v1 |", "|---|---:|---|---:|"]
    lines += [f"| {name} | {value:,.0f} | {unit} | {value / acrobot:.2f} |" for name, value, unit in rows]
    table = "\n".join(lines)
    print(table)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text("# Benchmark (`make bench`)\n\n" + table + "\n")
    print(f"\nwritten to {args.out}")


if __name__ == "__main__":
    main()
