"""CPCS predictor and cascade corrector (paper Section 5, Eq. 40-41).

The predictor integrates the same equations of motion (Eq. 1-6) and the same guidance laws as
the closed loop (``cpcs_laws.cpcs_commands``) from the current state to h_ALI, with the onboard
vehicle model (nominal times the in-flight corrections of Eq. 44-45).  The correction function
is Eq. 40, ``f = s_total - s_pred``, measured along the planned track at the moment the
predicted altitude reaches h_ALI: the planned track length still to go there (positive when the
prediction falls short of the ALI, negative past it).

The cascade corrector solves ``f(x) = 0`` by the secant method (Eq. 41), first on the qbar level
(until |f| < 100 m), then on the HAC final radius R_F (until |f| < 5 m); once the HAC is entered
R_F is frozen and only the nominal speedbrake deflection is corrected.  When the qbar level is
at a bound and the error remains, the nominal speedbrake deflection is corrected instead (the
rule of Section 3.3).  Optionally (``CFG_LOW_ENERGY``, not in the paper) low-energy stages follow
when every paper variable is on its range-extending bound and the prediction still falls short:
the terminal deflection comes down, then the HAC moves toward the ALI; they are undone first
when the prediction goes long (``_low_energy_stages``).
"""

import math

import numpy as np
from numba import njit

from taemcli.core.cpcs_laws import (
    CP_DSB_FINAL,
    CP_DSB_FINAL_MAX,
    CP_DSB_NOM,
    CP_PREFINAL_M,
    CP_QLEVEL,
    CP_RF,
    CS_INFEASIBLE,
    CS_LTAN_PREV,
    CS_PHASE,
    CS_SLOPE_PF,
    CS_SLOPE_Q,
    CS_SLOPE_RF,
    CS_SLOPE_SB,
    CS_SLOPE_SB_FINAL,
    PHASE_ACQUISITION,
    PHASE_PREFINAL,
    cpcs_commands,
    set_hac_exit,
    track_length_to_ali,
)
from taemcli.core.eom import rate_limited, rk4_step_ramped
from taemcli.core.frames import rk4_ground_distance, runway_velocity
from taemcli.core.vehicle import (
    VP_ALPHA_MAX_RAD,
    VP_ALPHA_MIN_RAD,
    VP_ALPHA_RATE_RAD_S,
    VP_BANK_MAX_RAD,
    VP_BANK_RATE_RAD_S,
    VP_DSB_MAX_RAD,
    VP_DSB_MIN_RAD,
    VP_DSB_RATE_RAD_S,
    VP_MU_M3_S2,
    VP_RADIUS_M,
)

# corrector configuration vector
CFG_DT_PRED = 0
CFG_T_MAX = 1
CFG_H_ALI = 2
CFG_TOL_Q = 3
CFG_TOL_RF = 4
CFG_MAX_IT = 5
CFG_Q_MIN = 6
CFG_Q_MAX = 7
CFG_RF_MIN = 8
CFG_RF_MAX = 9
CFG_SB_MIN = 10
CFG_SB_MAX = 11
CFG_RF_FREEZE_S = 12  # R_F (and the qbar level) freeze this long before the HAC tangency, s
CFG_LAW_DT = 13  # guidance-law sample period (a whole number of predictor steps), s
CFG_LOW_ENERGY = 14  # 1: the low-energy stages follow the paper's cascade (_low_energy_stages)
CFG_PF_MIN = 15  # shortest pre-final the low-energy stage may set (minimum entry point), m
CFG_PF_NOM = 16  # the planned pre-final length, its upper bound, m
N_CORRECTOR_CFG = 17

STAGE_NONE = 0
STAGE_QBAR = 1
STAGE_RF = 2
STAGE_SPEEDBRAKE = 3
STAGE_TERMINAL_SPEEDBRAKE = 4  # low-energy stages (not in the paper): terminal deflection,
STAGE_PREFINAL = 5  # then the HAC moved toward the ALI
LOW_ENERGY_STAGES = (STAGE_TERMINAL_SPEEDBRAKE, STAGE_PREFINAL)

PRED_T = 0
PRED_X = 1  # 6 state columns follow
N_PRED_COLS = 10  # t, 6 states, alpha, bank, speedbrake


@njit(cache=True, error_model="numpy")
def apply_rate_limits(
    cmd: np.ndarray,
    act: np.ndarray,
    p: np.ndarray,
    dt: float,
    steps_left: int = 1,
) -> None:
    """Actuator model: rate and magnitude limits of alpha, bank and speedbrake (in place).

    Between two guidance-law samples each actuator travels in a straight line, at constant rate,
    to the rate-limited command: after a sample it is ``steps_left`` integration steps of ``dt``
    from the next one and moves ``1/steps_left`` of the way to
    ``rate_limited(cmd, act, rate, steps_left*dt)``.  Stepping this from every sub-step gives
    the same straight line whatever the step, so the actuator history (hence the trajectory)
    does not depend on the integration step, only on the law period.
    """
    span = dt * steps_left
    k = 1.0 / steps_left
    target = rate_limited(cmd[0], act[0], p[VP_ALPHA_RATE_RAD_S], span, p[VP_ALPHA_MIN_RAD], p[VP_ALPHA_MAX_RAD])
    act[0] += k * (target - act[0])
    target = rate_limited(cmd[1], act[1], p[VP_BANK_RATE_RAD_S], span, -p[VP_BANK_MAX_RAD], p[VP_BANK_MAX_RAD])
    act[1] += k * (target - act[1])
    target = rate_limited(cmd[2], act[2], p[VP_DSB_RATE_RAD_S], span, p[VP_DSB_MIN_RAD], p[VP_DSB_MAX_RAD])
    act[2] += k * (target - act[2])


@njit(cache=True, error_model="numpy")
def predict_range_to_ali(
    x0: np.ndarray,
    act0: np.ndarray,
    gs0: np.ndarray,
    gp: np.ndarray,
    onboard: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    rwy: np.ndarray,
    cfg: np.ndarray,
    traj: np.ndarray,
) -> tuple[float, float, float, int]:
    """Predict the flight to h_ALI and the range error of Eq. 40.

    Parameters
    ----------
    x0, act0, gs0 : ndarray
        Current state, actuator positions and guidance state (not modified).
    traj : ndarray
        ``(n, N_PRED_COLS)`` array to record the predicted trajectory in, or a ``(0, N)`` array.

    Returns
    -------
    miss_m : float
        ``s_total - s_pred`` (Eq. 40) at h_ALI: positive short of the ALI.  ``nan`` when the
        prediction failed (time limit or loss of speed).
    s_pred_m : float
        Ground distance flown by the prediction.
    t_flight_s : float
        Predicted time to h_ALI.
    n_rows : int
        Rows written to ``traj``.
    """
    p = onboard[0]
    dt = cfg[CFG_DT_PRED]
    h_ali = cfg[CFG_H_ALI]
    x = x0.copy()
    xn = np.empty(6)
    act = act0.copy()
    cmd = np.zeros(3)
    gs = gs0.copy()
    work = np.empty((5, 6))
    act_prev = np.empty(3)
    s_flown = 0.0
    t = 0.0
    rows = 0
    cap = traj.shape[0]
    # the laws are sampled at the same period as in the closed loop, whatever the integration
    # step: the sample rate is part of the guided system, the step only of its integration
    k_law = max(1, int(round(cfg[CFG_LAW_DT] / dt))) if cfg[CFG_LAW_DT] > 0.0 else 1
    law_dt = k_law * dt
    step = 0
    while t < cfg[CFG_T_MAX]:
        sub = step % k_law
        if sub == 0:
            cpcs_commands(x, act, gs, gp, onboard, rwy, law_dt, cmd)
        step += 1
        act_prev[:] = act
        apply_rate_limits(cmd, act, p, dt, k_law - sub)
        if rows < cap:
            traj[rows, 0] = t
            for i in range(6):
                traj[rows, 1 + i] = x[i]
            traj[rows, 7] = act[0]
            traj[rows, 8] = act[1]
            traj[rows, 9] = act[2]
            rows += 1
        rk4_step_ramped(x, act_prev, act, dt, onboard, work, xn)
        ds = rk4_ground_distance(work, dt, rwy)
        h0 = x[0] - p[VP_RADIUS_M]
        h1 = xn[0] - p[VP_RADIUS_M]
        if not (h1 == h1) or xn[3] < 20.0:
            return math.nan, s_flown, t, rows
        if h1 <= h_ali:
            f = (h0 - h_ali) / (h0 - h1) if h0 > h1 else 1.0
            for i in range(6):
                x[i] = x[i] + f * (xn[i] - x[i])
            s_flown += f * ds
            t += f * dt
            if rows < cap:
                traj[rows, 0] = t
                for i in range(6):
                    traj[rows, 1 + i] = x[i]
                traj[rows, 7] = act[0]
                traj[rows, 8] = act[1]
                traj[rows, 9] = act[2]
                rows += 1
            g = p[VP_MU_M3_S2] / (x[0] * x[0])
            return track_length_to_ali(x, gs, gp, rwy, g), s_flown, t, rows
        s_flown += ds
        t += dt
        x[:] = xn
    return math.nan, s_flown, t, rows


@njit(cache=True, error_model="numpy")
def secant_next(xa: float, fa: float, slope: float, lo: float, hi: float) -> float:
    """Next iterate of Eq. 41, ``x - f(x) / slope``, clamped to [lo, hi].

    ``slope`` is the secant slope ``(f(x^k) - f(x^{k-1})) / (x^k - x^{k-1})`` or, on the first
    step of a cycle, the warm-start slope from the sensitivity analysis or the previous cycle.
    """
    xb = xa - fa / slope
    if xb < lo:
        return lo
    if xb > hi:
        return hi
    return xb


@njit(cache=True, error_model="numpy")
def secant_slope(xa: float, fa: float, xb: float, fb: float, slope: float) -> float:
    """Secant slope through two evaluations; keeps ``slope`` when they cannot define one."""
    if xb != xa and fb != fa:
        s_new = (fb - fa) / (xb - xa)
        if s_new != 0.0 and s_new == s_new:
            return s_new
    return slope


@njit(cache=True, error_model="numpy")
def _set_variable(gp: np.ndarray, k: int, value: float) -> None:
    """Set correction variable ``gp[k]`` and what is derived from it (the HAC exit point follows
    the pre-final length)."""
    gp[k] = value
    if k == CP_PREFINAL_M:
        set_hac_exit(gp)


@njit(cache=True, error_model="numpy")
def _secant(
    k: int,
    lo: float,
    hi: float,
    slope_index: int,
    tol: float,
    max_it: int,
    f0: float,
    x0: np.ndarray,
    act0: np.ndarray,
    gs: np.ndarray,
    gp: np.ndarray,
    onboard: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    rwy: np.ndarray,
    cfg: np.ndarray,
    traj: np.ndarray,
) -> tuple[float, int, bool]:
    """Secant iteration (Eq. 41) on ``gp[k]`` within [lo, hi], warm-started from the slope in
    ``gs[slope_index]``.  Leaves ``gp[k]`` at the best value found and the last slope in ``gs``.

    Returns ``(f_best, predictions, at_bound)``; ``at_bound`` is True when the solution lies
    beyond a bound (the variable has no authority left in that direction).
    """
    xa = gp[k]
    fa = f0
    best_x = xa
    best_f = fa
    slope = gs[slope_index]
    if slope == 0.0 or not (slope == slope):
        slope = 1.0
    n = 0
    at_bound = False
    for _ in range(max_it):
        xb = secant_next(xa, fa, slope, lo, hi)
        if xb == xa:
            at_bound = True
            break
        _set_variable(gp, k, xb)
        fb, _, _, _ = predict_range_to_ali(x0, act0, gs, gp, onboard, rwy, cfg, traj)
        n += 1
        if not (fb == fb):
            # failed prediction: step back halfway toward the last good value
            _set_variable(gp, k, 0.5 * (xa + xb))
            fb, _, _, _ = predict_range_to_ali(x0, act0, gs, gp, onboard, rwy, cfg, traj)
            n += 1
            if not (fb == fb):
                break
            xb = gp[k]
        if abs(fb) < abs(best_f):
            best_x = xb
            best_f = fb
        if abs(fb) < tol:
            break
        slope = secant_slope(xa, fa, xb, fb, slope)
        xa = xb
        fa = fb
    _set_variable(gp, k, best_x)
    gs[slope_index] = slope
    if abs(best_f) >= tol and (best_x == lo or best_x == hi):
        at_bound = True
    return best_f, n, at_bound


@njit(cache=True, error_model="numpy")
def _scan(
    k: int,
    lo: float,
    hi: float,
    n_points: int,
    f_now: float,
    x0: np.ndarray,
    act0: np.ndarray,
    gs: np.ndarray,
    gp: np.ndarray,
    onboard: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    rwy: np.ndarray,
    cfg: np.ndarray,
    traj: np.ndarray,
) -> tuple[float, int]:
    """Coarse scan of ``gp[k]`` over [lo, hi] keeping the value of smallest |f|.

    The secant needs a monotonic range function; the range against the qbar level is not
    always monotonic (high qbar buys L/D but costs energy in a fast HAC turn), so when the
    secant ends on a bound with the error open the scan looks for an interior optimum.
    """
    best_x = gp[k]
    best_f = f_now
    n = 0
    for i in range(n_points):
        v = lo + (hi - lo) * i / (n_points - 1)
        if v == best_x:
            continue  # the current value (often the bound the secant stopped at): f_now is its error
        gp[k] = v
        f, _, _, _ = predict_range_to_ali(x0, act0, gs, gp, onboard, rwy, cfg, traj)
        n += 1
        if f == f and abs(f) < abs(best_f):
            best_f = f
            best_x = v
    gp[k] = best_x
    return best_f, n


@njit(cache=True, error_model="numpy")
def _low_energy_stages(
    f: float,
    tol: float,
    early: bool,
    x: np.ndarray,
    act: np.ndarray,
    gs: np.ndarray,
    gp: np.ndarray,
    onboard: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    rwy: np.ndarray,
    cfg: np.ndarray,
    traj: np.ndarray,
) -> tuple[float, int, int, float]:
    """Low-energy stages (not in the paper, which reports such cases as infeasible).

    Short (``f > tol``), after the paper's cascade has put its variables on their
    range-extending bounds: the nominal deflection goes to its lower bound, then the *terminal*
    deflection of our schedule comes down to the same bound (in a vehicle short of energy, the
    brake the schedule opens for the ALI glide is range thrown away), then, before the HAC only
    (``early``), the HAC moves toward the ALI along the final line, the pre-final shortening down
    to ``CFG_PF_MIN``: the Shuttle's minimum entry point, which the baseline has too.
    Long (``f < -tol``): the same stages undone, last first, before any paper variable moves.
    Returns ``(f, predictions, stage, value)`` of the last stage that acted.
    """
    n = 0
    stage = STAGE_NONE
    value = math.nan
    short = f > tol
    sb_min = cfg[CFG_SB_MIN]
    for i in range(3):
        if abs(f) <= tol:
            break
        which = i if short else 2 - i  # short: nominal, terminal, pre-final; long: the reverse
        if which == 0:
            if not short or gp[CP_DSB_NOM] <= sb_min:
                continue  # (long: the nominal deflection is the paper's stage, not undone here)
            k, lo, hi, slope_index, code = CP_DSB_NOM, sb_min, cfg[CFG_SB_MAX], CS_SLOPE_SB, STAGE_SPEEDBRAKE
        elif which == 1:
            lo, hi = sb_min, gp[CP_DSB_FINAL_MAX]
            if (gp[CP_DSB_NOM] > sb_min or gp[CP_DSB_FINAL] <= lo) if short else gp[CP_DSB_FINAL] >= hi:
                continue
            k, slope_index, code = CP_DSB_FINAL, CS_SLOPE_SB_FINAL, STAGE_TERMINAL_SPEEDBRAKE
        else:
            lo, hi = cfg[CFG_PF_MIN], cfg[CFG_PF_NOM]
            if not early or (gp[CP_PREFINAL_M] <= lo if short else gp[CP_PREFINAL_M] >= hi):
                continue
            k, slope_index, code = CP_PREFINAL_M, CS_SLOPE_PF, STAGE_PREFINAL
        f, m, _ = _secant(k, lo, hi, slope_index, tol, int(cfg[CFG_MAX_IT]), f, x, act, gs, gp, onboard, rwy, cfg, traj)
        n += m
        stage, value = code, gp[k]
    return f, n, stage, value


@njit(cache=True, error_model="numpy")
def cpcs_correct(
    x: np.ndarray,
    act: np.ndarray,
    gs: np.ndarray,
    gp: np.ndarray,
    onboard: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    rwy: np.ndarray,
    cfg: np.ndarray,
) -> tuple[int, int, float, float]:
    """One guidance cycle of the cascade corrector; updates ``gp`` in place.

    Returns
    -------
    stage : int
        The last stage that acted (``STAGE_*``), ``STAGE_NONE`` if the prediction was inside
        the tolerance already.
    predictions : int
        Number of predicted trajectories (secant iterations, the first evaluation included).
    miss_m : float
        Range error of Eq. 40 after the correction.
    value : float
        The corrected variable's new value (Pa, m or rad).
    """
    traj = np.empty((0, 10))
    f, _, _, _ = predict_range_to_ali(x, act, gs, gp, onboard, rwy, cfg, traj)
    n = 1
    if not (f == f):
        gs[CS_INFEASIBLE] = 1.0
        return STAGE_NONE, n, f, math.nan
    max_it = int(cfg[CFG_MAX_IT])
    tol_q = cfg[CFG_TOL_Q]
    tol_rf = cfg[CFG_TOL_RF]
    stage = STAGE_NONE
    value = math.nan
    gs[CS_INFEASIBLE] = 0.0
    # R_F is frozen at HAC entry (Section 5.1); it is frozen slightly earlier, a set time before
    # the tangency point, because moving the cone while the vehicle rolls into it spoils the
    # roll-in that the acquisition law has already started
    xd, yd = runway_velocity(x, rwy)
    vh = math.sqrt(xd * xd + yd * yd)
    early = gs[CS_PHASE] == PHASE_ACQUISITION and (
        gs[CS_LTAN_PREV] <= 0.0 or gs[CS_LTAN_PREV] > vh * cfg[CFG_RF_FREEZE_S]
    )
    low_energy = cfg[CFG_LOW_ENERGY] > 0.5
    if early:
        if low_energy and f < -tol_rf:
            # long: the low-energy stages are undone before any paper variable moves
            f, m, stage, value = _low_energy_stages(f, tol_rf, True, x, act, gs, gp, onboard, rwy, cfg, traj)
            n += m
        if abs(f) > tol_q:
            f, m, at_bound = _secant(
                CP_QLEVEL,
                cfg[CFG_Q_MIN],
                cfg[CFG_Q_MAX],
                CS_SLOPE_Q,
                tol_q,
                max_it,
                f,
                x,
                act,
                gs,
                gp,
                onboard,
                rwy,
                cfg,
                traj,
            )
            n += m
            stage = STAGE_QBAR
            value = gp[CP_QLEVEL]
            if at_bound and abs(f) > tol_q:
                f, m = _scan(CP_QLEVEL, cfg[CFG_Q_MIN], cfg[CFG_Q_MAX], 6, f, x, act, gs, gp, onboard, rwy, cfg, traj)
                n += m
                value = gp[CP_QLEVEL]
            if at_bound and abs(f) > tol_q:
                # Section 3.3: no qbar level closes the error; move the nominal speedbrake
                f, m, _ = _secant(
                    CP_DSB_NOM,
                    cfg[CFG_SB_MIN],
                    cfg[CFG_SB_MAX],
                    CS_SLOPE_SB,
                    tol_q,
                    max_it,
                    f,
                    x,
                    act,
                    gs,
                    gp,
                    onboard,
                    rwy,
                    cfg,
                    traj,
                )
                n += m
                stage = STAGE_SPEEDBRAKE
                value = gp[CP_DSB_NOM]
        rf_at_bound = False
        if abs(f) > tol_rf:
            f, m, rf_at_bound = _secant(
                CP_RF,
                cfg[CFG_RF_MIN],
                cfg[CFG_RF_MAX],
                CS_SLOPE_RF,
                tol_rf,
                max_it,
                f,
                x,
                act,
                gs,
                gp,
                onboard,
                rwy,
                cfg,
                traj,
            )
            n += m
            stage = STAGE_RF
            value = gp[CP_RF]
        if low_energy and rf_at_bound and f > tol_rf:
            f, m, st, v = _low_energy_stages(f, tol_rf, True, x, act, gs, gp, onboard, rwy, cfg, traj)
            n += m
            if st != STAGE_NONE:
                stage, value = st, v
        if abs(f) > tol_q:
            # every stage is at a bound and the error is still above the coarse tolerance: no
            # feasible profile reaches this runway from here (the paper's failure mode)
            gs[CS_INFEASIBLE] = 1.0
    elif abs(f) > tol_rf:
        # after the HAC entry only the speedbrake corrects: the nominal deflection in force, i.e.
        # CP_DSB_NOM in the HAC (it sets the ramp's start) and the terminal one in the pre-final
        k_sb = CP_DSB_FINAL if gs[CS_PHASE] == PHASE_PREFINAL else CP_DSB_NOM
        in_hac = k_sb == CP_DSB_NOM and low_energy
        if in_hac and f < -tol_rf:
            # long: a lowered terminal deflection goes back up before the nominal one moves
            f, m, st, v = _low_energy_stages(f, tol_rf, False, x, act, gs, gp, onboard, rwy, cfg, traj)
            n += m
            if st != STAGE_NONE:
                stage, value = st, v
        if abs(f) > tol_rf:
            f, m, _ = _secant(
                k_sb,
                cfg[CFG_SB_MIN],
                cfg[CFG_SB_MAX],
                CS_SLOPE_SB,
                tol_rf,
                max_it,
                f,
                x,
                act,
                gs,
                gp,
                onboard,
                rwy,
                cfg,
                traj,
            )
            n += m
            stage = STAGE_SPEEDBRAKE
            value = gp[k_sb]
        if in_hac and f > tol_rf and gp[CP_DSB_NOM] <= cfg[CFG_SB_MIN]:
            # still short with the nominal deflection closed: the terminal one comes down
            f, m, st, v = _low_energy_stages(f, tol_rf, False, x, act, gs, gp, onboard, rwy, cfg, traj)
            n += m
            if st != STAGE_NONE:
                stage, value = st, v
    return stage, n, f, value
