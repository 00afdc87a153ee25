"""McKibben muscle geometry and force (paper eqs. 2, 9, 10; DESIGN 3.1), as numba scalar kernels.

Geometry: a braid of fibre length B (the paper's 2L) with n turns; at length h the middle diameter is
d2(h) = sqrt(B^2 - h^2) / (pi n) (eq. 9) and the barrel volume is
V(h) = pi h / 60 (3 d1^2 + 4 d1 d2 + 8 d2^2) (eq. 10) plus a dead volume.

Force by virtual work on that same volume:
    F = s (p - p_atm - p_th) (-dV/dh) + c dh/dt,   F >= 0 (a muscle only pulls),
with F = 0 at or below the threshold and |c dh/dt| bounded by the pressure term (see ``force``).
The paper's eq. 2, F = k (h - h0) + c dh/dt, is this law's local linearisation at fixed pressure,
with k = dF/dh = -s (p - p_atm - p_th) d^2V/dh^2 (see ``tests/test_muscle.py``).

Muscles are indexed A, B, C, D = 0, 1, 2, 3. A and B act on joint 2, C and D on joint 1. A and C shorten
as their joint angle grows (pressurising them raises the angle); B and D mirror them:
    h_A = h0 - r2 (theta2 - theta2_min),  h_B = h0 - r2 (theta2_max - theta2),
    h_C = h0 - r1 (theta1 - theta1_min),  h_D = h0 - r1 (theta1_max - theta1).
"""

from __future__ import annotations

import math

from .jit import inline

from .params import (I_C_MUSCLE, I_D1, I_F_SCALE, I_FIBRE2, I_H_OFFSET, I_H_SLOPE, I_INV_PIN, I_P_ATM,
                     I_P_TH, I_V_DEAD)

@inline
def geometry(h, P):
    """Volume V [m^3] (paper eq. 10 plus dead volume) and dV/dh [m^2] of a muscle at length h [m].

    d2 = sqrt(B^2 - h^2) / (pi n) (paper eq. 9) is clamped at 0 once h reaches the fibre length B.
    dV/dh is negative in the working range; it is the (negative) effective area of the virtual-work law.
    """
    d1 = P[I_D1]
    root = math.sqrt(max(P[I_FIBRE2] - h * h, 0.0))
    d2 = root * P[I_INV_PIN]
    dd2 = -h * P[I_INV_PIN] / root if root > 0.0 else 0.0
    k = math.pi / 60.0
    poly = 3.0 * d1 * d1 + 4.0 * d1 * d2 + 8.0 * d2 * d2
    return k * h * poly + P[I_V_DEAD], k * (poly + h * (4.0 * d1 + 16.0 * d2) * dd2)


@inline
def force(p, dv_dh, hdot, P):
    """Pull force [N] at absolute pressure p [Pa], dV/dh [m^2] and length rate hdot [m/s]; never < 0.

    Zero at or below the threshold pressure and past the zero-force contraction (dV/dh >= 0), whatever
    hdot: a slack muscle neither pulls nor damps. The damping term is bounded by the pressure term,
    |c hdot| <= s (p - p_atm - p_th) (-dV/dh), which keeps the force continuous at the threshold.
    """
    dp = p - P[I_P_ATM] - P[I_P_TH]
    if dp <= 0.0 or dv_dh >= 0.0:
        return 0.0
    f_p = P[I_F_SCALE] * dp * (-dv_dh)
    f_c = P[I_C_MUSCLE] * hdot
    return f_p + min(max(f_c, -f_p), f_p)


@inline
def length(i, theta1, theta2, P):
    """Length [m] of muscle i (0..3 = A, B, C, D) at joint angles theta1, theta2 [rad]."""
    return P[I_H_OFFSET + i] + P[I_H_SLOPE + i] * (theta2 if i < 2 else theta1)


@inline
def length_rate_per_joint_rate(i, P):
    """dh_i/dtheta [m/rad] of muscle i on its own joint (constant for a pulley)."""
    return P[I_H_SLOPE + i]
