"""Aerodynamic table model of Eq. 9-12 and its inverse for the alpha command (Eq. 24).

The table is a ``(4, n_mach, n_alpha)`` float array ``aero_table`` with layers, in order,
``C_X0``, ``C_Z0``, ``dC_X/d(delta_sb)`` and ``dC_Z/d(delta_sb)``; the speedbrake slopes are per
*radian* here (the CSV files carry them per degree and ``model`` converts).  Grids are strictly
increasing Mach numbers and angles of attack in radians.

Outside the grid the coefficients are held at the edge values (no extrapolation).  That is the
defined, tested out-of-grid behaviour: a table cannot invent lift beyond the data, and the alpha
limits of the vehicle keep the flown alpha inside the grid anyway.
"""

import math

import numpy as np
from numba import njit

CX0 = 0
CZ0 = 1
DCX_DSB = 2
DCZ_DSB = 3

ALPHA_OK = 0
ALPHA_ABOVE_REACH = 1
"""The commanded lift exceeds the lift at ``alpha_max``; ``alpha_max`` is returned."""
ALPHA_BELOW_REACH = 2
"""The commanded lift is below the lift at ``alpha_min``; ``alpha_min`` is returned."""


@njit(cache=True, error_model="numpy")
def grid_position(grid: np.ndarray, x: float) -> tuple[int, float]:
    """Cell index and fraction of ``x`` on a strictly increasing grid, clamped to the edges."""
    n = grid.shape[0]
    if x <= grid[0]:
        return 0, 0.0
    if x >= grid[n - 1]:
        return n - 2, 1.0
    lo = 0
    hi = n - 1
    while hi - lo > 1:  # bisection: grids are short, so this is a handful of compares
        mid = (lo + hi) // 2
        if grid[mid] <= x:
            lo = mid
        else:
            hi = mid
    return lo, (x - grid[lo]) / (grid[lo + 1] - grid[lo])


@njit(cache=True, error_model="numpy")
def _bilinear(layer: int, table: np.ndarray, i: int, ti: float, j: int, tj: float) -> float:
    c00 = table[layer, i, j]
    c01 = table[layer, i, j + 1]
    c10 = table[layer, i + 1, j]
    c11 = table[layer, i + 1, j + 1]
    return (1.0 - ti) * ((1.0 - tj) * c00 + tj * c01) + ti * ((1.0 - tj) * c10 + tj * c11)


@njit(cache=True, error_model="numpy")
def body_coefficients(
    mach: float,
    alpha_rad: float,
    dsb_rad: float,
    mach_grid: np.ndarray,
    alpha_grid_rad: np.ndarray,
    aero_table: np.ndarray,
) -> tuple[float, float]:
    """Body-axis force coefficients ``C_X`` and ``C_Z`` (Eq. 9-10)."""
    i, ti = grid_position(mach_grid, mach)
    j, tj = grid_position(alpha_grid_rad, alpha_rad)
    cx = _bilinear(CX0, aero_table, i, ti, j, tj) + _bilinear(DCX_DSB, aero_table, i, ti, j, tj) * dsb_rad
    cz = _bilinear(CZ0, aero_table, i, ti, j, tj) + _bilinear(DCZ_DSB, aero_table, i, ti, j, tj) * dsb_rad
    return cx, cz


@njit(cache=True, error_model="numpy")
def coefficient_layers(
    mach: float, alpha_rad: float, mach_grid: np.ndarray, alpha_grid_rad: np.ndarray, aero_table: np.ndarray
) -> tuple[float, float, float, float]:
    """The four table layers (C_X0, C_Z0 and the speedbrake slopes) at one (Mach, alpha): one
    grid search for callers that need the coefficients at several deflections."""
    i, ti = grid_position(mach_grid, mach)
    return coefficient_layers_in_mach_cell(i, ti, alpha_rad, alpha_grid_rad, aero_table)


@njit(cache=True, error_model="numpy")
def coefficient_layers_in_mach_cell(
    i: int, ti: float, alpha_rad: float, alpha_grid_rad: np.ndarray, aero_table: np.ndarray
) -> tuple[float, float, float, float]:
    """``coefficient_layers`` with the Mach cell ``(i, ti)`` of ``grid_position`` already found:
    for root finds in alpha at one flight condition (the Mach search is done once, not per try)."""
    j, tj = grid_position(alpha_grid_rad, alpha_rad)
    return (
        _bilinear(CX0, aero_table, i, ti, j, tj),
        _bilinear(CZ0, aero_table, i, ti, j, tj),
        _bilinear(DCX_DSB, aero_table, i, ti, j, tj),
        _bilinear(DCZ_DSB, aero_table, i, ti, j, tj),
    )


@njit(cache=True, error_model="numpy")
def lift_drag_coefficients(
    mach: float,
    alpha_rad: float,
    dsb_rad: float,
    mach_grid: np.ndarray,
    alpha_grid_rad: np.ndarray,
    aero_table: np.ndarray,
) -> tuple[float, float]:
    """Lift and drag coefficients ``C_L``, ``C_D`` rotated from body axes (Eq. 11-12)."""
    cx, cz = body_coefficients(mach, alpha_rad, dsb_rad, mach_grid, alpha_grid_rad, aero_table)
    sa = math.sin(alpha_rad)
    ca = math.cos(alpha_rad)
    return cx * sa - cz * ca, -cx * ca - cz * sa


@njit(cache=True, error_model="numpy")
def alpha_for_lift_coefficient(
    cl_cmd: float,
    mach: float,
    dsb_rad: float,
    cl_scale: float,
    mach_grid: np.ndarray,
    alpha_grid_rad: np.ndarray,
    aero_table: np.ndarray,
    alpha_min_rad: float,
    alpha_max_rad: float,
    alpha_guess_rad: float,
) -> tuple[float, int]:
    """Angle of attack whose (scaled) lift coefficient equals ``cl_cmd`` (Eq. 24).

    Solved by the secant method of the paper, safeguarded by bracketing (regula falsi step when
    a secant step leaves the bracket), because the table is only piecewise linear in alpha.

    Parameters
    ----------
    cl_cmd : float
        Commanded lift coefficient.
    cl_scale : float
        Factor on the table's C_L (the in-flight correction Z_L/D * Z_D of Eq. 45, or 1).
    alpha_min_rad, alpha_max_rad : float
        Search interval (the vehicle's alpha limits).  Lift must be increasing in alpha on it.
    alpha_guess_rad : float
        Warm start, normally the previous command.

    Returns
    -------
    alpha_rad : float
        The solution, or the interval end nearer to the unreachable command.
    status : int
        ``ALPHA_OK``, ``ALPHA_ABOVE_REACH`` or ``ALPHA_BELOW_REACH``.
    """
    lo = alpha_min_rad
    hi = alpha_max_rad
    cl_lo, _ = lift_drag_coefficients(mach, lo, dsb_rad, mach_grid, alpha_grid_rad, aero_table)
    cl_hi, _ = lift_drag_coefficients(mach, hi, dsb_rad, mach_grid, alpha_grid_rad, aero_table)
    f_lo = cl_lo * cl_scale - cl_cmd
    f_hi = cl_hi * cl_scale - cl_cmd
    if f_hi <= 0.0:
        return hi, ALPHA_ABOVE_REACH
    if f_lo >= 0.0:
        return lo, ALPHA_BELOW_REACH
    x0 = min(max(alpha_guess_rad, lo), hi)
    c0, _ = lift_drag_coefficients(mach, x0, dsb_rad, mach_grid, alpha_grid_rad, aero_table)
    f0 = c0 * cl_scale - cl_cmd
    if f0 > 0.0:
        hi, f_hi = x0, f0
    else:
        lo, f_lo = x0, f0
    # second point: a step along the local slope, which the secant then refines
    x1 = lo - f_lo * (hi - lo) / (f_hi - f_lo)
    for _ in range(40):
        c1, _ = lift_drag_coefficients(mach, x1, dsb_rad, mach_grid, alpha_grid_rad, aero_table)
        f1 = c1 * cl_scale - cl_cmd
        if abs(f1) < 1e-10:
            return x1, ALPHA_OK
        if f1 > 0.0:
            hi, f_hi = x1, f1
        else:
            lo, f_lo = x1, f1
        if hi - lo < 1e-10:
            return x1, ALPHA_OK
        denom = f1 - f0
        x2 = x1 - f1 * (x1 - x0) / denom if denom != 0.0 else 0.5 * (lo + hi)
        if not (lo < x2 < hi):
            x2 = lo - f_lo * (hi - lo) / (f_hi - f_lo)
        x0, f0 = x1, f1
        x1 = x2
    return x1, ALPHA_OK
