"""The one decorator every compiled function uses.

``error_model="numpy"``: a division by zero gives inf/nan (caught by the integrator's
finite checks) instead of a Python exception, which spares a branch on every division in
the hot loop. No ``fastmath``: results must be bit-identical from run to run and follow
IEEE semantics so a NaN is seen.
"""
from numba import njit

kernel = njit(cache=True, error_model="numpy")
inline_kernel = njit(cache=True, error_model="numpy", inline="always")
