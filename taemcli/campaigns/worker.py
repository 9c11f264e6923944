"""What a Monte Carlo worker does: load the campaign once, fly one (case, guidance), return a row.

The functions here run inside worker processes (local ``ProcessPoolExecutor`` workers or Dask
workers) and are addressed by module path, so they must stay importable top-level functions.

Fault injection (tests only)
----------------------------
:class:`FaultInjection` names case ids that misbehave on purpose, so that tests can check that a
campaign records them and carries on.  It is never active by default: the ``taem montecarlo``
command reads it from the environment variable ``TAEM_MC_FAULTS`` (see :data:`FAULTS_ENV`), for
example ``TAEM_MC_FAULTS="raise:2;hang:4;nan:5;delay_s:0.2"``:

- ``raise:IDS``: the flight raises ``InjectedFaultError``;
- ``hang:IDS``: the flight never returns (a busy loop), so the executor's time limit must stop it;
- ``nan:IDS``: the initial speed is made NaN (the flight produces NaN);
- ``crash:IDS``: the worker process dies (``os._exit``), as on a segmentation fault;
- ``delay_s:T``: every flight sleeps T seconds first (to make campaigns slow enough to interrupt).
"""

from __future__ import annotations

import math
import os
import signal
import threading
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd

from taemcli.core.cpcs_predictor import LOW_ENERGY_STAGES

FAULTS_ENV = "TAEM_MC_FAULTS"
"""Environment variable read by ``taem montecarlo`` for :class:`FaultInjection` (tests only)."""

ERROR_COLUMNS: tuple[str, ...] = ("dx_m", "dy_m", "dh_m", "dV_mps", "dgamma_deg", "dpsi_deg", "dE_m")
"""Terminal errors at the ALI, as in the nominal summary."""
PATH_COLUMNS: tuple[str, ...] = ("qbar_min_pa", "qbar_max_pa", "n_max_g", "t_final_s", "s_flown_m")
CORRECTOR_COLUMNS: tuple[str, ...] = ("cycles", "predictions_max", "correction_cpu_max_s", "low_energy_cycles")
"""Guidance cycles flown, most predictions in one cycle, the longest correction and the cycles
whose last stage was a low-energy stage (CPCS; stage codes 4-5 of ``cpcs_predictor``)."""
TIMING_COLUMNS: tuple[str, ...] = ("cpu_s", "wall_s")
"""Compute time of the flight (CPU of the flying thread) and its wall time; differ between runs."""


def run_columns() -> list[str]:
    """Columns of the run table, in order."""
    from taemcli.campaigns.sampling import DISP_COLUMNS

    return [
        "case_id",
        "guidance",
        "success",
        "fail_reason",
        *ERROR_COLUMNS,
        *PATH_COLUMNS,
        "approach",
        "hac_turn_deg",
        *CORRECTOR_COLUMNS,
        *DISP_COLUMNS,
        *TIMING_COLUMNS,
    ]


class InjectedFaultError(RuntimeError):
    """Raised by a case named in ``FaultInjection.raise_cases``."""


@dataclass(frozen=True)
class FaultInjection:
    """Case ids that misbehave on purpose (tests); empty by default.

    Attributes
    ----------
    raise_cases, hang_cases, nan_cases, crash_cases : tuple of int
        Case ids whose flights raise, never return, start from a NaN speed, or kill their process.
    delay_s : float
        Sleep before every flight, s.
    """

    raise_cases: tuple[int, ...] = ()
    hang_cases: tuple[int, ...] = ()
    nan_cases: tuple[int, ...] = ()
    delay_s: float = 0.0
    crash_cases: tuple[int, ...] = ()

    @property
    def active(self) -> bool:
        """True when any fault is configured."""
        return bool(self.raise_cases or self.hang_cases or self.nan_cases or self.crash_cases or self.delay_s)

    @classmethod
    def parse(cls, text: str | None) -> FaultInjection:
        """Parse ``"raise:1,2;hang:3;nan:4;delay_s:0.5"`` (empty or None: no faults).

        Raises
        ------
        ValueError
            Unknown fault kind or a malformed value.
        """
        if not text or not text.strip():
            return cls()
        values: dict[str, Any] = {}
        for item in text.split(";"):
            if not item.strip():
                continue
            kind, _, arg = item.partition(":")
            kind = kind.strip()
            try:
                if kind in ("raise", "hang", "nan", "crash"):
                    values[f"{kind}_cases"] = tuple(int(v) for v in arg.split(",") if v.strip())
                elif kind == "delay_s":
                    values["delay_s"] = float(arg)
                else:
                    raise ValueError(f"unknown fault {kind!r}")
            except ValueError as exc:
                raise ValueError(
                    f"{FAULTS_ENV}: cannot parse {item.strip()!r} ({exc}); "
                    "expected e.g. 'raise:1,2;hang:3;nan:4;delay_s:0.5'"
                ) from None
        return cls(**values)


@dataclass(frozen=True)
class Study:
    """What every worker needs to fly cases of one campaign (small: sent with every task).

    Attributes
    ----------
    campaign_path : str
        Absolute path of the campaign file (workers must see the same files).
    config_hash : str
        The campaign's config hash: a worker refuses a campaign file that changed since.
    root_seed : int
        Effective root seed.
    guidances : tuple of str
        Guidance names flown (for the warm-up).
    trajectory_sample_s : float
        Sampling of the stored trajectories, s (0: none).
    faults : FaultInjection
        Test hook; empty by default.
    """

    campaign_path: str
    config_hash: str
    root_seed: int
    guidances: tuple[str, ...]
    trajectory_sample_s: float = 5.0
    faults: FaultInjection = field(default_factory=FaultInjection)


@dataclass
class FlightOutcome:
    """The result of one (case, guidance) flight: its run-table row and its sampled trajectory."""

    row: dict[str, Any]
    trajectory: pd.DataFrame | None = None


@dataclass
class _WorkerState:
    key: tuple[str, str]
    campaign: Any
    nominal: Any


_STATE: _WorkerState | None = None


def worker_state(study: Study) -> _WorkerState:
    """The campaign of ``study``, loaded once per process.

    Raises
    ------
    RuntimeError
        The campaign file changed since the campaign started (another config hash).
    """
    global _STATE
    key = (study.campaign_path, study.config_hash)
    if _STATE is None or _STATE.key != key:
        from taemcli.campaigns.flight_case import build_case
        from taemcli.model.campaign import load_campaign

        campaign = load_campaign(study.campaign_path)
        if campaign.config_hash != study.config_hash:
            raise RuntimeError(
                f"{study.campaign_path} changed since the campaign started (config hash {campaign.config_hash[:12]}, "
                f"expected {study.config_hash[:12]})"
            )
        _STATE = _WorkerState(key, campaign, build_case(campaign))
    return _STATE


def warm_up(campaign: Any, guidances: tuple[str, ...] | list[str]) -> float:
    """Fly a tiny case with each guidance (:func:`taemcli.warmup.warm_up_compiled_core`), so that every
    compiled function is compiled, or loaded from numba's on-disk cache, before timed work starts.

    Returns
    -------
    float
        Wall time of the warm-up, s.
    """
    from taemcli.warmup import warm_up_compiled_core

    return warm_up_compiled_core(campaign, list(guidances))


_WARM = False
"""True once this process has flown its warm-up."""


def _watch_parent(ppid: int) -> None:
    """Exit when the process that started this worker is gone (a SIGKILLed coordinator)."""
    while True:
        if os.getppid() != ppid:
            os._exit(3)
        time.sleep(0.5)


def init_local_worker(study: Study) -> None:
    """Initializer of a local worker process: ignore Ctrl-C (the coordinator handles it), exit with
    the coordinator, load the campaign and warm the compiled code up."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    threading.Thread(target=_watch_parent, args=(os.getppid(),), daemon=True, name="taem-parent-watch").start()
    global _WARM
    state = worker_state(study)
    warm_up(state.campaign, study.guidances)
    _WARM = True


def worker_ready(study: Study) -> int:
    """First task of every worker: load and warm up (if not done yet); returns the process id."""
    state = worker_state(study)
    global _WARM
    if not _WARM:
        warm_up(state.campaign, study.guidances)
        _WARM = True
    return os.getpid()


def _hang() -> None:
    """Injected hang: never returns (the executor's time limit has to stop it)."""
    while True:
        time.sleep(0.01)


def empty_row(case_id: int, guidance: str) -> dict[str, Any]:
    """A run-table row with no results yet (failed, NaN errors)."""
    row: dict[str, Any] = dict.fromkeys(run_columns(), math.nan)
    row.update(case_id=int(case_id), guidance=str(guidance), success=False, fail_reason="", approach="")
    return row


def _short(exc: BaseException, limit: int = 300) -> str:
    text = f"{type(exc).__name__}: {exc}"
    return text if len(text) <= limit else text[: limit - 3] + "..."


def fly_one(study: Study, case_id: int, guidance: str) -> FlightOutcome:
    """Fly one guidance on one dispersed case and evaluate it; never raises for a bad flight.

    Parameters
    ----------
    study : Study
    case_id : int
    guidance : str

    Returns
    -------
    FlightOutcome
        The row (``success``/``fail_reason``, terminal errors, path extremes, ``disp_*`` inputs,
        ``cpu_s``) and the trajectory sampled every ``study.trajectory_sample_s``.  An exception or
        a NaN result is a failed row with its reason.
    """
    from taemcli.campaigns.flight_case import build_case, evaluate, fly_case, trajectory_frame
    from taemcli.campaigns.sampling import check_effective, draw_case, effective_inputs
    from taemcli.core.vehicle import VP_RADIUS_M

    wall0 = time.perf_counter()
    cpu0 = time.thread_time()
    row = empty_row(case_id, guidance)
    trajectory = None
    try:
        state = worker_state(study)
        campaign = state.campaign
        faults = study.faults
        draw = draw_case(campaign.dispersions, study.root_seed, case_id, float(state.nominal.x0[3]))
        case = build_case(campaign, draw.dispersion)
        effective = effective_inputs(case, state.nominal)
        row.update(effective)
        check_effective(draw, effective)
        if faults.delay_s:
            time.sleep(faults.delay_s)
        if case_id in faults.raise_cases:
            raise InjectedFaultError(f"fault injected for case {case_id}")
        if case_id in faults.hang_cases:
            _hang()
        if case_id in faults.crash_cases:
            os._exit(70)
        if case_id in faults.nan_cases:
            case.x0[3] = math.nan
        result, _ = fly_case(campaign, guidance, case, seed=draw.noise_seed)
        ev = evaluate(result, case, campaign)
        for key in (*ERROR_COLUMNS, *PATH_COLUMNS, "hac_turn_deg"):
            row[key] = float(ev[key])
        row["approach"] = str(ev.get("approach", ""))
        row["success"] = bool(ev["success"])
        reasons = [ev["fail_reason"]] if ev["fail_reason"] else []
        if not all(math.isfinite(row[k]) for k in ERROR_COLUMNS):
            row["success"] = False
            if not any("non-finite" in r or "NaN" in r for r in reasons):
                reasons.append("non-finite (NaN) terminal errors")
        row["fail_reason"] = "; ".join(reasons)
        row["cycles"] = float(len(result.cycles))
        row["predictions_max"] = float(max((c.iterations for c in result.cycles), default=0))
        row["correction_cpu_max_s"] = float(max((c.cpu_s for c in result.cycles), default=0.0))
        row["low_energy_cycles"] = float(sum(c.stage in LOW_ENERGY_STAGES for c in result.cycles))
        if study.trajectory_sample_s > 0:
            trajectory = trajectory_frame(result, study.trajectory_sample_s, float(case.truth[0][VP_RADIUS_M]))
            trajectory.insert(0, "guidance", guidance)
            trajectory.insert(0, "case_id", np.int64(case_id))
    except Exception as exc:  # a bad case is a failed row, never a crashed campaign
        row["success"] = False
        row["fail_reason"] = f"exception: {_short(exc)}"
        trajectory = None
    row["cpu_s"] = time.thread_time() - cpu0
    row["wall_s"] = time.perf_counter() - wall0
    return FlightOutcome(row, trajectory)
