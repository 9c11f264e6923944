"""Terminal nominal speedbrake of the CPCS (``CP_DSB_FINAL`` of ``cpcs_laws.nominal_speedbrake``).

Section 3.3 leaves the nominal speedbrake schedule open; ours ramps, over the end of the HAC turn,
to the deflection whose equilibrium constant-qbar glide at the ALI has the ALI flight-path angle
(the steep outer glide slope needs drag: clean, this vehicle's L/D there is about 4).  The
guidance re-derives it every cycle with the corrected onboard model (Eq. 44-45).
"""

import math

import numpy as np
from numba import njit

from taemcli.core.aero import alpha_for_lift_coefficient, lift_drag_coefficients
from taemcli.core.atmosphere import atmosphere
from taemcli.core.constants import SCALE_HEIGHT_M
from taemcli.core.vehicle import (
    VP_ALPHA_MAX_RAD,
    VP_ALPHA_MIN_RAD,
    VP_CD_SCALE,
    VP_CL_SCALE,
    VP_MASS_KG,
    VP_MU_M3_S2,
    VP_SREF_M2,
)


@njit(cache=True, error_model="numpy")
def terminal_speedbrake(
    h_ali: float,
    r_ali: float,
    v_ali: float,
    gamma_ali: float,
    onboard: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    dsb_lo: float,
    dsb_hi: float,
) -> float:
    """Deflection whose constant-qbar glide at the ALI has the ALI flight-path angle (the
    ``CP_DSB_FINAL`` of :func:`nominal_speedbrake`), with the onboard (corrected) model.

    With qbar' = 0 Eq. 19 gives ``sin(gamma) = -(D/m) / (g + V^2/(2 h_s))``; the lift of a
    wings-level glide is ``m g cos(gamma)`` (Eq. 24 gives its alpha).  Bisection on
    [dsb_lo, dsb_hi], clamped to those bounds when out of reach.
    """
    p, mach_grid, alpha_grid, table, atm = onboard
    rho, a = atmosphere(h_ali, atm)
    q = 0.5 * rho * v_ali * v_ali
    g = p[VP_MU_M3_S2] / (r_ali * r_ali)
    cl = p[VP_MASS_KG] * g * math.cos(gamma_ali) / (q * p[VP_SREF_M2])
    drag_needed = -math.sin(gamma_ali) * (g + v_ali * v_ali / (2.0 * SCALE_HEIGHT_M))
    lo = dsb_lo
    hi = dsb_hi
    if _glide_drag_excess(lo, cl, q, v_ali / a, drag_needed, p, mach_grid, alpha_grid, table) >= 0.0:
        return lo
    if _glide_drag_excess(hi, cl, q, v_ali / a, drag_needed, p, mach_grid, alpha_grid, table) <= 0.0:
        return hi
    for _ in range(30):  # 2^-30 of the 1.2 rad bracket: 1e-9 rad
        mid = 0.5 * (lo + hi)
        if _glide_drag_excess(mid, cl, q, v_ali / a, drag_needed, p, mach_grid, alpha_grid, table) > 0.0:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi)


@njit(cache=True, error_model="numpy")
def _glide_drag_excess(
    dsb: float,
    cl: float,
    q: float,
    mach: float,
    drag_needed: float,
    p: np.ndarray,
    mach_grid: np.ndarray,
    alpha_grid: np.ndarray,
    table: np.ndarray,
) -> float:
    """Drag acceleration of the glide at lift coefficient ``cl`` with deflection ``dsb``, minus
    the drag the ALI glide needs (the root of :func:`terminal_speedbrake`)."""
    alpha, _ = alpha_for_lift_coefficient(
        cl, mach, dsb, p[VP_CL_SCALE], mach_grid, alpha_grid, table, p[VP_ALPHA_MIN_RAD], p[VP_ALPHA_MAX_RAD], 0.2
    )
    _, cd = lift_drag_coefficients(mach, alpha, dsb, mach_grid, alpha_grid, table)
    cd *= p[VP_CD_SCALE]
    return q * p[VP_SREF_M2] * cd / p[VP_MASS_KG] - drag_needed
