"""Tabulated atmosphere lookup (US Standard Atmosphere 1976 values are tabulated by ``model``).

The table is a ``(3, N)`` float array on a *uniform* altitude grid: row 0 altitude (m), row 1
natural log of density (kg/m^3), row 2 speed of sound (m/s).  A uniform grid makes the lookup O(1)
and allocation free, which matters because it is called four times per RK4 step.
"""

import math

import numpy as np
from numba import njit


def make_atmosphere_table(altitude_m: np.ndarray, density_kgm3: np.ndarray, sound_speed_mps: np.ndarray) -> np.ndarray:
    """Pack tabulated density and speed of sound into the compiled lookup's table.

    Parameters
    ----------
    altitude_m : ndarray
        Strictly increasing, uniformly spaced altitudes, m.
    density_kgm3, sound_speed_mps : ndarray
        Density and speed of sound at those altitudes.

    Returns
    -------
    ndarray
        ``(3, N)`` table: altitude, log density, speed of sound.
    """
    h = np.asarray(altitude_m, dtype=np.float64)
    rho = np.asarray(density_kgm3, dtype=np.float64)
    a = np.asarray(sound_speed_mps, dtype=np.float64)
    if h.ndim != 1 or h.size < 2 or rho.shape != h.shape or a.shape != h.shape:
        raise ValueError("atmosphere table needs three 1-D arrays of equal length >= 2")
    step = np.diff(h)
    if np.any(step <= 0.0) or np.max(np.abs(step - step[0])) > 1e-6 * step[0]:
        raise ValueError("atmosphere altitude grid must be uniform and increasing")
    if np.any(rho <= 0.0) or np.any(a <= 0.0):
        raise ValueError("atmosphere density and speed of sound must be positive")
    return np.ascontiguousarray(np.vstack((h, np.log(rho), a)))


@njit(cache=True, error_model="numpy")
def atmosphere(h_m: float, atm_table: np.ndarray) -> tuple[float, float]:
    """Density and speed of sound at altitude ``h_m``.

    Linear interpolation of log-density (exact for an isothermal layer) and of speed of sound.
    Outside the table, log-density is extrapolated along the end slope (exponential atmosphere)
    and the speed of sound is held at its end value.

    Returns
    -------
    rho_kgm3, sound_speed_mps : float
    """
    h0 = atm_table[0, 0]
    dh = atm_table[0, 1] - h0
    n = atm_table.shape[1]
    u = (h_m - h0) / dh
    i = int(math.floor(u))
    if i < 0:
        i = 0
    elif i > n - 2:
        i = n - 2
    t = u - i
    log_rho = atm_table[1, i] + t * (atm_table[1, i + 1] - atm_table[1, i])
    ta = t
    if ta < 0.0:
        ta = 0.0
    elif ta > 1.0:
        ta = 1.0
    a = atm_table[2, i] + ta * (atm_table[2, i + 1] - atm_table[2, i])
    return math.exp(log_rho), a
