"""Compiled truth-model flight segment: sensors, guidance laws, actuators, RK4, events, logs.

``fly_segment`` advances the truth state from ``t`` to ``t_end`` (one guidance cycle) at the
fixed step ``sim[SIM_DT]``.  At every step it senses the truth lift and drag accelerations
(plus optional white noise), calls the guidance laws of ``kind`` on the navigated state (ideal
navigation: the truth state), passes the commands through the rate and magnitude limits of the
truth vehicle, integrates one RK4 step with the controls held, records a log row, and stops
when h first reaches h_ALI (the crossing interpolated inside the step) or on a failure.
"""

import math

import numpy as np
from numba import njit

from taemcli.core.cpcs_laws import CS_PHASE, CS_QREF, CS_Z_D, CS_Z_LD, cpcs_commands, update_aero_correction
from taemcli.core.cpcs_predictor import apply_rate_limits
from taemcli.core.eom import aero_accelerations, load_factor_g, rk4_step_ramped
from taemcli.core.frames import geodetic_to_runway, rk4_ground_distance
from taemcli.core.shuttle_laws import SS_PHASE_LOG, SS_QREF_LOG, shuttle_commands
from taemcli.core.vehicle import VP_RADIUS_M

KIND_CPCS = 0
KIND_SHUTTLE = 1
KIND_OPEN_LOOP = 2

SIM_DT = 0
SIM_H_ALI = 1
SIM_T_MAX = 2
SIM_NOISE_LIFT = 3
SIM_NOISE_DRAG = 4
SIM_V_MIN = 5
SIM_LAW_DT = 6  # guidance-law sample period, a whole number of steps
N_SIM = 7

STATUS_RUNNING = 0
STATUS_ALI = 1
STATUS_TIME_LIMIT = 2
STATUS_NAN = 3
STATUS_LOW_SPEED = 4
STATUS_GROUND = 5

LOG_T = 0
LOG_R = 1
LOG_LON = 2
LOG_LAT = 3
LOG_V = 4
LOG_GAMMA = 5
LOG_PSI = 6
LOG_X = 7
LOG_Y = 8
LOG_ALPHA = 9
LOG_SIGMA = 10
LOG_DSB = 11
LOG_MACH = 12
LOG_QBAR = 13
LOG_QBAR_REF = 14
LOG_N = 15
LOG_CL = 16
LOG_CD = 17
LOG_PHASE = 18
LOG_S = 19
LOG_LIFT_ACC = 20
LOG_DRAG_ACC = 21
LOG_Z_LD = 22
LOG_Z_D = 23
LOG_ALPHA_CMD = 24
LOG_SIGMA_CMD = 25
LOG_DSB_CMD = 26
N_LOG = 27


@njit(cache=True, error_model="numpy")
def seed_compiled_rng(seed: int) -> None:
    """Seed numba's own random generator (sensor noise) for a reproducible flight."""
    np.random.seed(seed)


@njit(cache=True, error_model="numpy")
def guidance_commands(
    kind: int,
    x: np.ndarray,
    act: np.ndarray,
    sensed_lift: float,
    sensed_drag: float,
    gs: np.ndarray,
    gp: np.ndarray,
    onboard: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    rwy: np.ndarray,
    dt: float,
    cmd: np.ndarray,
) -> tuple[float, float]:
    """Dispatch to the guidance laws of ``kind``; returns (qbar_ref for logs, phase)."""
    if kind == KIND_CPCS:
        update_aero_correction(x, act, sensed_lift, sensed_drag, gs, gp, onboard, dt)
        cpcs_commands(x, act, gs, gp, onboard, rwy, dt, cmd)
        return gs[CS_QREF], gs[CS_PHASE]
    if kind == KIND_SHUTTLE:
        shuttle_commands(x, act, gs, gp, onboard, rwy, dt, cmd)
        return gs[SS_QREF_LOG], gs[SS_PHASE_LOG]
    # open loop: constant commands gp[0:3]
    cmd[0] = gp[0]
    cmd[1] = gp[1]
    cmd[2] = gp[2]
    return math.nan, -1.0


@njit(cache=True, error_model="numpy")
def _log_row(
    log: np.ndarray,
    i: int,
    t: float,
    x: np.ndarray,
    act: np.ndarray,
    cmd: np.ndarray,
    rwy: np.ndarray,
    aero: tuple[float, float, float, float, float, float],
    qref: float,
    phase: float,
    s: float,
    gs_zld: float,
    gs_zd: float,
) -> None:
    lift, drag, qbar, mach, cl, cd = aero
    xr, yr = geodetic_to_runway(x[2], x[1], rwy)
    log[i, LOG_T] = t
    for k in range(6):
        log[i, LOG_R + k] = x[k]
    log[i, LOG_X] = xr
    log[i, LOG_Y] = yr
    log[i, LOG_ALPHA] = act[0]
    log[i, LOG_SIGMA] = act[1]
    log[i, LOG_DSB] = act[2]
    log[i, LOG_MACH] = mach
    log[i, LOG_QBAR] = qbar
    log[i, LOG_QBAR_REF] = qref
    log[i, LOG_N] = load_factor_g(lift, drag)
    log[i, LOG_CL] = cl
    log[i, LOG_CD] = cd
    log[i, LOG_PHASE] = phase
    log[i, LOG_S] = s
    log[i, LOG_LIFT_ACC] = lift
    log[i, LOG_DRAG_ACC] = drag
    log[i, LOG_Z_LD] = gs_zld
    log[i, LOG_Z_D] = gs_zd
    log[i, LOG_ALPHA_CMD] = cmd[0]
    log[i, LOG_SIGMA_CMD] = cmd[1]
    log[i, LOG_DSB_CMD] = cmd[2]


@njit(cache=True, error_model="numpy")
def fly_segment(
    kind: int,
    t: float,
    t_end: float,
    x: np.ndarray,
    act: np.ndarray,
    truth: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    onboard: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    rwy: np.ndarray,
    gs: np.ndarray,
    gp: np.ndarray,
    sim: np.ndarray,
    log: np.ndarray,
    n_log: int,
    s_flown: float,
) -> tuple[float, int, int, float]:
    """Fly the truth model from ``t`` to ``t_end`` (or an event).

    ``x`` and ``act`` are advanced in place; log rows are appended from ``n_log`` (the row of
    each step's start is written, and at the ALI crossing the interpolated final row).

    Returns
    -------
    t, n_log, status, s_flown
        New time, number of log rows, a ``STATUS_*`` code, ground distance flown (m).
    """
    p = truth[0]
    dt = sim[SIM_DT]
    h_ali = sim[SIM_H_ALI]
    xn = np.empty(6)
    cmd = np.zeros(3)
    work = np.empty((5, 6))
    act_prev = np.empty(3)
    cap = log.shape[0]
    k_law = max(1, int(round(sim[SIM_LAW_DT] / dt))) if sim[SIM_LAW_DT] > 0.0 else 1
    law_dt = k_law * dt
    qref = math.nan
    phase = -1.0
    while t < t_end - 1e-9:
        aero = aero_accelerations(x, act[0], act[2], truth)
        sensed_lift = aero[0]
        sensed_drag = aero[1]
        if sim[SIM_NOISE_LIFT] > 0.0:
            sensed_lift += sim[SIM_NOISE_LIFT] * np.random.standard_normal()
        if sim[SIM_NOISE_DRAG] > 0.0:
            sensed_drag += sim[SIM_NOISE_DRAG] * np.random.standard_normal()
        # the guidance laws run at their own sample period (commands held in between); the
        # actuators and the equations of motion at the integration step
        sub = int(round(t / dt)) % k_law
        if sub == 0:
            qref, phase = guidance_commands(kind, x, act, sensed_lift, sensed_drag, gs, gp, onboard, rwy, law_dt, cmd)
        if n_log < cap:
            _log_row(log, n_log, t, x, act, cmd, rwy, aero, qref, phase, s_flown, gs[CS_Z_LD], gs[CS_Z_D])
            n_log += 1
        act_prev[:] = act
        apply_rate_limits(cmd, act, p, dt, k_law - sub)
        rk4_step_ramped(x, act_prev, act, dt, truth, work, xn)
        h0 = x[0] - p[VP_RADIUS_M]
        h1 = xn[0] - p[VP_RADIUS_M]
        if not (h1 == h1 and xn[3] == xn[3]):
            return t, n_log, STATUS_NAN, s_flown
        # ground distance in the runway frame, the frame the planned track is measured in
        ds = rk4_ground_distance(work, dt, rwy)
        if h1 <= h_ali:
            f = (h0 - h_ali) / (h0 - h1) if h0 > h1 else 1.0
            for i in range(6):
                x[i] = x[i] + f * (xn[i] - x[i])
            t += f * dt
            s_flown += f * ds
            if n_log < cap:
                aero = aero_accelerations(x, act[0], act[2], truth)
                _log_row(log, n_log, t, x, act, cmd, rwy, aero, qref, phase, s_flown, gs[CS_Z_LD], gs[CS_Z_D])
                n_log += 1
            return t, n_log, STATUS_ALI, s_flown
        s_flown += ds
        x[:] = xn
        t += dt
        if x[3] < sim[SIM_V_MIN]:
            return t, n_log, STATUS_LOW_SPEED, s_flown
        if h1 < 0.0:
            return t, n_log, STATUS_GROUND, s_flown
        if t >= sim[SIM_T_MAX]:
            return t, n_log, STATUS_TIME_LIMIT, s_flown
    return t, n_log, STATUS_RUNNING, s_flown
