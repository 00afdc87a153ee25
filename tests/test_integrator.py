"""The fixed-step RK4 kernel against scipy's solve_ivp (DOP853, rtol 1e-12) on the same right-hand side.

The reference integrates dynamics.rhs piecewise over the control intervals (valves held), and restarts
at every point where the right-hand side is not smooth (valve choking r = b, the laminar patch r = r_lam,
equal pressures, a muscle going slack, end-stop contact): DOP853's error estimate does not see such
points, and across a mere C1 point (r = b) it is off by ~1e-4 Pa. With the restarts the reference agrees
with RK4 at dt / 160 to ~1e-13 rad.
"""

import dataclasses

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from pam_gym.sim import ArmBatch, DEFAULT_DT_S, statics
from pam_gym.sim import dynamics, muscle
from pam_gym.sim.dynamics import MODE_PRESSURE, MODE_VALVES, N_INPUT, N_STATE, X_P
from pam_gym.sim.params import (BAR_PA, I_B_STOP, I_B_VALVE, I_C_MUSCLE, I_F_SCALE, I_K_STOP, I_P_ATM, I_P_SUPPLY,
                                I_P_TH, I_R_LAM, I_TAU_P, I_TH_MAX1, I_TH_MAX2, I_TH_MIN1, I_TH_MIN2, PamArmParams,
                                pack)

PERIOD_S = 0.01  # 100 Hz control
N_STEPS = 100  # 1 s
RTOL = 1e-12
ATOL = np.r_[np.full(4, 1e-13), np.full(4, 1e-7), 1e-16]  # rad, rad/s, Pa, kg
Q0 = np.radians([0.0, 90.0])


def _kinks(u, mode, P):
    """Event functions whose zeros are the points where rhs(., u) is not smooth."""
    ev = []
    for i in range(4):
        def slack(t, y, i=i):  # muscle.force's pressure term, and its damping bound
            dv = muscle.geometry(muscle.length(i, y[0], y[1], P), P)[1]
            return P[I_F_SCALE] * (y[X_P + i] - P[I_P_ATM] - P[I_P_TH]) * -dv
        ev.append(slack)
        for sign in (1.0, -1.0):
            def damping_bound(t, y, i=i, sign=sign):
                h = muscle.length(i, y[0], y[1], P)
                dv = muscle.geometry(h, P)[1]
                hdot = muscle.length_rate_per_joint_rate(i, P) * y[3 if i < 2 else 2]
                f_p = P[I_F_SCALE] * (y[X_P + i] - P[I_P_ATM] - P[I_P_TH]) * -dv
                return f_p - sign * P[I_C_MUSCLE] * hdot
            ev.append(damping_bound)
        if mode == MODE_VALVES:
            for r in (P[I_B_VALVE], P[I_R_LAM], 1.0):
                if u[2 * i]:
                    ev.append(lambda t, y, i=i, r=r: y[X_P + i] - r * P[I_P_SUPPLY])
                if u[2 * i + 1]:
                    ev.append(lambda t, y, i=i, r=r: P[I_P_ATM] - r * y[X_P + i])
    for j, (lo, hi) in enumerate(((I_TH_MIN1, I_TH_MAX1), (I_TH_MIN2, I_TH_MAX2))):
        ev.append(lambda t, y, j=j, lo=lo: y[j] - P[lo])
        ev.append(lambda t, y, j=j, hi=hi: y[j] - P[hi])
        ev.append(lambda t, y, j=j: P[I_K_STOP] + P[I_B_STOP] * y[2 + j])
        ev.append(lambda t, y, j=j: P[I_K_STOP] - P[I_B_STOP] * y[2 + j])
    for g in ev:
        g.terminal = True
    return ev


def _piece(x, u, duration, mode, P):
    """Integrate dx/dt = rhs(x, u) over [0, duration] with solve_ivp, restarting at every kink."""
    u = np.asarray(u, dtype=float)

    def f(t, y):
        dx = np.empty(N_STATE)
        dynamics.rhs(y, u, mode, P, dx)
        return dx

    events = _kinks(u, mode, P)
    t, skip = 0.0, None
    while True:
        active = [g for k, g in enumerate(events) if k != skip]  # the kink just passed is at its zero
        sol = solve_ivp(f, (t, duration), x, method="DOP853", rtol=RTOL, atol=ATOL, events=active)
        assert sol.success, sol.message
        if sol.status != 1:
            return sol.y[:, -1].copy()
        t_kink = sol.t[-1]
        skip = events.index(active[next(k for k, te in enumerate(sol.t_events) if len(te))])
        # the step that found the kink straddles it (and so does its dense output): redo up to it
        x = solve_ivp(f, (t, t_kink), x, method="DOP853", rtol=RTOL, atol=ATOL).y[:, -1].copy()
        t = t_kink


def reference(P, mode, x0, U, switch_s=0.0):
    """States (N_STEPS + 1, N_STATE) at the control instants; command k acts from k * PERIOD_S + switch_s
    (before it, command k - 1, and all zeros before the first), as ArmBatch with ``switch``."""
    ideal = mode == MODE_PRESSURE and P[I_TAU_P] <= 0.0
    x, out, u_prev = x0.copy(), [x0.copy()], np.zeros(N_INPUT)
    for u in U:
        pieces = [(switch_s, u_prev), (PERIOD_S - switch_s, u)] if switch_s > 0 else [(PERIOD_S, u)]
        for duration, uu in pieces:
            if ideal:
                x[X_P:X_P + 4] = uu[:4]  # ideal proportional valve: the pressure jumps to its reference
            x = _piece(x, uu, duration, mode, P)
        out.append(x.copy())
        u_prev = u
    return np.array(out)


def simulate(P, mode, x0, U, dt, switch=0):
    b = ArmBatch(P[None], "valves" if mode == MODE_VALVES else "pressure", PERIOD_S, dt_s=dt)
    b.state[0] = x0
    b.switch[0] = switch
    out = [x0.copy()]
    for u in U:
        b.step(u[None])
        out.append(b.state[0].copy())
    return np.array(out)


def start_state(P):
    """At rest at the paper's start (0, 90) deg, held by pB = pC = 1.2 bar gauge (statics.holding_pressures)."""
    x0 = np.zeros(N_STATE)
    x0[:2] = Q0
    x0[X_P:X_P + 4] = statics.holding_pressures(P, Q0, P[I_P_ATM] + 1.2 * BAR_PA, P[I_P_ATM] + 1.2 * BAR_PA)
    return x0


def random_valves(seed):
    """N_STEPS random valve commands (each of the eight valves open or closed, independently) at 100 Hz."""
    return np.random.default_rng(seed).integers(0, 2, (N_STEPS, N_INPUT)).astype(float)


def random_pressures(P, seed):
    """Paper eqs. 7-8: pD += dp1, pC -= dp1, pA += dp2, pB -= dp2, random dp of up to 0.05 bar per step,
    from the holding pressures, bounded to [p_atm, p_atm + 3.5 bar]."""
    rng = np.random.default_rng(seed)
    p = start_state(P)[X_P:X_P + 4].copy()
    U = np.zeros((N_STEPS, N_INPUT))
    for k in range(N_STEPS):
        dp1, dp2 = rng.uniform(-0.05, 0.05, 2) * BAR_PA
        p += (dp2, -dp2, -dp1, dp1)
        p = np.clip(p, P[I_P_ATM], P[I_P_ATM] + 3.5 * BAR_PA)
        U[k, :4] = p
    return U


def angle_errors(P, mode, U, dts, switch_s=0.0):
    """Max angle error [rad] over the control instants against the reference, for each dt in dts."""
    x0 = start_state(P)
    ref = reference(P, mode, x0, U, switch_s)
    errs = []
    for dt in dts:
        sim = simulate(P, mode, x0, U, dt, switch=round(switch_s / dt))
        errs.append(np.max(np.abs(sim[:, :2] - ref[:, :2])))
    return np.array(errs), ref


def convergence_table():
    """{case: (dts, angle errors)} of the cases below, to print: python -c 'from tests.test_integrator ...'."""
    d = PamArmParams()
    P = pack(d)
    lag = pack(dataclasses.replace(d, pneumatic=dataclasses.replace(d.pneumatic, pressure_lag_s=0.02)))
    dts = DTS
    return {
        "valves": (dts, angle_errors(P, MODE_VALVES, random_valves(0), dts)[0]),
        "pressure, lag 0": (dts, angle_errors(P, MODE_PRESSURE, random_pressures(P, 0), dts)[0]),
        "pressure, lag 20 ms": (dts, angle_errors(lag, MODE_PRESSURE, random_pressures(lag, 0), dts)[0]),
        "valves, dead time 4 ms": (dts, angle_errors(P, MODE_VALVES, random_valves(0), dts, 0.004)[0]),
        "valves, end-stop contact": (dts, angle_errors(P, MODE_VALVES, exhaust_and_slam(0), dts)[0]),
    }


def _check_default_step_and_order(errs):
    """errs at dt = 2, 1, 0.5 x DEFAULT_DT_S: the default step is within 1e-6 rad, and the order is ~4."""
    assert errs[1] < 1e-6, errs
    assert np.all(errs[1:] > 1e-12)  # well above the reference's error (~1e-13) and round-off
    ratios = errs[:-1] / errs[1:]
    assert np.all(ratios > 8.0), ratios  # 2^4 = 16 for RK4
    return ratios


def _contact_free(ref, P):
    assert np.all((ref[:, 0] > P[I_TH_MIN1]) & (ref[:, 0] < P[I_TH_MAX1]))
    assert np.all((ref[:, 1] > P[I_TH_MIN2]) & (ref[:, 1] < P[I_TH_MAX2]))


DTS = DEFAULT_DT_S * np.array([2.0, 1.0, 0.5])


@pytest.mark.parametrize("seed", [0, 1])
def test_valves_against_solve_ivp(packed_default, seed):
    P = packed_default
    errs, ref = angle_errors(P, MODE_VALVES, random_valves(seed), DTS)
    _contact_free(ref, P)
    assert np.ptp(ref[:, 0]) > 0.1 and np.ptp(ref[:, 1]) > 0.1  # the valves do move the arm
    _check_default_step_and_order(errs)


@pytest.mark.parametrize("lag_s", [0.0, 0.02])
def test_pressure_mode_against_solve_ivp(params_with, lag_s):
    P = pack(params_with(pneumatic={"pressure_lag_s": lag_s}))
    U = random_pressures(P, 0)
    errs, ref = angle_errors(P, MODE_PRESSURE, U, DTS)
    _contact_free(ref, P)
    assert np.ptp(ref[:, 0]) > 0.05 and np.ptp(ref[:, 1]) > 0.05
    if lag_s > 0:  # the lagged pressure trails its reference
        assert np.max(np.abs(ref[1:, X_P:X_P + 4] - U[:, :4])) > 0.05 * BAR_PA
    else:
        np.testing.assert_array_equal(ref[1:, X_P:X_P + 4], U[:, :4])
    _check_default_step_and_order(errs)


def test_valve_dead_time_against_solve_ivp(packed_default):
    P = packed_default
    U = random_valves(0)
    dead_s = 0.004  # the command acts 4 ms into its 10 ms period: ArmBatch.switch = 4 substeps of 1 ms
    errs, ref = angle_errors(P, MODE_VALVES, U, DTS, switch_s=dead_s)
    _contact_free(ref, P)
    _check_default_step_and_order(errs)
    # the dead time matters far beyond the integration error
    no_dead = simulate(P, MODE_VALVES, start_state(P), U, DEFAULT_DT_S)
    assert np.max(np.abs(no_dead[:, :2] - ref[:, :2])) > 1e3 * errs[1]


def exhaust_and_slam(seed=0):
    """Per muscle fill, exhaust or hold, redrawn every 200 ms: drives the arm into an end stop."""
    pattern = np.array([[1, 0], [0, 1], [0, 0]], dtype=float)
    rng = np.random.default_rng(seed)
    return pattern[rng.integers(0, 3, (5, 4))].reshape(5, N_INPUT).repeat(20, axis=0)


def test_default_step_with_end_stop_contact(packed_default):
    """The C1 contact law (quadratic ramp-in, damping proportional to the elastic torque) keeps RK4
    accurate across impacts: the default step meets the 1e-6 rad bound with the arm slamming into a stop."""
    P = packed_default
    errs, ref = angle_errors(P, MODE_VALVES, exhaust_and_slam(0), DTS)
    assert ref[:, 0].min() < P[I_TH_MIN1] or ref[:, 1].max() > P[I_TH_MAX2]  # it does hit a stop
    assert errs[1] < 1e-6, f"angle errors at dt = {DTS} s: {errs} rad"
    assert errs[0] > errs[1] > errs[2], errs  # and it converges
