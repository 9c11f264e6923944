"""The optimal-trajectory problem of the paper's Eq. 27: models, normalisation, a small solve, the
ground-track generators and the track-distance metric."""

from __future__ import annotations

import dataclasses
import math
import time
from pathlib import Path

import numpy as np
import pytest
from pydantic import ValidationError

from taemcli.campaigns import ground_track_compare as G
from taemcli.campaigns import optimize as O
from taemcli.campaigns.flight_case import build_case, fly_case, trajectory_frame
from taemcli.core import closed_loop as C
from taemcli.core.aero import lift_drag_coefficients
from taemcli.core.atmosphere import atmosphere
from taemcli.core.eom import state_derivative
from taemcli.model import ConfigError, load_campaign, vehicle_arrays
from taemcli.model.convert import atmosphere_table, runway_array, state_vector
from taemcli.model.optimize_settings import OptimizeSettings, load_optimize_settings

ROOT = Path(__file__).resolve().parents[2]
SMALL_NODES = 30
SMALL_SOLVE_MAX_S = 60.0
SMALL_POSITION_TOL_M = 100.0  # RK4 re-integration of the 30-node solution (measured: a few metres)


@pytest.fixture(scope="module")
def campaign():
    return load_campaign(ROOT / "campaigns" / "nominal.yaml")


@pytest.fixture(scope="module")
def vehicle(campaign):
    return vehicle_arrays(campaign)


@pytest.fixture(scope="module")
def cpcs_flight(campaign):
    result, _ = fly_case(campaign, "cpcs", build_case(campaign))
    return result


def _data(campaign, vehicle, flight, **settings) -> O.ProblemData:
    frame = trajectory_frame(flight, 0.1, float(vehicle[0][7]))
    s = OptimizeSettings(**settings)
    act0 = flight.log[0, [C.LOG_ALPHA, C.LOG_SIGMA, C.LOG_DSB]]
    return O.problem_data(campaign, s, vehicle, frame, act0)


# ----------------------------------------------------------------------------------------------
# CasADi models against the compiled core
# ----------------------------------------------------------------------------------------------


def test_aero_interpolant_matches_core(vehicle) -> None:
    _, mach_grid, alpha_grid, table, _ = vehicle
    interp = O.aero_interpolant(mach_grid, alpha_grid, table)
    rng = np.random.default_rng(1)
    for _ in range(300):
        m = rng.uniform(0.1, 4.5)  # also outside the grid: both hold the edge values
        a = rng.uniform(math.radians(-8.0), math.radians(48.0))
        d = rng.uniform(0.0, math.radians(80.0))
        cl, cd = O.lift_drag_ca(interp, m, a, d, mach_grid, alpha_grid)
        ref = lift_drag_coefficients(m, a, d, mach_grid, alpha_grid, table)
        assert float(cl) == pytest.approx(ref[0], abs=1e-12)
        assert float(cd) == pytest.approx(ref[1], abs=1e-12)


def test_smooth_aero_is_close_to_core_and_exact_away_from_knots(vehicle) -> None:
    _, mach_grid, alpha_grid, table, _ = vehicle
    smooth = O.smooth_aero_function(mach_grid, alpha_grid, table, 0.002, math.radians(0.05))
    rng = np.random.default_rng(2)
    worst = 0.0
    for _ in range(300):
        m = rng.uniform(0.3, 3.0)
        a = rng.uniform(0.0, math.radians(35.0))
        cl, cd = O.lift_drag_ca(smooth, m, a, 0.3, mach_grid, alpha_grid)
        ref = lift_drag_coefficients(m, a, 0.3, mach_grid, alpha_grid, table)
        worst = max(worst, abs(float(cl) - ref[0]), abs(float(cd) - ref[1]))
    assert worst < 5e-3
    # at a cell centre far from any knot the rounding is negligible
    m, a = 0.5 * (mach_grid[1] + mach_grid[2]), 0.5 * (alpha_grid[5] + alpha_grid[6])
    cl, _ = O.lift_drag_ca(smooth, m, a, 0.0, mach_grid, alpha_grid)
    assert float(cl) == pytest.approx(lift_drag_coefficients(m, a, 0.0, mach_grid, alpha_grid, table)[0], abs=1e-5)


def test_atmosphere_interpolants_match_core() -> None:
    atm = atmosphere_table()
    log_rho, sound, (lo, hi) = O.atmosphere_interpolants(atm)
    for h in np.random.default_rng(3).uniform(0.0, 60000.0, 200):
        rho, a = atmosphere(h, atm)
        assert math.exp(float(log_rho(h))) == pytest.approx(rho, rel=1e-12)
        assert float(sound(min(max(h, lo), hi))) == pytest.approx(a, rel=1e-12)


def test_normalisation_round_trips_and_uses_the_papers_units() -> None:
    x = np.array([6396577.2, 2.2, 0.57, 756.7127, -0.13, -0.26])
    xn = O.normalize_state(x)
    assert xn[0] == pytest.approx(x[0] / 6370987.308)
    assert xn[3] == pytest.approx(x[3] / math.sqrt(9.81 * 6370987.308))
    np.testing.assert_allclose(O.denormalize_state(xn), x, rtol=0, atol=1e-9)
    assert O.TIME_SCALE_S == pytest.approx(math.sqrt(6370987.308 / 9.81))
    batch = np.tile(x, (4, 1))
    np.testing.assert_allclose(O.denormalize_state(O.normalize_state(batch)), batch, atol=1e-9)


def test_normalised_dynamics_equal_the_core_eom(campaign, vehicle, cpcs_flight) -> None:
    # exact linear aero so that the comparison is to round-off
    data = _data(campaign, vehicle, cpcs_flight, aero_smoothing_mach=0.0, aero_smoothing_alpha_deg=0.0)
    models = O.Models(data)
    rng = np.random.default_rng(4)
    for _ in range(20):
        x = state_vector(campaign.initial_state) + rng.normal(0, 1, 6) * [5000.0, 0.003, 0.003, 200.0, 0.1, 1.0]
        alpha, sigma, dsb = rng.uniform(0.05, 0.5), rng.uniform(-1.2, 1.2), rng.uniform(0.0, 1.0)
        ref = np.empty(6)
        state_derivative(x, alpha, sigma, dsb, vehicle, ref)
        xn = np.concatenate([O.normalize_state(x), [alpha, sigma, dsb]])
        f = np.asarray(models.dynamics(xn, [0.0, 0.0, 0.0])).ravel()[:6] / O.TIME_SCALE_S
        f[0] *= O.LENGTH_SCALE_M
        f[3] *= O.SPEED_SCALE_MPS
        np.testing.assert_allclose(f, ref, rtol=1e-9, atol=1e-12)


# ----------------------------------------------------------------------------------------------
# A small solve
# ----------------------------------------------------------------------------------------------


@pytest.mark.slow
def test_small_solve_converges_and_meets_the_boundary_conditions(campaign, vehicle, cpcs_flight) -> None:
    from taemcli.campaigns.optimize_run import reintegrate

    data = _data(campaign, vehicle, cpcs_flight, ipopt_tolerance=1e-6, ipopt_max_iter=300)
    guess = O.guess_from_flight(cpcs_flight.log, cpcs_flight.x_final, SMALL_NODES - 1, data)
    t0 = time.perf_counter()
    sol = O.solve_ocp(data, guess)
    elapsed = time.perf_counter() - t0
    assert sol.success, sol.status
    assert elapsed < SMALL_SOLVE_MAX_S
    res = sol.boundary_residuals
    for key, value in res.items():
        tol = 1e-3 if key.endswith("_m") or key.endswith("_mps") else 1e-6
        assert abs(value) <= tol, f"{key} = {value}"
    assert sol.path_violation_pct <= 1e-3
    assert sol.max_defect <= 1e-6
    rei = reintegrate(sol, data, runway_array(campaign), 0.1)
    assert rei.errors["position_error_m"] <= SMALL_POSITION_TOL_M
    assert abs(rei.errors["dV_mps"]) <= 2.0
    assert abs(rei.errors["dgamma_deg"]) <= 0.5
    assert rei.errors["max_path_violation_pct"] <= 1.0


@pytest.mark.slow
def test_load_factor_path_constraint_is_enforced(campaign, vehicle, cpcs_flight) -> None:
    data = dataclasses.replace(_data(campaign, vehicle, cpcs_flight, ipopt_tolerance=1e-6), n_max_g=1.25)
    sol = O.solve_ocp(data, O.guess_from_flight(cpcs_flight.log, cpcs_flight.x_final, SMALL_NODES - 1, data))
    assert sol.success, sol.status
    n = np.asarray(O.Models(data).path.map(2 * SMALL_NODES - 1)(sol.states().T)[1]).ravel()
    assert n.max() <= 1.25 * (1 + 1e-6)
    assert n.max() >= 1.25 * (1 - 1e-3)  # active: the unconstrained optimum pulls about 1.33 g


def test_refine_guess_doubles_the_mesh_and_keeps_the_points(campaign, vehicle, cpcs_flight) -> None:
    data = _data(campaign, vehicle, cpcs_flight)
    guess = O.guess_from_flight(cpcs_flight.log, cpcs_flight.x_final, 12, data)
    sol = O.Solution(guess, "x", True, 0.0, 0, 0.0, 0.0, 0.0, 0.0, {})
    fine = O.refine_guess(sol, O.Models(data))
    assert fine.intervals == 24
    np.testing.assert_allclose(fine.x_nodes[:, 0::2], guess.x_nodes)
    np.testing.assert_allclose(fine.x_nodes[:, 1::2], guess.x_mid)


# ----------------------------------------------------------------------------------------------
# Ground tracks and the metric
# ----------------------------------------------------------------------------------------------


def test_metric_is_zero_for_identical_tracks_and_the_offset_for_parallel_ones() -> None:
    s = np.linspace(0.0, 20000.0, 300)
    a = np.column_stack([s, 1000.0 * np.sin(s / 4000.0)])
    same = G.track_distance(a, a)
    assert same["mean_distance_m"] == pytest.approx(0.0, abs=1e-9)
    assert same["max_distance_m"] == pytest.approx(0.0, abs=1e-9)
    assert same["frechet_m"] == pytest.approx(0.0, abs=1e-9)
    line = np.column_stack([s, np.zeros_like(s)])
    off = G.track_distance(line, line + [0.0, 250.0])
    assert off["mean_distance_m"] == pytest.approx(250.0)
    assert off["max_distance_m"] == pytest.approx(250.0)
    assert off["frechet_m"] == pytest.approx(250.0)
    rows = G.compare_tracks(G.Track("ref", "", line), [G.Track("far", "", line + [0, 500.0]),
                                                        G.Track("near", "", line + [0, 100.0])])  # fmt: skip
    assert [r["track"] for r in rows if r["closest"]] == ["near"]


def test_discrete_frechet_of_a_known_pair() -> None:
    p = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]])
    q = np.array([[0.0, 1.0], [2.0, 1.0]])
    assert G.discrete_frechet(p, q) == pytest.approx(math.sqrt(2.0))


@pytest.mark.parametrize("generator", [G.straight_extension_track, G.hac_edc_track])
def test_generators_join_start_and_ali_with_the_required_length(generator) -> None:
    start = G.Pose(-22633.0, 54800.0, math.radians(-72.8))
    ali = G.Pose(-11654.0, 21.0, math.radians(-1.3))
    track = generator(start, ali, 90000.0, 15000.0, 4300.0, 2000.0, ds=10.0)
    assert track.length_m == pytest.approx(90000.0, rel=2e-3)
    np.testing.assert_allclose(track.xy[0], start.point, atol=1e-6)
    np.testing.assert_allclose(track.xy[-1], ali.point, atol=1e-6)
    steps = np.diff(track.xy, axis=0)
    course = np.unwrap(np.arctan2(steps[:, 1], steps[:, 0]))
    assert abs(np.max(np.abs(np.diff(course)))) < math.radians(5.0)  # tangent-continuous


def test_csc_path_of_a_straight_line_is_the_distance() -> None:
    path = G.csc_path(G.Pose(0.0, 0.0, 0.0), 1000.0, 1, G.Pose(5000.0, 0.0, 0.0), 1000.0, -1)
    assert path is not None
    assert path.length_m == pytest.approx(5000.0)


# ----------------------------------------------------------------------------------------------
# Settings
# ----------------------------------------------------------------------------------------------


def test_settings_defaults_frozen_and_strict(tmp_path: Path) -> None:
    s = load_optimize_settings(None)
    assert s.nodes == 100 and s.speedbrake == "fixed"
    with pytest.raises(ValidationError):
        s.nodes = 5  # type: ignore[misc]
    path = tmp_path / "optimize.yaml"
    path.write_text("optimize:\n  nodes: 40\n  weight_qbar_per_kpa2: 2.5\n")
    assert load_optimize_settings(path).nodes == 40
    path.write_text("kind: optimize\nnodez: 40\n")
    with pytest.raises(ConfigError, match="nodez"):
        load_optimize_settings(path)
    path.write_text("speedbrake: sometimes\n")
    with pytest.raises(ConfigError, match="speedbrake"):
        load_optimize_settings(path)


@pytest.mark.slow
def test_cli_optimize_writes_the_outputs(tmp_path: Path) -> None:
    import json

    from click.testing import CliRunner

    from taemcli.cli import main

    settings = tmp_path / "opt.yaml"
    settings.write_text("mesh_refinement: false\nipopt_tolerance: 1.0e-6\n")
    out = tmp_path / "out"
    result = CliRunner().invoke(
        main, ["optimize", str(ROOT / "campaigns" / "nominal.yaml"), "--out", str(out), "--nodes", "30",
               "--settings", str(settings)],
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    for name in ("optimal.csv", "optimize_summary.json", "ground_track_comparison.csv", "report.pdf"):
        assert (out / name).is_file(), name
    summary = json.loads((out / "optimize_summary.json").read_text())
    assert summary["success"] and summary["nodes"] == 30
    assert summary["comparison"]["closest"]
    header = (out / "optimal.csv").read_text().splitlines()[0].split(",")
    assert header[:11] == ["t_s", "lon_deg", "lat_deg", "h_m", "V_mps", "gamma_deg", "psi_deg", "alpha_deg",
                           "sigma_deg", "qbar_pa", "n_g"]  # fmt: skip


@pytest.mark.slow
def test_dispersed_vehicle_feasibility_solve_uses_the_factors(campaign) -> None:
    """The aerodynamic corner case (C_L x0.85, C_D x1.15, density x1.10) as ``taem optimize`` with
    factors: the solve succeeds and its RK4 re-integration, which flies the *dispersed* vehicle,
    reaches the ALI within the acceptance tolerances (with the nominal vehicle the same controls
    would land kilometres long) and its flight is shorter than the nominal vehicle's (measured at
    100 nodes: 251 s against 344 s; 20 s is a floor far from both)."""
    from taemcli.campaigns.optimize_run import run_optimize

    s = OptimizeSettings(
        nodes=SMALL_NODES,
        mesh_refinement=False,
        cl_factor=0.85,
        cd_factor=1.15,
        density_factor=1.10,
        speedbrake="optimized",
        weight_qbar_per_kpa2=0.0,
        ipopt_tolerance=1e-6,
    )
    result = run_optimize(campaign, s)
    assert result.solution.success, result.solution.status
    errors = result.reintegration.errors
    assert errors["position_error_m"] <= SMALL_POSITION_TOL_M, errors
    assert abs(errors["dV_mps"]) <= 2.0 and abs(errors["dgamma_deg"]) <= 0.5, errors
    assert any("C_L x0.85" in note for note in result.notes)
    nominal = run_optimize(campaign, s.model_copy(update={"cl_factor": 1.0, "cd_factor": 1.0, "density_factor": 1.0}))
    assert nominal.solution.success, nominal.solution.status
    assert nominal.solution.guess.tf_s - result.solution.guess.tf_s > 20.0
