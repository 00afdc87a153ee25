"""Vectorised fuzzy inference with five linguistic sets per variable (pure numpy, DESIGN 5).

Three pieces, composed by `agents.paper_rules`:

- `FivePartition`: the sets NB, NS, Z, PS, PB on a symmetric range [-r, r]; memberships (N,) -> (N, 5).
- `rule_strengths`: firing strengths (N, 5, 5) of the 25 rules "if a is A_i and b is B_j" (AND = min or
  product); row i = set of the first input, column j = set of the second.
- Two rule tables over those strengths: `MamdaniInference` (one crisp output, paper Table 2) and
  `BinaryVoteInference` (a vector of bits per cell, paper Table 1).

Everything that does not depend on the inputs (grids, sampled output sets, centroid weights, vote
matrices) is built once in the constructors; a call is a fixed sequence of numpy array operations.
Set order everywhere: NB, NS, Z, PS, PB (index 0..4); a rule table's crisp entries use -2..2 for them.
"""

from __future__ import annotations

import numpy as np

SET_NAMES = ("NB", "NS", "Z", "PS", "PB")
AND_OPS = ("min", "product")


class FivePartition:
    """Five fuzzy sets NB, NS, Z, PS, PB on [-r, r]: triangles inside, logistic-sigmoid shoulders outside.

    With u = x / r, a logistic sigma(v) = 1 / (1 + exp(-k (v - c))) (centre c = `shoulder_centre`,
    slope k = `shoulder_slope`, both in units of r) and its normalisation to the flank [1/2, 1],

        S(v) = (sigma(clip(v, 1/2, 1)) - sigma(1/2)) / (sigma(1) - sigma(1/2)),

    which is 0 for v <= 1/2, rises along the sigmoid to exactly 1 at v = 1 and stays 1 beyond, the sets are

        NB(x) = S(-u)                              PB(x) = S(u)
        NS(x) = max(0, min(-2u, 1 - NB(x)))        PS(x) = max(0, min(2u, 1 - PB(x)))
        Z(x)  = max(0, 1 - 2|u|).

    So NS, Z, PS peak (value 1) at -r/2, 0, r/2 with feet at the neighbouring peaks; their flanks between
    the centre and +-r/2 are straight (triangles), and the flanks that meet a shoulder are 1 - shoulder.
    At every x exactly two neighbouring sets can be non-zero and the memberships sum to 1 (partition of
    unity); NB and PB are exactly 1 for x <= -r and x >= r. The sigmoid is evaluated as
    (1 + tanh(k (v - c) / 2)) / 2, which cannot overflow for any slope.

    Args:
        range_: r > 0, in the units of the variable (e.g. rad for an angle error).
        shoulder_centre: c in (1/2, 1): where the shoulder's sigmoid is centred, as a fraction of r.
            Default 0.75 (half-way between the PS peak and r), which makes the shoulder point-symmetric
            about (0.75 r, 1/2).
        shoulder_slope: k > 0 per unit of x / r. Default 10; k -> 0 gives a straight (triangular)
            flank, large k a step at c r.
    """

    def __init__(self, range_: float, shoulder_centre: float = 0.75, shoulder_slope: float = 10.0) -> None:
        self.range_ = _positive_float(range_, "range_")
        centre = float(shoulder_centre)
        if not 0.5 < centre < 1.0:
            raise ValueError(f"shoulder_centre must lie in (0.5, 1), got {shoulder_centre!r}")
        self.shoulder_centre = centre
        self.shoulder_slope = _positive_float(shoulder_slope, "shoulder_slope")
        self.peaks = self.range_ * np.array([-1.0, -0.5, 0.0, 0.5, 1.0])
        self._half_slope = 0.5 * self.shoulder_slope
        t_low, t_high = np.tanh(self._half_slope * (np.array([0.5, 1.0]) - centre))
        self._t_low = t_low
        self._t_span = t_high - t_low

    def memberships(self, x: np.ndarray) -> np.ndarray:
        """Memberships (N, 5) float64 in column order NB, NS, Z, PS, PB of x (N,) in the units of r."""
        u = _finite_array(x, "x", ndim=1) / self.range_
        towards = np.stack((-u, u), axis=1)  # (N, 2): signed distance towards the NB side, the PB side
        shoulders = (np.tanh(self._half_slope * (np.clip(towards, 0.5, 1.0) - self.shoulder_centre))
                     - self._t_low) / self._t_span
        out = np.empty((u.size, 5))
        out[:, 0::4] = shoulders
        out[:, 1::2] = np.maximum(0.0, np.minimum(2.0 * towards, 1.0 - shoulders))
        out[:, 2] = np.maximum(0.0, 1.0 - 2.0 * np.abs(u))
        return out


def rule_strengths(mu_row: np.ndarray, mu_col: np.ndarray, and_op: str = "min") -> np.ndarray:
    """Firing strengths (N, 5, 5) of rule (i, j) = "row input is set i AND column input is set j".

    Args:
        mu_row, mu_col: memberships (N, 5) of the two inputs (e.g. error e, error rate e_dot).
        and_op: "min" (Mamdani's AND, default) or "product".
    """
    if and_op not in AND_OPS:
        raise ValueError(f"and_op must be one of {AND_OPS}, got {and_op!r}")
    mu_row = np.asarray(mu_row, dtype=np.float64)
    mu_col = np.asarray(mu_col, dtype=np.float64)
    if mu_row.ndim != 2 or mu_row.shape[1] != 5 or mu_col.shape != mu_row.shape:
        raise ValueError(f"mu_row and mu_col must both have shape (N, 5), got {mu_row.shape} and {mu_col.shape}")
    if and_op == "min":
        return np.minimum(mu_row[:, :, None], mu_col[:, None, :])
    return mu_row[:, :, None] * mu_col[:, None, :]


class MamdaniInference:
    """Mamdani inference for one crisp output: min implication, max aggregation, centroid on a grid.

    Rule (i, j) concludes output set `table[i, j] + 2` (entries -2..2 = NB..PB) of `output`, which is
    sampled once on `grid` = n_grid points evenly spaced over [-u_max, u_max] (u_max = output.range_).
    For strengths w (N, 5, 5) the aggregated output set on the grid is

        agg(y) = max over rules of min(w_ij, mu_{table[i, j]}(y)) = max_k min(W_k, mu_k(y)),
        W_k = max of w_ij over the rules concluding set k (0 if none),

    and the result is its centroid, computed like skfuzzy.defuzz(grid, agg, "centroid"): agg is taken as
    piecewise linear between grid points, so centroid = (agg @ moment_weights) / max(agg @ area_weights,
    eps) with fixed trapezoid weights (0 where nothing fires; a partition of unity on the inputs always
    fires some rule).

    agg is not formed point by point (N x n_grid work). Between the peaks of sets k and k+1 only those two
    output sets are non-zero, mu_k falls and mu_{k+1} rises, so agg there is max(min(W_k, mu_k),
    min(W_{k+1}, mu_{k+1})): a plateau W_k, then mu_k, then mu_{k+1}, then a plateau W_{k+1} (some parts
    possibly empty). The break points are found by binary search in the sampled mu's and the weighted
    sums over each part come from prefix sums, so a call costs O(N log n_grid) and gives the grid
    centroid up to rounding (~1e-15 relative).

    Args:
        table: (5, 5) ints in -2..2; row = set of the first input, column = set of the second.
        output: the output partition, defining u_max and the sets' shapes.
        n_grid: number of grid points, >= 2 (default 101: the five peaks lie on the grid).
    """

    def __init__(self, table: np.ndarray, output: FivePartition, n_grid: int = 101) -> None:
        table = np.asarray(table)
        if table.shape != (5, 5) or not np.issubdtype(table.dtype, np.integer) or np.abs(table).max() > 2:
            raise ValueError(f"table must be a (5, 5) integer array with entries in -2..2, got {table!r}")
        if isinstance(n_grid, bool) or not isinstance(n_grid, (int, np.integer)) or n_grid < 2:
            raise ValueError(f"n_grid must be an integer >= 2, got {n_grid!r}")
        self.table = table.copy()
        self.output = output
        self.grid = np.linspace(-output.range_, output.range_, int(n_grid))
        self.output_memberships = output.memberships(self.grid).T  # (5, n_grid)

        consequent = self.table.ravel() + 2
        self._rule_order = np.argsort(consequent, kind="stable")
        self._used_sets, self._group_starts = np.unique(consequent[self._rule_order], return_index=True)

        self._build_segments(_centroid_weights(self.grid))

    def _build_segments(self, weights: np.ndarray) -> None:
        """Per segment k (grid points where only sets k, k+1 can be non-zero): search keys, prefix sums."""
        mu = self.output_memberships
        segment = np.minimum(np.argmax(mu > 0.0, axis=0), 3)  # first non-zero set, NB..PS
        keys_falling, keys_rising, prefix, starts, prefix_starts, prefix_ends, crossings = ([] for _ in range(7))
        n_prefix = 0
        for k in range(4):
            points = np.flatnonzero(segment == k)
            falling, rising = mu[k, points], mu[k + 1, points]
            others = np.delete(mu[:, points], [k, k + 1], axis=0)
            if (others != 0.0).any() or (np.diff(falling) > 0).any() or (np.diff(rising) < 0).any():
                raise ValueError("output sets must form a partition with monotone flanks between peaks")
            w = weights[points]  # (L, 2): moment, area
            columns = np.concatenate((w, falling[:, None] * w, rising[:, None] * w), axis=1)
            prefix.append(np.vstack((np.zeros(6), np.cumsum(columns, axis=0))))
            # Offsets 2k keep the concatenated keys sorted, so one searchsorted serves all 4 segments.
            keys_falling.append(2.0 * k - falling)
            keys_rising.append(2.0 * k + rising)
            starts.append(points[0] if points.size else int(np.searchsorted(segment, k)))
            prefix_starts.append(n_prefix)
            n_prefix += points.size + 1
            prefix_ends.append(n_prefix - 1)
            crossings.append(np.count_nonzero(rising < falling))
        self._keys_falling = np.concatenate(keys_falling)
        self._keys_rising = np.concatenate(keys_rising)
        self._prefix = np.concatenate(prefix)  # (sum(L) + 4, 6): P[w], P[mu_k w], P[mu_k+1 w]
        self._segment_offset = 2.0 * np.arange(4)
        self._segment_start = np.array(starts)
        self._prefix_start = np.array(prefix_starts)
        self._prefix_end = self._prefix[prefix_ends]  # (4, 6): totals per segment
        self._crossing = np.array(crossings)

    def _set_strengths(self, strengths: np.ndarray) -> np.ndarray:
        """W (N, 5): for each output set, the max firing strength of the rules concluding it."""
        strengths = np.asarray(strengths, dtype=np.float64)
        if strengths.ndim != 3 or strengths.shape[1:] != (5, 5):
            raise ValueError(f"strengths must have shape (N, 5, 5), got {strengths.shape}")
        flat = strengths.reshape(-1, 25)[:, self._rule_order]
        out = np.zeros((flat.shape[0], 5))
        out[:, self._used_sets] = np.maximum.reduceat(flat, self._group_starts, axis=1)
        return out

    def __call__(self, strengths: np.ndarray) -> np.ndarray:
        """Crisp output (N,) in the units of u_max for rule strengths (N, 5, 5)."""
        w_sets = self._set_strengths(strengths)
        a, b = w_sets[:, :4], w_sets[:, 1:]  # (N, 4): strengths of the falling / rising set per segment
        offset, start = self._segment_offset, self._segment_start
        # Local indices in each segment (grid points counted from its start):
        plateau_a_end = np.searchsorted(self._keys_falling, offset - a, side="right") - start  # mu_k >= a
        falling_above_b = np.searchsorted(self._keys_falling, offset - b, side="left") - start  # mu_k > b
        rising_below_b = np.searchsorted(self._keys_rising, offset + b, side="left") - start  # mu_k+1 < b
        rising_below_a = np.searchsorted(self._keys_rising, offset + a, side="left") - start  # mu_k+1 < a
        # First point where min(b, mu_k+1) >= min(a, mu_k): from there on agg follows the rising side.
        cross = np.maximum(np.minimum(rising_below_a, self._crossing), np.where(b >= a, 0, falling_above_b))
        left = np.minimum(cross, plateau_a_end) + self._prefix_start
        right = np.maximum(cross, rising_below_b) + self._prefix_start
        cross += self._prefix_start
        p_left, p_cross, p_right = self._prefix[left], self._prefix[cross], self._prefix[right]  # (N, 4, 6)
        sums = (a[..., None] * p_left[..., 0:2]
                + p_cross[..., 2:4] - p_left[..., 2:4]
                + p_right[..., 4:6] - p_cross[..., 4:6]
                + b[..., None] * (self._prefix_end[:, 0:2] - p_right[..., 0:2])).sum(axis=1)  # (N, 2)
        return sums[:, 0] / np.maximum(sums[:, 1], np.finfo(np.float64).eps)


class BinaryVoteInference:
    """Rule table whose cells are bit vectors (paper Table 1), decided bit by bit by a weighted vote.

    Bit m of the output is 1 when the rules whose cell sets bit m carry at least half of the total
    firing strength, i.e. sum(w where bit set) / sum(w) >= 0.5, evaluated as
    sum(w where bit set) >= sum(w where bit clear) with sum(w where bit set) > 0. Edge cases:
    - a single fully fired cell (all other strengths 0) gives exactly that cell's bits;
    - an exact tie (e.g. two cells fired 0.5 each that disagree on a bit) gives 1, so bits that no cell
      sets together (e.g. a valve's in and out) can both be 1 on a tie; ties that hold only in exact
      arithmetic fall either way by float64 rounding;
    - if nothing fires (total 0; impossible for partition-of-unity inputs) every bit is 0.

    Args:
        table: (5, 5, n_bits) integers in {0, 1}; row = set of the first input, column = the second's.
    """

    def __init__(self, table: np.ndarray) -> None:
        table = np.asarray(table)
        if table.ndim != 3 or table.shape[:2] != (5, 5) or not np.isin(table, (0, 1)).all():
            raise ValueError(f"table must have shape (5, 5, n_bits) with entries 0 or 1, got {table!r}")
        self.table = table.astype(np.uint8)
        bits = self.table.reshape(25, -1).astype(np.float64)
        self.n_bits = bits.shape[1]
        self._votes = np.concatenate((bits, 1.0 - bits), axis=1)  # (25, 2 n_bits): for, against

    def __call__(self, strengths: np.ndarray) -> np.ndarray:
        """Bits (N, n_bits) uint8 for rule strengths (N, 5, 5)."""
        strengths = np.asarray(strengths, dtype=np.float64)
        if strengths.ndim != 3 or strengths.shape[1:] != (5, 5):
            raise ValueError(f"strengths must have shape (N, 5, 5), got {strengths.shape}")
        votes = strengths.reshape(-1, 25) @ self._votes
        pro, con = votes[:, : self.n_bits], votes[:, self.n_bits:]
        return ((pro >= con) & (pro > 0.0)).astype(np.uint8)


def _centroid_weights(grid: np.ndarray) -> np.ndarray:
    """(G, 2) weights so that agg @ w = (moment, area) of the piecewise-linear agg over grid (skfuzzy's)."""
    x, h = grid[:-1], np.diff(grid)
    weights = np.zeros((grid.size, 2))
    weights[:-1, 0] += h * (x / 2 + h / 6)
    weights[1:, 0] += h * (x / 2 + h / 3)
    weights[:-1, 1] += h / 2
    weights[1:, 1] += h / 2
    return weights


def _positive_float(value: float, name: str) -> float:
    """value as a float, or ValueError unless it is a finite real number > 0."""
    try:
        out = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}") from None
    if isinstance(value, bool) or not np.isfinite(out) or out <= 0.0:
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    return out


def _finite_array(value: np.ndarray, name: str, ndim: int) -> np.ndarray:
    """value as a float64 array with ndim dimensions and only finite entries, or ValueError."""
    try:
        out = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a real array, got {value!r}") from None
    if out.ndim != ndim:
        raise ValueError(f"{name} must have {ndim} dimension(s), got shape {out.shape}")
    if not np.isfinite(out).all():
        raise ValueError(f"{name} must be finite, got non-finite entries")
    return out
