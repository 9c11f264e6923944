"""Ground-track geometry in the runway frame (Eq. 28-36).

Courses ``chi`` are measured in the runway frame from +x toward +y (clockwise seen from above,
like headings), so a positive bank increases ``chi``.  The planned track is: an acquisition turn
at the bank ``phi_AT`` (Eq. 28-29), a straight to the tangency point of the heading-alignment
cone (HAC, Eq. 30-32), the spiral HAC ``R = R_F + R_2*dpsi^2`` (Eq. 33-34) whose exit is at
``(x_HAC, y_ALI)`` with course ``chi_f``, and the pre-final straight to the ALI (Eq. 35).

``turn_dir`` is +1 for a right turn around the HAC (centre on the +y side of the exit) and -1 for
a left turn.  The turn angle still to go in the HAC, ``psih``, is >= 0 and decreases to 0 at the
exit.
"""

import math

from numba import njit

TWO_PI = 2.0 * math.pi


@njit(cache=True, error_model="numpy")
def spiral_radius(rf: float, r2: float, psih: float) -> float:
    """HAC radius with ``psih`` of turn to go (Eq. 33)."""
    return rf + r2 * psih * psih


@njit(cache=True, error_model="numpy")
def spiral_arc_length(rf: float, r2: float, psih: float) -> float:
    """Arc length of the spiral HAC with ``psih`` of turn to go (Eq. 34)."""
    return rf * psih + r2 * psih * psih * psih / 3.0


@njit(cache=True, error_model="numpy")
def hac_center(x_hac: float, y_ali: float, rf: float, turn_dir: float) -> tuple[float, float]:
    """Centre of the HAC: abeam the exit point, on the side of the turn."""
    return x_hac, y_ali + turn_dir * rf


@njit(cache=True, error_model="numpy")
def hac_center_on_course(x_exit: float, y_exit: float, rf: float, turn_dir: float, chi_f: float) -> tuple[float, float]:
    """Centre of the HAC whose exit point is ``(x_exit, y_exit)`` with final course ``chi_f``:
    ``R_F`` to the right (right turn) or left of the exit course."""
    return x_exit - turn_dir * rf * math.sin(chi_f), y_exit + turn_dir * rf * math.cos(chi_f)


@njit(cache=True, error_model="numpy")
def _nearest_turn(raw: float, ref: float) -> float:
    """The representative ``raw + 2*pi*k`` nearest to ``ref`` that is not below -pi/2."""
    k = math.floor((ref - raw) / TWO_PI + 0.5)
    v = raw + k * TWO_PI
    while v < -0.5 * math.pi:
        v += TWO_PI
    return v


@njit(cache=True, error_model="numpy")
def turn_to_go_at(px: float, py: float, xc: float, yc: float, turn_dir: float, chi_f: float, psih_ref: float) -> float:
    """Turn angle to go of a point on (or near) the HAC, from its bearing about the centre.

    The point's bearing from the centre is ``beta = chi - turn_dir*pi/2`` for a vehicle flying
    course ``chi`` on the circle; the exit has ``beta_exit = chi_f - turn_dir*pi/2``.  Of the
    values that differ by whole turns, the one nearest ``psih_ref`` is returned (continuity).
    """
    beta_p = math.atan2(py - yc, px - xc)
    beta_exit = chi_f - turn_dir * 0.5 * math.pi
    raw = (turn_dir * (beta_exit - beta_p)) % TWO_PI
    return _nearest_turn(raw, psih_ref)


@njit(cache=True, error_model="numpy")
def hac_tangency(
    px: float,
    py: float,
    xc: float,
    yc: float,
    rf: float,
    r2: float,
    turn_dir: float,
    chi_f: float,
    psih_guess: float,
) -> tuple[float, float, float, float, bool]:
    """Straight-line tangency from an outside point to the spiral HAC.

    The spiral's radius at the tangency depends on the turn to go there, so the tangency to the
    circle of that radius is iterated to a fixed point, secant-accelerated (two or three passes).

    Returns
    -------
    chi_tan : float
        Course from the point to the tangency point.
    l_tan : float
        Straight distance to the tangency point (the ``R_TAN`` of Eq. 31).
    psih_tan : float
        Turn angle to go at the tangency point.
    r_tan : float
        HAC radius there.
    ok : bool
        False when the point lies inside the HAC (no tangent exists).
    """
    psih = psih_guess
    chi_tan = 0.0
    l_tan = 0.0
    r_tan = spiral_radius(rf, r2, psih)
    dx = xc - px
    dy = yc - py
    dist = math.sqrt(dx * dx + dy * dy)
    lam = math.atan2(dy, dx)
    beta_exit = chi_f - turn_dir * 0.5 * math.pi
    psih_prev = 0.0
    step_prev = 0.0
    for k in range(8):
        r_tan = spiral_radius(rf, r2, psih)
        if dist <= r_tan:
            return lam, 0.0, psih, r_tan, False
        l_tan = math.sqrt(dist * dist - r_tan * r_tan)
        chi_tan = lam - turn_dir * math.asin(r_tan / dist)
        beta_t = chi_tan - turn_dir * 0.5 * math.pi
        raw = (turn_dir * (beta_exit - beta_t)) % TWO_PI
        new = _nearest_turn(raw, psih)
        step = new - psih
        if abs(step) < 1e-9:
            psih = new
            break
        # secant on new(psih) - psih = 0 after the first plain pass: near the HAC the plain
        # fixed point contracts slowly (about 6 passes a call), the secant takes two or three
        nxt = new
        if k > 0 and step != step_prev:
            nxt = psih - step * (psih - psih_prev) / (step - step_prev)
            if abs(nxt - psih) < 1e-9:
                psih = nxt  # the secant's own correction is below the tolerance: converged
                break
        psih_prev = psih
        step_prev = step
        psih = nxt
    return chi_tan, l_tan, psih, spiral_radius(rf, r2, psih), True


@njit(cache=True, error_model="numpy")
def acquisition_segments(
    dpsi_at: float, l_tan: float, v: float, gamma: float, bank_at: float, g: float
) -> tuple[float, float]:
    """Acquisition-turn arc and straight to the tangency (Eq. 28-32).

    Returns ``(s1, s2)``: the arc at radius ``R_AT = V^2 cos(gamma)/(g tan(phi_AT))`` through
    ``|dpsi_at|`` and the straight from the end of the arc to the tangency point.
    """
    r_at = v * v * math.cos(gamma) / (g * math.tan(bank_at))  # Eq. 28
    s1 = r_at * abs(dpsi_at)  # Eq. 29
    a = r_at * (1.0 - math.cos(dpsi_at))  # Eq. 30
    b = l_tan - r_at * abs(math.sin(dpsi_at))  # Eq. 31
    return s1, math.sqrt(a * a + b * b)  # Eq. 32


@njit(cache=True, error_model="numpy")
def shuttle_range_to_go(
    px: float,
    py: float,
    chi: float,
    v: float,
    gamma: float,
    x_hac: float,
    y_align: float,
    rf: float,
    r2: float,
    turn_dir: float,
    psih_ref: float,
    on_hac: bool,
    bank_avg: float,
    g: float,
) -> tuple[float, float, float, float, float]:
    """Shuttle TAEM range to go to the threshold along the planned track (``reference/shuttle_taem.md``
    section 2), for an exit at ``(x_hac, y_align)`` with final course 0 (the runway direction).

    Before the HAC (``on_hac`` False): the acquisition turn at ``bank_avg`` and the straight to the
    spiral's tangency point (:func:`acquisition_segments` after :func:`hac_tangency`), then the
    spiral arc and the final straight ``-x_hac`` (RPRED = RPRED2 + RTAN_eff).  On the HAC: the
    spiral arc from the point's bearing about the centre; once past the exit bearing, ``-px``.

    Returns
    -------
    rpred, psih, r_turn, dpsac, rcir : float
        Range to go (m), turn angle to go (rad), spiral radius there (m), course error to the
        tangency point (rad, 0 on the HAC) and the distance to the HAC centre (m).
    """
    xc, yc = hac_center(x_hac, y_align, rf, turn_dir)
    rcir = math.sqrt((xc - px) ** 2 + (yc - py) ** 2)
    if on_hac:
        psih = turn_to_go_at(px, py, xc, yc, turn_dir, 0.0, psih_ref)
        rpred = -x_hac + spiral_arc_length(rf, r2, psih) if psih > 0.0 else -px
        return rpred, psih, spiral_radius(rf, r2, max(psih, 0.0)), 0.0, rcir
    chi_tan, l_tan, psih, r_tan, ok = hac_tangency(px, py, xc, yc, rf, r2, turn_dir, 0.0, psih_ref)
    dpsac = (chi_tan - chi + math.pi) % TWO_PI - math.pi
    rpred = -x_hac + spiral_arc_length(rf, r2, psih)
    if ok:
        s1, s2 = acquisition_segments(dpsac, l_tan, v, gamma, bank_avg, g)
        rpred += s1 + s2
    return rpred, psih, r_tan, dpsac, rcir
