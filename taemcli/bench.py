"""Speed benchmarks of the compiled core, the flights and the campaigns (``taem bench``).

Every figure is a median over repeated runs after a warm-up (compiled code loaded, shuttle constants
derived), measured on this machine as it is: other processes may be running, so the machine's load
average is recorded with the figures, and in-process timings also give the CPU-time median
(``time.process_time``), which is less sensitive to other processes than the wall time.

Figures (``FIGURES``)
---------------------
predict_ms
    One full predicted trajectory, Table 1 start to h_ALI, guidance laws in the loop:
    ``cpcs_predictor.predict_range_to_ali`` with the flown plan (the guidance after its first
    ``on_cycle`` correction), no trajectory recording.
correction_ms
    One cascade correction at TAEM start from a fresh guidance state moved away from the solution:
    the state and parameters of a new ``CPCSGuidance`` (approach selected, bumpless integral
    initialised) with the qbar level raised by ``CORRECTION_DQBAR_PA`` and R_F by
    ``CORRECTION_DRF_M`` from the shipped first guesses; timed is the compiled
    ``cpcs_predictor.cpcs_correct`` call alone, on fresh copies every repeat.
nominal_s
    A whole closed-loop CPCS nominal flight, warm: ``fly_case(campaign, 'cpcs', build_case(campaign))``.
shuttle_nominal_s
    The same for the Shuttle guidance (its constants derived once per process and cached, as in
    a campaign's worker); ``None`` with a note when ``taemcli/guidance/shuttle.py`` is missing.
mc_cases_per_s
    Dispersed cases per second of a Monte Carlo campaign, both guidance laws on every case, 2 local
    workers: the wall time of a fresh coordinator process (``python -c``: imports, campaign load,
    warm-up, worker start-up, flights, final tables; no PDF report) divided into the case count.
jit_warm_s
    Wall time of a fresh process that imports the package, loads the nominal campaign and flies
    one CPCS nominal case, with numba's on-disk cache present.
coordinator_rss_mb
    Peak resident memory (``getrusage(RUSAGE_SELF).ru_maxrss``) of the coordinator of a campaign
    run with the cheap settings profile (``benchmarks/campaigns/montecarlo_cheap.yaml``): 5000
    cases, compared with 500 cases in ``details`` (quick mode: the Monte Carlo run above).
"""

from __future__ import annotations

import datetime as dt
import importlib.util
import json
import math
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import click
import numpy as np

REPO = Path(__file__).resolve().parents[1]
NOMINAL_CAMPAIGN = REPO / "campaigns" / "nominal.yaml"
MC_CAMPAIGN = REPO / "campaigns" / "montecarlo_small.yaml"
CHEAP_CAMPAIGN = REPO / "benchmarks" / "campaigns" / "montecarlo_cheap.yaml"
JSON_MARKER = "TAEM_BENCH_JSON "

CORRECTION_DQBAR_PA = 3000.0
"""Correction benchmark: qbar level above the shipped first guess, Pa."""
CORRECTION_DRF_M = 1500.0
"""Correction benchmark: R_F above the shipped first guess, m."""

FIGURES: tuple[str, ...] = (
    "predict_ms",
    "correction_ms",
    "nominal_s",
    "shuttle_nominal_s",
    "mc_cases_per_s",
    "jit_warm_s",
    "coordinator_rss_mb",
)
"""The figures ``taem bench`` reports, in order."""

TARGETS: dict[str, dict[str, Any]] = {
    "predict_ms": {"target": 2.0, "goal": 1.0, "better": "lower"},
    "correction_ms": {"target": 20.0, "goal": 10.0, "better": "lower"},
    "nominal_s": {"target": 0.3, "goal": 0.15, "better": "lower"},
    "mc_1000_wall_s": {"target": 300.0, "goal": 120.0, "better": "lower"},
    "parallel_efficiency": {"target": 0.85, "better": "higher"},
    "coordinator_rss_ratio_5000_500": {"target": 1.2, "better": "lower"},
}
"""Targets of the speed issue (this machine, 2 cores, medians)."""


@dataclass(frozen=True)
class BenchPlan:
    """Repetition counts of one benchmark session.

    Attributes
    ----------
    repeat_predict, number_predict : int
        Samples of ``predict_ms`` and calls per sample.
    repeat_correction : int
        Samples of ``correction_ms`` (one call each).
    repeat_flight : int
        Samples of ``nominal_s`` and ``shuttle_nominal_s``.
    mc_runs : int
        Cases of the ``mc_cases_per_s`` campaign (each flown by both laws).
    jit_repeat : int
        Fresh processes timed for ``jit_warm_s``.
    rss_runs : tuple of int
        Case counts of the ``coordinator_rss_mb`` campaigns (the first is the figure); empty: take
        the ``mc_cases_per_s`` run's coordinator.
    """

    repeat_predict: int = 15
    number_predict: int = 10
    repeat_correction: int = 15
    repeat_flight: int = 7
    mc_runs: int = 200
    jit_repeat: int = 3
    rss_runs: tuple[int, ...] = (5000, 500)

    @classmethod
    def quick(cls) -> BenchPlan:
        """Small counts for a smoke run (well under a minute with a warm cache)."""
        return cls(
            repeat_predict=3,
            number_predict=2,
            repeat_correction=3,
            repeat_flight=2,
            mc_runs=4,
            jit_repeat=1,
            rss_runs=(),
        )


# -- timing helpers -------------------------------------------------------------------------------
def load_average() -> list[float]:
    """The 1, 5 and 15 minute load averages (empty where the OS has none)."""
    try:
        return [round(v, 2) for v in os.getloadavg()]
    except OSError:
        return []


def median_time(fn: Callable[[], Any], repeat: int, number: int = 1, warmup: int = 1) -> dict[str, Any]:
    """Time ``fn``: ``warmup`` untimed calls, then ``repeat`` samples of ``number`` calls each.

    Parameters
    ----------
    fn : callable
        Called without arguments.
    repeat, number, warmup : int

    Returns
    -------
    dict
        ``median_s``, ``min_s``, ``max_s`` (wall per call), ``cpu_median_s`` (process CPU time per
        call), ``repeat``, ``number`` and the load average after the samples.
    """
    for _ in range(warmup):
        fn()
    walls: list[float] = []
    cpus: list[float] = []
    for _ in range(max(repeat, 1)):
        c0 = time.process_time()
        t0 = time.perf_counter()
        for _ in range(max(number, 1)):
            fn()
        walls.append((time.perf_counter() - t0) / number)
        cpus.append((time.process_time() - c0) / number)
    return {
        "median_s": statistics.median(walls),
        "min_s": min(walls),
        "max_s": max(walls),
        "cpu_median_s": statistics.median(cpus),
        "repeat": repeat,
        "number": number,
        "load_average": load_average(),
    }


def machine_info() -> dict[str, Any]:
    """Date, CPU count and model, Python and library versions, load average."""
    info: dict[str, Any] = {
        "date_utc": dt.datetime.now(dt.UTC).strftime("%Y-%m-%d %H:%M UTC"),
        "nproc": len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count(),
        "cpu_count": os.cpu_count(),
        "platform": platform.platform(),
        "python": platform.python_version(),
        "load_average": load_average(),
    }
    try:
        import numba

        info["numba"] = numba.__version__
    except ImportError:  # pragma: no cover - numba is a dependency
        pass
    info["numpy"] = np.__version__
    if shutil.which("git"):
        head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, cwd=REPO)
        dirty = subprocess.run(["git", "status", "--porcelain"], capture_output=True, text=True, cwd=REPO)
        if head.returncode == 0:
            info["git_head"] = head.stdout.strip()
            info["git_dirty_files"] = len([ln for ln in dirty.stdout.splitlines() if ln.strip()])
    autogroup = Path("/proc/sys/kernel/sched_autogroup_enabled")
    if autogroup.is_file():
        # 1: the scheduler shares the CPU between sessions, not processes: while another session is
        # busy, this session's workers together get about one core (parallel efficiency ~0.5)
        info["sched_autogroup_enabled"] = autogroup.read_text().strip() == "1"
    if shutil.which("lscpu"):
        out = subprocess.run(["lscpu"], capture_output=True, text=True, check=False).stdout.splitlines()
        info["lscpu"] = [" ".join(line.split()) for line in out[:10]]
        model = [line.split(":", 1)[1].strip() for line in out if line.startswith("Model name")]
        if model:
            info["cpu_model"] = model[0]
    return info


def _guidance_available(name: str) -> bool:
    return importlib.util.find_spec(f"taemcli.guidance.{name}") is not None


# -- in-process figures ---------------------------------------------------------------------------
def _fresh_cpcs(campaign: Any) -> tuple[Any, Any, Any, np.ndarray]:
    """A new CPCS guidance on the nominal case: (guidance, case, onboard, initial actuators)."""
    from taemcli.campaigns.flight_case import build_case
    from taemcli.guidance.registry import build_guidance
    from taemcli.model.convert import vehicle_arrays

    case = build_case(campaign)
    onboard = vehicle_arrays(campaign)
    g = build_guidance("cpcs", campaign, onboard, case.rwy, case.ali, case.x0.copy())
    act = g.initial_actuators()
    return g, case, onboard, act


def bench_predict(campaign: Any, plan: BenchPlan) -> dict[str, Any]:
    """``predict_ms``: one predicted trajectory from the Table 1 start with the flown plan.

    Returns
    -------
    dict
        ``value`` (ms, wall median) and the timing details, the step count and the prediction.
    """
    from taemcli.core import cpcs_predictor as P

    g, case, onboard, act = _fresh_cpcs(campaign)
    g.on_cycle(0.0, case.x0.copy(), act)  # the plan the flight flies
    x0 = case.x0.copy()
    empty = np.empty((0, P.N_PRED_COLS))
    gs, gp, rwy, cfg = g.gs.copy(), g.gp.copy(), case.rwy, g.cfg

    def call() -> None:
        P.predict_range_to_ali(x0, act, gs, gp, onboard, rwy, cfg, empty)

    timing = median_time(call, plan.repeat_predict, plan.number_predict, warmup=2)
    traj = np.empty((20000, P.N_PRED_COLS))
    miss, s_pred, t_pred, rows = P.predict_range_to_ali(x0, act, gs, gp, onboard, rwy, cfg, traj)
    steps = max(rows - 1, 1)

    def call_rows() -> None:
        P.predict_range_to_ali(x0, act, gs, gp, onboard, rwy, cfg, traj)

    with_rows = median_time(call_rows, plan.repeat_predict, plan.number_predict, warmup=1)
    return {
        "value": timing["median_s"] * 1e3,
        "cpu_ms": timing["cpu_median_s"] * 1e3,
        "min_ms": timing["min_s"] * 1e3,
        "with_rows_ms": with_rows["median_s"] * 1e3,
        "steps": steps,
        "us_per_step": timing["median_s"] * 1e6 / steps,
        "predictor_step_s": float(cfg[P.CFG_DT_PRED]),
        "t_pred_s": t_pred,
        "s_pred_m": s_pred,
        "miss_m": miss,
        "timing": timing,
    }


def bench_correction(campaign: Any, plan: BenchPlan) -> dict[str, Any]:
    """``correction_ms``: a full cascade correction at TAEM start from a perturbed fresh state.

    Returns
    -------
    dict
        ``value`` (ms, wall median of ``cpcs_correct``), predictions per correction, the stage, the
        final miss, and the on_cycle time from the shipped first guesses for comparison.
    """
    from taemcli.core import cpcs_laws as L
    from taemcli.core import cpcs_predictor as P

    g, case, onboard, act = _fresh_cpcs(campaign)
    x0 = case.x0.copy()
    gs0 = g.gs.copy()
    gp0 = g.gp.copy()
    gp0[L.CP_QLEVEL] = float(g.settings.qbar_level_pa) + CORRECTION_DQBAR_PA
    gp0[L.CP_RF] = float(g.settings.hac_final_radius_m) + CORRECTION_DRF_M
    last: dict[str, Any] = {}

    def call() -> None:
        gs = gs0.copy()
        gp = gp0.copy()
        stage, n, miss, value = P.cpcs_correct(x0, act, gs, gp, onboard, case.rwy, g.cfg)
        last.update(stage=int(stage), predictions=int(n), miss_m=float(miss), qbar_level_pa=float(gp[L.CP_QLEVEL]))
        last["hac_final_radius_m"] = float(gp[L.CP_RF])

    timing = median_time(call, plan.repeat_correction, 1, warmup=1)
    first_guess: dict[str, Any] = {}

    def on_cycle_first_guess() -> None:
        g2, case2, _, act2 = _fresh_cpcs(campaign)
        t0 = time.perf_counter()
        rec = g2.on_cycle(0.0, case2.x0.copy(), act2)
        first_guess.setdefault("wall_s", []).append(time.perf_counter() - t0)
        first_guess.update(predictions=rec.iterations, cpu_s=rec.cpu_s, miss_m=rec.range_error_m)

    for _ in range(max(plan.repeat_correction // 3, 1)):
        on_cycle_first_guess()
    walls = first_guess.pop("wall_s")
    predictions = int(last.get("predictions", 1))
    return {
        "value": timing["median_s"] * 1e3,
        "cpu_ms": timing["cpu_median_s"] * 1e3,
        "min_ms": timing["min_s"] * 1e3,
        "ms_per_prediction": timing["median_s"] * 1e3 / max(predictions, 1),
        "perturbation": {"dqbar_level_pa": CORRECTION_DQBAR_PA, "dhac_final_radius_m": CORRECTION_DRF_M},
        "result": last,
        "on_cycle_from_shipped_first_guess": {
            "median_ms": statistics.median(walls) * 1e3,
            "predictions": first_guess.get("predictions"),
            "corrector_cpu_ms": 1e3 * float(first_guess.get("cpu_s", math.nan)),
            "miss_m": first_guess.get("miss_m"),
            "note": "CPCSGuidance.on_cycle at t=0 from the shipped first guesses: terminal speedbrake "
            "bisection, cpcs_correct, and the extra logged prediction of the first cycle",
        },
        "timing": timing,
    }


def bench_flight(campaign: Any, guidance: str, plan: BenchPlan) -> dict[str, Any]:
    """``nominal_s`` / ``shuttle_nominal_s``: one whole warm closed-loop nominal flight.

    Returns
    -------
    dict
        ``value`` (s, wall median of ``fly_case``), flight time, cycles and predictions.
    """
    from taemcli.campaigns.flight_case import build_case, fly_case

    out: dict[str, Any] = {}

    def call() -> None:
        result, _ = fly_case(campaign, guidance, build_case(campaign))
        out.update(status=result.status_text, t_final_s=result.t_final_s, cycles=len(result.cycles))
        out["predictions"] = int(sum(c.iterations for c in result.cycles))
        out["corrector_cpu_s"] = float(sum(c.cpu_s for c in result.cycles))

    timing = median_time(call, plan.repeat_flight, 1, warmup=1)
    return {"value": timing["median_s"], "cpu_s": timing["cpu_median_s"], **out, "timing": timing}


# -- subprocess figures ---------------------------------------------------------------------------
def _child_env(extra: dict[str, str] | None = None) -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(REPO), *filter(None, [env.get("PYTHONPATH")])])
    env.update(extra or {})
    return env


def _parse_child(stdout: str) -> dict[str, Any]:
    for line in reversed(stdout.splitlines()):
        if line.startswith(JSON_MARKER):
            data: dict[str, Any] = json.loads(line[len(JSON_MARKER) :])
            return data
    raise RuntimeError(f"benchmark child printed no result; its output ended with:\n{stdout[-2000:]}")


def run_process(argv: list[str], env: dict[str, str] | None = None, poll_s: float = 0.2) -> dict[str, Any]:
    """Run a fresh process, time it and poll its memory (and its children's) from outside.

    Returns
    -------
    dict
        ``wall_s`` (the whole process, interpreter start-up included), ``returncode``, ``stdout``,
        ``stderr``, ``poll_rss_mb`` (the process's peak RSS seen by polling) and
        ``poll_workers_rss_mb`` (the largest RSS seen of any of its children: the workers).
    """
    import psutil  # type: ignore[import-untyped]  # a dependency of dask.distributed

    t0 = time.perf_counter()
    proc = subprocess.Popen(
        argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=REPO, env=_child_env(env)
    )
    peak = 0.0
    peak_worker = 0.0
    try:
        ps = psutil.Process(proc.pid)
        while proc.poll() is None:
            try:
                peak = max(peak, ps.memory_info().rss / 2**20)
                for child in ps.children(recursive=True):
                    peak_worker = max(peak_worker, child.memory_info().rss / 2**20)
            except psutil.Error:
                pass
            time.sleep(poll_s)
    except psutil.Error:
        pass
    stdout, stderr = proc.communicate()
    return {
        "wall_s": time.perf_counter() - t0,
        "returncode": proc.returncode,
        "stdout": stdout,
        "stderr": stderr,
        "poll_rss_mb": peak,
        "poll_workers_rss_mb": peak_worker,
    }


def run_child(code: str, env: dict[str, str] | None = None) -> dict[str, Any]:
    """Run ``python -c code`` in a fresh process (see :func:`run_process`) and return its report.

    The child prints one line ``JSON_MARKER + json``; it is returned with ``wall_s``,
    ``poll_rss_mb`` and ``poll_workers_rss_mb`` added.

    Raises
    ------
    RuntimeError
        The child failed or printed no result.
    """
    run = run_process([sys.executable, "-c", code], env)
    if run["returncode"] != 0:
        raise RuntimeError(f"benchmark child failed (exit {run['returncode']}):\n{run['stderr'][-3000:]}")
    data = _parse_child(run["stdout"])
    data.update(wall_s=run["wall_s"], poll_rss_mb=run["poll_rss_mb"], poll_workers_rss_mb=run["poll_workers_rss_mb"])
    return data


def child_fly_nominal(campaign_path: str) -> None:
    """Body of the ``jit_warm_s`` child: import, load the campaign, fly one CPCS nominal case."""
    import resource

    t0 = time.perf_counter()
    from taemcli.campaigns.flight_case import build_case, fly_case
    from taemcli.model import load_campaign

    t1 = time.perf_counter()
    campaign = load_campaign(campaign_path)
    t2 = time.perf_counter()
    result, _ = fly_case(campaign, "cpcs", build_case(campaign))
    t3 = time.perf_counter()
    data = {
        "import_s": t1 - t0,
        "load_campaign_s": t2 - t1,
        "flight_s": t3 - t2,
        "status": result.status_text,
        "maxrss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
    }
    print(JSON_MARKER + json.dumps(data), flush=True)


def bench_jit_warm(plan: BenchPlan, cold: bool = False) -> dict[str, Any]:
    """``jit_warm_s``: wall time of a fresh process that imports and flies one nominal case.

    The compile cache is present (written first by :func:`~taemcli.warmup.warm_up_compiled_core` if
    it was not).  With ``cold`` the child gets an empty ``NUMBA_CACHE_DIR`` instead, so that
    everything compiles (the project's own cache is left alone); one sample.

    Returns
    -------
    dict
        ``value`` (s, median wall of the whole child process) and the median sample's breakdown:
        interpreter-side imports, campaign load, the flight (cache loading included).
    """
    from taemcli.warmup import warm_up_compiled_core

    warm_up_compiled_core()
    code = f"from taemcli.bench import child_fly_nominal; child_fly_nominal({str(NOMINAL_CAMPAIGN)!r})"
    runs: list[dict[str, Any]] = []
    for _ in range(1 if cold else max(plan.jit_repeat, 1)):
        if cold:
            with tempfile.TemporaryDirectory(prefix="taem-numba-cold-") as tmp:
                runs.append(run_child(code, env={"NUMBA_CACHE_DIR": tmp}))
        else:
            runs.append(run_child(code))
    runs.sort(key=lambda r: float(r["wall_s"]))
    pick = runs[len(runs) // 2]
    return {
        "value": statistics.median(float(r["wall_s"]) for r in runs),
        "samples_s": [r["wall_s"] for r in runs],
        "import_s": pick["import_s"],
        "load_campaign_s": pick["load_campaign_s"],
        "flight_s": pick["flight_s"],
        "child_maxrss_mb": pick["maxrss_mb"],
        "numba_cache": "empty NUMBA_CACHE_DIR (cold)" if cold else "project cache (warm)",
        "load_average": load_average(),
    }


def child_montecarlo(spec_json: str) -> None:
    """Body of a Monte Carlo child (the coordinator process).

    ``spec`` keys: ``campaign``, ``out``, ``runs``, ``guidances``, ``workers``,
    ``trajectory_sample_s``, ``engine`` (``montecarlo``: the project's engine; ``pool``: the
    minimal ``ProcessPoolExecutor`` over ``fly_case`` of :func:`pool_montecarlo`).  Prints the
    timings and the coordinator's peak RSS (``getrusage(RUSAGE_SELF)``: this process only).
    """
    import resource

    spec = json.loads(spec_json)
    t0 = time.perf_counter()
    data: dict[str, Any] = {"engine": spec["engine"]}
    if spec["engine"] == "montecarlo":
        from taemcli.campaigns.montecarlo import MonteCarloOptions, run_montecarlo
        from taemcli.model import load_campaign

        t1 = time.perf_counter()
        campaign = load_campaign(spec["campaign"])
        options = MonteCarloOptions(
            runs=int(spec["runs"]),
            guidances=tuple(spec["guidances"]),
            workers=int(spec["workers"]),
            trajectory_sample_s=float(spec["trajectory_sample_s"]),
            progress=False,
            report=False,
        )
        result = run_montecarlo(campaign, Path(spec["out"]), options)
        session = result.manifest.get("sessions", [{}])[-1]
        data.update(
            import_s=t1 - t0,
            run_s=result.wall_s,
            flown=int(result.flown),
            coordinator_warm_up_s=session.get("warm_up_s"),
            executor=session.get("executor"),
        )
        runs_csv = Path(spec["out"]) / "runs.csv"
        if runs_csv.is_file():
            import pandas as pd

            table = pd.read_csv(runs_csv, usecols=["guidance", "cpu_s", "wall_s", "success"])
            data["flight_wall_sum_s"] = float(table["wall_s"].sum())
            data["flight_cpu_sum_s"] = float(table["cpu_s"].sum())
            data["flight_wall_median_s"] = {
                g: float(v) for g, v in table.groupby("guidance")["wall_s"].median().items()
            }
            data["success_rate"] = {g: float(v) for g, v in table.groupby("guidance")["success"].mean().items()}
    else:
        data.update(pool_montecarlo(spec["campaign"], int(spec["runs"]), list(spec["guidances"]), int(spec["workers"])))
        data["import_s"] = 0.0
    usage = resource.getrusage(resource.RUSAGE_SELF)
    data["coordinator_maxrss_mb"] = usage.ru_maxrss / 1024.0
    data["coordinator_cpu_s"] = usage.ru_utime + usage.ru_stime
    data["child_total_s"] = time.perf_counter() - t0
    print(JSON_MARKER + json.dumps(data), flush=True)


_POOL_CAMPAIGN: Any = None


def _pool_init(campaign_path: str) -> None:
    global _POOL_CAMPAIGN
    from taemcli.model import load_campaign
    from taemcli.warmup import warm_up_compiled_core

    _POOL_CAMPAIGN = load_campaign(campaign_path)
    warm_up_compiled_core(_POOL_CAMPAIGN)


def _pool_fly(case_id: int, guidance: str) -> tuple[int, str, bool, float]:
    from taemcli.campaigns.flight_case import CaseDispersion, build_case, fly_case

    campaign = _POOL_CAMPAIGN
    t0 = time.perf_counter()
    rng = np.random.default_rng(np.random.SeedSequence(20260401, spawn_key=(case_id,)))
    u = rng.standard_normal(9) / 3.0  # the Table 2 three-sigma values
    d = CaseDispersion(
        dlon_deg=0.1 * u[0],
        dlat_deg=0.1 * u[1],
        dspeed_mps=30.0 * u[2],
        dgamma_deg=3.0 * u[3],
        dpsi_deg=15.0 * u[4],
        cl_factor=1.0 + 0.15 * u[5],
        cd_factor=1.0 + 0.15 * u[6],
        mass_factor=1.0 + 0.05 * u[7],
        density_factor=1.0 + 0.10 * u[8],
    )
    result, _ = fly_case(campaign, guidance, build_case(campaign, d))
    return case_id, guidance, bool(result.reached_ali), time.perf_counter() - t0


def pool_montecarlo(campaign_path: str, runs: int, guidances: list[str], workers: int) -> dict[str, Any]:
    """Minimal Monte Carlo: ``ProcessPoolExecutor`` (spawn) over ``fly_case`` on dispersed cases.

    A cross-check of the engine's overhead (and the fallback when the engine is missing): Table 2
    style Gaussian draws of its own, no result store, no evaluation.

    Returns
    -------
    dict
        ``run_s`` (pool start to last flight), ``flown``, ``flight_wall_sum_s``.
    """
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    from taemcli.warmup import warm_up_compiled_core

    t0 = time.perf_counter()
    warm = warm_up_compiled_core()
    ctx = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(workers, mp_context=ctx, initializer=_pool_init, initargs=(campaign_path,)) as pool:
        keys = [(c, g) for c in range(runs) for g in guidances]
        out = list(pool.map(_pool_fly, [k[0] for k in keys], [k[1] for k in keys], chunksize=1))
    return {
        "run_s": time.perf_counter() - t0,
        "coordinator_warm_up_s": warm,
        "flown": len(out),
        "flight_wall_sum_s": float(sum(o[3] for o in out)),
        "reached_ali_rate": float(np.mean([o[2] for o in out])) if out else math.nan,
    }


def montecarlo_engine_available() -> bool:
    """True when the project's Monte Carlo engine (``taemcli.campaigns.montecarlo``) is importable."""
    try:
        from taemcli.campaigns.montecarlo import MonteCarloOptions, run_montecarlo  # noqa: F401
    except ImportError:
        return False
    return True


def run_montecarlo_child(
    campaign: Path,
    runs: int,
    guidances: list[str],
    workers: int,
    trajectory_sample_s: float = 5.0,
    engine: str | None = None,
) -> dict[str, Any]:
    """Run one Monte Carlo campaign in a fresh coordinator process and measure it.

    Parameters
    ----------
    campaign : Path
        Campaign file with a ``dispersions`` section.
    runs : int
        Cases (each flown by every guidance of ``guidances``).
    guidances : list of str
    workers : int
    trajectory_sample_s : float
    engine : str, optional
        ``montecarlo`` or ``pool``; by default the engine when it is importable, else the pool.

    Returns
    -------
    dict
        The child's report (see :func:`child_montecarlo`) plus ``wall_s`` of the whole process and
        ``cases_per_s`` / ``flights_per_s`` on that wall time.
    """
    engine = engine or ("montecarlo" if montecarlo_engine_available() else "pool")
    with tempfile.TemporaryDirectory(prefix="taem-bench-mc-") as tmp:
        spec = {
            "campaign": str(campaign),
            "out": str(Path(tmp) / "mc"),
            "runs": runs,
            "guidances": guidances,
            "workers": workers,
            "trajectory_sample_s": trajectory_sample_s,
            "engine": engine,
        }
        code = f"from taemcli.bench import child_montecarlo; child_montecarlo({json.dumps(spec)!r})"
        load_before = load_average()
        data = run_child(code)
    data.update(
        runs=runs,
        guidances=guidances,
        workers=workers,
        cases_per_s=runs / data["wall_s"],
        flights_per_s=runs * len(guidances) / data["wall_s"],
        load_average_before=load_before,
        load_average_after=load_average(),
    )
    return data


def bench_montecarlo(plan: BenchPlan, workers: int = 2) -> dict[str, Any]:
    """``mc_cases_per_s``: ``plan.mc_runs`` dispersed cases, both laws, ``workers`` workers."""
    guidances = ["cpcs", "shuttle"] if _guidance_available("shuttle") else ["cpcs"]
    data = run_montecarlo_child(MC_CAMPAIGN, plan.mc_runs, guidances, workers)
    return {"value": data["cases_per_s"], **data}


def bench_coordinator_rss(plan: BenchPlan) -> dict[str, Any]:
    """``coordinator_rss_mb``: peak coordinator RSS of cheap-profile campaigns of ``plan.rss_runs``."""
    runs: dict[str, Any] = {}
    for n in plan.rss_runs:
        runs[str(n)] = run_montecarlo_child(CHEAP_CAMPAIGN, n, ["cpcs"], 2)
    first = runs[str(plan.rss_runs[0])]
    out: dict[str, Any] = {"value": first["coordinator_maxrss_mb"], "runs": runs}
    if len(plan.rss_runs) > 1:
        base = runs[str(plan.rss_runs[-1])]["coordinator_maxrss_mb"]
        out["ratio"] = first["coordinator_maxrss_mb"] / base
        out["compared"] = f"{plan.rss_runs[0]} cases against {plan.rss_runs[-1]} cases"
    return out


def bench_parallel_efficiency(runs: int) -> dict[str, Any]:
    """Throughput of 2 workers against 1 on the same ``runs`` cases, both laws.

    Returns
    -------
    dict
        ``value``: ``wall(1 worker) / (2 * wall(2 workers))`` on the whole coordinator process;
        ``flight_phase``: the same after subtracting each coordinator's own start-up (imports and
        warm-up, which do not parallelise); both runs' reports.
    """
    guidances = ["cpcs", "shuttle"] if _guidance_available("shuttle") else ["cpcs"]
    one = run_montecarlo_child(MC_CAMPAIGN, runs, guidances, 1)
    two = run_montecarlo_child(MC_CAMPAIGN, runs, guidances, 2)

    def startup(d: dict[str, Any]) -> float:
        return float(d.get("import_s") or 0.0) + float(d.get("coordinator_warm_up_s") or 0.0)

    flight_phase = (one["wall_s"] - startup(one)) / (2.0 * (two["wall_s"] - startup(two)))
    cpu_share = {
        name: float(d.get("flight_cpu_sum_s", math.nan)) / float(d.get("flight_wall_sum_s", math.nan))
        for name, d in (("one_worker", one), ("two_workers", two))
    }
    return {
        "value": one["wall_s"] / (2.0 * two["wall_s"]),
        "flight_phase": flight_phase,
        # load-independent view: CPU work per flight with 1 worker over that with 2 (1.0: no
        # parallel overhead), and the CPU share each flight got (below 1: other processes ran)
        "cpu_work_ratio": float(one.get("flight_cpu_sum_s", math.nan)) / float(two.get("flight_cpu_sum_s", math.nan)),
        "flight_cpu_share": cpu_share,
        "runs": runs,
        "one_worker": one,
        "two_workers": two,
    }


def bench_cli_campaign(runs: int, workers: int = 2) -> dict[str, Any]:
    """Wall time of ``taem montecarlo --runs RUNS --workers WORKERS --guidance both`` (report included).

    Returns
    -------
    dict
        ``value`` (s, the whole CLI process: start-up, warm-up, flights, tables and report.pdf),
        the session record of the manifest and the polled memory.
    """
    taem = shutil.which("taem") or str(Path(sys.executable).with_name("taem"))
    with tempfile.TemporaryDirectory(prefix="taem-bench-cli-") as tmp:
        out = Path(tmp) / "mc"
        argv = [taem, "montecarlo", str(REPO / "campaigns" / "montecarlo.yaml"), "--runs", str(runs)]
        argv += ["--workers", str(workers), "--guidance", "both", "--out", str(out), "--no-progress"]
        load_before = load_average()
        run = run_process(argv)
        if run["returncode"] != 0:
            raise RuntimeError(f"taem montecarlo failed (exit {run['returncode']}):\n{run['stderr'][-3000:]}")
        manifest = json.loads((out / "manifest.json").read_text())
    return {
        "value": run["wall_s"],
        "runs": runs,
        "workers": workers,
        "cases_per_s": runs / run["wall_s"],
        "session": manifest.get("sessions", [{}])[-1],
        "poll_rss_mb": run["poll_rss_mb"],
        "poll_workers_rss_mb": run["poll_workers_rss_mb"],
        "stdout_tail": run["stdout"][-1500:],
        "load_average_before": load_before,
        "load_average_after": load_average(),
    }


# -- the session --------------------------------------------------------------------------------
def run_benchmarks(
    quick: bool = False,
    only: tuple[str, ...] | None = None,
    log: Callable[[str], None] | None = None,
    plan: BenchPlan | None = None,
) -> dict[str, Any]:
    """Measure the figures of :data:`FIGURES` (or those in ``only``).

    Parameters
    ----------
    quick : bool
        Small counts (:meth:`BenchPlan.quick`) for a smoke run.
    only : tuple of str, optional
        Figures to measure; the others are reported as ``None``.
    log : callable, optional
        Progress messages (e.g. ``click.echo`` to stderr).
    plan : BenchPlan, optional
        Overrides the counts.

    Returns
    -------
    dict
        One key per figure (number or ``None``), plus ``details`` (per figure), ``targets``,
        ``machine``, ``notes`` and ``quick``.
    """
    from taemcli.model import load_campaign
    from taemcli.warmup import warm_up_compiled_core

    plan = plan or (BenchPlan.quick() if quick else BenchPlan())
    wanted = set(only or FIGURES)
    say = log or (lambda _msg: None)
    out: dict[str, Any] = dict.fromkeys(FIGURES)
    details: dict[str, Any] = {}
    notes: list[str] = []
    machine = machine_info()
    say(f"machine: {machine.get('nproc')} cpus, load average {machine.get('load_average')}")
    t0 = time.perf_counter()
    warm = warm_up_compiled_core()
    details["warm_up_compiled_core_s"] = warm
    say(f"warm-up {warm:.2f} s")
    campaign = load_campaign(NOMINAL_CAMPAIGN)

    def measure(key: str, fn: Callable[[], dict[str, Any]]) -> None:
        if key not in wanted:
            return
        say(f"{key} ...")
        d = fn()
        out[key] = d.pop("value")
        details[key] = d
        say(f"{key} = {out[key]:.4g}")

    measure("predict_ms", lambda: bench_predict(campaign, plan))
    measure("correction_ms", lambda: bench_correction(campaign, plan))
    measure("nominal_s", lambda: bench_flight(campaign, "cpcs", plan))
    if "shuttle_nominal_s" in wanted:
        if _guidance_available("shuttle"):
            measure("shuttle_nominal_s", lambda: bench_flight(campaign, "shuttle", plan))
        else:
            notes.append("shuttle_nominal_s: taemcli/guidance/shuttle.py does not exist yet; reported as null")
    measure("jit_warm_s", lambda: bench_jit_warm(plan))
    if "mc_cases_per_s" in wanted:
        measure("mc_cases_per_s", lambda: bench_montecarlo(plan))
        if details["mc_cases_per_s"].get("engine") != "montecarlo":
            notes.append("mc_cases_per_s: the Monte Carlo engine is not importable; measured with the minimal pool")
    if "coordinator_rss_mb" in wanted:
        if plan.rss_runs:
            measure("coordinator_rss_mb", lambda: bench_coordinator_rss(plan))
        elif "mc_cases_per_s" in details:
            out["coordinator_rss_mb"] = details["mc_cases_per_s"]["coordinator_maxrss_mb"]
            details["coordinator_rss_mb"] = {"from": "the mc_cases_per_s campaign (quick mode)"}
        else:
            measure("coordinator_rss_mb", lambda: bench_coordinator_rss(BenchPlan(rss_runs=(plan.mc_runs,))))
    machine["load_average_end"] = load_average()
    return {
        **out,
        "details": details,
        "targets": TARGETS,
        "machine": machine,
        "notes": notes,
        "quick": quick,
        "elapsed_s": time.perf_counter() - t0,
    }


def format_table(result: dict[str, Any]) -> str:
    """The figures as a small text table with their targets."""
    lines = [f"{'figure':<22}{'value':>12}  target"]
    for key in FIGURES:
        v = result.get(key)
        t = TARGETS.get(key)
        target = f"<= {t['target']:g} (goal {t['goal']:g})" if t and "goal" in t else ""
        lines.append(f"{key:<22}{'null' if v is None else f'{v:.4g}':>12}  {target}")
    rss = result.get("details", {}).get("coordinator_rss_mb", {})
    if "ratio" in rss:
        lines.append(f"{'rss 5000/500 ratio':<22}{rss['ratio']:>12.3f}  <= 1.2")
    m = result.get("machine", {})
    lines.append(f"machine: {m.get('nproc')} cpus ({m.get('cpu_model', '?')}), load {m.get('load_average')}")
    lines.extend(f"note: {n}" for n in result.get("notes", []))
    return "\n".join(lines)


@click.command("bench")
@click.option("--json", "as_json", is_flag=True, help="Print the figures and their details as JSON.")
@click.option("--quick", is_flag=True, help="Small repetition counts and a 4-case Monte Carlo (smoke run).")
@click.option(
    "--only",
    multiple=True,
    type=click.Choice(list(FIGURES)),
    help="Measure only this figure (repeatable); the others are null.",
)
def bench(as_json: bool, quick: bool, only: tuple[str, ...]) -> None:
    """Speed benchmarks: predictor, cascade corrector, nominal flights, Monte Carlo throughput,
    start-up with a warm compile cache and coordinator memory (medians after a warm-up)."""
    result = run_benchmarks(quick=quick, only=only or None, log=lambda m: click.echo(m, err=True))
    if as_json:
        click.echo(json.dumps(result, indent=2, default=float))
    else:
        click.echo(format_table(result))
