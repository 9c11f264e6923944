"""The low-energy stages of the cascade corrector (``cpcs_predictor._low_energy_stages``) and
the HAC exit that follows the pre-final length."""

import math
from pathlib import Path

import numpy as np
import pytest

from taemcli.core import cpcs_laws as L
from taemcli.core import cpcs_predictor as P
from taemcli.core.vehicle import VP_CD_SCALE, VP_CL_SCALE
from taemcli.guidance.registry import build_guidance
from taemcli.model import load_campaign
from taemcli.model.convert import runway_array, state_vector, vehicle_arrays

ROOT = Path(__file__).resolve().parents[2]
TOL_RF_M = 5.0  # the R_F / speedbrake tolerance of the shipped corrector settings


@pytest.fixture(scope="module")
def campaign():
    return load_campaign(ROOT / "campaigns" / "nominal.yaml")


def _guidance(campaign):
    """CPCS at TAEM start of the nominal case, before its first cycle."""
    x0 = state_vector(campaign.initial_state)
    ali = state_vector(campaign.runway.ali)
    g = build_guidance("cpcs", campaign, vehicle_arrays(campaign), runway_array(campaign), ali, x0.copy())
    return g, x0, g.initial_actuators()


def test_hac_exit_lies_on_the_final_line_at_the_prefinal_length() -> None:
    gp = np.zeros(L.N_CPCS_PARAMS)
    gp[L.CP_X_ALI], gp[L.CP_Y_ALI], gp[L.CP_CHI_F] = -11654.0, 21.0, math.radians(-1.26)
    L.set_derived_parameters(gp)
    for length in (2000.0, 1234.5, 0.0):
        gp[L.CP_PREFINAL_M] = length
        L.set_hac_exit(gp)
        along, cross = L.final_line_coordinates(gp[L.CP_X_HAC], gp[L.CP_Y_HAC], gp)
        assert along == pytest.approx(length, abs=1e-9) and cross == pytest.approx(0.0, abs=1e-9)


def _with_onboard_correction(g, cl_factor: float, cd_factor: float, density_factor: float) -> np.ndarray:
    """Give the onboard model the converged corrections of Eq. 42-45 for these truth factors
    (Z_L/D = C_L/C_D ratio, Z_D = C_D x density); returns the re-trimmed hand-over actuators."""
    z_ld, z_d = cl_factor / cd_factor, cd_factor * density_factor
    g.gs[L.CS_Z_LD], g.gs[L.CS_Z_D] = z_ld, z_d
    g.onboard[0][VP_CL_SCALE], g.onboard[0][VP_CD_SCALE] = z_ld * z_d, z_d  # Eq. 44-45
    return g.initial_actuators()


def _with_cpcs(campaign, **update):
    cpcs = campaign.guidance.cpcs.model_copy(update=update)
    return campaign.model_copy(update={"guidance": campaign.guidance.model_copy(update={"cpcs": cpcs})})


# truth C_L x0.87, C_D x1.13, density x1.08 seen from TAEM start: measured 1.25 km short with the
# paper's variables on their bounds (qbar level, nominal speedbrake 0, R_F 2000 m)
SHORT_CASE = (0.87, 1.13, 1.08)


def test_short_prediction_lowers_the_terminal_brake_then_moves_the_hac(campaign) -> None:
    g, x0, _ = _guidance(campaign)
    act = _with_onboard_correction(g, *SHORT_CASE)
    gp, cfg = g.gp, g.cfg
    rec = g.on_cycle(0.0, x0, act)
    assert abs(rec.range_error_m) < TOL_RF_M, rec
    assert rec.stage == P.STAGE_PREFINAL and g.gs[L.CS_INFEASIBLE] == 0.0, rec
    assert gp[L.CP_RF] == cfg[P.CFG_RF_MIN] and gp[L.CP_DSB_NOM] == cfg[P.CFG_SB_MIN]
    # the terminal deflection went all the way down before the HAC moved
    assert gp[L.CP_DSB_FINAL] == cfg[P.CFG_SB_MIN] < gp[L.CP_DSB_FINAL_MAX]
    assert cfg[P.CFG_PF_MIN] < gp[L.CP_PREFINAL_M] == rec.correction_value < cfg[P.CFG_PF_NOM]
    along, cross = L.final_line_coordinates(gp[L.CP_X_HAC], gp[L.CP_Y_HAC], gp)
    assert along == pytest.approx(gp[L.CP_PREFINAL_M], abs=1e-6) and abs(cross) < 1e-6
    assert g.info()["low_energy_stage_used"]


def test_stages_off_leave_the_case_to_the_paper_cascade(campaign) -> None:
    g, x0, _ = _guidance(_with_cpcs(campaign, low_energy_stages=False))
    act = _with_onboard_correction(g, *SHORT_CASE)
    rec = g.on_cycle(0.0, x0, act)
    assert rec.range_error_m > g.cfg[P.CFG_TOL_Q] and g.gs[L.CS_INFEASIBLE] == 1.0, rec
    assert g.gp[L.CP_PREFINAL_M] == g.cfg[P.CFG_PF_NOM]
    assert g.gp[L.CP_DSB_FINAL] == g.gp[L.CP_DSB_FINAL_MAX]
    assert not g.info()["low_energy_stage_used"]


def test_still_short_at_the_shortest_prefinal_is_reported_infeasible(campaign) -> None:
    """The aerodynamic corner case seen from TAEM start with converged corrections (a harder
    situation than in flight, where the cascade has re-planned along the way): every variable,
    the low-energy ones included, ends on its range-extending bound and the flag is set."""
    g, x0, _ = _guidance(campaign)
    act = _with_onboard_correction(g, 0.85, 1.15, 1.10)
    rec = g.on_cycle(0.0, x0, act)
    assert rec.range_error_m > g.cfg[P.CFG_TOL_Q] and g.gs[L.CS_INFEASIBLE] == 1.0, rec
    assert g.gp[L.CP_PREFINAL_M] == g.cfg[P.CFG_PF_MIN] and g.gp[L.CP_DSB_FINAL] == g.cfg[P.CFG_SB_MIN]


def test_long_prediction_gives_the_prefinal_back_before_the_paper_variables(campaign) -> None:
    """After the first cycle has converged the nominal plan, a pre-final shortened by 80 m
    predicts long by less than the qbar-stage tolerance: the pre-final alone goes back."""
    g, x0, act = _guidance(campaign)
    gp, cfg = g.gp, g.cfg
    first = g.on_cycle(0.0, x0, act)
    assert abs(first.range_error_m) < cfg[P.CFG_TOL_Q]
    rf0, q0 = gp[L.CP_RF], gp[L.CP_QLEVEL]
    gp[L.CP_PREFINAL_M] = cfg[P.CFG_PF_NOM] - 80.0
    L.set_hac_exit(gp)
    f0, _, _, _ = P.predict_range_to_ali(x0, act, g.gs, gp, g.onboard, g.rwy, cfg, np.empty((0, P.N_PRED_COLS)))
    assert -cfg[P.CFG_TOL_Q] < f0 < -TOL_RF_M, f"set-up: predicted error {f0:.1f} m"
    rec = g.on_cycle(4.0, x0, act)
    assert rec.stage == P.STAGE_PREFINAL and abs(rec.range_error_m) < TOL_RF_M, rec
    assert gp[L.CP_PREFINAL_M] > cfg[P.CFG_PF_NOM] - 80.0
    assert gp[L.CP_RF] == rf0 and gp[L.CP_QLEVEL] == q0
