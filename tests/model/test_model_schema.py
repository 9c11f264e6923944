"""The configuration models: defaults, bounds, cross-field checks, strictness, messages."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Literal

import pydantic
import pytest

from taemcli.model import (
    Constraints,
    CPCSSettings,
    GuidanceSettings,
    ShuttleSettings,
    SimulationSettings,
    StateConfig,
    SuccessCriteria,
    VehicleLimits,
)
from taemcli.model.base import ConfigModel, requirement, validate_document
from taemcli.model.errors import ConfigError
from taemcli.model.runway import RunwayConfig
from taemcli.model.yaml_io import parse_yaml_text

LIMITS = {
    "alpha_min_deg": 0.0,
    "alpha_max_deg": 35.0,
    "bank_max_deg": 80.0,
    "speedbrake_min_deg": 0.0,
    "speedbrake_max_deg": 80.0,
    "alpha_rate_max_dps": 5.0,
    "bank_rate_max_dps": 15.0,
    "speedbrake_rate_max_dps": 10.0,
}
STATE = {
    "radius_km": 6396.5772,
    "lon_deg": 126.5720,
    "lat_deg": 32.9737,
    "speed_mps": 756.7127,
    "gamma_deg": -7.4691,
    "psi_deg": -14.6972,
}


def issues_of(model: type[pydantic.BaseModel], text: str, prefix: tuple[str, ...] = ("x",)) -> list[str]:
    doc = parse_yaml_text(text, Path("t.yaml"))
    with pytest.raises(ConfigError) as info:
        validate_document(model, doc, prefix)
    return [str(i) for i in info.value.issues]


def test_defaults_are_the_papers() -> None:
    c = Constraints()
    assert (c.qbar_min_pa, c.qbar_max_pa, c.load_factor_max_g, c.constraint_grace_s) == (8000, 19000, 4.0, 20)
    s = SuccessCriteria()
    assert (s.dx_max_m, s.dy_max_m, s.dV_max_mps, s.dgamma_max_deg, s.dpsi_max_deg) == (500, 100, 15, 3, 5)
    assert s.dpsi_max_rad == pytest.approx(math.radians(5))
    sim = SimulationSettings()
    assert (sim.step_s, sim.t_max_s, sim.output_sample_s, sim.earth_rotation) == (0.1, 1500, 1.0, True)
    assert sim.sensor_noise_lift_mps2 == sim.sensor_noise_drag_mps2 == 0.0
    g = GuidanceSettings()
    assert g.cpcs == CPCSSettings() and g.shuttle == ShuttleSettings()
    cp = g.cpcs
    assert (cp.cycle_s, cp.predictor_step_s, cp.qbar_level_pa, cp.qbar_level_min_pa, cp.qbar_level_max_pa) == (
        4.0,  # the paper's guidance cycle
        0.2,  # predictor step = the law period, converged to 0.01 m against a 4x finer step
        12000,
        8500,
        17000,  # 19000 Pa / 1.1: keeps a +10 % (3-sigma) density dispersion inside qbar_max
    )
    assert (cp.hac_final_radius_m, cp.hac_final_radius_min_m, cp.hac_final_radius_max_m) == (4300, 2000, 8000)
    assert (cp.hac_spiral_r2_m_per_rad2, cp.speedbrake_nominal_deg, cp.aero_correction) == (93.0, 20, True)
    assert g.shuttle.cycle_s == 1.0


def test_partial_guidance_section_keeps_other_defaults() -> None:
    g = GuidanceSettings.model_validate({"cpcs": {"cycle_s": 2.0}})
    assert g.cpcs.cycle_s == 2.0 and g.cpcs.qbar_level_pa == 12000 and g.shuttle.cycle_s == 1.0


def test_frozen_and_no_extra_keys() -> None:
    c = Constraints()
    with pytest.raises(pydantic.ValidationError):
        c.qbar_min_pa = 1.0  # type: ignore[misc]
    with pytest.raises(pydantic.ValidationError):
        Constraints.model_validate({"qbar_min": 1.0})


def test_limits_in_radians() -> None:
    lim = VehicleLimits.model_validate(LIMITS)
    assert lim.alpha_limits_rad == pytest.approx((0.0, math.radians(35)))
    assert lim.bank_max_rad == pytest.approx(math.radians(80))
    assert lim.speedbrake_limits_rad == pytest.approx((0.0, math.radians(80)))
    assert lim.rate_limits_rad_s == pytest.approx(tuple(math.radians(v) for v in (5, 15, 10)))


@pytest.mark.parametrize(
    "model, loc, words",
    [
        (StateConfig, ("lat_deg",), "a number in [-90, 90]"),
        (StateConfig, ("lon_deg",), "a number in [-180, 360)"),
        (StateConfig, ("gamma_deg",), "a number in (-90, 90)"),
        (StateConfig, ("speed_mps",), "a number > 0"),
        (StateConfig, ("psi_deg",), "a number"),
        (VehicleLimits, ("bank_max_deg",), "a number in (0, 90]"),
        (SimulationSettings, ("step_s",), "a number in (0, 1]"),
        (SimulationSettings, ("earth_rotation",), "true or false"),
        (SimulationSettings, ("sensor_noise_lift_mps2",), "a number >= 0"),
        (RunwayConfig, ("azimuth_deg",), "a number in [0, 360)"),
        (RunwayConfig, ("ali", "lat_deg"), "a number in [-90, 90]"),
        (GuidanceSettings, ("cpcs", "aero_correction"), "true or false"),
        (RunwayConfig, ("nonsense",), None),
    ],
)
def test_requirement_words(model: type[pydantic.BaseModel], loc: tuple[str, ...], words: str | None) -> None:
    assert requirement(model, loc) == words


def test_state_radius_bounds() -> None:
    StateConfig.model_validate({**STATE, "radius_km": 6371.0})
    for bad in (6370.0, 6370.987308, 6571.0):
        with pytest.raises(pydantic.ValidationError):
            StateConfig.model_validate({**STATE, "radius_km": bad})
    assert StateConfig.model_validate(STATE).altitude_m == pytest.approx(25589.892, abs=1e-3)


def test_heading_is_unwrapped() -> None:
    assert StateConfig.model_validate({**STATE, "psi_deg": -303.0363}).psi_deg == -303.0363


def test_strict_types() -> None:
    text = "radius_km: '6396'\nlon_deg: true\nlat_deg: 0\nspeed_mps: 1\ngamma_deg: 0\npsi_deg: 0\n"
    msgs = issues_of(StateConfig, text)
    assert msgs == [
        "t.yaml:1: x.radius_km: must be a number in (6370.987308, 6570.987308), got '6396' (a string) "
        "(km from the Earth's centre, not altitude: Earth radius to +200 km)",
        "t.yaml:2: x.lon_deg: must be a number in [-180, 360), got true",
    ]
    assert issues_of(SimulationSettings, "earth_rotation: 1\n") == [
        "t.yaml:1: x.earth_rotation: must be true or false, got 1"
    ]


def test_integers_are_numbers() -> None:
    assert Constraints.model_validate({"qbar_min_pa": 8000}).qbar_min_pa == 8000.0


def test_missing_field_message() -> None:
    msgs = issues_of(StateConfig, "radius_km: 6396.5\nlon_deg: 1\nlat_deg: 1\nspeed_mps: 1\ngamma_deg: 0\n")
    assert msgs == ["t.yaml:1: x.psi_deg: required field is missing (must be a number)"]


def test_section_must_be_a_mapping() -> None:
    assert issues_of(GuidanceSettings, "cpcs: 3\n", ("guidance",)) == [
        "t.yaml:1: guidance.cpcs: must be a mapping of keys to values, got 3"
    ]


@pytest.mark.parametrize(
    "model, data, field, message",
    [
        (Constraints, {"qbar_min_pa": 19000.0}, "qbar_max_pa", "greater than qbar_min_pa (19000 Pa)"),
        (VehicleLimits, {**LIMITS, "alpha_min_deg": 40.0}, "alpha_max_deg", "greater than alpha_min_deg"),
        (VehicleLimits, {**LIMITS, "speedbrake_max_deg": 0.0}, "speedbrake_max_deg", "greater than speedbrake_min"),
        (SimulationSettings, {"step_s": 0.5, "output_sample_s": 0.1}, "output_sample_s", "at least step_s"),
        (SimulationSettings, {"step_s": 0.5, "t_max_s": 0.1}, "t_max_s", "at least step_s"),
        (CPCSSettings, {"qbar_level_min_pa": 19000.0}, "qbar_level_max_pa", "greater than qbar_level_min_pa"),
        (CPCSSettings, {"qbar_level_pa": 8000.0}, "qbar_level_pa", "must lie in [qbar_level_min_pa"),
        (CPCSSettings, {"hac_final_radius_max_m": 1000.0}, "hac_final_radius_max_m", "greater than hac_final"),
        (CPCSSettings, {"hac_final_radius_m": 9000.0}, "hac_final_radius_m", "[2000, 8000], got 9000"),
    ],
)
def test_cross_field_checks(model: type[pydantic.BaseModel], data: dict, field: str, message: str) -> None:
    with pytest.raises(pydantic.ValidationError) as info:
        model.model_validate(data)
    errs = info.value.errors()
    assert len(errs) == 1 and errs[0]["loc"] == (field,)
    assert message in errs[0]["msg"]


def test_ali_must_be_above_the_runway() -> None:
    rwy = {
        "name": "r",
        "threshold_lat_deg": 0.0,
        "threshold_lon_deg": 0.0,
        "azimuth_deg": 0.0,
        "elevation_m": 3000.0,
        "ali": {**STATE, "radius_km": 6373.0},
    }
    with pytest.raises(pydantic.ValidationError, match="must be above the runway elevation_m"):
        RunwayConfig.model_validate(rwy)


def test_literal_and_integer_fields_in_words() -> None:
    class Choice(ConfigModel):
        mode: Literal["auto", "direct"] = "auto"
        iterations: int = pydantic.Field(8, ge=1, le=50)

    assert requirement(Choice, ("mode",)) == "one of 'auto', 'direct'"
    assert requirement(Choice, ("iterations",)) == "an integer in [1, 50]"
    assert issues_of(Choice, "mode: sideways\niterations: 2.5\n") == [
        "t.yaml:1: x.mode: must be one of 'auto', 'direct', got 'sideways' (a string)",
        "t.yaml:2: x.iterations: must be an integer in [1, 50], got 2.5",
    ]
