"""Point-mass equations of motion over a rotating spherical Earth (Eq. 1-8) and RK4.

State vector ``x`` (6 floats, SI, radians): ``[r, theta, phi, V, gamma, psi]`` = radius, longitude,
latitude, Earth-relative speed, flight-path angle and heading (clockwise from north).
Controls: angle of attack ``alpha``, bank ``sigma`` (positive turns right) and speedbrake ``dsb``,
all in radians and held constant over a step.

This is the one dynamics signature of the project: ``state_derivative(x, alpha, sigma, dsb,
vehicle, dxdt)``; the truth model and the guidance predictors both call it.
"""

import math

import numpy as np
from numba import njit

from taemcli.core.aero import coefficient_layers, lift_drag_coefficients
from taemcli.core.atmosphere import atmosphere
from taemcli.core.constants import G0_MPS2, GAMMA_AIR
from taemcli.core.vehicle import (
    VP_CD_SCALE,
    VP_CL_SCALE,
    VP_MASS_KG,
    VP_MU_M3_S2,
    VP_OMEGA_RAD_S,
    VP_RADIUS_M,
    VP_RHO_SCALE,
    VP_SREF_M2,
)

R_ = 0
THETA_ = 1
PHI_ = 2
V_ = 3
GAMMA_ = 4
PSI_ = 5

__all__ = ["GAMMA_AIR", "aero_accelerations", "rk4_step", "rk4_step_ramped", "state_derivative"]


@njit(cache=True, error_model="numpy")
def aero_accelerations(
    x: np.ndarray,
    alpha: float,
    dsb: float,
    vehicle: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray],
) -> tuple[float, float, float, float, float, float]:
    """Lift and drag accelerations (Eq. 7-8 divided by m) and the flight condition.

    Returns
    -------
    lift_acc, drag_acc : float
        L/m and D/m, m/s^2.
    qbar_pa, mach, cl, cd : float
        Dynamic pressure, Mach number and the (scaled) coefficients.
    """
    p, mach_grid, alpha_grid, aero_table, atm_table = vehicle
    h = x[R_] - p[VP_RADIUS_M]
    rho, a = atmosphere(h, atm_table)
    rho *= p[VP_RHO_SCALE]
    v = x[V_]
    qbar = 0.5 * rho * v * v
    mach = v / a
    cl, cd = lift_drag_coefficients(mach, alpha, dsb, mach_grid, alpha_grid, aero_table)
    cl *= p[VP_CL_SCALE]
    cd *= p[VP_CD_SCALE]
    k = qbar * p[VP_SREF_M2] / p[VP_MASS_KG]
    return k * cl, k * cd, qbar, mach, cl, cd


@njit(cache=True, error_model="numpy")
def _derivative_with_control_trig(
    x: np.ndarray,
    alpha: float,
    sin_alpha: float,
    cos_alpha: float,
    sin_sigma: float,
    cos_sigma: float,
    dsb: float,
    vehicle: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    dxdt: np.ndarray,
) -> None:
    """``state_derivative`` with the sines and cosines of alpha and bank given.

    RK4 evaluates the derivative at three control points per step (start, middle, end) but four
    times; passing the control trigonometry in saves a quarter of it, and the aero lookup is
    inlined here so that the (Mach, alpha) table cell is found once per evaluation.
    """
    p, mach_grid, alpha_grid, aero_table, atm_table = vehicle
    r = x[R_]
    phi = x[PHI_]
    v = x[V_]
    gam = x[GAMMA_]
    psi = x[PSI_]
    # lift and drag accelerations (Eq. 7-12), as in aero_accelerations
    rho, a = atmosphere(r - p[VP_RADIUS_M], atm_table)
    k = 0.5 * rho * p[VP_RHO_SCALE] * v * v * p[VP_SREF_M2] / p[VP_MASS_KG]
    cx0, cz0, dcx, dcz = coefficient_layers(v / a, alpha, mach_grid, alpha_grid, aero_table)
    cx = cx0 + dcx * dsb
    cz = cz0 + dcz * dsb
    lift = k * p[VP_CL_SCALE] * (cx * sin_alpha - cz * cos_alpha)
    drag = k * p[VP_CD_SCALE] * (-cx * cos_alpha - cz * sin_alpha)
    om = p[VP_OMEGA_RAD_S]
    mu = p[VP_MU_M3_S2]
    sg = math.sin(gam)
    cg = math.cos(gam)
    sp = math.sin(psi)
    cp = math.cos(psi)
    sf = math.sin(phi)
    cf = math.cos(phi)
    inv_r = 1.0 / r
    inv_v = 1.0 / v
    dxdt[R_] = v * sg  # Eq. 1
    dxdt[THETA_] = v * cg * sp * inv_r / cf  # Eq. 2
    dxdt[PHI_] = v * cg * cp * inv_r  # Eq. 3
    dxdt[V_] = -drag - mu * sg * inv_r * inv_r + om * om * r * cf * (sg * cf - cg * sf * cp)  # Eq. 4
    dxdt[GAMMA_] = (  # Eq. 5
        lift * cos_sigma
        + (v * v - mu * inv_r) * (cg * inv_r)
        + 2.0 * om * v * cf * sp
        + om * om * r * cf * (cg * cf + sg * cp * sf)
    ) * inv_v
    dxdt[PSI_] = (  # Eq. 6
        lift * sin_sigma / cg
        + v * v * cg * sp * (sf / cf) * inv_r
        - 2.0 * om * v * ((sg / cg) * cp * cf - sf)
        + om * om * r / cg * sp * sf * cf
    ) * inv_v


@njit(cache=True, error_model="numpy")
def state_derivative(
    x: np.ndarray,
    alpha: float,
    sigma: float,
    dsb: float,
    vehicle: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    dxdt: np.ndarray,
) -> None:
    """Write the time derivative of ``x`` (Eq. 1-6, rotating-Earth terms included) into ``dxdt``."""
    _derivative_with_control_trig(
        x, alpha, math.sin(alpha), math.cos(alpha), math.sin(sigma), math.cos(sigma), dsb, vehicle, dxdt
    )


# inlined at the numba level into both RK4 steps: as a called function the predictor ran 7 %
# slower (1.97 against 1.85 ms per prediction, measured with `taem bench --only predict_ms`)
@njit(cache=True, error_model="numpy", inline="always")
def _rk4_through_control_points(
    x: np.ndarray,
    c0: tuple[float, float, float],
    c_mid: tuple[float, float, float],
    c1: tuple[float, float, float],
    dt: float,
    vehicle: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    work: np.ndarray,
    x_next: np.ndarray,
) -> None:
    """Classical RK4 with the controls ``(alpha, bank, speedbrake)`` at the start, middle and end
    of the step; the middle stages share one evaluation of the control trigonometry."""
    k1 = work[0]
    k2 = work[1]
    k3 = work[2]
    k4 = work[3]
    tmp = work[4]
    a, s, d = c0
    _derivative_with_control_trig(x, a, math.sin(a), math.cos(a), math.sin(s), math.cos(s), d, vehicle, k1)
    for i in range(6):
        tmp[i] = x[i] + 0.5 * dt * k1[i]
    a, s, d = c_mid
    sa = math.sin(a)
    ca = math.cos(a)
    ss = math.sin(s)
    cs = math.cos(s)
    _derivative_with_control_trig(tmp, a, sa, ca, ss, cs, d, vehicle, k2)
    for i in range(6):
        tmp[i] = x[i] + 0.5 * dt * k2[i]
    _derivative_with_control_trig(tmp, a, sa, ca, ss, cs, d, vehicle, k3)
    for i in range(6):
        tmp[i] = x[i] + dt * k3[i]
    a, s, d = c1
    _derivative_with_control_trig(tmp, a, math.sin(a), math.cos(a), math.sin(s), math.cos(s), d, vehicle, k4)
    for i in range(6):
        x_next[i] = x[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])


@njit(cache=True, error_model="numpy")
def rk4_step(
    x: np.ndarray,
    alpha: float,
    sigma: float,
    dsb: float,
    dt: float,
    vehicle: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    work: np.ndarray,
    x_next: np.ndarray,
) -> None:
    """One classical fourth-order Runge-Kutta step with the controls held over the step.

    ``work`` is a caller-owned ``(5, 6)`` scratch array, so that a step allocates nothing; it
    holds the four stage derivatives afterwards.  ``x_next`` may not alias ``x``.
    """
    c = (alpha, sigma, dsb)
    _rk4_through_control_points(x, c, c, c, dt, vehicle, work, x_next)


@njit(cache=True, error_model="numpy")
def rk4_step_ramped(
    x: np.ndarray,
    act0: np.ndarray,
    act1: np.ndarray,
    dt: float,
    vehicle: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    work: np.ndarray,
    x_next: np.ndarray,
) -> None:
    """RK4 step with the controls moving linearly from ``act0`` to ``act1`` over the step.

    A rate-limited actuator travels in a straight line between guidance samples, so this is the
    actuator's exact path; holding the controls instead makes the trajectory converge only at
    first order in the step (the staircase of a 15 deg/s roll), which dominates predictor error.
    """
    _rk4_through_control_points(
        x,
        (act0[0], act0[1], act0[2]),
        (0.5 * (act0[0] + act1[0]), 0.5 * (act0[1] + act1[1]), 0.5 * (act0[2] + act1[2])),
        (act1[0], act1[1], act1[2]),
        dt,
        vehicle,
        work,
        x_next,
    )


@njit(cache=True, error_model="numpy")
def load_factor_g(lift_acc: float, drag_acc: float) -> float:
    """Aerodynamic load factor sqrt(L^2 + D^2) / (m g0), in g."""
    return math.sqrt(lift_acc * lift_acc + drag_acc * drag_acc) / G0_MPS2


@njit(cache=True, error_model="numpy")
def rate_limited(command: float, actual: float, rate_max: float, dt: float, lo: float, hi: float) -> float:
    """Move ``actual`` toward ``command`` by at most ``rate_max*dt``, then clamp to [lo, hi]."""
    step = command - actual
    lim = rate_max * dt
    if step > lim:
        step = lim
    elif step < -lim:
        step = -lim
    v = actual + step
    if v < lo:
        v = lo
    elif v > hi:
        v = hi
    return v
