"""The numba configurations every physics kernel compiles with.

``error_model="numpy"`` drops Python's zero-division checks from the hot loop (divisions by a
volume, a determinant or a pressure that the physics keeps positive); ``cache=True`` stores machine
code beside the sources so later processes start fast. The small scalar helpers (``inline``) are
inlined into their callers at numba's IR level: called through a function boundary, their argument
passing costs more than their arithmetic.
"""

from numba import njit

inline = njit(cache=True, error_model="numpy", inline="always")
kernel = njit(cache=True, error_model="numpy")
parallel_kernel = njit(cache=True, error_model="numpy", parallel=True)
