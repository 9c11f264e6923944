"""Acceptance: the 3-sigma aerodynamic corner case of issue 3 (truth C_L -15 %, C_D +15 %,
density +10 %; L/D -26 %) flown by CPCS with the shipped settings, with named thresholds.

The same case is flown two more ways, so that what each part of the guidance contributes is
measured rather than claimed: without the in-flight aerodynamic correction (Eq. 42-45), and with
the paper's scheme alone (no low-energy stages, no pre-final flight-path blend).
"""

from pathlib import Path
from typing import Any

import pytest

from taemcli.campaigns.flight_case import CaseDispersion, build_case, evaluate, fly_case
from taemcli.core import cpcs_laws as L
from taemcli.core import cpcs_predictor as P
from taemcli.model import load_campaign
from taemcli.model.campaign import Campaign

ROOT = Path(__file__).resolve().parents[2]
CORNER = CaseDispersion(cl_factor=0.85, cd_factor=1.15, density_factor=1.10)
# "measurably worse" without the correction: the terminal |dx| must grow past the 500 m success
# limit and by at least ten times the corrected miss (measured: 0.7 m against 3.3 km)
WORSE_FACTOR = 10.0
STAGE_LOW_ENERGY = set(P.LOW_ENERGY_STAGES)


def _with_cpcs(campaign: Campaign, **update: Any) -> Campaign:
    cpcs = campaign.guidance.cpcs.model_copy(update=update)
    return campaign.model_copy(update={"guidance": campaign.guidance.model_copy(update={"cpcs": cpcs})})


def _fly(campaign: Campaign) -> tuple[dict[str, Any], Any, Any]:
    case = build_case(campaign, CORNER)
    result, g = fly_case(campaign, "cpcs", case)
    return evaluate(result, case, campaign), result, g


@pytest.fixture(scope="module")
def campaign() -> Campaign:
    return load_campaign(ROOT / "campaigns" / "nominal.yaml")


@pytest.fixture(scope="module")
def corrected(campaign):
    return _fly(campaign)


@pytest.mark.acceptance
def test_corner_case_succeeds_with_the_aero_correction(campaign, corrected) -> None:
    row, _, g = corrected
    assert row["success"], (
        f"corner case failed: {row['fail_reason']} (dx {row['dx_m']:.1f} m, dy {row['dy_m']:.1f} m, "
        f"dgamma {row['dgamma_deg']:.2f} deg)"
    )
    c = campaign.constraints
    assert c.qbar_min_pa <= row["qbar_min_pa"] and row["qbar_max_pa"] <= c.qbar_max_pa
    assert row["n_max_g"] <= c.load_factor_max_g
    assert row["approach"] == "overhead"
    # the aerodynamic correction has converged to the truth ratios (0.85 / 1.15 and 1.15 * 1.10);
    # 2 % allows the filter lag and the sensor noise of the shipped simulation settings
    z_ld, z_d = g.gs[L.CS_Z_LD], g.gs[L.CS_Z_D]
    assert abs(z_ld / (0.85 / 1.15) - 1.0) < 0.02, f"Z_L/D {z_ld:.4f}"
    assert abs(z_d / (1.15 * 1.10) - 1.0) < 0.02, f"Z_D {z_d:.4f}"


@pytest.mark.acceptance
def test_corner_case_uses_the_low_energy_stages(corrected) -> None:
    row, result, g = corrected
    stages = {c.stage for c in result.cycles}
    assert stages & STAGE_LOW_ENERGY, f"stages logged: {sorted(stages)}"
    info = g.info()
    s = g.settings
    assert info["low_energy_stage_used"]
    assert s.prefinal_length_min_m <= info["prefinal_length_m"] < s.prefinal_length_m, info


@pytest.mark.acceptance
def test_corner_case_is_measurably_worse_without_the_aero_correction(campaign, corrected) -> None:
    with_correction = abs(corrected[0]["dx_m"])
    row, _, _ = _fly(_with_cpcs(campaign, aero_correction=False))
    without = abs(row["dx_m"])
    assert not row["success"]
    assert without > max(campaign.success.dx_max_m, WORSE_FACTOR * with_correction), (
        f"|dx| {without:.1f} m without the correction against {with_correction:.1f} m with it"
    )


@pytest.mark.acceptance
def test_corner_case_fails_with_the_paper_cascade_alone(campaign) -> None:
    """Characterisation: the paper's three correction variables end on their range-extending
    bounds and the vehicle lands short (measured: 1.1 km, 5.3 deg steep)."""
    row, _, g = _fly(_with_cpcs(campaign, low_energy_stages=False, prefinal_gamma_blend=0.0))
    assert not row["success"]
    assert row["dx_m"] < -campaign.success.dx_max_m, f"dx {row['dx_m']:.1f} m"
    info = g.info()
    assert info["hac_final_radius_m"] == g.settings.hac_final_radius_min_m
    assert info["speedbrake_nominal_deg"] == g.settings.speedbrake_nominal_min_deg


@pytest.mark.acceptance
def test_nominal_case_never_uses_the_low_energy_stages(campaign) -> None:
    case = build_case(campaign)
    result, g = fly_case(campaign, "cpcs", case)
    assert not {c.stage for c in result.cycles} & STAGE_LOW_ENERGY
    assert not g.info()["low_energy_stage_used"]
    assert g.info()["prefinal_length_m"] == g.settings.prefinal_length_m
