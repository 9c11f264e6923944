"""Space Shuttle TAEM guidance laws (Level C; ``reference/shuttle_taem.md``), compiled.

One guidance cycle (every ``gp[SP_CYCLE_S]``, about 1 s) runs, in the order of the reference
section 1: ground-track prediction (range to go, section 2) -> reference profiles (altitude,
sink rate, energy lines, qbar, section 3) -> phase transitions (section 4) -> normal-load-factor
command (section 5) -> speedbrake and roll commands (section 6).  Between cycles the commands are
held; every integration step turns the held Nz command into alpha, as the orbiter's
flight-control system does: ``L = W (NZC + cos(gamma)/cos(phi))`` flown through the onboard lift
table (``alpha_for_lift_coefficient``) corrected by the realised-to-modelled lift ratio (the
accelerometer Nz loop, :func:`nz_loop_lift_ratio`).

Point-mass additions, each the orbiter's rule with this vehicle's numbers: the bank limit of the
total-Nz limit (Level C PHILIMIT) also uses the lift available at the alpha limit, and the lower
qbar limit on Nz is the larger of the constraint-derived level and the lift-derived one (the
orbiter's weight-proportional QBLL).

``gp``/``gs`` are float vectors indexed by the ``SP_*``/``SS_*`` constants, SI and radians (the
orbiter's ft, psf, deg converted; its constants re-derived by ``taemcli.guidance.shuttle_derivation``).
Heights are above the sphere; the HAC aligns the track on ``y = gp[SP_Y_ALI]`` with course 0.
``gp[SP_REF_MODE] = 1`` flies the derivation's reference flight instead: a qbar-profile tracker on
the longitudinal channel, the energy logic off, and DR logged in place of QBREF.
"""

import math

import numpy as np
from numba import njit

from taemcli.core.aero import alpha_for_lift_coefficient, lift_drag_coefficients
from taemcli.core.atmosphere import atmosphere
from taemcli.core.constants import G0_MPS2, SCALE_HEIGHT_M
from taemcli.core.eom import aero_accelerations
from taemcli.core.frames import geodetic_to_runway, runway_velocity, wrap_angle
from taemcli.core.ground_track import hac_center, shuttle_range_to_go
from taemcli.core.vehicle import (
    VP_ALPHA_MAX_RAD,
    VP_ALPHA_MIN_RAD,
    VP_BANK_MAX_RAD,
    VP_CL_SCALE,
    VP_DSB_MAX_RAD,
    VP_DSB_MIN_RAD,
    VP_MASS_KG,
    VP_MU_M3_S2,
    VP_OMEGA_RAD_S,
    VP_RADIUS_M,
    VP_SREF_M2,
)

# --- parameters gp ------------------------------------------------------------------------------
SP_CYCLE_S = 0  # guidance cycle, s
SP_TAN_GS = 1  # tan of the outer glide-slope angle (positive), section 2
SP_X_AIM = 2  # aim point XA, m
SP_H_RWY = 3  # runway elevation above the sphere, m
SP_X_ALI = 4  # ALI abscissa XALI, m
SP_Y_ALI = 5  # line the HAC exit aligns on, m
SP_H_ALI = 6  # HALI (above the sphere), m
SP_X_HAC = 7  # nominal HAC exit XHAC, m
SP_X_MEP = 8  # minimum entry point XMEP, m
SP_RF = 9  # HAC final radius RF, m
SP_R2 = 10  # spiral coefficient R2, m/rad^2 (R1 = 0 as on the orbiter)
SP_RF_MIN = 11  # floor of the in-HAC RF adjustment, m
SP_DRFK = 12  # RF adjustment gain (orbiter -0.8/tan 15 deg)
SP_PSRF = 13  # RF is adjusted only while more than this turn remains, rad
SP_DHOH1 = 14  # low-altitude bias of the RF adjustment: slope, -
SP_DHOH2 = 15  # ... range bias, m
SP_DHOH3 = 16  # ... largest altitude shift, m
SP_PHAVG_C0 = 17  # average acquisition bank PHAVG = clamp(C0 - C1*M, MIN, MAX), rad
SP_PHAVG_C1 = 18  # rad per Mach
SP_PHAVG_MIN = 19
SP_PHAVG_MAX = 20
SP_P2TRN = 21  # 1 -> 2 when RCIR < P2TRN*RTURN
SP_DR3 = 22  # 2 -> 3 when RPRED < -XHAC + DR3, m
SP_H_MIN3 = 23  # ... or h below this, m
SP_PSSTRN = 24  # S-turns only with less turn to go than this, rad
SP_RMINST = 25  # ... and range to go above this, m
SP_PSOHAL = 26  # overhead -> straight-in only with more turn to go than this, rad
SP_RMOH = 27  # ... and range to the ALI above this, m
SP_DOWNMODE = 28  # 1: the overhead alert downmodes to straight-in automatically (else alert only)
SP_PBRC = 29  # altitude reference: range of the linear/cubic joint, m
SP_PBHC = 30  # ... altitude there, m
SP_PBGC = 31  # ... slope of the linear part, -
SP_C3 = 32  # ... cubic coefficients, 1/m and 1/m^2
SP_C4 = 33
SP_EOW_SPT = 34  # range where the energy lines change slope, m
SP_EN = 35  # nominal energy line: 4 values c1 (DR < SPT), c2, c1 (DR >= SPT), c2; m and -
SP_ES = 39  # S-turn line, same layout
SP_EMEP = 43  # minimum-entry-point line
SP_EMOH = 47  # overhead-to-straight-in line
SP_EDELNZ = 51  # half width of the energy corridor on Nz, m
SP_QB_ALI = 52  # reference qbar: value at DR = 0, Pa
SP_QB_LOW = 53  # ... lowest level at DR = DRQ1, Pa
SP_QB_FAR = 54  # ... level from DR = DRQ2 out, Pa
SP_DRQ1 = 55  # m
SP_DRQ2 = 56  # m
SP_GDH_C0 = 57  # GDH = clamp(C0 - C1*(h - h_rwy), MIN, MAX)
SP_GDH_C1 = 58  # 1/m
SP_GDH_MIN = 59
SP_GDH_MAX = 60
SP_DNZCG = 61  # Nz gain on the sink-rate error, g/(m/s)
SP_HDREQG = 62  # altitude-error gain, 1/s
SP_DNZ_MIN = 63  # bounds of the Nz increment, g
SP_DNZ_MAX = 64
SP_DNZ_RATE = 65  # Nz rate limit, g/s
SP_NZ_TOTAL_MAX = 66  # largest total normal load factor commanded, g
SP_QB_MIN_NZ = 67  # qbar levels turned into Nz limits, Pa
SP_QB_MAX_NZ = 68
SP_QBG1 = 69  # 1/s
SP_QBG2 = 70  # g s/Pa
SP_CPMIN = 71  # floor of cos(phi) in the qbar lower limit
SP_QB_FILT = 72  # qbar filter gain, 1/s
SP_QBARDL = 73  # qbar filter rate limit, Pa/s
SP_CDEQD = 74  # qbar-rate filter: QBD = CDEQD*QBD + CQDG*QBARD
SP_CQDG = 75
SP_GEUL = 76  # energy-corridor gains: 1/s and g/(m/s)
SP_GEHD = 77
SP_SB_MACH = 78  # speedbrake modulated below this Mach
SP_SB_SUP = 79  # fixed deflection above it, rad
SP_SB_NOM = 80  # nominal subsonic deflection, rad
SP_SB_KP = 81  # rad/Pa
SP_SB_KI = 82  # rad/(Pa s)
SP_SB_INT_MAX = 83  # bound of the integral term, rad
SP_SB_MIN = 84  # rad
SP_SB_MAX = 85
SP_GPHI = 86  # acquisition roll gain, rad/rad
SP_GR = 87  # HAC radius-error gain, rad/m
SP_GRDOT = 88  # HAC radius-rate gain, rad/(m/s)
SP_GY = 89  # prefinal cross-range gain, rad/m
SP_GYDOT = 90  # rad/(m/s)
SP_YERRLM = 91  # cross-range error limit, m
SP_PHILM0 = 92  # bank limits of phases 0..3, rad
SP_PHILM1 = 93
SP_PHILM2 = 94
SP_PHILM3 = 95
SP_PHILMSUP = 96  # supersonic bank limit, rad
SP_PHIM = 97  # Mach from which the bank limit ramps down to the supersonic limit
SP_REF_MODE = 98  # 1: reference flight (qbar tracker, no energy logic)
SP_REF_KQ = 99  # reference flight: qbar error gain, 1/s
SP_REF_TAU = 100  # ... flight-path time constant, s
SP_PHILS = 101  # slope of that ramp, rad per Mach (negative)
SP_DAP_TAU = 102  # time constant of the lift-ratio filter of the Nz loop, s (0: open loop)
N_SHUTTLE_PARAMS = 103

# --- state gs -----------------------------------------------------------------------------------
SS_PHASE = 0
SS_PHASE_LOG = SS_PHASE  # the phase as logged: 0 S-turn, 1 acquisition, 2 HAC, 3 prefinal
SS_QREF_LOG = 1  # reference qbar QBREF of the last cycle, Pa (logged)
SS_CLOCK = 2  # time since the last guidance cycle, s
SS_TIME = 3  # time since TAEM start, s
SS_NZC = 4  # Nz increment command, g
SS_PHIC = 5  # bank command, rad
SS_DSBC = 6  # speedbrake command, rad
SS_DSBI = 7  # speedbrake integral term, rad
SS_QBARF = 8  # filtered qbar, Pa
SS_QBD = 9  # filtered qbar rate, Pa/s
SS_PSHA = 10  # HAC turn to go (at the tangency point before the HAC), rad
SS_RF = 11  # current RF, m
SS_YSGN = 12  # HAC side: +1 centre on +y (right turn), -1 left turn
SS_MEP = 13  # 1: the HAC exit moved to the minimum entry point
SS_YSTURN = 14  # S-turn direction
SS_OVERHEAD = 15  # 1 overhead, 0 straight-in
SS_DOWNMODED = 16  # 1: downmoded overhead -> straight-in in flight
SS_ALPHA_CMD = 17
SS_RPRED = 18  # predicted range to the threshold, m
SS_DR = 19  # predicted range to the ALI, m
SS_HREF = 20
SS_HERROR = 21
SS_EOW = 22  # energy height h + V^2/(2 g0), m
SS_EN = 23
SS_ES = 24
SS_EMEP = 25
SS_QBREF = 26
SS_DPSAC = 27  # heading error to the tangency, rad
SS_RTURN = 28
SS_RCIR = 29
SS_N_STURN = 30  # number of S-turns flown
SS_T_MEP = 31  # time the minimum entry point was selected, s (-1: never)
SS_HDREF = 32
SS_ZL = 33  # realised over modelled lift, filtered (the Nz loop of the flight control system)
SS_PREV_OK = 34  # 1 once SS_X_PREV holds the state of the previous call
SS_X_PREV = 35  # 6 values
SS_OHALRT = 41  # 1 once the overhead alert (too low for the overhead HAC) was raised
SS_SEQ_N = 42  # number of phases entered (the sequence follows)
SS_SEQ_0 = 43
N_SEQ = 16
N_SHUTTLE_STATE = SS_SEQ_0 + N_SEQ

NZ_AVAIL_FRACTION = 0.9  # keep 10 % of the lift at the alpha limit for the Nz increment

PHASE_STURN = 0
PHASE_ACQUISITION = 1
PHASE_HAC = 2
PHASE_PREFINAL = 3


@njit(cache=True, error_model="numpy")
def _clamp(v: float, lo: float, hi: float) -> float:
    return lo if v < lo else (hi if v > hi else v)


@njit(cache=True, error_model="numpy")
def energy_line(gp: np.ndarray, k: int, dr: float) -> float:
    """Two-segment energy line starting at ``gp[k]`` (``SP_EN``, ``SP_ES``, ...) at range ``dr``."""
    if dr < gp[SP_EOW_SPT]:
        return gp[k] + gp[k + 1] * dr
    return gp[k + 2] + gp[k + 3] * dr


@njit(cache=True, error_model="numpy")
def cubic_coefficients(pbrc: float, pbhc: float, pbgc: float, h_ali: float, t: float) -> tuple[float, float]:
    """C3, C4 of the altitude cubic (section 3): value and slope continuous at PBRC.

    ``t`` is the glide-slope slope -TGGS (positive), ``h_ali`` the altitude at DR = 0.
    """
    d = pbhc - h_ali - t * pbrc
    c3 = (3.0 * d - pbrc * (pbgc - t)) / (pbrc * pbrc)
    c4 = ((pbgc - t) * pbrc - 2.0 * d) / (pbrc * pbrc * pbrc)
    return c3, c4


@njit(cache=True, error_model="numpy")
def reference_altitude(gp: np.ndarray, dr: float) -> tuple[float, float]:
    """HREF and dHREF/dDR at range to go ``dr`` (section 3): linear beyond PBRC, cubic inside,
    the glide slope past the ALI (DR < 0)."""
    t = gp[SP_TAN_GS]
    if dr > gp[SP_PBRC]:
        return gp[SP_PBHC] + gp[SP_PBGC] * (dr - gp[SP_PBRC]), gp[SP_PBGC]
    if dr < 0.0:
        return gp[SP_H_ALI] + t * dr, t
    c3 = gp[SP_C3]
    c4 = gp[SP_C4]
    return gp[SP_H_ALI] + t * dr + dr * dr * (c3 + c4 * dr), t + dr * (2.0 * c3 + 3.0 * c4 * dr)


@njit(cache=True, error_model="numpy")
def reference_qbar(gp: np.ndarray, dr: float) -> tuple[float, float]:
    """QBREF and dQBREF/dDR (section 3): linear from the ALI value at DR = 0 to the low level at
    DRQ1, linear up to the far level at DRQ2, constant beyond (the orbiter's shape)."""
    if dr >= gp[SP_DRQ2]:
        return gp[SP_QB_FAR], 0.0
    if dr >= gp[SP_DRQ1]:
        s = (gp[SP_QB_FAR] - gp[SP_QB_LOW]) / (gp[SP_DRQ2] - gp[SP_DRQ1])
        return gp[SP_QB_LOW] + s * (dr - gp[SP_DRQ1]), s
    s = (gp[SP_QB_LOW] - gp[SP_QB_ALI]) / gp[SP_DRQ1]
    d = max(dr, 0.0)
    return gp[SP_QB_ALI] + s * d, s if dr > 0.0 else 0.0


@njit(cache=True, error_model="numpy")
def hac_exit_x(gs: np.ndarray, gp: np.ndarray) -> float:
    """XHAC, or XMEP once the minimum entry point is selected."""
    return gp[SP_X_MEP] if gs[SS_MEP] > 0.5 else gp[SP_X_HAC]


@njit(cache=True, error_model="numpy")
def ground_track(x: np.ndarray, gs: np.ndarray, gp: np.ndarray, rwy: np.ndarray, mach: float) -> None:
    """Range-to-go prediction of section 2 (``ground_track.shuttle_range_to_go``); writes PSHA,
    RTURN, RCIR, DPSAC, RPRED and DR.  The acquisition turn is predicted at PHAVG(Mach)."""
    xr, yr = geodetic_to_runway(x[2], x[1], rwy)
    xd, yd = runway_velocity(x, rwy)
    phavg = _clamp(gp[SP_PHAVG_C0] - gp[SP_PHAVG_C1] * mach, gp[SP_PHAVG_MIN], gp[SP_PHAVG_MAX])
    rpred, psha, rturn, dpsac, rcir = shuttle_range_to_go(
        xr, yr, math.atan2(yd, xd), x[3], x[4], hac_exit_x(gs, gp), gp[SP_Y_ALI], gs[SS_RF], gp[SP_R2],
        gs[SS_YSGN], gs[SS_PSHA], gs[SS_PHASE] >= PHASE_HAC, phavg, G0_MPS2,
    )  # fmt: skip
    gs[SS_RPRED] = rpred
    gs[SS_PSHA] = psha
    gs[SS_RTURN] = rturn
    gs[SS_DPSAC] = dpsac
    gs[SS_RCIR] = rcir
    gs[SS_DR] = rpred + gp[SP_X_ALI]


@njit(cache=True, error_model="numpy")
def _enter_phase(gs: np.ndarray, phase: float) -> None:
    gs[SS_PHASE] = phase
    n = int(gs[SS_SEQ_N])
    if n < N_SEQ:
        gs[SS_SEQ_0 + n] = phase
        gs[SS_SEQ_N] = n + 1


@njit(cache=True, error_model="numpy")
def init_shuttle_state(gs: np.ndarray, gp: np.ndarray, ysgn: float, overhead: bool, qbar0: float) -> None:
    """Reset the guidance state at TAEM start: phase 1 (acquisition), HAC on side ``ysgn``."""
    gs[:] = 0.0
    gs[SS_CLOCK] = gp[SP_CYCLE_S]  # so that the first call runs a guidance cycle
    gs[SS_RF] = gp[SP_RF]
    gs[SS_YSGN] = ysgn
    gs[SS_OVERHEAD] = 1.0 if overhead else 0.0
    gs[SS_PSHA] = math.pi  # tangency turn to go taken in [0, 2 pi) on the first prediction
    gs[SS_QBARF] = qbar0
    gs[SS_T_MEP] = -1.0
    gs[SS_DSBC] = gp[SP_SB_SUP]
    gs[SS_ZL] = 1.0
    _enter_phase(gs, PHASE_ACQUISITION)


@njit(cache=True, error_model="numpy")
def _median(a: float, b: float, c: float) -> float:
    """MIDVAL of the Level C text: the middle of three values (a clamp when b <= c)."""
    return max(min(a, b), min(max(a, b), c))


@njit(cache=True, error_model="numpy")
def _profiles(gs: np.ndarray, gp: np.ndarray, h: float, v: float, vh: float, qbar: float, dtg: float) -> None:
    """Reference profiles of section 3 and the in-HAC RF adjustment of section 2."""
    dr = gs[SS_DR]
    gs[SS_EOW] = h + v * v / (2.0 * G0_MPS2)
    gs[SS_EN] = energy_line(gp, SP_EN, dr)
    gs[SS_ES] = energy_line(gp, SP_ES, dr)
    gs[SS_EMEP] = energy_line(gp, SP_EMEP, dr)
    href, slope = reference_altitude(gp, dr)
    if gs[SS_PHASE] == PHASE_HAC and gs[SS_PSHA] > gp[SP_PSRF] and gp[SP_REF_MODE] < 0.5:
        # low in the HAC: shrink RF (the path, hence HREF, shortens); grows back, at most to RF
        hrefoh = href - _clamp(gp[SP_DHOH1] * (dr - gp[SP_DHOH2]), 0.0, gp[SP_DHOH3])
        drf = gp[SP_DRFK] * (hrefoh - h) / gs[SS_PSHA]
        gs[SS_RF] = _clamp(gs[SS_RF] + drf, gp[SP_RF_MIN], gp[SP_RF])
    slope = max(slope, min(gp[SP_PBGC], gp[SP_TAN_GS]))  # PBGC is also the floor of dHREF/dDR
    gs[SS_HREF] = href
    gs[SS_HERROR] = href - h
    gs[SS_HDREF] = -vh * slope  # a descent
    qref, _ = reference_qbar(gp, dr)
    gs[SS_QBREF] = qref
    gs[SS_QREF_LOG] = qref if gp[SP_REF_MODE] < 0.5 else dr  # the reference flight logs DR
    qbard = _clamp(gp[SP_QB_FILT] * (qbar - gs[SS_QBARF]), -gp[SP_QBARDL], gp[SP_QBARDL])
    gs[SS_QBARF] += qbard * dtg
    gs[SS_QBD] = gp[SP_CDEQD] * gs[SS_QBD] + gp[SP_CQDG] * qbard


@njit(cache=True, error_model="numpy")
def _transitions(gs: np.ndarray, gp: np.ndarray, h: float) -> None:
    """Phase transitions of section 4 (energy logic off in the reference flight)."""
    phase = gs[SS_PHASE]
    if phase == PHASE_PREFINAL:
        return
    if phase == PHASE_HAC:
        if gs[SS_RPRED] < -hac_exit_x(gs, gp) + gp[SP_DR3] or h < gp[SP_H_MIN3]:
            _enter_phase(gs, PHASE_PREFINAL)
        return
    eow = gs[SS_EOW]
    dr = gs[SS_DR]
    if phase == PHASE_STURN:
        if eow < gs[SS_EN] or dr < gp[SP_RMINST]:
            _enter_phase(gs, PHASE_ACQUISITION)
        return
    if gp[SP_REF_MODE] < 0.5:
        if dr > gp[SP_RMINST] and gs[SS_PSHA] < gp[SP_PSSTRN] and eow > gs[SS_ES]:
            _enter_phase(gs, PHASE_STURN)
            gs[SS_YSTURN] = -gs[SS_YSGN]  # turn away from the HAC side
            gs[SS_N_STURN] += 1.0
            return
        if eow < gs[SS_EMEP] and gs[SS_MEP] < 0.5:
            gs[SS_MEP] = 1.0  # the HAC exit moves to the minimum entry point
            gs[SS_T_MEP] = gs[SS_TIME]
            return  # the geometry changed: transitions resume on the next prediction
        alert = gs[SS_OVERHEAD] > 0.5 and eow < energy_line(gp, SP_EMOH, dr)
        if alert and gs[SS_PSHA] > gp[SP_PSOHAL] and dr > gp[SP_RMOH]:
            gs[SS_OHALRT] = 1.0  # OHALRT: the overhead HAC cannot be made
        if alert and gs[SS_OHALRT] > 0.5 and gp[SP_DOWNMODE] > 0.5:
            gs[SS_YSGN] = -gs[SS_YSGN]  # automatic downmode to straight-in: the HAC to the near side
            gs[SS_OVERHEAD] = 0.0
            gs[SS_DOWNMODED] = 1.0
            gs[SS_PSHA] = math.pi
            return
    if gs[SS_RCIR] < gp[SP_P2TRN] * gs[SS_RTURN]:
        _enter_phase(gs, PHASE_HAC)


@njit(cache=True, error_model="numpy")
def _nz_command(
    gs: np.ndarray, gp: np.ndarray, h: float, hdot: float, cos_phi: float, q_lift: float, dtg: float
) -> None:
    """Normal-load-factor increment of section 5: the altitude/sink-rate law, limited by the
    energy corridor (phases 0-2) and the qbar bounds, then rate limited and bounded.

    The lower qbar bound is the larger of the constraint-derived level and the orbiter's
    lift-derived one, ``q_lift/max(cos(phi), CPMIN)`` (``q_lift``: the qbar of 1-g flight at the
    usable lift coefficient, the orbiter's weight-proportional QBLL).
    """
    gdh = _clamp(gp[SP_GDH_C0] - gp[SP_GDH_C1] * (h - gp[SP_H_RWY]), gp[SP_GDH_MIN], gp[SP_GDH_MAX])
    hderr = gs[SS_HDREF] - hdot
    dnzc = gp[SP_DNZCG] * gdh * (hderr + gp[SP_HDREQG] * gdh * gs[SS_HERROR])
    if gs[SS_PHASE] <= PHASE_HAC:
        emax = gs[SS_EN] + gp[SP_EDELNZ]
        emin = gs[SS_EN] - gp[SP_EDELNZ]
        eul = gp[SP_GEHD] * gdh * (gp[SP_GEUL] * gdh * (emax - gs[SS_EOW]) + hderr)
        ell = gp[SP_GEHD] * gdh * (gp[SP_GEUL] * gdh * (emin - gs[SS_EOW]) + hderr)
        dnzc = _median(dnzc, ell, eul)
    # qbar bounds as Nz limits: push over near the lowest qbar, pull up near the highest
    qbmnnz = max(gp[SP_QB_MIN_NZ], q_lift / max(cos_phi, gp[SP_CPMIN]))
    qul = -(gp[SP_QBG1] * (qbmnnz - gs[SS_QBARF]) - gs[SS_QBD]) * gp[SP_QBG2]
    qll = -(gp[SP_QBG1] * (gp[SP_QB_MAX_NZ] - gs[SS_QBARF]) - gs[SS_QBD]) * gp[SP_QBG2]
    dnzc = _median(dnzc, qll, qul)
    step = _clamp(dnzc - gs[SS_NZC], -gp[SP_DNZ_RATE] * dtg, gp[SP_DNZ_RATE] * dtg)
    gs[SS_NZC] = _clamp(gs[SS_NZC] + step, gp[SP_DNZ_MIN], gp[SP_DNZ_MAX])


@njit(cache=True, error_model="numpy")
def _reference_nz(gs: np.ndarray, gp: np.ndarray, x: np.ndarray, qbar: float, drag_acc: float, g: float) -> None:
    """Reference flight only: Nz increment that makes qbar follow QBREF(DR).

    From qbar' = -2 qbar D/(m V) - (qbar V/H_s + 2 qbar g/V) sin(gamma) (the paper's Eq. 19),
    the flight-path angle giving qbar' = K_q (QBREF - qbar) + dQBREF/dt, reached with the time
    constant ``SP_REF_TAU``.
    """
    v = x[3]
    gam = x[4]
    vh = v * math.cos(gam)
    qref, dq_ddr = reference_qbar(gp, gs[SS_DR])
    qdot_des = gp[SP_REF_KQ] * (qref - qbar) - dq_ddr * vh  # the range to go falls at about V_H
    f1 = 2.0 * qbar * drag_acc / v
    g1 = -qbar * v / SCALE_HEIGHT_M - 2.0 * qbar * g / v
    s = _clamp((qdot_des + f1) / g1, -0.7, 0.1)
    gam_cmd = math.asin(s)
    nzc = v * (gam_cmd - gam) / (gp[SP_REF_TAU] * g * max(math.cos(gs[SS_PHIC]), 0.3))
    gs[SS_NZC] = _clamp(nzc, -1.0, 1.0)


@njit(cache=True, error_model="numpy")
def _speedbrake(gs: np.ndarray, gp: np.ndarray, mach: float, dtg: float, lo: float, hi: float) -> None:
    """Speedbrake of section 6: fixed supersonic, PI on the qbar error around the nominal
    deflection subsonic; fully open in S-turns, closed below the minimum-entry-point energy."""
    if gp[SP_REF_MODE] > 0.5:
        gs[SS_DSBC] = _clamp(gp[SP_SB_SUP] if mach > gp[SP_SB_MACH] else gp[SP_SB_NOM], lo, hi)
        return
    if mach > gp[SP_SB_MACH]:
        dsbc = gp[SP_SB_SUP]
    else:
        qberr = gs[SS_QBREF] - gs[SS_QBARF]  # qbar low -> less brake -> faster
        if lo < gs[SS_DSBC] < hi:  # integrate only off the limits (anti-windup)
            gs[SS_DSBI] = _clamp(gs[SS_DSBI] + gp[SP_SB_KI] * qberr * dtg, -gp[SP_SB_INT_MAX], gp[SP_SB_INT_MAX])
        dsbc = gp[SP_SB_NOM] - gp[SP_SB_KP] * qberr - gs[SS_DSBI]
    if gs[SS_PHASE] == PHASE_STURN:
        dsbc = hi
    elif gs[SS_EOW] < gs[SS_EMEP]:
        dsbc = lo
    gs[SS_DSBC] = _clamp(dsbc, lo, hi)


@njit(cache=True, error_model="numpy")
def _roll(
    gs: np.ndarray,
    gp: np.ndarray,
    x: np.ndarray,
    rwy: np.ndarray,
    mach: float,
    bank_max: float,
    g: float,
    nz_avail: float,
) -> None:
    """Roll command of section 6 for the current phase, within the phase and load-factor limits."""
    phase = gs[SS_PHASE]
    lim = gp[SP_PHILM0 + int(phase)]  # PHILM0..PHILM3 by phase
    # above PHIM the limit ramps down with Mach to the supersonic limit (Level C PHILIMIT)
    lim = _clamp(lim + gp[SP_PHILS] * max(mach - gp[SP_PHIM], 0.0), min(gp[SP_PHILMSUP], lim), lim)
    xr, yr = geodetic_to_runway(x[2], x[1], rwy)
    xd, yd = runway_velocity(x, rwy)
    if phase == PHASE_STURN:
        phic = gs[SS_YSTURN] * lim
    elif phase == PHASE_ACQUISITION:
        phic = gp[SP_GPHI] * gs[SS_DPSAC]
    elif phase == PHASE_HAC:
        vh = math.sqrt(xd * xd + yd * yd)
        xc, yc = hac_center(hac_exit_x(gs, gp), gp[SP_Y_ALI], gs[SS_RF], gs[SS_YSGN])
        ex = xr - xc
        ey = yr - yc
        rcir = math.sqrt(ex * ex + ey * ey)
        rdot = (ex * xd + ey * yd) / rcir
        rturn = gs[SS_RTURN]
        rdotrf = -vh * 2.0 * gp[SP_R2] * max(gs[SS_PSHA], 0.0) / rturn  # d/dt of the spiral radius
        phip2c = math.atan(max(vh * vh - rdot * rdot, 0.0) / (g * rturn))  # coordinated turn
        phi = phip2c + gp[SP_GR] * (rcir - rturn) + gp[SP_GRDOT] * (rdot - rdotrf)
        phic = gs[SS_YSGN] * max(phi, 0.0)
    else:
        yerr = _clamp(yr - gp[SP_Y_ALI], -gp[SP_YERRLM], gp[SP_YERRLM])
        phic = -gp[SP_GY] * yerr - gp[SP_GYDOT] * yd
    # the bank at which the commanded Nz would exceed the total limit (1-g term cos(gamma)/cos(phi)):
    # the structural limit, or the lift the vehicle has at its alpha limit if that is less (a push
    # over, NZC < 0, does not buy bank: it is how the qbar limits recover speed)
    c = math.cos(x[4]) / max(min(gp[SP_NZ_TOTAL_MAX], nz_avail) - max(gs[SS_NZC], 0.0), 1e-3)
    if c < 1.0:
        lim = min(lim, math.acos(c))
    lim = min(lim, bank_max)
    gs[SS_PHIC] = _clamp(phic, -lim, lim)


@njit(cache=True, error_model="numpy")
def guidance_cycle(
    x: np.ndarray,
    act: np.ndarray,
    gs: np.ndarray,
    gp: np.ndarray,
    onboard: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    rwy: np.ndarray,
    qbar: float,
    mach: float,
    dtg: float,
) -> None:
    """One Shuttle TAEM guidance cycle (section 1): updates NZC, PHIC and DSBC in ``gs``."""
    p = onboard[0]
    h = x[0] - p[VP_RADIUS_M]
    v = x[3]
    gam = x[4]
    vh = v * math.cos(gam)
    g = G0_MPS2
    ground_track(x, gs, gp, rwy, mach)
    _profiles(gs, gp, h, v, vh, qbar, dtg)
    _transitions(gs, gp, h)
    # usable lift: a fraction of the lift at the alpha limit (bank and lower qbar limits)
    cl_max, _ = lift_drag_coefficients(mach, p[VP_ALPHA_MAX_RAD], act[2], onboard[1], onboard[2], onboard[3])
    cl_use = max(NZ_AVAIL_FRACTION * cl_max * p[VP_CL_SCALE] * gs[SS_ZL], 1e-3)
    q_lift = p[VP_MASS_KG] * g / (p[VP_SREF_M2] * cl_use)
    if gp[SP_REF_MODE] > 0.5:
        _, drag_acc, _, _, _, _ = aero_accelerations(x, act[0], act[2], onboard)
        _reference_nz(gs, gp, x, qbar, drag_acc, g)
    else:
        _nz_command(gs, gp, h, v * math.sin(gam), math.cos(act[1]), q_lift, dtg)
    lo = max(gp[SP_SB_MIN], p[VP_DSB_MIN_RAD])
    hi = min(gp[SP_SB_MAX], p[VP_DSB_MAX_RAD])
    _speedbrake(gs, gp, mach, dtg, lo, hi)
    _roll(gs, gp, x, rwy, mach, p[VP_BANK_MAX_RAD], g, qbar / q_lift)


@njit(cache=True, error_model="numpy")
def lift_for_nz(nzc: float, x: np.ndarray, bank: float, g_local: float, nz_total_max: float) -> float:
    """Lift acceleration (m/s^2) that flies the Nz increment ``nzc`` at ``bank`` (section 5).

    ``L/m = g0 NZC + (g - V^2/r) cos(gamma)/cos(phi)``: the orbiter's ``W (NZC + cos/cos)`` with
    the 1-g term taken as the exact equilibrium of Eq. 5 (no rotation), bounded to the total limit.
    """
    v = x[3]
    one_g = (g_local - v * v / x[0]) * math.cos(x[4]) / max(math.cos(bank), 0.1)
    return _clamp(G0_MPS2 * nzc + one_g, 0.0, nz_total_max * G0_MPS2)


@njit(cache=True, error_model="numpy")
def nz_loop_lift_ratio(
    x: np.ndarray,
    act: np.ndarray,
    gs: np.ndarray,
    gp: np.ndarray,
    onboard: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    dt: float,
) -> None:
    """Filtered ratio of realised to modelled lift over the last step, into ``gs[SS_ZL]``.

    The orbiter's flight-control system closes its Nz loop on accelerometers, so the guidance's Nz
    command is met whatever the error of the lift table or the atmosphere.  For the point mass the
    realised lift follows from the navigated state change, Eq. 5-6 less their non-aerodynamic
    terms (gravity, curvature, rotation) at the step's mid-point; ``act`` was held over the step.
    """
    p = onboard[0]
    xp = gs[SS_X_PREV : SS_X_PREV + 6]
    if gs[SS_PREV_OK] > 0.5 and dt > 0.0 and gp[SP_DAP_TAU] > 0.0:
        dpsi = wrap_angle(x[5] - xp[5])
        r = 0.5 * (x[0] + xp[0])
        phi = 0.5 * (x[2] + xp[2])
        v = 0.5 * (x[3] + xp[3])
        gam = 0.5 * (x[4] + xp[4])
        psi = xp[5] + 0.5 * dpsi
        om = p[VP_OMEGA_RAD_S]
        cg, sg, cp, sp, cf, sf = (
            math.cos(gam),
            math.sin(gam),
            math.cos(psi),
            math.sin(psi),
            math.cos(phi),
            math.sin(phi),
        )
        n_gam = (
            (v * v - p[VP_MU_M3_S2] / r) * cg / r + 2.0 * om * v * cf * sp + om * om * r * cf * (cg * cf + sg * cp * sf)
        )
        n_psi = (
            v * v * cg * sp * math.tan(phi) / r
            - 2.0 * om * v * (math.tan(gam) * cp * cf - sf)
            + om * om * r / cg * sp * sf * cf
        )
        lift_cos = v * (x[4] - xp[4]) / dt - n_gam  # L cos(sigma)/m
        lift_sin = (v * dpsi / dt - n_psi) * cg  # L sin(sigma)/m
        l0, _, _, _, _, _ = aero_accelerations(xp, act[0], act[2], onboard)
        l1, _, _, _, _, _ = aero_accelerations(x, act[0], act[2], onboard)
        l_mod = 0.5 * (l0 + l1)
        if l_mod > 0.5:  # m/s^2: below that the ratio is noise
            z = _clamp(math.sqrt(lift_cos * lift_cos + lift_sin * lift_sin) / l_mod, 0.5, 2.0)
            gs[SS_ZL] += min(dt / gp[SP_DAP_TAU], 1.0) * (z - gs[SS_ZL])
    for k in range(6):
        xp[k] = x[k]
    gs[SS_PREV_OK] = 1.0


@njit(cache=True, error_model="numpy")
def shuttle_commands(
    x: np.ndarray,
    act: np.ndarray,
    gs: np.ndarray,
    gp: np.ndarray,
    onboard: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    rwy: np.ndarray,
    dt: float,
    cmd: np.ndarray,
) -> None:
    """Alpha, bank and speedbrake commands (rad) of the Shuttle TAEM guidance, into ``cmd``.

    Runs a guidance cycle (:func:`guidance_cycle`) when ``gp[SP_CYCLE_S]`` has elapsed and holds
    its Nz, bank and speedbrake commands in between; every call turns the held Nz command into
    alpha with the current qbar, Mach and actual bank (``act``: actual alpha, bank, speedbrake).
    """
    p, mach_grid, alpha_grid, aero_table, atm_table = onboard
    r = x[0]
    h = r - p[VP_RADIUS_M]
    v = x[3]
    rho, a = atmosphere(h, atm_table)
    qbar = 0.5 * rho * v * v
    mach = v / a
    nz_loop_lift_ratio(x, act, gs, gp, onboard, dt)
    if gs[SS_CLOCK] >= gp[SP_CYCLE_S] - 1e-6:
        gs[SS_CLOCK] = 0.0
        guidance_cycle(x, act, gs, gp, onboard, rwy, qbar, mach, gp[SP_CYCLE_S])
    gs[SS_CLOCK] += dt
    gs[SS_TIME] += dt
    g_local = p[VP_MU_M3_S2] / (r * r)
    lift = lift_for_nz(gs[SS_NZC], x, act[1], g_local, gp[SP_NZ_TOTAL_MAX])
    cl_cmd = lift * p[VP_MASS_KG] / (max(qbar, 1.0) * p[VP_SREF_M2])
    alpha, _ = alpha_for_lift_coefficient(
        cl_cmd, mach, act[2], p[VP_CL_SCALE] * gs[SS_ZL], mach_grid, alpha_grid, aero_table,
        p[VP_ALPHA_MIN_RAD], p[VP_ALPHA_MAX_RAD], gs[SS_ALPHA_CMD] if gs[SS_ALPHA_CMD] > 0.0 else 0.2,
    )  # fmt: skip
    gs[SS_ALPHA_CMD] = alpha
    cmd[0] = alpha
    cmd[1] = gs[SS_PHIC]
    cmd[2] = gs[SS_DSBC]
