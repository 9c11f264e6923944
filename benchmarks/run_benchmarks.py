"""Run the speed benchmarks of ``taemcli`` and save the figures (see ``benchmarks/README.md``).

``taem bench`` measures the per-call and per-flight figures and a 200-case Monte Carlo; this runner
adds the campaign-scale measurements that take minutes: the parallel efficiency of 2 workers
against 1 and the wall time of a whole 1000-case ``taem montecarlo`` run (report included), and
optionally the profile of :mod:`benchmarks.profile_core`.

Usage::

    python benchmarks/run_benchmarks.py                   # taem bench figures + efficiency
    python benchmarks/run_benchmarks.py --campaign-1000   # + the 1000-case CLI campaign (~5 min)
    python benchmarks/run_benchmarks.py --quick           # smoke run
    python benchmarks/run_benchmarks.py --profile         # + profile_core

Results are written to ``benchmarks/results/bench-YYYYmmdd-HHMM.json`` (or ``--out``).
"""

from __future__ import annotations

import argparse
import datetime as dt
import json
import sys
from pathlib import Path
from typing import Any

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from taemcli.bench import (  # noqa: E402
    FIGURES,
    TARGETS,
    bench_cli_campaign,
    bench_parallel_efficiency,
    format_table,
    run_benchmarks,
)


def _log(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def main(argv: list[str] | None = None) -> int:
    """Run, print a table, write the JSON; exit 0 (the figures are reported, not judged)."""
    ap = argparse.ArgumentParser(description="taemcli speed benchmarks")
    ap.add_argument("--quick", action="store_true", help="Small counts (smoke run).")
    ap.add_argument("--only", action="append", choices=list(FIGURES), help="Only these taem bench figures.")
    ap.add_argument(
        "--efficiency-runs",
        type=int,
        default=200,
        help="Cases of the 1-vs-2-worker runs (0: skip); 200 = the mc_cases_per_s campaign.",
    )
    ap.add_argument("--campaign-1000", action="store_true", help="Also time a 1000-case taem montecarlo run.")
    ap.add_argument("--campaign-runs", type=int, default=1000, help="Cases of that CLI run.")
    ap.add_argument("--profile", action="store_true", help="Also run benchmarks/profile_core.py.")
    ap.add_argument("--out", type=Path, default=None, help="JSON output file.")
    ns = ap.parse_args(argv)

    result: dict[str, Any] = run_benchmarks(quick=ns.quick, only=tuple(ns.only) if ns.only else None, log=_log)
    extra: dict[str, Any] = {}
    if ns.efficiency_runs > 0:
        runs = min(ns.efficiency_runs, 6) if ns.quick else ns.efficiency_runs
        _log(f"parallel efficiency, {runs} cases, 1 then 2 workers ...")
        extra["parallel_efficiency"] = bench_parallel_efficiency(runs)
        _log(f"parallel_efficiency = {extra['parallel_efficiency']['value']:.3f}")
    if ns.campaign_1000:
        _log(f"taem montecarlo --runs {ns.campaign_runs} --workers 2 --guidance both ...")
        extra["mc_1000_wall_s"] = bench_cli_campaign(ns.campaign_runs)
        _log(f"mc_1000_wall_s = {extra['mc_1000_wall_s']['value']:.1f}")
    if ns.profile:
        from benchmarks.profile_core import main as profile_main

        prof = REPO / "benchmarks" / "results" / "profile-latest.json"
        profile_main(["--json", str(prof)])
        extra["profile"] = json.loads(prof.read_text())
    result["campaign_scale"] = extra
    print(format_table(result))
    for key, d in extra.items():
        if isinstance(d, dict) and "value" in d:
            t = TARGETS.get(key, {})
            print(f"{key:<22}{d['value']:>12.4g}  target {t.get('target', '')}")
    stamp = dt.datetime.now().strftime("%Y%m%d-%H%M")
    out = ns.out or REPO / "benchmarks" / "results" / f"bench-{stamp}{'-quick' if ns.quick else ''}.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(result, indent=2, default=float) + "\n")
    _log(f"wrote {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
