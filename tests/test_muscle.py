"""McKibben muscle (paper eqs. 2, 9, 10; DESIGN 3.1): geometry, virtual-work force, stiffness, shape."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from pam_gym.sim import muscle
from pam_gym.sim.params import BAR_PA, I_H_REST, I_P_ATM, I_P_SUPPLY, I_P_TH, pack

# Martens & Boblan, Festo DMSP-20-300 (DESIGN 3.1): force [N] at gauge pressure [bar] and length [m].
MB_LENGTH_M = np.array([0.296, 0.282, 0.267, 0.250, 0.237])
MB_GAUGE_BAR = np.array([2.5, 3.75, 6.0])
MB_FORCE_N = np.array([[543, 245, 122, 0, 0],
                       [871, 519, 328, 158, 0],
                       [1460, 1004, 715, 444, 188]], dtype=float)
MB_REST_LENGTH_M = 0.300  # nominal length of the DMSP-20-300
# Festo DMSP-20 datasheet at 400 kPa: force [N] against contraction [-].
FESTO_CONTRACTION = np.array([0.0, 0.04, 0.09, 0.16, 0.24])
FESTO_FORCE_N = np.array([1012, 737, 518, 271, 13], dtype=float)


def _static_force(h, p, P):
    return muscle.force(p, muscle.geometry(h, P)[1], 0.0, P)


def _zero_force_length(P):
    """Length [m] where dV/dh = 0: below it the virtual-work force changes sign (the muscle goes slack)."""
    h0 = P[I_H_REST]
    return brentq(lambda h: muscle.geometry(h, P)[1], 0.5 * h0, h0, xtol=1e-15)


def test_volume_matches_paper_eq_9_and_10(params_with):
    prm = params_with(muscle={"dead_volume_m3": 3e-6, "braid_angle_deg": 23.0})
    m, P = prm.muscle, pack(prm)
    for h in np.linspace(0.6 * m.rest_length_m, m.rest_length_m, 17):
        d2 = math.sqrt(m.fibre_length_m**2 - h * h) / (math.pi * m.turns)  # eq. 9
        d1 = m.cap_diameter_m
        v = math.pi * h / 60.0 * (3 * d1 * d1 + 4 * d1 * d2 + 8 * d2 * d2) + m.dead_volume_m3  # eq. 10
        assert muscle.geometry(h, P)[0] == pytest.approx(v, rel=1e-13)


def test_dv_dh_matches_central_differences_of_the_volume(packed_default):
    P = packed_default
    h0 = P[I_H_REST]
    eps = 1e-6
    for h in np.linspace(0.55 * h0, h0, 23):
        fd = (muscle.geometry(h + eps, P)[0] - muscle.geometry(h - eps, P)[0]) / (2 * eps)
        assert muscle.geometry(h, P)[1] == pytest.approx(fd, rel=1e-7, abs=1e-12)


def test_rest_volume_and_force_per_bar_as_in_design(packed_default):
    P = packed_default
    v, dv = muscle.geometry(P[I_H_REST], P)
    assert v * 1e6 == pytest.approx(120.0, rel=0.05)  # DESIGN 3.1/3.2: ~120 cm^3
    assert -dv * BAR_PA == pytest.approx(250.0, rel=0.05)  # DESIGN 3.1: ~250 N/bar at rest length


def test_force_is_virtual_work_of_the_volume(params_with):
    # s != 1 and p_th != 0 so that both show: F = s (p - p_atm - p_th) (-dV/dh), dV/dh by differences.
    prm = params_with(muscle={"force_scale": 1.15, "threshold_pa": 0.4 * BAR_PA})
    P = pack(prm)
    s, h0, eps = 1.15, P[I_H_REST], 1e-6
    for h in np.linspace(0.75 * h0, h0, 11):
        dv_fd = (muscle.geometry(h + eps, P)[0] - muscle.geometry(h - eps, P)[0]) / (2 * eps)
        for gauge in (0.5, 1.0, 2.0, 3.5):
            p = P[I_P_ATM] + gauge * BAR_PA
            expected = s * (p - P[I_P_ATM] - P[I_P_TH]) * (-dv_fd)
            assert _static_force(h, p, P) == pytest.approx(expected, rel=1e-7)


def test_force_zero_at_or_below_threshold_and_never_negative(packed_default):
    P = packed_default
    h0, p_atm, p_th = P[I_H_REST], P[I_P_ATM], P[I_P_TH]
    hs = np.linspace(0.5 * h0, 1.02 * h0, 27)  # past the zero-force contraction and beyond rest length
    ps = np.concatenate([np.linspace(0.5 * p_atm, p_atm + p_th, 13),
                         np.linspace(p_atm + p_th, 1.2 * P[I_P_SUPPLY], 27)])
    hdots = np.linspace(-2.0, 2.0, 21)  # m/s, both signs of the damping term
    for h in hs:
        dv = muscle.geometry(h, P)[1]
        for p in ps:
            for hdot in hdots:
                f = muscle.force(p, dv, hdot, P)
                assert f >= 0.0, (h, p, hdot, f)
                if p - p_atm <= p_th:
                    assert f == 0.0, (h, p, hdot, f)


def test_force_rises_with_pressure_and_falls_with_contraction(packed_default):
    P = packed_default
    h0, p_atm, p_th = P[I_H_REST], P[I_P_ATM], P[I_P_TH]
    h_zero = _zero_force_length(P)
    hs = np.linspace(h_zero + 1e-4, h0, 40)  # working range: rest length down to the zero-force length
    ps = np.linspace(p_atm + p_th + 1e3, P[I_P_SUPPLY], 40)
    F = np.array([[_static_force(h, p, P) for h in hs] for p in ps])
    assert np.all(F > 0)
    assert np.all(np.diff(F, axis=0) > 0)  # rises with pressure at every length
    assert np.all(np.diff(F, axis=1) > 0)  # rises with length, i.e. falls with contraction, at every pressure
    # and is zero past the zero-force contraction (slack), at any pressure
    for h in np.linspace(0.5 * h0, h_zero, 10):
        assert _static_force(h, P[I_P_SUPPLY], P) == 0.0


def test_zero_force_contraction_between_25_and_40_percent(packed_default):
    P = packed_default
    contraction = 1.0 - _zero_force_length(P) / P[I_H_REST]
    assert 0.25 <= contraction <= 0.40, contraction


def test_stiffness_is_paper_eq_2_k(params_with):
    """dF/dh = k = -s (p - p_atm - p_th) d2V/dh2, and F(h) = F(h0) + k (h - h0) + O((h - h0)^2) (eq. 2)."""
    prm = params_with(muscle={"force_scale": 1.1})
    P = pack(prm)
    s, p_atm, p_th, h_rest = 1.1, P[I_P_ATM], P[I_P_TH], P[I_H_REST]
    for h_lin in h_rest * np.array([0.98, 0.92, 0.85, 0.78]):
        eps = 1e-6
        d2v = (muscle.geometry(h_lin + eps, P)[1] - muscle.geometry(h_lin - eps, P)[1]) / (2 * eps)
        assert d2v < 0  # the effective area -dV/dh grows with length
        for gauge in (0.8, 2.0, 3.5):
            p = p_atm + gauge * BAR_PA
            k = -s * (p - p_atm - p_th) * d2v
            dfdh = (_static_force(h_lin + eps, p, P) - _static_force(h_lin - eps, p, P)) / (2 * eps)
            assert k > 0
            assert dfdh == pytest.approx(k, rel=1e-6)
            # local linearisation: the remainder shrinks 4x per halving of the offset (second order)
            f0 = _static_force(h_lin, p, P)
            rem = [abs(_static_force(h_lin + d, p, P) - f0 - k * d) for d in (4e-3, 2e-3, 1e-3)]
            assert rem[0] / rem[1] == pytest.approx(4.0, rel=0.1)
            assert rem[1] / rem[2] == pytest.approx(4.0, rel=0.1)
            assert rem[2] < 1e-2 * abs(k * 1e-3)
    # k is the pressure-dependent stiffness: linear in the pressure above threshold
    h_lin = 0.9 * h_rest
    ks = [(_static_force(h_lin + 1e-6, p, P) - _static_force(h_lin - 1e-6, p, P)) / 2e-6
          for p in p_atm + p_th + np.array([1.0, 2.0, 3.0]) * BAR_PA]
    assert ks[2] - ks[1] == pytest.approx(ks[1] - ks[0], rel=1e-5)


def _r2(x, y):
    a, b = np.polyfit(x, y, 1)
    return 1.0 - np.sum((y - (a * x + b)) ** 2) / np.sum((y - y.mean()) ** 2)


def test_force_shape_against_festo_dmsp20_data(packed_default):
    """Shape, not values (the DMSP-20 is a bigger muscle): compare normalised curves (DESIGN 3.1)."""
    P = packed_default
    h0, p_atm = P[I_H_REST], P[I_P_ATM]

    # 1. Force against contraction at 400 kPa (datasheet): both fall, roughly linearly, near zero ~25-35 %.
    ours = np.array([_static_force(h0 * (1 - c), p_atm + 4 * BAR_PA, P) for c in FESTO_CONTRACTION])
    data = FESTO_FORCE_N
    assert np.all(np.diff(ours) < 0) and np.all(np.diff(data) < 0)
    assert np.corrcoef(ours / ours[0], data / data[0])[0, 1] > 0.99
    assert _r2(FESTO_CONTRACTION, ours) > 0.97 and _r2(FESTO_CONTRACTION, data) > 0.97
    zero = 1.0 - _zero_force_length(P) / h0
    assert 0.25 <= zero <= 0.35

    # 2. Force against pressure (Martens & Boblan): linear above a threshold at each length.
    for k in range(3):  # lengths with three non-zero points
        assert _r2(MB_GAUGE_BAR, MB_FORCE_N[:, k]) > 0.995
    slopes_data, slopes_ours = [], []
    for k in range(4):  # lengths with at least two non-zero points
        on = MB_FORCE_N[:, k] > 0
        a, b = np.polyfit(MB_GAUGE_BAR[on], MB_FORCE_N[on, k], 1)
        assert a > 0 and -b / a > 0  # positive slope, positive threshold pressure
        slopes_data.append(a)
        c = 1.0 - MB_LENGTH_M[k] / MB_REST_LENGTH_M
        gauges = np.array([1.0, 2.0, 3.0])
        f = np.array([_static_force(h0 * (1 - c), p_atm + g * BAR_PA, P) for g in gauges])
        assert _r2(gauges, f) == pytest.approx(1.0, abs=1e-12)  # exactly linear above threshold
        a_ours, b_ours = np.polyfit(gauges, f, 1)
        assert -b_ours / a_ours == pytest.approx(P[I_P_TH] / BAR_PA, rel=1e-9)  # threshold 0.3 bar
        slopes_ours.append(a_ours)
    # the slope dF/dp (effective area) falls with contraction alike in both, normalised at the longest length
    sd, so = np.array(slopes_data) / slopes_data[0], np.array(slopes_ours) / slopes_ours[0]
    assert np.all(np.diff(sd) < 0) and np.all(np.diff(so) < 0)
    assert np.corrcoef(sd, so)[0, 1] > 0.99
    assert np.max(np.abs(sd - so)) < 0.1


def test_damping_is_c_hdot_in_the_working_range_and_vanishes_with_the_pressure_term(packed_default):
    P = packed_default
    p_atm, p_th, c = P[I_P_ATM], P[I_P_TH], 200.0  # default damping [N s/m]
    h = 0.9 * P[I_H_REST]
    dv = muscle.geometry(h, P)[1]
    for gauge in (1.0, 2.0, 3.5):
        p = p_atm + gauge * BAR_PA
        for hdot in (-0.3, -0.05, 0.05, 0.3):  # m/s, up to ~9 rad/s on a 34 mm pulley
            assert muscle.force(p, dv, hdot, P) == pytest.approx(muscle.force(p, dv, 0.0, P) + c * hdot, rel=1e-12)
    # continuous at the threshold: whatever hdot, F -> 0 as p -> p_atm + p_th from above
    for hdot in (-1.0, 0.0, 1.0):
        for d in (1e2, 1e0, 1e-2):  # Pa above the threshold
            assert 0.0 <= muscle.force(p_atm + p_th + d, dv, hdot, P) <= 2.0 * (1 + 1e-6) * d * -dv
