"""Cascade Predictor-Corrector Scheme (CPCS) behind the common guidance interface.

The laws, predictor and corrector are compiled in :mod:`taemcli.core.cpcs_laws` and
:mod:`taemcli.core.cpcs_predictor`; this module packs the settings into their parameter vectors,
selects the overhead or direct approach (Section 5.2), and runs the cascade corrector at the
start of every guidance cycle, timing it.
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from taemcli.core import cpcs_laws as L
from taemcli.core import cpcs_predictor as P
from taemcli.core.atmosphere import atmosphere
from taemcli.core.closed_loop import KIND_CPCS
from taemcli.core.constants import SCALE_HEIGHT_M
from taemcli.core.eom import aero_accelerations
from taemcli.core.frames import RWY_AZ, geodetic_to_runway, runway_velocity, wrap_angle
from taemcli.core.terminal_speedbrake import terminal_speedbrake
from taemcli.core.vehicle import (
    VP_MU_M3_S2,
    VP_RADIUS_M,
    VehicleArrays,
)
from taemcli.sim.flight import CycleRecord

D2R = math.pi / 180.0


class CPCSGuidance:
    """CPCS guidance for one flight.

    Parameters
    ----------
    settings : object
        CPCS settings (``taemcli.model.guidance.CPCSSettings``: attribute names carry units).
    onboard : tuple
        The guidance's onboard vehicle (nominal model).  Its C_L/C_D scale factors are
        overwritten in flight by the aerodynamic correction, so pass a private copy.
    rwy : ndarray
        Runway array.
    ali : ndarray
        ALI target state ``[r, theta, phi, V, gamma, psi]``.
    x0 : ndarray
        State at TAEM start (navigated: guidance never sees truth dispersions).
    """

    name = "cpcs"
    kind = KIND_CPCS

    def __init__(self, settings: Any, onboard: VehicleArrays, rwy: np.ndarray, ali: np.ndarray, x0: np.ndarray):
        self.settings = settings
        self.onboard = onboard
        self.rwy = rwy
        self.cycle_s = float(settings.cycle_s)
        re = float(onboard[0][VP_RADIUS_M])
        h_ali = float(ali[0] - re)
        h0 = float(x0[0] - re)
        rho_ali, _ = atmosphere(h_ali, onboard[4])
        rho0, _ = atmosphere(h0, onboard[4])
        x_ali, y_ali = geodetic_to_runway(float(ali[2]), float(ali[1]), rwy)
        s = settings
        gp = np.zeros(L.N_CPCS_PARAMS)
        gp[L.CP_H1] = h0
        gp[L.CP_Q1] = 0.5 * rho0 * x0[3] ** 2
        gp[L.CP_H2] = min(float(s.qbar_level_top_m), h0 - 1.0)
        gp[L.CP_H3] = max(float(s.qbar_level_bottom_m), h_ali + 1.0)
        gp[L.CP_H4] = h_ali
        gp[L.CP_Q4] = 0.5 * rho_ali * ali[3] ** 2
        gp[L.CP_QLEVEL] = s.qbar_level_pa
        gp[L.CP_ZETA] = s.qbar_damping
        gp[L.CP_OMEGA] = s.qbar_frequency_rad_s
        gp[L.CP_TAU_GAMMA] = s.gamma_time_constant_s
        gp[L.CP_QREF_FEEDFORWARD] = 1.0 if s.qbar_ref_rate_feedforward else 0.0
        gp[L.CP_QINT_MAX] = s.qbar_integral_max_pa_s
        gp[L.CP_DSB_NOM] = s.speedbrake_nominal_deg * D2R
        gp[L.CP_SB_KP] = s.speedbrake_kp_deg_per_pa * D2R
        gp[L.CP_SB_KI] = s.speedbrake_ki_deg_per_pa_s * D2R
        gp[L.CP_SB_INT_MAX] = s.speedbrake_integral_max_pa_s
        gp[L.CP_RF] = s.hac_final_radius_m
        gp[L.CP_R2] = s.hac_spiral_r2_m_per_rad2
        gp[L.CP_X_ALI] = x_ali
        gp[L.CP_Y_ALI] = y_ali
        # the final line runs through the ALI along the ALI heading (Table 1: 1.3 deg off the
        # runway azimuth), so the hand-over heading is met; the HAC exits on it
        chi_f = float(wrap_angle(float(ali[5]) - float(rwy[RWY_AZ]))) if s.final_line_on_ali_heading else 0.0
        gp[L.CP_CHI_F] = chi_f
        gp[L.CP_PREFINAL_M] = s.prefinal_length_m  # the HAC exit follows it (set_hac_exit below)
        gp[L.CP_ACQ_BANK] = s.acquisition_bank_deg * D2R
        gp[L.CP_ACQ_SWITCH] = s.acquisition_switch_deg * D2R
        gp[L.CP_ACQ_GAIN] = s.acquisition_gain_deg_per_deg
        gp[L.CP_HAC_KP] = s.hac_radius_gain_deg_per_m * D2R
        gp[L.CP_HAC_KD] = s.hac_radius_rate_gain_deg_per_mps * D2R
        gp[L.CP_PF_KY] = s.prefinal_y_gain_deg_per_m * D2R
        gp[L.CP_PF_KYD] = s.prefinal_ydot_gain_deg_per_mps * D2R
        gp[L.CP_PF_BANK_MAX] = s.prefinal_bank_max_deg * D2R
        gp[L.CP_HAC_LEAD_S] = s.hac_roll_in_lead_s
        gp[L.CP_PF_SWITCH] = s.prefinal_switch_deg * D2R
        gp[L.CP_GAMMA_MIN] = s.gamma_ref_min_deg * D2R
        gp[L.CP_GAMMA_MAX] = s.gamma_ref_max_deg * D2R
        gp[L.CP_NMAX_G] = s.load_factor_limit_g
        gp[L.CP_Z_TAU_S] = s.aero_correction_time_constant_s
        gp[L.CP_AERO_CORRECTION] = 1.0 if s.aero_correction else 0.0
        gp[L.CP_H_ALI] = h_ali
        gp[L.CP_SB_RAMP_PSIH] = s.speedbrake_ramp_turn_deg * D2R
        gp[L.CP_PF_GAMMA_BLEND] = s.prefinal_gamma_blend
        gp[L.CP_GAMMA_ALI] = float(ali[4])
        gp[L.CP_HAC_BANK_MAX] = s.hac_bank_max_deg * D2R
        gp[L.CP_LIFT_MARGIN] = s.bank_lift_margin
        gp[L.CP_HAC_ACCEL_RATIO] = s.hac_lateral_accel_ratio_max
        gp[L.CP_DSB_FINAL] = (
            self._terminal_speedbrake(ali, h_ali) if s.speedbrake_terminal_auto else s.speedbrake_terminal_deg * D2R
        )
        gp[L.CP_DSB_FINAL_MAX] = gp[L.CP_DSB_FINAL]
        L.set_derived_parameters(gp)
        L.set_hac_exit(gp)
        self.gp = gp
        self.gs = np.zeros(L.N_CPCS_STATE)
        cfg = np.zeros(P.N_CORRECTOR_CFG)
        cfg[P.CFG_DT_PRED] = s.predictor_step_s
        cfg[P.CFG_T_MAX] = s.predictor_t_max_s
        cfg[P.CFG_H_ALI] = h_ali
        cfg[P.CFG_TOL_Q] = s.qbar_tolerance_m
        cfg[P.CFG_TOL_RF] = s.hac_radius_tolerance_m
        cfg[P.CFG_MAX_IT] = s.max_iterations
        cfg[P.CFG_Q_MIN] = s.qbar_level_min_pa
        cfg[P.CFG_Q_MAX] = s.qbar_level_max_pa
        cfg[P.CFG_RF_MIN] = s.hac_final_radius_min_m
        cfg[P.CFG_RF_MAX] = s.hac_final_radius_max_m
        cfg[P.CFG_SB_MIN] = s.speedbrake_nominal_min_deg * D2R
        cfg[P.CFG_SB_MAX] = s.speedbrake_nominal_max_deg * D2R
        cfg[P.CFG_RF_FREEZE_S] = s.hac_radius_freeze_before_tangency_s
        cfg[P.CFG_LAW_DT] = s.law_period_s
        cfg[P.CFG_LOW_ENERGY] = 1.0 if s.low_energy_stages else 0.0
        cfg[P.CFG_PF_MIN] = s.prefinal_length_min_m
        cfg[P.CFG_PF_NOM] = s.prefinal_length_m
        self.law_period_s = float(s.law_period_s)
        self.cfg = cfg
        self.x0 = np.array(x0, dtype=np.float64)
        self.ali = np.array(ali, dtype=np.float64)
        self.h_ali = h_ali
        self.approach = self._select_approach(str(s.approach))
        self.hac_turn_deg = math.degrees(self.gs[L.CS_PSIH])
        self.prediction_at_start: dict[str, float] = {}
        self.low_energy_cycles = 0  # cycles whose last stage was a low-energy stage

    def _terminal_speedbrake(self, ali: np.ndarray, h_ali: float) -> float:
        """Deflection whose constant-qbar glide at the ALI has the ALI flight-path angle.

        Re-evaluated every cycle with the corrected onboard model until the pre-final, so that
        a vehicle found to have less L/D than nominal does not spend range on brake it does
        not need.

        Compiled: :func:`taemcli.core.terminal_speedbrake.terminal_speedbrake` (bisection on the onboard
        model, clamped to the corrector's speedbrake bounds when out of reach).
        """
        return float(
            terminal_speedbrake(
                float(h_ali),
                float(ali[0]),
                float(ali[3]),
                float(ali[4]),
                self.onboard,
                float(self.settings.speedbrake_nominal_min_deg) * D2R,
                float(self.settings.speedbrake_nominal_max_deg) * D2R,
            )
        )

    # -- set-up -----------------------------------------------------------------------------
    def _reset_state(self) -> None:
        L.init_cpcs_state(
            self.gs,
            math.pi,  # tangency turn-to-go taken in [0, 2 pi) at set-up
            self.settings.sensitivity_qbar_m_per_pa,
            self.settings.sensitivity_hac_radius_m_per_m,
            self.settings.sensitivity_speedbrake_m_per_deg / D2R,
            self.settings.sensitivity_speedbrake_terminal_m_per_deg / D2R,
            self.settings.sensitivity_prefinal_m_per_m,
        )
        g = 9.81
        L.track_length_to_ali(self.x0, self.gs, self.gp, self.rwy, g)  # tangency turn to go

    def _turn_dir(self, approach: str) -> float:
        xr, yr = geodetic_to_runway(float(self.x0[2]), float(self.x0[1]), self.rwy)
        side = 1.0 if yr - self.gp[L.CP_Y_ALI] >= 0.0 else -1.0
        # overhead: HAC centre on the far side of the centerline; direct: on the near side
        return -side if approach == "overhead" else side

    def _select_approach(self, mode: str) -> str:
        """Overhead or direct: the candidate whose predicted range error is smaller (Section 5.2)."""
        candidates = ["overhead", "direct"] if mode == "auto" else [mode]
        best = None
        for approach in candidates:
            self.gp[L.CP_TURN_DIR] = self._turn_dir(approach)
            self._reset_state()
            act = self.initial_actuators()
            miss, _, _, _ = P.predict_range_to_ali(
                self.x0, act, self.gs, self.gp, self.onboard, self.rwy, self.cfg, np.empty((0, P.N_PRED_COLS))
            )
            score = abs(miss) if math.isfinite(miss) else math.inf
            if best is None or score < best[0]:
                best = (score, approach)
        assert best is not None
        self.gp[L.CP_TURN_DIR] = self._turn_dir(best[1])
        self._reset_state()
        return best[1]

    def _bumpless_integral(self, act: np.ndarray) -> None:
        """Initialise the qbar integral so that Eq. 21 returns the hand-over flight-path angle.

        The entry phase hands over in a steady glide; without this the integrator starts at zero
        and Eq. 21-23 would demand a pull-up transient at Mach 2.5 on the first step.
        """
        x = self.x0
        p = self.onboard[0]
        r = float(x[0])
        h = r - float(p[VP_RADIUS_M])
        rho, _ = atmosphere(h, self.onboard[4])
        v = float(x[3])
        q = 0.5 * rho * v * v
        g = float(p[VP_MU_M3_S2]) / r**2
        _, drag, _, _, _, _ = aero_accelerations(x, float(act[0]), float(self.gp[L.CP_DSB_NOM]), self.onboard)
        f1 = 2.0 * q * drag / v
        g1 = -q * v / SCALE_HEIGHT_M - 2.0 * q * g / v
        om = float(self.gp[L.CP_OMEGA])
        e0 = float(self.gp[L.CP_Q1]) - q
        qint = (g1 * math.sin(float(x[4])) - f1 - 2.0 * float(self.gp[L.CP_ZETA]) * om * e0) / (om * om)
        lim = float(self.gp[L.CP_QINT_MAX])
        self.gs[L.CS_QINT] = min(max(qint, -lim), lim)

    def initial_actuators(self) -> np.ndarray:
        """Controls at hand-over: trimmed alpha for the hand-over glide, wings level, nominal
        speedbrake; also initialises the qbar integral for a bumpless transfer."""
        act = np.array([0.2, 0.0, self.gp[L.CP_DSB_NOM]])
        cmd = np.zeros(3)
        for _ in range(4):  # alpha and the integral depend on each other through the drag of Eq. 19
            self._bumpless_integral(act)
            gs = self.gs.copy()
            L.cpcs_commands(self.x0, act, gs, self.gp, self.onboard, self.rwy, 1e-9, cmd)
            act[0] = cmd[0]
        self._bumpless_integral(act)
        return act

    # -- interface --------------------------------------------------------------------------
    def on_cycle(self, t_s: float, x: np.ndarray, act: np.ndarray) -> CycleRecord:
        """Run the cascade corrector (Eq. 40-41) and log the cycle."""
        t0 = time.perf_counter()
        if self.settings.speedbrake_terminal_auto and self.gs[L.CS_PHASE] != L.PHASE_PREFINAL:
            # the re-derived deflection is the upper bound of the low-energy stage; a reduction
            # that stage has made is kept (it is undone by the stage itself when the error goes long)
            auto = self._terminal_speedbrake(self.ali, self.h_ali)
            lowered = self.gp[L.CP_DSB_FINAL] < self.gp[L.CP_DSB_FINAL_MAX] - 1e-9
            self.gp[L.CP_DSB_FINAL_MAX] = auto
            self.gp[L.CP_DSB_FINAL] = min(self.gp[L.CP_DSB_FINAL], auto) if lowered else auto
        stage, n, miss, value = P.cpcs_correct(x, act, self.gs, self.gp, self.onboard, self.rwy, self.cfg)
        cpu = time.perf_counter() - t0
        if stage in P.LOW_ENERGY_STAGES:
            self.low_energy_cycles += 1
        if not self.prediction_at_start:
            _, s_pred, t_pred, _ = P.predict_range_to_ali(
                x, act, self.gs, self.gp, self.onboard, self.rwy, self.cfg, np.empty((0, P.N_PRED_COLS))
            )
            self.prediction_at_start = {"s_pred_m": s_pred, "t_pred_s": t_pred, "miss_m": miss}
            self.s_total_start = self.planned_track_length(x)
        return CycleRecord(t_s, int(stage), int(n), float(miss), float(value), cpu)

    def planned_track_length(self, x: np.ndarray) -> float:
        """Eq. 36 from state ``x`` with the current plan."""
        gs = self.gs.copy()
        return float(L.track_length_to_ali(x, gs, self.gp, self.rwy, 9.81))

    def predict(self, x: np.ndarray, act: np.ndarray, max_rows: int = 4000) -> tuple[float, float, float, np.ndarray]:
        """Predicted trajectory from ``x`` with the current plan: (miss, s_pred, t, rows)."""
        traj = np.empty((max_rows, P.N_PRED_COLS))
        miss, s_pred, t, n = P.predict_range_to_ali(x, act, self.gs, self.gp, self.onboard, self.rwy, self.cfg, traj)
        return miss, s_pred, t, traj[:n]

    def plan(self) -> dict[str, float]:
        """The flown plan's geometry and targets, for reports (runway frame, m and rad)."""
        gp = self.gp
        xc, yc = L.planned_hac_center(gp)
        return {
            "hac_center_x_m": float(xc),
            "hac_center_y_m": float(yc),
            "hac_final_radius_m": float(gp[L.CP_RF]),
            "hac_spiral_r2_m_per_rad2": float(gp[L.CP_R2]),
            "turn_dir": float(gp[L.CP_TURN_DIR]),
            "hac_turn_deg": float(self.hac_turn_deg),
            "x_hac_m": float(gp[L.CP_X_HAC]),
            "y_hac_m": float(gp[L.CP_Y_HAC]),
            "x_ali_m": float(gp[L.CP_X_ALI]),
            "y_ali_m": float(gp[L.CP_Y_ALI]),
            "chi_f_rad": float(gp[L.CP_CHI_F]),
            "h_ali_m": float(self.h_ali),
            "V_ali_mps": float(self.ali[3]),
            "gamma_ali_deg": math.degrees(float(self.ali[4])),
            "n_max_g": float(gp[L.CP_NMAX_G]),
        }

    def info(self) -> dict[str, Any]:
        xd, yd = runway_velocity(self.x0, self.rwy)
        return {
            "approach": self.approach,
            "hac_turn_deg": self.hac_turn_deg,
            "qbar_level_pa": float(self.gp[L.CP_QLEVEL]),
            "hac_final_radius_m": float(self.gp[L.CP_RF]),
            "speedbrake_nominal_deg": math.degrees(self.gp[L.CP_DSB_NOM]),
            "speedbrake_terminal_deg": math.degrees(self.gp[L.CP_DSB_FINAL]),
            "prefinal_length_m": float(self.gp[L.CP_PREFINAL_M]),
            "low_energy_stage_used": self.low_energy_cycles > 0,
            "infeasible": bool(self.gs[L.CS_INFEASIBLE] > 0.5),
            "course_start_deg": math.degrees(math.atan2(yd, xd)),
            **{f"start_{k}": v for k, v in self.prediction_at_start.items()},
        }
