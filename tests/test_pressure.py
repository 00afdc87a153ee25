"""Fill and exhaust (paper eq. 1, DESIGN 3.2): fill time, exhaust time, and the valves bounding the pressure."""

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import quad

from pam_gym.sim import ArmBatch, PamArmParams, statics
from pam_gym.sim.dynamics import N_INPUT, X_P
from pam_gym.sim.params import (BAR_PA, I_D1, I_FIBRE2, I_H_OFFSET, I_H_REST, I_H_SLOPE, I_INV_PIN, I_P_ATM,
                                I_P_SUPPLY, I_RT, I_V_DEAD, P_ATM_PA, RHO_ANR_KG_PER_M3, T_ANR_K, pack)

DT = 1.0e-3  # control period = physics step here, so every substep is sampled


def held_params() -> PamArmParams:
    """An arm whose muscles are decoupled from the joints (pulleys of 1 nm, no gravity, no spring), so every
    muscle stays at its rest length and the pressure ODE runs at constant volume."""
    d = PamArmParams()
    return dataclasses.replace(d, arm=dataclasses.replace(
        d.arm, pulley_radius_m=(1e-9, 1e-9), rest_slack_m=0.0, gravity_m_per_s2=0.0, spring_preload_nm=0.0,
        spring_stiffness_nm_per_rad=0.0))


def _batch(P, n=1):
    b = ArmBatch(np.tile(P, (n, 1)), "valves", DT, dt_s=DT)
    b.state[:, :2] = np.radians([0.0, 90.0])
    b.state[:, X_P:X_P + 4] = P[I_P_ATM]
    return b


def _run(b, u, seconds):
    out = [b.state[:, X_P:X_P + 4].copy()]
    for _ in range(round(seconds / DT)):
        b.step(u)
        out.append(b.state[:, X_P:X_P + 4].copy())
    return np.array(out)  # (K + 1, n, 4)


def _crossing_time(p, level, rising):
    """First time [s] the sampled pressure p (K,) crosses level, linearly interpolated."""
    k = int(np.argmax(p >= level) if rising else np.argmax(p <= level))
    assert k > 0, "never crossed"
    return (k - 1 + (level - p[k - 1]) / (p[k] - p[k - 1])) * DT


def _iso_time(prm, p_from, p_to, p_up_of, p_down_of):
    """Time [s] for the pressure of a rest-length muscle to go p_from -> p_to, by quadrature of
    dt = V dp / (R T m_dot(p)) with the ISO 6358 law written out here (independent of the kernels)."""
    m, pn = prm.muscle, prm.pneumatic
    v = math.pi * m.rest_length_m / 60.0 * 15.0 * m.cap_diameter_m**2 + m.dead_volume_m3  # d2 = d1 at rest
    rt = 287.06 * pn.temperature_k
    b = pn.critical_ratio

    def m_dot(p):
        p_up, p_down = p_up_of(p), p_down_of(p)
        r = p_down / p_up
        phi = 1.0 if r <= b else math.sqrt(1.0 - ((r - b) / (1.0 - b)) ** 2)
        return pn.sonic_conductance_m3_per_s_pa * RHO_ANR_KG_PER_M3 * p_up * math.sqrt(T_ANR_K / pn.temperature_k) * phi

    lo, hi = sorted((p_from, p_to))
    return quad(lambda p: v / (rt * m_dot(p)), lo, hi, points=[b * pn.supply_pa, pn.p_atm_pa / b], limit=200)[0]


def fill_and_exhaust(prm: PamArmParams | None = None) -> dict:
    """Fill 0 -> 3 bar gauge and exhaust 3 -> 0.3 and -> 0.01 bar gauge of one rest-length muscle, simulated
    (ArmBatch at DT) and by quadrature; times [s] and the sampled pressure traces [Pa]."""
    prm = held_params() if prm is None else prm
    P = pack(prm)
    p_atm, p_sup = P[I_P_ATM], P[I_P_SUPPLY]
    u = np.zeros((1, N_INPUT))
    u[0, 0] = 1.0  # inlet of A open
    fill = _run(_batch(P), u, 2.0)[:, 0, 0]
    u[0, :2] = (0.0, 1.0)  # outlet of A open
    b = _batch(P)
    b.state[0, X_P] = p_atm + 3.0 * BAR_PA
    exhaust = _run(b, u, 2.0)[:, 0, 0]
    return {
        "fill_s": _crossing_time(fill, p_atm + 3.0 * BAR_PA, rising=True),
        "fill_iso_s": _iso_time(prm, p_atm, p_atm + 3.0 * BAR_PA, lambda p: p_sup, lambda p: p),
        "exhaust_to_threshold_s": _crossing_time(exhaust, p_atm + 0.3 * BAR_PA, rising=False),
        "exhaust_s": _crossing_time(exhaust, p_atm + 0.01 * BAR_PA, rising=False),
        "exhaust_iso_s": _iso_time(prm, p_atm + 3.0 * BAR_PA, p_atm + 0.01 * BAR_PA, lambda p: p, lambda p: p_atm),
        "fill_trace": fill, "exhaust_trace": exhaust,
    }


def test_fill_from_atmosphere_to_3_bar_and_exhaust_back():
    prm = held_params()
    P = pack(prm)
    p_atm, p_sup = P[I_P_ATM], P[I_P_SUPPLY]
    h_a = P[I_H_OFFSET] + P[I_H_SLOPE] * math.radians(90.0)
    assert h_a == pytest.approx(P[I_H_REST], abs=1e-8)  # muscle A at rest length
    r = fill_and_exhaust(prm)
    assert 0.05 <= r["fill_s"] <= 1.0, r["fill_s"]
    assert r["fill_s"] == pytest.approx(r["fill_iso_s"], rel=1e-4)
    p = r["fill_trace"]
    ulp = np.spacing(p_sup)
    assert np.all(np.diff(p) >= -ulp)  # fills monotonically (to round-off) ...
    assert p.max() <= p_sup * (1 + 1e-12)  # ... up to the supply, never past it
    assert p[-1] == pytest.approx(p_sup, abs=1.0)

    assert 0.05 <= r["exhaust_to_threshold_s"] < r["exhaust_s"] <= 1.0, r
    assert r["exhaust_s"] == pytest.approx(r["exhaust_iso_s"], rel=1e-4)
    p = r["exhaust_trace"]
    assert np.all(np.diff(p) <= ulp)
    assert p.min() >= p_atm * (1 - 1e-12)
    assert p[-1] == pytest.approx(p_atm, abs=1.0)


def test_valves_bound_the_pressure_between_atmosphere_and_supply():
    """With the volume fixed, no valve pattern drives a muscle outside [p_atm, p_supply] (DESIGN 3.2)."""
    P = pack(held_params())
    n = 16
    b = _batch(P, n)
    rng = np.random.default_rng(1)
    b.state[:, X_P:X_P + 4] = rng.uniform(P[I_P_ATM], P[I_P_SUPPLY], (n, 4))
    lo, hi = np.inf, -np.inf
    for k in range(4000):  # 4 s, a new random valve pattern every 250 ms (any of in/out/both/none per muscle)
        if k % 250 == 0:
            u = rng.integers(0, 2, (n, N_INPUT)).astype(float)
        b.step(u)
        p = b.state[:, X_P:X_P + 4]
        lo, hi = min(lo, p.min()), max(hi, p.max())
    assert lo >= P[I_P_ATM] * (1 - 1e-12), lo - P[I_P_ATM]
    assert hi <= P[I_P_SUPPLY] * (1 + 1e-12), hi - P[I_P_SUPPLY]


def _volumes(P, x):
    """Muscle volumes [m^3], shape (K, 4), from paper eqs. 9-10 in numpy (checked in test_muscle)."""
    theta = x[:, [1, 1, 0, 0]]
    h = P[I_H_OFFSET:I_H_OFFSET + 4] + P[I_H_SLOPE:I_H_SLOPE + 4] * theta
    d1, d2 = P[I_D1], np.sqrt(P[I_FIBRE2] - h * h) * P[I_INV_PIN]
    return np.pi * h / 60.0 * (3 * d1 * d1 + 4 * d1 * d2 + 8 * d2 * d2) + P[I_V_DEAD]


def test_moving_arm_leaves_the_band_only_by_gas_compression(packed_default):
    """A moving arm compresses and expands its muscles: a closed muscle then goes beyond the supply or
    below the atmosphere (physics, not round-off). Above the supply a muscle can only lose air, below the
    atmosphere only gain it: the valves never pump it out of the band."""
    P = packed_default
    n = 16
    b = ArmBatch(np.tile(P, (n, 1)), "valves", DT)
    q0 = np.radians([0.0, 90.0])
    b.state[:, :2] = q0
    b.state[:, X_P:X_P + 4] = statics.holding_pressures(P, q0, P_ATM_PA + 1.2 * BAR_PA, P_ATM_PA + 1.2 * BAR_PA)
    rng = np.random.default_rng(0)
    states = [b.state.copy()]
    for k in range(3000):
        if k % 100 == 0:
            u = rng.integers(0, 2, (n, N_INPUT)).astype(float)
        b.step(u)
        states.append(b.state.copy())
    x = np.array(states)  # (K, n, N_STATE)
    p = x[:, :, X_P:X_P + 4]
    assert np.all(np.isfinite(x))
    mass = np.stack([p[:, i] * _volumes(P, x[:, i]) / P[I_RT] for i in range(n)], axis=1)  # (K, n, 4)
    above = (p[1:] > P[I_P_SUPPLY]) & (p[:-1] > P[I_P_SUPPLY])
    below = (p[1:] < P[I_P_ATM]) & (p[:-1] < P[I_P_ATM])
    dm = np.diff(mass, axis=0)
    tol = 1e-11 * mass.max()
    assert above.any() or below.any()  # this run does leave the band (by up to ~0.14 bar above the supply)
    assert np.all(dm[above] <= tol) and np.all(dm[below] >= -tol)
    assert np.all(p > 0.5 * P[I_P_ATM]) and np.all(p < 1.5 * P[I_P_SUPPLY])
