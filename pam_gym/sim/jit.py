"""The one numba configuration every physics kernel compiles with.

``error_model="numpy"`` drops Python's zero-division checks from the hot loop (divisions by a
volume, a determinant or a pressure that the physics keeps positive); ``cache=True`` stores machine
code beside the sources so later processes start fast.
"""

from numba import njit

kernel = njit(cache=True, error_model="numpy")
parallel_kernel = njit(cache=True, error_model="numpy", parallel=True)
