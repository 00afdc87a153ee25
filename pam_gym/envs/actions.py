"""Action spaces, validation and the pressure-mode command law (paper eqs. 7-8)."""

from __future__ import annotations

import numpy as np
from gymnasium import spaces

from pam_gym.jit import kernel

#: Action length per control mode; its keys are the control modes (``CONTROLS``).
ACTION_DIMS = {"valves": 8, "pressure": 2}
CONTROLS = tuple(ACTION_DIMS)


def action_space_for(control: str) -> spaces.Space:
    """The single-arm action space of a control mode."""
    if control == "valves":
        return spaces.MultiBinary(8)
    return spaces.Box(-1.0, 1.0, (2,), np.float32)


@kernel
def check_actions(a, binary):
    """0 if every entry of a (N, D) is fine, 1 on NaN/inf, 2 on a non-binary valve entry (``binary``)."""
    for v in a.flat:
        if not np.isfinite(v):
            return 1
        if binary and v != 0.0 and v != 1.0:
            return 2
    return 0


def action_batch(action, control: str, n: int, out: np.ndarray | None = None) -> np.ndarray:
    """An action batch as a float64 C array (n, act_dim), its dtype and shape checked (ValueError
    naming the problem); its values are checked by :func:`check_actions`. A single env (n = 1) also
    takes shape (act_dim,). The values go to a new array, or are written into ``out`` (n, act_dim)
    float64, which is returned (a single env reuses one buffer: the step keeps no reference to it)."""
    dim = ACTION_DIMS[control]
    a = np.asarray(action)
    if a.dtype.kind not in "biuf":
        raise ValueError(f"action must be numeric or bool, got dtype {a.dtype}")
    if a.shape != (n, dim) and not (n == 1 and a.shape == (dim,)):
        want = f"({dim},)" if n == 1 else f"({n}, {dim})"
        raise ValueError(f"action must have shape {want} for control={control!r}, got {a.shape}")
    if out is None:
        return a.astype(np.float64, order="C").reshape(n, dim)
    out[...] = a
    return out


def raise_for_problem(problem: int, action) -> None:
    """Raise the ValueError of a nonzero :func:`check_actions` code, showing the caller's ``action``."""
    if problem == 1:
        raise ValueError(f"action contains NaN or inf: {action!r}")
    if problem == 2:
        raise ValueError(f"valve actions must be 0 or 1 (MultiBinary(8)), got {action!r}")


def validate_actions(action, control: str, n: int) -> np.ndarray:
    """Check an action batch and return it as float64 (n, act_dim); raise ValueError naming the problem.

    valves: values must be exactly 0 or 1 (bool or numeric). pressure: finite; values outside [-1, 1]
    are clipped to the Box (documented in PamArmEnv). A single env (n = 1) also takes shape (act_dim,).
    """
    a = action_batch(action, control, n)
    raise_for_problem(check_actions(a, control == "valves"), action)
    return a


@kernel
def pressure_commands(p_cmd, action, dp_max, p_lo, p_hi, u):
    """Paper eq. 8 on every arm: pD += dp1, pC -= dp1, pA += dp2, pB -= dp2, commands kept in
    [p_lo[i], p_hi[i]] (N,) [Pa abs].

    p_cmd (N, 4) [Pa abs] is updated in place; action (N, 2) is clipped to [-1, 1] and scaled by dp_max
    [Pa]; the new commands are written to u[:, :4].
    """
    for i in range(p_cmd.shape[0]):
        dp1 = dp_max * min(max(action[i, 0], -1.0), 1.0)
        dp2 = dp_max * min(max(action[i, 1], -1.0), 1.0)
        p_cmd[i, 0] += dp2
        p_cmd[i, 1] -= dp2
        p_cmd[i, 2] -= dp1
        p_cmd[i, 3] += dp1
        for m in range(4):
            p_cmd[i, m] = min(max(p_cmd[i, m], p_lo[i]), p_hi[i])
            u[i, m] = p_cmd[i, m]
