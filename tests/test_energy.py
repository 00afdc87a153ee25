"""Consistency of force and pressure: closed muscles are isothermal gas springs, so with threshold and
damping off and the end stops untouched, gas mass and total energy are conserved (issue 2)."""

import math

import numpy as np
import pytest

from pam_gym.sim import ArmBatch, DEFAULT_DT_S, statics
from pam_gym.sim import dynamics, muscle
from pam_gym.sim.dynamics import N_INPUT, N_STATE, X_AIR, X_P
from pam_gym.sim.params import (BAR_PA, I_G, I_K_PRE, I_K_SPRING, I_L1, I_LC1, I_LC2, I_M1, I_M2, I_P_ATM, I_RT,
                                I_TH_MAX1, I_TH_MAX2, I_TH_MIN1, I_TH_MIN2, pack)

SECONDS = 5.0
SAMPLE_S = 0.005  # sampling period; at < 3 rad/s the arm moves < 1 deg between samples
MARGIN_RAD = math.radians(3.0)  # the sampled arm must stay this far from every end stop


@pytest.fixture
def conservative(params_with):
    """Packed parameters with p_th = 0, muscle damping 0, joint damping 0 (force scale 1, the default)."""
    return pack(params_with(muscle={"threshold_pa": 0.0, "damping_n_s_per_m": 0.0},
                            arm={"joint_damping_nm_s": (0.0, 0.0)}))


def energy_and_gas_mass(x, P):
    """Total energy [J] and gas masses m_i = p_i V_i / (R T) [kg] of one arm state x (N_STATE,).

    kinetic 0.5 qd^T M qd + gravity (uniform rods, COM at l/2) + spring (-preload th1 + 0.5 k th1^2)
    + isothermal gas sum_i [p_atm V_i - m_i R T ln V_i], whose -d/dh is (p - p_atm)(-dV/dh), the muscle force.
    """
    th1, th2, w1, w2 = x[:4]
    m11, m12, m22 = dynamics.mass_matrix(math.cos(th2), P)
    kinetic = 0.5 * (m11 * w1 * w1 + 2.0 * m12 * w1 * w2 + m22 * w2 * w2)
    y1 = P[I_LC1] * math.sin(th1)
    y2 = P[I_L1] * math.sin(th1) + P[I_LC2] * math.sin(th1 + th2)
    gravity = P[I_G] * (P[I_M1] * y1 + P[I_M2] * y2)
    spring = -P[I_K_PRE] * th1 + 0.5 * P[I_K_SPRING] * th1 * th1
    rt = P[I_RT]
    gas, masses = 0.0, np.empty(4)
    for i in range(4):
        v = muscle.geometry(muscle.length(i, th1, th2, P), P)[0]
        masses[i] = x[X_P + i] * v / rt
        gas += P[I_P_ATM] * v - masses[i] * rt * math.log(v)
    return kinetic + gravity + spring + gas, masses


def free_motion(P, dt, seconds=SECONDS):
    """States (K, N_STATE) of free motion with every valve closed, RK4 step dt [s], sampled every SAMPLE_S:
    start at (0, 90) deg, held by pB = pC = 1.2 bar gauge, with a push of (1.5, -2.0) rad/s."""
    q0 = np.radians([0.0, 90.0])
    x0 = np.zeros(N_STATE)
    x0[:2] = q0
    x0[2:4] = (1.5, -2.0)
    x0[X_P:X_P + 4] = statics.holding_pressures(P, q0, P[I_P_ATM] + 1.2 * BAR_PA, P[I_P_ATM] + 1.2 * BAR_PA)
    b = ArmBatch(P[None], "valves", SAMPLE_S, dt_s=dt)
    b.state[0] = x0
    closed = np.zeros((1, N_INPUT))
    out = [x0]
    for _ in range(round(seconds / SAMPLE_S)):
        b.step(closed)
        out.append(b.state[0].copy())
    return np.array(out)


def energy_drift(P, dt):
    """(max |E - E0| [J], max relative gas-mass change [-], states (K, N_STATE)) of free_motion at dt."""
    xs = free_motion(P, dt)
    e0, m0 = energy_and_gas_mass(xs[0], P)
    de, dm = 0.0, 0.0
    for x in xs[1:]:
        e, m = energy_and_gas_mass(x, P)
        de, dm = max(de, abs(e - e0)), max(dm, np.max(np.abs(m / m0 - 1.0)))
    return de, dm, xs


def _check_free_motion_is_valid(xs, P):
    th1, th2 = xs[:, 0], xs[:, 1]
    assert th1.min() > P[I_TH_MIN1] + MARGIN_RAD and th1.max() < P[I_TH_MAX1] - MARGIN_RAD  # no stop contact
    assert th2.min() > P[I_TH_MIN2] + MARGIN_RAD and th2.max() < P[I_TH_MAX2] - MARGIN_RAD
    assert np.all(xs[:, X_P:X_P + 4] > P[I_P_ATM])  # every muscle taut: F = (p - p_atm)(-dV/dh) > 0
    assert np.all(xs[:, X_AIR] == 0.0)  # no air from the supply
    assert np.ptp(th1) > 0.2 and np.ptp(th2) > 0.2  # and it really moves (> 11 deg on both joints)


def test_gas_mass_and_energy_are_conserved_in_free_motion(conservative):
    P = conservative
    de, dm, xs = energy_drift(P, DEFAULT_DT_S)
    _check_free_motion_is_valid(xs, P)
    swing = max(energy_and_gas_mass(x, P)[0] - energy_and_gas_mass(np.r_[x[:2], 0.0, 0.0, x[4:]], P)[0]
                for x in xs)  # the largest kinetic energy of the motion [J]
    assert swing > 0.2
    assert dm < 1e-9, dm  # every muscle keeps its air
    assert de < 1e-7 * swing, (de, swing)  # energy conserved to integrator accuracy over 5 s


def test_energy_drift_shrinks_at_fourth_order(conservative):
    P = conservative
    de1, _, _ = energy_drift(P, DEFAULT_DT_S)
    de2, _, xs = energy_drift(P, DEFAULT_DT_S / 2)
    _check_free_motion_is_valid(xs, P)
    assert de2 > 1e3 * np.spacing(1e3)  # still well above round-off of E ~ 1.4e3 J
    assert 12.0 < de1 / de2 < 40.0, (de1, de2)  # RK4: 16x (up to 32x for the energy of an oscillator)


def test_energy_is_not_conserved_with_damping_on(params_with):
    """The check has teeth: the default muscle and joint damping dissipate energy measurably."""
    P = pack(params_with(muscle={"threshold_pa": 0.0}))
    xs = free_motion(P, DEFAULT_DT_S, seconds=1.0)
    e = [energy_and_gas_mass(x, P)[0] for x in xs]
    assert np.all(np.diff(e) < 1e-9)  # never gains energy
    assert e[0] - e[-1] > 0.01
