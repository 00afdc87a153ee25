"""Numba fast path of the paper's two fuzzy controllers (issue 4, speed): one compiled loop over rows.

The numpy classes of ``agents.fuzzy`` stay the reference (checked against scikit-fuzzy); the kernels
here compute the same thing per observation row with no allocation inside the loop:

- both joints' memberships of e and e_dot: the formulas of ``FivePartition.memberships`` (tanh-based
  shoulders, triangles), in the same order of float operations;
- the rule strengths (AND = min or product, as ``rule_strengths``): at most two neighbouring sets of
  each input are non-zero (``_pair``), so only 2 x 2 of the 25 rules can fire;
- then either ``valve_bits_kernel``: Table 1's bit vote exactly as ``BinaryVoteInference`` decides it
  (bit m is 1 when sum(w, bit set) >= sum(w, bit clear) and sum(w, bit set) > 0; ties -> 1, nothing
  fired -> 0), or ``pressure_kernel``: Table 2's Mamdani centroid on ``MamdaniInference``'s grid, output
  sets and trapezoid weights (per output set the max strength of its rules W_k, agg(y) = max_k
  min(W_k, mu_k(y)) built segment by segment, then (w_moment . agg) / max(w_area . agg, eps) summed in
  grid order with a multiply and an add per point, as numpy's einsum loop does).

Differences from the reference, all at the level of float64 rounding: the shoulders' tanh is libm's
(numpy's SIMD tanh may differ by one ulp), and the vote's sums are taken rule by rule in order (the
reference's are a BLAS product). Zero strengths / zero aggregated values are skipped, which is exact.
Results do not depend on the batch size: every row (every lane of a pressure block) goes through the
same operations in the same order. Compiled with ``cache=True`` (no fast-math, so no fused
multiply-adds or reassociation) and error_model="numpy" (no zero-division checks; none can occur).

The constant tables come from the reference objects (``partition_constants``, ``vote_table``,
``mamdani_tables``), so grid, output memberships and weights are exactly the reference's.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from agents.fuzzy import BinaryVoteInference, FivePartition, MamdaniInference
from pam_gym.jit import allocating_kernel, kernel

_EPS = float(np.finfo(np.float64).eps)


class MamdaniTables(NamedTuple):
    """What ``pressure_kernel`` needs of a ``MamdaniInference`` (all read-only, C-contiguous)."""

    rule_set: np.ndarray  # (25,) intp: output set 0..4 concluded by rule 5 i + j
    segment: np.ndarray  # (G,) intp: k such that only output sets k, k + 1 are non-zero at grid point y
    curves: np.ndarray  # (G, 4) float64: mu_k(y), mu_k+1(y), moment weight, area weight


def partition_constants(part: FivePartition) -> np.ndarray:
    """(4,) float64 [shoulder_centre, half slope, tanh at the flank's foot, tanh span] of a unit partition.

    The kernels take inputs already in units of r, so ``part.range_`` must be 1 (``agents.paper_rules``
    divides by the ranges itself, as the reference does before calling the unit partition).
    """
    if not isinstance(part, FivePartition) or part.range_ != 1.0:
        raise ValueError(f"the kernels need a FivePartition with range_ 1, got {part!r}")
    return np.array([part.shoulder_centre, part._half_slope, part._t_low, part._t_span])


def vote_table(vote: BinaryVoteInference) -> np.ndarray:
    """(25, n_bits) uint8: bit m of rule 5 i + j's cell."""
    return np.ascontiguousarray(vote.table.reshape(25, -1))


def mamdani_tables(mamdani: MamdaniInference) -> MamdaniTables:
    """The rule -> set map, the grid's segments, sampled output sets and centroid weights of ``mamdani``."""
    grid_size = mamdani.grid.size
    segment = np.full(grid_size, -1, dtype=np.intp)
    curves = np.zeros((grid_size, 4))
    for k, points, mu_falling, mu_rising in mamdani._segments:
        segment[points] = k
        curves[points, 0] = mu_falling[:, 0]
        curves[points, 1] = mu_rising[:, 0]
    if (segment < 0).any():  # impossible for a FivePartition output
        raise ValueError("every grid point must lie in a segment of two neighbouring output sets")
    curves[:, 2:] = mamdani._weights.T
    rule_set = np.ascontiguousarray((mamdani.table.ravel() + 2).astype(np.intp))
    for arr in (rule_set, segment, curves):
        arr.flags.writeable = False
    return MamdaniTables(rule_set, segment, curves)


@kernel
def _shoulder(v: float, centre: float, half_slope: float, t_low: float, t_span: float) -> float:
    """S(v) of ``FivePartition``: exactly 0 for v <= 1/2 and 1 for v >= 1, as the reference gives there."""
    if v <= 0.5:
        return 0.0
    if v >= 1.0:
        return 1.0
    return (math.tanh((v - centre) * half_slope) - t_low) / t_span


@kernel
def _pair(u: float, centre: float, half_slope: float, t_low: float, t_span: float) -> tuple[int, float, float]:
    """(k, mu_k, mu_k+1) of u (in units of r): the only two sets that can be non-zero, k in 0..3.

    k = 0 (NB, NS) for u <= -1/2, 1 (NS, Z) for -1/2 < u < 0, 2 (Z, PS) for 0 <= u < 1/2, 3 (PS, PB)
    for u >= 1/2; the other three sets are exactly 0 there (the partition's property, which the
    formulas give exactly in float64 too). The values are ``FivePartition.memberships``' own
    operations: with the shoulder s = S(|u|) (= NB for u < 0, PB for u >= 0, as -u = |u| exactly),
    the neighbouring triangle max(min(|2u|, 1 - s), 0) (NS or PS) and Z = max(1 - |2u|, 0). Written
    with selects rather than branches (the signs of real errors are unpredictable); scalars only,
    since an array argument would cost a reference-count update per call.
    """
    v = abs(u)
    doubled = 2.0 * v
    s = _shoulder(v, centre, half_slope, t_low, t_span)
    inner = max(min(doubled, 1.0 - s), 0.0)
    outer = s if v >= 0.5 else max(1.0 - doubled, 0.0)  # NB / PB, or Z (the other is 0 there)
    k = (u > -0.5) + (u >= 0.0) + (u >= 0.5)
    if k % 2 == 0:
        return k, outer, inner
    return k, inner, outer


@kernel
def _and(a: float, b: float, product: bool) -> float:
    return a * b if product else min(a, b)


@kernel
def valve_bits_kernel(e, e_dot, mul, e_div, edot_div, part, product, votes, columns, out):
    """Table-1 vote per joint of each row, written as bits into ``out`` (N, C) (any integer dtype).

    Args:
        e, e_dot: (N, 2) float64 errors and rates of joints 1, 2.
        mul: (M, 4) float64, M = 1 or N: row n's inputs are u = (e[n, j] * mul[n or 0, j]) / e_div and
            (e_dot[n, j] * mul[n or 0, 2 + j]) / edot_div (the scalings of the agents / paper_rules).
        e_div, edot_div: scalar divisors (ranges) of e, e_dot.
        part: ``partition_constants`` of the unit input partition.
        product: AND is the product (else min).
        votes: (25, n_bits) ``vote_table``.
        columns: (2, n_bits) intp: out column of joint j's bit m, or -1 to drop it.
        out: (N, C) preallocated; columns not named in ``columns`` are set to 0.

    Only the 2 x 2 rules of the non-zero sets can fire; they are summed in rule order (5 i + j), as a
    sum over all 25 rules in order would be (adding the others' zeros changes nothing).
    """
    n_rows = e.shape[0]
    per_row = mul.shape[0] > 1
    n_bits = votes.shape[1]
    c, h, t0, ts = part[0], part[1], part[2], part[3]
    for n in range(n_rows):
        r = n if per_row else 0
        for col in range(out.shape[1]):
            out[n, col] = 0
        for j in range(2):
            ka, a0, a1 = _pair((e[n, j] * mul[r, j]) / e_div, c, h, t0, ts)
            kb, b0, b1 = _pair((e_dot[n, j] * mul[r, 2 + j]) / edot_div, c, h, t0, ts)
            w00 = _and(a0, b0, product)
            w01 = _and(a0, b1, product)
            w10 = _and(a1, b0, product)
            w11 = _and(a1, b1, product)
            r00 = 5 * ka + kb
            r10 = r00 + 5
            for m in range(n_bits):
                col = columns[j, m]
                if col < 0:
                    continue
                pro = 0.0
                con = 0.0
                for rule, w in ((r00, w00), (r00 + 1, w01), (r10, w10), (r10 + 1, w11)):
                    if votes[rule, m]:
                        pro += w
                    else:
                        con += w
                out[n, col] = 1 if (pro >= con and pro > 0.0) else 0


#: Rows per block of ``pressure_kernel``: the centroid sums run over the block's 2 x ROWS lanes at once.
PRESSURE_BLOCK_ROWS = 16


@kernel
def _set_strengths(ka, a0, a1, kb, b0, b1, product, rule_set, w_set, lane):
    """w_set[:, lane] = W_0..W_4 (max strength of the fired rules concluding each set, else 0), W_5 = 0.

    Returns (first, last) output set fired (last < 0 if nothing fired). Only the 2 x 2 rules of the
    non-zero input sets can fire; the others' strengths are 0 and cannot raise a max of values >= 0.
    """
    for k in range(6):
        w_set[k, lane] = 0.0
    r00 = 5 * ka + kb
    k_lo = 5
    k_hi = -1
    for q in range(4):
        a = a0 if q < 2 else a1
        b = b0 if q % 2 == 0 else b1
        w = _and(a, b, product)
        k = rule_set[r00 + 5 * (q // 2) + q % 2]
        w_set[k, lane] = max(w_set[k, lane], w)
        fired = w > 0.0
        k_lo = min(k_lo, k if fired else 5)
        k_hi = max(k_hi, k if fired else -1)
    return k_lo, k_hi


@allocating_kernel
def pressure_kernel(e, e_dot, mul, e_div, edot_div, part, product, rule_set, segment, curves, sign, scale, bound, out):
    """Table-2 Mamdani centroid M per joint of each row: out[n, j] = clip((M sign[j]) scale[., j], +-bound).

    Args:
        e, e_dot, mul, e_div, edot_div, part, product: as ``valve_bits_kernel``.
        rule_set, segment, curves: ``mamdani_tables`` of the reference ``MamdaniInference``.
        sign: (2,) float64 factor per joint (e.g. [-1, 1]).
        scale: (M, 2) float64, M = 1 or N: per-row factor per joint, applied after ``sign``.
        bound: clip bound (inf for none).
        out: (N, 2) preallocated float64 or float32.

    Each (row, joint) is a lane; the rows are taken in blocks of ``PRESSURE_BLOCK_ROWS``, and for each
    grid point y the block's lanes are updated together (a loop the compiler vectorises). A lane's
    centroid sums are still taken in grid order with a separate multiply and add per point (no fused
    multiply-add: numba's default), as numpy's einsum loop does, so they match the reference bitwise
    whatever the block. Output set k is non-zero only on the segments k - 1 and k (between the peaks
    of sets k - 1 and k + 1), so outside the segments next to a set fired in the block agg = 0
    exactly for every lane; those points are skipped (the reference adds 0 there), as are a lane's
    zero terms inside them in effect (adding 0 changes nothing).
    """
    n_rows = e.shape[0]
    per_row = scale.shape[0] > 1
    per_row_mul = mul.shape[0] > 1
    grid_size = segment.shape[0]
    c, h, t0, ts = part[0], part[1], part[2], part[3]
    lanes = 2 * PRESSURE_BLOCK_ROWS
    w_set = np.zeros((6, lanes))  # [set, lane]; row 5 stays 0 (segment 4 does not exist)
    moment = np.zeros(lanes)
    area = np.zeros(lanes)
    seg_start = np.full(6, grid_size)  # first grid point of segment s (grid_size if none)
    seg_stop = np.zeros(6, dtype=np.intp)  # one past its last
    for y in range(grid_size - 1, -1, -1):
        seg_start[segment[y]] = y
    for y in range(grid_size):
        seg_stop[segment[y]] = y + 1
    for n0 in range(0, n_rows, PRESSURE_BLOCK_ROWS):
        used = 2 * min(PRESSURE_BLOCK_ROWS, n_rows - n0)
        k_lo = 5
        k_hi = -1
        for lane in range(used):
            n = n0 + lane // 2
            j = lane % 2
            r = n if per_row_mul else 0
            ka, a0, a1 = _pair((e[n, j] * mul[r, j]) / e_div, c, h, t0, ts)
            kb, b0, b1 = _pair((e_dot[n, j] * mul[r, 2 + j]) / edot_div, c, h, t0, ts)
            lo, hi = _set_strengths(ka, a0, a1, kb, b0, b1, product, rule_set, w_set, lane)
            if hi >= 0:
                k_lo = min(k_lo, lo)
                k_hi = max(k_hi, hi)
        for lane in range(used, lanes):  # lanes past the last row: nothing fired
            for k in range(6):
                w_set[k, lane] = 0.0
        for lane in range(lanes):
            moment[lane] = 0.0
            area[lane] = 0.0
        y_start = grid_size
        y_stop = 0
        for seg in range(max(k_lo - 1, 0), min(k_hi, 4) + 1):
            y_start = min(y_start, seg_start[seg])
            y_stop = max(y_stop, seg_stop[seg])
        for y in range(y_start, y_stop):
            k = segment[y]
            falling = curves[y, 0]
            rising = curves[y, 1]
            w_moment = curves[y, 2]
            w_area = curves[y, 3]
            for lane in range(lanes):  # a constant trip count: unrolled and vectorised
                low = w_set[k, lane]
                low = low if low < falling else falling
                high = w_set[k + 1, lane]
                high = high if high < rising else rising
                agg = low if low > high else high
                moment[lane] += w_moment * agg
                area[lane] += w_area * agg
        for lane in range(used):
            n = n0 + lane // 2
            j = lane % 2
            value = ((moment[lane] / max(area[lane], _EPS)) * sign[j]) * scale[n if per_row else 0, j]
            out[n, j] = min(max(value, -bound), bound)
