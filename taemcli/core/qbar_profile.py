"""Three-segment reference dynamic-pressure profile qbar_ref(h) (Eq. 13-17).

The profile joins four points ``(h1, q1) > (h2, q_level) ... (h3, q_level) > (h4, q4)`` in
altitude: a cubic of Eq. 13 from the TAEM start (h1, q1) down to h2, the constant level between
h2 and h3 (the CPCS's coarse correction variable), and a second cubic from h3 down to the ALI
(h4, q4).  Eq. 14-17 make each cubic meet its end values with zero slope, so the profile and its
slope are continuous at every joint.
"""

from numba import njit


@njit(cache=True, error_model="numpy")
def cubic_coefficients(h_i: float, q_i: float, h_j: float, q_j: float) -> tuple[float, float, float, float]:
    """Coefficients c1..c4 of Eq. 14-17 for the cubic joining (h_i, q_i) to (h_j, q_j)."""
    dh = h_i - h_j
    c1 = -6.0 * (q_i - q_j) / (dh * dh * dh)  # Eq. 14
    c2 = 0.5 * (h_i + h_j)  # Eq. 15
    c3 = -c1 * dh * dh / 4.0  # Eq. 16
    c4 = q_i - c1 / 3.0 * (0.5 * dh) ** 3 - c3 * h_i  # Eq. 17
    return c1, c2, c3, c4


@njit(cache=True, error_model="numpy")
def _cubic(h: float, h_i: float, q_i: float, h_j: float, q_j: float) -> tuple[float, float]:
    if abs(h_i - h_j) < 1e-9:
        return q_j, 0.0
    c1, c2, c3, c4 = cubic_coefficients(h_i, q_i, h_j, q_j)
    d = h - c2
    return c1 / 3.0 * d * d * d + c3 * h + c4, c1 * d * d + c3  # Eq. 13 and its slope


@njit(cache=True, error_model="numpy")
def qbar_reference(
    h: float, h1: float, q1: float, h2: float, h3: float, q_level: float, h4: float, q4: float
) -> tuple[float, float]:
    """Reference dynamic pressure (Pa) and its slope d(qbar_ref)/dh (Pa/m) at altitude ``h``.

    Above h1 the profile holds q1; below h4 it holds q4 (the guidance ends at h4 = h_ALI).
    """
    if h >= h1:
        return q1, 0.0
    if h >= h2:
        return _cubic(h, h1, q1, h2, q_level)
    if h >= h3:
        return q_level, 0.0
    if h >= h4:
        return _cubic(h, h3, q_level, h4, q4)
    return q4, 0.0
