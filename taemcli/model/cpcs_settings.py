"""Settings of the Cascade Predictor-Corrector Scheme (paper Sections 3-5).

Every field carries its unit.  Gains are given in the units engineers tune them in (degrees of
bank per metre, etc.) and converted to SI/radians when the guidance packs them.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, ValidationInfo, field_validator

from taemcli.model.base import ConfigModel


class CPCSSettings(ConfigModel):
    """Cascade Predictor-Corrector Scheme settings."""

    # scheduling and predictor
    cycle_s: float = Field(4.0, gt=0.0, le=60.0, description="Re-planning cycle of the corrector, s.")
    law_period_s: float = Field(
        0.2, gt=0.0, le=2.0, description="Sample period of the guidance laws, closed loop and predictor alike, s."
    )
    predictor_step_s: float = Field(
        0.2, gt=0.0, le=5.0, description="Integration step of the predictor (divides law_period_s), s."
    )
    predictor_t_max_s: float = Field(1200.0, gt=0.0, description="Longest predicted flight, s.")
    approach: Literal["auto", "overhead", "direct"] = Field(
        "auto", description="HAC approach; auto picks the one with the smaller predicted range error."
    )
    # reference qbar profile (Eq. 13-17)
    qbar_level_min_pa: float = Field(8500.0, gt=0.0, description="Lowest qbar level the corrector may set, Pa.")
    qbar_level_max_pa: float = Field(17000.0, gt=0.0, description="Highest qbar level the corrector may set, Pa.")
    qbar_level_pa: float = Field(12000.0, gt=0.0, description="Initial constant qbar level, Pa.")
    qbar_level_top_m: float = Field(18000.0, gt=0.0, description="Altitude where the constant level begins, m.")
    qbar_level_bottom_m: float = Field(8000.0, gt=0.0, description="Altitude where the constant level ends, m.")
    # longitudinal law (Eq. 18-24)
    qbar_damping: float = Field(0.8, gt=0.0, le=3.0, description="zeta of the qbar error dynamics (Eq. 20).")
    qbar_frequency_rad_s: float = Field(0.08, gt=0.0, le=2.0, description="omega of Eq. 20, rad/s.")
    qbar_integral_max_pa_s: float = Field(30000.0, gt=0.0, description="Anti-windup bound of the qbar integral, Pa s.")
    qbar_ref_rate_feedforward: bool = Field(True, description="Add d(qbar_ref)/dt to Eq. 20 (exact linearisation).")
    gamma_time_constant_s: float = Field(2.5, gt=0.0, le=60.0, description="tau_gamma of Eq. 22-23, s.")
    gamma_ref_min_deg: float = Field(-40.0, ge=-89.0, lt=0.0, description="Lower bound of gamma_ref, deg.")
    gamma_ref_max_deg: float = Field(5.0, gt=-89.0, le=45.0, description="Upper bound of gamma_ref, deg.")
    load_factor_limit_g: float = Field(4.0, gt=0.0, le=20.0, description="Lift command protection, g.")
    # speedbrake (Eq. 25-26)
    speedbrake_nominal_min_deg: float = Field(0.0, ge=0.0, le=90.0, description="Corrector bound, deg.")
    speedbrake_nominal_max_deg: float = Field(70.0, ge=0.0, le=90.0, description="Corrector bound, deg.")
    speedbrake_nominal_deg: float = Field(20.0, ge=0.0, le=90.0, description="Initial nominal deflection, deg.")
    speedbrake_kp_deg_per_pa: float = Field(0.005, ge=0.0, description="K_sb^p of Eq. 26, deg/Pa.")
    speedbrake_ki_deg_per_pa_s: float = Field(0.0005, ge=0.0, description="K_sb^i of Eq. 26, deg/(Pa s).")
    speedbrake_integral_max_pa_s: float = Field(20000.0, gt=0.0, description="Anti-windup bound, Pa s.")
    speedbrake_terminal_auto: bool = Field(
        True, description="Derive the terminal nominal deflection from the ALI flight-path angle."
    )
    speedbrake_terminal_deg: float = Field(40.0, ge=0.0, le=90.0, description="Terminal deflection if not auto, deg.")
    speedbrake_ramp_turn_deg: float = Field(
        120.0, ge=0.0, le=360.0, description="HAC turn to go over which the deflection ramps to terminal, deg."
    )
    # ground track (Eq. 28-36)
    hac_final_radius_min_m: float = Field(2000.0, gt=0.0, description="Smallest R_F the corrector may set, m.")
    hac_final_radius_max_m: float = Field(8000.0, gt=0.0, description="Largest R_F the corrector may set, m.")
    hac_final_radius_m: float = Field(4300.0, gt=0.0, description="Initial HAC final radius R_F, m.")
    hac_spiral_r2_m_per_rad2: float = Field(93.0, ge=0.0, description="Spiral coefficient R_2 (Eq. 33), m/rad^2.")
    prefinal_length_m: float = Field(2000.0, ge=0.0, description="HAC exit to ALI distance (Eq. 35), m.")
    # low-energy stages after the paper's cascade (not in the paper; off: the paper's cascade alone)
    low_energy_stages: bool = Field(
        True,
        description="When every paper stage is on its range-extending bound and the prediction still falls "
        "short: lower the terminal speedbrake deflection, then (before the HAC) shorten the pre-final down to "
        "prefinal_length_min_m, moving the HAC toward the ALI (the Shuttle's minimum entry point).",
    )
    prefinal_length_min_m: float = Field(
        1000.0, ge=0.0, description="Shortest pre-final the low-energy stage may set (minimum entry point), m."
    )
    final_line_on_ali_heading: bool = Field(
        True, description="Align the pre-final line with the ALI heading (else with the runway azimuth)."
    )
    hac_radius_freeze_before_tangency_s: float = Field(
        10.0, ge=0.0, description="R_F freezes this long before the HAC tangency point, s."
    )
    # lateral laws (Eq. 37-39)
    acquisition_bank_deg: float = Field(40.0, gt=0.0, le=80.0, description="Acquisition-turn bank phi_AT, deg.")
    acquisition_switch_deg: float = Field(2.0, gt=0.0, le=45.0, description="Heading error of the switch, deg.")
    acquisition_gain_deg_per_deg: float = Field(8.0, gt=0.0, description="G_AT of Eq. 37, deg/deg.")
    hac_radius_gain_deg_per_m: float = Field(0.05, ge=0.0, description="G_R^p of Eq. 38, deg/m.")
    hac_radius_rate_gain_deg_per_mps: float = Field(1.0, ge=0.0, description="G_R^d of Eq. 38, deg/(m/s).")
    hac_bank_max_deg: float = Field(80.0, gt=0.0, le=80.0, description="Bank limit of the HAC law (Eq. 38), deg.")
    hac_lateral_accel_ratio_max: float = Field(
        2.0,
        ge=0.0,
        description="Cap of the HAC bank: tan(bank) at most this times tan(feed-forward bank) of Eq. 38 "
        "(the PD may at most multiply the spiral's lateral acceleration by it); 0 disables the cap.",
    )
    bank_lift_margin: float = Field(
        0.8, gt=0.0, le=1.0, description="Fraction of the lift at alpha_max a banked turn may use (bank limit)."
    )
    hac_roll_in_lead_s: float = Field(0.5, ge=0.0, description="Extra roll-in lead before the tangency, s.")
    prefinal_switch_deg: float = Field(5.0, gt=0.0, le=45.0, description="Heading error that ends the HAC, deg.")
    prefinal_y_gain_deg_per_m: float = Field(0.3, ge=0.0, description="G_y^p of Eq. 39, deg/m.")
    prefinal_ydot_gain_deg_per_mps: float = Field(3.0, ge=0.0, description="G_y^d of Eq. 39, deg/(m/s).")
    prefinal_gamma_blend: float = Field(
        0.5, ge=0.0, le=1.0, description="Pre-final weight of the ALI flight-path angle in gamma_ref (0: Eq. 21)."
    )
    prefinal_bank_max_deg: float = Field(30.0, gt=0.0, le=80.0, description="Pre-final bank limit, deg.")
    # corrector (Eq. 40-41)
    qbar_tolerance_m: float = Field(100.0, gt=0.0, description="Stage 1 ends below this range error, m.")
    hac_radius_tolerance_m: float = Field(5.0, gt=0.0, description="Stage 2 and 3 end below this error, m.")
    max_iterations: int = Field(8, ge=1, le=50, description="Secant iterations per stage and cycle.")
    # warm-start slopes measured by `taem sensitivity campaigns/nominal.yaml` (Section 5.1)
    sensitivity_qbar_m_per_pa: float = Field(0.5416, description="Warm start d(range error)/d(qbar level), m/Pa.")
    sensitivity_hac_radius_m_per_m: float = Field(1.585, description="Warm start d(range error)/d(R_F), m/m.")
    sensitivity_speedbrake_m_per_deg: float = Field(93.48, description="Warm start d(range error)/d(dsb), m/deg.")
    # the low-energy stages' warm starts were measured on the aerodynamic corner case in flight
    # (t = 24 s, predictor scans): 304 m over 21.5 deg of terminal deflection, 790 m over 1000 m of pre-final
    sensitivity_speedbrake_terminal_m_per_deg: float = Field(
        14.0, description="Warm start d(range error)/d(terminal dsb) of the low-energy stage, m/deg."
    )
    sensitivity_prefinal_m_per_m: float = Field(
        0.8, description="Warm start d(range error)/d(pre-final length) of the low-energy stage, m/m."
    )
    # aerodynamic correction (Eq. 42-45)
    aero_correction: bool = Field(True, description="Apply the in-flight aerodynamic correction (Eq. 42-45).")
    aero_correction_time_constant_s: float = Field(5.0, gt=0.0, description="Filter time constant of Z, s.")

    @field_validator("predictor_step_s")
    @classmethod
    def _step_divides_law_period(cls, v: float, info: ValidationInfo) -> float:
        law = info.data.get("law_period_s")
        if law is not None and (v > law * (1 + 1e-9) or abs(law / v - round(law / v)) > 1e-6):
            raise ValueError(f"must divide law_period_s ({law:g} s) a whole number of times, got {v:g}")
        return v

    @field_validator("qbar_level_max_pa", "hac_final_radius_max_m", "speedbrake_nominal_max_deg")
    @classmethod
    def _max_above_min(cls, v: float, info: ValidationInfo) -> float:
        name = str(info.field_name).replace("_max_", "_min_")
        lo = info.data.get(name)
        if lo is not None and v <= lo:
            raise ValueError(f"must be greater than {name} ({lo:g}), got {v:g}")
        return v

    @field_validator("qbar_level_pa", "hac_final_radius_m", "speedbrake_nominal_deg")
    @classmethod
    def _guess_inside_bounds(cls, v: float, info: ValidationInfo) -> float:
        name = str(info.field_name)
        unit = "_" + name.rsplit("_", 1)[1]
        stem = name[: -len(unit)]
        lo_name, hi_name = f"{stem}_min{unit}", f"{stem}_max{unit}"
        lo, hi = info.data.get(lo_name), info.data.get(hi_name)
        if lo is not None and hi is not None and not lo <= v <= hi:
            raise ValueError(f"must lie in [{lo_name}, {hi_name}] = [{lo:g}, {hi:g}], got {v:g}")
        return v

    @field_validator("prefinal_length_min_m")
    @classmethod
    def _shortest_prefinal_below_planned(cls, v: float, info: ValidationInfo) -> float:
        planned = info.data.get("prefinal_length_m")
        if planned is not None and v > planned:
            raise ValueError(f"must not exceed prefinal_length_m ({planned:g} m), got {v:g}")
        return v

    @field_validator("qbar_level_bottom_m")
    @classmethod
    def _bottom_below_top(cls, v: float, info: ValidationInfo) -> float:
        top = info.data.get("qbar_level_top_m")
        if top is not None and v >= top:
            raise ValueError(f"must be below qbar_level_top_m ({top:g} m), got {v:g}")
        return v
