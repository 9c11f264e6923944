"""``taem optimize``: solve Eq. 27, verify the solution, compare ground tracks, write the results.

Steps of :func:`run_optimize`:

1. fly the CPCS nominal case (initial guess and ``qbar_ref(h)``, :mod:`taemcli.campaigns.optimize`);
2. solve the Hermite-Simpson NLP with IPOPT on the requested mesh;
3. re-integrate the solution open loop with the project's RK4 (``taemcli.core.eom.rk4_step``,
   0.1 s) from its control history: alpha, bank (and speedbrake) from the collocation's
   piecewise-cubic Hermite interpolant (knots at nodes and midpoints, slopes = the rate controls),
   held over each step at their mid-step values; report final-condition errors and path-constraint
   violations along the re-integrated flight;
4. mesh refinement: solve again with the intervals doubled (2 nodes - 1 nodes), warm-started from
   the first solution, and report the relative change of the objective;
5. compare the optimal ground track with the CPCS flown track (Shuttle-style spiral HAC), the
   Shuttle TAEM flown track when that guidance is available, and the geometric generators of
   :mod:`taemcli.campaigns.ground_track_compare`, all closed to the CPCS flown length.

:func:`write_optimize` writes ``optimal.csv``, ``optimize_summary.json``,
``ground_track_comparison.csv``, ``tracks.csv`` and ``report.pdf``.
"""

from __future__ import annotations

import json
import math
import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from scipy.interpolate import CubicHermiteSpline

from taemcli.campaigns import ground_track_compare as G
from taemcli.campaigns import optimize as O
from taemcli.campaigns.flight_case import build_case, fly_case, trajectory_frame
from taemcli.core import closed_loop as C
from taemcli.core.eom import aero_accelerations, load_factor_g, rk4_step
from taemcli.core.frames import geodetic_to_runway, runway_velocity, wrap_angle
from taemcli.core.vehicle import VP_CD_SCALE, VP_CL_SCALE, VP_RADIUS_M, VP_RHO_SCALE
from taemcli.model.campaign import Campaign
from taemcli.model.convert import runway_array, vehicle_arrays
from taemcli.model.optimize_settings import OptimizeSettings

OPTIMAL_COLUMNS = [
    "t_s", "lon_deg", "lat_deg", "h_m", "V_mps", "gamma_deg", "psi_deg", "alpha_deg", "sigma_deg", "qbar_pa", "n_g",
    "x_m", "y_m", "dsb_deg", "mach", "qbar_ref_pa", "alpha_rate_dps", "sigma_rate_dps", "point",
]  # fmt: skip
"""Columns of ``optimal.csv``: the required eleven first, then extras (``point``: node or mid)."""


@dataclass
class Reintegration:
    """The open-loop RK4 re-integration of a solution's control history."""

    frame: pd.DataFrame
    errors: dict[str, float]


@dataclass
class OptimizeResult:
    """Everything ``taem optimize`` reports."""

    settings: OptimizeSettings
    solution: O.Solution
    objective_terms: dict[str, float]
    optimal: pd.DataFrame
    reintegration: Reintegration
    refined: O.Solution | None
    refined_reintegration: Reintegration | None
    cpcs: pd.DataFrame
    tracks: dict[str, pd.DataFrame]
    comparison: pd.DataFrame
    summary: dict[str, Any]
    notes: list[str] = field(default_factory=list)


def _hermite(sol: O.Solution) -> CubicHermiteSpline:
    """Piecewise-cubic Hermite interpolant of all states through nodes and midpoints.

    The slopes of alpha, bank and speedbrake are the rate controls; those of the six EOM states are
    not needed for the controls and are taken from a central difference (the spline of the states
    is used for plotting and the track only).
    """
    t = sol.times()
    xs = sol.states()
    rates = sol.rates_rad_s()
    slopes = np.gradient(xs, t, axis=0)
    slopes[:, 6:9] = rates
    return CubicHermiteSpline(t, xs, slopes, axis=0)


def objective_terms(sol: O.Solution, models: O.Models) -> dict[str, float]:
    """The Eq. 27 objective split into its terms (Simpson quadrature, as in the NLP)."""
    s = models.data.settings
    xs, us = sol.states(), O.interleave(sol.guess.u_nodes, sol.guess.u_mid).T
    t = sol.times()
    dps = math.degrees(1.0) / O.TIME_SCALE_S
    path = models.path.map(xs.shape[0])(xs.T)
    q, qref = np.asarray(path[0]).ravel(), np.asarray(path[5]).ravel()
    terms = {
        "bank_rate": s.weight_bank_rate_per_dps2 * (us[:, 1] * dps) ** 2,
        "alpha_rate": s.weight_alpha_rate_per_dps2 * (us[:, 0] * dps) ** 2,
        "qbar_tracking": s.weight_qbar_per_kpa2 * ((q - qref) * 1e-3) ** 2,
        "speedbrake_rate": (s.weight_speedbrake_rate_per_dps2 * (us[:, 2] * dps) ** 2 if models.data.dsb_fixed is None
                            else np.zeros_like(q)),
    }  # fmt: skip
    h = t[2] - t[0]
    wts = np.ones_like(t)
    wts[1::2] = 4.0
    wts[2:-1:2] = 2.0
    return {k: float(np.sum(wts * v) * h / 6.0) for k, v in terms.items()}


def optimal_frame(sol: O.Solution, models: O.Models, rwy: np.ndarray) -> pd.DataFrame:
    """``optimal.csv``: the solution at every node and midpoint (SI/degrees)."""
    xs = sol.states()
    si = O.denormalize_state(xs)
    path = models.path.map(xs.shape[0])(xs.T)
    q, n_g, mach, _, _, qref = (np.asarray(p).ravel() for p in path)
    xy = np.array([geodetic_to_runway(float(la), float(lo), rwy) for la, lo in zip(si[:, 2], si[:, 1], strict=True)])
    rates = np.degrees(sol.rates_rad_s())
    deg = np.degrees
    data = {
        "t_s": sol.times(), "lon_deg": deg(si[:, 1]), "lat_deg": deg(si[:, 2]), "h_m": si[:, 0] - float(rwy[4]),
        "V_mps": si[:, 3], "gamma_deg": deg(si[:, 4]), "psi_deg": deg(si[:, 5]), "alpha_deg": deg(xs[:, 6]),
        "sigma_deg": deg(xs[:, 7]), "qbar_pa": q, "n_g": n_g, "x_m": xy[:, 0], "y_m": xy[:, 1],
        "dsb_deg": deg(xs[:, 8]), "mach": mach, "qbar_ref_pa": qref, "alpha_rate_dps": rates[:, 0],
        "sigma_rate_dps": rates[:, 1], "point": ["node" if i % 2 == 0 else "mid" for i in range(len(xs))],
    }  # fmt: skip
    return pd.DataFrame(data, columns=OPTIMAL_COLUMNS)


def reintegrate(sol: O.Solution, data: O.ProblemData, rwy: np.ndarray, step_s: float) -> Reintegration:
    """Fly the solution's control history open loop with the project's RK4 and measure the misses.

    Parameters
    ----------
    sol : Solution
    data : ProblemData
        Vehicle (the same compiled tuple the truth model uses), boundary conditions and limits.
    rwy : ndarray
        Runway array (for the runway-frame position error).
    step_s : float
        RK4 step; the last step is shortened to end exactly at the solution's final time.

    Returns
    -------
    Reintegration
        The flight (``t_s, h_m, x_m, y_m, V_mps, gamma_deg, psi_deg, alpha_deg, sigma_deg, dsb_deg,
        qbar_pa, n_g``) and the errors at t_f against the ALI: ``dx_m, dy_m, dh_m,
        position_error_m, dV_mps, dgamma_deg, dpsi_deg``, the largest relative path-constraint
        violations in % (``qbar_min_violation_pct``, ``qbar_max_violation_pct``, ``n_violation_pct``,
        ``max_path_violation_pct``), the extremes, and ``max_deviation_from_collocation_m``.
    """
    spline = _hermite(sol)
    veh = data.vehicle
    re = float(veh[0][VP_RADIUS_M])
    tf = sol.guess.tf_s
    n_steps = int(math.ceil(tf / step_s - 1e-9))
    x = data.x0.astype(np.float64).copy()
    x_next = np.empty(6)
    work = np.empty((5, 6))
    rows = np.empty((n_steps + 1, 12))
    t = 0.0
    a_lo, a_hi = data.alpha_limits
    d_lo, d_hi = data.dsb_limits
    for k in range(n_steps + 1):
        dt = min(step_s, tf - t)
        c = spline(t + 0.5 * dt if k < n_steps else t)
        alpha = min(max(float(c[6]), a_lo), a_hi)
        sigma = min(max(float(c[7]), -data.bank_max), data.bank_max)
        dsb = data.dsb_fixed if data.dsb_fixed is not None else min(max(float(c[8]), d_lo), d_hi)
        lift, drag, qbar, _, _, _ = aero_accelerations(x, alpha, dsb, veh)
        px, py = geodetic_to_runway(float(x[2]), float(x[1]), rwy)
        rows[k] = (t, x[0] - re, px, py, x[3], x[4], x[5], alpha, sigma, dsb, qbar, load_factor_g(lift, drag))
        if k == n_steps:
            break
        rk4_step(x, alpha, sigma, dsb, dt, veh, work, x_next)
        x[:] = x_next
        t = t + dt if k < n_steps - 1 else tf
    deg = np.degrees
    frame = pd.DataFrame({
        "t_s": rows[:, 0], "h_m": rows[:, 1], "x_m": rows[:, 2], "y_m": rows[:, 3], "V_mps": rows[:, 4],
        "gamma_deg": deg(rows[:, 5]), "psi_deg": deg(rows[:, 6]), "alpha_deg": deg(rows[:, 7]),
        "sigma_deg": deg(rows[:, 8]), "dsb_deg": deg(rows[:, 9]), "qbar_pa": rows[:, 10], "n_g": rows[:, 11],
    })  # fmt: skip
    xf = data.xf
    ax, ay = geodetic_to_runway(float(xf[2]), float(xf[1]), rwy)
    fx, fy = geodetic_to_runway(float(x[2]), float(x[1]), rwy)
    dx, dy, dh = fx - ax, fy - ay, float(x[0] - xf[0])
    qlo, qhi = data.qbar_limits
    q, n_g = rows[:, 10], rows[:, 11]
    viol = {
        "qbar_min_violation_pct": 100.0 * max(float(np.max((qlo - q) / qlo)), 0.0),
        "qbar_max_violation_pct": 100.0 * max(float(np.max((q - qhi) / qhi)), 0.0),
        "n_violation_pct": 100.0 * max(float(np.max((n_g - data.n_max_g) / data.n_max_g)), 0.0),
    }
    # how far the open-loop flight drifts from the collocation trajectory along the way
    ref = spline(rows[:, 0])
    si = O.denormalize_state(ref)
    ref_xy = np.array(
        [geodetic_to_runway(float(la), float(lo), rwy) for la, lo in zip(si[:, 2], si[:, 1], strict=True)]
    )
    dev = np.sqrt(
        (ref_xy[:, 0] - rows[:, 2]) ** 2 + (ref_xy[:, 1] - rows[:, 3]) ** 2 + (si[:, 0] - re - rows[:, 1]) ** 2
    )
    rate = spline.derivative()(rows[:, 0])
    errors = {
        "step_s": step_s,
        "steps": float(n_steps),
        "dx_m": dx,
        "dy_m": dy,
        "dh_m": dh,
        "position_error_m": math.sqrt(dx * dx + dy * dy + dh * dh),
        "dV_mps": float(x[3] - xf[3]),
        "dgamma_deg": math.degrees(float(x[4] - xf[4])),
        "dpsi_deg": math.degrees(wrap_angle(float(x[5] - xf[5]))),
        **viol,
        "max_path_violation_pct": max(viol.values()),
        "qbar_min_pa": float(np.min(q)),
        "qbar_max_pa": float(np.max(q)),
        "n_max_g": float(np.max(n_g)),
        "max_alpha_rate_ratio": float(np.max(np.abs(rate[:, 6])) / data.rate_limits[0]),
        "max_bank_rate_ratio": float(np.max(np.abs(rate[:, 7])) / data.rate_limits[1]),
        "max_deviation_from_collocation_m": float(np.max(dev)),
    }
    return Reintegration(frame, errors)


# ----------------------------------------------------------------------------------------------
# Ground-track comparison
# ----------------------------------------------------------------------------------------------


def _pose(x: np.ndarray, rwy: np.ndarray) -> G.Pose:
    """Runway-frame pose of a state (course from the frame's ground velocity)."""
    px, py = geodetic_to_runway(float(x[2]), float(x[1]), rwy)
    xd, yd = runway_velocity(x, rwy)
    return G.Pose(px, py, math.atan2(yd, xd))


def comparison_tracks(
    campaign: Campaign,
    settings: OptimizeSettings,
    data: O.ProblemData,
    rwy: np.ndarray,
    cpcs: pd.DataFrame,
    cpcs_info: dict[str, Any],
    s_cpcs_m: float,
    t_cpcs_s: float,
    notes: list[str],
) -> list[G.Track]:
    """The tracks compared with the optimum: flown CPCS (and Shuttle), and the geometric generators."""
    tracks = [G.Track("cpcs", "CPCS flown: Shuttle-style spiral HAC [3, 11]",
                      cpcs[["x_m", "y_m"]].to_numpy(), "hac_final_radius_m",
                      float(cpcs_info.get("hac_final_radius_m", math.nan)))]  # fmt: skip
    try:
        res, _ = fly_case(campaign, "shuttle", build_case(campaign))
        frame = trajectory_frame(res, 1.0, float(rwy[4]))
        if len(frame) > 1:
            tracks.append(G.Track("shuttle", "Shuttle TAEM guidance flown [3]", frame[["x_m", "y_m"]].to_numpy()))
            if not res.reached_ali:
                notes.append(f"Shuttle TAEM flight did not reach the ALI: {res.status_text}")
    except Exception as exc:  # the Shuttle guidance is optional (written separately)
        notes.append(f"Shuttle TAEM guidance not compared: {type(exc).__name__}: {exc}")
    start, ali = _pose(data.x0, rwy), _pose(data.xf, rwy)
    r_hac = settings.hac_radius_m or float(cpcs_info.get("hac_final_radius_m") or
                                           campaign.guidance.cpcs.hac_final_radius_m)  # fmt: skip
    r_at = G.acquisition_radius(s_cpcs_m / t_cpcs_s, 0.0, math.radians(settings.acquisition_bank_deg))
    prefinal = campaign.guidance.cpcs.prefinal_length_m
    for gen in (G.straight_extension_track, G.hac_edc_track):
        tracks.append(gen(start, ali, s_cpcs_m, r_at, r_hac, prefinal))
    notes.append(
        f"generators: acquisition radius {r_at:.0f} m (Eq. 28, {settings.acquisition_bank_deg:g} deg bank at the "
        f"CPCS mean ground speed {s_cpcs_m / t_cpcs_s:.0f} m/s), HAC radius {r_hac:.0f} m, pre-final "
        f"{prefinal:.0f} m, length {s_cpcs_m:.0f} m (CPCS flown)"
    )
    return tracks


# ----------------------------------------------------------------------------------------------
# The run
# ----------------------------------------------------------------------------------------------


def _acceptance(s: OptimizeSettings, sol: O.Solution, rei: Reintegration, mesh_pct: float | None) -> dict[str, Any]:
    e = rei.errors
    checks = {
        "ipopt_converged": sol.success,
        "position_within_tolerance": e["position_error_m"] <= s.position_tolerance_m,
        "speed_within_tolerance": abs(e["dV_mps"]) <= s.speed_tolerance_mps,
        "gamma_within_tolerance": abs(e["dgamma_deg"]) <= s.gamma_tolerance_deg,
        "path_violation_within_tolerance": e["max_path_violation_pct"] <= s.path_violation_tolerance_pct,
        "solve_time_within_limit": sol.solve_s + sol.build_s <= s.solve_time_limit_s,
        "mesh_change_within_tolerance": None if mesh_pct is None else mesh_pct <= s.mesh_change_tolerance_pct,
    }
    checks["all"] = all(v for v in checks.values() if v is not None)
    return checks


def _solution_summary(sol: O.Solution, terms: dict[str, float], nodes: int) -> dict[str, Any]:
    return {
        "nodes": nodes,
        "intervals": sol.intervals,
        "status": sol.status,
        "success": sol.success,
        "objective": sol.objective,
        "objective_terms": terms,
        "iterations": sol.iterations,
        "solve_time_s": sol.solve_s,
        "build_time_s": sol.build_s,
        "final_time_s": sol.guess.tf_s,
        "max_defect_scaled": sol.max_defect,
        "boundary_condition_residuals": sol.boundary_residuals,
        "max_path_constraint_violation_pct": sol.path_violation_pct,
    }


def run_optimize(
    campaign: Campaign, settings: OptimizeSettings, nodes: int | None = None, *, verbose: bool = False
) -> OptimizeResult:
    """Solve Eq. 27 for a campaign, verify it and compare ground tracks (see the module docstring).

    Parameters
    ----------
    campaign : Campaign
    settings : OptimizeSettings
    nodes : int, optional
        Mesh nodes, overriding ``settings.nodes``.
    verbose : bool
        Print IPOPT's iteration log.

    Returns
    -------
    OptimizeResult
    """
    t_start = time.perf_counter()
    if nodes is not None:
        settings = settings.model_copy(update={"nodes": int(nodes)})
    case = build_case(campaign)
    res, _ = fly_case(campaign, "cpcs", case)
    re = float(case.truth[0][VP_RADIUS_M])
    cpcs = trajectory_frame(res, 1.0, re)
    cpcs_info = dict(res.info)
    vehicle = vehicle_arrays(campaign)
    dispersed = (settings.cl_factor, settings.cd_factor, settings.density_factor) != (1.0, 1.0, 1.0)
    if dispersed:
        # the problem (and its re-integration check) for the dispersed vehicle; the CPCS nominal
        # flight stays the initial guess and the comparison's reference
        vehicle[0][VP_CL_SCALE] = settings.cl_factor
        vehicle[0][VP_CD_SCALE] = settings.cd_factor
        vehicle[0][VP_RHO_SCALE] = settings.density_factor
    rwy = runway_array(campaign)
    act0 = res.log[0, [C.LOG_ALPHA, C.LOG_SIGMA, C.LOG_DSB]]  # the flown controls at TAEM start
    data = O.problem_data(campaign, settings, vehicle, trajectory_frame(res, 0.1, re), act0)
    notes: list[str] = []
    if not res.reached_ali:
        notes.append(f"CPCS nominal flight did not reach the ALI ({res.status_text}); its path is still the guess")
    if dispersed:
        notes.append(
            f"dispersed vehicle: C_L x{settings.cl_factor:g}, C_D x{settings.cd_factor:g}, density "
            f"x{settings.density_factor:g}; the CPCS and Shuttle tracks compared are the nominal flights"
        )
    guess = O.guess_from_flight(res.log, res.x_final, settings.nodes - 1, data)
    sol = O.solve_ocp(data, guess, verbose=verbose)
    models = O.Models(data)
    terms = objective_terms(sol, models)
    rei = reintegrate(sol, data, rwy, settings.reintegration_step_s)
    refined = refined_rei = None
    mesh_pct: float | None = None
    if settings.mesh_refinement:
        refined = O.solve_ocp(data, O.refine_guess(sol, models), verbose=verbose)
        refined_rei = reintegrate(refined, data, rwy, settings.reintegration_step_s)
        mesh_pct = 100.0 * abs(refined.objective - sol.objective) / max(abs(sol.objective), 1e-12)
    optimal = optimal_frame(sol, models, rwy)
    s_cpcs, t_cpcs = float(res.s_flown_m), float(res.t_final_s)
    tracks = comparison_tracks(campaign, settings, data, rwy, cpcs, cpcs_info, s_cpcs, t_cpcs, notes)
    reference = G.Track("optimal", "optimal (Eq. 27)", optimal[["x_m", "y_m"]].to_numpy())
    comparison = pd.DataFrame(G.compare_tracks(reference, tracks, settings.comparison_points))
    closest = comparison.loc[comparison["closest"], "track"].iloc[0] if len(comparison) else ""
    track_frames = {"optimal": optimal[["x_m", "y_m"]].copy()}
    track_frames.update({t.name: pd.DataFrame(t.xy, columns=["x_m", "y_m"]) for t in tracks})
    from taemcli.campaigns.provenance import provenance

    summary: dict[str, Any] = {
        "problem": "paper Eq. 27, Hermite-Simpson direct collocation, CasADi + IPOPT",
        "campaign": campaign.name,
        **_solution_summary(sol, terms, settings.nodes),
        "speedbrake": {
            "mode": settings.speedbrake,
            "fixed_deg": None if data.dsb_fixed is None else math.degrees(data.dsb_fixed),
        },  # fmt: skip
        "constraints": {
            "qbar_min_pa": data.qbar_limits[0],
            "qbar_max_pa": data.qbar_limits[1],
            "n_max_g": data.n_max_g,
        },  # fmt: skip
        "cpcs_nominal": {"final_time_s": t_cpcs, "path_length_m": s_cpcs, "reached_ali": bool(res.reached_ali)},
        "reintegration": rei.errors,
        "mesh_refinement": None
        if refined is None
        else {
            **_solution_summary(refined, objective_terms(refined, models), 2 * settings.nodes - 1),
            "relative_objective_change_pct": mesh_pct,
            "reintegration": refined_rei.errors if refined_rei is not None else None,
        },
        "comparison": {
            "reference": "optimal",
            "metric": "mean distance between points at equal normalised arc length s/S (400 points); "
            "also max of it and discrete Frechet distance (200 points)",
            "closest": closest,
            "table": comparison.to_dict(orient="records"),
        },
        "acceptance": _acceptance(settings, sol, rei, mesh_pct),
        "total_time_s": time.perf_counter() - t_start,
        "notes": notes,
        "settings": settings.model_dump(mode="json"),
        "provenance": provenance(campaign),
    }
    return OptimizeResult(settings, sol, terms, optimal, rei, refined, refined_rei, cpcs, track_frames, comparison,
                          summary, notes)  # fmt: skip


def _json_ready(value: Any) -> Any:
    """Plain JSON values: numpy scalars unwrapped, NaN and infinities as null."""
    if isinstance(value, dict):
        return {str(k): _json_ready(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_json_ready(v) for v in value]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if value is None or isinstance(value, bool | int | float | str):
        return value
    return str(value)


def write_optimize(result: OptimizeResult, out_dir: Path) -> list[Path]:
    """Write ``optimal.csv``, ``optimize_summary.json``, ``ground_track_comparison.csv``,
    ``tracks.csv``, ``reintegration.csv`` and ``report.pdf`` into ``out_dir``; returns the paths."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []

    def put(name: str, text: str) -> None:
        path = out_dir / name
        tmp = out_dir / f".{name}.{os.getpid()}.tmp"
        tmp.write_text(text)
        os.replace(tmp, path)
        written.append(path)

    put("optimal.csv", result.optimal.to_csv(index=False))
    put("reintegration.csv", result.reintegration.frame.to_csv(index=False))
    put("ground_track_comparison.csv", result.comparison.to_csv(index=False))
    long = pd.concat([f.assign(track=name) for name, f in result.tracks.items()], ignore_index=True)
    put("tracks.csv", long[["track", "x_m", "y_m"]].to_csv(index=False))
    put("optimize_summary.json", json.dumps(_json_ready(result.summary), indent=2, allow_nan=False))
    from taemcli.reports.optimize_report import write_optimize_report

    written.append(
        write_optimize_report(
            out_dir, result.optimal, result.cpcs, result.reintegration.frame, result.tracks, result.comparison,
            result.summary, result.summary.get("constraints"),
        )
    )  # fmt: skip
    return written
