"""Validated configuration objects and their YAML loading.

SI and radians inside; YAML carries degrees where people think in degrees, and every field name
carries its unit (``mass_kg``, ``azimuth_deg``, ``qbar_max_pa``).  Configuration objects are
frozen pydantic models that forbid unknown keys.  Every invalid input raises a
:class:`ConfigError` naming the file, the line, the field path and what is allowed.

Main entry points: :func:`load_campaign`, :func:`load_any`, and the converters to the compiled
layer :func:`vehicle_arrays`, :func:`runway_array` and :func:`state_vector`.
"""

from taemcli.model.aero_tables import AeroTables, load_aero_tables, read_aero_csv
from taemcli.model.campaign import (
    KINDS,
    SECTIONS,
    Campaign,
    detect_kind,
    kind_name,
    load_any,
    load_campaign,
    load_file,
    load_runway,
    load_vehicle,
)
from taemcli.model.convert import atmosphere_table, runway_array, state_vector, vehicle_arrays
from taemcli.model.dispersions import DispersionConfig, VariableDispersion
from taemcli.model.errors import ConfigError, ConfigIssue
from taemcli.model.guidance import CPCSSettings, GuidanceSettings, ShuttleSettings
from taemcli.model.runway import RunwayConfig
from taemcli.model.settings import Constraints, SimulationSettings, SuccessCriteria
from taemcli.model.state import R_EARTH_KM, StateConfig
from taemcli.model.vehicle import AeroFiles, VehicleConfig, VehicleLimits

__all__ = [
    "KINDS",
    "R_EARTH_KM",
    "SECTIONS",
    "AeroFiles",
    "AeroTables",
    "CPCSSettings",
    "Campaign",
    "ConfigError",
    "ConfigIssue",
    "Constraints",
    "DispersionConfig",
    "GuidanceSettings",
    "RunwayConfig",
    "ShuttleSettings",
    "SimulationSettings",
    "StateConfig",
    "SuccessCriteria",
    "VariableDispersion",
    "VehicleConfig",
    "VehicleLimits",
    "atmosphere_table",
    "detect_kind",
    "kind_name",
    "load_aero_tables",
    "load_any",
    "load_campaign",
    "load_file",
    "load_runway",
    "load_vehicle",
    "read_aero_csv",
    "runway_array",
    "state_vector",
    "vehicle_arrays",
]
