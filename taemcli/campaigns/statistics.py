"""Aggregate statistics of a Monte Carlo run table (``summary.csv``).

One row per guidance: run and success counts, the success rate with its Wilson score 95 %
interval, and for every terminal error (dx, dy, dV, dgamma, dpsi, dE) the mean, standard
deviation, mean of the absolute value, 95th percentile and maximum of the absolute value, over two
populations named by the column prefix:

- ``all_``: every run that produced terminal errors (a run that raised or timed out has none;
  ``all_n`` counts the runs used) -- the population of the paper's Table 3;
- ``success_``: the successful runs only.

``mean_abs_dx_m``, ``mean_abs_dy_m``, ``p95_abs_dx_m`` and ``p95_abs_dy_m`` without a prefix repeat
the ``all_`` values (the paper's Table 3 figures).  ``low_energy_cases`` counts the runs in which
the CPCS low-energy stages acted (NaN for a guidance without a corrector).
"""

from __future__ import annotations

import math
import re

import numpy as np
import pandas as pd

Z95 = 1.959963984540054
"""Two-sided 95 % standard normal quantile."""

METRICS: tuple[str, ...] = ("dx_m", "dy_m", "dV_mps", "dgamma_deg", "dpsi_deg", "dE_m")
"""Terminal errors summarised, in column order."""

POPULATIONS: tuple[str, ...] = ("all", "success")


def wilson_interval(successes: int, n: int, z: float = Z95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion.

    Parameters
    ----------
    successes : int
    n : int
        Trials (0 gives ``(nan, nan)``).
    z : float
        Normal quantile (1.96 for 95 %).

    Returns
    -------
    lo, hi : float
        Bounds in [0, 1].

    Examples
    --------
    >>> lo, hi = wilson_interval(992, 1000)
    >>> round(lo, 4), round(hi, 4)
    (0.9843, 0.9959)
    """
    if n <= 0:
        return math.nan, math.nan
    p = successes / n
    den = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / den
    half = z * math.sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n)) / den
    return max(0.0, centre - half), min(1.0, centre + half)


def _stats(values: np.ndarray, prefix: str, metric: str) -> dict[str, float]:
    v = values[np.isfinite(values)]
    a = np.abs(v)
    if v.size == 0:
        nan = math.nan
        return {
            f"{prefix}_mean_{metric}": nan,
            f"{prefix}_std_{metric}": nan,
            f"{prefix}_mean_abs_{metric}": nan,
            f"{prefix}_p95_abs_{metric}": nan,
            f"{prefix}_max_abs_{metric}": nan,
        }
    return {
        f"{prefix}_mean_{metric}": float(v.mean()),
        f"{prefix}_std_{metric}": float(v.std(ddof=1)) if v.size > 1 else math.nan,
        f"{prefix}_mean_abs_{metric}": float(a.mean()),
        f"{prefix}_p95_abs_{metric}": float(np.percentile(a, 95.0)),
        f"{prefix}_max_abs_{metric}": float(a.max()),
    }


def summarize(runs: pd.DataFrame, guidances: list[str] | None = None) -> pd.DataFrame:
    """The ``summary.csv`` table of a run table.

    Parameters
    ----------
    runs : DataFrame
        The run table (``guidance``, ``success`` and the :data:`METRICS` columns at least).
    guidances : list of str, optional
        Row order; by default the order of first appearance.

    Returns
    -------
    DataFrame
        One row per guidance (see the module docstring for the columns).
    """
    order = guidances or list(dict.fromkeys(runs["guidance"]))
    rows = []
    for g in order:
        sub = runs[runs["guidance"] == g]
        n = int(len(sub))
        ok = sub["success"].astype(bool).to_numpy()
        k = int(ok.sum())
        lo, hi = wilson_interval(k, n)
        finite = np.isfinite(sub["dx_m"].to_numpy(dtype=float))
        row: dict[str, float | int | str] = {
            "guidance": g,
            "runs": n,
            "successes": k,
            "failures": n - k,
            "success_rate": k / n if n else math.nan,
            "success_rate_lo": lo,
            "success_rate_hi": hi,
            "all_n": int(finite.sum()),
            "success_n": k,
        }
        for metric in METRICS:
            values = sub[metric].to_numpy(dtype=float)
            row.update(_stats(values, "all", metric))
            row.update(_stats(values[ok], "success", metric))
        for metric in ("dx_m", "dy_m"):
            row[f"mean_abs_{metric}"] = row[f"all_mean_abs_{metric}"]
            row[f"p95_abs_{metric}"] = row[f"all_p95_abs_{metric}"]
        # cases in which the CPCS low-energy stages acted (NaN for a guidance without a corrector)
        has_corrector = "cycles" in sub and float(np.nansum(sub["cycles"].to_numpy(dtype=float))) > 0.0
        if has_corrector and "low_energy_cycles" in sub:
            row["low_energy_cases"] = int((sub["low_energy_cycles"].to_numpy(dtype=float) > 0).sum())
        else:
            row["low_energy_cases"] = math.nan
        cpu = sub["cpu_s"].to_numpy(dtype=float) if "cpu_s" in sub else np.array([])
        row["cpu_s_mean"] = float(np.nanmean(cpu)) if cpu.size and np.isfinite(cpu).any() else math.nan
        row["cpu_s_total"] = float(np.nansum(cpu)) if cpu.size else math.nan
        rows.append(row)
    front = ["guidance", "runs", "successes", "failures", "success_rate", "success_rate_lo", "success_rate_hi"]
    table3 = ["mean_abs_dx_m", "mean_abs_dy_m", "p95_abs_dx_m", "p95_abs_dy_m"]
    frame = pd.DataFrame(rows)
    if frame.empty:
        return pd.DataFrame(columns=front + table3)
    rest = [c for c in frame.columns if c not in front + table3]
    return frame[front + table3 + rest]


_LIMIT_RE = re.compile(r"^(.*?)\s(-?[\d.]+(?:e[-+]?\d+)?|nan|inf)\s(m/s|m|deg|Pa|g)\s([<>])\s(\S+)$")


def reason_category(reason: str) -> str:
    """A failure reason without its run-specific numbers: ``|dx| 612.3 m > 500`` -> ``|dx| > 500 m``,
    ``exception: ValueError: ...`` -> ``exception: ValueError``."""
    reason = reason.strip()
    m = _LIMIT_RE.match(reason)
    if m:
        return f"{m.group(1)} {m.group(4)} {m.group(5)} {m.group(3)}"
    if reason.startswith("exception:"):
        return ":".join(reason.split(":")[:2])
    if reason.startswith("timeout:"):
        return "timeout"
    return reason


def failure_reasons(runs: pd.DataFrame) -> pd.DataFrame:
    """Count of failed runs per guidance and reason category (see :func:`reason_category`); a run
    with several ``;``-separated reasons counts once for each.

    Returns
    -------
    DataFrame
        ``guidance, reason, count``, most frequent first within each guidance.
    """
    failed = runs[~runs["success"].astype(bool)]
    counts: dict[tuple[str, str], int] = {}
    for g, text in zip(failed["guidance"], failed["fail_reason"].fillna(""), strict=True):
        parts = [p for p in str(text).split(";") if p.strip()] or ["(no reason recorded)"]
        for key in dict.fromkeys(reason_category(p) for p in parts):
            counts[(g, key)] = counts.get((g, key), 0) + 1
    frame = pd.DataFrame([(g, r, c) for (g, r), c in counts.items()], columns=["guidance", "reason", "count"])
    return frame.sort_values(["guidance", "count"], ascending=[True, False], kind="stable").reset_index(drop=True)
