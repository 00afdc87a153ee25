"""Fixed-step RK4 over a batch of arms: the simulator's hot loop (numba, serial and parallel builds).

One call advances every arm by one control period of ``n_sub`` substeps of ``dt`` seconds. The command is
constant inside a substep; in valve mode the valves' openings ramp after a command
(:mod:`pam_gym.sim.valve`), so RK4 reads them at each stage's time, and the right-hand side is smooth
but where a ramp ends (docs/model.md, "Integration"). A command takes effect at substep ``switch[i]``
of arm i (0 = at once): substeps before it still use ``u_old[i]``. That is how a valve dead time shorter
than a control period is modelled.

``step_serial`` and ``step_parallel`` run the same per-arm code (:func:`step_arm`, inlined);
``step_parallel`` spreads arms over the cores with prange. Every arm's arithmetic is identical in both,
so their results are bit-identical.
"""

from __future__ import annotations

import math

from numba import prange

from pam_gym.jit import inline, kernel, parallel_kernel

from .dynamics import MODE_PRESSURE, N_ODE, X_AIR, X_M, X_ON, X_OPEN, X_T, X_Z, rhs
from .muscle import geometry, length, mass_for_pressure, pressure
from .params import I_INV_SLIP_P, I_MU_FRICTION, I_TAU_P
from .valve import advance_openings, next_ramp_end, stage_openings, valve_targets

#: Rows of an arm's scratch block (N_SCRATCH, N_STATE): the four RK4 slopes, the trial state, a copy of
#: the state, the valve openings at a step's start, middle and end, and where the valves head (first
#: N_INPUT entries).
N_SCRATCH = 10
#: Most splits of one physics step at braid-friction turns, and the shortest piece [s] worth a split.
MAX_TURN_SPLITS = 4
MIN_SPLIT_S = 1e-9


@kernel
def _apply_pressure_command(x, u, P):
    """Ideal proportional valves (tau = 0): give each muscle the gas mass for pressure u[:4] [Pa abs],
    book the air drawn [kg], and move each braid-friction state by the exact Dahl response to the
    pressure jump (z -> s - (s - z) exp(-|dxi|), dxi = -dp / slip_pa, s = sign(dxi))."""
    for i in range(4):
        v = geometry(length(i, x[0], x[1], P), P)[0]
        t = x[X_T + i]
        m = mass_for_pressure(u[i], t, v, P)
        if P[I_MU_FRICTION] > 0.0:
            dxi = -(pressure(m, t, v, P) - pressure(x[X_M + i], t, v, P)) * P[I_INV_SLIP_P]
            if dxi != 0.0:
                s = 1.0 if dxi > 0.0 else -1.0
                x[X_Z + i] = s - (s - x[X_Z + i]) * math.exp(-abs(dxi))
        dm = m - x[X_M + i]
        if dm > 0.0:
            x[X_AIR] += dm
        x[X_M + i] = m


@kernel
def rk4_substep(x, u0, uh, u1, mode, P, dt, k1, k2, k3, k4, xt, k1_ready=False):
    """Advance one arm's integrated state x[:N_ODE] in place by one RK4 step of dt [s] with the input
    u0 at its start, uh at its middle and u1 at its end; k*, xt are scratch. With ``k1_ready``, k1
    already holds the slope at (x, u0) (a step redone from the same start) and is not evaluated again.

    Returns the fraction of the step at which the first braid-friction hysteron turns (its input rate
    dxi/dt, which rhs leaves in k[N_ODE + i], changes sign between the step's start and end; located by
    linear interpolation), or 1.0 where none does."""
    if not k1_ready:
        rhs(x, u0, mode, P, k1)
    for j in range(N_ODE):
        xt[j] = x[j] + 0.5 * dt * k1[j]
    rhs(xt, uh, mode, P, k2)
    for j in range(N_ODE):
        xt[j] = x[j] + 0.5 * dt * k2[j]
    rhs(xt, uh, mode, P, k3)
    for j in range(N_ODE):
        xt[j] = x[j] + dt * k3[j]
    rhs(xt, u1, mode, P, k4)
    for j in range(N_ODE):
        x[j] += dt / 6.0 * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j])
    turn = 1.0
    for i in range(4):
        a, b = k1[N_ODE + i], k4[N_ODE + i]
        if (a > 0.0 and b < 0.0) or (a < 0.0 and b > 0.0):
            turn = min(turn, a / (a - b))
    return turn


@inline
def _substep(x, targets, mode, P, dt, pressure_mode, w, u0, uh, u1):
    """One physics step of dt [s] of one arm, its valves heading for ``targets`` (valve mode;
    :func:`pam_gym.sim.valve.valve_targets`) or under the pressure command in u0 = uh = u1, split where
    the right-hand side has a kink in time: where a valve's ramp ends, and where a braid-friction
    hysteron turns.

    A ramp's end is known in advance (:func:`pam_gym.sim.valve.next_ramp_end`). Dahl's law has a kink
    where the hysteron's input rate changes sign; with the valves' ramps such turns fall inside steps
    at every command, and cost RK4 its order there. A piece in which one turns is redone as a piece up
    to the turn and the rest (at most MAX_TURN_SPLITS times), so RK4 meets every kink at a piece's
    boundary. The valves' openings follow their ramps in time throughout
    (:func:`pam_gym.sim.valve.stage_openings` from the step's start)."""
    t0 = 0.0
    backup = w[5]
    splits = 0
    redo = False  # the piece is being redone up to the turn found in it, of length h_turn
    h_turn = 0.0
    while t0 < dt:
        t1 = dt if pressure_mode else next_ramp_end(x, X_OPEN, targets, t0, dt, P)
        h = h_turn if redo else t1 - t0
        if not pressure_mode:
            stage_openings(x, X_OPEN, targets, t0, h, P, u0, uh, u1)
        if not redo:
            for j in range(N_ODE):
                backup[j] = x[j]
        turn = rk4_substep(x, u0, uh, u1, mode, P, h, w[0], w[1], w[2], w[3], w[4], redo)
        if not redo and turn < 1.0 and splits < MAX_TURN_SPLITS and turn * h > MIN_SPLIT_S:
            splits += 1
            for j in range(N_ODE):
                x[j] = backup[j]
            redo = True  # from the same start: the first slope, in w[0], still holds
            h_turn = turn * h
            continue
        redo = False
        t0 = dt if h == t1 - t0 and t1 == dt else t0 + h


@inline
def advance_arm(i, x, u_old, u_new, switch, P, mode, dt, n_sub, scratch):
    """Advance arm i by n_sub RK4 substeps of dt [s] (see :func:`step_serial` for the arguments)."""
    w = scratch[i]
    xi = x[i]
    pi = P[i]
    n_in = u_new.shape[1]
    u0, uh, u1, targets = w[6, :n_in], w[7, :n_in], w[8, :n_in], w[9, :n_in]
    pressure_mode = mode == MODE_PRESSURE
    ideal = pressure_mode and pi[I_TAU_P] <= 0.0
    for s in range(n_sub):
        u = u_old[i] if s < switch[i] else u_new[i]
        if pressure_mode:
            for k in range(n_in):
                u0[k], uh[k], u1[k] = u[k], u[k], u[k]
            if ideal and (s == 0 or s == switch[i]):
                _apply_pressure_command(xi, u, pi)
            _substep(xi, targets, mode, pi, dt, True, w, u0, uh, u1)
            if ideal:  # the ideal valve holds p_ref exactly: drop the substep's ~1e-10 truncation error
                _apply_pressure_command(xi, u, pi)
        else:
            valve_targets(xi, X_ON, u, pi, targets)
            _substep(xi, targets, mode, pi, dt, False, w, u0, uh, u1)
            advance_openings(xi, X_OPEN, X_ON, targets, dt, pi)
        _bound_friction(xi)


@inline
def step_arm(i, x, u_old, u_new, switch, active, steps, P, mode, dt, n_sub, scratch):
    """Arm i's share of :func:`step_serial` (and of its parallel build): advance it if active, count the
    step, and keep its input as u_old."""
    if active[i]:
        advance_arm(i, x, u_old, u_new, switch, P, mode, dt, n_sub, scratch)
        steps[i] += 1
    for k in range(u_new.shape[1]):
        u_old[i, k] = u_new[i, k]


@inline
def _bound_friction(x):
    """Keep each braid-friction state in [-1, 1], where Dahl's law keeps the exact solution. RK4 leaves it
    only where the hysteron's input outruns the step (|dxi/dt| dt > ~2.8: length rates beyond ~1.4 m/s
    or pressure rates beyond ~56 bar/s at 1 ms), far outside the arm's motion; there it saturates."""
    for i in range(4):
        z = x[X_Z + i]
        if z > 1.0:
            x[X_Z + i] = 1.0
        elif z < -1.0:
            x[X_Z + i] = -1.0


@kernel
def step_serial(x, u_old, u_new, switch, active, steps, P, mode, dt, n_sub, scratch):
    """Advance the active arms by n_sub RK4 substeps of dt [s]; the others keep their state. Then
    u_old holds u_new for every arm.

    x: (N, N_STATE) float64, updated in place. u_old, u_new: (N, N_INPUT) float64 inputs before and from
    substep switch[i] on. switch: (N,) int64 in [0, n_sub]. active: (N,) bool. steps: (N,) int64 control
    steps per arm, incremented for the active arms.
    P: (N, N_PARAMS) float64 packed parameters.
    mode: MODE_VALVES or MODE_PRESSURE. scratch: (N, N_SCRATCH, N_STATE) float64 work space (no allocation in
    the loop, which would serialise the threads on the allocator).
    """
    for i in range(x.shape[0]):
        step_arm(i, x, u_old, u_new, switch, active, steps, P, mode, dt, n_sub, scratch)


@parallel_kernel
def step_parallel(x, u_old, u_new, switch, active, steps, P, mode, dt, n_sub, scratch):
    """:func:`step_serial` with the arms spread over the cores (numba prange).

    A separate function, not a second build of the same one: numba's cache keys entries by function,
    so two builds of one function would overwrite each other's cached machine code.
    """
    for i in prange(x.shape[0]):
        step_arm(i, x, u_old, u_new, switch, active, steps, P, mode, dt, n_sub, scratch)
