"""CPCS guidance laws (paper Sections 3 and 4.3): one implementation shared by the closed loop
and the predictor.

Parameters ``gp`` and state ``gs`` are float vectors indexed by the ``CP_*`` and ``CS_*``
constants.  ``onboard`` is the guidance's own vehicle tuple: the *nominal* model whose C_L and
C_D scale factors are the in-flight corrections of Eq. 44-45 (never the truth dispersions).
"""

import math

import numpy as np
from numba import njit

from taemcli.core.aero import coefficient_layers_in_mach_cell, grid_position
from taemcli.core.atmosphere import atmosphere
from taemcli.core.constants import SCALE_HEIGHT_M
from taemcli.core.eom import aero_accelerations
from taemcli.core.frames import geodetic_to_runway, runway_velocity, wrap_angle
from taemcli.core.ground_track import (
    acquisition_segments,
    hac_tangency,
    spiral_arc_length,
    spiral_radius,
    turn_to_go_at,
)
from taemcli.core.qbar_profile import qbar_reference
from taemcli.core.vehicle import (
    VP_ALPHA_MAX_RAD,
    VP_ALPHA_MIN_RAD,
    VP_BANK_MAX_RAD,
    VP_BANK_RATE_RAD_S,
    VP_CD_SCALE,
    VP_CL_SCALE,
    VP_DSB_MAX_RAD,
    VP_DSB_MIN_RAD,
    VP_MASS_KG,
    VP_MU_M3_S2,
    VP_RADIUS_M,
    VP_SREF_M2,
)

# --- guidance parameters gp -------------------------------------------------------------------
CP_H1 = 0  # qbar profile joints (Eq. 13-17), m and Pa
CP_Q1 = 1
CP_H2 = 2
CP_H3 = 3
CP_H4 = 4
CP_Q4 = 5
CP_QLEVEL = 6  # constant qbar level: correction variable of stage 1
CP_ZETA = 7  # Eq. 20-21 damping and natural frequency
CP_OMEGA = 8
CP_TAU_GAMMA = 9  # Eq. 22-23 time constant, s
CP_QREF_FEEDFORWARD = 10  # 1: add d(qbar_ref)/dt to the error dynamics of Eq. 20
CP_QINT_MAX = 11  # anti-windup bound of the qbar integral, Pa*s
CP_DSB_NOM = 12  # nominal speedbrake (Eq. 25-26): correction variable of stage 3, rad
CP_SB_KP = 13  # Eq. 26 gains, rad/Pa and rad/(Pa*s)
CP_SB_KI = 14
CP_SB_INT_MAX = 15
CP_RF = 16  # HAC final radius: correction variable of stage 2, m
CP_R2 = 17  # spiral coefficient R_2, m/rad^2
CP_TURN_DIR = 18  # +1 right, -1 left turn around the HAC
CP_X_HAC = 19  # HAC exit abscissa in the runway frame, m
CP_Y_ALI = 20  # ALI in the runway frame, m
CP_X_ALI = 21
CP_CHI_F = 22  # final course in the runway frame (the ALI heading), rad: the final line
CP_ACQ_BANK = 23  # acquisition bank (40 deg) and its proportional switch (2 deg), rad
CP_ACQ_SWITCH = 24
CP_ACQ_GAIN = 25  # G_AT of Eq. 37, rad of bank per rad of heading error
CP_HAC_KP = 26  # G_R^p, G_R^d of Eq. 38: rad/m, rad/(m/s)
CP_HAC_KD = 27
CP_PF_KY = 28  # G_y^p, G_y^d of Eq. 39: rad/m, rad/(m/s)
CP_PF_KYD = 29
CP_PF_BANK_MAX = 30
CP_HAC_LEAD_S = 31  # roll-in lead time before the tangency point, s
CP_PF_SWITCH = 32  # heading error that hands the HAC over to the pre-final, rad
CP_GAMMA_MIN = 33
CP_GAMMA_MAX = 34
CP_NMAX_G = 35  # load-factor protection on the lift command, g
CP_Z_TAU_S = 36  # time constant of the Z_L/D, Z_D filters (Eq. 42-43), s
CP_AERO_CORRECTION = 37  # 1: apply Eq. 44-45 in the predictor and the alpha command
CP_H_ALI = 38
CP_DSB_FINAL = 39  # terminal nominal speedbrake: equilibrium glide at the ALI flight-path angle, rad
CP_SB_RAMP_PSIH = 40  # HAC turn to go over which the nominal deflection ramps to CP_DSB_FINAL, rad
CP_PF_GAMMA_BLEND = 41  # pre-final weight of the ALI flight-path angle in gamma_ref (0: pure Eq. 21)
CP_GAMMA_ALI = 42
CP_HAC_BANK_MAX = 43  # bank limit of the HAC law, rad
CP_LIFT_MARGIN = 44  # fraction of the lift at alpha_max a banked turn may use
CP_Y_HAC = 45  # HAC exit ordinate: the exit lies on the final line through the ALI, m
# derived by set_derived_parameters (trigonometry the laws would otherwise repeat every sample)
CP_SIN_CHI_F = 46
CP_COS_CHI_F = 47
CP_SIN_GAMMA_MIN = 48
CP_SIN_GAMMA_MAX = 49
CP_HAC_ACCEL_RATIO = 50  # cap of the HAC bank: tan(bank) <= this * tan(feed-forward); 0: no cap
# low-energy stages of the corrector (cpcs_predictor._low_energy_stages): their variables
CP_DSB_FINAL_MAX = 51  # the terminal deflection before any low-energy reduction (its upper bound), rad
CP_PREFINAL_M = 52  # HAC exit to ALI along the final line (Eq. 35), m; CP_X_HAC/CP_Y_HAC follow it
N_CPCS_PARAMS = 53

# --- guidance state gs ------------------------------------------------------------------------
CS_PHASE = 0
CS_QINT = 1
CS_SBINT = 2
CS_PSIH = 3  # turn to go in the HAC (at the tangency point before the HAC), rad
CS_Z_LD = 4
CS_Z_D = 5
CS_QREF = 6  # last reference qbar, Pa (for logs)
CS_ALPHA_CMD = 7
CS_GAMMA_REF = 8
CS_QBAR_NAV = 9  # navigated qbar (onboard atmosphere), Pa
CS_S_TOTAL = 10  # planned track length to the ALI (Eq. 36), m
CS_INFEASIBLE = 11
CS_SLOPE_Q = 12  # last secant slopes d f / d x, warm start of the next cycle
CS_SLOPE_RF = 13
CS_SLOPE_SB = 14
CS_LTAN_PREV = 15  # straight distance to the tangency at the previous call, m
CS_LIFT_SLOPE = 16  # d(lift residual)/d(alpha) at the last alpha command, m/s^2/rad (warm start)
CS_SLOPE_SB_FINAL = 17  # secant slopes of the low-energy stages: terminal deflection, pre-final length
CS_SLOPE_PF = 18
N_CPCS_STATE = 19

LIFT_RESIDUAL_TOL_MPS2 = 1e-6
"""Convergence of the alpha command's root find: 1e-6 m/s^2 of lift is ~4e-9 rad of alpha here."""

PHASE_ACQUISITION = 0
PHASE_HAC = 1
PHASE_PREFINAL = 2


@njit(cache=True, error_model="numpy")
def set_derived_parameters(gp: np.ndarray) -> None:
    """Fill the derived ``gp`` entries (sines and cosines of the final course and of the
    flight-path-angle limits); call after setting ``CP_CHI_F``, ``CP_GAMMA_MIN/MAX``."""
    gp[CP_SIN_CHI_F] = math.sin(gp[CP_CHI_F])
    gp[CP_COS_CHI_F] = math.cos(gp[CP_CHI_F])
    gp[CP_SIN_GAMMA_MIN] = math.sin(gp[CP_GAMMA_MIN])
    gp[CP_SIN_GAMMA_MAX] = math.sin(gp[CP_GAMMA_MAX])


@njit(cache=True, error_model="numpy")
def set_hac_exit(gp: np.ndarray) -> None:
    """Place the HAC exit on the final line ``CP_PREFINAL_M`` before the ALI (Eq. 35); call after
    ``set_derived_parameters`` and whenever the pre-final length changes."""
    gp[CP_X_HAC] = gp[CP_X_ALI] - gp[CP_PREFINAL_M] * gp[CP_COS_CHI_F]
    gp[CP_Y_HAC] = gp[CP_Y_ALI] - gp[CP_PREFINAL_M] * gp[CP_SIN_CHI_F]


@njit(cache=True, error_model="numpy")
def planned_hac_center(gp: np.ndarray) -> tuple[float, float]:
    """Centre of the planned HAC (``ground_track.hac_center_on_course`` of the ``gp`` exit, radius,
    turn direction and final course), with the final-course trig of ``set_derived_parameters``."""
    d_rf = gp[CP_TURN_DIR] * gp[CP_RF]
    return gp[CP_X_HAC] - d_rf * gp[CP_SIN_CHI_F], gp[CP_Y_HAC] + d_rf * gp[CP_COS_CHI_F]


@njit(cache=True, error_model="numpy")
def final_line_coordinates(xr: float, yr: float, gp: np.ndarray) -> tuple[float, float]:
    """Along-track distance still to go to the ALI and cross-track offset (right positive)
    from the final line through the ALI with course ``CP_CHI_F``."""
    c = gp[CP_COS_CHI_F]
    s = gp[CP_SIN_CHI_F]
    dx = gp[CP_X_ALI] - xr
    dy = gp[CP_Y_ALI] - yr
    return dx * c + dy * s, -(-dx * s + dy * c)


@njit(cache=True, error_model="numpy")
def init_cpcs_state(
    gs: np.ndarray,
    psih_guess: float,
    slope_q: float,
    slope_rf: float,
    slope_sb: float,
    slope_sb_final: float,
    slope_pf: float,
) -> None:
    """Reset the guidance state at TAEM start (the slopes warm-start the secants, m per unit)."""
    gs[:] = 0.0
    gs[CS_PHASE] = PHASE_ACQUISITION
    gs[CS_PSIH] = psih_guess
    gs[CS_Z_LD] = 1.0
    gs[CS_Z_D] = 1.0
    gs[CS_SLOPE_Q] = slope_q
    gs[CS_SLOPE_RF] = slope_rf
    gs[CS_SLOPE_SB] = slope_sb
    gs[CS_SLOPE_SB_FINAL] = slope_sb_final
    gs[CS_SLOPE_PF] = slope_pf


@njit(cache=True, error_model="numpy")
def track_length_to_ali(x: np.ndarray, gs: np.ndarray, gp: np.ndarray, rwy: np.ndarray, g: float) -> float:
    """Planned ground-track length from the state to the ALI, ``s_total`` of Eq. 36.

    Acquisition phase: Eq. 28-32 (turn and straight) + Eq. 34 (spiral from the tangency) + Eq. 35.
    In the HAC: the spiral arc still to go + Eq. 35.  Pre-final: the along-track distance
    ``x_ALI - x`` (negative once past the ALI).  Updates ``gs[CS_PSIH]`` before the HAC.
    """
    xr, yr = geodetic_to_runway(x[2], x[1], rwy)
    s4 = math.hypot(gp[CP_X_ALI] - gp[CP_X_HAC], gp[CP_Y_ALI] - gp[CP_Y_HAC])  # Eq. 35
    phase = gs[CS_PHASE]
    if phase == PHASE_PREFINAL:
        along, _ = final_line_coordinates(xr, yr, gp)
        return along
    if phase == PHASE_HAC:
        return spiral_arc_length(gp[CP_RF], gp[CP_R2], max(gs[CS_PSIH], 0.0)) + s4
    xd, yd = runway_velocity(x, rwy)
    chi = math.atan2(yd, xd)
    xc, yc = planned_hac_center(gp)
    chi_tan, l_tan, psih_t, _, ok = hac_tangency(
        xr, yr, xc, yc, gp[CP_RF], gp[CP_R2], gp[CP_TURN_DIR], gp[CP_CHI_F], gs[CS_PSIH]
    )
    if not ok:
        return spiral_arc_length(gp[CP_RF], gp[CP_R2], max(gs[CS_PSIH], 0.0)) + s4
    gs[CS_PSIH] = psih_t
    s1, s2 = acquisition_segments(wrap_angle(chi_tan - chi), l_tan, x[3], x[4], gp[CP_ACQ_BANK], g)
    return s1 + s2 + spiral_arc_length(gp[CP_RF], gp[CP_R2], psih_t) + s4


@njit(cache=True, error_model="numpy")
def _clamp(v: float, lo: float, hi: float) -> float:
    return lo if v < lo else (hi if v > hi else v)


@njit(cache=True, error_model="numpy")
def lateral_command(
    x: np.ndarray, gs: np.ndarray, gp: np.ndarray, rwy: np.ndarray, g: float, bank_max: float, bank_rate: float
) -> float:
    """Bank command of the three lateral laws (Eq. 37-39) with their phase switches.

    The HAC law takes over ahead of the tangency point by the distance flown while rolling to
    half the feed-forward bank of Eq. 38 (plus ``CP_HAC_LEAD_S``), so that the roll-in is
    centred on the tangency; it also takes over when the tangency distance starts to grow
    (the point has been passed) or the vehicle is inside the cone.
    """
    xr, yr = geodetic_to_runway(x[2], x[1], rwy)
    xd, yd = runway_velocity(x, rwy)
    vh = math.sqrt(xd * xd + yd * yd)
    chi = math.atan2(yd, xd)
    d = gp[CP_TURN_DIR]
    rf = gp[CP_RF]
    r2 = gp[CP_R2]
    xc, yc = planned_hac_center(gp)
    if gs[CS_PHASE] == PHASE_ACQUISITION:
        chi_tan, l_tan, psih_t, _, ok = hac_tangency(xr, yr, xc, yc, rf, r2, d, gp[CP_CHI_F], gs[CS_PSIH])
        r_t = spiral_radius(rf, r2, psih_t)
        bank_ff = math.atan(vh * vh / (g * r_t))
        lead = vh * (0.5 * bank_ff / bank_rate + gp[CP_HAC_LEAD_S])
        passed = gs[CS_LTAN_PREV] > 0.0 and l_tan > gs[CS_LTAN_PREV] and l_tan < 2.0 * lead
        gs[CS_LTAN_PREV] = l_tan
        if ok and l_tan > lead and not passed:
            gs[CS_PSIH] = psih_t
            dpsi = wrap_angle(chi_tan - chi)
            if abs(dpsi) > gp[CP_ACQ_SWITCH]:
                return math.copysign(gp[CP_ACQ_BANK], dpsi)  # 40 deg toward the tangency
            return _clamp(gp[CP_ACQ_GAIN] * dpsi, -gp[CP_ACQ_BANK], gp[CP_ACQ_BANK])  # Eq. 37
        gs[CS_PHASE] = PHASE_HAC  # roll-in lead reached (or inside the cone)
        gs[CS_PSIH] = turn_to_go_at(xr, yr, xc, yc, d, gp[CP_CHI_F], psih_t)
    if gs[CS_PHASE] == PHASE_HAC:
        psih = turn_to_go_at(xr, yr, xc, yc, d, gp[CP_CHI_F], gs[CS_PSIH])
        gs[CS_PSIH] = psih
        course_err = wrap_angle(chi - gp[CP_CHI_F])
        along, _ = final_line_coordinates(xr, yr, gp)
        past_exit = along < math.hypot(gp[CP_X_ALI] - gp[CP_X_HAC], gp[CP_Y_ALI] - gp[CP_Y_HAC])
        if psih < gp[CP_PF_SWITCH] or (past_exit and abs(course_err) < gp[CP_PF_SWITCH]):
            gs[CS_PHASE] = PHASE_PREFINAL
        else:
            ex = xr - xc
            ey = yr - yc
            rad = math.sqrt(ex * ex + ey * ey)
            rdot = (ex * xd + ey * yd) / rad
            r_hac = spiral_radius(rf, r2, psih)
            rdot_ref = -2.0 * r2 * psih * vh / r_hac  # d/dt of Eq. 33 with psih' = -V_H/R
            ff = math.atan(max(vh * vh - rdot * rdot, 0.0) / (g * r_hac))
            phi = ff + gp[CP_HAC_KP] * (rad - r_hac) + gp[CP_HAC_KD] * (rdot - rdot_ref)  # Eq. 38
            phi_max = min(bank_max, gp[CP_HAC_BANK_MAX])
            if gp[CP_HAC_ACCEL_RATIO] > 0.0:
                # the PD may at most multiply the spiral's lateral acceleration by this ratio: near
                # 70-80 deg an angle increment multiplies tan(bank) several times, and a vehicle
                # slowing through Mach 1 then turns far inside the spiral and crosses the cone
                phi_max = min(phi_max, math.atan(gp[CP_HAC_ACCEL_RATIO] * math.tan(ff)))
            return d * _clamp(phi, 0.0, phi_max)
    # pre-final: PD on the cross-range to the line through the ALI (Eq. 39)
    _, cross = final_line_coordinates(xr, yr, gp)
    cross_rate = -xd * gp[CP_SIN_CHI_F] + yd * gp[CP_COS_CHI_F]
    phi = -gp[CP_PF_KY] * cross - gp[CP_PF_KYD] * cross_rate
    return _clamp(phi, -gp[CP_PF_BANK_MAX], gp[CP_PF_BANK_MAX])


@njit(cache=True, error_model="numpy")
def update_aero_correction(
    x: np.ndarray,
    act: np.ndarray,
    sensed_lift: float,
    sensed_drag: float,
    gs: np.ndarray,
    gp: np.ndarray,
    onboard: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    dt: float,
) -> None:
    """Filtered Z_L/D and Z_D from sensed accelerations (Eq. 42-43), written into the onboard
    model's scale factors as Eq. 44-45 (``C_D*Z_D`` and ``C_L*Z_L/D*Z_D``)."""
    p = onboard[0]
    if gp[CP_AERO_CORRECTION] < 0.5:
        p[VP_CL_SCALE] = 1.0
        p[VP_CD_SCALE] = 1.0
        return
    lift_m, drag_m, _, _, _, _ = aero_accelerations(x, act[0], act[2], onboard)
    lift_nom = lift_m / p[VP_CL_SCALE]
    drag_nom = drag_m / p[VP_CD_SCALE]
    if drag_nom > 1e-3 and sensed_drag > 1e-3 and lift_nom > 1e-3:
        z_d = sensed_drag / drag_nom  # Eq. 43
        z_ld = (sensed_lift / sensed_drag) / (lift_nom / drag_nom)  # Eq. 42
        k = min(dt / gp[CP_Z_TAU_S], 1.0)
        gs[CS_Z_D] += k * (_clamp(z_d, 0.3, 3.0) - gs[CS_Z_D])
        gs[CS_Z_LD] += k * (_clamp(z_ld, 0.3, 3.0) - gs[CS_Z_LD])
    p[VP_CD_SCALE] = gs[CS_Z_D]  # Eq. 44
    p[VP_CL_SCALE] = gs[CS_Z_LD] * gs[CS_Z_D]  # Eq. 45


@njit(cache=True, error_model="numpy")
def nominal_speedbrake(gs: np.ndarray, gp: np.ndarray) -> float:
    """Nominal deflection of Eq. 25-26 along the flight.

    ``CP_DSB_NOM`` (the correction variable) until the last ``CP_SB_RAMP_PSIH`` of the HAC turn,
    then a linear ramp to the terminal deflection ``CP_DSB_FINAL``, held in the pre-final.  The
    terminal value is the deflection whose equilibrium constant-qbar glide at the ALI has the
    ALI flight-path angle (the steep outer glide slope needs drag: clean, this vehicle's L/D
    there is about 4).  Section 3.3 leaves the nominal schedule open; this is our choice.
    """
    phase = gs[CS_PHASE]
    if phase == PHASE_PREFINAL:
        return gp[CP_DSB_FINAL]
    if phase == PHASE_HAC and gp[CP_SB_RAMP_PSIH] > 0.0 and gs[CS_PSIH] < gp[CP_SB_RAMP_PSIH]:
        w = max(gs[CS_PSIH], 0.0) / gp[CP_SB_RAMP_PSIH]
        return gp[CP_DSB_FINAL] + w * (gp[CP_DSB_NOM] - gp[CP_DSB_FINAL])
    return gp[CP_DSB_NOM]


@njit(cache=True, error_model="numpy")
def _lift_residual(
    alpha: float,
    i_mach: int,
    t_mach: float,
    dsb_act: float,
    dsb_nom: float,
    con: tuple[float, float, float, float, float, float, float, float, float, float, float, float],
    alpha_grid: np.ndarray,
    aero_table: np.ndarray,
) -> tuple[float, float]:
    """Lift acceleration at ``alpha`` minus the lift command of Eq. 19-23 evaluated with the
    drag at ``alpha``; also returns that command's reference flight-path angle.

    ``con`` holds what does not depend on alpha, computed once per law call by
    ``cpcs_commands``: ``(k_cl, k_cd, 2 q / V, qdot_des, g1, sin(gamma_min), sin(gamma_max),
    prefinal blend weight, gamma_ALI, c0, c1, n_acc^2)`` with the lift command of Eq. 22-23
    written ``c0 + c1 gamma_ref`` (the flight-path angle folded into c0) and ``n_acc`` the
    load-factor limit as an acceleration.  ``(i_mach, t_mach)`` is the Mach cell.
    """
    k_cl, k_cd, two_q_v, qdot_des, g1, s_lo, s_hi, w_blend, gamma_ali, c0, c1, n_acc_sq = con
    cx0, cz0, dcx, dcz = coefficient_layers_in_mach_cell(i_mach, t_mach, alpha, alpha_grid, aero_table)
    sa = math.sin(alpha)
    ca = math.cos(alpha)
    cl = (cx0 + dcx * dsb_act) * sa - (cz0 + dcz * dsb_act) * ca  # Eq. 9-11 at the actual deflection
    cd = -(cx0 + dcx * dsb_nom) * ca - (cz0 + dcz * dsb_nom) * sa  # Eq. 9-12 at the nominal one (Eq. 25)
    drag_acc = k_cd * cd
    s = _clamp((qdot_des + two_q_v * drag_acc) / g1, s_lo, s_hi)  # Eq. 19 and 21
    gamma_ref = math.asin(s)
    if w_blend > 0.0:
        # optional: on the outer glide slope fly the ALI flight-path angle, the speedbrake PI of
        # Eq. 26 holding qbar (the split of the approach-and-landing phase it hands over to)
        gamma_ref = (1.0 - w_blend) * gamma_ref + w_blend * gamma_ali
    lift_cmd = c0 + c1 * gamma_ref  # Eq. 22-23
    # load-factor protection on the total aerodynamic load sqrt(L^2 + D^2) (the n of the limit)
    lift_cmd = _clamp(lift_cmd, 0.0, math.sqrt(max(n_acc_sq - drag_acc * drag_acc, 0.0)))
    return k_cl * cl - lift_cmd, gamma_ref


@njit(cache=True, error_model="numpy")
def _bracketed_alpha(
    a0: float,
    a_min: float,
    a_max: float,
    i_m: int,
    t_m: float,
    dsb_act: float,
    dsb_nom: float,
    con: tuple[float, float, float, float, float, float, float, float, float, float, float, float],
    alpha_grid: np.ndarray,
    aero_table: np.ndarray,
) -> tuple[float, float, float]:
    """Root of ``_lift_residual`` in alpha by a bracket around ``a0`` (widened until the residual
    changes sign or the alpha limits are reached) and Illinois steps (bracketed regula falsi:
    superlinear, never leaves the bracket).  Returns alpha, its gamma_ref and the bracket's slope."""
    width = 0.01
    lo = max(a0 - width, a_min)
    hi = min(a0 + width, a_max)
    r_lo, g_lo = _lift_residual(lo, i_m, t_m, dsb_act, dsb_nom, con, alpha_grid, aero_table)
    r_hi, g_hi = _lift_residual(hi, i_m, t_m, dsb_act, dsb_nom, con, alpha_grid, aero_table)
    while r_lo > 0.0 and lo > a_min:
        hi, r_hi, g_hi = lo, r_lo, g_lo
        width *= 3.0
        lo = max(hi - width, a_min)
        r_lo, g_lo = _lift_residual(lo, i_m, t_m, dsb_act, dsb_nom, con, alpha_grid, aero_table)
    while r_hi < 0.0 and hi < a_max:
        lo, r_lo, g_lo = hi, r_hi, g_hi
        width *= 3.0
        hi = min(lo + width, a_max)
        r_hi, g_hi = _lift_residual(hi, i_m, t_m, dsb_act, dsb_nom, con, alpha_grid, aero_table)
    slope = (r_hi - r_lo) / (hi - lo) if hi > lo else 0.0
    if r_lo >= 0.0:
        return lo, g_lo, slope
    if r_hi <= 0.0:
        return hi, g_hi, slope
    side = 0
    alpha = lo
    gamma_ref = g_lo
    for _ in range(30):
        alpha = (lo * r_hi - hi * r_lo) / (r_hi - r_lo)
        r_mid, gamma_ref = _lift_residual(alpha, i_m, t_m, dsb_act, dsb_nom, con, alpha_grid, aero_table)
        if abs(r_mid) < LIFT_RESIDUAL_TOL_MPS2 or hi - lo < 1e-8:
            break
        if r_mid > 0.0:
            hi, r_hi = alpha, r_mid
            if side == 1:
                r_lo *= 0.5
            side = 1
        else:
            lo, r_lo = alpha, r_mid
            if side == -1:
                r_hi *= 0.5
            side = -1
    return alpha, gamma_ref, slope


@njit(cache=True, error_model="numpy")
def cpcs_commands(
    x: np.ndarray,
    act: np.ndarray,
    gs: np.ndarray,
    gp: np.ndarray,
    onboard: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    rwy: np.ndarray,
    dt: float,
    cmd: np.ndarray,
) -> None:
    """Alpha, bank and speedbrake commands of the CPCS laws, written into ``cmd``.

    Longitudinal: Eq. 19-21 give the reference flight-path angle that drives the navigated qbar
    to ``qbar_ref(h)`` with second-order error dynamics and an integral; Eq. 22-23 turn it into a
    lift command; Eq. 24 inverts the (corrected) lift table for alpha (solved jointly with the
    drag of Eq. 19, see the comment in the body).  The speedbrake holds its
    nominal deflection and, after the HAC turn, adds the PI law of Eq. 26.  Lateral: Eq. 37-39.
    ``act`` holds the actual (rate-limited) alpha, bank and speedbrake.
    """
    p, mach_grid, alpha_grid, aero_table, atm_table = onboard
    r = x[0]
    h = r - p[VP_RADIUS_M]
    v = x[3]
    gam = x[4]
    g = p[VP_MU_M3_S2] / (r * r)
    # navigated qbar from the onboard (nominal) atmosphere
    rho, a = atmosphere(h, atm_table)
    q = 0.5 * rho * v * v
    gs[CS_QBAR_NAV] = q
    # lateral first: the lift command needs the bank it will be flown with
    bank_cmd = lateral_command(x, gs, gp, rwy, g, p[VP_BANK_MAX_RAD], p[VP_BANK_RATE_RAD_S])
    # lift-limited bank: never bank beyond what the available lift (a fraction CP_LIFT_MARGIN of
    # the lift at alpha_max, and the load-factor limit) can hold in a level turn; without this a
    # fast HAC entry saturates alpha and the vehicle falls out of the turn
    mach = v / a
    i_m, t_m = grid_position(mach_grid, mach)  # the Mach cell, found once for every lookup below
    a_max = p[VP_ALPHA_MAX_RAD]
    cx0, cz0, dcx, dcz = coefficient_layers_in_mach_cell(i_m, t_m, a_max, alpha_grid, aero_table)
    cl_max = (cx0 + dcx * act[2]) * math.sin(a_max) - (cz0 + dcz * act[2]) * math.cos(a_max)  # Eq. 9-11
    lift_avail = min(cl_max * p[VP_CL_SCALE] * q * p[VP_SREF_M2] / p[VP_MASS_KG], gp[CP_NMAX_G] * 9.81)
    lift_avail *= gp[CP_LIFT_MARGIN]
    if lift_avail > 0.0:
        c = g * math.cos(gam) / lift_avail
        bank_lim = math.acos(c) if c < 1.0 else 0.0
        bank_cmd = _clamp(bank_cmd, -bank_lim, bank_lim)
    # reference qbar (Eq. 13-17)
    q_ref, dq_dh = qbar_reference(h, gp[CP_H1], gp[CP_Q1], gp[CP_H2], gp[CP_H3], gp[CP_QLEVEL], gp[CP_H4], gp[CP_Q4])
    gs[CS_QREF] = q_ref
    e = q_ref - q
    gs[CS_QINT] = _clamp(gs[CS_QINT] + e * dt, -gp[CP_QINT_MAX], gp[CP_QINT_MAX])
    # Eq. 19-24 solved together: the drag in f1 (Eq. 19, D = D0 + D(delta_nom) of Eq. 25) depends
    # on the alpha being commanded, so the alpha command is the root of
    #   lift(alpha) - lift_cmd(alpha) = 0,
    # lift rising and lift_cmd falling with alpha (more drag, steeper gamma_ref).  Evaluating
    # the drag at the previous alpha instead closes a one-step loop whose gain exceeds 1 at
    # high speed and bank (dalpha_cmd/dalpha ~ -9 at Mach 1.2 and 65 deg), a limit cycle.
    dsb_nom = nominal_speedbrake(gs, gp)
    zeta = gp[CP_ZETA]
    om = gp[CP_OMEGA]
    qdot_des = 2.0 * zeta * om * e + om * om * gs[CS_QINT]  # Eq. 20
    if gp[CP_QREF_FEEDFORWARD] > 0.5:
        qdot_des += dq_dh * v * math.sin(gam)
    g1 = -q * v / SCALE_HEIGHT_M - 2.0 * q * g / v
    k_acc = q * p[VP_SREF_M2] / p[VP_MASS_KG]
    cos_bank = max(math.cos(act[1]), 0.17)
    cos_gam = math.cos(gam)
    # Eq. 22-23 (the V cos(gamma)/r term of Eq. 5 kept; rotation neglected as in the paper):
    # lift_cmd = V / cos(bank) * ((gamma_ref - gamma) / tau + g cos(gamma) / V - V cos(gamma) / r)
    c1 = v / (cos_bank * gp[CP_TAU_GAMMA])
    c0 = v / cos_bank * (g * cos_gam / v - v * cos_gam / r) - c1 * gam
    w_blend = gp[CP_PF_GAMMA_BLEND] if gs[CS_PHASE] == PHASE_PREFINAL else 0.0
    n_acc = 0.97 * gp[CP_NMAX_G] * 9.81
    con = (
        k_acc * p[VP_CL_SCALE],
        k_acc * p[VP_CD_SCALE],
        2.0 * q / v,
        qdot_des,
        g1,
        gp[CP_SIN_GAMMA_MIN],
        gp[CP_SIN_GAMMA_MAX],
        w_blend,
        gp[CP_GAMMA_ALI],
        c0,
        c1,
        n_acc * n_acc,
    )
    dsb_act = act[2]
    a_min = p[VP_ALPHA_MIN_RAD]
    # the root moves little between samples: secant steps from the previous command with the
    # previous slope converge in two or three evaluations; if they do not (a table kink, a
    # limit, a first call), the bracketed Illinois search below takes over
    a0 = _clamp(gs[CS_ALPHA_CMD] if gs[CS_ALPHA_CMD] > 0.0 else 0.2, a_min, a_max)
    r0, gamma_ref = _lift_residual(a0, i_m, t_m, dsb_act, dsb_nom, con, alpha_grid, aero_table)
    alpha = a0
    slope = gs[CS_LIFT_SLOPE]
    solved = abs(r0) < LIFT_RESIDUAL_TOL_MPS2
    if slope > 0.0:
        for _ in range(4):
            if solved:
                break
            a1 = _clamp(a0 - r0 / slope, a_min, a_max)
            if a1 == a0:  # pinned at an alpha limit with the command beyond it
                solved = True
                break
            r1, g1_ref = _lift_residual(a1, i_m, t_m, dsb_act, dsb_nom, con, alpha_grid, aero_table)
            if abs(r1) > 0.25 * abs(r0):
                break  # not converging fast: leave it to the bracketed search
            if a1 != a0 and r1 != r0:
                slope_new = (r1 - r0) / (a1 - a0)
                if slope_new > 0.0:
                    slope = slope_new
            a0, r0, alpha, gamma_ref = a1, r1, a1, g1_ref
            solved = abs(r1) < LIFT_RESIDUAL_TOL_MPS2 or (a1 == a_max and r1 < 0.0) or (a1 == a_min and r1 > 0.0)
    if not solved:
        alpha, gamma_ref, slope = _bracketed_alpha(
            a0, a_min, a_max, i_m, t_m, dsb_act, dsb_nom, con, alpha_grid, aero_table
        )
    gs[CS_LIFT_SLOPE] = slope
    gs[CS_GAMMA_REF] = gamma_ref
    gs[CS_ALPHA_CMD] = alpha
    # speedbrake (Eq. 26): a larger deflection lowers qbar, hence the minus signs
    dsb = dsb_nom
    if gs[CS_PHASE] == PHASE_PREFINAL:
        gs[CS_SBINT] = _clamp(gs[CS_SBINT] + e * dt, -gp[CP_SB_INT_MAX], gp[CP_SB_INT_MAX])
        dsb = dsb - gp[CP_SB_KP] * e - gp[CP_SB_KI] * gs[CS_SBINT]
    cmd[0] = alpha
    cmd[1] = bank_cmd
    cmd[2] = _clamp(dsb, p[VP_DSB_MIN_RAD], p[VP_DSB_MAX_RAD])
