"""Static equilibrium: the muscle pressures that hold the arm still at a given pose (DESIGN 3.3).

With the arm at rest, joint 2 balances when r2 (F_A - F_B) = G2 and joint 1 when
r1 (F_C - F_D) + spring = G1. The antagonists' pressures pB and pC are given (they set the
co-contraction, and in the paper's valve case they stay constant); pA and pD follow by inverting the
muscle law F = s (p - p_atm - p_th) (-dV/dh).
"""

from __future__ import annotations

import numpy as np

from . import muscle
from .dynamics import gravity_torques, spring_torque
from .params import I_F_SCALE, I_P_ATM, I_P_TH, I_R1, I_R2


def _pressure_for_force(i: int, f_n: float, theta1: float, theta2: float, P: np.ndarray) -> float:
    area = -muscle.geometry(muscle.length(i, theta1, theta2, P), P)[1] * P[I_F_SCALE]
    if area <= 0.0:
        raise ValueError(f"muscle {'ABCD'[i]} is past its zero-force contraction at this pose")
    return P[I_P_ATM] + P[I_P_TH] + f_n / area


def holding_pressures(P: np.ndarray, q: np.ndarray, p_b_pa: float, p_c_pa: float) -> np.ndarray:
    """Absolute pressures (pA, pB, pC, pD) [Pa], shape (4,), that hold the arm at rest at q (2,) [rad].

    P is one packed parameter row (N_PARAMS,); pB and pC [Pa abs] are given and must be at or above the
    force threshold. Raises ValueError when no non-negative muscle force can hold the pose.
    """
    theta1, theta2 = float(q[0]), float(q[1])
    g1, g2 = gravity_torques(np.cos(theta1), np.cos(theta1 + theta2), P)
    f_b = muscle.force(p_b_pa, muscle.geometry(muscle.length(1, theta1, theta2, P), P)[1], 0.0, P)
    f_c = muscle.force(p_c_pa, muscle.geometry(muscle.length(2, theta1, theta2, P), P)[1], 0.0, P)
    f_a = f_b + g2 / P[I_R2]
    f_d = f_c + (spring_torque(theta1, P) - g1) / P[I_R1]
    for name, f in (("A", f_a), ("D", f_d)):
        if f < 0.0:
            raise ValueError(f"muscle {name} would have to push ({f:.1f} N) to hold q = {q}: raise the "
                             "antagonist pressures")
    return np.array([_pressure_for_force(0, f_a, theta1, theta2, P), p_b_pa, p_c_pa,
                     _pressure_for_force(3, f_d, theta1, theta2, P)])
