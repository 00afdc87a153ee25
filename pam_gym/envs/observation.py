"""Observation layout of PamArm: indices, scales, and decoding for controllers.

The observation is a float32 vector of length ``obs_size(n_lookahead)``, every entry scaled to order 1:

=========  ==========================================  =====================================
index      quantity                                    scaling
=========  ==========================================  =====================================
0, 1       joint angles theta1, theta2                 (theta - mid) / half_range of the limits
2, 3       joint rates omega1, omega2                  omega / OMEGA_SCALE_RAD_S
4, 5       desired angles theta1_d, theta2_d           as the angles
6, 7       desired rates omega1_d, omega2_d            as the rates
8, 9       tracking errors theta_d - theta             e / ERROR_SCALE_RAD
10..13     muscle pressures A, B, C, D                 gauge / max working pressure (0..1)
14, 15     fine tracking errors theta_d - theta        asinh(e / FINE_ERROR_RAD) / 2
16..       look-ahead desired angles at t + k steps,   as the angles, pairs (theta1_d, theta2_d)
           for each k of ``lookahead_steps``
last       time left in the task                       1 at reset, 0 at the task's end
=========  ==========================================  =====================================

Measured quantities (angles, rates, pressures) carry the sensor noise and quantisation options; errors
are computed from the measured angles. Every entry is clipped to [-OBS_BOUND, OBS_BOUND].

The errors appear twice. The linear pair (e / 0.05 rad) is what controllers decode
(:func:`tracking_error`). The fine pair, a signed logarithm (asinh), resolves every scale a tracking
controller works at: 0.01 deg reads 0.44, 0.1 deg 1.5, 1 deg 2.6, 10 deg 3.8 and 100 deg 5.0, where
the linear pair reads 0.0035 at 0.01 deg, below what a network trained on it can tell from zero
(the precise controllers reach 0.02 deg RMS).
"""

from __future__ import annotations

import numpy as np

from pam_gym.sim.params import ArmParams

THETA_MIN_RAD = np.radians(ArmParams().theta_min_deg)  # the default arm's (the paper's) joint limits
THETA_MAX_RAD = np.radians(ArmParams().theta_max_deg)
THETA_MID_RAD = 0.5 * (THETA_MIN_RAD + THETA_MAX_RAD)
THETA_HALF_RANGE_RAD = 0.5 * (THETA_MAX_RAD - THETA_MIN_RAD)
OMEGA_SCALE_RAD_S = 2.0  # the paper's motion peaks near 0.8 rad/s
ERROR_SCALE_RAD = 0.05  # about 3 deg
FINE_ERROR_RAD = float(np.radians(0.01))  # where the fine error's asinh turns from linear to logarithmic
OBS_BOUND = 10.0

#: First index of each block (the features kernel writes through these; the slices below read).
I_ANGLES, I_RATES, I_DESIRED_ANGLES, I_DESIRED_RATES, I_ERRORS, I_PRESSURES, I_FINE_ERRORS = 0, 2, 4, 6, 8, 10, 14
LOOKAHEAD_START = 16
TIME_LEFT = -1  # the last entry, whatever the number of look-ahead points
ANGLES = slice(I_ANGLES, I_ANGLES + 2)
RATES = slice(I_RATES, I_RATES + 2)
DESIRED_ANGLES = slice(I_DESIRED_ANGLES, I_DESIRED_ANGLES + 2)
DESIRED_RATES = slice(I_DESIRED_RATES, I_DESIRED_RATES + 2)
ERRORS = slice(I_ERRORS, I_ERRORS + 2)
PRESSURES = slice(I_PRESSURES, I_PRESSURES + 4)
FINE_ERRORS = slice(I_FINE_ERRORS, I_FINE_ERRORS + 2)


def obs_size(n_lookahead: int) -> int:
    """Length of the observation vector with ``n_lookahead`` look-ahead points."""
    return LOOKAHEAD_START + 2 * n_lookahead + 1


def tracking_error(obs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Decode (e, e_dot) = (theta_d - theta [rad], omega_d - omega [rad/s]), each (N, 2), from obs (N, D)."""
    obs = np.asarray(obs, dtype=np.float64)
    e = obs[:, ERRORS] * ERROR_SCALE_RAD
    e_dot = (obs[:, DESIRED_RATES] - obs[:, RATES]) * OMEGA_SCALE_RAD_S
    return e, e_dot


def fine_error(e):
    """The fine error feature of joint errors e [rad] (any shape): asinh(e / FINE_ERROR_RAD) / 2."""
    return np.arcsinh(np.asarray(e, dtype=np.float64) / FINE_ERROR_RAD) / 2.0
