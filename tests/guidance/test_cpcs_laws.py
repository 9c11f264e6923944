"""CPCS laws on the shipped vehicle: feedback linearisation, speedbrake rule, lateral phases."""

import math
from pathlib import Path

import numpy as np
import pytest

from taemcli.campaigns.flight_case import build_case, fly_case
from taemcli.core import closed_loop as C
from taemcli.core import cpcs_laws as L
from taemcli.model import load_campaign

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def nominal():
    campaign = load_campaign(ROOT / "campaigns" / "nominal.yaml")
    case = build_case(campaign)
    result, g = fly_case(campaign, "cpcs", case)
    return campaign, case, result, g


def test_feedback_linearisation_drives_qbar_error_to_zero(nominal) -> None:
    """With truth = onboard model, Eq. 19-24 track qbar_ref: on the constant-level segment, after
    the hand-over transient, the error is a small fraction of the level (the qbar loop's
    bandwidth is 0.08 rad/s, the HAC turn entry disturbs it: 3 % bounds the worst sample)."""
    _, _, result, g = nominal
    log = result.log
    h = log[:, C.LOG_R] - 6370987.308
    on_level = (h < g.gp[L.CP_H2] - 500.0) & (h > g.gp[L.CP_H3]) & (log[:, C.LOG_T] > 30.0)
    assert on_level.sum() > 200
    err = (log[on_level, C.LOG_QBAR] - log[on_level, C.LOG_QBAR_REF]) / log[on_level, C.LOG_QBAR_REF]
    assert np.sqrt(np.mean(err**2)) < 0.01, f"rms qbar error {np.sqrt(np.mean(err**2)):.3%}"
    assert np.max(np.abs(err)) < 0.03, f"max qbar error {np.max(np.abs(err)):.3%}"


def test_phase_sequence_and_speedbrake_rule(nominal) -> None:
    """Acquisition -> HAC -> pre-final, once each; the speedbrake holds its nominal value before
    the HAC and the PI of Eq. 26 acts only after the HAC turn."""
    _, _, result, g = nominal
    phase = result.log[:, C.LOG_PHASE].astype(int)
    changes = phase[np.r_[True, np.diff(phase) != 0]]
    assert list(changes) == [L.PHASE_ACQUISITION, L.PHASE_HAC, L.PHASE_PREFINAL]
    dsb_cmd = result.log[:, C.LOG_DSB_CMD]
    acq = phase == L.PHASE_ACQUISITION
    # before the HAC the command is the (corrected) nominal deflection: piecewise constant,
    # changing only at guidance cycles
    jumps = np.flatnonzero(np.abs(np.diff(dsb_cmd[acq])) > 1e-12)
    t = result.log[acq, C.LOG_T]
    assert all(abs((t[j + 1] / g.cycle_s) - round(t[j + 1] / g.cycle_s)) < 1e-6 for j in jumps)


def test_bank_sign_of_the_left_overhead_turn(nominal) -> None:
    _, _, result, _ = nominal
    phase = result.log[:, C.LOG_PHASE].astype(int)
    bank = result.log[phase == L.PHASE_HAC, C.LOG_SIGMA]
    assert np.median(bank) < -math.radians(20.0)  # left turn: negative bank through the HAC


def test_hac_bank_cap_limits_the_lateral_acceleration_ratio(nominal) -> None:
    """With the PD of Eq. 38 saturated (vehicle far outside the spiral), the HAC bank stops at
    tan(bank) = ratio * tan(feed-forward): the banks for ratios 1.2 and 1.8 have tangents in the
    ratio 2:3 exactly (1e-9: both are the same atan of a product), and without the cap the bank
    is the HAC limit.  The state is one of the nominal HAC, late in the turn (subsonic)."""
    _, case, result, g = nominal
    phase = result.log[:, C.LOG_PHASE].astype(int)
    hac_rows = np.flatnonzero(phase == L.PHASE_HAC)
    row = result.log[hac_rows[(3 * len(hac_rows)) // 4]]
    x = np.ascontiguousarray(row[C.LOG_R : C.LOG_PSI + 1])
    p = g.onboard[0]

    def bank(ratio: float) -> float:
        gs = g.gs.copy()
        gs[L.CS_PHASE] = L.PHASE_HAC
        gs[L.CS_PSIH] = math.pi
        gp = g.gp.copy()
        gp[L.CP_R2] = 0.0  # a circle of radius R_F, well inside the flown spiral: 2.3 km outside
        gp[L.CP_HAC_KP] = 1.0  # rad/m: any distance outside the circle saturates the PD
        gp[L.CP_HAC_ACCEL_RATIO] = ratio
        return abs(L.lateral_command(x, gs, gp, case.rwy, 9.8, float(p[L.VP_BANK_MAX_RAD]), 0.26))

    capped2, capped3, uncapped = bank(1.2), bank(1.8), bank(0.0)
    assert capped2 < capped3 < uncapped
    assert uncapped == pytest.approx(min(float(p[L.VP_BANK_MAX_RAD]), float(g.gp[L.CP_HAC_BANK_MAX])), abs=1e-12)
    assert math.tan(capped2) / math.tan(capped3) == pytest.approx(2.0 / 3.0, rel=1e-9)


@pytest.mark.parametrize("phase", [L.PHASE_ACQUISITION, L.PHASE_HAC])
def test_alpha_root_find_secant_and_bracketed_paths_agree(nominal, phase) -> None:
    """The alpha command of Eq. 19-24 from the warm-started secant path (a stored slope) equals
    the one of the bracketed Illinois path (no slope), both started 0.2 deg off the previous
    command: the same root to 1e-7 rad (both stop at a lift residual of 1e-6 m/s^2, ~4e-9 rad)."""
    _, case, result, g = nominal
    rows = np.flatnonzero(result.log[:, C.LOG_PHASE].astype(int) == phase)
    row = result.log[rows[len(rows) // 2]]
    x = np.ascontiguousarray(row[C.LOG_R : C.LOG_PSI + 1])
    act = np.ascontiguousarray(row[[C.LOG_ALPHA, C.LOG_SIGMA, C.LOG_DSB]])

    def alpha_command(slope: float) -> tuple[float, float]:
        gs = g.gs.copy()
        gs[L.CS_PHASE] = phase
        gs[L.CS_ALPHA_CMD] = row[C.LOG_ALPHA_CMD] + math.radians(0.2)
        gs[L.CS_LIFT_SLOPE] = slope
        cmd = np.zeros(3)
        L.cpcs_commands(x, act, gs, g.gp, g.onboard, case.rwy, 0.2, cmd)
        return float(cmd[0]), float(gs[L.CS_LIFT_SLOPE])

    bracketed, slope = alpha_command(0.0)
    assert slope > 0.0  # the bracketed path leaves a slope for the next call's secant
    secant, secant_slope = alpha_command(slope)
    # the secant path ran (had it fallen back to the bracket, it would leave the bracket's slope)
    assert secant_slope != slope
    assert secant == pytest.approx(bracketed, abs=1e-7)
    assert math.radians(-5.0) < bracketed < math.radians(45.0)
