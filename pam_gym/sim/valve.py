"""Valves: ISO 6358 mass flow with a laminar patch, and their switching in time (docs/model.md, "Valves").

Flow through an open valve, as numba scalar kernels:

    m_dot = C rho0 p_up sqrt(T0 / T_up) phi(r),   r = p_down / p_up,
    phi = 1                                  for r <= b (choked),
    phi = sqrt(1 - ((r - b) / (1 - b))^2)    for b < r <= r_lam,
    phi = a u + c u^2,  u = 1 - r            for r > r_lam (laminar patch).

The square-root law has an infinite slope at r -> 1, which makes the pressure ODE stiff. Above r_lam the
patch goes to zero linearly, as laminar flow does (m_dot proportional to the pressure difference), and
meets the square-root law with equal value and slope at r_lam (coefficients from
:func:`pam_gym.sim.params.laminar_patch`), so the right-hand side stays continuously differentiable.
The flow is evaluated with p_up >= p_down and the sign applied afterwards, so it is antisymmetric in
its two pressures. The inlet and the exhaust valve have their own C and b: the block of constants at
``I_VALVE_IN`` or ``I_VALVE_OUT`` of the packed parameters.

Switching: a valve's opening y in [0, 1] scales its conductance. After a command it ramps linearly to
the commanded value over the opening (or closing) time, and a valve commanded open stays open for at
least the minimum on-time (a shorter pulse is stretched to it, in whole physics steps). The opening is
a known function of time inside a physics step, so the integrator evaluates it at each Runge-Kutta
stage (:func:`stage_openings`) and advances it exactly at the step's end (:func:`advance_openings`).
"""

from __future__ import annotations

import math

from pam_gym.jit import inline

from .params import I_R_LAM, I_T_CLOSE, I_T_MIN_ON, I_T_OPEN, T_ANR_K, V_B, V_C, V_INV_1MB, V_PATCH_A, V_PATCH_C


@inline
def flow_function(r, P, base):
    """phi(r) [-] for pressure ratio r = p_down / p_up in [0, 1], valve constants at P[base:]."""
    b = P[base + V_B]
    if r <= b:
        return 1.0
    if r <= P[I_R_LAM]:
        x = (r - b) * P[base + V_INV_1MB]
        return math.sqrt(1.0 - x * x)
    u = 1.0 - r
    return (P[base + V_PATCH_A] + P[base + V_PATCH_C] * u) * u


@inline
def temperature_root(t):
    """The ISO 6358 temperature correction sqrt(T0 / t) [-] of gas upstream of a valve at t [K]."""
    return math.sqrt(T_ANR_K / t)


@inline
def mass_flow_rooted(p_from, root_from, p_to, root_to, P, base):
    """:func:`mass_flow` with each side's temperature given as its correction root = sqrt(T0 / T)
    (:func:`temperature_root`), which the right-hand side computes once per muscle."""
    if p_from >= p_to:
        p_up, root_up, p_down, sign = p_from, root_from, p_to, 1.0
    else:
        p_up, root_up, p_down, sign = p_to, root_to, p_from, -1.0
    if p_up <= 0.0:
        return 0.0
    return sign * P[base + V_C] * root_up * p_up * flow_function(p_down / p_up, P, base)


@inline
def mass_flow(p_from, t_from, p_to, t_to, P, base):
    """Mass flow [kg/s] through an open valve (constants at P[base:]) from gas at p_from [Pa abs] and
    t_from [K] to gas at p_to, t_to; negative when p_to > p_from. The upstream temperature corrects it."""
    return mass_flow_rooted(p_from, temperature_root(t_from), p_to, temperature_root(t_to), P, base)


@inline
def held_open(command, on_time, P):
    """1.0 if a valve commanded ``command`` (0 or 1) acts open, given how long [s] it has been open."""
    if command != 0.0:
        return 1.0
    return 1.0 if 0.0 < on_time < P[I_T_MIN_ON] - 1e-12 else 0.0


@inline
def opening_after(y, target, t, P):
    """Opening [-] t [s] after a valve at opening y started to move toward target (0 or 1)."""
    if target > y:
        ramp = P[I_T_OPEN]
        return target if ramp <= 0.0 else min(y + t / ramp, target)
    if target < y:
        ramp = P[I_T_CLOSE]
        return target if ramp <= 0.0 else max(y - t / ramp, target)
    return y


@inline
def valve_targets(x, x_on, command, P, out):
    """Where each valve of state x heads in a physics step under ``command`` (N_INPUT,): 1.0 open, 0.0
    shut (:func:`held_open` with the valve's time open), into out. x_on: offset of the on-times in x."""
    for k in range(command.shape[0]):
        out[k] = held_open(command[k], x[x_on + k], P)


@inline
def stage_openings(x, x_open, targets, t0, h, P, u0, uh, u1):
    """Openings of the valves of state x (as at a physics step's start) at the start, middle and end of
    the piece [t0, t0 + h] [s] of that step, heading for ``targets`` (:func:`valve_targets`), into u0,
    uh, u1. x_open: offset of the openings in x."""
    for k in range(u0.shape[0]):
        target = targets[k]
        y = x[x_open + k]
        u0[k] = opening_after(y, target, t0, P)
        uh[k] = opening_after(y, target, t0 + 0.5 * h, P)
        u1[k] = opening_after(y, target, t0 + h, P)


@inline
def next_ramp_end(x, x_open, targets, t0, t1, P):
    """The earliest time in (t0, t1) [s] after a physics step's start at which a valve of state x,
    heading for ``targets``, ends its ramp (its conductance has a kink there), or t1 if none does."""
    t_end = t1
    for k in range(targets.shape[0]):
        target = targets[k]
        y = x[x_open + k]
        ramp = P[I_T_OPEN] if target > y else P[I_T_CLOSE]
        t = abs(target - y) * ramp
        if t0 < t < t_end:
            t_end = t
    return t_end


@inline
def advance_openings(x, x_open, x_on, targets, dt, P):
    """Move the valves of state x to their openings at the end of a physics step of dt [s] heading for
    ``targets``, and count each valve's time open (x_on: offset of the on-times)."""
    for k in range(targets.shape[0]):
        target = targets[k]
        x[x_open + k] = opening_after(x[x_open + k], target, dt, P)
        x[x_on + k] = x[x_on + k] + dt if target != 0.0 else 0.0
