"""The terminal nominal speedbrake: the equilibrium constant-qbar glide at the ALI it leads to has
the ALI flight-path angle (Eq. 19 with qbar' = 0, lift of a wings-level glide), and the bounds
clamp it when the glide is out of reach."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from taemcli.core.aero import alpha_for_lift_coefficient, lift_drag_coefficients
from taemcli.core.atmosphere import atmosphere
from taemcli.core.constants import SCALE_HEIGHT_M
from taemcli.core.terminal_speedbrake import terminal_speedbrake
from taemcli.core.vehicle import (
    VP_ALPHA_MAX_RAD,
    VP_ALPHA_MIN_RAD,
    VP_MASS_KG,
    VP_MU_M3_S2,
    VP_RADIUS_M,
    VP_SREF_M2,
)
from taemcli.model import load_campaign, vehicle_arrays
from taemcli.model.convert import state_vector

ROOT = Path(__file__).resolve().parents[2]
GAMMA_TOL_RAD = 1e-6
"""The bisection stops at 1e-9 rad of deflection; the glide angle moves ~1e-8 rad per 1e-9 rad."""


@pytest.fixture(scope="module")
def setup():
    campaign = load_campaign(ROOT / "campaigns" / "nominal.yaml")
    onboard = vehicle_arrays(campaign)
    ali = state_vector(campaign.runway.ali)
    h_ali = float(ali[0] - onboard[0][VP_RADIUS_M])
    return onboard, ali, h_ali


def _glide_gamma(dsb: float, onboard, ali: np.ndarray, h_ali: float) -> float:
    """Flight-path angle of the equilibrium glide at the ALI with deflection ``dsb``."""
    p, mach_grid, alpha_grid, table, atm = onboard
    rho, a = atmosphere(h_ali, atm)
    v = float(ali[3])
    q = 0.5 * rho * v * v
    g = float(p[VP_MU_M3_S2]) / float(ali[0]) ** 2
    gam = float(ali[4])
    # the lift of the glide at the target angle; the drag it then has sets the achieved angle
    cl = float(p[VP_MASS_KG]) * g * math.cos(gam) / (q * float(p[VP_SREF_M2]))
    alpha, _ = alpha_for_lift_coefficient(
        cl, v / a, dsb, 1.0, mach_grid, alpha_grid, table, p[VP_ALPHA_MIN_RAD], p[VP_ALPHA_MAX_RAD], 0.2
    )
    _, cd = lift_drag_coefficients(v / a, alpha, dsb, mach_grid, alpha_grid, table)
    drag = q * float(p[VP_SREF_M2]) * cd / float(p[VP_MASS_KG])
    return math.asin(-drag / (g + v * v / (2.0 * SCALE_HEIGHT_M)))


def test_glide_at_the_terminal_deflection_has_the_ali_flight_path_angle(setup) -> None:
    onboard, ali, h_ali = setup
    dsb = terminal_speedbrake(h_ali, float(ali[0]), float(ali[3]), float(ali[4]), onboard, 0.0, math.radians(70.0))
    assert 0.0 < dsb < math.radians(70.0)  # inside the bounds: the steep ALI glide needs some brake
    assert _glide_gamma(dsb, onboard, ali, h_ali) == pytest.approx(float(ali[4]), abs=GAMMA_TOL_RAD)


def test_out_of_reach_glides_are_clamped_to_the_bounds(setup) -> None:
    onboard, ali, h_ali = setup
    dsb = terminal_speedbrake(h_ali, float(ali[0]), float(ali[3]), float(ali[4]), onboard, 0.0, math.radians(70.0))
    # a bracket wholly above the solution returns its lower end, wholly below its upper end
    above = terminal_speedbrake(h_ali, float(ali[0]), float(ali[3]), float(ali[4]), onboard, dsb + 0.1, dsb + 0.2)
    below = terminal_speedbrake(h_ali, float(ali[0]), float(ali[3]), float(ali[4]), onboard, dsb - 0.2, dsb - 0.1)
    assert above == dsb + 0.1
    assert below == dsb - 0.1
