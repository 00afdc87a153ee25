"""Figures of one evaluated episode in the style of the paper's figs. 11-18 (matplotlib, Agg, no display).

``save_episode_figures(episode, out_dir)`` writes, for an episode recorded by ``baselines.evaluate``:

- ``joint1_trajectory.png``, ``joint2_trajectory.png``: desired and actual joint angle [deg] over time
  (paper figs. 11, 13 for valves; 15, 17 for pressure);
- ``joint1_error.png``, ``joint2_error.png``: the error theta_d - theta [deg] (paper figs. 12, 14; 16, 18);
- ``pressures.png``: gauge pressures of muscles A-D [bar];
- ``valves.png`` (valve states, one row per valve) or ``pressure_commands.png`` (dp1, dp2 actions).

Figures are drawn on ``matplotlib.figure.Figure`` with the Agg canvas directly, so pyplot's global
state and backend are never touched.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

MUSCLES = ("A", "B", "C", "D")
VALVE_NAMES = ("in A", "out A", "in B", "out B", "in C", "out C", "in D", "out D")
#: Paper figure numbers of (joint 1 trajectory, joint 1 error, joint 2 trajectory, joint 2 error).
PAPER_FIGS = {"valves": (11, 12, 13, 14), "pressure": (15, 16, 17, 18)}


def figure(width_in: float = 6.4, height_in: float = 4.0):
    """A matplotlib Figure of width_in x height_in inches on the Agg canvas (no display needed)."""
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError as exc:  # pragma: no cover - matplotlib is in the dev and plot extras
        raise ImportError("the figures need matplotlib: pip install pam-gym[plot] (or use --no-plots)") from exc
    fig = Figure(figsize=(width_in, height_in), dpi=100, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _save(fig, path: Path) -> str:
    fig.savefig(path)
    return path.name


def _time_axes():
    """A new figure (:func:`figure`) and its axes, for a time series."""
    fig = figure()
    return fig, fig.add_subplot()


def _finish(fig, ax, path: Path, legend_columns: int = 1, **labels) -> str:
    """Label a time series' axes (``labels`` as for ``ax.set``), grid, legend; save to path."""
    ax.set(xlabel="time [s]", **labels)
    ax.grid(alpha=0.3)
    ax.legend(ncol=legend_columns)
    return _save(fig, path)


def save_episode_figures(episode: dict, out_dir: str | Path, label: str = "") -> list[str]:
    """Write the PNGs of one episode into ``out_dir``; returns their file names.

    ``episode`` holds NumPy arrays: ``time_s`` (T+1,), ``desired_deg`` and ``actual_deg`` (T+1, 2),
    ``error_deg`` (T+1, 2), ``pressures_bar`` (T+1, 4) gauge, ``actions`` (T, act_dim) (the action of
    step k acts from time_s[k] to time_s[k+1]), and the strings ``control`` and ``task``.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    t = np.asarray(episode["time_s"])
    control, task = episode["control"], episode["task"]
    figs = PAPER_FIGS.get(control) if task == "paper_line" else None
    tag = f" - {label}" if label else ""
    names = []
    for j in range(2):
        ref = f" (cf. paper fig. {figs[2 * j]})" if figs else ""
        fig, ax = _time_axes()
        ax.plot(t, episode["desired_deg"][:, j], "k--", label="desired")
        ax.plot(t, episode["actual_deg"][:, j], "C0", label="actual")
        title = f"Desired and actual trajectory of joint {j + 1}{ref}{tag}"
        names.append(_finish(fig, ax, out / f"joint{j + 1}_trajectory.png", ylabel=f"theta{j + 1} [deg]", title=title))

        ref = f" (cf. paper fig. {figs[2 * j + 1]})" if figs else ""
        fig, ax = _time_axes()
        err = episode["error_deg"][:, j]
        ax.plot(t, err, "C3")
        ax.axhline(0.0, color="k", lw=0.5)
        peak = int(np.argmax(np.abs(err)))
        ax.plot(t[peak], err[peak], "ko", ms=4, label=f"max |e| = {abs(err[peak]):.3g} deg")
        ylabel = f"e{j + 1} = theta{j + 1},d - theta{j + 1} [deg]"
        title = f"Error profile of joint {j + 1}{ref}{tag}"
        names.append(_finish(fig, ax, out / f"joint{j + 1}_error.png", ylabel=ylabel, title=title))

    fig, ax = _time_axes()
    for m, name in enumerate(MUSCLES):
        ax.plot(t, episode["pressures_bar"][:, m], f"C{m}", label=f"p{name}")
    title = f"Muscle pressures{tag}"
    names.append(_finish(fig, ax, out / "pressures.png", 4, ylabel="gauge pressure [bar]", title=title))

    actions = np.asarray(episode["actions"], dtype=np.float64)
    edges = t[: actions.shape[0] + 1]
    if control == "valves":
        fig = figure(6.4, 4.8)
        ax = fig.add_subplot()
        for v in range(8):
            ax.stairs(0.8 * actions[:, v] + (7 - v), edges, baseline=7 - v, fill=True, color=f"C{v // 2}")
        ax.set_yticks(np.arange(8) + 0.4, VALVE_NAMES[::-1])
        ax.set(xlabel="time [s]", title=f"Valve states (filled = open){tag}", ylim=(-0.2, 8.0))
        ax.grid(axis="x", alpha=0.3)
        names.append(_save(fig, out / "valves.png"))
    else:
        fig, ax = _time_axes()
        ax.stairs(actions[:, 0], edges, label="dp1 (pD += dp1, pC -= dp1)", color="C3")
        ax.stairs(actions[:, 1], edges, label="dp2 (pA += dp2, pB -= dp2)", color="C0")
        labels = dict(ylabel="action [dp_max_pa per step]", title=f"Pressure commands{tag}", ylim=(-1.05, 1.05))
        names.append(_finish(fig, ax, out / "pressure_commands.png", **labels))
    return names
