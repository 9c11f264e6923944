"""Settings of the optimal ground-track problem of the paper's Section 4.1 (Eq. 27).

An optional configuration section: every field has a default, so a campaign without it (or a
``taem optimize`` run without ``--settings``) solves the default problem.  YAML form (all keys
optional)::

    kind: optimize            # optional marker, ignored
    nodes: 100                # Hermite-Simpson mesh nodes (nodes - 1 intervals)
    weight_bank_rate_per_dps2: 1.0
    weight_alpha_rate_per_dps2: 1.0
    weight_qbar_per_kpa2: 1.0
    speedbrake: fixed         # or "optimized"
    speedbrake_fixed_deg: null  # null: the CPCS nominal deflection of the campaign
    ipopt_max_iter: 1000
    ipopt_tolerance: 1.0e-8
    cl_factor: 1.0            # solve for a dispersed vehicle: is that case feasible at all?
    cd_factor: 1.0
    density_factor: 1.0

The weights give the Eq. 27 integrand in (deg/s)^2 for the rates and kPa^2 for the dynamic
pressure error, so the objective is reported in those units times seconds.
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from pydantic import Field

from taemcli.model.base import ConfigModel, validate_document
from taemcli.model.errors import ConfigError
from taemcli.model.yaml_io import YamlDocument, load_yaml


class OptimizeSettings(ConfigModel):
    """Direct-collocation solution of Eq. 27 and its verification (frozen, no unknown keys)."""

    # transcription
    nodes: int = Field(100, ge=10, le=2000, description="Mesh nodes of the Hermite-Simpson transcription.")
    aero_smoothing_mach: float = Field(
        0.002, ge=0.0, le=0.1, description="Rounding of the aero table's kinks in Mach (0 with 0 below: linear)."
    )
    aero_smoothing_alpha_deg: float = Field(
        0.05, ge=0.0, le=1.0, description="Rounding of the aero table's kinks in alpha, deg (0 and 0: linear)."
    )
    # objective weights of Eq. 27 (integrand per second of flight)
    weight_bank_rate_per_dps2: float = Field(1.0, ge=0.0, description="w_sigmadot of Eq. 27, 1/(deg/s)^2.")
    weight_alpha_rate_per_dps2: float = Field(1.0, ge=0.0, description="w_alphadot of Eq. 27, 1/(deg/s)^2.")
    weight_qbar_per_kpa2: float = Field(1.0, ge=0.0, description="w_q of Eq. 27, 1/kPa^2.")
    weight_speedbrake_rate_per_dps2: float = Field(
        0.1, ge=0.0, description="Regularisation of the speedbrake rate when it is optimised, 1/(deg/s)^2."
    )
    # speedbrake handling
    speedbrake: Literal["fixed", "optimized"] = Field(
        "fixed", description="Hold the speedbrake at speedbrake_fixed_deg, or optimise it within the vehicle limits."
    )
    speedbrake_fixed_deg: float | None = Field(
        None, ge=0.0, le=90.0, description="Fixed deflection, deg; null: the campaign's CPCS nominal deflection."
    )
    free_initial_controls: bool = Field(
        True, description="Leave alpha and bank at TAEM start free (else fixed at the CPCS initial actuators)."
    )
    # solver
    ipopt_max_iter: int = Field(1000, ge=1, le=100000, description="IPOPT iteration limit.")
    ipopt_tolerance: float = Field(1e-8, gt=0.0, lt=1.0, description="IPOPT optimality tolerance (scaled NLP).")
    ipopt_constraint_tolerance: float = Field(
        1e-9, gt=0.0, lt=1.0, description="IPOPT constraint-violation tolerance (scaled NLP units)."
    )
    ipopt_max_cpu_s: float = Field(600.0, gt=0.0, description="IPOPT wall-time limit per solve, s.")
    # verification
    reintegration_step_s: float = Field(0.1, gt=0.0, le=1.0, description="RK4 step of the re-integration check, s.")
    mesh_refinement: bool = Field(True, description="Solve again on the doubled mesh and report the objective change.")
    position_tolerance_m: float = Field(100.0, gt=0.0, description="Acceptance: re-integrated ALI position error, m.")
    speed_tolerance_mps: float = Field(2.0, gt=0.0, description="Acceptance: re-integrated ALI speed error, m/s.")
    gamma_tolerance_deg: float = Field(0.5, gt=0.0, description="Acceptance: re-integrated ALI gamma error, deg.")
    path_violation_tolerance_pct: float = Field(1.0, ge=0.0, description="Acceptance: path-constraint violation, %.")
    mesh_change_tolerance_pct: float = Field(2.0, ge=0.0, description="Acceptance: mesh-refinement change, %.")
    solve_time_limit_s: float = Field(120.0, gt=0.0, description="Acceptance: wall time of the first solve, s.")
    # feasibility of a dispersed case: the problem solved for a vehicle with these factors on the
    # table C_L, C_D and the US76 density (the Monte Carlo's truth dispersions); 1 = nominal
    cl_factor: float = Field(1.0, gt=0.0, le=3.0, description="Factor on the table lift coefficient.")
    cd_factor: float = Field(1.0, gt=0.0, le=3.0, description="Factor on the table drag coefficient.")
    density_factor: float = Field(1.0, gt=0.0, le=3.0, description="Factor on the US76 density.")
    # ground-track comparison
    acquisition_bank_deg: float = Field(
        40.0, gt=0.0, lt=90.0, description="Bank of the generators' acquisition turns (Eq. 28), deg."
    )
    hac_radius_m: float | None = Field(
        None, gt=0.0, description="Constant HAC radius of the generators, m; null: the CPCS final R_F."
    )
    comparison_points: int = Field(400, ge=20, le=5000, description="Arc-length resampling of the track metric.")


def load_optimize_settings(path: Path | str | None = None) -> OptimizeSettings:
    """Load an optimize settings file, or the defaults when no file is given.

    Parameters
    ----------
    path : Path or str, optional
        A YAML mapping of :class:`OptimizeSettings` fields (an ``optimize:`` top-level section or a
        ``kind: optimize`` marker are accepted too).

    Returns
    -------
    OptimizeSettings

    Raises
    ------
    ConfigError
        Unknown keys or invalid values, located by file and line.
    """
    if path is None:
        return OptimizeSettings()
    doc = load_yaml(path)
    if doc.data is None:
        return OptimizeSettings()
    if not isinstance(doc.data, dict):
        raise ConfigError.at(doc.path, doc.line_of(()), None, "must be a mapping of optimize settings")
    if set(doc.data) == {"optimize"} and isinstance(doc.data["optimize"], dict):
        doc = doc.sub("optimize")
    elif "kind" in doc.data:
        if doc.data["kind"] != "optimize":
            raise ConfigError.at(
                doc.path, doc.line_of(("kind",)), "kind", f"must be 'optimize', got {doc.data['kind']!r}"
            )
        data = {k: v for k, v in doc.data.items() if k != "kind"}
        doc = YamlDocument(doc.path, data, doc.lines)
    return validate_document(OptimizeSettings, doc, ("optimize",))
